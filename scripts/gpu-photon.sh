#!/usr/bin/env bash
# Runs on the GPU machine (see docs/benchmarks.md) from the repository root, with a build made on
# a Debian 12 machine in build-gpu/ (CAUSTIC_CUDA=ON, GUI off) and its Debian-only libraries in
# build-gpu/lib. The photon-mapping figures, into the folder $1:
#   log.txt         devices, the CUDA agreement tests, every table as printed
#   tables-cuda.csv `caustic bench tables` on cornell-spheres, 512^2, 262,144 photons, k 20 (CUDA)
#   tables-ocl.csv  the same tables 1, 6, 8 through NVIDIA's OpenCL
#   big-cuda.csv    table 8 at 1024^2 with k 100 (the 2 M photon target)
#   allfeat.csv     specialised against --all-features kernels, cornell-box and cornell-spheres
#   ncu.txt         Nsight Compute on one frame's stages, when ncu is there
set -u
out=${1:?output folder}
. "$(dirname "$0")/gpu-env.sh"
{ date -u; nvidia-smi -L; nvidia-smi --query-gpu=name,driver_version,clocks.max.sm --format=csv; } >>"$log" 2>&1
run "$b/caustic" --version
run "$b/caustic" devices
run timeout 240 "$b/tests/caustic_tests" "[cuda]"
run "$b/caustic" devices
gpu_ocl=$("$b/caustic" devices 2>/dev/null | awk '$2 == "opencl" && /NVIDIA/ {print $1; exit}')
gpu_ocl=${gpu_ocl:-1}
S=scenes/cornell-spheres.xml
run timeout 240 "$b/caustic" bench tables $S --backend cuda --csv "$out/tables-cuda.csv"
run timeout 120 "$b/caustic" bench tables $S --backend cuda --tables 8 --width 1024 --height 1024 --k 100 --csv "$out/big-cuda.csv"
if [ -n "$gpu_ocl" ]; then
  run timeout 100 "$b/caustic" bench tables $S --backend opencl --device "$gpu_ocl" --tables 1,6,8 --csv "$out/tables-ocl.csv"
fi
: >"$out/allfeat.csv"
for s in cornell-box cornell-spheres; do
  for f in "" --all-features; do
    run timeout 40 "$b/caustic" bench tables scenes/$s.xml --backend cuda --tables 1 $f --csv /tmp/af.csv
    sed -n "2,\$s/^/$s,${f:-specialised},/p" /tmp/af.csv | grep 'grid_cells=64' >>"$out/allfeat.csv"
  done
done
ncu=$(command -v ncu || ls /usr/local/cuda/bin/ncu 2>/dev/null)
if [ -n "$ncu" ]; then
  timeout 90 "$ncu" --section SpeedOfLight --section MemoryWorkloadAnalysis --section LaunchStats --section Occupancy \
    --launch-skip 0 --launch-count 40 "$b/caustic" render $S --backend cuda --algo pm --width 512 --height 512 --spp 1 \
    -D k=20 --photons 262144 --quiet -o /tmp/ncu.exr >"$out/ncu.txt" 2>&1
fi
date -u >>"$log"
grep -v '^\$\|^(exit' "$log" | tail -c 9000
