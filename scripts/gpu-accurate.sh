#!/usr/bin/env bash
# pm_accurate on the GPU machine (docs/benchmarks.md, docs/accuracy.md), into folder $1, packed
# as $1/results.tgz (the device returns few files):
#   tests   the CUDA-vs-OpenCL tests ([cuda])
#   tables  bench tables --algo pm_accurate --tables 10 at 512^2 (262,144 + 65,536 photons, k 50)
#   refs    path-traced references at 512^2: REF_SPP spp under seeds 1 and 2 (their difference is
#           the reference's noise), for cornell-box, cornell-spheres, glass-bunny-area
#   conv    bench convergence at 512^2 for every algorithm against those references (CONV_TIME s
#           each), each one's last image kept (equal time: the pictures)
#   floor   pm, pm_direct, pm_accurate at 64 spp against the references: photons x k
# (conv and floor read the references from $REFDIR, default the refs step's output).
# Steps: $STEPS (default "tests tables refs"); ALGOS, SCENES, TABLE_SCENES, CUDA_TESTS narrow them.
set -u
out=${1:?output folder}
. "$(dirname "$0")/gpu-env.sh"
steps=${STEPS:-tests tables refs}
REF_SPP=${REF_SPP:-65536}   # seed 1; seed 2 gets a quarter (its noise is 4x: relMSE(s1, s2) / 5 is s1's)
CONV_TIME=${CONV_TIME:-6}
scenes=${SCENES:-cornell-box cornell-spheres glass-bunny-area}
algos=${ALGOS:-path,whitted,pm,pm_direct,pm_accurate,fg1,ptracer}
{ date -u; nvidia-smi -L; } >>"$log" 2>&1
r=$out/r
mkdir -p "$r"
for step in $steps; do
  case $step in
  tests) (cd "$b/tests" && run timeout 300 ./caustic_tests "${CUDA_TESTS:-[cuda]}" --durations yes) ;;
  tables)
    for S in ${TABLE_SCENES:-cornell-spheres cornell-box}; do
      run timeout 120 "$b/caustic" bench tables scenes/$S.xml --algo pm_accurate --backend cuda --tables 10 --k 50 --csv "$r/table10-$S.csv"
    done ;;
  refs)
    for S in $scenes; do
      for seed in 1 2; do
        spp=$REF_SPP; [ $seed = 2 ] && spp=$((REF_SPP / 4))
        run timeout -s INT 120 "$b/caustic" render scenes/$S.xml --algo path --backend cuda --width 512 --height 512 --spp $spp \
          --seed $seed -o "$r/$S-512-s$seed.exr"
      done
      run "$b/caustic" compare "$r/$S-512-s1.exr" "$r/$S-512-s2.exr"
    done ;;
  conv)
    for S in $scenes; do
      ref=${REFDIR:-$r}/$S-512-s1.exr
      run timeout 200 "$b/caustic" bench convergence scenes/$S.xml --backend cuda --algos $algos --time $CONV_TIME \
        --reference "$ref" --seed 7 --save-images --out "$r/conv-$S-512"
    done ;;
  floor)
    # the biased methods' error floor: FLOOR_SPP spp (the eye's jitter averaged) over one map
    for S in ${FLOOR_SCENES:-cornell-spheres}; do
      for a in pm pm_direct pm_accurate; do
        for k in 20 50 100; do
          for n in 65536 262144 1048576 4194304; do
            run timeout 60 "$b/caustic" render scenes/$S.xml --algo $a --backend cuda --width 512 --height 512 --spp ${FLOOR_SPP:-32} --seed 7 \
              --photons $n -D k=$k -o "$r/floor.exr" --quiet
            echo "floor $S $a k=$k photons=$n $("$b/caustic" compare "$r/floor.exr" "${REFDIR:-$r}/$S-512-s1.exr" | tr '\n' ' ')" >>"$log"
          done
        done
      done
    done
    rm -f "$r/floor.exr" ;;
  esac
done
# the references apart (the device returns files of up to 16 MiB); the 512^2 EXRs of the
# convergence runs stay there (their PNGs come back)
(cd "$out" && { ls r/*-512-s1.exr >/dev/null 2>&1 && tar czf refs.tgz r/*-512-s1.exr; rm -f r/*-512-s*.exr r/conv-*.exr;
  tar czf results.tgz r log.txt && rm -rf r; })
