/* prelude_opencl.h - the common kernel vocabulary, spelled for OpenCL C 1.2.
   Every file in cl/ is written against these names only; cuda/prelude_cuda.h and
   host/common/prelude_cpp.h spell the same names for CUDA (NVRTC) and for host C++. */
#ifndef CS_PRELUDE_OPENCL_H
#define CS_PRELUDE_OPENCL_H

#define CS_OPENCL 1
#define CS_KERNEL __kernel void
#define CS_GLOBAL __global
#define CS_CONSTANT __constant
#define CS_INLINE static inline
/* the hot small functions (the traversal's steps and primitive tests, the hit's surface, light
   sampling, the BSDF's sample): inlined whatever the compiler's budget. PoCL's LLVM left them out
   of line, their Ray, Material and SceneInfo arguments copied at every call; inlined, the path
   tracer runs 1.24x as fast on PoCL for the same image and compile time (docs/benchmarks.md) */
#define CS_ALWAYS_INLINE static inline __attribute__((always_inline))
/* the slab test's min and max of numbers that are never NaN (cl/intersect.h; macros: arguments
   are evaluated twice): on x86 a compare and a select, one vminps, where IEEE fmin costs a NaN
   check and a blend besides; fmin and fmax elsewhere (one instruction on GPUs and on AArch64) */
#if defined(__x86_64__) || defined(__i386__)
#define cs_box_min(a, b) ((a) < (b) ? (a) : (b))
#define cs_box_max(a, b) ((a) > (b) ? (a) : (b))
#else
#define cs_box_min(a, b) fmin(a, b)
#define cs_box_max(a, b) fmax(a, b)
#endif
#define CS_OUT_OF_LINE static inline /* a large function of several call sites: kept out of line on CUDA (its prelude) */
#define CS_MAX_REGISTERS(n) /* a register cap on CUDA alone (its prelude) */
#define CS_NO_UNROLL _Pragma("unroll 1") /* a loop kept rolled: one copy of its body */
#define CS_UNROLL _Pragma("unroll") /* a loop of a constant count unrolled whole (its arrays in registers) */

typedef uint uint32_t;
typedef int int32_t;
typedef ulong uint64_t;
typedef long int64_t;

#define MAKE_FLOAT3(a, b, c) ((float3)((a), (b), (c)))
#define MAKE_FLOAT4(a, b, c, d) ((float4)((a), (b), (c), (d)))

#define cs_global_id() ((uint32_t)get_global_id(0))
#define cs_as_float(x) as_float(x)
#define cs_as_uint(x) as_uint(x)
#define cs_as_int(x) as_int(x)
#define cs_nextafter(x, y) nextafter((x), (y))
/* No contraction into fused multiply-add: the watertight triangle test relies on a*b - c*d
   being exactly antisymmetric (CUDA gets the same through __fmul_rn in cs_fmul_rn). */
#pragma OPENCL FP_CONTRACT OFF
#define cs_fmul_rn(a, b) ((a) * (b))
#define cs_atomic_add_u32(p, v) atomic_add((volatile __global uint *)(p), (v))
#define cs_atomic_inc_u32(p) atomic_inc((volatile __global uint *)(p))
#define cs_atomic_max_u32(p, v) atomic_max((volatile __global uint *)(p), (v))
/* 64-bit integer atomics (fixed-point sums): PoCL and NVIDIA both offer the extension */
#pragma OPENCL EXTENSION cl_khr_int64_base_atomics : enable
#define cs_atomic_add_u64(p, v) atom_add((volatile __global ulong *)(p), (ulong)(v))
/* a work-group's shared memory: CS_SHARED declares an array at kernel scope, CS_LOCAL qualifies a
   pointer to it; the work-group's barrier and its atomics */
#define CS_SHARED __local
#define CS_LOCAL __local
#define cs_local_id() ((uint32_t)get_local_id(0))
#define cs_local_size() ((uint32_t)get_local_size(0))
#define cs_barrier() barrier(CLK_LOCAL_MEM_FENCE)
#define cs_local_cmpxchg_u32(p, cmp, v) atomic_cmpxchg((volatile __local uint *)(p), (cmp), (v))
#define cs_local_add_u32(p, v) atomic_add((volatile __local uint *)(p), (v))
#define cs_local_add_u64(p, v) atom_add((volatile __local ulong *)(p), (ulong)(v))
/* doubles for the device film where the device has them (host/render/device_film.cpp falls back
   to folding on the host otherwise) */
#ifdef cl_khr_fp64
#pragma OPENCL EXTENSION cl_khr_fp64 : enable
#define CS_HAS_FP64 1
#else
#define CS_HAS_FP64 0
#endif

#endif
