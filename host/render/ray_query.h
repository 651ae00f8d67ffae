// ray_query.h: what a ray query (`raytree cast`, `raytree pick`, the benchmark's replays) takes and gives on
// either backend, and how its answers are numbered and written. The backends' casters are opencl/ray_caster.h
// and embree/cast_embree.h; query/cast.h picks one.
#pragma once

#include <string>
#include <vector>

#include "bvh/bvh_build.h"
#include "render/device_choices.h"
#include "scene/scene.h"

namespace raytree {

struct CastOptions {
  std::string backend = "opencl";  // or "embree"
  std::string device;              // OpenCL device selector
  bool any_hit = false;
  bool double_precision = false;  // OpenCL only; needs cl_khr_fp64
  bool kernel_cache = true;
  bool embree_watertight = false;   // Embree path: raytree's watertight triangle test instead of Embree's
  bool naive_intersection = false;  // OpenCL: Moeller-Trumbore and a plain slab test (not robust; reports only)
  BuildQuality bvh_quality = BuildQuality::medium;
  bool packets = false;   // OpenCL float32, watertight: trace consecutive rays as coherent packets (cast_rays_packet)
  DeviceChoices choices;  // OpenCL: overrides of the device profile (its work-group size; `packets` decides traversal)
};

struct CastStats {
  std::string device;
  double kernel_ms = 0.0, total_ms = 0.0;
};

// The user-facing primitive id: the kinds in the order of RT_PRIM_KINDS (triangles, spheres, planes, SDF objects),
// each in scene order.
uint prim_id(const Scene& scene, uint prim_ref);

// Writes exactly one line per ray: "t prim_id object_id u v", or "miss"; with any_hit, "1" or "0".
// Written whole or not at all.
void write_hits(const std::string& path, const Scene& scene, const std::vector<Hit>& hits, bool any_hit);

}  // namespace raytree
