// bvh_build.h: the "Bvh" layout (kernels/types.h: BvhNode) built with Embree's rtcBuildBVH (SAH) over
// every bounded primitive of a scene (triangles, spheres and SDF objects by their bounds; infinite planes are
// tested beside the BVH), up to eight children per node (maxBranchingFactor BVH_WIDTH), then flattened into plain
// arrays: inner nodes hold their children's boxes side by side, a node's inner children lie side by side and so do
// its leaves' ranges of prim_refs (each child named by an offset in one byte), and leaf_prims
// copies each reference with its triangle or sphere in leaf order, the kernels' only copy of those on the device.
#pragma once

#include <string>
#include <vector>

#include "bvh/embree_device.h"
#include "scene/scene.h"

namespace raytree {

enum class BuildQuality { low, medium, high };  // RTC_BUILD_QUALITY_*; high adds spatial splits

// "low", "medium" or "high", as the command line spells them.
inline const char* build_quality_name(BuildQuality q) {
  return q == BuildQuality::low ? "low" : q == BuildQuality::high ? "high" : "medium";
}
// The command line's choices, from build_quality_name.
inline std::vector<std::string> build_quality_names() {
  return {build_quality_name(BuildQuality::low), build_quality_name(BuildQuality::medium),
          build_quality_name(BuildQuality::high)};
}
inline BuildQuality parse_build_quality(const std::string& name) {
  return name == "low" ? BuildQuality::low : name == "high" ? BuildQuality::high : BuildQuality::medium;
}

struct Bvh {
  std::vector<BvhNode> nodes;        // nodes[0] is the root; empty for a scene without bounded primitives
  std::vector<uint> prim_refs;       // prim_ref(kind, index), referenced by leaves
  std::vector<LeafPrim> leaf_prims;  // what the kernels read for prim_refs[i]: its reference, a triangle's or sphere's
                                     // copy; a hit names the copy (kernels/bvh.h: hit_ref)
  std::vector<TriangleOwner> triangle_owners;  // what the leaf triangles' v0.w name (kernels/types.h: LeafTriangle)
  int depth = 0;                               // the longest root-to-leaf path, in edges
  double build_ms = 0.0, flatten_ms = 0.0;
};

Bvh build_bvh(const EmbreeDevice& device, const Scene& scene, BuildQuality quality = BuildQuality::medium);

}  // namespace raytree
