// cast.h: ray queries on a scene's geometry (`raytree cast`): closest or any hit of arbitrary rays, on an
// OpenCL device in float32 or float64, or on the Embree path. Camera and lights are ignored.
#pragma once

#include <string>
#include <vector>

#include "bvh4_build.h"
#include "device_scene.h"
#include "ray_file.h"
#include "scene.h"

namespace raytree {

struct CastOptions {
  std::string backend = "opencl";  // or "embree"
  std::string device;              // OpenCL device selector
  bool any_hit = false;
  bool double_precision = false;   // OpenCL only; needs cl_khr_fp64
  bool kernel_cache = true;
  bool embree_watertight = false;
  bool naive_intersection = false;  // OpenCL: Moeller-Trumbore and a plain slab test (not robust; reports only)  // Embree path: raytree's watertight triangle test instead of Embree's
  BuildQuality bvh_quality = BuildQuality::medium;
  bool packets = false;  // OpenCL float32, watertight: trace consecutive rays as coherent packets (cast_rays_packet)
};

struct CastStats {
  std::string device;
  double kernel_ms = 0.0, total_ms = 0.0;
};

// The OpenCL side of cast_rays, set up once (device session, the cast_rays program, the scene's geometry on
// the device) and then cast any number of times: a benchmark replays the same rays without rebuilding.
class RayCaster {
 public:
  RayCaster(const Scene& scene, const CastOptions& options);
  // One Hit per ray, as cast_rays; any_hit overrides the options'. stats->kernel_ms is the kernel's own time
  // (event profiling), stats->total_ms includes the upload and read-back. packets: trace PACKET_SIZE
  // consecutive rays together (cast_rays_packet; the same hit distances), unless float64 or naive.
  std::vector<Hit> cast(const std::vector<Ray>& rays, bool any_hit, CastStats* stats = nullptr, bool packets = false);
  const DeviceGeometry& geometry() const { return geometry_; }
  const DeviceInfo& device() const { return cl_.device; }
  std::string describe() const;

 private:
  std::vector<Hit> cast_all(const std::vector<Ray>& rays, bool any_hit, CastStats& st, bool packets);

  OpenClSession cl_;
  bool double_precision_, naive_;
  cl::Kernel kernel_, packet_kernel_;  // packet_kernel_: null in float64 and naive builds
  DeviceGeometry geometry_;
};

// One Hit per ray (prim == PRIM_NONE for a miss). Rays with NaN/inf components, zero directions or
// tmin > tmax are misses.
std::vector<Hit> cast_rays(const Scene& scene, const std::vector<Ray>& rays, const CastOptions& options,
                           CastStats* stats = nullptr);

// The user-facing primitive id: triangles first, then spheres, then planes, in scene order.
uint prim_id(const Scene& scene, uint prim_ref);

// Writes exactly one line per ray: "t prim_id object_id u v", or "miss"; with any_hit, "1" or "0".
// Written whole or not at all.
void write_hits(const std::string& path, const Scene& scene, const std::vector<Hit>& hits, bool any_hit);

}  // namespace raytree
