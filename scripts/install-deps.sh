#!/usr/bin/env bash
# Installs the Debian 12 packages caustic builds and tests with. Idempotent; uses sudo when not root.
set -euo pipefail
packages=(
  build-essential cmake pkg-config git
  ocl-icd-opencl-dev opencl-headers pocl-opencl-icd clinfo
  libglm-dev libtinyobjloader-dev libpugixml-dev libstb-dev libtinyexr-dev
  catch2 libcli11-dev zlib1g-dev
  libglfw3-dev libepoxy-dev xvfb xauth libgl1-mesa-dri xdotool
  libopenmpi-dev openmpi-bin
  gnuplot-nox python3-pip
)
# --fuzz: also clang, for the libFuzzer targets (scripts/fuzz.sh); --nvrtc: NVRTC from PyPI even
# where the system has one
fuzz=0 force_nvrtc=0
for a in "$@"; do
  case "$a" in
    --fuzz) fuzz=1 ;;
    --nvrtc) force_nvrtc=1 ;;
  esac
done
if [ $fuzz = 1 ]; then packages+=(clang libclang-rt-14-dev); fi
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

# NVRTC, for the CUDA backend's kernel builds and the nvrtc tests, on machines without a CUDA
# toolkit: NVIDIA's wheel from PyPI, installed into build/nvrtc (the loader's last place to look,
# after CAUSTIC_NVRTC and the system's libnvrtc). It is proprietary: never committed or shipped.
cd "$(dirname "$0")/.."
have_nvrtc() {  # a libnvrtc that exists (the loader's cache may name files that are gone)
  for f in $(ldconfig -p 2>/dev/null | awk '/libnvrtc\.so\.1[23] / {print $NF}') /usr/local/cuda/lib64/libnvrtc.so.1[23]; do
    [ -e "$f" ] && return 0
  done
  return 1
}
if [ -e build/nvrtc/nvidia/cu13/lib/libnvrtc.so.13 ]; then
  echo "install-deps: NVRTC wheel present in build/nvrtc"
elif [ $force_nvrtc = 1 ] || ! have_nvrtc; then
  echo "install-deps: installing NVRTC from PyPI into build/nvrtc"
  mkdir -p build
  /usr/bin/python3 -m pip install --quiet --disable-pip-version-check --target build/nvrtc "nvidia-cuda-nvrtc==13.0.*"
else
  echo "install-deps: NVRTC found on the system"
fi
