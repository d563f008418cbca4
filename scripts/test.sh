#!/usr/bin/env bash
# Builds with every optional part forced on (CUDA backend, preview window, caustic-mpi), so a missing
# dependency fails the build instead of dropping tests, and runs the whole test suite on PoCL.
# GPU-only tests print SKIP: and count as skipped where no GPU is present.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh -DCAUSTIC_CUDA=ON -DCAUSTIC_GUI=ON -DCAUSTIC_MPI=ON
# a fresh PoCL kernel cache unless the caller chose one: never a stale kernel from an earlier run
export POCL_CACHE_DIR="${POCL_CACHE_DIR:-$(mktemp -d)}"
cd build
# one label per core: PoCL compiles a kernel on one thread, so two labels compiling overlap
# (docs/benchmarks.md, "Test suite time")
ctest --output-on-failure -j "$(nproc)" "$@"
