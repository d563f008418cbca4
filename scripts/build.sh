#!/usr/bin/env bash
# Configures and builds caustic into build/ (Release). Extra arguments go to cmake;
# BUILD_TARGETS="caustic caustic-view" builds those targets alone (caustic-view where the preview
# is configured), not the tests.
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release "$@" >/dev/null
targets=()
for t in ${BUILD_TARGETS:-}; do
  if [ "$t" = caustic-view ] && ! cmake --build build --target help | grep -q "caustic-view"; then continue; fi
  targets+=(--target "$t")
done
cmake --build build -j "$(nproc)" "${targets[@]}"
