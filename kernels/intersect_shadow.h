/* intersect_shadow.h: the intersect_shadow stage, written once for the kernels (kernels/intersect_shadow.cl) and the
 * Embree path (host/embree/render_embree.cpp): what of a shadow ray's radiance reaches its light. Both trace through
 * scene_intersect (bvh.h), the BVH in the kernels and Embree under it on the host, so only traversal differs. */
#ifndef RAYTREE_INTERSECT_SHADOW_H
#define RAYTREE_INTERSECT_SHADOW_H

#include "ray_tree.h"

/* The material of the primitive a reference names, whatever its kind (types.h: RT_PRIM_KINDS). */
#define PRIM_MATERIAL_OF_KIND(KIND, name, Type, field, feature, bounded, what) \
  if (kind == PRIM_##KIND) return g.field[index].material;
INLINE uint prim_material(SceneGeometry g, uint ref) {
  uint kind = prim_kind(ref), index = prim_index(ref);
  /* the device holds only the leaf-order copies of these */
  if (kind == PRIM_TRIANGLE) return triangle_at(g, index).material;
  if (kind == PRIM_SPHERE) return sphere_at(g, index)->material;
  RT_PRIM_KINDS(PRIM_MATERIAL_OF_KIND)
  return NO_INDEX;
}

#define MAX_SHADOW_CROSSINGS 16

/* The share of a shadow ray's radiance that reaches its light: 0 when an opaque surface is in the way.
 * With transmissive shadows, each transparent surface crossed scales it by its kt (no bending: Whitted's
 * shadows are straight), up to MAX_SHADOW_CROSSINGS surfaces. */
INLINE float3 shadow_transmittance(SceneGeometry g, GLOBAL const Material* materials, Ray r, uint transmissive) {
  float3 zero = make_float3(0.0f, 0.0f, 0.0f), t = make_float3(1.0f, 1.0f, 1.0f);
  if (!FEATURE(FEATURE_TRANSMISSIVE_SHADOWS) || !transmissive)
    return scene_intersect(g, r, 1).prim == PRIM_NONE ? t : zero;
  for (int i = 0; i < MAX_SHADOW_CROSSINGS; ++i) {
    Hit h = scene_intersect(g, r, 0);
    if (h.prim == PRIM_NONE) return t;
    GLOBAL const Material* m = &materials[prim_material(g, h.prim)];
    if (!is_dielectric(m)) return zero;
    t = t * to_float3(m->kt);
    if (max3(t) <= 0.0f) return zero;
    r.org.w = nextafter(h.t, RT_INFINITY); /* go on beyond this surface (tmin is inclusive) */
  }
  return zero;
}

/* The stage for one shadow ray: a live one (types.h ray_is_dead) is counted (COUNTER_SHADOW) and its radiance scaled by
 * what reaches its light (0 when blocked); a dead one is left as it is. */
INLINE void intersect_shadow_ray(SceneGeometry g, GLOBAL const Material* materials, uint transmissive,
                                 GLOBAL ShadowRay* s, GLOBAL uint* counters) {
  Ray r = s->ray;
  if (ray_is_dead(r)) return;
  COUNT(counters, COUNTER_SHADOW);
  float3 t = shadow_transmittance(g, materials, r, transmissive);
  s->radiance = s->radiance * make_float4(t.x, t.y, t.z, 0.0f);
}

#endif /* RAYTREE_INTERSECT_SHADOW_H */
