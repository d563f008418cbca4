#!/usr/bin/env bash
# A/B of the photon-map frame on the GPU machine (same build as scripts/gpu-photon.sh, plus
# build-gpu/caustic-base: the binary of the commit to compare against, if there): cornell-spheres,
# CUDA, table 8 rows (grid, KD-tree, hash grid over the photon counts) at 512^2 with k 20 and at
# 1024^2 with k 100, for the base and the current binary and a few parameter variants; Nsight
# Compute on one frame's stages of the current binary. Into the folder $1.
set -u
out=${1:?output folder}
. "$(dirname "$0")/gpu-env.sh"
{ date -u; nvidia-smi -L; } >>"$log" 2>&1
S=scenes/cornell-spheres.xml
t() { bin=$1 name=$2; shift 2; run timeout 120 "$bin" bench tables $S --backend cuda "$@" --csv "$out/$name.csv"; }
if [ -x "$b/caustic-base" ]; then
  t "$b/caustic-base" base-512 --tables 6,8
  t "$b/caustic-base" base-1024 --tables 8 --width 1024 --height 1024 --k 100
fi
t "$b/caustic" new-512 --tables ${TABLES_512:-6,8,9}
t "$b/caustic" new-1024 --tables ${TABLES_1024:-9} --width 1024 --height 1024 --k 100 --photons 2097152
if [ -n "${OCL_TABLES:-}" ]; then
  gpu_ocl=$("$b/caustic" devices 2>/dev/null | awk '$2 == "opencl" && /NVIDIA/ {print $1; exit}')
  run timeout 100 "$b/caustic" bench tables $S --backend opencl --device "${gpu_ocl:-1}" --tables "$OCL_TABLES" --csv "$out/ocl-512.csv"
fi
ncu=$(command -v ncu || ls /usr/local/cuda/bin/ncu 2>/dev/null)
if [ -n "$ncu" ]; then
  # the two warm-up launches (prepare, and the grid fitted after the first build) skipped
  for cfg in "512 20 262144" "1024 100 2097152"; do
    set -- $cfg
    timeout 120 "$ncu" --section SpeedOfLight --section MemoryWorkloadAnalysis --section LaunchStats --section Occupancy \
      --section WarpStateStats --kernel-name regex:"eye_hit_points|hit_point_estimate" --launch-skip 4 --launch-count 2 \
      "$b/caustic" render $S --backend cuda --algo pm --width $1 --height $1 --spp 2 -D k=$2 --photons $3 --quiet \
      -o /tmp/ncu.exr >"$out/ncu-$1.txt" 2>&1
  done
fi
date -u >>"$log"
for f in "$out"/*.csv; do echo "## $(basename $f)"; cut -d, -f1,2,3,7,8,9,10,11,13 "$f"; done
