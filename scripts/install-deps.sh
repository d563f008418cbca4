#!/usr/bin/env bash
# Installs the Debian 12 packages caustic builds and tests with. Idempotent; uses sudo when not root.
set -euo pipefail
packages=(
  build-essential cmake pkg-config git
  ocl-icd-opencl-dev opencl-headers pocl-opencl-icd clinfo
  libglm-dev libtinyobjloader-dev libpugixml-dev libstb-dev libtinyexr-dev
  catch2 libcli11-dev
  libglfw3-dev libepoxy-dev xvfb xauth libgl1-mesa-dri xdotool
  gnuplot-nox
)
# --fuzz: also clang, for the libFuzzer targets (scripts/fuzz.sh)
if [ "${1:-}" = "--fuzz" ]; then packages+=(clang libclang-rt-14-dev); fi
sudo=""
if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "install-deps: installing ${missing[*]}"
  $sudo apt-get update -q
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -q --no-install-recommends "${missing[@]}"
else
  echo "install-deps: all packages present"
fi
