#!/usr/bin/env bash
# Fuzzes a scene loader with libFuzzer for a bounded time: bash scripts/fuzz.sh xml|obj|ply|serialized [SECONDS]
# (default 60). Needs clang (scripts/install-deps.sh --fuzz installs it). The corpus grows in
# build-fuzz/corpus-KIND, seeded from tests/fuzz/corpus/KIND; a crash leaves crash-* files in
# build-fuzz/: copy each into tests/data/fuzz/ and the badinput tests load it ever after.
set -euo pipefail
cd "$(dirname "$0")/.."
kind=${1:?xml, obj, ply or serialized}
seconds=${2:-60}
cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=Release -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
  -DCAUSTIC_FUZZ=ON -DCAUSTIC_CUDA=OFF -DCAUSTIC_GUI=OFF -DCAUSTIC_TESTS=OFF >/dev/null
cmake --build build-fuzz --target fuzz_$kind -j "$(nproc)"
mkdir -p build-fuzz/corpus-$kind
cd build-fuzz
./tests/fuzz/fuzz_$kind -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=65536 corpus-$kind ../tests/fuzz/corpus/$kind
