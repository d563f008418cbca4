#!/usr/bin/env bash
# gpu-owed.sh - on the GPU machine, in one call, the GPU figures issues 8 and 10 still owe, in the
# order $ORDER (most important first by default), each step's results packed into $OUT/<step>.tgz
# as soon as it ends (a call cut short still returns what it finished). $BUDGET: the seconds this
# call may take (default 570); a step starts only when the seconds it needs are left.
#   pf      the pm frame targets: table 6 at 512^2/k20 and 1024^2/2M/k100 for build-gpu/caustic-base
#           (the commit compared against, if there) and build-gpu/caustic ($PF_BINARIES), and
#           table 1 (scripts/gpu-photon-final.sh)
#   sppm    sppm passes/s at 512^2, 262,144 photons a pass, grid and hash grid
#   mem     ppm at 512^2 to 1e7 and 1e10 photons (terminate), nvidia-smi's memory every 2 s
#   tables  the ppm tables 9-11 at 1024^2
#   ref     the spot-lit glass bunny's sppm reference (two seeds), which conv then uses
#   conv    the error against time at 512^2 of the seven methods on cornell-spheres and both bunnies
#   prof    Nsight Systems' kernel summary of 500 sppm passes
#   photons caustic bench photons on cornell-spheres, 262,144 to 2 M paths, grid, KD-tree, hash grid
#   tests   the CUDA-vs-OpenCL tests of the photon mappers, for the time left or $TESTS_TIME (400 s)
#   sweep   table 9 (grid resolution x how the estimate sums) at 512^2/k 20 and 1024^2/2 M/k 100
#   pathrefs the path-traced references conv reads (build-gpu/refs)
#   defs    table 6 for kernel variants: each NAME=VALUE of $DEFS through CAUSTIC_KERNEL_DEFINES
#           (default: the candidate heap's arity, KNN_HEAP_ARITY=2 and 4)
#   ncu     Nsight Compute's sections for the pm gather kernel at 512^2/k 20 and 1024^2/2 M/k 100
# Usage (through the device tool, build-gpu carried): BUDGET=500 bash scripts/gpu-owed.sh
set -u
BUDGET=${BUDGET:-570}
ORDER=${ORDER:-pf sppm mem tables ref conv prof tests}
OUT=${OUT:?set by the device tool: the folder whose files come back}
w=/tmp/owed; rm -rf $w; mkdir -p $w
nvidia-smi > $OUT/smi.txt 2>&1
progressive() { STEPS="$1" bash scripts/gpu-progressive.sh $w/$2; }
step() {
  case $1 in
  pf) mkdir -p $w/pf; bash scripts/gpu-photon-final.sh $w/pf > $w/pf/summary.txt 2>&1 ;;
  sppm) SPPM_STRUCTURES="grid hashgrid" progressive sppm sppm ;;
  mem)
    ( while true; do echo "$(date +%s) $(nvidia-smi --query-gpu=memory.used --format=csv,noheader)"; sleep 2; done ) > $w/mem-smi.txt 2>&1 &
    local sampler=$!
    MEMORY_DEFINES="-D photon_end=terminate" MEMORY_TIME=${MEMORY_TIME:-55} progressive memory mem
    kill $sampler; mv $w/mem-smi.txt $w/mem/ ;;
  tables) progressive tables tables ;;
  ref)
    SPPM_REF_TIME=${SPPM_REF_TIME:-25} progressive sppmref ref
    mkdir -p $w/ref/x && tar xzf $w/ref/refs.tgz -C $w/ref/x 2>/dev/null ;;
  conv)
    [ -f $w/ref/x/r/glass-bunny-512-s1.exr ] && export SPPM_REF=$w/ref/x/r/glass-bunny-512-s1.exr
    SAVE_IMAGES=" " CONV_TIME=${CONV_TIME:-3} progressive conv conv ;;
  prof) progressive sppmprof prof ;;
  sweep)
    ( out=$w/sweep; . scripts/gpu-env.sh
      run timeout 120 "$b/caustic" bench tables scenes/cornell-spheres.xml --backend cuda --tables 9 --csv "$out/t9-512.csv"
      run timeout 200 "$b/caustic" bench tables scenes/cornell-spheres.xml --backend cuda --tables 9 --width 1024 --height 1024 \
        --k 100 --photons 2097152 --csv "$out/t9-1024.csv" ) ;;
  pathrefs) progressive pathrefs pathrefs ;;
  defs)
    # table 6 at 1024^2/2 M/k 100 and at 512^2/k 20 for each kernel variant of $DEFS, NAME=VALUE
    # entries passed through CAUSTIC_KERNEL_DEFINES (512^2 only for those of $DEFS_512 if set); an
    # entry NAME=V,NAME2=W sets both
    ( out=$w/defs; . scripts/gpu-env.sh
      defs=${DEFS:-KNN_HEAP_ARITY=2 KNN_HEAP_ARITY=4}
      for d in $defs; do
        export CAUSTIC_KERNEL_DEFINES=${d//,/ }
        run timeout 90 "$b/caustic" bench tables scenes/cornell-spheres.xml --backend cuda --tables 6 --width 1024 --height 1024 \
          --k 100 --photons 2097152 --csv "$out/$d-1024.csv"
        case " ${DEFS_512-$defs} " in *" $d "*)
          run timeout 60 "$b/caustic" bench tables scenes/cornell-spheres.xml --backend cuda --tables 6 --csv "$out/$d-512.csv" ;;
        esac
      done
      for f in "$out"/*.csv; do echo "## $(basename $f)"; cut -d, -f2,7,8,9,10,11 "$f" | head -2; done >"$out/summary.txt" ) ;;
  ncu)
    # Nsight Compute on the pm gather (hit_point_estimate) at both frame targets' sizes: how far
    # it is from the memory bandwidth limit, its occupancy, where its loads hit
    ( out=$w/ncu; . scripts/gpu-env.sh
      ncu=$(command -v ncu || ls /usr/local/cuda/bin/ncu /opt/nvidia/nsight-compute/*/ncu /usr/local/cuda-*/bin/ncu 2>/dev/null | head -1)
      [ -n "$ncu" ] || { echo "no ncu" >>"$log"; exit 0; }
      for cfg in "512 262144 20" "1024 2097152 100"; do
        set -- $cfg
        # past prepare()'s warm-up launches (over no item), onto one of the four frames' own
        run timeout 150 "$ncu" --kernel-name hit_point_estimate --launch-skip 2 --launch-count 1 --section SpeedOfLight \
          --section MemoryWorkloadAnalysis --section Occupancy --section LaunchStats --section ComputeWorkloadAnalysis \
          --section SchedulerStats --section WarpStateStats --section SourceCounters --section MemoryWorkloadAnalysis_Tables \
          "$b/caustic" render scenes/cornell-spheres.xml --algo pm \
          --backend cuda --width $1 --height $1 --photons $2 -D k=$3 --spp 4 -o /tmp/ncu.png --quiet
      done ) ;;
  photons)
    # the photon maps alone (caustic bench photons): 262,144 to 2 M paths, the three structures
    ( out=$w/photons; . scripts/gpu-env.sh
      run timeout 120 "$b/caustic" bench photons scenes/cornell-spheres.xml --backend cuda --photons 262144 \
        --max-photons 2097152 --csv "$out/photons.csv" ) ;;
  tests)
    local left=$((BUDGET - SECONDS - 15)) cap=${TESTS_TIME:-400}
    TESTS_TIMEOUT=$((left < cap ? left : cap)) progressive tests tests ;;
  esac
}
# the seconds a step needs before it starts (at least)
need() { case $1 in pf) echo 60 ;; sppm) echo 20 ;; mem) echo 90 ;; tables) echo 120 ;; ref) echo 200 ;; conv) echo 150 ;;
  prof) echo 60 ;; tests) echo 40 ;; photons) echo 30 ;; sweep) echo 100 ;; pathrefs) echo 150 ;; ncu) echo 60 ;; defs) echo 100 ;; esac; }
for s in $ORDER; do
  [ $((BUDGET - SECONDS)) -gt $(need $s) ] || { echo "$s skipped at $SECONDS s" >> $OUT/times.txt; continue; }
  step $s
  tar czf $OUT/$s.tgz -C $w $s 2>/dev/null
  echo "$s done at $SECONDS s" >> $OUT/times.txt
done
cat $OUT/times.txt; [ -f $w/pf/summary.txt ] && cat $w/pf/summary.txt
