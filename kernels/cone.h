/* cone.h: ray cones, for texture antialiasing (Amanatides 1984; Akenine-Moeller et al., "Texture Level of Detail
 * Strategies for Real-Time Ray Tracing", Ray Tracing Gems 2019, and "Improved Shader and Texture Level of Detail
 * Using Ray Cones", JCGT 2021).
 *
 * Each ray of the tree carries a cone: its width at the ray's origin (PathState.cone_width) and its spread angle
 * (PathState.weight.w), so at distance t its width is |width + spread t|. A camera sample's cone starts at the eye
 * with width 0 and the angle its share of the pixel subtends (camera.h: 1 / n of a pixel for a sample of an n x n
 * grid; host/render/adaptive.h for adaptive samples). A mirror reflection or a refraction starts its child's cone with
 * the width at the hit and bends its spread by the surface's curvature (spheres, and SDF objects through the
 * Laplacian of their distance, sdf.h; planes and meshes are taken as flat): a
 * convex mirror spreads it by 2 w / R, a refracting surface scales the spread by eta and adds
 * (eta cos_i - cos_t) w / R (the derivative of the refracted direction with respect to the normal).
 *
 * The cone's footprint on the surface is the disc of diameter w across the ray, projected along the ray onto the
 * tangent plane; the solid checker is box-filtered over that footprint's bounding box, in closed form (as pbrt's
 * checkerboard with closed-form antialiasing), so checks much smaller than a sample's share of the pixel average
 * out instead of aliasing. A zero width (cones off, or a ray without one) samples the point. */
#ifndef RAYTREE_CONE_H
#define RAYTREE_CONE_H

#include "types.h"

/* The cone's width at distance `dist` (world units) along a ray with state p. */
INLINE float cone_width_at(PathState p, float dist) { return fabs(p.cone_width + p.weight.w * dist); }

/* The half extents along the world axes of the footprint of a cone of width w arriving along unit d at a surface
 * of unit normal n: for axis k, (w / 2) |e_k - n d_k / (d.n)| (that vector is already orthogonal to d). Grazing
 * incidence is clamped at |d.n| = 1e-3. */
INLINE float3 cone_footprint(float w, float3 d, float3 n) {
  float dn = dot(d, n);
  float inv = 1.0f / (dn < 0.0f ? fmin(dn, -1e-3f) : fmax(dn, 1e-3f));
  float3 r = d * inv; /* d_k / (d.n) */
  float3 len2 = make_float3(1.0f, 1.0f, 1.0f) - 2.0f * n * r + r * r;
  return 0.5f * w * sqrt(fmax(len2, make_float3(0.0f, 0.0f, 0.0f)));
}

/* The integral of the odd-cell indicator (floor(x) odd) from 0 to x, for x in [0, 2). */
INLINE float odd_cells_integral(float x) { return floor(0.5f * x) + fmax(x - 2.0f * floor(0.5f * x) - 1.0f, 0.0f); }

/* The share of [q - h, q + h] in odd cells (unit cells): exact for a box filter; the point's cell for h ~ 0. */
INLINE float odd_cells_share(float q, float h) {
  float cell = floor(q);
  if (!(h > 1e-4f)) return (float)((int)cell & 1);
  if (h >= 1e4f) return 0.5f;
  float base = 2.0f * floor(0.5f * (q - h)); /* an even shift keeps the parity and the numbers small */
  float a = q - h - base, b = q + h - base;
  float whole = 2.0f * floor(0.5f * b); /* whole periods of the interval integrate to 1 each */
  return (0.5f * whole + odd_cells_integral(b - whole) - odd_cells_integral(a)) / (b - a);
}

/* The share of color2 in the 3-D checker of unit cells (color2 where floor(x) + floor(y) + floor(z) is odd),
 * box-filtered over q +- h: the parity of three independent axes, (1 - prod(1 - 2 p_k)) / 2. */
INLINE float filtered_checker(float3 q, float3 h) {
  float px = odd_cells_share(q.x, h.x), py = odd_cells_share(q.y, h.y), pz = odd_cells_share(q.z, h.z);
  return 0.5f * (1.0f - (1.0f - 2.0f * px) * (1.0f - 2.0f * py) * (1.0f - 2.0f * pz));
}

/* The spread of a reflected cone of width w off a surface of curvature k (1 / R, positive where convex toward
 * the ray, 0 for flat surfaces). */
INLINE float reflected_spread(float spread, float w, float k) { return spread + 2.0f * k * w; }

/* The spread of a cone refracted from n1 into n2 (cos_i, cos_t: the cosines of incidence and refraction). */
INLINE float refracted_spread(float spread, float w, float k, float n1, float n2, float cos_i, float cos_t) {
  float eta = n1 / n2;
  return eta * spread + (eta * cos_i - cos_t) * k * w;
}

#endif /* RAYTREE_CONE_H */
