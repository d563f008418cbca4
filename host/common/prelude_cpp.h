// prelude_cpp.h - the kernel vocabulary of cl/ for plain host C++, so tests (and host code that
// must agree with the device bit for bit, such as the feature mask and the RNG) can include the
// same cl/ headers. float3 here is 12 bytes, like CUDA's; only float4 is shared in memory.
#pragma once
#include <cmath>
#include <cstdint>
#include <cstring>

#define CS_HOST 1
#define CS_KERNEL inline void  // a header with kernels may be included by several host files
#define CS_GLOBAL
#define CS_CONSTANT
#define CS_INLINE static inline
#define CS_ALWAYS_INLINE static inline
#define cs_box_min(a, b) ((a) < (b) ? (a) : (b)) /* the slab test's (cl/prelude_opencl.h) */
#define cs_box_max(a, b) ((a) > (b) ? (a) : (b))
#define CS_OUT_OF_LINE static inline /* a large function of several call sites: kept out of line on CUDA (its prelude) */
#define CS_MAX_REGISTERS(n) /* a register cap on CUDA alone (its prelude) */
#define CS_NO_UNROLL /* a loop the device compilers must not unroll (one copy of its body) */
#define CS_UNROLL /* a loop of a constant count the device compilers unroll whole */

struct float3 { float x, y, z; };
struct alignas(16) float4 { float x, y, z, w; };
struct alignas(8) uint2 { uint32_t x, y; };
struct alignas(16) uint4 { uint32_t x, y, z, w; };

#define MAKE_FLOAT3(a, b, c) (float3{(float)(a), (float)(b), (float)(c)})
#define MAKE_FLOAT4(a, b, c, d) (float4{(float)(a), (float)(b), (float)(c), (float)(d)})

inline float cs_as_float(uint32_t x) { float f; std::memcpy(&f, &x, 4); return f; }
inline float cs_as_float(int32_t x) { float f; std::memcpy(&f, &x, 4); return f; }
inline uint32_t cs_as_uint(float f) { uint32_t x; std::memcpy(&x, &f, 4); return x; }
inline int32_t cs_as_int(float f) { int32_t x; std::memcpy(&x, &f, 4); return x; }
#define cs_nextafter(x, y) std::nextafter((float)(x), (float)(y))
// volatile keeps the compiler from contracting a*b - c*d into an fma, as on the device
inline float cs_fmul_rn(float a, float b) { volatile float p = a * b; return p; }
// host code calls the kernels' helpers from one thread: plain read-modify-write
inline uint32_t cs_atomic_add_u32(uint32_t* p, uint32_t v) { uint32_t o = *p; *p = o + v; return o; }
inline uint32_t cs_atomic_inc_u32(uint32_t* p) { return cs_atomic_add_u32(p, 1u); }
inline uint32_t cs_atomic_max_u32(uint32_t* p, uint32_t v) { uint32_t o = *p; if (v > o) *p = v; return o; }
inline void cs_atomic_add_u64(uint64_t* p, uint64_t v) { *p += v; }
#define CS_HAS_FP64 1
// The work-item vocabulary, so that host code can include a header that holds kernels (a kernel
// is a plain function here, as if run by one work-item of a group of one: the tests call the
// helpers, not the kernels). Every cl/ header compiles alone through this prelude (tested).
#define CS_SHARED static
#define CS_LOCAL
inline uint32_t cs_global_id() { return 0; }
inline uint32_t cs_local_id() { return 0; }
inline uint32_t cs_local_size() { return 1; }
inline void cs_barrier() {}
inline uint32_t cs_local_cmpxchg_u32(uint32_t* p, uint32_t cmp, uint32_t v) { uint32_t o = *p; if (o == cmp) *p = v; return o; }
inline uint32_t cs_local_add_u32(uint32_t* p, uint32_t v) { uint32_t o = *p; *p = o + v; return o; }
inline void cs_local_add_u64(uint64_t* p, uint64_t v) { *p += v; }

inline float3 operator+(float3 a, float3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline float3 operator-(float3 a, float3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline float3 operator*(float3 a, float3 b) { return {a.x * b.x, a.y * b.y, a.z * b.z}; }
inline float3 operator/(float3 a, float3 b) { return {a.x / b.x, a.y / b.y, a.z / b.z}; }
inline float3 operator*(float3 a, float s) { return {a.x * s, a.y * s, a.z * s}; }
inline float3 operator*(float s, float3 a) { return {a.x * s, a.y * s, a.z * s}; }
inline float3 operator/(float3 a, float s) { return {a.x / s, a.y / s, a.z / s}; }
inline float3 operator-(float3 a) { return {-a.x, -a.y, -a.z}; }
inline float3& operator+=(float3& a, float3 b) { a = a + b; return a; }
inline float3& operator*=(float3& a, float3 b) { a = a * b; return a; }
inline float3& operator*=(float3& a, float s) { a = a * s; return a; }
inline float dot(float3 a, float3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline float3 cross(float3 a, float3 b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
inline float length(float3 a) { return std::sqrt(dot(a, a)); }
inline float3 normalize(float3 a) { return a * (1.0f / length(a)); }
inline float3 fabs(float3 a) { return {std::fabs(a.x), std::fabs(a.y), std::fabs(a.z)}; }
inline float3 fmin(float3 a, float3 b) { return {std::fmin(a.x, b.x), std::fmin(a.y, b.y), std::fmin(a.z, b.z)}; }
inline float3 fmax(float3 a, float3 b) { return {std::fmax(a.x, b.x), std::fmax(a.y, b.y), std::fmax(a.z, b.z)}; }
using std::sqrt; using std::fabs; using std::floor; using std::ceil; using std::exp; using std::abs; using std::cos; using std::sin; using std::acos; using std::asin; using std::atan2; using std::fmin; using std::fmax;
