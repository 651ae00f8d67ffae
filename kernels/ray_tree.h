/* ray_tree.h: the Whitted ray tree: which child rays a hit spawns (mirror reflection, refraction), with
 * what weight, through which media.
 *
 * Media. A ray carries the dielectrics it is inside (its MediumStack, types.h). The medium a ray travels in is the
 * one of highest priority there (the latest entered among equals), or air (ior 1, no absorption). Crossing
 * the surface of a material of lower priority than the current medium is no interface at all: the ray
 * passes straight on (nested dielectrics, Schmidt & Budge 2002). So a glass holding water is modelled as a
 * glass shell and a water volume that overlaps the glass wall slightly, the water with the higher
 * priority: the ray then meets a glass/water interface with n1 = 1.5, n2 = 1.33, and no air gap.
 * Entering and leaving are decided from the geometric normal (front face: entering).
 *
 * Weights. Opaque: the reflected ray has kr (times Od for metals), times the Fresnel reflectance unless
 * fresnel is none (metals: Schlick with r0 = Od). Dielectric: kr F and kt (1 - F), where F = 1 under total
 * internal reflection; with fresnel none, kr and kt as given, and under total internal reflection the
 * reflected ray gets kr + kt. A child
 * whose largest weight component is below min_weight, or deeper than max_depth, is not traced.
 * Inside a medium, a ray's weight falls by exp(-absorption * distance) (Beer-Lambert). */
#ifndef RAYTREE_RAY_TREE_H
#define RAYTREE_RAY_TREE_H

#include "intersect.h"
#include "microfacet.h"
#include "random.h"
#include "refraction.h"
#include "surface.h"

#define MAX_PASSES 8 /* pass-through crossings allowed in a row before a ray is dropped */

INLINE int is_dielectric(GLOBAL const Material* m) { return m->kt.x > 0.0f || m->kt.y > 0.0f || m->kt.z > 0.0f; }

/* The medium stack of a ray in air, as every camera ray starts. */
INLINE MediumStack air_medium(void) {
  MediumStack m;
  for (int k = 0; k < MEDIUM_STACK_SIZE; ++k) m.media[k] = NO_INDEX;
  m.count = 0;
  m.passes = 0;
  return m;
}

/* The material of the current medium (the highest priority in p, the latest entered among equals), or NO_INDEX
 * for air. It returns the material, not its slot in p.media, so no caller indexes the stack with a run-time value
 * after the loop (Mesa's rusticl 22.3 on llvmpipe crashed on that: README.md, "Devices"). */
INLINE uint current_medium(GLOBAL const Material* materials, MediumStack p) {
  uint best = NO_INDEX, best_priority = 0;
  for (uint i = 0; i < p.count; ++i) {
    uint material = p.media[i], priority = materials[material].priority;
    if (best == NO_INDEX || priority >= best_priority) best = material, best_priority = priority;
  }
  return best;
}

INLINE float medium_ior(GLOBAL const Material* materials, MediumStack p) {
  uint c = current_medium(materials, p);
  return c == NO_INDEX ? 1.0f : materials[c].ior;
}

/* The share of a ray's weight that survives `dist` through its current medium. */
INLINE float3 medium_transmittance(GLOBAL const Material* materials, MediumStack p, float dist) {
  if (!FEATURE(FEATURE_REFRACTION)) return make_float3(1.0f, 1.0f, 1.0f);
  uint c = current_medium(materials, p);
  if (c == NO_INDEX || !(dist > 0.0f)) return make_float3(1.0f, 1.0f, 1.0f);
  float3 a = to_float3(materials[c].absorption);
  if (a.x + a.y + a.z <= 0.0f) return make_float3(1.0f, 1.0f, 1.0f);
  return exp(-a * fmin(dist, 1e30f));
}

INLINE MediumStack push_medium(MediumStack p, uint material) {
  if (p.count < MEDIUM_STACK_SIZE) p.media[p.count++] = material;
  return p;
}

INLINE MediumStack pop_medium(MediumStack p, uint material) {
  for (int i = (int)p.count - 1; i >= 0; --i) {
    if (p.media[i] != material) continue;
    for (uint j = (uint)i; j + 1 < p.count; ++j) p.media[j] = p.media[j + 1];
    p.media[--p.count] = NO_INDEX;
    break;
  }
  return p;
}

/* What a ray meets at the surface of dielectric `material`: an interface from n1 to n2 (with `beyond`, the
 * state of a ray that crosses it), or nothing (pass = 1) when a higher-priority medium holds the point. */
typedef struct Interface {
  int pass;
  float n1, n2;
  MediumStack beyond;
} Interface;

INLINE Interface dielectric_interface(GLOBAL const Material* materials, MediumStack p, uint material, int entering) {
  Interface f;
  uint c = current_medium(materials, p);
  uint prio = materials[material].priority;
  if (entering) {
    f.beyond = push_medium(p, material);
    f.pass = c != NO_INDEX && prio < materials[c].priority;
    f.n1 = medium_ior(materials, p);
    f.n2 = materials[material].ior;
  } else {
    f.beyond = pop_medium(p, material);
    f.pass = c != NO_INDEX && c != material && prio < materials[c].priority;
    f.n1 = materials[material].ior;
    f.n2 = medium_ior(materials, f.beyond);
  }
  return f;
}

INLINE float max3(float3 v) { return fmax(v.x, fmax(v.y, v.z)); }

INLINE void kill_ray(GLOBAL Ray* r) {
  r->org = make_float4(0.0f, 0.0f, 0.0f, 0.0f);
  r->dir = make_float4(0.0f, 0.0f, 1.0f, -1.0f);
}

/* Writes child ray `r` with state `s` and media `m` (kept only with FEATURE_REFRACTION) if its weight and depth
 * allow; counts what it cuts. One of `share` glossy rays of a lobe is cut when the lobe's weight, share times its own,
 * is below the cutoff (each of N rays carries about 1 / N of it). */
INLINE void emit_child(SceneConstants sc, float3 org, float3 dir, PathState s, MediumStack m, uint kind, float share,
                       GLOBAL Ray* r, GLOBAL PathState* out, GLOBAL MediumStack* out_medium, GLOBAL uint* counters) {
  if (s.depth > sc.max_depth) {
    COUNT(counters, COUNTER_CUT_BY_DEPTH);
    return;
  }
  if (max3(to_float3(s.weight)) * share < sc.min_weight) {
    COUNT(counters, COUNTER_CUT_BY_WEIGHT);
    return;
  }
  s.kind = kind;
  r->org = make_float4(org.x, org.y, org.z, 0.0f);
  r->dir = make_float4(dir.x, dir.y, dir.z, RT_INFINITY);
  *out = s;
  if (FEATURE(FEATURE_REFRACTION)) {
    m.passes = 0; /* a real interaction */
    *out_medium = m;
  }
  COUNT(counters, kind == RAY_REFLECTION ? COUNTER_REFLECTION : COUNTER_REFRACTION);
}

/* A child's state: its weight, one level deeper, with a cone of width w at its origin and the given spread. */
INLINE PathState child_state(PathState p, float3 weight, float w, float spread) {
  p.weight = make_float4(weight.x, weight.y, weight.z, spread);
  p.depth += 1;
  p.cone_width = w;
  return p;
}

/* The ray continuing straight through a surface that is no interface (nested dielectrics); its cone goes on. */
INLINE void emit_pass_through(SurfacePoint sp, Interface f, PathState s, float3 weight, GLOBAL Ray* r,
                              GLOBAL PathState* out, GLOBAL MediumStack* out_medium, GLOBAL uint* counters) {
  MediumStack m = f.beyond;
  if (m.passes + 1 > MAX_PASSES) return;
  m.passes += 1;
  s.weight = make_float4(weight.x, weight.y, weight.z, s.weight.w);
  s.cone_width = sp.cone;
  float3 p = sp.p, ng = sp.ng, d = sp.dir;
  float3 o = offset_ray(p, -ng);
  r->org = make_float4(o.x, o.y, o.z, 0.0f);
  r->dir = make_float4(d.x, d.y, d.z, RT_INFINITY);
  *out = s;
  *out_medium = m;
  COUNT(counters, COUNTER_REFRACTION);
}

/* The glossy rays per lobe at a rough hit of path p: N (the material's, the scene's or --glossy-samples), or 1 once
 * the path has split (distribution ray tracing splits a path once, at its first rough hit; later rough hits take one
 * ray per lobe, which is as unbiased and keeps the tree from growing as N^depth). At most half the child slots. */
INLINE uint glossy_ray_count(SceneConstants sc, GLOBAL const Material* m, PathState p) {
  if ((p.sample & PATH_BRANCHED) != 0u) return 1u;
  uint n = sc.glossy_override || m->glossy_samples == 0u ? sc.glossy_samples : m->glossy_samples;
  return clamp(n, 1u, max(sc.child_slots / 2u, 1u));
}

/* Makes s, a copy of the path of a hit whose random-number key is `key`, glossy ray k of that hit: PATH_BRANCHED and
 * a key of its own (types.h, PathState). A camera sample's path keeps its sample in PATH_CAMERA_SAMPLE and takes a
 * hash of the key and k in PATH_BRANCH_KEY; an image point's path (POINT_SAMPLE) keeps its slot in `sample` and
 * takes the hash into `pixel`, which is its random-number key there. */
INLINE void make_glossy_child(PathState* s, uint key, uint k) {
  uint branch = pcg_hash(key ^ pcg_hash(k + 0x9e3779b9u));
  if ((s->sample & POINT_SAMPLE) != 0u) {
    s->sample |= PATH_BRANCHED;
    s->pixel = pcg_hash(s->pixel ^ branch);
  } else {
    s->sample = (key & PATH_CAMERA_SAMPLE) | PATH_BRANCHED | ((branch << 8) & PATH_BRANCH_KEY);
  }
}

/* The random-number key of a ray of the tree: one per camera sample (spp <= 256), depth and kind, and per glossy ray.
 */
INLINE uint path_random_key(PathState p) {
  uint sample = (p.sample & POINT_SAMPLE) != 0u ? 0u : p.sample; /* a point's rays: sample 0, whatever their slot */
  return sample + 1024u * (3u * (uint)p.depth + (uint)p.kind);
}

/* Children of a hit on Cook-Torrance material m with microfacet parameters mf (microfacet.h): a mirror's one reflected
 * and one refracted ray (the mirror direction, F(n.v); for metals exactly Whitted's Schlick metal), or a rough
 * surface's n reflected rays in slots [0, n) and, for transmissive materials, n refracted ones in [n, 2n), their
 * directions drawn from the visible normals on a stratified pattern (random.h stratified_2d), each weighing
 * F G2 / G1 / n (reflection) or (1 - F) transmission base G2 / G1 / n (refraction). Rays that would leave below the
 * geometric surface (or, refracted, above it) are not traced: that is the energy the masking already took. Thin-walled
 * materials transmit straight on (a mirror's) or along the reflected ray mirrored through the surface (a rough one's),
 * without entering a medium. */
INLINE void spawn_microfacet_children(GLOBAL const Material* materials, SceneConstants sc, GLOBAL const Material* m,
                                      Microfacet mf, SurfacePoint sp, PathState path, MediumStack medium, float3 weight,
                                      GLOBAL Ray* child_rays, GLOBAL PathState* child_paths,
                                      GLOBAL MediumStack* child_media, GLOBAL uint* counters) {
  float3 p = sp.p, ng = sp.ng, n = sp.n, d = sp.dir, v = -sp.dir;
  int transmits = FEATURE(FEATURE_REFRACTION) && mf.transmission > 0.0f && is_dielectric(m);
  int thin = transmits && m->thin;
  float share_t = (1.0f - mf.metallic) * mf.transmission;
  MediumStack beyond = medium;
  float n1 = 1.0f, n2 = mf.ior;
  if (transmits && !thin) {
    Interface f = dielectric_interface(materials, medium, sp.material, sp.front);
    n1 = f.n1, n2 = f.n2, beyond = f.beyond;
  }
  float cos_i = fmin(1.0f, fmax(0.0f, -dot(d, n)));
  if (microfacet_is_mirror(mf)) {
    float cos_t = refracted_cos(cos_i, n1, n2);
    float fd = microfacet_dielectric_fresnel(mf, cos_i, n1, n2);
    float3 wr = microfacet_specular_fresnel(mf, fd, cos_i);
    float3 r = reflect_dir(d, n);
    if (dot(r, ng) <= 0.0f) r = reflect_dir(d, ng);
    if (max3(wr) > 0.0f)
      emit_child(sc, offset_ray(p, ng), r,
                 child_state(path, weight * wr, sp.cone, reflected_spread(path.weight.w, sp.cone, sp.curvature)),
                 medium, RAY_REFLECTION, 1.0f, &child_rays[0], &child_paths[0], &child_media[0], counters);
    if (!transmits || (!thin && cos_t < 0.0f)) return;
    float3 wt = (share_t * (1.0f - fd)) * mf.base;
    float3 t = d;
    if (!thin) {
      t = refract_dir(d, n, n1, n2, cos_t);
      if (dot(t, ng) >= 0.0f) t = refract_dir(d, ng, n1, n2, refracted_cos(fmin(1.0f, -dot(d, ng)), n1, n2));
    }
    if (max3(wt) > 0.0f && isfinite3(t) && dot(t, ng) < 0.0f)
      emit_child(sc, offset_ray(p, -ng), t,
                 child_state(path, weight * wt, sp.cone,
                             refracted_spread(path.weight.w, sp.cone, sp.curvature, n1, n2, cos_i, fmax(cos_t, 0.0f))),
                 beyond, RAY_REFRACTION, 1.0f, &child_rays[1], &child_paths[1], &child_media[1], counters);
    return;
  }
  uint count = glossy_ray_count(sc, m, path);
  uint lobes = transmits ? 2u : 1u;
  if ((uint)path.depth + 1u > sc.max_depth) { /* every child would be cut: no need to draw them */
    COUNT_ADD(counters, COUNTER_CUT_BY_DEPTH, count * lobes);
    return;
  }
  uint key = path_random_key(path);
  float a2 = mf.alpha * mf.alpha, nv = fmax(cos_i, MICROFACET_MIN_COS);
  float inv = 1.0f / (float)count;
  float spread_r = reflected_spread(path.weight.w, sp.cone, sp.curvature);
  for (uint lobe = 0; lobe < lobes; ++lobe) {
    uint pattern = random_uint(path.pixel, key, lobe == 0u ? RANDOM_GLOSSY_REFLECTION : RANDOM_GLOSSY_REFRACTION);
    for (uint k = 0; k < count; ++k) {
      float u1, u2;
      stratified_2d(k, count, pattern, &u1, &u2);
      float3 h = ggx_sample_visible_normal(n, v, mf.alpha, u1, u2);
      float vh = dot(v, h);
      if (!(vh > 0.0f)) continue;
      float3 l = (2.0f * vh) * h - v; /* the mirror direction about h */
      PathState s = path;
      make_glossy_child(&s, key, 2u * k + lobe);
      uint slot = lobe * count + k;
      float fd = microfacet_dielectric_fresnel(mf, vh, n1, n2);
      if (lobe == 0u) {
        float nl = dot(n, l);
        if (!(nl > 0.0f) || dot(l, ng) <= 0.0f) continue;
        float3 w = microfacet_specular_fresnel(mf, fd, vh) * (ggx_sample_weight(nv, nl, a2) * inv);
        emit_child(sc, offset_ray(p, ng), l, child_state(s, weight * w, sp.cone, spread_r), medium, RAY_REFLECTION,
                   (float)count, &child_rays[slot], &child_paths[slot], &child_media[slot], counters);
        continue;
      }
      float3 t;
      float cos_t = 0.0f;
      if (thin) {
        t = l - (2.0f * dot(l, ng)) * ng; /* through the surface, as the reflected ray would leave */
      } else {
        cos_t = refracted_cos(vh, n1, n2);
        if (cos_t < 0.0f) continue; /* total internal reflection: the reflected rays carry all of it (F = 1) */
        t = refract_dir(d, h, n1, n2, cos_t);
      }
      float nt = -dot(n, t);
      if (!(nt > 0.0f) || !isfinite3(t) || dot(t, ng) >= 0.0f) continue;
      float3 w = ((share_t * (1.0f - fd)) * (ggx_sample_weight(nv, nt, a2) * inv)) * mf.base;
      emit_child(sc, offset_ray(p, -ng), t,
                 child_state(s, weight * w, sp.cone,
                             refracted_spread(path.weight.w, sp.cone, sp.curvature, n1, n2, cos_i, fmax(cos_t, 0.0f))),
                 beyond, RAY_REFRACTION, (float)count, &child_rays[slot], &child_paths[slot], &child_media[slot],
                 counters);
    }
  }
}

/* Reflection and refraction children of a hit sp on material m (sp.ng: geometric normal facing the incoming unit
 * direction sp.dir; sp.n: shading normal on the same side), for a ray with state `path` in `medium` and arriving
 * weight. The children's cones start with the width at the hit, their spread bent by the curvature (cone.h). */
INLINE void spawn_children(GLOBAL const Material* materials, SceneConstants sc, GLOBAL const Material* m, float3 od,
                           SurfacePoint sp, PathState path, MediumStack medium, float3 weight, GLOBAL Ray* child_rays,
                           GLOBAL PathState* child_paths, GLOBAL MediumStack* child_media, GLOBAL uint* counters) {
  uint material = sp.material;
  float3 p = sp.p, ng = sp.ng, n = sp.n, d = sp.dir;
  int front = sp.front;
  float cos_i = fmin(1.0f, fmax(0.0f, -dot(d, n)));
  float3 kr = to_float3(m->kr), kt = to_float3(m->kt);
  float3 wr = kr, wt = make_float3(0.0f, 0.0f, 0.0f);
  MediumStack beyond = medium;
  float n1 = 1.0f, n2 = 1.0f, cos_t = -1.0f;
  if (FEATURE(FEATURE_REFRACTION) && is_dielectric(m)) {
    Interface f = dielectric_interface(materials, medium, material, front);
    n1 = f.n1, n2 = f.n2, beyond = f.beyond;
    cos_t = refracted_cos(cos_i, n1, n2);
    int tir = cos_t < 0.0f;
    if (tir) COUNT(counters, COUNTER_TOTAL_INTERNAL);
    if (m->fresnel == FRESNEL_NONE) {
      wr = tir ? kr + kt : kr;
      wt = tir ? make_float3(0.0f, 0.0f, 0.0f) : kt;
    } else {
      float F = m->fresnel == FRESNEL_SCHLICK ? fresnel_schlick(cos_i, cos_t, n1, n2)
                                              : fresnel_dielectric(cos_i, cos_t, n1, n2); /* 1 under TIR */
      wr = kr * F;
      wt = kt * (1.0f - F);
    }
  } else if (m->highlight == HIGHLIGHT_METAL) {
    float3 one = make_float3(1.0f, 1.0f, 1.0f);
    wr = kr * (m->fresnel == FRESNEL_NONE ? od : od + (one - od) * schlick_weight(cos_i));
  } else if (m->fresnel != FRESNEL_NONE) {
    float n_out = FEATURE(FEATURE_REFRACTION) ? medium_ior(materials, medium) : 1.0f;
    float ct = refracted_cos(cos_i, n_out, m->ior);
    wr = kr * (m->fresnel == FRESNEL_SCHLICK ? fresnel_schlick(cos_i, ct, n_out, m->ior)
                                             : fresnel_dielectric(cos_i, ct, n_out, m->ior));
  }
  /* A shading normal may bend a child to the wrong side of the surface: then the geometric normal decides. */
  float3 r = reflect_dir(d, n);
  if (dot(r, ng) <= 0.0f) r = reflect_dir(d, ng);
  if (FEATURE(FEATURE_REFLECTION) && max3(wr) > 0.0f)
    emit_child(sc, offset_ray(p, ng), r,
               child_state(path, weight * wr, sp.cone, reflected_spread(path.weight.w, sp.cone, sp.curvature)), medium,
               RAY_REFLECTION, 1.0f, &child_rays[0], &child_paths[0], &child_media[0], counters);
  if (FEATURE(FEATURE_REFRACTION) && max3(wt) > 0.0f) {
    float3 t = refract_dir(d, n, n1, n2, cos_t);
    if (dot(t, ng) >= 0.0f) t = refract_dir(d, ng, n1, n2, refracted_cos(fmin(1.0f, -dot(d, ng)), n1, n2));
    if (isfinite3(t) && dot(t, ng) < 0.0f)
      emit_child(sc, offset_ray(p, -ng), t,
                 child_state(path, weight * wt, sp.cone,
                             refracted_spread(path.weight.w, sp.cone, sp.curvature, n1, n2, cos_i, fmax(cos_t, 0.0f))),
                 beyond, RAY_REFRACTION, 1.0f, &child_rays[1], &child_paths[1], &child_media[1], counters);
  }
}

#endif /* RAYTREE_RAY_TREE_H */
