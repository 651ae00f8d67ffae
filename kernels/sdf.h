/* sdf.h: signed-distance (CSG) objects: the evaluator of an SdfObject's postfix node list (types.h: SdfNode)
 * and sphere tracing (Hart 1996) with over-relaxation (Keinert et al. 2014, "Enhanced Sphere Tracing"), shared
 * by the kernels (a BVH primitive, PRIM_SDF), the Embree path (a user geometry) and the tests.
 *
 * Guarantees:
 * - The evaluator is iterative, with a fixed operand stack of SDF_STACK_SIZE; the host refuses trees that need
 *   more (host/scene/sdf_build.h), and a malformed list cannot write outside the stack.
 * - A march only runs between the ray's entry into the object's bounds and its exit (or tmax), in at most
 *   SDF_MAX_STEPS evaluations; hitting the cap is a defined miss (SdfMarch.capped).
 * - Steps are distance / lipschitz, times omega = SDF_OMEGA while the unbounding spheres of consecutive
 *   points overlap; when they don't (a surface may lie between), the march steps back and goes on with omega 1.
 * - A hit is a point closer to the surface than eps(s) = max(eps0, s * SDF_CONE), s the distance from the ray
 *   origin (a cone of about a tenth of a pixel at 640x480): far hits cost fewer steps.
 * - Which side of the surface the march is on is decided at its start. A ray that starts ON the surface (its
 *   origin within eps of it: the shadow, reflection and refraction rays of an SDF hit) first steps off it,
 *   by at least eps a step, and accepts no hit until it is eps away; from then on it marches on the distance
 *   signed for its side (-d inside), so refraction rays inside a glass SDF find its far side. */
#ifndef RAYTREE_SDF_H
#define RAYTREE_SDF_H

#include "intersect.h"

#define SDF_MAX_STEPS 256
#ifndef SDF_OMEGA
/* Over-relaxation. A 320x240 render of scenes/sdf_csg.json (every ray kind) takes 11.6 steps per march on
 * average at omega 1, 10.6 at 1.2, 10.2 at 1.5 and 9.8 at 1.8; camera rays alone gain nothing (their marches start
 * at the bounds, next to compact objects). -DSDF_OMEGA=... overrides it. */
#define SDF_OMEGA 1.5f
#endif
#define SDF_CONE 1e-4f

INLINE float sdf_length2(float x, float y) { return sqrt(x * x + y * y); }

/* The box distance of q = |p| - half extents. */
INLINE float sdf_box_q(float3 q) {
  float3 z = make_float3(0.0f, 0.0f, 0.0f);
  return length(fmax(q, z)) + fmin(fmax(q.x, fmax(q.y, q.z)), 0.0f);
}

/* The distance from p (world) to primitive node n, in world units. */
INLINE float sdf_primitive(GLOBAL const SdfNode* n, float3 w) {
  float3 p = make_float3(dot(to_float3(n->row0), w) + n->row0.w, dot(to_float3(n->row1), w) + n->row1.w,
                         dot(to_float3(n->row2), w) + n->row2.w);
  float4 a = n->params;
  float d;
  if (n->op == SDF_SPHERE) {
    d = length(p) - a.x;
  } else if (n->op == SDF_BOX) {
    d = sdf_box_q(fabs(p) - to_float3(a));
  } else if (n->op == SDF_ROUNDED_BOX) {
    d = sdf_box_q(fabs(p) - to_float3(a) + make_float3(a.w, a.w, a.w)) - a.w;
  } else if (n->op == SDF_TORUS) {
    d = sdf_length2(sdf_length2(p.x, p.z) - a.x, p.y) - a.y;
  } else if (n->op == SDF_CYLINDER) {
    float dx = sdf_length2(p.x, p.z) - a.x, dy = fabs(p.y) - a.y;
    d = fmin(fmax(dx, dy), 0.0f) + sdf_length2(fmax(dx, 0.0f), fmax(dy, 0.0f));
  } else if (n->op == SDF_CAPSULE) {
    p.y -= clamp(p.y, -a.y, a.y);
    d = length(p) - a.x;
  } else { /* SDF_PLANE */
    d = dot(to_float3(a), p) - a.w;
  }
  return d * n->scale;
}

INLINE float sdf_combine(uint op, float a, float b, float k) {
  if (op == SDF_UNION) return fmin(a, b);
  if (op == SDF_INTERSECTION) return fmax(a, b);
  if (op == SDF_DIFFERENCE) return fmax(a, -b);
  float h = fmax(k - fabs(a - b), 0.0f) / k; /* SDF_SMOOTH_UNION: Quilez's polynomial smooth minimum */
  return fmin(a, b) - h * h * k * 0.25f;
}

/* The signed distance (world units, negative inside) of the object whose nodes are n[0 .. count) at p. */
INLINE float sdf_eval(GLOBAL const SdfNode* n, uint count, float3 p) {
  float stack[SDF_STACK_SIZE];
  int top = 0;
  for (uint i = 0; i < count; ++i) {
    if (n[i].op < SDF_UNION) {
      if (top < SDF_STACK_SIZE) stack[top++] = sdf_primitive(&n[i], p);
    } else if (top >= 2) {
      top--;
      stack[top - 1] = sdf_combine(n[i].op, stack[top - 1], stack[top], n[i].k);
    }
  }
  return top > 0 ? stack[0] : RT_INFINITY;
}

/* The unit gradient of the distance at p by the tetrahedron technique (four evaluations h away), or 0 where
 * it vanishes. */
INLINE float3 sdf_normal(GLOBAL const SdfNode* n, uint count, float3 p, float h) {
  float3 k0 = make_float3(1.0f, -1.0f, -1.0f), k1 = make_float3(-1.0f, -1.0f, 1.0f);
  float3 k2 = make_float3(-1.0f, 1.0f, -1.0f), k3 = make_float3(1.0f, 1.0f, 1.0f);
  float3 g = k0 * sdf_eval(n, count, p + h * k0) + k1 * sdf_eval(n, count, p + h * k1) +
             k2 * sdf_eval(n, count, p + h * k2) + k3 * sdf_eval(n, count, p + h * k3);
  float l = length(g);
  return l > 0.0f && isfinite3(g) ? g / l : make_float3(0.0f, 0.0f, 0.0f);
}

/* The mean curvature (1 / R for a sphere, outward-convex positive) at a point p on the surface, over the scale h:
 * half the Laplacian of the distance, from its values at the tetrahedron's corners h away
 * (sum f(p + h k_i) - 4 f(p) = 2 h^2 laplacian, the k_i being (+-1, +-1, +-1) with an even number of minus signs). */
INLINE float sdf_curvature(GLOBAL const SdfNode* n, uint count, float3 p, float h) {
  float3 k0 = make_float3(1.0f, -1.0f, -1.0f), k1 = make_float3(-1.0f, -1.0f, 1.0f);
  float3 k2 = make_float3(-1.0f, 1.0f, -1.0f), k3 = make_float3(1.0f, 1.0f, 1.0f);
  float sum = sdf_eval(n, count, p + h * k0) + sdf_eval(n, count, p + h * k1) + sdf_eval(n, count, p + h * k2) +
              sdf_eval(n, count, p + h * k3) - 4.0f * sdf_eval(n, count, p);
  float c = sum / (4.0f * h * h);
  return c == c && fabs(c) < 1e30f ? c : 0.0f; /* finite */
}

/* The hit epsilon at distance s (world units) from the ray origin. */
INLINE float sdf_epsilon(GLOBAL const SdfObject* obj, float s) { return fmax(obj->lo.w, s * SDF_CONE); }

/* 1 / x, with zeros made +-1e-20 as in intersect.h's safe_inverse (but always in float). */
INLINE float sdf_inverse(float x) {
  if (fabs(x) < 1e-20f) x = signbit(x) ? -1e-20f : 1e-20f;
  return 1.0f / x;
}

/* The span [s0, s1] of the unit-direction ray o + s u inside the box; 0 when it misses. */
INLINE int sdf_span(float3 o, float3 u, float3 lo, float3 hi, float* s0, float* s1) {
  float3 inv = make_float3(sdf_inverse(u.x), sdf_inverse(u.y), sdf_inverse(u.z));
  float3 t0 = (lo - o) * inv, t1 = (hi - o) * inv;
  float3 tn = fmin(t0, t1), tf = fmax(t0, t1);
  *s0 = fmax(fmax(tn.x, tn.y), tn.z);
  *s1 = fmin(fmin(tf.x, tf.y), tf.z);
  return *s0 <= *s1;
}

typedef struct SdfMarch {
  float t;    /* the hit, in units of the ray direction (when hit) */
  uint steps; /* distance evaluations */
  int hit;
  int capped;  /* ended by SDF_MAX_STEPS: a miss */
  int marched; /* the ray reached the bounds within [tmin, tmax]: a march to count */
} SdfMarch;

/* Sphere-traces the ray o + t d, t in [tmin, tmax], against obj (see the guarantees above). */
INLINE SdfMarch sdf_march(GLOBAL const SdfNode* nodes, GLOBAL const SdfObject* obj, float3 o, float3 d, float tmin,
                          float tmax) {
  SdfMarch m;
  m.t = tmax;
  m.steps = 0u;
  m.hit = m.capped = m.marched = 0;
  float len = length(d), s0, s1;
  float3 u = d / len;
  if (!sdf_span(o, u, to_float3(obj->lo), to_float3(obj->hi), &s0, &s1)) return m;
  float start = tmin * len;
  int from_origin = s0 <= start; /* the ray starts inside the bounds: maybe on the surface */
  s0 = fmax(s0, start);
  s1 = fmin(s1, tmax * len);
  if (!(s0 <= s1)) return m;
  m.marched = 1;
  GLOBAL const SdfNode* n = nodes + obj->first;
  float inv_lipschitz = obj->hi.w, side = 1.0f, omega = SDF_OMEGA, step = 0.0f, s_prev = s0, r_prev = 0.0f;
  int leaving = 0;
  for (float s = s0; m.steps < SDF_MAX_STEPS;) {
    if (!(s <= s1)) {                             /* out of the bounds, or beyond tmax */
      if (omega > 1.0f && s_prev + r_prev < s1) { /* by an over-relaxed step: the surface may lie between */
        omega = 1.0f;
        s = s_prev + r_prev;
        continue;
      }
      return m; /* a miss */
    }
    float raw = sdf_eval(n, obj->count, o + s * u) * inv_lipschitz, e = sdf_epsilon(obj, s);
    m.steps++;
    if (m.steps == 1u) {
      leaving = fabs(raw) < e && from_origin;
      side = raw < 0.0f ? -1.0f : 1.0f;
    }
    if (leaving) { /* step off the surface the ray starts on */
      if (fabs(raw) < e) {
        s += e;
        continue;
      }
      leaving = 0;
      side = raw < 0.0f ? -1.0f : 1.0f;
    }
    float f = side * raw;
    if (omega > 1.0f && (f < 0.0f || step > r_prev + fabs(f))) { /* the spheres don't overlap: step back */
      omega = 1.0f;
      s = s_prev + r_prev;
      step = r_prev;
      continue;
    }
    if (f < e) {
      m.hit = 1;
      m.t = clamp(s / len, tmin, tmax);
      return m;
    }
    s_prev = s;
    r_prev = f;
    step = omega * f;
    s += step;
  }
  m.capped = 1;
  return m;
}

/* Adds one march to the counters (types.h: COUNTER_SDF_*); counters may be 0 (not counted). */
INLINE void sdf_count(GLOBAL uint* counters, SdfMarch m) {
  if (counters == 0 || !m.marched) return;
  COUNT(counters, COUNTER_SDF_MARCHES);
  COUNT_ADD(counters, COUNTER_SDF_STEPS, m.steps);
  COUNT_MAX(counters, COUNTER_SDF_MAX_STEPS, m.steps);
  if (m.capped) COUNT(counters, COUNTER_SDF_CAPPED);
}

#endif /* RAYTREE_SDF_H */
