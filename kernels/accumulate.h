/* accumulate.h: the accumulate stage, written once for the kernels (kernels/accumulate.cl) and the Embree path
 * (host/embree/render_embree.cpp): which frame slot a camera sample's radiance goes to, and the radiance of one ray of
 * the tree: its local radiance plus its live shadow rays', in slot order (the order of every sum is fixed, so an image
 * is the same bit for bit run after run). */
#ifndef RAYTREE_ACCUMULATE_H
#define RAYTREE_ACCUMULATE_H

#include "types.h"

/* The frame slot of camera sample `sample` of pixel `pixel` (a path's sample: its low bits, types.h PathState): the
 * pixel's own (sample_slots 1: the box filter sums a pixel's samples there), or one per sample, pixel * sample_slots +
 * sample, for kernels/filter.h's reconstruction. */
INLINE uint frame_slot(uint pixel, uint sample, uint sample_slots) {
  return sample_slots > 1u ? pixel * sample_slots + (sample & PATH_CAMERA_SAMPLE) : pixel;
}

/* The frame slot a path adds to: frame_slot of its pixel's index in the frame window (FrameWindow, types.h: the whole
 * image, or a region and its margin) and its camera sample; a point's slot in its pass (POINT_SAMPLE). */
INLINE uint path_frame_slot(PathState p, FrameWindow w, uint sample_slots) {
  if (p.sample & POINT_SAMPLE) return p.sample & ~(POINT_SAMPLE | PATH_BRANCHED);
  return frame_slot((p.pixel / w.image_width - w.y0) * w.width + p.pixel % w.image_width - w.x0, p.sample,
                    sample_slots);
}

/* c plus the radiance of the live ones of shadow[0 .. shadow_slots), in slot order (ShadowRay.radiance is already
 * scaled by what reaches the light: intersect_shadow.h). */
INLINE float4 add_shadow_radiance(float4 c, GLOBAL const ShadowRay* shadow, uint shadow_slots) {
  for (uint j = 0; j < shadow_slots; ++j)
    if (!ray_is_dead(shadow[j].ray)) c = c + shadow[j].radiance;
  return c;
}

#endif /* RAYTREE_ACCUMULATE_H */
