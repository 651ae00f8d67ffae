/* intersect_closest: the nearest hit of rays [first, first + count) of a ray queue, into hits[0, count)
 * (prim == PRIM_NONE for a miss, else a triangle or sphere by its leaf copy: bvh.h hit_ref), one ray per work-item
 * (bvh.h).
 * intersect_closest_packet: the same for coherent rays (camera rays), PACKET_SIZE consecutive queue items
 * per work-item (bvh_packet.h). */
#include "bvh_packet.h"
#include "stages.h"

TRAVERSAL_KERNEL void intersect_closest(KERNEL_PARAMS(intersect_closest)) {
  uint i = get_global_id(0);
  if (i >= count) return;
  hits[i] = intersect_bvh(scene_geometry(SCENE_GEOMETRY_ARGS), rays[first + i], 0);
}

#ifdef RT_PACKETS /* float32, robust intersection only (bvh_packet.h) */
__kernel void intersect_closest_packet(KERNEL_PARAMS(intersect_closest_packet)) {
  intersect_packet_item(scene_geometry(SCENE_GEOMETRY_ARGS), rays + first, hits, get_global_id(0) * PACKET_SIZE, count,
                        0, 0);
}
#endif
