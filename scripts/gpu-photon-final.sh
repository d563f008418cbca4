#!/usr/bin/env bash
# The photon-map frame targets before and after on one card (docs/benchmarks.md): cornell-spheres,
# CUDA, table 6 (heap x expansion; its first row is the default) at 512^2 / 262,144 photons /
# k 20 and at 1024^2 / 2 M photons / k 100, for build-gpu/caustic-base (the commit compared
# against, if there) and build-gpu/caustic, and table 1 for the current binary. Into folder $1.
set -u
out=${1:?output folder}
. "$(dirname "$0")/gpu-env.sh"
S=scenes/cornell-spheres.xml
{ date -u; nvidia-smi -L; } >>"$log" 2>&1
for bin in ${PF_BINARIES:-caustic-base caustic}; do
  [ -x "$b/$bin" ] || continue
  run timeout 60 "$b/$bin" bench tables $S --backend cuda --tables 6 --csv "$out/$bin-512.csv"
  run timeout 90 "$b/$bin" bench tables $S --backend cuda --tables 6 --width 1024 --height 1024 --k 100 --photons 2097152 --csv "$out/$bin-1024.csv"
done
run timeout 60 "$b/caustic" bench tables $S --backend cuda --tables 1 --csv "$out/caustic-512-t1.csv"
for f in "$out"/*.csv; do echo "## $(basename $f)"; cut -d, -f2,7,8,9,10,11,13 "$f"; done
