// device_profile.h: what raytree chooses per OpenCL device, and why. The traversal of coherent rays (packets
// of 16 in float16 lanes, kernels/bvh_packet.h, or one ray per work-item, kernels/bvh.h), the work-group sizes
// of the one-item and one-packet launches, the most rays of a wavefront chunk, and where the traversal stack
// lives. Each choice comes from the device's properties where the answer is known (a GPU runs one ray per SIMT
// lane), else from a short measurement on a small built-in mesh (a few ms once the calibration kernel is built),
// cached beside the kernel binaries ($XDG_CACHE_HOME/raytree/profile-*.txt) and kept for the process; an
// option (DeviceChoices) overrides each. The same device, driver and kernels always get the same profile from the
// cache, so renders stay reproducible run after run.
#pragma once

#include <string>
#include <vector>

#include "opencl/device_scene.h"
#include "render/device_choices.h"

namespace raytree {

struct DeviceProfile {
  bool packets = true;             // coherent rays in packets (LAUNCH_PACKETS kernels); else one ray per work-item
  size_t item_group = 64;          // work-items per work-group of LAUNCH_ITEMS kernels
  size_t packet_group = 8;         // work-items (packets) per work-group of LAUNCH_PACKETS kernels
  size_t batch_rays = 0;           // the most rays of one wavefront chunk (RayQueues also fits it to the memory)
  size_t step_bytes = 0;           // CPUs: the most bytes one step of a wave reads and writes (0: no such cap)
  bool gpu_shape = false;          // group sizes rounded to each kernel's preferred work-group multiple (SIMT devices)
  bool no_auto_vectorize = false;  // traversal kernels not vectorized across work-items (Intel's CPU runtime: a fault)
  std::string traversal_from, group_from;         // why: "rule: ...", "measured: ...", "cached: ...", "option"
  double single_mrays = 0.0, packet_mrays = 0.0;  // the measurement, where there was one (calibration mesh)
  std::string describe() const;                   // one line, for --stats
  std::vector<std::string> lines() const;         // one choice per line, for `raytree devices`
};

// The profile of the session's device with `choices` applied. The first call for a device in a process reads
// the cache or measures (building kernels/cast_rays.cl); later calls return the same answer.
DeviceProfile device_profile(OpenClSession& cl, const DeviceChoices& choices = {});

// Why the device's driver cannot render a scene with these feature bits (kernels/types.h) and image textures, or
// trace packets, right; "" when no such fault is known. Known: Mesa's rusticl before 23 (22.3 on llvmpipe)
// renders refraction and image textures wrongly, and its packets miss the answer for rays with NaN or infinite
// components (README.md, "Devices"). render_opencl and RayCaster refuse such work with this message unless
// $RAYTREE_ALLOW_KNOWN_FAULTS=1 (known_fault_allowed).
std::string known_driver_fault(const DeviceInfo& device, uint features, bool image_textures, bool packets = false);
bool known_fault_allowed();

// One measured alternative (`raytree devices --profile`): traversal and work-group size, and its rate.
struct ProfileRun {
  bool packets = false;
  size_t group = 0;
  double mrays = 0.0, ms = 0.0;
};

// Every traversal and work-group size on `rays` (coherent: in 4x4 pixel tiles, as a render traces camera rays)
// against `scene`, closest hit, median of `runs` after a warm-up: the figures behind the profile's choices.
std::vector<ProfileRun> measure_profile_choices(OpenClSession& cl, const Scene& scene, const std::vector<Ray>& rays,
                                                int runs);

// The calibration mesh and its coherent camera rays (a bumpy sphere filling a 128x128 view, rays in tile order).
Scene calibration_scene();
std::vector<Ray> calibration_rays(int width, int height);

}  // namespace raytree
