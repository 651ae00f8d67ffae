/* intersect_shadow: scales each live shadow ray's radiance by the share that reaches its light (0 when
 * blocked): intersect_shadow.h's intersect_shadow_ray, one ray per work-item. Dead shadow rays (tmax < 0) are skipped.
 * intersect_shadow_packet: the same for opaque shadows (no transmissive shadows) of coherent rays, in packets
 * of PACKET_SIZE rays toward the same light: the shadow rays of `slots` per item are interleaved
 * (ray j of item i at i * slots + j), so packet p holds slot p % slots of PACKET_SIZE consecutive items. */
#include "bvh_packet.h"
#include "intersect_shadow.h"
#include "stages.h"

TRAVERSAL_KERNEL void intersect_shadow(KERNEL_PARAMS(intersect_shadow)) {
  uint i = get_global_id(0);
  if (i >= count) return;
  intersect_shadow_ray(scene_geometry(SCENE_GEOMETRY_ARGS), materials, transmissive, &shadow_rays[i], counters);
}

#ifdef RT_PACKETS /* float32, robust intersection only (bvh_packet.h) */
__kernel void intersect_shadow_packet(KERNEL_PARAMS(intersect_shadow_packet)) {
  uint p = get_global_id(0), items = count / slots;
  uint base = (p / slots) * PACKET_SIZE, slot = p % slots;
  if (base >= items) return;
  uint n = min((uint)PACKET_SIZE, items - base), live = 0;
  Ray r[PACKET_SIZE];
  Hit h[PACKET_SIZE];
  for (uint k = 0; k < n; ++k) {
    r[k] = shadow_rays[(base + k) * slots + slot].ray;
    live += ray_is_dead(r[k]) ? 0u : 1u;
  }
  if (live == 0) return;
  COUNT_ADD(counters, COUNTER_SHADOW, live);
  intersect_bvh_packet(scene_geometry(SCENE_GEOMETRY_ARGS), r, n, 1, h);
  for (uint k = 0; k < n; ++k) /* as intersect_shadow: scaled by (1, 1, 1, 0) when unblocked, by 0 when blocked */
    if (!ray_is_dead(r[k]))
      shadow_rays[(base + k) * slots + slot].radiance *=
          h[k].prim == PRIM_NONE ? (float4)(1.0f, 1.0f, 1.0f, 0.0f) : (float4)(0.0f);
}
#endif
