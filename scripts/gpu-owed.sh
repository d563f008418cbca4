#!/usr/bin/env bash
# gpu-owed.sh - on the GPU machine, in one call, every GPU figure issues 8 and 10 still owe, most
# important first, each step's results packed into $OUT/<step>.tgz as soon as it ends (a call cut
# short still returns what it finished). $BUDGET: the seconds this call may take (default 570);
# a step starts only when enough of them are left.
#   pf      the pm frame targets: table 6 at 512^2/k20 and 1024^2/2M/k100 for build-gpu/caustic-base
#           (the commit compared against, if there) and build-gpu/caustic (scripts/gpu-photon-final.sh)
#   sppm    sppm passes/s at 512^2, 262,144 photons a pass, grid and hash grid
#   mem     ppm at 512^2 to 1e7 and 1e10 photons (terminate), nvidia-smi's memory every 2 s
#   tables  the ppm tables 9-11 at 1024^2
#   ref     the spot-lit glass bunny's sppm reference (two seeds), then conv: the error against
#           time at 512^2 of the seven methods on cornell-spheres and both glass bunnies
#   prof    Nsight Systems' kernel summary of 500 sppm passes
#   ab      pm table 6 with CAUSTIC_ESTIMATE_SLOTS_APART=0 (one estimate launch a frame)
#   tests   the CUDA-vs-OpenCL tests of the photon mappers, with the time left
# Usage (through the device tool, build-gpu carried): BUDGET=500 bash scripts/gpu-owed.sh
set -u
BUDGET=${BUDGET:-570}
OUT=${OUT:?set by the device tool: the folder whose files come back}
w=/tmp/owed; rm -rf $w; mkdir -p $w
nvidia-smi > $OUT/smi.txt 2>&1
done_at() { echo "$1 done at $SECONDS s" >> $OUT/times.txt; }
left() { echo $((BUDGET - SECONDS)); }
pack() { tar czf $OUT/$1.tgz -C $w $1 2>/dev/null; done_at $1; }
mkdir -p $w/pf; bash scripts/gpu-photon-final.sh $w/pf > $w/pf/summary.txt 2>&1; pack pf
STEPS="sppm" SPPM_STRUCTURES="grid hashgrid" bash scripts/gpu-progressive.sh $w/sppm; pack sppm
if [ $(left) -gt 90 ]; then
  ( while true; do echo "$(date +%s) $(nvidia-smi --query-gpu=memory.used --format=csv,noheader)"; sleep 2; done ) > $w/mem-smi.txt 2>&1 &
  sampler=$!
  STEPS="memory" MEMORY_DEFINES="-D photon_end=terminate" MEMORY_TIME=${MEMORY_TIME:-55} bash scripts/gpu-progressive.sh $w/mem
  kill $sampler; mv $w/mem-smi.txt $w/mem/; pack mem
fi
if [ $(left) -gt 120 ]; then STEPS="tables" bash scripts/gpu-progressive.sh $w/tables; pack tables; fi
if [ $(left) -gt 200 ]; then
  STEPS="sppmref" SPPM_REF_TIME=${SPPM_REF_TIME:-25} bash scripts/gpu-progressive.sh $w/ref
  mkdir -p $w/ref/x && tar xzf $w/ref/refs.tgz -C $w/ref/x 2>/dev/null
  [ -f $w/ref/x/r/glass-bunny-512-s1.exr ] && export SPPM_REF=$w/ref/x/r/glass-bunny-512-s1.exr
  pack ref
fi
if [ $(left) -gt 150 ]; then SAVE_IMAGES=" " STEPS="conv" CONV_TIME=${CONV_TIME:-3} bash scripts/gpu-progressive.sh $w/conv; pack conv; fi
if [ $(left) -gt 60 ]; then STEPS="sppmprof" bash scripts/gpu-progressive.sh $w/prof; pack prof; fi
if [ $(left) -gt 50 ]; then
  ( out=$w/ab; . scripts/gpu-env.sh; S=scenes/cornell-spheres.xml
    run env CAUSTIC_ESTIMATE_SLOTS_APART=0 timeout 40 $b/caustic bench tables $S --backend cuda --tables 6 --csv $out/apart0-512.csv
    run env CAUSTIC_ESTIMATE_SLOTS_APART=0 timeout 60 $b/caustic bench tables $S --backend cuda --tables 6 --width 1024 --height 1024 \
      --k 100 --photons 2097152 --csv $out/apart0-1024.csv )
  pack ab
fi
l=$(left)
if [ $l -gt 40 ]; then
  sed -i "s/timeout 500/timeout $((l - 15))/" scripts/gpu-progressive.sh  # the machine's copy only
  STEPS="tests" bash scripts/gpu-progressive.sh $w/tests; pack tests
fi
cat $OUT/times.txt $w/pf/summary.txt
