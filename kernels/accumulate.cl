/* accumulate: adds the radiance of queue items [first, first + count) (each item's local radiance plus
 * its sc.shadow_slots live shadow rays) to their slot of the frame (camera.h: path_frame_slot): frame[pixel]
 * (sample_slots == 1: the box filter sums a pixel's samples here), or frame[pixel * sample_slots + sample] (one slot
 * per camera sample, for kernels/reconstruct.cl's filters), the pixel counted in the frame window. Queues are kept in
 * pixel order and, within a pixel, in sample order, so the items of one slot are contiguous: the first item of each run
 * sums the run and is the only writer of that slot in this pass. The order of every sum is fixed, so the image is the
 * same bit for bit run after run. */
#include "camera.h"
#include "stages.h"

INLINE float4 item_radiance(uint i, uint shadow_slots, __global const float4* local_radiance,
                            __global const ShadowRay* shadow_rays) {
  float4 c = local_radiance[i];
  for (uint j = 0; j < shadow_slots; ++j) {
    __global const ShadowRay* s = &shadow_rays[i * shadow_slots + j];
    if (s->ray.dir.w >= 0.0f) c += s->radiance;
  }
  return c;
}

__kernel void accumulate(KERNEL_PARAMS(accumulate)) {
  uint i = get_global_id(0);
  if (i >= count) return;
  uint slot = path_frame_slot(paths[first + i], window, sample_slots);
  if (i > 0 && path_frame_slot(paths[first + i - 1], window, sample_slots) == slot) return;
  float4 sum = (float4)(0.0f);
  for (uint j = i; j < count && path_frame_slot(paths[first + j], window, sample_slots) == slot; ++j)
    sum += item_radiance(j, shadow_slots, local_radiance, shadow_rays);
  frame[slot] += sum;
}
