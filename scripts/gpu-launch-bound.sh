#!/usr/bin/env bash
# gpu-launch-bound.sh - on the GPU machine, in one call: what the bound on launches in flight and
# the chunked stages cost and do there. .gpu/ holds the binaries (caustic, caustic_tests, and
# caustic-base, the commit compared against) and the Debian-only libraries (lib/); the results go
# packed to $OUT/results.tgz after every step, so a call cut short returns what it finished.
#   ab     table 6 of `caustic bench tables` (512^2/k 20 and 1024^2/2 M photons/k 100) and sppm's
#          passes per second at 512^2 (2,000 passes of 262,144 photon paths), base and new
#          alternating, twice
#   stop   the [stop] tests with the CLI on CUDA (the in-process ones on PoCL)
#   nvcl   every algorithm under --time 0.5 at 64^2 on NVIDIA's OpenCL: launches after the
#          deadline and in flight (--stats-json)
#   cmp    every algorithm at 64^2 on CUDA, base and new: caustic compare (rmse 0 expected)
#   cuda   the CUDA cases of the suite ([cuda-render], [cuda-photon], [cuda-ppm])
# Usage (through the device tool, .gpu carried): STEPS="ab stop nvcl" BUDGET=540 bash scripts/gpu-launch-bound.sh
# (a step starts only while 60 s of BUDGET are left; the tests get what remains)
set -u
BUDGET=${BUDGET:-540}
OUT=${OUT:?set by the device tool: the folder whose files come back}
g=$PWD/.gpu
res=/tmp/launch-bound
rm -rf $res; mkdir -p $res
export LD_LIBRARY_PATH=$g/lib:${LD_LIBRARY_PATH:-}
export CAUSTIC_SOURCE_DIR=$PWD CAUSTIC_BINARY=$g/caustic CAUSTIC_TEST_DATA=$PWD/tests/data
export XDG_CACHE_HOME=$(mktemp -d) POCL_CACHE_DIR=$(mktemp -d)
mkdir -p /etc/OpenCL/vendors && echo libnvidia-opencl.so.1 > /etc/OpenCL/vendors/nvidia.icd
log=$res/log.txt
run() { echo "\$ $*" >>"$log"; "$@" >>"$log" 2>&1; echo "(exit $?)" >>"$log"; }
pack() { tar czf $OUT/results.tgz -C $res .; }
nvidia-smi > $res/smi.txt 2>&1
$g/caustic devices > $res/devices.txt 2>&1
for step in ${STEPS:-ab stop nvcl}; do
  [ $((BUDGET - SECONDS)) -gt 60 ] || { echo "$step skipped at $SECONDS s" >> $log; continue; }
  case $step in
  ab)
    for i in 1 2; do
      for b in caustic-base caustic; do
        run $g/$b bench tables scenes/cornell-spheres.xml --backend cuda --tables 6 --csv $res/t6-512-$b-$i.csv
        run $g/$b bench tables scenes/cornell-spheres.xml --backend cuda --tables 6 --width 1024 --height 1024 --k 100 \
          --photons 2097152 --csv $res/t6-1024-$b-$i.csv
        run $g/$b render scenes/cornell-spheres.xml --backend cuda --algo sppm --passes 2000 --quiet \
          --stats-json $res/sppm-$b-$i.json -o /tmp/sppm.exr
      done
    done ;;
  stop) run timeout $((BUDGET - SECONDS - 30)) $g/caustic_tests "[stop]" --durations yes ;;
  nvcl)
    dev=$(awk '$2 == "opencl" && /NVIDIA/ {print $1; exit}' $res/devices.txt)
    for a in whitted path pm pm_direct pm_accurate fg1 ptracer ppm sppm pppm; do
      extra="--photons 20000"; [ $a = ptracer ] && extra=""
      run $g/caustic render scenes/cornell-spheres.xml --backend opencl --device "$dev" --algo $a --width 64 --height 64 \
        --time 0.5 $extra --quiet --stats-json $res/nvcl-$a.json -o $res/nvcl-$a.exr
    done ;;
  cmp)
    for a in whitted path pm pm_direct pm_accurate fg1 ptracer ppm sppm pppm; do
      args="--algo $a --width 64 --height 64 --spp 4 --passes 4 --photons 20000 -D final_gather_rays=8 --quiet --no-warnings"
      [ $a = pppm ] && args="--algo $a --width 64 --height 64 --spp 4 --photons 20000 --quiet"
      [ $a = ptracer ] && args="--algo $a --width 64 --height 64 --spp 4 --quiet"
      for b in caustic-base caustic; do
        $g/$b render scenes/cornell-spheres.xml --backend cuda $args -o $res/cmp-$a-$b.exr >/dev/null 2>&1
      done
      echo "cmp $a: $($g/caustic compare $res/cmp-$a-caustic.exr $res/cmp-$a-caustic-base.exr 2>&1 | head -1)" >> $log
    done
    rm -f $res/cmp-*.exr ;;
  cuda) run timeout $((BUDGET - SECONDS - 30)) $g/caustic_tests "[cuda-render],[cuda-photon],[cuda-ppm]" --durations yes ;;
  esac
  echo "$step done at $SECONDS s" >> $log
  pack
done
