#!/usr/bin/env bash
# Regenerates docs/accuracy.md's figures on this machine's default device: a path-traced
# reference per shipped scene (SIZE^2, REF_SPP samples, seed 12345, into scenes/refs/), then
# `caustic bench convergence` of path and whitted against it for SECONDS each (docs/img/).
# usage: bash scripts/accuracy.sh [SIZE=64] [REF_SPP=4096] [SECONDS=10] [BACKEND=auto]
set -euo pipefail
cd "$(dirname "$0")/.."
size=${1:-64} spp=${2:-4096} seconds=${3:-10} backend=${4:-auto}
mkdir -p scenes/refs docs/img
for s in cornell-box cornell-spheres glass-bunny glass-bunny-area; do
  ref=scenes/refs/$s-$size.exr
  [ -f "$ref" ] || ./build/caustic render scenes/$s.xml --backend "$backend" --algo path --width "$size" --height "$size" \
      --spp "$spp" --seed 12345 --quiet -o "$ref"
  ./build/caustic bench convergence scenes/$s.xml --backend "$backend" --algos path,whitted --time "$seconds" \
      --reference "$ref" --out docs/img/convergence-$s-$size
  rm -f docs/img/convergence-$s-$size.gp
done
