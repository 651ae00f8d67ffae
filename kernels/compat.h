/* compat.h: the one file that knows whether it is compiled as OpenCL C or as C++.
 *
 * Every header in kernels/ is written in the common subset of OpenCL C 1.2 and C++17 that this header
 * makes possible: address-space and inline qualifiers, vector constructors, reinterpreting casts, and (for
 * C++) the float3/float4 vector types with the OpenCL operators and built-ins the kernels use. A float3 is
 * 16 bytes on both sides, as OpenCL C requires. */
#ifndef RAYTREE_COMPAT_H
#define RAYTREE_COMPAT_H

#ifdef __OPENCL_C_VERSION__

#define GLOBAL __global
#define INLINE inline
/* For the functions run per light sample: LLVM (PoCL) otherwise calls them out of line, passing the shading
 * structs by value through the stack on every call (shade.h: light_shadow_ray). */
#define INLINE_ALWAYS inline __attribute__((always_inline))
#define make_float3(x, y, z) ((float3)((x), (y), (z)))
#define make_float4(x, y, z, w) ((float4)((x), (y), (z), (w)))
#define to_float3(v) ((v).xyz)
#define RT_INFINITY INFINITY
#define RT_STATIC_ASSERT(cond, msg)
/* The --stats counters (types.h: COUNTER_*): global atomics, compiled in only when a render asks for them
 * (-DRT_COUNT_RAYS: RenderOptions::count_rays). Each work-group counts into its own copy of the set (types.h:
 * COUNTER_COPIES): with one copy, every work-item of a stage contended for one cache line, and counting tripled
 * shade_surface's time on PoCL. */
#ifdef RT_COUNT_RAYS
#define COUNTER_AT_(counters, k) (&(counters)[(get_group_id(0) % COUNTER_COPIES) * COUNTER_STRIDE + (k)])
#define COUNT(counters, k) atomic_inc(COUNTER_AT_(counters, k))
#define COUNT_ADD(counters, k, n) atomic_add(COUNTER_AT_(counters, k), (n))
#define COUNT_MAX(counters, k, n) atomic_max(COUNTER_AT_(counters, k), (n))
#else
#define COUNT(counters, k) ((void)(counters))
#define COUNT_ADD(counters, k, n) ((void)(counters), (void)(n))
#define COUNT_MAX(counters, k, n) ((void)(counters), (void)(n))
#endif
#define RT_UINT_ENUM enum /* OpenCL C: int constants, converted where they meet a uint */
#define HOST_ONLY(...)    /* what only the host has (C++): kernels/bvh.h's host traversal */

/* The real-type switch: intersection and traversal compute in `real`, float unless the program is built
 * with -DRT_DOUBLE (raytree cast --precision double, on devices with cl_khr_fp64). Stored data stays float. */
#ifdef RT_DOUBLE
#pragma OPENCL EXTENSION cl_khr_fp64 : enable
typedef double real;
typedef double3 real3;
typedef double4 real4;
#define to_real3(v) convert_double3((v).xyz)
#define to_real4(v) convert_double4(v)
#define splat_real4(x) ((double4)(x))
#define make_real3(x, y, z) ((double3)((x), (y), (z)))
#define real3_to_float3(v) convert_float3(v)
#else
typedef float real;
typedef float3 real3;
typedef float4 real4;
#define to_real3(v) ((v).xyz)
#define to_real4(v) (v)
#define splat_real4(x) ((float4)(x))
#define make_real3(x, y, z) ((float3)((x), (y), (z)))
#define real3_to_float3(v) (v)
#endif

#else /* C++ */

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstring>

#define GLOBAL
#define INLINE inline
#define INLINE_ALWAYS inline /* the host compiler inlines them as it is */
#define RT_INFINITY INFINITY
#define RT_STATIC_ASSERT(cond, msg) static_assert(cond, msg)
#define COUNT(counters, k) (++(counters)[k]) /* C++ callers pass a per-thread array */
#define COUNT_ADD(counters, k, n) ((counters)[k] += (n))
#define COUNT_MAX(counters, k, n) ((counters)[k] = std::max((counters)[k], (uint)(n)))
/* The constants of types.h's kind tables: uint, as in OpenCL C they convert to where they meet one. */
#define RT_UINT_ENUM enum : uint
#define HOST_ONLY(...) __VA_ARGS__

typedef uint32_t uint;
typedef uint16_t ushort;
typedef uint8_t uchar;

struct alignas(16) float4 {
  float x, y, z, w;
};
struct alignas(16) float3 {
  float x, y, z, pad_;
};
struct alignas(16) uint4 {
  uint x, y, z, w;
};

inline float3 make_float3(float x, float y, float z) { return float3{x, y, z, 0.0f}; }
/* The host computes in float: `real` is the kernels' real-type switch (see the OpenCL branch). */
typedef float real;
typedef float3 real3;
inline float3 make_real3(float x, float y, float z) { return make_float3(x, y, z); }
inline float4 make_float4(float x, float y, float z, float w) { return float4{x, y, z, w}; }
inline float3 to_float3(float4 v) { return float3{v.x, v.y, v.z, 0.0f}; }
inline float3 to_real3(float4 v) { return to_float3(v); }
inline float3 real3_to_float3(float3 v) { return v; }
typedef float4 real4;
inline float4 to_real4(float4 v) { return v; }
inline float4 splat_real4(float x) { return float4{x, x, x, x}; }

inline float3 operator+(float3 a, float3 b) { return make_float3(a.x + b.x, a.y + b.y, a.z + b.z); }
inline float3 operator-(float3 a, float3 b) { return make_float3(a.x - b.x, a.y - b.y, a.z - b.z); }
inline float3 operator*(float3 a, float3 b) { return make_float3(a.x * b.x, a.y * b.y, a.z * b.z); }
inline float3 operator/(float3 a, float3 b) { return make_float3(a.x / b.x, a.y / b.y, a.z / b.z); }
inline float3 operator*(float3 a, float s) { return make_float3(a.x * s, a.y * s, a.z * s); }
inline float3 operator*(float s, float3 a) { return a * s; }
inline float3 operator/(float3 a, float s) { return make_float3(a.x / s, a.y / s, a.z / s); }
inline float3 operator/(float s, float3 a) { return make_float3(s / a.x, s / a.y, s / a.z); }
inline float3 operator-(float3 a) { return make_float3(-a.x, -a.y, -a.z); }
inline float3& operator+=(float3& a, float3 b) { return a = a + b; }
inline float3& operator*=(float3& a, float3 b) { return a = a * b; }

inline float4 operator+(float4 a, float4 b) { return make_float4(a.x + b.x, a.y + b.y, a.z + b.z, a.w + b.w); }
inline float4 operator*(float4 a, float s) { return make_float4(a.x * s, a.y * s, a.z * s, a.w * s); }
inline float4 operator-(float4 a, float4 b) { return make_float4(a.x - b.x, a.y - b.y, a.z - b.z, a.w - b.w); }
inline float4 operator*(float4 a, float4 b) { return make_float4(a.x * b.x, a.y * b.y, a.z * b.z, a.w * b.w); }

inline float dot(float3 a, float3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline float3 cross(float3 a, float3 b) {
  return make_float3(a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x);
}
inline float length(float3 a) { return std::sqrt(dot(a, a)); }
inline float3 normalize(float3 a) { return a * (1.0f / length(a)); }
inline float3 fmin(float3 a, float3 b) {
  return make_float3(std::fmin(a.x, b.x), std::fmin(a.y, b.y), std::fmin(a.z, b.z));
}
inline float3 fmax(float3 a, float3 b) {
  return make_float3(std::fmax(a.x, b.x), std::fmax(a.y, b.y), std::fmax(a.z, b.z));
}
inline float4 fmin(float4 a, float4 b) {
  return make_float4(std::fmin(a.x, b.x), std::fmin(a.y, b.y), std::fmin(a.z, b.z), std::fmin(a.w, b.w));
}
inline float4 fmax(float4 a, float4 b) {
  return make_float4(std::fmax(a.x, b.x), std::fmax(a.y, b.y), std::fmax(a.z, b.z), std::fmax(a.w, b.w));
}
/* Eight lanes, as OpenCL C's float8 (kernels/bvh.h tests a node's eight child boxes in them): the operations it
 * uses, lane by lane. */
struct float8 {
  float s[8];
};
inline float8 splat8(float x) {
  float8 r;
  for (int i = 0; i < 8; ++i) r.s[i] = x;
  return r;
}
#define RT_FLOAT8_OP_(name, expr)              \
  inline float8 name(float8 a, float8 b) {     \
    float8 r;                                  \
    for (int i = 0; i < 8; ++i) r.s[i] = expr; \
    return r;                                  \
  }
RT_FLOAT8_OP_(operator-, a.s[i] - b.s[i])
RT_FLOAT8_OP_(operator*, a.s[i] * b.s[i])
RT_FLOAT8_OP_(fmin, std::fmin(a.s[i], b.s[i]))
RT_FLOAT8_OP_(fmax, std::fmax(a.s[i], b.s[i]))
#undef RT_FLOAT8_OP_
inline float3 sqrt(float3 a) { return make_float3(std::sqrt(a.x), std::sqrt(a.y), std::sqrt(a.z)); }
inline float3 fabs(float3 a) { return make_float3(std::fabs(a.x), std::fabs(a.y), std::fabs(a.z)); }
inline float3 exp(float3 a) { return make_float3(std::exp(a.x), std::exp(a.y), std::exp(a.z)); }
#define M_PI_F 3.14159265358979323846f
using std::asin;
using std::atan2;
using std::cos;
using std::exp2;
using std::fabs;
using std::floor;
using std::fmax;
using std::fmin;
using std::log2;
using std::max;
using std::min;
using std::nextafter;
using std::pow;
using std::sin;
using std::sqrt;
inline float cospi(float x) { return std::cos(M_PI_F * x); }
inline float sinpi(float x) { return std::sin(M_PI_F * x); }
inline float clamp(float x, float lo, float hi) { return std::fmin(std::fmax(x, lo), hi); }
inline float mix(float a, float b, float t) { return a + (b - a) * t; }
inline bool signbit(float x) { return std::signbit(x); }
inline float sign(float x) { return x > 0.0f ? 1.0f : (x < 0.0f ? -1.0f : 0.0f); }
inline int as_int(float f) {
  int i;
  std::memcpy(&i, &f, 4);
  return i;
}
inline uint as_uint(float f) {
  uint i;
  std::memcpy(&i, &f, 4);
  return i;
}
inline float as_float(int i) {
  float f;
  std::memcpy(&f, &i, 4);
  return f;
}
inline float as_float(uint i) {
  float f;
  std::memcpy(&f, &i, 4);
  return f;
}
inline int isfinite3(float3 v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

#endif /* __OPENCL_C_VERSION__ */

#ifdef __OPENCL_C_VERSION__
INLINE int isfinite3(float3 v) { return isfinite(v.x) && isfinite(v.y) && isfinite(v.z); }
#ifdef RT_DOUBLE
INLINE int isfinite_r3(real3 v) { return isfinite(v.x) && isfinite(v.y) && isfinite(v.z); }
#else
#define isfinite_r3 isfinite3
#endif
#else
#define isfinite_r3 isfinite3
#endif

#endif /* RAYTREE_COMPAT_H */
