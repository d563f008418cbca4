#!/usr/bin/env bash
# gpu.sh - the GPU machine's measurements, in one device call, run from the repository root:
#
#   BUDGET=540 [NVIDIA_ICD=1] [KNOB=VALUE ...] bash scripts/gpu.sh STEP...
#   e.g. BUDGET=540 NVIDIA_ICD=1 bash scripts/gpu.sh tables sppm stop nvcl   (the device tool's
#   command, .gpu carried; it sets OUT, the folder whose files come back)
#
# The steps run in the order given. BUDGET: the seconds the call may take (default 540); a step
# starts only while 60 s of it are left, and every command's timeout is cut to what remains, so
# the call ends inside its limit. After every step the results are packed, so that a call cut
# short returns what it finished (the device returns at most 8 files of at most 16 MiB):
# $OUT/results.tgz (log.txt, smi.txt, devices.txt, a folder a step), $OUT/images.tgz (their PNGs)
# and $OUT/refs-STEP.tgz (the references a step made; EXR and PFM images stay on the machine
# otherwise). `bash scripts/gpu.sh` alone prints this header.
#
# Binaries: .gpu/ (ignored; carried to the machine) holds
#   caustic         the binary under test, built on Debian 12 (-DCAUSTIC_CUDA=ON -DCAUSTIC_GUI=OFF)
#   caustic_tests   its test binary (BUILD/tests/caustic_tests), for the steps tests and stop
#   caustic-base    optional: the binary of the commit compared against (steps tables, sppm, cmp)
#   lib/            the Debian-only shared libraries they load (ldd .gpu/caustic)
#   gen_cave_scene.c, bunny.obj   tinybvh's scene generator and its bunny, for the step rays
# NVIDIA's OpenCL: where the machine has no ICD file for it, NVIDIA_ICD=1 writes
# /etc/OpenCL/vendors/nvidia.icd (libnvidia-opencl.so.1) before the devices are listed. Nothing
# is written there otherwise; steps that need it skip (or lose their OpenCL rows) without it.
# References: REFDIR (default out/gpu-refs: ignored and not carried, so it stays on a warm
# machine from call to call; unpack an earlier refs-STEP.tgz there and carry it for a fresh one).
#
# needs: CUDA a CUDA device; NVCL NVIDIA's OpenCL (see NVIDIA_ICD); base .gpu/caustic-base;
# ncu / nsys Nsight Compute / Systems on the machine; * the step does less without it.
# Knobs (environment) in parentheses, with their defaults. S = scenes/cornell-spheres.xml.
#
# step            needs        what it runs
# tests           CUDA, NVCL*  the CUDA-vs-OpenCL agreement tests: TESTS_SHARDED ([cuda-photon]; [cuda-render]
#                              shards too) split over TEST_SHARDS (4) processes side by side
#                              (CAUSTIC_TEST_SHARD=i/n: the kernel builds are single-threaded),
#                              TESTS_OTHER ([cuda-render],[cuda-ppm],[nvrtc]) in one more; for TESTS_TIME
#                              (400) s or what the budget leaves
# stop            CUDA         the [stop] tests: the CLI on CUDA, the in-process cases on PoCL
# rays            CUDA, NVCL*  bench rays on every backend: tinybvh's set-up (bunny box, cave262k, cave;
#                              480x320 x 16 spp) and S at 1024^2 x 16 spp -> rays.csv
# refs128         CUDA         128^2 path-traced references, 10^5 spp, seed 12345, of cornell-box,
#                              cornell-spheres, glass-bunny (REFDIR/SCENE-128.exr), and bench convergence
#                              of path and whitted for 10 s against them -> conv128.csv
# refs            CUDA         512^2 path-traced references of REF_SCENES (cornell-box cornell-spheres
#                              glass-bunny-area): REF_SPP (65536) spp under seed 1, a quarter of that
#                              under seed 2 (relMSE(s1, s2) / 5 is s1's own noise) -> REFDIR/SCENE-512-s1.exr
# sppmref         CUDA         the spot-lit glass bunny's reference (no path tracer converges there): sppm
#                              at 512^2 for SPPM_REF_TIME (60) s under seeds 1 and 2 -> REFDIR/glass-bunny-512-s1.exr
# conv            CUDA         bench convergence at 512^2 of ALGOS (all ten) on SCENES (cornell-spheres
#                              glass-bunny-area glass-bunny), CONV_TIME (6) s each, seed 7, against
#                              REFDIR/SCENE-512-s1.exr (refs, sppmref); the last images unless CONV_IMAGES=0
# floor           CUDA         the biased methods' error floor: pm, pm_direct, pm_accurate x k 20/50/100 x
#                              65,536 to 4 M photons, FLOOR_SPP (32) spp, on FLOOR_SCENES (cornell-spheres)
#                              against REFDIR's references
# tables          CUDA, base*  the pm frame targets: bench tables on S, TABLES_512 (6) at 512^2/262,144
#                              photons/k 20 and TABLES_1024 (6) at 1024^2/2 M/k 100 ("all": every table;
#                              empty: that size left out; 1,6 adds the grid resolutions), caustic-base
#                              and caustic alternating, ROUNDS (1) times
# defs            CUDA         the same tables for kernel variants: each entry of DEFS (KNN_HEAP_ARITY=2
#                              KNN_HEAP_ARITY=4) through CAUSTIC_KERNEL_DEFINES (NAME=V,NAME2=W sets both)
# tables-ocl      NVCL         bench tables on S, OCL_TABLES (1,6,8) at 512^2, through NVIDIA's OpenCL
# allfeat         CUDA         table 1 with specialised kernels against --all-features ones, cornell-box
#                              and cornell-spheres, the 64-cell rows -> allfeat.csv
# tables-ppm      CUDA         bench tables --algo ppm --tables 9,10,11 on S at 1024^2: seconds to each
#                              tenth of 1e8 photons, passes of 1e7
# tables-accurate CUDA         bench tables --algo pm_accurate --tables 10 --k 50 at 512^2 on TABLE_SCENES
#                              (cornell-spheres cornell-box), for each kernel variant in ACC_DEFS (-; "-": none,
#                              through CAUSTIC_KERNEL_DEFINES, commas for spaces, e.g. IRRADIANCE_BY_CELLS=1) and
#                              each gather chunk count in ACC_CHUNKS (-; "-": the default, else CAUSTIC_GATHER_CHUNKS),
#                              ROUNDS (1) times -> table10-SCENE-defs_V-chunks_C-rR.csv
# sppm            CUDA, base*  sppm passes/s on S at 512^2, 262,144 photons a pass, 2,000 passes
#                              (--stats-json): the defaults for caustic-base and caustic alternating,
#                              ROUNDS (1) times; then caustic with structure=SPPM_STRUCTURES (hashgrid)
#                              and with the work-group sums off (aggregate=off)
# onepoint        CUDA         5e9 photons into one hit point (tests/data/one-hit-point.xml), aggregate on, off
# memory          CUDA         ppm on S at 512^2 to 1e7 and to 1e10 photons (MEMORY_TIME (55) s at most,
#                              MEMORY_DEFINES (-D photon_end=terminate)), nvidia-smi's memory every 2 s
# photons         CUDA         bench photons on S: 262,144 to 2 M photon paths, grid, KD-tree, hash grid
# cmp             CUDA, base   every algorithm at 64^2 for caustic-base and caustic: caustic compare
#                              (rmse 0 expected where the change keeps the images)
# nvcl            NVCL         every algorithm at 64^2 under --time 0.5 on NVIDIA's OpenCL: launches
#                              after the deadline and in flight (--stats-json)
# ncu             CUDA, ncu    Nsight Compute's sections for the pm gather on S at 512^2/262,144/k 20 and
#                              1024^2/2 M/k 100: of the kernel NCU_KERNEL (hit_point_estimate; empty:
#                              every kernel), NCU_COUNT (1) launches after NCU_SKIP (2: prepare()'s warm-ups)
# nsys            CUDA, nsys   Nsight Systems' kernel summary of 500 sppm passes on S at 512^2
# materials       CUDA         path at 1024^2 (MAT_SPP, 64 spp) and sppm at 512^2 (MAT_PASSES, 500 passes of 262,144
#                              photons) on scenes/materials.xml and its copy with every BSDF diffuse
#                              (scripts/diffuse-only.py), ROUNDS (1) times (--stats-json)
# textures        CUDA         path at 1024^2, TEX_SPP (64) spp, on scenes/textures.xml and its copy with
#                              constant reflectances (scripts/untextured.py), alternating, ROUNDS (1) times:
#                              rays/s with and without textures (--stats-json); and the textured one for each
#                              kernel variant in TEX_DEFS (e.g. CS_RENDER_CAMERA_REGISTERS=0, through
#                              CAUSTIC_KERNEL_DEFINES), the untextured one for each in TEX_UNTEXTURED_DEFS
# bigmesh         python3      a 10 M-triangle PLY (scripts/make-big-mesh.py): caustic info (load and BVH
#                              build on this machine's cores), then a 1024^2 path render of it on CUDA
# pathcmp         CUDA, NVCL*  the path tracer on CUDA against OpenCL (NVIDIA's where there, else PoCL), one
#                              seed, 64^2 x 16 spp, on PATHCMP_SCENES (anisotropic cornell-rough cornell-spheres
#                              textured-materials), CUDA once per kernel variant in PATHCMP_DEFS ("-": none;
#                              default "- CS_RENDER_CAMERA_REGISTERS=0"): the rows where they differ
#                              (scripts/row-diff.py) -> pathcmp.txt
# nvrtcopts       CUDA, NVCL*  CUDA's compiler options against NVIDIA's OpenCL (whose division and square root
#                              may be approximate by the OpenCL rules, where CUDA's are IEEE by default):
#                              sppm seconds for 1,000 passes (as the step sppm) and bench tables --tables 6 at 512^2
#                              for each entry of NVRTC_VARIANTS ("-": none; commas for spaces) through
#                              CAUSTIC_NVRTC_OPTIONS, then the same on NVIDIA's OpenCL; each sppm image against
#                              the first variant's (caustic compare) -> nvrtcopts.txt
# compile         CUDA         the first kernel build of each of COMPILE_ALGOS (all ten) through NVRTC, a fresh
#                              kernel cache a render (--kernel-cache off, CUDA_CACHE_DISABLE=1), twice, for
#                              caustic-base and caustic: the summary's kernel build seconds -> compile.csv
# devices         CUDA         one card named twice: for DEV_ALGOS (path pppm ptracer sppm) on S at 512^2, a plain
#                              render, --devices cuda:0 and --devices cuda:0,cuda:0 (DEV_WORK: 1024 spp; pppm,
#                              sppm DEV_PASSES (256) passes of 262,144 photons, ptracer's of the film), seconds and units a worker
#                              (--stats-json); each --devices image against the one-device one (rmse 0
#                              expected but for sppm's chains) -> devices.txt
# chains          CUDA         ppm's and sppm's chains on one card named twice, S at 256^2, CHAIN_PASSES (3000)
#                              passes of 20,000 photons: a render stopped at 1.5 s with a checkpoint every 0.2 s,
#                              its --resume, and the uninterrupted render (rmse 0 expected); then worker 1's
#                              chain failing at its start (CAUSTIC_TEST_FAIL_DEVICE=1:0) against no failure
#                              (rmse 0 expected) -> chains.txt
# stages          CUDA, NVCL*  sppm's stages on each backend: SPPM_PASSES (1000) passes of 262,144 photons on S at
#                              512^2, once as a render (seconds) and once with --stage-times (a wait after every
#                              stage), for each kernel variant in STAGE_DEFS ("-": none; through
#                              CAUSTIC_KERNEL_DEFINES); each image against its backend's first variant and the
#                              --stage-times image against the plain one (rmse 0 expected) -> stages.txt
set -u
[ $# -gt 0 ] || { sed -n '2,/^set -u/p' "$0" | sed '$d'; exit 2; }
steps=" tests stop rays refs128 refs sppmref conv floor tables defs tables-ocl allfeat tables-ppm tables-accurate "
steps+="sppm onepoint memory photons cmp nvcl ncu nsys textures bigmesh pathcmp nvrtcopts materials stages compile devices chains "
for step in "$@"; do
  case "$steps" in *" $step "*) ;; *) echo "gpu.sh: no step '$step' (bash scripts/gpu.sh lists them)" >&2; exit 2 ;; esac
done
BUDGET=${BUDGET:-540}
OUT=${OUT:?set by the device tool: the folder whose files come back}
root=$PWD
g=$root/.gpu
[ -x "$g/caustic" ] || { echo "gpu.sh: no .gpu/caustic (see the header: bash scripts/gpu.sh)" >&2; exit 2; }

# ---- shared set-up: the Debian-only libraries, fresh kernel caches (never a stale kernel from
# an earlier call), the tests' paths, the card and the devices
export LD_LIBRARY_PATH=$g/lib:${LD_LIBRARY_PATH:-}
export CAUSTIC_SOURCE_DIR=$root CAUSTIC_BINARY=$g/caustic CAUSTIC_TEST_DATA=$root/tests/data
export XDG_CACHE_HOME=$(mktemp -d) POCL_CACHE_DIR=$(mktemp -d)
res=$(mktemp -d)                # what comes back, packed
tmp=$(mktemp -d)                # what does not
refdir=${REFDIR:-$root/out/gpu-refs}
mkdir -p "$refdir"
log=$res/log.txt
step_refs=()                    # the references the step made, packed apart (refs-STEP.tgz)
S=scenes/cornell-spheres.xml
all_algos="whitted path pm pm_direct pm_accurate fg1 ptracer ppm sppm pppm"
run() { echo "\$ $*" >>"$log"; "$@" >>"$log" 2>&1; echo "(exit $?)" >>"$log"; }
# a timeout of $1 s, cut to what the budget leaves (30 s kept for packing), at least 1 s
cap() { local l=$((BUDGET - SECONDS - 30)); [ $l -ge 1 ] || l=1; echo $(($1 < l ? $1 : l)); }
# tar czf $1 -C $2 ${@:3}, renamed into place whole (a call cut short leaves the last complete one)
tgz() {
  local f=$OUT/$1 dir=$2; shift 2
  tar czf "$f.part" -C "$dir" "$@" && mv "$f.part" "$f"
  [ "$(stat -c %s "$f")" -le $((16 << 20)) ] || echo "gpu.sh: $1 is over 16 MiB: it will not come back" | tee -a "$log"
}
pack() {
  tgz results.tgz "$res" --exclude='*.exr' --exclude='*.pfm' --exclude='*.png' .
  (cd "$res" && find . -name '*.png' -print0) | tgz images.tgz "$res" --null -T -
  [ ${#step_refs[@]} -eq 0 ] || tgz refs-$step.tgz "$refdir" "${step_refs[@]}"
}
# the binaries an A/B step runs: the base first where it is there
bins=(); [ -x "$g/caustic-base" ] && bins+=(caustic-base); bins+=(caustic)
# NVIDIA's OpenCL device (caustic devices' first column), empty where the machine has none
nvcl_device() {
  local dev; dev=$(awk '$2 == "opencl" && /NVIDIA/ {print $1; exit}' "$res/devices.txt")
  [ -n "$dev" ] || echo "$step: no NVIDIA OpenCL device (NVIDIA_ICD=1 registers its ICD): skipped" >>"$log"
  echo "$dev"
}
# bench tables on S with binary $1 into $2-512.csv and $2-1024.csv: tables TABLES_512 at 512^2
# (262,144 photons, k 20: the defaults) and TABLES_1024 at 1024^2/2 M/k 100, for CUDA
frame_tables() {
  local t
  t=${TABLES_512-6}; [ -z "$t" ] || run timeout "$(cap 240)" "$1" bench tables $S --backend cuda \
    $([ "$t" = all ] || echo "--tables $t") --csv "$2-512.csv"
  t=${TABLES_1024-6}; [ -z "$t" ] || run timeout "$(cap 200)" "$1" bench tables $S --backend cuda \
    $([ "$t" = all ] || echo "--tables $t") --width 1024 --height 1024 --k 100 --photons 2097152 --csv "$2-1024.csv"
}
# a path-traced reference of scene $1 at $2^2: $3 spp under seed 1, a quarter under seed 2 for its
# noise; -s INT: a render cut short by the budget still writes what it has
path_refs() {
  local seed spp
  for seed in 1 2; do
    spp=$3; [ $seed = 2 ] && spp=$(($3 / 4))
    run timeout -s INT "$(cap 150)" "$g/caustic" render scenes/$1.xml --algo path --backend cuda --width $2 --height $2 \
      --spp $spp --seed $seed -o "$refdir/$1-$2-s$seed.exr" --quiet
  done
  run "$g/caustic" compare "$refdir/$1-$2-s1.exr" "$refdir/$1-$2-s2.exr"
  [ -f "$refdir/$1-$2-s1.exr" ] && step_refs+=("$1-$2-s1.exr")
}
{ date -u; nvidia-smi -L; nvidia-smi --query-gpu=name,driver_version,clocks.max.sm --format=csv; } >>"$log" 2>&1
nvidia-smi >"$res/smi.txt" 2>&1
if [ "${NVIDIA_ICD:-0}" = 1 ]; then   # opt-in: it writes outside the checkout
  mkdir -p /etc/OpenCL/vendors && echo libnvidia-opencl.so.1 >/etc/OpenCL/vendors/nvidia.icd
  echo "NVIDIA_ICD=1: /etc/OpenCL/vendors/nvidia.icd written" >>"$log"
fi
run "$g/caustic" --version
"$g/caustic" devices >"$res/devices.txt" 2>&1
cat "$res/devices.txt" >>"$log"

for step in "$@"; do
  [ $((BUDGET - SECONDS)) -gt 60 ] || { echo "$step skipped at $SECONDS s" | tee -a "$log"; continue; }
  d=$res/$step step_refs=()
  mkdir -p "$d"
  case $step in
  tests)
    # one log a process, flushed per line (a test cut short by the timeout still shows how far it got)
    n=${TEST_SHARDS:-4} t=$(cap "${TESTS_TIME:-400}")
    for i in $(seq 0 $((n - 1))) other; do
      if [ $i = other ]; then filter=${TESTS_OTHER-[cuda-render],[cuda-ppm],[nvrtc]} shard=
      else filter=${TESTS_SHARDED-[cuda-photon]} shard=$i/$n; fi
      [ -n "$filter" ] || continue
      ( CAUSTIC_TEST_SHARD=$shard timeout $t stdbuf -oL "$g/caustic_tests" "$filter" --durations yes >"$d/tests-$i.txt" 2>&1
        echo "(exit $?)" >>"$d/tests-$i.txt" ) &
    done
    wait
    tail -n 4 "$d"/tests-*.txt >>"$log" ;;
  stop) run timeout "$(cap "${TESTS_TIME:-400}")" "$g/caustic_tests" "[stop]" --durations yes ;;
  rays)
    # tinybvh's benchmark scenes, generated here (bit for bit: no fused multiply-adds)
    gcc -O2 -ffp-contract=off -o "$tmp/gen" "$g/gen_cave_scene.c" -lm &&
    "$tmp/gen" objbox "$g/bunny.obj" "$tmp/bunny.bin" "$tmp/bunny.obj" >/dev/null &&
    "$tmp/gen" cave 120 86 "$tmp/cave262k.bin" "$tmp/cave262k.obj" >/dev/null &&
    "$tmp/gen" cave 290 204 "$tmp/cave.bin" "$tmp/cave.obj" >/dev/null || echo "rays: no tinybvh scenes" >>"$log"
    cam="-15.24,21.5,2.54;-14.414,21.062,2.184;0,1,0;53.1"
    for s in bunny cave262k cave; do
      [ -f "$tmp/$s.obj" ] && run timeout "$(cap 200)" "$g/caustic" bench rays "$tmp/$s.obj" --camera "$cam" \
        --width 480 --height 320 --spp 16 --csv "$tmp/rays-$s.csv"
    done
    run timeout "$(cap 200)" "$g/caustic" bench rays $S --width 1024 --height 1024 --spp 16 --csv "$tmp/rays-cornell-spheres.csv"
    # one table, the scene in front
    first=1
    for s in bunny cave262k cave cornell-spheres; do
      [ -f "$tmp/rays-$s.csv" ] || continue
      [ $first = 1 ] && sed -n '1s/^/scene,/p' "$tmp/rays-$s.csv" >"$d/rays.csv" && first=0
      sed -n "2,\$s/^/$s,/p" "$tmp/rays-$s.csv" >>"$d/rays.csv"
    done ;;
  refs128)
    echo "scene,algorithm,seconds,passes,photons,spp,radius,rmse,relmse,mape,smape" >"$d/conv128.csv"
    for s in cornell-box cornell-spheres glass-bunny; do
      run timeout -s INT "$(cap 120)" "$g/caustic" render scenes/$s.xml --backend cuda --algo path --width 128 --height 128 \
        --spp 100000 --seed 12345 --quiet -o "$refdir/$s-128.exr"
      step_refs+=("$s-128.exr")
      run timeout "$(cap 60)" "$g/caustic" bench convergence scenes/$s.xml --backend cuda --algos path,whitted --time 10 \
        --reference "$refdir/$s-128.exr" --out "$tmp/conv128-$s"
      [ -f "$tmp/conv128-$s.csv" ] && sed -n "2,\$s/^/$s,/p" "$tmp/conv128-$s.csv" >>"$d/conv128.csv"
    done ;;
  refs) for s in ${REF_SCENES:-cornell-box cornell-spheres glass-bunny-area}; do path_refs $s 512 "${REF_SPP:-65536}"; done ;;
  sppmref)
    for seed in 1 2; do
      run timeout -s INT "$(cap $((${SPPM_REF_TIME:-60} + 60)))" "$g/caustic" render scenes/glass-bunny.xml --algo sppm \
        --backend cuda --width 512 --height 512 --photons 1048576 --time "${SPPM_REF_TIME:-60}" --passes 1000000 \
        --seed $seed -o "$refdir/glass-bunny-512-s$seed.exr" --quiet
    done
    run "$g/caustic" compare "$refdir/glass-bunny-512-s1.exr" "$refdir/glass-bunny-512-s2.exr"
    step_refs+=(glass-bunny-512-s1.exr) ;;
  conv)
    algos=${ALGOS:-${all_algos// /,}} scenes=${SCENES:-cornell-spheres glass-bunny-area glass-bunny}
    # every program the runs need, built first, eight at a time, into the kernel cache they share
    # (the builds are single-threaded: one after the other they took most of a device call)
    for s in $scenes; do for a in ${algos//,/ }; do
      timeout "$(cap 120)" "$g/caustic" render scenes/$s.xml --algo $a --backend cuda --width 64 --height 64 --time 0.01 \
        -o "$tmp/warm-$s-$a.png" --quiet >/dev/null 2>&1 &
      [ "$(jobs -r | wc -l)" -ge 8 ] && wait -n
    done; done; wait
    echo "conv: kernels built by $SECONDS s" >>"$log"
    for s in $scenes; do
      ref=$refdir/$s-512-s1.exr
      [ -f "$ref" ] || { echo "conv: no $ref (steps refs, sppmref): $s skipped" >>"$log"; continue; }
      run timeout "$(cap 300)" "$g/caustic" bench convergence scenes/$s.xml --backend cuda --algos $algos \
        --time "${CONV_TIME:-6}" --reference "$ref" --seed 7 $([ "${CONV_IMAGES:-1}" = 0 ] || echo --save-images) \
        --out "$d/conv-$s-512"
    done ;;
  floor)
    # FLOOR_SPP spp average the eye's jitter over one photon map
    for s in ${FLOOR_SCENES:-cornell-spheres}; do
      ref=$refdir/$s-512-s1.exr
      [ -f "$ref" ] || { echo "floor: no $ref (step refs): $s skipped" >>"$log"; continue; }
      for a in pm pm_direct pm_accurate; do for k in 20 50 100; do for n in 65536 262144 1048576 4194304; do
        run timeout "$(cap 60)" "$g/caustic" render scenes/$s.xml --algo $a --backend cuda --width 512 --height 512 \
          --spp "${FLOOR_SPP:-32}" --seed 7 --photons $n -D k=$k -o "$tmp/floor.exr" --quiet
        echo "floor $s $a k=$k photons=$n $("$g/caustic" compare "$tmp/floor.exr" "$ref" | tr '\n' ' ')" >>"$log"
      done; done; done
    done ;;
  tables)
    # base and new alternating on the same card: drift of the clocks falls on both
    for r in $(seq "${ROUNDS:-1}"); do for b in "${bins[@]}"; do frame_tables "$g/$b" "$d/$b-$r"; done; done ;;
  defs)
    for v in ${DEFS:-KNN_HEAP_ARITY=2 KNN_HEAP_ARITY=4}; do
      ( export CAUSTIC_KERNEL_DEFINES=${v//,/ }; frame_tables "$g/caustic" "$d/$v" )
    done ;;
  tables-ocl)
    dev=$(nvcl_device)
    if [ -n "$dev" ]; then
      run timeout "$(cap 120)" "$g/caustic" bench tables $S --backend opencl --device "$dev" \
        --tables "${OCL_TABLES:-1,6,8}" --csv "$d/ocl-512.csv"
    fi ;;
  allfeat)
    : >"$d/allfeat.csv"
    for s in cornell-box cornell-spheres; do
      for f in "" --all-features; do
        run timeout "$(cap 40)" "$g/caustic" bench tables scenes/$s.xml --backend cuda --tables 1 $f --csv "$tmp/af.csv"
        sed -n "2,\$s/^/$s,${f:-specialised},/p" "$tmp/af.csv" | grep 'grid_cells=64' >>"$d/allfeat.csv"
      done
    done ;;
  tables-ppm)
    # brute force is left out at this size by bench tables itself (hours a row)
    run timeout "$(cap 300)" "$g/caustic" bench tables $S --algo ppm --backend cuda --tables 9,10,11 \
      --width 1024 --height 1024 --photons 10000000 --max-photons 100000000 --csv "$d/ppm-tables-1024.csv" ;;
  tables-accurate)
    for r in $(seq "${ROUNDS:-1}"); do for v in ${ACC_DEFS:--}; do for c in ${ACC_CHUNKS:--}; do
      for s in ${TABLE_SCENES:-cornell-spheres cornell-box}; do
        defs=""; [ "$v" = - ] || defs=${v//,/ }
        chunks=""; [ "$c" = - ] || chunks=$c
        run env CAUSTIC_KERNEL_DEFINES="$defs" CAUSTIC_GATHER_CHUNKS="$chunks" timeout "$(cap 120)" "$g/caustic" bench tables \
          scenes/$s.xml --algo pm_accurate --backend cuda --tables 10 --k 50 \
          --csv "$d/table10-$s-defs_${v/#-/default}-chunks_${c/#-/default}-r$r.csv"
      done
    done; done; done ;;
  sppm)
    sppm=(render $S --algo sppm --backend cuda --width 512 --height 512 --photons 262144 --passes 2000 --quiet)
    for r in $(seq "${ROUNDS:-1}"); do for b in "${bins[@]}"; do
      run timeout "$(cap 90)" "$g/$b" "${sppm[@]}" --stats-json "$d/$b-$r.json" -o "$d/$b-$r.png"
    done; done
    for st in ${SPPM_STRUCTURES:-hashgrid}; do
      run timeout "$(cap 90)" "$g/caustic" "${sppm[@]}" -D structure=$st --stats-json "$d/$st.json" -o "$d/$st.png"
    done
    # the work-group sums off: they pay where photons crowd into few statistics; here they spread
    run timeout "$(cap 90)" "$g/caustic" "${sppm[@]}" -D aggregate=off --stats-json "$d/noagg.json" -o "$d/noagg.png" ;;
  onepoint)
    for ag in on off; do
      run timeout "$(cap 120)" "$g/caustic" render tests/data/one-hit-point.xml --backend cuda --photons 67108864 --passes 75 \
        -D aggregate=$ag -o "$tmp/one-$ag.pfm" --quiet
    done ;;
  memory)
    ( while :; do echo "$(date +%s) $(nvidia-smi --query-gpu=memory.used --format=csv,noheader)"; sleep 2; done ) >"$d/smi-memory.txt" 2>&1 &
    sampler=$!
    mdefs=${MEMORY_DEFINES--D photon_end=terminate} mtime=${MEMORY_TIME:-55}
    run timeout "$(cap 60)" "$g/caustic" render $S --algo ppm --backend cuda --width 512 --height 512 --photons 10000000 \
      --passes 1 $mdefs -o "$tmp/mem-1e7.png" --quiet
    run timeout "$(cap $((mtime + 100)))" "$g/caustic" render $S --algo ppm --backend cuda --width 512 --height 512 \
      --photons 10000000 --passes 1000 --time $mtime $mdefs -o "$tmp/mem-1e10.png" --quiet
    kill $sampler ;;
  photons)
    run timeout "$(cap 120)" "$g/caustic" bench photons $S --backend cuda --photons 262144 --max-photons 2097152 \
      --csv "$d/photons.csv" ;;
  devices)
    for a in ${DEV_ALGOS:-path pppm ptracer sppm}; do
      case $a in path) work="--spp ${DEV_WORK:-1024}" ;; ptracer) work="--spp ${DEV_PASSES:-256}" ;;
        *) work="--passes ${DEV_PASSES:-256} --spp ${DEV_PASSES:-256} --photons 262144" ;; esac
      for v in plain one two; do
        case $v in plain) dv= ;; one) dv="--devices cuda:0" ;; two) dv="--devices cuda:0,cuda:0" ;; esac
        run timeout "$(cap 120)" "$g/caustic" render $S --backend cuda --algo $a --width 512 --height 512 $work $dv --quiet \
          --no-warnings -o "$tmp/dev-$a-$v.exr" --stats-json "$d/$a-$v.json"
      done
      echo "devices $a one vs plain: $("$g/caustic" compare "$tmp/dev-$a-one.exr" "$tmp/dev-$a-plain.exr" 2>&1 | head -2 | tr '\n' ' ')" >>"$d/devices.txt"
      echo "devices $a two vs one: $("$g/caustic" compare "$tmp/dev-$a-two.exr" "$tmp/dev-$a-one.exr" 2>&1 | head -2 | tr '\n' ' ')" >>"$d/devices.txt"
    done
    cat "$d/devices.txt" >>"$log" ;;
  chains)
    for a in ppm sppm; do
      c="$g/caustic render $S --backend cuda --algo $a --width 256 --height 256 --passes ${CHAIN_PASSES:-3000} --photons 20000 --devices cuda:0,cuda:0 --quiet --no-warnings"
      run timeout "$(cap 60)" $c --time 1.5 --checkpoint-every 0.2 --checkpoint "$tmp/$a.ckpt" -o "$tmp/$a-a.exr"
      run timeout "$(cap 120)" $c --time 1000 --resume "$tmp/$a.ckpt" -o "$tmp/$a-resumed.exr"
      run timeout "$(cap 120)" $c -o "$tmp/$a-whole.exr" --stats-json "$d/$a-whole.json"
      CAUSTIC_TEST_FAIL_DEVICE=1:0 run timeout "$(cap 120)" $c -o "$tmp/$a-failed.exr"
      echo "chains $a resumed vs whole: $("$g/caustic" compare "$tmp/$a-resumed.exr" "$tmp/$a-whole.exr" 2>&1 | head -2 | tr '\n' ' ')" >>"$d/chains.txt"
      echo "chains $a first run vs whole: $("$g/caustic" compare "$tmp/$a-a.exr" "$tmp/$a-whole.exr" 2>&1 | head -2 | tr '\n' ' ')" >>"$d/chains.txt"
      echo "chains $a failed vs whole: $("$g/caustic" compare "$tmp/$a-failed.exr" "$tmp/$a-whole.exr" 2>&1 | head -2 | tr '\n' ' ')" >>"$d/chains.txt"
    done
    cat "$d/chains.txt" >>"$log" ;;
  compile)
    echo "binary,algorithm,run,seconds" >"$d/compile.csv"
    for a in ${COMPILE_ALGOS:-$all_algos}; do
      for b in "${bins[@]}"; do
        for again in first again; do  # the second: what a cache nobody asked for would show
          CUDA_CACHE_DISABLE=1 timeout "$(cap 120)" "$g/$b" render $S --backend cuda --algo $a --width 32 --height 32 --spp 1 \
            --passes 1 --photons 1000 --kernel-cache off --quiet --no-warnings -o "$tmp/compile.exr" \
            --stats-json "$tmp/compile.json" >/dev/null 2>&1
          echo "$b,$a,$again,$(sed -n 's/.*"compile_seconds": \([0-9.e+-]*\).*/\1/p' "$tmp/compile.json")" >>"$d/compile.csv"
          rm -f "$tmp/compile.json"
        done
      done
    done
    cat "$d/compile.csv" >>"$log" ;;
  cmp)
    if [ ! -x "$g/caustic-base" ]; then echo "cmp: no .gpu/caustic-base: skipped" >>"$log"
    else for a in $all_algos; do
      # small and short, every family's parameters set; pppm by --spp alone (a base older than
      # its --passes counted its passes so), ptracer without --photons (--spp passes of the film)
      args="--width 64 --height 64 --spp 4 --passes 4 --photons 20000 -D final_gather_rays=8 --quiet --no-warnings"
      [ $a = pppm ] && args="--width 64 --height 64 --spp 4 --photons 20000 --quiet"
      [ $a = ptracer ] && args="--width 64 --height 64 --spp 4 --quiet"
      for b in caustic-base caustic; do
        timeout "$(cap 60)" "$g/$b" render $S --backend cuda --algo $a $args -o "$tmp/cmp-$a-$b.exr" >/dev/null 2>&1
      done
      echo "cmp $a: $("$g/caustic" compare "$tmp/cmp-$a-caustic.exr" "$tmp/cmp-$a-caustic-base.exr" 2>&1 | head -1)" >>"$log"
    done; fi ;;
  nvcl)
    dev=$(nvcl_device)
    [ -n "$dev" ] && for a in $all_algos; do
      extra="--photons 20000"; [ $a = ptracer ] && extra=""
      run timeout "$(cap 30)" "$g/caustic" render $S --backend opencl --device "$dev" --algo $a --width 64 --height 64 \
        --time 0.5 $extra --quiet --stats-json "$d/nvcl-$a.json" -o "$tmp/nvcl-$a.exr"
    done ;;
  ncu)
    ncu=$(command -v ncu || ls /usr/local/cuda/bin/ncu /opt/nvidia/nsight-compute/*/ncu /usr/local/cuda-*/bin/ncu 2>/dev/null | head -1)
    [ -n "$ncu" ] || echo "ncu: no Nsight Compute here: skipped" >>"$log"
    kernel=${NCU_KERNEL-hit_point_estimate}
    [ -n "$ncu" ] && for cfg in "512 262144 20" "1024 2097152 100"; do
      read -r size photons k <<<"$cfg"
      timeout "$(cap 150)" "$ncu" ${kernel:+--kernel-name "$kernel"} --launch-skip "${NCU_SKIP:-2}" --launch-count "${NCU_COUNT:-1}" \
        --section SpeedOfLight --section MemoryWorkloadAnalysis --section MemoryWorkloadAnalysis_Tables --section Occupancy \
        --section LaunchStats --section ComputeWorkloadAnalysis --section SchedulerStats --section WarpStateStats \
        --section SourceCounters "$g/caustic" render $S --algo pm --backend cuda --width $size --height $size \
        --photons $photons -D k=$k --spp 4 -o "$tmp/ncu.png" --quiet >"$d/ncu-$size.txt" 2>&1
    done ;;
  nsys)
    nsys=$(command -v nsys || ls /usr/local/cuda/bin/nsys /usr/local/cuda/nsight-systems-*/bin/nsys /opt/nvidia/nsight-systems/*/bin/nsys 2>/dev/null | head -1)
    [ -n "$nsys" ] || echo "nsys: no Nsight Systems here: skipped" >>"$log"
    [ -n "$nsys" ] && run timeout "$(cap 200)" "$nsys" profile --stats=true --force-overwrite true -o "$tmp/sppm-prof" \
      "$g/caustic" render $S --algo sppm --backend cuda --width 512 --height 512 --photons 262144 --passes 500 \
      -o "$tmp/sppm-prof.png" --quiet ;;
  textures)
    # the copy beside the scene (its paths are relative), removed after
    python3 scripts/untextured.py scenes/textures.xml >scenes/textures-untextured.xml
    for r in $(seq "${ROUNDS:-1}"); do for f in textures textures-untextured; do
      run timeout "$(cap 120)" "$g/caustic" render scenes/$f.xml --backend cuda --algo path --width 1024 --height 1024 \
        --spp "${TEX_SPP:-64}" --quiet --stats-json "$d/$f-$r.json" -o "$d/$f-$r.png"
    done
      for v in ${TEX_DEFS:-}; do
        ( export CAUSTIC_KERNEL_DEFINES=${v//,/ }; run timeout "$(cap 120)" "$g/caustic" render scenes/textures.xml --backend cuda \
          --algo path --width 1024 --height 1024 --spp "${TEX_SPP:-64}" --quiet --stats-json "$d/textures-$v-$r.json" -o "$d/textures-$v-$r.png" )
      done
      for v in ${TEX_UNTEXTURED_DEFS:-}; do
        ( export CAUSTIC_KERNEL_DEFINES=${v//,/ }; run timeout "$(cap 120)" "$g/caustic" render scenes/textures-untextured.xml \
          --backend cuda --algo path --width 1024 --height 1024 --spp "${TEX_SPP:-64}" --quiet \
          --stats-json "$d/textures-untextured-$v-$r.json" -o "$d/textures-untextured-$v-$r.png" )
      done
    done
    rm -f scenes/textures-untextured.xml ;;
  materials)
    # what materials cost: path and sppm on every material against the same scene all diffuse
    python3 scripts/diffuse-only.py scenes/materials.xml >scenes/materials-diffuse.xml
    for r in $(seq "${ROUNDS:-1}"); do for f in materials materials-diffuse; do
      run timeout "$(cap 120)" "$g/caustic" render scenes/$f.xml --backend cuda --algo path --width 1024 --height 1024 \
        --spp "${MAT_SPP:-64}" --quiet --stats-json "$d/$f-path-$r.json" -o "$d/$f-path-$r.png"
      run timeout "$(cap 120)" "$g/caustic" render scenes/$f.xml --backend cuda --algo sppm --width 512 --height 512 \
        --photons 262144 --passes "${MAT_PASSES:-500}" --quiet --stats-json "$d/$f-sppm-$r.json" -o "$d/$f-sppm-$r.png"
    done; done
    rm -f scenes/materials-diffuse.xml ;;
  pathcmp)
    dev=$(nvcl_device); ocl="--backend opencl"; [ -n "$dev" ] && ocl="--backend opencl --device $dev"
    common="--algo path --width 64 --height 64 --spp 16 --seed 0 --quiet"
    for sc in ${PATHCMP_SCENES:-anisotropic cornell-rough cornell-spheres textured-materials}; do
      run timeout "$(cap 150)" "$g/caustic" render scenes/$sc.xml $ocl $common -o "$tmp/$sc-ocl.pfm"
      for v in ${PATHCMP_DEFS:-- CS_RENDER_CAMERA_REGISTERS=0}; do
        ( [ "$v" = - ] || export CAUSTIC_KERNEL_DEFINES=${v//,/ }
          run timeout "$(cap 150)" "$g/caustic" render scenes/$sc.xml --backend cuda $common -o "$tmp/$sc-cuda-$v.pfm" )
        [ -f "$tmp/$sc-ocl.pfm" ] && [ -f "$tmp/$sc-cuda-$v.pfm" ] &&
          echo "$sc, CUDA ($v) against $ocl: $(python3 scripts/row-diff.py "$tmp/$sc-ocl.pfm" "$tmp/$sc-cuda-$v.pfm")" | tee -a "$d/pathcmp.txt" >>"$log"
      done
    done ;;
  nvrtcopts)
    sp=(render $S --algo sppm --width 512 --height 512 --photons 262144 --passes 1000 --quiet)
    first=
    for v in ${NVRTC_VARIANTS:-- --prec-div=false,--prec-sqrt=false --ftz=true --use_fast_math}; do
      n=${v//[^a-z0-9=-]/}; [ "$v" = - ] && n=default
      ( [ "$v" = - ] || export CAUSTIC_NVRTC_OPTIONS=${v//,/ }
        run timeout "$(cap 90)" "$g/caustic" "${sp[@]}" --backend cuda --stats-json "$d/sppm-$n.json" -o "$tmp/sppm-$n.pfm"
        run timeout "$(cap 120)" "$g/caustic" bench tables $S --backend cuda --tables 6 --csv "$d/table6-$n.csv" )
      echo "$n: sppm $(grep -o '"seconds": [0-9.e+-]*' "$d/sppm-$n.json" 2>/dev/null)" >>"$d/nvrtcopts.txt"
      if [ -z "$first" ]; then first=$n; elif [ -f "$tmp/sppm-$n.pfm" ]; then
        echo "$n against $first: $("$g/caustic" compare "$tmp/sppm-$first.pfm" "$tmp/sppm-$n.pfm" 2>&1 | tail -n 2 | tr '\n' ' ')" >>"$d/nvrtcopts.txt"; fi
    done
    dev=$(nvcl_device)
    [ -n "$dev" ] && { run timeout "$(cap 90)" "$g/caustic" "${sp[@]}" --backend opencl --device "$dev" --stats-json "$d/sppm-nvcl.json" -o "$tmp/sppm-nvcl.pfm"
      run timeout "$(cap 120)" "$g/caustic" bench tables $S --backend opencl --device "$dev" --tables 6 --csv "$d/table6-nvcl.csv"
      echo "nvcl: sppm $(grep -o '"seconds": [0-9.e+-]*' "$d/sppm-nvcl.json" 2>/dev/null)" >>"$d/nvrtcopts.txt"; }
    cat "$d/nvrtcopts.txt" >>"$log" ;;
  stages)
    sp=(render $S --algo sppm --width 512 --height 512 --photons 262144 --passes "${SPPM_PASSES:-1000}" --quiet)
    dev=$(nvcl_device)
    first=
    for v in ${STAGE_DEFS:--}; do
      n=${v//[^A-Za-z0-9_=]/}; [ "$v" = - ] && n=default
      [ -n "$first" ] || first=$n
      for be in cuda ${dev:+opencl}; do
        ( [ "$v" = - ] || export CAUSTIC_KERNEL_DEFINES=${v//,/ }
          opts=(--backend "$be"); [ "$be" = opencl ] && opts+=(--device "$dev")
          run timeout "$(cap 120)" "$g/caustic" "${sp[@]}" "${opts[@]}" --stats-json "$d/$be-$n.json" -o "$tmp/$be-$n.pfm"
          run timeout "$(cap 120)" "$g/caustic" "${sp[@]}" "${opts[@]}" --stage-times --stats-json "$d/$be-$n-stages.json" -o "$tmp/$be-$n-st.pfm" )
        { echo "$be $n: $(grep -o '"seconds": [0-9.e+-]*' "$d/$be-$n.json" 2>/dev/null)"
          echo "  $(grep -o '"stage_seconds": {[^}]*}' "$d/$be-$n-stages.json" 2>/dev/null)"
          [ -f "$tmp/$be-$n-st.pfm" ] &&
            echo "  --stage-times against the plain render: $("$g/caustic" compare "$tmp/$be-$n.pfm" "$tmp/$be-$n-st.pfm" 2>&1 | head -n 1)"
          [ "$n" != "$first" ] && [ -f "$tmp/$be-$n.pfm" ] &&
            echo "  against $be $first: $("$g/caustic" compare "$tmp/$be-$first.pfm" "$tmp/$be-$n.pfm" 2>&1 | head -n 2 | tr '\n' ' ')"
        } >>"$d/stages.txt"
      done
    done
    cat "$d/stages.txt" >>"$log" ;;
  bigmesh)
    python3 scripts/make-big-mesh.py "$tmp/big" >>"$log" 2>&1 || echo "bigmesh: scripts/make-big-mesh.py failed (above): skipped" >>"$log"
    [ -f "$tmp/big/big.xml" ] && { t0=$(date +%s.%N); run timeout "$(cap 120)" "$g/caustic" info "$tmp/big/big.xml"
      echo "bigmesh: caustic info took $(awk "BEGIN {print $(date +%s.%N) - $t0}") s on $(nproc) cores" >>"$log"
      run timeout "$(cap 200)" "$g/caustic" render "$tmp/big/big.xml" --backend cuda --width 1024 --height 1024 --spp 16 \
        --stats-json "$d/big-render.json" -o "$d/big.png"; } ;;
  esac
  echo "$step done at $SECONDS s" | tee -a "$log"
  pack
done
date -u >>"$log"
step_refs=()
pack
grep -v '^\$ \|^(exit' "$log" | tail -c 9000
