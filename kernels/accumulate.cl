/* accumulate: adds the radiance of queue items [first, first + count) (each item's local radiance plus
 * its sc.shadow_slots live shadow rays) to their slot of the frame (accumulate.h: path_frame_slot): frame[pixel]
 * (sample_slots == 1: the box filter sums a pixel's samples here), or frame[pixel * sample_slots + sample] (one slot
 * per camera sample, for kernels/reconstruct.cl's filters), the pixel counted in the frame window. Queues are kept in
 * pixel order and, within a pixel, in sample order, so the items of one slot are contiguous: the first item of each run
 * sums the run and is the only writer of that slot in this pass. The order of every sum is fixed, so the image is the
 * same bit for bit run after run. */
#include "accumulate.h"
#include "stages.h"

/* The slot of queue item i's camera sample, counted in the frame window. */
INLINE uint item_slot(__global const PathState* p, FrameWindow window, uint sample_slots) {
  return path_frame_slot(*p, window, sample_slots);
}

__kernel void accumulate(KERNEL_PARAMS(accumulate)) {
  uint i = get_global_id(0);
  if (i >= count) return;
  uint slot = item_slot(&paths[first + i], window, sample_slots);
  if (i > 0 && item_slot(&paths[first + i - 1], window, sample_slots) == slot) return;
  float4 sum = (float4)(0.0f);
  for (uint j = i; j < count && item_slot(&paths[first + j], window, sample_slots) == slot; ++j)
    sum += add_shadow_radiance(local_radiance[j], &shadow_rays[j * shadow_slots], shadow_slots);
  frame[slot] += sum;
}
