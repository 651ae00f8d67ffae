/* reconstruct: the last stage of a filtered render. Each pixel of the image is the filtered mean of the camera
 * samples around it (kernels/filter.h), which accumulate stored one per sample; one work item per pixel, one
 * writer per pixel, sums in a fixed order. */
#include "filter.h"
#include "stages.h"

__kernel void reconstruct(KERNEL_PARAMS(reconstruct)) {
  uint i = get_global_id(0);
  if (i >= cam.width * cam.height) return;
  image[i] = reconstruct_pixel(cam, filter, samples, (int)(i % cam.width), (int)(i / cam.width));
}
