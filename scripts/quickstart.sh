#!/usr/bin/env bash
# A fresh Debian 12 machine to a rendered image: installs the packages, builds, and renders the
# default scene (scenes/cornell-spheres.xml) to cornell-spheres.png and .exr, on the GPU if one is
# usable, else on the CPU through PoCL.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
./build/caustic render scenes/cornell-spheres.xml -o cornell-spheres.png -o cornell-spheres.exr
