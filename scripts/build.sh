#!/usr/bin/env bash
# Configures and builds caustic into build/ (Release). Extra arguments go to cmake;
# BUILD_TARGETS="caustic caustic-view" builds those targets alone (caustic-view where the preview
# is configured), not the tests.
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release "$@" >/dev/null
targets=()
known=$(cmake --build build --target help)
for t in ${BUILD_TARGETS:-}; do
  case "$known" in *" $t"*) targets+=(--target "$t") ;; esac  # caustic-view only where it is configured
done
cmake --build build -j "$(nproc)" "${targets[@]}"
