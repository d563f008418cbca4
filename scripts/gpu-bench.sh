#!/usr/bin/env bash
# Runs on the GPU machine (shared/GPU-MACHINE.md) from the repository root, with a build made on
# a Debian 12 machine in build-gpu/ (CAUSTIC_CUDA=ON, GUI off) and its Debian-only libraries in
# build-gpu/lib, and gen_cave_scene.c + bunny.obj in .gpu/. Writes logs and CSVs to $1.
# 1. the backend-agreement tests (CUDA vs PoCL vs NVIDIA OpenCL), 2. `caustic bench rays` on
# tinybvh's set-up (bunny box, cave262k, cave) and on cornell-spheres at 1024^2 x 16 spp.
set -u
out=${1:?output folder}
mkdir -p "$out"
root=$PWD
b=$root/build-gpu
export LD_LIBRARY_PATH=$b/lib:${LD_LIBRARY_PATH:-}
export CAUSTIC_SOURCE_DIR=$root CAUSTIC_BINARY=$b/caustic
export XDG_CACHE_HOME=$(mktemp -d) POCL_CACHE_DIR=$(mktemp -d)
mkdir -p /etc/OpenCL/vendors && echo libnvidia-opencl.so.1 > /etc/OpenCL/vendors/nvidia.icd
{ date -u; nvidia-smi -L; git log -1 --format='commit %h %s' 2>/dev/null; "$b/caustic" --version; "$b/caustic" devices; } 2>&1 | tee "$out/devices.txt"
"$b/tests/caustic_tests" "[cuda],[nvrtc]" 2>&1 | tee "$out/tests-cuda.txt"
gcc -O2 -ffp-contract=off -o /tmp/gen .gpu/gen_cave_scene.c -lm
/tmp/gen objbox .gpu/bunny.obj /tmp/bunny.bin /tmp/bunny.obj >/dev/null
/tmp/gen cave 120 86 /tmp/cave262k.bin /tmp/cave262k.obj >/dev/null
/tmp/gen cave 290 204 /tmp/cave.bin /tmp/cave.obj >/dev/null
cam="-15.24,21.5,2.54;-14.414,21.062,2.184;0,1,0;53.1"
for s in bunny cave262k cave; do
  "$b/caustic" bench rays /tmp/$s.obj --camera "$cam" --width 480 --height 320 --spp 16 --csv "$out/rays-$s.csv" 2>&1 | tee "$out/rays-$s.txt"
done
"$b/caustic" bench rays scenes/cornell-spheres.xml --width 1024 --height 1024 --spp 16 --csv "$out/rays-cornell-spheres.csv" 2>&1 | tee "$out/rays-cornell-spheres.txt"
