#!/usr/bin/env bash
# The progressive photon mappers on the GPU machine (docs/benchmarks.md, docs/accuracy.md), into
# folder $1, packed as $1/results.tgz (the device returns few files). Steps ($STEPS, default
# "tests tables sppm onepoint"):
#   tests     the CUDA-vs-OpenCL tests of the photon mappers (in $TEST_SHARDS processes, default
#             4), the 5e9-photon test and the path tracer's agreement (within $TESTS_TIMEOUT
#             seconds, default 500)
#   tables    bench tables --algo ppm --tables 9,10,11 on cornell-spheres at 1024^2: seconds to
#             each tenth of 1e8 photons, passes of 1e7 (brute force left out at this size)
#   sppm      sppm at 512^2, 262,144 photons a pass: passes per second, grid and hash grid
#             ($SPPM_STRUCTURES), the grid with the work-group sums off, and the grid with
#             $b/caustic-base (the commit compared against) where it is there
#   sppmprof  Nsight Systems' kernel summary of 500 sppm passes (512^2, grid), when nsys is there
#   onepoint  5e9 photons into one hit point, the work-group's sums on and off
#   memory    ppm at 512^2 to 1e7 and to 1e10 photons: device buffers and resident memory
#             ($MEMORY_DEFINES, e.g. "-D photon_end=terminate" to reach 1e10 sooner)
#   pathrefs  the path-traced references of cornell-spheres and glass-bunny-area at 512^2 into
#             $REFDIR (REF_SPP spp, default 32768, seed 1; a quarter under seed 2)
#   sppmref   the spot-lit glass bunny's reference: a long sppm run at 512^2 (no path tracer
#             converges there), under seeds 1 and 2
#   conv      bench convergence at 512^2 of ALGOS on SCENES against the references in $REFDIR
#             (path-traced, build-gpu/refs), glass-bunny against the sppmref step's
#             (or $SPPM_REF, one made by an earlier run)
set -u
out=${1:?output folder}
. "$(dirname "$0")/gpu-env.sh"
steps=${STEPS:-tests tables sppm onepoint}
algos=${ALGOS:-path,pm,pm_accurate,ppm,sppm,pppm,ptracer}
scenes=${SCENES:-cornell-spheres glass-bunny-area glass-bunny}
refdir=${REFDIR:-$b/refs}
{ date -u; nvidia-smi -L; } >>"$log" 2>&1
r=$out/r
mkdir -p "$r"
for step in $steps; do
  case $step in
  tests)
    # the agreement cases in $TEST_SHARDS processes side by side (CAUSTIC_TEST_SHARD: the
    # builds are single-threaded), the other GPU tests in one more; a log each, flushed per line
    n=${TEST_SHARDS:-4}
    for i in $(seq 0 $((n - 1))) other; do
      if [ $i = other ]; then filter="${CUDA_TESTS:-ppm on the GPU*,CUDA and OpenCL render the same image*}" shard=
      else filter="CUDA and OpenCL agree on the photon mappers*" shard=$i/$n; fi
      ( cd "$b/tests" && CAUSTIC_TEST_SHARD=$shard timeout ${TESTS_TIMEOUT:-500} stdbuf -oL ./caustic_tests "$filter" \
          --durations yes > "$r/tests-$i.txt" 2>&1; echo "(exit $?)" >> "$r/tests-$i.txt" ) &
    done
    wait
    tail -n 4 "$r"/tests-*.txt >> "$log" ;;
  tables)
    run timeout 300 "$b/caustic" bench tables scenes/cornell-spheres.xml --algo ppm --backend cuda --tables 9,10,11 \
      --width 1024 --height 1024 --photons 10000000 --max-photons 100000000 --csv "$r/ppm-tables-1024.csv" ;;
  sppm)
    for st in ${SPPM_STRUCTURES:-grid hashgrid}; do
      run timeout 60 "$b/caustic" render scenes/cornell-spheres.xml --algo sppm --backend cuda --width 512 --height 512 \
        --photons 262144 --passes 2000 -D structure=$st -o "$r/sppm-$st.png" --quiet
    done
    # the work-group sums off (they pay where photons crowd into few statistics; here they spread)
    run timeout 60 "$b/caustic" render scenes/cornell-spheres.xml --algo sppm --backend cuda --width 512 --height 512 \
      --photons 262144 --passes 2000 -D aggregate=off -o "$r/sppm-grid-noagg.png" --quiet
    # the commit compared against (build-gpu/caustic-base, if there), on the same card
    [ -x "$b/caustic-base" ] && run timeout 60 "$b/caustic-base" render scenes/cornell-spheres.xml --algo sppm --backend cuda \
      --width 512 --height 512 --photons 262144 --passes 2000 -o "$r/sppm-grid-base.png" --quiet ;;
  sppmprof)
    nsys=$(command -v nsys || ls /usr/local/cuda/bin/nsys /usr/local/cuda/nsight-systems-*/bin/nsys /opt/nvidia/nsight-systems/*/bin/nsys 2>/dev/null | head -1)
    if [ -n "$nsys" ]; then
      run timeout 200 "$nsys" profile --stats=true --force-overwrite true -o /tmp/sppm-prof "$b/caustic" render scenes/cornell-spheres.xml \
        --algo sppm --backend cuda --width 512 --height 512 --photons 262144 --passes 500 -o /tmp/sppm-prof.png --quiet
    else echo "no nsys" >>"$log"; fi ;;
  onepoint)
    for ag in on off; do
      run timeout 120 "$b/caustic" render tests/data/one-hit-point.xml --backend cuda --photons 67108864 --passes 75 \
        -D aggregate=$ag -o "$r/one-$ag.pfm" --quiet
    done ;;
  memory)
    run timeout 60 "$b/caustic" render scenes/cornell-spheres.xml --algo ppm --backend cuda --width 512 --height 512 \
      --photons 10000000 --passes 1 ${MEMORY_DEFINES:-} -o /tmp/mem-1e7.png --quiet
    run timeout 400 "$b/caustic" render scenes/cornell-spheres.xml --algo ppm --backend cuda --width 512 --height 512 \
      --photons 10000000 --passes 1000 --time ${MEMORY_TIME:-300} ${MEMORY_DEFINES:-} -o /tmp/mem-1e10.png --quiet ;;
  pathrefs)
    # the path-traced references conv reads from $b/refs: REF_SPP spp under seed 1, a quarter
    # of that under seed 2 for their noise
    mkdir -p "$refdir"
    for S in ${REF_SCENES:-cornell-spheres glass-bunny-area}; do
      for seed in 1 2; do
        spp=${REF_SPP:-32768}; [ $seed = 2 ] && spp=$((spp / 4))
        run timeout -s INT 150 "$b/caustic" render scenes/$S.xml --algo path --backend cuda --width 512 --height 512 \
          --spp $spp --seed $seed -o "$refdir/$S-512-s$seed.exr" --quiet
      done
      run "$b/caustic" compare "$refdir/$S-512-s1.exr" "$refdir/$S-512-s2.exr"
    done ;;
  sppmref)
    for seed in 1 2; do
      run timeout 200 "$b/caustic" render scenes/glass-bunny.xml --algo sppm --backend cuda --width 512 --height 512 \
        --photons 1048576 --time ${SPPM_REF_TIME:-60} --passes 1000000 --seed $seed -o "$r/glass-bunny-512-s$seed.exr" --quiet
    done
    run "$b/caustic" compare "$r/glass-bunny-512-s1.exr" "$r/glass-bunny-512-s2.exr" ;;
  conv)
    # every program the runs need, built first eight at a time into the kernel cache they share
    # (the builds are single-threaded: one after the other they took most of a device call)
    for S in $scenes; do for A in ${algos//,/ }; do
      "$b/caustic" render scenes/$S.xml --algo $A --backend cuda --width 64 --height 64 --time 0.01 \
        -o /tmp/warm-$S-$A.png --quiet >/dev/null 2>&1 &
      [ $(jobs -r | wc -l) -ge 8 ] && wait -n
    done; done; wait
    echo "conv: kernels built by $SECONDS s" >>"$log"
    for S in $scenes; do
      ref=$refdir/$S-512-s1.exr
      [ $S = glass-bunny ] && ref=${SPPM_REF:-$r/glass-bunny-512-s1.exr}
      run timeout 300 "$b/caustic" bench convergence scenes/$S.xml --backend cuda --algos $algos --time ${CONV_TIME:-6} \
        --reference "$ref" --seed 7 ${SAVE_IMAGES---save-images} --out "$r/conv-$S-512"
    done ;;
  esac
done
(cd "$out" && { ls r/glass-bunny-512-s1.exr >/dev/null 2>&1 && tar czf refs.tgz r/glass-bunny-512-s1.exr; rm -f r/*-512-s*.exr r/conv-*.exr r/*.pfm;
  tar czf results.tgz r log.txt && rm -rf r; })
