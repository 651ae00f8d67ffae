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

/* a . (b x c), and the static error bound of its evaluation from rounded differences a, b, c of exact inputs
 * (Shewchuk 1997, "Adaptive precision floating-point arithmetic and fast robust geometric predicates": orient3d's
 * errboundA, (7 + 56 eps) eps of the permanent, here 8 eps): its sign is exact when |a . (b x c)| > the bound. */
#ifdef RT_DOUBLE
#define TRIPLE_PRODUCT_EPS ((real)8.8817841970012523e-16) /* 8 * 2^-53 */
#else
#define TRIPLE_PRODUCT_EPS 4.76837158e-7f /* 8 * 2^-24 */
#endif
#define TRIPLE_PRODUCT(ax, ay, az, bx, by, bz, cx, cy, cz) \
  ((ax) * ((by) * (cz) - (bz) * (cy)) + (ay) * ((bz) * (cx) - (bx) * (cz)) + (az) * ((bx) * (cy) - (by) * (cx)))
/* The bound from |a|, |b|, |c|: TRIPLE_PRODUCT_EPS times the permanent. */
#define TRIPLE_PRODUCT_BOUND(ax, ay, az, bx, by, bz, cx, cy, cz) \
  (TRIPLE_PRODUCT_EPS *                                          \
   ((ax) * ((by) * (cz) + (bz) * (cy)) + (ay) * ((bz) * (cx) + (bx) * (cz)) + (az) * ((bx) * (cy) + (by) * (cx))))
/* Whether a . (b x c)'s sign is certain, and its value in *value. */
INLINE int triple_product_certain(real3 a, real3 b, real3 c, real* value) {
  real3 p = fabs(a), q = fabs(b), r = fabs(c);
  *value = TRIPLE_PRODUCT(a.x, a.y, a.z, b.x, b.y, b.z, c.x, c.y, c.z);
  return fabs(*value) > TRIPLE_PRODUCT_BOUND(p.x, p.y, p.z, q.x, q.y, q.z, r.x, r.y, r.z);
}

/* Where the ray's line crosses the triangle's plane, as the sign of the exact t there, n . (p0 - o) / n . d with n =
 * (p1 - p0) x (p2 - p0): -1 when it is certainly negative, 1 when certainly positive (*t: that t, rounded), 0 when a
 * sign is not certain (the origin on the plane, or a line along it). The watertight test's rounded t can have the
 * wrong sign near 0 on slivers: a shadow ray of the gallery's Sponza leaves an 11-by-0.013 triangle 6.5e-5 above it at
 * 47 degrees, and float32 puts the triangle at t = +2.1e-6 where the exact t is -9.6e-5. */
INLINE int plane_crossing(real3 o, real3 d, real3 p0, real3 p1, real3 p2, real* t) {
  real side, facing; /* n . (p0 - o) = (p0 - o) . ((p1 - o) x (p2 - o)), and n . d */
  if (!triple_product_certain(p0 - o, p1 - o, p2 - o, &side) || !triple_product_certain(d, p1 - p0, p2 - p0, &facing))
    return 0;
  *t = side / facing;
  return (side < (real)0) != (facing < (real)0) ? -1 : 1;
}

/* Twice pbrt-v4's bound on the error of the watertight test's t (Pharr, Jakob & Humphreys, "Physically Based
 * Rendering", 4th ed., 6.8.7), from the largest |x| and |y| of the sheared vertices, the largest |z| (scaled by sz),
 * the largest |e| and 1 / det; T_GAMMA(n) is n u, and the factor 2 covers gamma's 1 / (1 - n u) and tz's products
 * taken in another order than pbrt's. A t farther from 0 than this has the sign of the exact t, so plane_crossing,
 * which costs more than the bound, is asked only nearer. */
#ifdef RT_DOUBLE
#define T_GAMMA(n) ((real)(n) * (real)1.1102230246251565e-16) /* 2^-53 */
#else
#define T_GAMMA(n) ((real)(n)*5.96046448e-8f) /* 2^-24 */
#endif
#define TRIANGLE_T_ERROR(max_x, max_y, max_z, max_e, inv_det)                          \
  ((real)6 *                                                                           \
   (T_GAMMA(3) * (max_e) * (max_z) +                                                   \
    (real)2 *                                                                          \
        (T_GAMMA(2) * (max_x) * (max_y) + T_GAMMA(5) * ((max_y) + (max_z)) * (max_x) + \
         T_GAMMA(5) * ((max_x) + (max_z)) * (max_y)) *                                 \
        (max_z) +                                                                      \
    T_GAMMA(3) * (max_z) * (max_e)) *                                                  \
   fabs(inv_det))

/* Returns 1 and sets *t, *u, *v (barycentrics of v1 and v2) when the ray (o, d), whose constants s are, hits the
 * triangle. Where t is within TRIANGLE_T_ERROR of 0 and the exact sign of plane_crossing disagrees with it, the exact
 * sign decides: with tmin >= 0, a crossing certainly behind the origin is a miss; with tmin <= 0, one certainly in
 * front is a hit at its plane_crossing t (at least tmin). */
INLINE int ray_triangle_with(real3 o, real3 d, TriangleRay s, real tmin, real tmax, real3 p0, real3 p1, real3 p2,
                             real* t, real* u, real* v) {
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
  real tt = tz * inv, tp;
  if (!(tt <= tmax)) return 0;
  real max_x = fmax(fmax(fabs(ax), fabs(bx)), fabs(cx)), max_y = fmax(fmax(fabs(ay), fabs(by)), fabs(cy));
  real max_z = fabs(sz) * fmax(fmax(fabs(comp3(a, kz)), fabs(comp3(b, kz))), fabs(comp3(c, kz)));
  real max_e = fmax(fmax(fabs(e0), fabs(e1)), fabs(e2));
  int near_zero = fabs(tt) <= TRIANGLE_T_ERROR(max_x, max_y, max_z, max_e, inv);
  if (tt >= tmin) {
    if (near_zero && tmin >= (real)0 && plane_crossing(o, d, p0, p1, p2, &tp) < 0) return 0;
  } else {
    if (!(near_zero && tmin <= (real)0 && plane_crossing(o, d, p0, p1, p2, &tp) > 0 && tp <= tmax)) return 0;
    tt = fmax(tp, tmin);
  }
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
