#!/usr/bin/env bash
# Builds and runs the whole suite as on a Debian machine without a CUDA toolkit: /usr/local/cuda-*
# is hidden in a private mount namespace (needs root and unshare), NVRTC comes from the PyPI wheel
# that scripts/install-deps.sh puts into the build folder. usage: scripts/test-without-cuda-toolkit.sh [BUILD_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-/tmp/caustic-no-toolkit}
exec unshare -m bash -euo pipefail -c '
for d in /usr/local/cuda-*; do [ -d "$d" ] && mount -t tmpfs none "$d"; done
bash scripts/install-deps.sh --nvrtc >/dev/null
cmake -S . -B "'"$out"'" -DCAUSTIC_CUDA=ON -DCAUSTIC_GUI=ON >/dev/null
cmake --build "'"$out"'" -j "$(nproc)" >/dev/null
rm -rf "'"$out"'/nvrtc" && cp -r build/nvrtc "'"$out"'/nvrtc"
cd "'"$out"'" && POCL_CACHE_DIR="$(mktemp -d)" ctest --output-on-failure
'
