/* shade.h: the local illumination model, written once for the kernels and the Embree path.
 *
 *   I = ke + ka Ia Od + sum over lights j of S_j Ip_j att_j (kd Od (n.l_j) + ks C_s spec_j)
 *
 * per RGB channel, where Od is the object colour (texture, checker or plain colour at the point), S_j is 1 when the
 * shadow ray toward light j reaches it and 0 otherwise, att_j is the distance attenuation
 * 1 / (kc + kl d + kq d^2) (times the spot cone factor), spec_j is Phong's (r.v)^n or Blinn's (h.n)^n, and
 * C_s is white (plastic) or Od (metal). The unshadowed terms (ke, ambient) are returned directly; each
 * light's term goes into its shadow ray, which adds it to the pixel only if nothing blocks the ray.
 * Flat and Phong shading evaluate the model at the hit with the face or the interpolated normal; Gouraud
 * evaluates each light's term at the triangle's three vertices (their positions and normals) and
 * interpolates it at the hit, which then casts the shadow ray. A light behind the geometric surface never
 * lights it, whatever the shading normal says.
 *
 * Sampled lights cast light_samples(L) shadow rays each, toward stratified random points q_k of the light
 * (random.h, keyed on the pixel, the camera sample, the ray's depth and kind, and the shadow slot), each
 * carrying 1/N of the light's term with Ip_j att_j replaced by that sample's
 *   area lights (quad, triangle, disc; radiance L, one-sided):  L cos_light / d^2 * (area / N)
 *   line lights (I spread evenly along the segment):            (I / N) / (kc + kl d + kq d^2)
 * so kd Od (n.l) L cos_light / d^2 * area / N is the point-to-area form factor estimate of the Lambert term,
 * and the highlight is evaluated with each sample's own direction. Area lights are not seen by camera rays. */
#ifndef RAYTREE_SHADE_H
#define RAYTREE_SHADE_H

#include "camera.h"
#include "random.h"
#include "ray_tree.h"
#include "surface.h"

/* Shadow rays light L casts per shaded point (its shadow slots). */
INLINE uint light_samples(GLOBAL const Light* L) { return L->samples > 0u ? L->samples : 1u; }

/* Sampled lights (types.h: RT_LIGHT_KINDS) cast light_samples(L) shadow rays toward points spread over them; area
 * lights, sampled on a grid, are the sampled lights that are not line lights. */
INLINE int is_sampled_light(GLOBAL const Light* L) {
  return FEATURE(FEATURE_AREA_LIGHTS) && ((LIGHT_SAMPLED_KINDS >> L->type) & 1u) != 0u;
}
INLINE int is_area_light(GLOBAL const Light* L) {
  return FEATURE(FEATURE_AREA_LIGHTS) && ((LIGHT_AREA_KINDS >> L->type) & 1u) != 0u;
}

/* The unit normal an area light emits toward, and its area. */
INLINE float light_area(GLOBAL const Light* L, float3* normal) {
  if (L->type == LIGHT_DISC) {
    *normal = to_float3(L->direction);
    return 3.14159265358979f * length(to_float3(L->edge1)) * length(to_float3(L->edge2));
  }
  float3 c = cross(to_float3(L->edge1), to_float3(L->edge2));
  float a = length(c);
  *normal = c / a;
  return L->type == LIGHT_TRIANGLE ? 0.5f * a : a;
}

/* The point of sampled light L for sample k of n, from u1, u2 in [0, 1): cell k of a square grid over the
 * light's parameter square (a stratum of the segment for line lights), folded onto triangles and mapped
 * onto discs by Shirley and Chiu's concentric map. Other lights: their position. */
INLINE_ALWAYS float3 light_sample_point(GLOBAL const Light* L, uint k, uint n, float u1, float u2) {
  float3 o = to_float3(L->position);
  if (!is_sampled_light(L)) return o;
  float3 e1 = to_float3(L->edge1), e2 = to_float3(L->edge2);
  if (L->type == LIGHT_LINE) return o + ((float)k + u1) / (float)n * e1;
  uint m = sample_grid_side(n);
  float s = ((float)(k % m) + u1) / (float)m, t = ((float)(k / m) + u2) / (float)m;
  if (L->type == LIGHT_TRIANGLE && s + t > 1.0f) {
    s = 1.0f - s;
    t = 1.0f - t;
  }
  if (L->type == LIGHT_DISC) {
    float a = 2.0f * s - 1.0f, b = 2.0f * t - 1.0f, r = 0.0f, turns = 0.0f; /* turns: the angle over pi */
    if (fabs(a) > fabs(b)) {
      r = a;
      turns = 0.25f * (b / a);
    } else if (b != 0.0f) {
      r = b;
      turns = 0.5f - 0.25f * (a / b);
    }
    return o + (r * cospi(turns)) * e1 + (r * sinpi(turns)) * e2; /* cospi, sinpi: no argument reduction by pi */
  }
  return o + s * e1 + t * e2;
}

/* x^y for x >= 0 (0^0 = 1), as exp2(y log2 x): a few ulps of x^y where the exponent y log2 x is small, which
 * highlights and spot falloffs are. pow() is several times slower on PoCL (an extended-precision log and exp,
 * 38% of shade_surface's time on whitted.json; bench/TRAVERSAL.md, round two, step 2). */
INLINE float pow_nonnegative(float x, float y) { return x > 0.0f ? exp2(y * log2(x)) : (y == 0.0f ? 1.0f : 0.0f); }

/* The direction from p to light L's point q (light_sample_point), its distance (infinite for directional
 * lights) and the intensity arriving at p: attenuated (point, spot, line) or the form-factor share of one
 * sample (area lights). Returns 0 when the light cannot reach p (outside a spot cone, behind an area light). */
INLINE_ALWAYS int light_incidence(GLOBAL const Light* L, float3 q, float3 p, float3* l, float* dist, float3* ip) {
  if (L->type == LIGHT_DIRECTIONAL) {
    *l = -to_float3(L->direction);
    *dist = RT_INFINITY;
    *ip = to_float3(L->intensity);
    return 1;
  }
  float3 v = q - p;
  float d = length(v);
  if (!(d > 0.0f)) return 0;
  *l = v / d;
  *dist = d;
  if (is_area_light(L)) {
    float3 normal;
    float area = light_area(L, &normal);
    float cos_light = -dot(*l, normal);
    if (!(cos_light > 0.0f)) return 0;
    *ip = to_float3(L->intensity) * (cos_light * area / ((float)light_samples(L) * d * d));
    return 1;
  }
  float scale = 1.0f / (L->kc + L->kl * d + L->kq * d * d);
  if (is_sampled_light(L)) scale = scale / (float)light_samples(L);
  if (FEATURE(FEATURE_SPOT_LIGHTS) && L->type == LIGHT_SPOT) {
    float cos_a = -dot(*l, to_float3(L->direction));
    if (cos_a <= L->cos_outer) return 0;
    float f = clamp((cos_a - L->cos_outer) / fmax(L->cos_inner - L->cos_outer, 1e-8f), 0.0f, 1.0f);
    scale *= pow_nonnegative(f, L->falloff);
  }
  *ip = to_float3(L->intensity) * scale;
  return 1;
}

/* Phong's (r.v)^n or Blinn's (h.n)^n for unit n, l, v. */
INLINE float specular_term(uint model, float shininess, float3 n, float3 l, float3 v) {
  float s;
  if (model == SPECULAR_BLINN) {
    s = dot(n, normalize(l + v));
  } else {
    float3 r = (2.0f * dot(n, l)) * n - l;
    s = dot(r, v);
  }
  return s > 0.0f ? pow_nonnegative(s, shininess) : 0.0f;
}

/* Diffuse plus specular reflection of intensity ip arriving from l, seen from v (all unit vectors). */
INLINE float3 direct_light(GLOBAL const Material* m, float3 od, float3 n, float3 l, float3 v, float3 ip) {
  float ndotl = dot(n, l);
  if (ndotl <= 0.0f) return make_float3(0.0f, 0.0f, 0.0f);
  float spec = m->ks * specular_term(m->specular_model, m->shininess, n, l, v);
  float3 cs = m->highlight == HIGHLIGHT_METAL ? od : make_float3(1.0f, 1.0f, 1.0f);
  return ip * ((m->kd * ndotl) * od + spec * cs);
}

/* The reflection of light ip arriving from l at a point of material m: the Phong/Blinn model (direct_light) or the
 * Cook-Torrance model with parameters mf (microfacet.h: pi f (n.l) ip). */
INLINE float3 surface_light(GLOBAL const Material* m, Microfacet mf, float3 od, float3 n, float3 l, float3 v,
                            float3 ip) {
  if (FEATURE(FEATURE_MICROFACET) && m->model == MODEL_COOK_TORRANCE)
    return (M_PI_F * ip) * microfacet_reflect(mf, n, v, l);
  return direct_light(m, od, n, l, v, ip);
}

INLINE void kill_shadow_ray(GLOBAL ShadowRay* s) {
  s->ray.org = make_float4(0.0f, 0.0f, 0.0f, 0.0f);
  s->ray.dir = make_float4(0.0f, 0.0f, 1.0f, -1.0f);
  s->radiance = make_float4(0.0f, 0.0f, 0.0f, 0.0f);
}

/* Light terms below this radiance are dropped without a shadow ray: invisible in any image, and where
 * pow() underflows (a tight highlight seen off its peak) devices may disagree on exact zeros. */
#define SHADOW_MIN_RADIANCE 1e-6f

/* Light L's term at a triangle's vertices, interpolated at the hit (Gouraud); eye is the ray's origin. */
INLINE float3 gouraud_light(SceneGeometry g, ShadingData sd, GLOBAL const Light* L, float3 q, GLOBAL const Material* m,
                            Microfacet mf, float3 od, SurfacePoint sp, float3 eye) {
  Triangle tri = triangle_at(g, sp.triangle);
  GLOBAL const TriangleAttributes* a = &sd.attributes[tri.attributes];
  float3 ps[3] = {to_float3(tri.v0), to_float3(tri.v1), to_float3(tri.v2)};
  float3 ns[3] = {to_float3(a->n0), to_float3(a->n1), to_float3(a->n2)};
  float w[3] = {sp.bary.x, sp.bary.y, sp.bary.z};
  float3 c = make_float3(0.0f, 0.0f, 0.0f);
  for (int k = 0; k < 3; ++k) {
    float3 l, ip;
    float dist;
    float3 n = dot(ns[k], sp.ng) < 0.0f ? -ns[k] : ns[k];
    if (light_incidence(L, q, ps[k], &l, &dist, &ip))
      c += w[k] * surface_light(m, mf, od, n, l, normalize(eye - ps[k]), ip);
  }
  return c;
}

/* Writes the shadow ray toward point q of light L (light_sample_point) for the point sp, carrying that
 * light's term (or a dead ray). Returns 1 for a live ray. Shadow rays toward sampled lights stop just short of
 * the light, so an emissive mesh placed on it does not shadow it. */
INLINE_ALWAYS int light_shadow_ray(SceneGeometry g, ShadingData sd, GLOBAL const Light* L, float3 q,
                                   GLOBAL const Material* m, Microfacet mf, float3 od, SurfacePoint sp, float3 eye,
                                   float3 v, float3 weight, GLOBAL ShadowRay* out) {
  float3 l = make_float3(0.0f, 0.0f, 1.0f), ip = make_float3(0.0f, 0.0f, 0.0f);
  float dist = 0.0f;
  float3 c = make_float3(0.0f, 0.0f, 0.0f);
  if (light_incidence(L, q, sp.p, &l, &dist, &ip) && dot(sp.ng, l) > 0.0f)
    c = FEATURE(FEATURE_SURFACE_DETAIL) && sp.shading == SHADING_GOURAUD
            ? gouraud_light(g, sd, L, q, m, mf, od, sp, eye)
            : surface_light(m, mf, od, sp.n, l, v, ip);
  c = c * weight;
  if (max3(c) < SHADOW_MIN_RADIANCE) {
    kill_shadow_ray(out);
    return 0;
  }
  float3 o = offset_ray(sp.p, sp.ng);
  if (is_sampled_light(L)) dist *= 0.9999f;
  out->ray.org = make_float4(o.x, o.y, o.z, 0.0f);
  out->ray.dir = make_float4(l.x, l.y, l.z, dist);
  out->radiance = make_float4(c.x, c.y, c.z, 0.0f);
  return 1;
}

/* The shadow rays of light after light, sample after sample, into slots 0 .. sc.shadow_slots - 1. */
INLINE void light_shadow_rays(SceneGeometry g, ShadingData sd, SceneConstants sc, GLOBAL const Material* m,
                              Microfacet mf, float3 od, SurfacePoint sp, float3 eye, float3 v, float3 weight,
                              PathState path, GLOBAL ShadowRay* shadow_out, GLOBAL uint* counters) {
  uint slot = 0;
  uint key = path_random_key(path); /* one key per ray of the tree */
  for (uint j = 0; j < sc.num_lights; ++j) {
    GLOBAL const Light* L = &sd.lights[j];
    uint n = FEATURE(FEATURE_AREA_LIGHTS) ? light_samples(L) : 1u;
    for (uint k = 0; k < n; ++k, ++slot) {
      float3 q = to_float3(L->position);
      if (is_sampled_light(L))
        q = light_sample_point(L, k, n, random_float(path.pixel, key, RANDOM_LIGHT_BASE + 2u * slot),
                               random_float(path.pixel, key, RANDOM_LIGHT_BASE + 2u * slot + 1u));
      if (light_shadow_ray(g, sd, L, q, m, mf, od, sp, eye, v, weight, &shadow_out[slot]))
        COUNT(counters, COUNTER_LIGHT_BASE + min(j, (uint)(MAX_COUNTED_LIGHTS - 1)));
    }
  }
}

/* Shades one ray of the tree at its hit (or miss). Returns the radiance that needs no shadow test, writes
 * sc.shadow_slots shadow rays to shadow_out (light_samples(L) per light, dead where it cannot contribute) and its
 * sc.child_slots child slots child_rays/child_paths/child_media ([0] reflection, [1] refraction or pass-through, or a
 * rough hit's glossy rays: ray_tree.h spawn_microfacet_children; dead ones have tmax < 0; child_media only with
 * FEATURE_REFRACTION), except at a miss, which leaves them as they were (live_children says it has none). Everything is
 * already scaled by the ray's weight and the absorption on its way. */
INLINE float3 shade_surface_point(SceneGeometry g, ShadingData sd, SceneConstants sc, Ray ray, Hit hit, PathState path,
                                  MediumStack medium, GLOBAL ShadowRay* shadow_out, GLOBAL Ray* child_rays,
                                  GLOBAL PathState* child_paths, GLOBAL MediumStack* child_media,
                                  GLOBAL uint* counters) {
  int spawns = (FEATURE(FEATURE_REFLECTION) || FEATURE(FEATURE_REFRACTION)) && sc.max_depth > 0;
  COUNT(counters, COUNTER_DEPTH_BASE + min((uint)path.depth, (uint)MAX_TREE_DEPTH));
  float3 d = normalize(to_float3(ray.dir));
  float dist = hit.prim == PRIM_NONE ? RT_INFINITY : hit.t * length(to_float3(ray.dir));
  float3 weight = to_float3(path.weight) * medium_transmittance(sd.materials, medium, dist);
  if (hit.prim == PRIM_NONE) { /* no children: the child slots are left as they are (live_children) */
    for (uint j = 0; j < sc.shadow_slots; ++j) kill_shadow_ray(&shadow_out[j]);
    return weight * to_float3(sc.background);
  }
  if (spawns) /* without secondary rays the child slots do not exist */
    for (uint k = 0; k < sc.child_slots; ++k) kill_ray(&child_rays[k]);
  SurfacePoint sp = surface_point(g, sd, ray, hit);
  GLOBAL const Material* m = &sd.materials[sp.material];
  int thin = FEATURE(FEATURE_MICROFACET) && m->thin; /* thin-walled: no interface, no medium */
  if (spawns && FEATURE(FEATURE_REFRACTION) && is_dielectric(m) && !thin) {
    Interface f = dielectric_interface(sd.materials, medium, sp.material, sp.front);
    if (f.pass) {
      for (uint j = 0; j < sc.shadow_slots; ++j) kill_shadow_ray(&shadow_out[j]);
      sp.cone = cone_width_at(path, dist);
      emit_pass_through(sp, f, path, weight, &child_rays[1], &child_paths[1], &child_media[1], counters);
      return make_float3(0.0f, 0.0f, 0.0f);
    }
  }
  sp.cone = cone_width_at(path, dist);
  float3 od = material_color(sd, m, sp);
  int microfacet = FEATURE(FEATURE_MICROFACET) && m->model == MODEL_COOK_TORRANCE;
  Microfacet mf = microfacet ? material_microfacet(sd, m, sp, od) : microfacet_none();
  float3 eye = to_float3(ray.org);
  light_shadow_rays(g, sd, sc, m, mf, od, sp, eye, -d, weight, path, shadow_out, counters);
  if (spawns) {
    if (FEATURE(FEATURE_SDF) && sp.cone > 0.0f && prim_kind(hit.prim) == PRIM_SDF)
      sp.curvature = sdf_surface_curvature(g, prim_index(hit.prim), sp, sp.cone); /* bends the children's cones */
    if (microfacet)
      spawn_microfacet_children(sd.materials, sc, m, mf, sp, path, medium, weight, child_rays, child_paths, child_media,
                                counters);
    else
      spawn_children(sd.materials, sc, m, od, sp, path, medium, weight, child_rays, child_paths, child_media, counters);
  }
  return weight * (to_float3(m->emission) + m->ka * to_float3(sc.ambient) * od);
}

/* How many of the child slots that shade_surface_point wrote for the ray that got `hit` are live: none at a miss,
 * whose slots hold whatever an earlier wave left there (compact_rays.cl reads only the slots of items with children).
 */
INLINE uint live_children(SceneConstants sc, Hit hit, GLOBAL const Ray* child_rays) {
  uint live = 0;
  for (uint k = 0; hit.prim != PRIM_NONE && k < sc.child_slots; ++k) live += ray_is_dead(child_rays[k]) ? 0u : 1u;
  return live;
}

#endif /* RAYTREE_SHADE_H */
