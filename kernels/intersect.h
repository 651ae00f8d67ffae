/* intersect.h: ray/primitive tests shared by the kernels, the Embree path (spheres, planes) and the tests.
 *
 * - ray_triangle: watertight (Woop, Benthin & Wald, JCGT 2013): no ray passes between two triangles that
 *   share an edge. Floating-point contraction is off in every kernel (program_loader), so a device's FMA
 *   cannot change the edge tests.
 * - ray_sphere: the numerically stable form of Haines et al., Ray Tracing Gems ch. 7.
 * - ray_box: slab test that never produces NaN (zero direction components become +-1e-20) and widens the
 *   far distance by 1 + 2 gamma(3) as in Ize 2013, so it never culls a box that a ray touches.
 * - offset_ray: moves a secondary ray's origin off its surface by a few ulps at any scale
 *   (Waechter & Binder, Ray Tracing Gems ch. 6).
 * Each test reports hits with tmin <= t <= tmax (Embree's convention and `raytree cast`'s). */
#ifndef RAYTREE_INTERSECT_H
#define RAYTREE_INTERSECT_H

#include "types.h"

/* Intersection computes in `real` (compat.h), so the same source builds as float32 or float64. */

INLINE real comp3(real3 v, int k) { return k == 0 ? v.x : (k == 1 ? v.y : v.z); }

#ifdef RT_NAIVE_INTERSECT
/* Moeller-Trumbore: NOT watertight. Built only with -DRT_NAIVE_INTERSECT, an opt-in of `raytree cast
 * --intersect naive` for the speed-against-error report (bench/robustness_report.cpp). */
INLINE int ray_triangle(real3 o, real3 d, real tmin, real tmax, real3 p0, real3 p1, real3 p2, real* t, real* u,
                        real* v) {
  real3 e1 = p1 - p0, e2 = p2 - p0, pv = cross(d, e2);
  real det = dot(e1, pv);
  if (det == (real)0) return 0;
  real inv = (real)1 / det;
  real3 tv = o - p0;
  real uu = dot(tv, pv) * inv;
  if (uu < (real)0 || uu > (real)1) return 0;
  real3 qv = cross(tv, e1);
  real vv = dot(d, qv) * inv;
  if (vv < (real)0 || uu + vv > (real)1) return 0;
  real tt = dot(e2, qv) * inv;
  if (!(tt >= tmin && tt <= tmax)) return 0;
  *t = tt;
  *u = uu;
  *v = vv;
  return 1;
}
/* The naive test needs no per-ray constants. */
typedef struct TriangleRay {
  int unused;
} TriangleRay;
INLINE TriangleRay triangle_ray(real3 d) {
  TriangleRay s;
  s.unused = (int)(d.x != d.x);
  return s;
}
INLINE int ray_triangle_with(real3 o, real3 d, TriangleRay s, real tmin, real tmax, real3 p0, real3 p1, real3 p2,
                             real* t, real* u, real* v) {
  (void)s;
  return ray_triangle(o, d, tmin, tmax, p0, p1, p2, t, u, v);
}
#else
/* The watertight test's per-ray constants: the axis permutation (kz the dominant direction axis, kx and ky
 * swapped when d[kz] < 0, keeping the winding) and the shear (sx, sy, sz). Computed once per ray. */
typedef struct TriangleRay {
  int kx, ky, kz;
  real sx, sy, sz;
} TriangleRay;

INLINE TriangleRay triangle_ray(real3 d) {
  TriangleRay s;
  real3 ad = fabs(d);
  s.kz = (ad.x > ad.y) ? (ad.x > ad.z ? 0 : 2) : (ad.y > ad.z ? 1 : 2);
  s.kx = (s.kz + 1) % 3;
  s.ky = (s.kx + 1) % 3;
  real dz = comp3(d, s.kz);
  if (dz < (real)0) {
    int tmp = s.kx;
    s.kx = s.ky;
    s.ky = tmp;
  }
  s.sx = comp3(d, s.kx) / dz;
  s.sy = comp3(d, s.ky) / dz;
  s.sz = (real)1 / dz;
  return s;
}

/* Returns 1 and sets *t, *u, *v (barycentrics of v1 and v2) when the ray (o, d), whose constants s are, hits the
 * triangle. */
INLINE int ray_triangle_with(real3 o, real3 d, TriangleRay s, real tmin, real tmax, real3 p0, real3 p1, real3 p2,
                             real* t, real* u, real* v) {
  (void)d;
  int kx = s.kx, ky = s.ky, kz = s.kz;
  real sx = s.sx, sy = s.sy, sz = s.sz;
  real3 a = p0 - o, b = p1 - o, c = p2 - o;
  real ax = comp3(a, kx) - sx * comp3(a, kz), ay = comp3(a, ky) - sy * comp3(a, kz);
  real bx = comp3(b, kx) - sx * comp3(b, kz), by = comp3(b, ky) - sy * comp3(b, kz);
  real cx = comp3(c, kx) - sx * comp3(c, kz), cy = comp3(c, ky) - sy * comp3(c, kz);
  real e0 = cx * by - cy * bx; /* weight of p0 */
  real e1 = ax * cy - ay * cx; /* weight of p1 */
  real e2 = bx * ay - by * ax; /* weight of p2 */
  if ((e0 < (real)0 || e1 < (real)0 || e2 < (real)0) && (e0 > (real)0 || e1 > (real)0 || e2 > (real)0)) return 0;
  real det = e0 + e1 + e2;
  if (det == (real)0 || !(det == det)) return 0;
  real tz = e0 * sz * comp3(a, kz) + e1 * sz * comp3(b, kz) + e2 * sz * comp3(c, kz);
  real inv = (real)1 / det;
  real tt = tz * inv;
  if (!(tt >= tmin && tt <= tmax)) return 0;
  *t = tt;
  *u = e1 * inv;
  *v = e2 * inv;
  return 1;
}

/* Returns 1 and sets *t, *u, *v (barycentrics of v1 and v2) when the ray hits the triangle. */
INLINE int ray_triangle(real3 o, real3 d, real tmin, real tmax, real3 p0, real3 p1, real3 p2, real* t, real* u,
                        real* v) {
  return ray_triangle_with(o, d, triangle_ray(d), tmin, tmax, p0, p1, p2, t, u, v);
}
#endif

/* Returns 1 and sets *t to the nearest root in (tmin, tmax). */
INLINE int ray_sphere(real3 o, real3 d, real tmin, real tmax, real3 center, real radius, real* t) {
  real3 f = o - center;
  real a = dot(d, d);
  real b = -dot(f, d);
  real3 l = f + (b / a) * d;
  real r2 = radius * radius;
  real disc = a * (r2 - dot(l, l));
  if (!(disc >= (real)0)) return 0;
  real c = dot(f, f) - r2;
  real q = b + (b >= (real)0 ? (real)1 : (real)-1) * sqrt(disc);
  real t0 = c / q, t1 = q / a;
  if (q == (real)0) t0 = t1; /* a ray from the centre plane: both roots are q / a */
  real lo = fmin(t0, t1), hi = fmax(t0, t1);
  if (lo >= tmin && lo <= tmax) {
    *t = lo;
    return 1;
  }
  if (hi >= tmin && hi <= tmax) {
    *t = hi;
    return 1;
  }
  return 0;
}

/* n . v, its products and sums written out (not the dot builtin): bvh_packet.h's packet_planes repeats them term for
 * term in lanes, so that a ray meets a plane at the same t alone and in a packet. */
INLINE real plane_dot(real3 n, real3 v) { return n.x * v.x + n.y * v.y + n.z * v.z; }

INLINE int ray_plane(real3 o, real3 d, real tmin, real tmax, float4 normal_d, real* t) {
  real3 n = to_real3(normal_d);
  real denom = plane_dot(n, d);
  if (denom == (real)0) return 0;
  real tt = ((real)normal_d.w - plane_dot(n, o)) / denom;
  if (!(tt >= tmin && tt <= tmax)) return 0;
  *t = tt;
  return 1;
}

/* The reciprocal direction for ray_box: zero components become +-1e20 with the sign of the zero (with
 * -DRT_NAIVE_INTERSECT, the plain reciprocal, which gives 0 * inf = NaN on box faces). */
INLINE real safe_inverse(real x) {
#ifndef RT_NAIVE_INTERSECT
  real tiny = (real)1e-20;
  if (fabs(x) < tiny) x = signbit(x) ? -tiny : tiny;
#endif
  return (real)1 / x;
}

INLINE real3 safe_inverse3(real3 d) { return make_real3(safe_inverse(d.x), safe_inverse(d.y), safe_inverse(d.z)); }

/* Returns the entry distance if the ray overlaps the box within [tmin, tmax], else +infinity. */
INLINE real ray_box(real3 o, real3 inv_d, real tmin, real tmax, real3 lo, real3 hi) {
  real3 t0 = (lo - o) * inv_d;
  real3 t1 = (hi - o) * inv_d;
  real3 tn = fmin(t0, t1), tf = fmax(t0, t1);
  real tnear = fmax(fmax(tn.x, tn.y), fmax(tn.z, tmin));
#ifdef RT_NAIVE_INTERSECT
  real tfar = fmin(fmin(tf.x, tf.y), tf.z);
#else
  real tfar = fmin(fmin(tf.x, tf.y), tf.z) * (real)1.0000003576f; /* 1 + 2 gamma(3) of float */
#endif
  tfar = fmin(tfar, tmax);
  return tnear <= tfar ? tnear : (real)RT_INFINITY;
}

INLINE float offset_component(float p, float n) {
  int of = (int)(256.0f * n);
  float pi = as_float(as_int(p) + (p < 0.0f ? -of : of));
  return fabs(p) < 1.0f / 32.0f ? p + (1.0f / 65536.0f) * n : pi;
}

/* A point just off the surface at p on the side that the (unit) normal n points to. */
INLINE float3 offset_ray(float3 p, float3 n) {
  return make_float3(offset_component(p.x, n.x), offset_component(p.y, n.y), offset_component(p.z, n.z));
}

#endif /* RAYTREE_INTERSECT_H */
