/* gbuffer.h: the G-buffer (AOVs) of a camera ray's primary hit, written once for the kernels (shade_surface.cl,
 * at depth 0) and the Embree path. It reads the same SurfacePoint and object colour the shading reads, so the
 * AOVs describe exactly the surface that was shaded. Depth is the distance along the ray (t times the length of
 * its direction); the normal is the shading normal turned toward the ray; albedo is Od (material_color). */
#ifndef RAYTREE_GBUFFER_H
#define RAYTREE_GBUFFER_H

#include "surface.h"

INLINE GBufferSample gbuffer_miss(void) {
  GBufferSample s;
  s.position = make_float4(0.0f, 0.0f, 0.0f, RT_INFINITY);
  s.normal = make_float4(0.0f, 0.0f, 0.0f, 0.0f);
  s.albedo = make_float4(0.0f, 0.0f, 0.0f, 0.0f);
  s.object = NO_INDEX;
  s.material = NO_INDEX;
  s.prim = PRIM_NONE;
  s.pad = 0u;
  return s;
}

INLINE GBufferSample gbuffer_sample(SceneGeometry g, ShadingData sd, Ray ray, Hit hit) {
  if (hit.prim == PRIM_NONE) return gbuffer_miss();
  SurfacePoint sp = surface_point(g, sd, ray, hit);
  float3 od = material_color(sd, &sd.materials[sp.material], sp);
  GBufferSample s;
  s.position = make_float4(sp.p.x, sp.p.y, sp.p.z, hit.t * length(to_float3(ray.dir)));
  s.normal = make_float4(sp.n.x, sp.n.y, sp.n.z, 0.0f);
  s.albedo = make_float4(od.x, od.y, od.z, 0.0f);
  s.object = sp.object;
  s.material = sp.material;
  s.prim = hit_ref(g, hit.prim);
  s.pad = 0u;
  return s;
}

/* Whether the ray with state p writes its pixel's G-buffer: the camera ray of the pixel's G-buffer sample
 * (camera_gbuffer_sample), at its first surface (not a pass-through continuation). */
INLINE int writes_gbuffer(PathState p, MediumStack m, uint gbuffer_sample_index) {
  return p.depth == 0u && m.passes == 0u && p.sample == gbuffer_sample_index;
}

#endif /* RAYTREE_GBUFFER_H */
