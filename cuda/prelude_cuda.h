/* prelude_cuda.h - the common kernel vocabulary of cl/, spelled for CUDA C++ through NVRTC
   (compiled with --device-as-default-execution-space, so plain functions are device code).
   NVRTC has no system headers: the fixed-width types are defined here. Vector operators that
   OpenCL C has built in are supplied as overloads; this file is the only place they live. */
#ifndef CS_PRELUDE_CUDA_H
#define CS_PRELUDE_CUDA_H

#define CS_CUDA 1
#define CS_KERNEL extern "C" __global__ void
#define CS_GLOBAL
#define CS_CONSTANT __constant__
#define CS_INLINE static __forceinline__
#define CS_ALWAYS_INLINE static __forceinline__
#define cs_box_min(a, b) fminf(a, b) /* the slab test's (cl/prelude_opencl.h) */
#define cs_box_max(a, b) fmaxf(a, b)
#define CS_OUT_OF_LINE static __noinline__ /* a large function of several call sites: one copy (the instruction cache) */
/* a kernel whose threads get at most n registers each (more of them fit an SM) */
#define CS_MAX_REGISTERS(n) __maxnreg__(n)
#define CS_NO_UNROLL _Pragma("unroll 1") /* a loop kept rolled: one copy of its body */
#define CS_UNROLL _Pragma("unroll") /* a loop of a constant count unrolled whole (its arrays in registers) */

typedef unsigned int uint32_t;
typedef int int32_t;
typedef unsigned long long uint64_t;
typedef long long int64_t;
typedef unsigned int uint;

#define MAKE_FLOAT3(a, b, c) make_float3((a), (b), (c))
#define MAKE_FLOAT4(a, b, c, d) make_float4((a), (b), (c), (d))

#define cs_global_id() ((uint32_t)(blockIdx.x * blockDim.x + threadIdx.x))
#define cs_as_float(x) __uint_as_float((uint32_t)(x))
#define cs_as_uint(x) __float_as_uint(x)
#define cs_as_int(x) __float_as_int(x)
#define cs_nextafter(x, y) nextafterf((x), (y))
#define cs_fmul_rn(a, b) __fmul_rn((a), (b))
#define cs_atomic_add_u32(p, v) atomicAdd((p), (v))
#define cs_atomic_inc_u32(p) atomicAdd((p), 1u)
#define cs_atomic_max_u32(p, v) atomicMax((unsigned int *)(p), (v))
#define cs_atomic_add_u64(p, v) atomicAdd((unsigned long long *)(p), (unsigned long long)(v))
#define CS_SHARED __shared__
#define CS_LOCAL
#define cs_local_id() ((uint32_t)threadIdx.x)
#define cs_local_size() ((uint32_t)blockDim.x)
#define cs_barrier() __syncthreads()
#define cs_local_cmpxchg_u32(p, cmp, v) atomicCAS((unsigned int *)(p), (cmp), (v))
#define cs_local_add_u32(p, v) atomicAdd((unsigned int *)(p), (v))
#define cs_local_add_u64(p, v) atomicAdd((unsigned long long *)(p), (unsigned long long)(v))
#define CS_HAS_FP64 1

/* float3 arithmetic as OpenCL C defines it */
static __forceinline__ float3 operator+(float3 a, float3 b) { return make_float3(a.x + b.x, a.y + b.y, a.z + b.z); }
static __forceinline__ float3 operator-(float3 a, float3 b) { return make_float3(a.x - b.x, a.y - b.y, a.z - b.z); }
static __forceinline__ float3 operator*(float3 a, float3 b) { return make_float3(a.x * b.x, a.y * b.y, a.z * b.z); }
static __forceinline__ float3 operator/(float3 a, float3 b) { return make_float3(a.x / b.x, a.y / b.y, a.z / b.z); }
static __forceinline__ float3 operator*(float3 a, float s) { return make_float3(a.x * s, a.y * s, a.z * s); }
static __forceinline__ float3 operator*(float s, float3 a) { return make_float3(a.x * s, a.y * s, a.z * s); }
static __forceinline__ float3 operator/(float3 a, float s) { return make_float3(a.x / s, a.y / s, a.z / s); }
static __forceinline__ float3 operator-(float3 a) { return make_float3(-a.x, -a.y, -a.z); }
static __forceinline__ float3& operator+=(float3& a, float3 b) { a = a + b; return a; }
static __forceinline__ float3& operator*=(float3& a, float3 b) { a = a * b; return a; }
static __forceinline__ float3& operator*=(float3& a, float s) { a = a * s; return a; }
static __forceinline__ float dot(float3 a, float3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
static __forceinline__ float3 cross(float3 a, float3 b) {
    return make_float3(a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x);
}
static __forceinline__ float length(float3 a) { return sqrtf(dot(a, a)); }
static __forceinline__ float3 normalize(float3 a) { return a * rsqrtf(dot(a, a)); }
static __forceinline__ float3 fabs(float3 a) { return make_float3(fabsf(a.x), fabsf(a.y), fabsf(a.z)); }
static __forceinline__ float3 fmin(float3 a, float3 b) { return make_float3(fminf(a.x, b.x), fminf(a.y, b.y), fminf(a.z, b.z)); }
static __forceinline__ float3 fmax(float3 a, float3 b) { return make_float3(fmaxf(a.x, b.x), fmaxf(a.y, b.y), fmaxf(a.z, b.z)); }

#endif
