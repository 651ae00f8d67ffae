// device_choices.h: what a user may set of the choices the OpenCL device profile makes per device
// (host/opencl/device_profile.h). Each left at its default takes the profile's choice.
#pragma once

#include <cstddef>

namespace raytree {

// How coherent rays (camera rays and their shadow rays) are traced on OpenCL: as the device profile chooses, in
// packets of 16 per work-item (kernels/bvh_packet.h), or one ray per work-item like every other ray.
enum class Traversal { profile, packets, single };

struct DeviceChoices {
  Traversal traversal = Traversal::profile;
  size_t work_group = 0;  // work-items per work-group of the one-item-per-work-item kernels; 0: the profile's
};

}  // namespace raytree
