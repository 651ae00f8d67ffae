/* microfacet.h: the Cook-Torrance microfacet model of glTF 2.0 (its specification's Appendix B), written once for the
 * kernels, the Embree path and the host tests, and the sampling of its lobes for distribution ray tracing.
 *
 *   f = mix(dielectric, metal, metallic)
 *   metal      = F_m(v.h) D V                         F_m = base + (1 - base) (1 - v.h)^5
 *   dielectric = F_d(v.h) D V + (1 - F_d(v.h)) ((1 - transmission) base / pi + transmission base btdf)
 *                                                     F_d = f0 + (f90 - f0) (1 - v.h)^5, f0 = specular
 * ((ior-1)/(ior+1))^2 D = alpha^2 / (pi ((n.h)^2 (alpha^2 - 1) + 1)^2)   (GGX / Trowbridge-Reitz, alpha = roughness^2)
 *   V = G2 / (4 (n.l)(n.v))                            (height-correlated Smith: G2 = 1 / (1 + Lambda(v) + Lambda(l)))
 *
 * f90 = specular is KHR_materials_specular's factor (1 by default); its colour is not modelled. Transmissive
 * materials (the btdf: a rough dielectric interface, Walter et al. 2007) use the exact dielectric Fresnel of
 * refraction.h for F_d, with the indices of the interface the ray meets, so total internal reflection comes out of
 * it; opaque ones use Schlick's, as glTF does.
 *
 * Lights (shade.h) add pi f (n.l) Ip att: raytree's light intensities carry a factor pi (its Phong diffuse term
 * kd Od Ip (n.l) has no 1/pi), so a white Lambertian base is as bright as a Phong kd = 1 surface under the same light.
 * Rays (ray_tree.h) estimate the specular lobes: directions drawn from the distribution of visible normals (Heitz,
 * "Sampling the GGX Distribution of Visible Normals", JCGT 2018), for which the estimator of f (n.l) / pdf is
 * F(v.h) G2(v, l) / G1(v) (reflection) and (1 - F(v.h)) G2 / G1 (refraction, pbrt-v4's form): unbiased, and never
 * above F or 1 - F, so no sample can carry more energy than the lobe receives.
 * A roughness below MICROFACET_MIRROR_ROUGHNESS is a mirror: one ray, the mirror direction, weight F(n.v), and no
 * highlight from point-like lights (their lobe is a delta). */
#ifndef RAYTREE_MICROFACET_H
#define RAYTREE_MICROFACET_H

#include "refraction.h"

#define MICROFACET_MIRROR_ROUGHNESS 0.02f /* perceptual roughness below which a surface is a mirror */
#define MICROFACET_MIN_COS 1e-4f          /* n.v of shading normals that face away from the viewer, clamped */

/* A material's microfacet parameters at a surface point (textures applied: surface.h material_microfacet). */
typedef struct Microfacet {
  float3 base;        /* base colour: the diffuse albedo, and a metal's F0 */
  float metallic;     /* 0 dielectric, 1 metal */
  float roughness;    /* perceptual */
  float alpha;        /* roughness^2 */
  float f0, f90;      /* the dielectric's Fresnel at normal and grazing incidence */
  float transmission; /* the share of the dielectric's base that is transmitted (KHR_materials_transmission) */
  float ior;          /* of the dielectric, against air */
  int exact_fresnel;  /* transmissive (not thin-walled): F_d is the exact dielectric Fresnel, not Schlick's */
} Microfacet;

/* The parameters of a material that has none (Whitted's): a black mirror, never read. */
INLINE Microfacet microfacet_none(void) {
  Microfacet p;
  p.base = make_float3(0.0f, 0.0f, 0.0f);
  p.metallic = p.roughness = p.alpha = p.f0 = p.f90 = p.transmission = 0.0f;
  p.ior = 1.0f;
  p.exact_fresnel = 0;
  return p;
}

INLINE int microfacet_is_mirror(Microfacet p) { return p.roughness < MICROFACET_MIRROR_ROUGHNESS; }

/* GGX: the microfacet normal distribution at n.h (alpha^2 = a2 > 0). Integrates to 1 weighted by n.h over the
 * hemisphere (tests/kernels/microfacet_test.cpp). */
INLINE float ggx_d(float nh, float a2) {
  float d = nh * nh * (a2 - 1.0f) + 1.0f;
  return a2 / (M_PI_F * d * d);
}

/* sqrt(a2 + (1 - a2) c^2) = c sqrt(1 + a2 tan^2): the term both Smith functions are made of. */
INLINE float ggx_root(float c, float a2) { return sqrt(a2 + (1.0f - a2) * c * c); }

/* Smith's masking of one direction at cosine c to the normal: 1 / (1 + Lambda) = 2 c / (c + root). */
INLINE float ggx_g1(float c, float a2) { return 2.0f * c / (c + ggx_root(c, a2)); }

/* Height-correlated masking-shadowing 1 / (1 + Lambda(v) + Lambda(l)) for cosines nv, nl > 0. */
INLINE float ggx_g2(float nv, float nl, float a2) {
  return 2.0f * nv * nl / (nl * ggx_root(nv, a2) + nv * ggx_root(nl, a2));
}

/* glTF's visibility term V = G2 / (4 (n.l)(n.v)). */
INLINE float ggx_vis(float nv, float nl, float a2) { return 0.5f / (nl * ggx_root(nv, a2) + nv * ggx_root(nl, a2)); }

/* The weight of a direction drawn from the visible normals: G2(v, l) / G1(v). */
INLINE float ggx_sample_weight(float nv, float nl, float a2) {
  float rv = ggx_root(nv, a2), rl = ggx_root(nl, a2);
  return nl * (nv + rv) / (nl * rv + nv * rl);
}

INLINE float fresnel_schlick_f0(float f0, float f90, float c) { return f0 + (f90 - f0) * schlick_weight(c); }
INLINE float3 fresnel_schlick_metal(float3 base, float c) {
  return base + (make_float3(1.0f, 1.0f, 1.0f) - base) * schlick_weight(c);
}

/* The reflectance of the specular lobes at v.h = c (per channel): the dielectric's F_d (given) and the metal's,
 * mixed by metallic. */
INLINE float3 microfacet_specular_fresnel(Microfacet p, float fd, float c) {
  float d = (1.0f - p.metallic) * fd;
  return make_float3(d, d, d) + p.metallic * fresnel_schlick_metal(p.base, c);
}

/* The dielectric F0 for an index of refraction ior (against air) and KHR_materials_specular's factor. */
INLINE float microfacet_f0(float ior, float specular) {
  float r = (ior - 1.0f) / (ior + 1.0f);
  return specular * r * r;
}

/* The dielectric's Fresnel F_d at v.h = c for a ray going from index n1 to n2 (transmissive materials), or Schlick's
 * with f0 and f90. */
INLINE float microfacet_dielectric_fresnel(Microfacet p, float c, float n1, float n2) {
  if (!p.exact_fresnel) return fresnel_schlick_f0(p.f0, p.f90, c);
  return fresnel_dielectric(c, refracted_cos(c, n1, n2), n1, n2);
}

/* f(v, l) (n.l) for unit n, v, l on the lit side (radiometric: lights multiply it by pi Ip att). The diffuse lobe
 * takes (1 - F_d) at v.h; the specular lobe is left out for mirrors. Light is taken to arrive from air. */
INLINE float3 microfacet_reflect(Microfacet p, float3 n, float3 v, float3 l) {
  float nl = dot(n, l);
  if (!(nl > 0.0f)) return make_float3(0.0f, 0.0f, 0.0f);
  float nv = fmax(dot(n, v), MICROFACET_MIN_COS);
  float3 h = normalize(l + v);
  float vh = clamp(dot(v, h), 0.0f, 1.0f);
  float fd = microfacet_dielectric_fresnel(p, vh, 1.0f, p.ior);
  float3 c = ((1.0f - p.metallic) * (1.0f - p.transmission) * (1.0f - fd) * (1.0f / M_PI_F)) * p.base;
  if (!microfacet_is_mirror(p)) {
    float a2 = p.alpha * p.alpha;
    float nh = clamp(dot(n, h), 0.0f, 1.0f);
    c += microfacet_specular_fresnel(p, fd, vh) * (ggx_d(nh, a2) * ggx_vis(nv, nl, a2));
  }
  return c * nl;
}

/* A unit vector orthogonal to unit n, and n x it: an orthonormal frame (Duff et al., JCGT 2017). */
INLINE void orthonormal_frame(float3 n, float3* t, float3* b) {
  float s = n.z >= 0.0f ? 1.0f : -1.0f;
  float a = -1.0f / (s + n.z), c = n.x * n.y * a;
  *t = make_float3(1.0f + s * n.x * n.x * a, s * c, -s * n.x);
  *b = make_float3(c, s + n.y * n.y * a, -n.y);
}

/* A microfacet normal drawn from GGX's distribution of normals visible from v (unit, n.v > 0), for u1, u2 in [0, 1):
 * Heitz 2018, listing 1, in the frame (t, b, n). Its density is G1(v) max(0, v.h) D(h) / (n.v). */
INLINE float3 ggx_sample_visible_normal(float3 n, float3 v, float alpha, float u1, float u2) {
  float3 t, b;
  orthonormal_frame(n, &t, &b);
  float3 ve = make_float3(dot(v, t), dot(v, b), fmax(dot(v, n), MICROFACET_MIN_COS));
  float3 vh = normalize(make_float3(alpha * ve.x, alpha * ve.y, ve.z));
  float lensq = vh.x * vh.x + vh.y * vh.y;
  float3 t1 = lensq > 0.0f ? make_float3(-vh.y, vh.x, 0.0f) * (1.0f / sqrt(lensq)) : make_float3(1.0f, 0.0f, 0.0f);
  float3 t2 = cross(vh, t1);
  float r = sqrt(u1);
  float p1 = r * cospi(2.0f * u2), p2 = r * sinpi(2.0f * u2); /* the angle 2 pi u2 (cos, sin: 17% slower on PoCL) */
  float s = 0.5f * (1.0f + vh.z);
  p2 = (1.0f - s) * sqrt(fmax(0.0f, 1.0f - p1 * p1)) + s * p2;
  float3 nh = p1 * t1 + p2 * t2 + sqrt(fmax(0.0f, 1.0f - p1 * p1 - p2 * p2)) * vh;
  float3 hl = normalize(make_float3(alpha * nh.x, alpha * nh.y, fmax(0.0f, nh.z)));
  return hl.x * t + hl.y * b + hl.z * n;
}

#endif /* RAYTREE_MICROFACET_H */
