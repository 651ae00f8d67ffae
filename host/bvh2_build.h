// bvh2_build.h: the "Bvh2" layout (kernels/types.h: Bvh2Node) built with Embree's rtcBuildBVH (SAH) over
// every bounded primitive of a scene (triangles, spheres and SDF objects by their bounds; infinite planes are tested beside the BVH),
// then flattened depth-first into plain arrays with the two children of a node stored side by side.
#pragma once

#include <vector>

#include "embree_device.h"
#include "scene.h"

namespace raytree {

enum class BuildQuality { low, medium, high };  // RTC_BUILD_QUALITY_*; high adds spatial splits

struct Bvh2 {
  std::vector<Bvh2Node> nodes;   // nodes[0] is the root; empty for a scene without bounded primitives
  std::vector<uint> prim_refs;   // (kind << PRIM_KIND_SHIFT) | index, referenced by leaves
  int depth = 0;                 // the longest root-to-leaf path, in edges
  double build_ms = 0.0, flatten_ms = 0.0;
};

Bvh2 build_bvh2(const EmbreeDevice& device, const Scene& scene, BuildQuality quality = BuildQuality::medium);

}  // namespace raytree
