#!/usr/bin/env bash
# Runs on the GPU machine (shared/GPU-MACHINE.md) from the repository root, with a build made on
# a Debian 12 machine in build-gpu/ (CAUSTIC_CUDA=ON, GUI off) and its Debian-only libraries in
# build-gpu/lib, and gen_cave_scene.c + bunny.obj in .gpu/. Writes to the folder $1:
#   log.txt    devices, the CUDA agreement tests, every benchmark's table
#   rays.csv   `caustic bench rays` on tinybvh's set-up (bunny box, cave262k, cave; 480x320x16)
#              and on cornell-spheres at 1024^2 x 16 spp, CUDA / NVIDIA OpenCL / PoCL
#   ref-*.exr  128^2 path-traced references of the shipped scenes, 10^5 spp (seed 12345)
#   conv.csv   `caustic bench convergence` (path, whitted) against those references
# $2: all (default) | rays (devices, tests, ray benchmarks) | refs (references, convergence)
set -u
out=${1:?output folder}
part=${2:-all}
. "$(dirname "$0")/gpu-env.sh"
if [ "$part" != refs ]; then
{ date -u; nvidia-smi -L; nvidia-smi --query-gpu=name,driver_version,clocks.max.sm --format=csv; } >>"$log" 2>&1
run "$b/caustic" --version
run "$b/caustic" devices
run "$b/tests/caustic_tests" "[cuda],[nvrtc]"
gcc -O2 -ffp-contract=off -o /tmp/gen .gpu/gen_cave_scene.c -lm
/tmp/gen objbox .gpu/bunny.obj /tmp/bunny.bin /tmp/bunny.obj >/dev/null
/tmp/gen cave 120 86 /tmp/cave262k.bin /tmp/cave262k.obj >/dev/null
/tmp/gen cave 290 204 /tmp/cave.bin /tmp/cave.obj >/dev/null
cam="-15.24,21.5,2.54;-14.414,21.062,2.184;0,1,0;53.1"
for s in bunny cave262k cave; do
  run timeout 200 "$b/caustic" bench rays /tmp/$s.obj --camera "$cam" --width 480 --height 320 --spp 16 --csv /tmp/rays-$s.csv
done
run timeout 200 "$b/caustic" bench rays scenes/cornell-spheres.xml --width 1024 --height 1024 --spp 16 --csv /tmp/rays-cornell-spheres.csv
first=1
for s in bunny cave262k cave cornell-spheres; do
  [ -f /tmp/rays-$s.csv ] || continue
  if [ $first = 1 ]; then sed -n '1s/^/scene,/p' /tmp/rays-$s.csv >"$out/rays.csv"; first=0; fi
  sed -n "2,\$s/^/$s,/p" /tmp/rays-$s.csv >>"$out/rays.csv"
done
fi
if [ "$part" != rays ]; then
echo "scene,algorithm,seconds,passes,photons,spp,radius,rmse,relmse,mape,smape" >"$out/conv.csv"
for s in cornell-box cornell-spheres glass-bunny; do
  run timeout 120 "$b/caustic" render scenes/$s.xml --backend cuda --algo path --width 128 --height 128 --spp 100000 \
      --seed 12345 --quiet -o "$out/ref-$s.exr"
  run timeout 60 "$b/caustic" bench convergence scenes/$s.xml --backend cuda --algos path,whitted --time 10 \
      --reference "$out/ref-$s.exr" --out /tmp/conv-$s
  [ -f /tmp/conv-$s.csv ] && sed -n "2,\$s/^/$s,/p" /tmp/conv-$s.csv >>"$out/conv.csv"
done
fi
date -u >>"$log"
tail -c 6000 "$log"
