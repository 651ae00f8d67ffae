/* reconstruct: the last stage of a filtered render. Each pixel of `out` (the image, or a region of it) is the filtered
 * mean of the camera samples around it (kernels/filter.h), which accumulate stored one per sample for the pixels of
 * the frame window (`out` and the margin the filter reaches); one work item per pixel, one writer per pixel, sums in a
 * fixed order. */
#include "filter.h"
#include "stages.h"

__kernel void reconstruct(KERNEL_PARAMS(reconstruct)) {
  uint i = get_global_id(0);
  if (i >= out.width * out.height) return;
  image[i] =
      reconstruct_pixel(cam, filter, samples, window, (int)(out.x0 + i % out.width), (int)(out.y0 + i / out.width));
}
