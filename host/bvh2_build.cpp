// bvh2_build.cpp: rtcBuildBVH used as Embree's bvh_builder tutorial does: default arguments, node and leaf
// callbacks allocating from Embree's thread-local allocator, spare primitive capacity for spatial splits;
// then a depth-first flatten into Bvh2Node / prim_refs.
#include "bvh2_build.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "../kernels/bvh2.h"
#include "errors.h"

namespace raytree {
namespace {

struct BuildNode {
  bool leaf;
};
struct InnerNode : BuildNode {
  RTCBounds bounds[2];
  BuildNode* children[2];
};
struct LeafNode : BuildNode {
  unsigned count;
  unsigned refs[1];  // count entries, allocated in place
};

void* create_node(RTCThreadLocalAllocator alloc, unsigned int, void*) {
  auto* n = static_cast<InnerNode*>(rtcThreadLocalAlloc(alloc, sizeof(InnerNode), 16));
  n->leaf = false;
  n->children[0] = n->children[1] = nullptr;
  return n;
}

void set_children(void* node, void** children, unsigned int count, void*) {
  for (unsigned i = 0; i < count && i < 2; ++i) static_cast<InnerNode*>(node)->children[i] = static_cast<BuildNode*>(children[i]);
}

void set_bounds(void* node, const RTCBounds** bounds, unsigned int count, void*) {
  for (unsigned i = 0; i < count && i < 2; ++i) static_cast<InnerNode*>(node)->bounds[i] = *bounds[i];
}

void* create_leaf(RTCThreadLocalAllocator alloc, const RTCBuildPrimitive* prims, size_t count, void*) {
  size_t bytes = sizeof(LeafNode) + sizeof(unsigned) * (count ? count - 1 : 0);
  auto* n = static_cast<LeafNode*>(rtcThreadLocalAlloc(alloc, bytes, 16));
  n->leaf = true;
  n->count = unsigned(count);
  for (size_t i = 0; i < count; ++i) n->refs[i] = (prims[i].geomID << PRIM_KIND_SHIFT) | prims[i].primID;
  return n;
}

// Spatial splits: split the primitive's box (conservative for any primitive kind).
void split_primitive(const RTCBuildPrimitive* prim, unsigned int dim, float pos, RTCBounds* lb, RTCBounds* rb, void*) {
  lb->lower_x = rb->lower_x = prim->lower_x;
  lb->lower_y = rb->lower_y = prim->lower_y;
  lb->lower_z = rb->lower_z = prim->lower_z;
  lb->upper_x = rb->upper_x = prim->upper_x;
  lb->upper_y = rb->upper_y = prim->upper_y;
  lb->upper_z = rb->upper_z = prim->upper_z;
  (&lb->upper_x)[dim] = pos;
  (&rb->lower_x)[dim] = pos;
}

RTCBuildPrimitive make_prim(uint kind, uint index, glm::vec3 lo, glm::vec3 hi) {
  RTCBuildPrimitive p{};
  p.lower_x = lo.x, p.lower_y = lo.y, p.lower_z = lo.z, p.geomID = kind;
  p.upper_x = hi.x, p.upper_y = hi.y, p.upper_z = hi.z, p.primID = index;
  return p;
}

glm::vec3 v3(float4 v) { return glm::vec3(v.x, v.y, v.z); }

std::vector<RTCBuildPrimitive> scene_primitives(const Scene& scene) {
  std::vector<RTCBuildPrimitive> prims;
  prims.reserve(scene.triangles.size() + scene.spheres.size());
  for (size_t i = 0; i < scene.triangles.size(); ++i) {
    const Triangle& t = scene.triangles[i];
    glm::vec3 a = v3(t.v0), b = v3(t.v1), c = v3(t.v2);
    prims.push_back(make_prim(PRIM_TRIANGLE, uint(i), glm::min(a, glm::min(b, c)), glm::max(a, glm::max(b, c))));
  }
  for (size_t i = 0; i < scene.spheres.size(); ++i) {
    glm::vec3 c = v3(scene.spheres[i].center_radius);
    float r = scene.spheres[i].center_radius.w;
    prims.push_back(make_prim(PRIM_SPHERE, uint(i), c - glm::vec3(r), c + glm::vec3(r)));
  }
  for (size_t i = 0; i < scene.sdf_objects.size(); ++i)
    prims.push_back(make_prim(PRIM_SDF, uint(i), v3(scene.sdf_objects[i].lo), v3(scene.sdf_objects[i].hi)));
  return prims;
}

struct Flattener {
  Bvh2& out;
  void node(const BuildNode* n, const RTCBounds& b, uint index, int depth) {
    out.depth = std::max(out.depth, depth);
    Bvh2Node& dst = out.nodes[index];
    dst.lo_x = b.lower_x, dst.lo_y = b.lower_y, dst.lo_z = b.lower_z;
    dst.hi_x = b.upper_x, dst.hi_y = b.upper_y, dst.hi_z = b.upper_z;
    if (n->leaf) {
      auto* leaf = static_cast<const LeafNode*>(n);
      dst.first = uint(out.prim_refs.size());
      dst.count = leaf->count;
      out.prim_refs.insert(out.prim_refs.end(), leaf->refs, leaf->refs + leaf->count);
      return;
    }
    auto* inner = static_cast<const InnerNode*>(n);
    uint first = uint(out.nodes.size());
    out.nodes[index].first = first;
    out.nodes[index].count = 0;
    out.nodes.resize(out.nodes.size() + 2);
    for (int c = 0; c < 2; ++c) node(inner->children[c], inner->bounds[c], first + uint(c), depth + 1);
  }
};

RTCBounds root_bounds(const std::vector<RTCBuildPrimitive>& prims) {
  RTCBounds b{INFINITY, INFINITY, INFINITY, 0, -INFINITY, -INFINITY, -INFINITY, 0};
  for (const RTCBuildPrimitive& p : prims) {
    b.lower_x = std::min(b.lower_x, p.lower_x), b.upper_x = std::max(b.upper_x, p.upper_x);
    b.lower_y = std::min(b.lower_y, p.lower_y), b.upper_y = std::max(b.upper_y, p.upper_y);
    b.lower_z = std::min(b.lower_z, p.lower_z), b.upper_z = std::max(b.upper_z, p.upper_z);
  }
  return b;
}

}  // namespace

Bvh2 build_bvh2(const EmbreeDevice& device, const Scene& scene, BuildQuality quality) {
  Bvh2 out;
  auto t0 = std::chrono::steady_clock::now();
  std::vector<RTCBuildPrimitive> prims = scene_primitives(scene);
  if (prims.empty()) return out;
  RTCBounds bounds = root_bounds(prims);
  size_t count = prims.size();
  // Spatial splits need spare capacity in the primitive array (Embree's bvh_builder tutorial).
  if (quality == BuildQuality::high) prims.resize(2 * count);

  RTCBVH bvh = rtcNewBVH(device.get());
  RTCBuildArguments args = rtcDefaultBuildArguments();
  args.byteSize = sizeof(args);
  args.buildQuality = quality == BuildQuality::low ? RTC_BUILD_QUALITY_LOW
                      : quality == BuildQuality::high ? RTC_BUILD_QUALITY_HIGH
                                                      : RTC_BUILD_QUALITY_MEDIUM;
  args.maxBranchingFactor = 2;
  args.maxDepth = BVH2_STACK_SIZE - 8;
  args.sahBlockSize = 1;
  args.minLeafSize = 1;
  args.maxLeafSize = 4;
  args.traversalCost = 1.0f;
  args.intersectionCost = 1.0f;
  args.bvh = bvh;
  args.primitives = prims.data();
  args.primitiveCount = count;
  args.primitiveArrayCapacity = prims.size();
  args.createNode = create_node;
  args.setNodeChildren = set_children;
  args.setNodeBounds = set_bounds;
  args.createLeaf = create_leaf;
  args.splitPrimitive = split_primitive;
  void* root = rtcBuildBVH(&args);
  device.check("rtcBuildBVH");
  if (!root) {
    rtcReleaseBVH(bvh);
    throw RuntimeError("rtcBuildBVH returned no tree");
  }
  auto t1 = std::chrono::steady_clock::now();

  out.nodes.reserve(2 * count);
  out.nodes.resize(1);
  Flattener{out}.node(static_cast<const BuildNode*>(root), bounds, 0, 0);
  rtcReleaseBVH(bvh);  // frees every node allocated through the thread-local allocator
  if (out.depth >= BVH2_STACK_SIZE) throw RuntimeError("BVH deeper than the kernels' traversal stack");
  auto t2 = std::chrono::steady_clock::now();
  out.build_ms = std::chrono::duration<double, std::milli>(t1 - t0).count();
  out.flatten_ms = std::chrono::duration<double, std::milli>(t2 - t1).count();
  return out;
}

}  // namespace raytree
