/* cast_rays: the ray-query kernel behind `raytree cast`: the closest hit (any_hit == 0) or any hit of each
 * ray, naming its primitive by reference (bvh.h: hit_ref). Built as float32, or as float64 with -DRT_DOUBLE (the
 * real-type switch in compat.h). cast_rays_packet: the same answers for coherent rays, PACKET_SIZE consecutive rays per
 * work-item (bvh_packet.h; float32 builds only). */
#include "bvh_packet.h"
#include "stages.h"

TRAVERSAL_KERNEL void cast_rays(KERNEL_PARAMS(cast_rays)) {
  uint i = get_global_id(0);
  if (i >= count) return;
  SceneGeometry g = scene_geometry(SCENE_GEOMETRY_ARGS);
  Hit h = intersect_bvh(g, rays[i], (int)any_hit);
  h.prim = hit_ref(g, h.prim);
  hits[i] = h;
}

#ifdef RT_PACKETS /* float32, robust intersection only (bvh_packet.h) */
__kernel void cast_rays_packet(KERNEL_PARAMS(cast_rays_packet)) {
  intersect_packet_item(scene_geometry(SCENE_GEOMETRY_ARGS), rays, hits, get_global_id(0) * PACKET_SIZE, count,
                        (int)any_hit, 1);
}
#endif
