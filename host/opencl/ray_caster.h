// ray_caster.h: the OpenCL side of ray queries (kernels/cast_rays.cl): closest or any hit of arbitrary rays on one
// device, in float32 or float64.
#pragma once

#include <optional>
#include <vector>

#include "opencl/device_profile.h"
#include "opencl/device_scene.h"
#include "opencl/kernels.h"
#include "render/ray_query.h"

namespace raytree {

// The OpenCL side of cast_rays, set up once (device session, the cast_rays program, the scene's geometry on
// the device) and then cast any number of times: a benchmark replays the same rays without rebuilding.
class RayCaster {
 public:
  RayCaster(const Scene& scene, const CastOptions& options);
  // One Hit per ray, as cast_rays; any_hit overrides the options'. stats->kernel_ms is the kernel's own time
  // (event profiling), stats->total_ms includes the upload and read-back. packets: trace PACKET_SIZE
  // consecutive rays together (cast_rays_packet; the same hit distances), unless float64 or naive. Work-group
  // sizes are the device profile's (opencl/device_profile.h), or CastOptions::choices.work_group.
  std::vector<Hit> cast(const std::vector<Ray>& rays, bool any_hit, CastStats* stats = nullptr, bool packets = false);
  const DeviceGeometry& geometry() const { return geometry_; }
  const DeviceInfo& device() const { return cl_.device; }
  const DeviceProfile& profile() const { return profile_; }
  std::string describe() const;

 private:
  std::vector<Hit> cast_all(const std::vector<Ray>& rays, bool any_hit, CastStats& st, bool packets);

  OpenClSession cl_;
  DeviceProfile profile_;
  std::optional<Kernels> kernels_;  // kernels/cast_rays.cl (packets: float32 and robust only)
  DeviceGeometry geometry_;
};

}  // namespace raytree
