#!/usr/bin/env bash
# A fresh Debian 12 machine to a rendered image: installs the packages, builds the programs
# (caustic, caustic-view and caustic-mpi; not the tests), and renders the default scene
# (scenes/cornell-spheres.xml) with probabilistic progressive photon mapping for 20 seconds, on
# the GPU if one is usable, else on the CPU through PoCL: cornell-spheres.png and .exr, the
# caustic under the glass sphere plain to see.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
BUILD_TARGETS="caustic caustic-view caustic-mpi" bash scripts/build.sh
./build/caustic render scenes/cornell-spheres.xml --algo pppm --time 20 -o cornell-spheres.png -o cornell-spheres.exr
