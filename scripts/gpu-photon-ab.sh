#!/usr/bin/env bash
# A/B of the gather's resources on the GPU machine (same build as scripts/gpu-photon.sh): the
# candidate heap's compile-time size (knn_max_k), the eye stack (WHITTED_STACK) and the grid
# resolution (grid_cells=0: auto), on cornell-spheres at 512^2 (k 20) and 1024^2 (k 100).
set -u
out=${1:?output folder}
mkdir -p "$out"
b=$PWD/build-gpu
export LD_LIBRARY_PATH=$b/lib:${LD_LIBRARY_PATH:-}
export XDG_CACHE_HOME=$(mktemp -d) POCL_CACHE_DIR=$(mktemp -d)
S=scenes/cornell-spheres.xml
t() { name=$1; shift; echo "== $name: $*" >>"$out/log.txt"; timeout 150 "$b/caustic" bench tables $S --backend cuda "$@" --csv "$out/$name.csv" >>"$out/log.txt" 2>&1; }
t v0-default --tables 1,6,8
CAUSTIC_KERNEL_DEFINES="WHITTED_STACK=10" t v2-kmax20-stack10 --tables 1,6,8 -D knn_max_k=20
CAUSTIC_KERNEL_DEFINES="WHITTED_STACK=10" t v3-auto-cells --tables 6,8 -D knn_max_k=20 -D grid_cells=0
t big-default --tables 8 --width 1024 --height 1024 --k 100
CAUSTIC_KERNEL_DEFINES="WHITTED_STACK=10" t big-tuned --tables 8 --width 1024 --height 1024 --k 100 -D grid_cells=0
for f in "$out"/*.csv; do echo "## $(basename $f)"; cut -d, -f2,7,8,11 "$f" | grep -v kdtree; done
