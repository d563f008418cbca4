# gpu-env.sh - sourced by the scripts that run on the GPU machine (gpu-bench.sh, gpu-photon.sh):
# the build in build-gpu/ with its Debian-only libraries, fresh kernel caches, NVIDIA's OpenCL
# ICD registered, and run() appending each command and its exit status to $log. Needs $out.
mkdir -p "$out"
root=$PWD
b=$root/build-gpu
export LD_LIBRARY_PATH=$b/lib:${LD_LIBRARY_PATH:-}
export CAUSTIC_SOURCE_DIR=$root CAUSTIC_BINARY=$b/caustic
export XDG_CACHE_HOME=$(mktemp -d) POCL_CACHE_DIR=$(mktemp -d)
mkdir -p /etc/OpenCL/vendors && echo libnvidia-opencl.so.1 > /etc/OpenCL/vendors/nvidia.icd
log=$out/log.txt
run() { echo "\$ $*" >>"$log"; "$@" >>"$log" 2>&1; echo "(exit $?)" >>"$log"; }
