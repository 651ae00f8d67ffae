// bvh_build.cpp: rtcBuildBVH used as Embree's bvh_builder tutorial does: default arguments, node and leaf
// callbacks allocating from Embree's thread-local allocator, spare primitive capacity for spatial splits;
// Embree builds the 8-wide tree itself (maxBranchingFactor BVH_WIDTH). Then a flatten into BvhNode / prim_refs: each
// node's inner children allocated side by side and its leaves' primitives appended side by side, so that a child byte
// names either by an offset (kernels/types.h: BvhNode). The flatten counts each subtree first, so that subtrees are
// then written in parallel where a depth-first walk would put them.
#include "bvh/bvh_build.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_group.h>

#include <algorithm>
#include <cfloat>
#include <chrono>
#include <cmath>
#include <cstring>
#include <map>
#include <tuple>

#include "kernels/bvh.h"
#include "scene/floating_origin.h"
#include "util/errors.h"

namespace raytree {
namespace {

struct BuildNode {
  bool leaf;
};
struct InnerNode : BuildNode {
  unsigned count;
  RTCBounds bounds[BVH_WIDTH];
  BuildNode* children[BVH_WIDTH];
  // Set by the flatten's count: the subtree's inner nodes below this one, its primitive references, and the longest
  // path from this node to a leaf, in edges.
  unsigned nodes_below, prims, height;
};
struct LeafNode : BuildNode {
  unsigned count;
  unsigned refs[1];  // count entries, allocated in place
};

void* create_node(RTCThreadLocalAllocator alloc, unsigned int, void*) {
  auto* n = static_cast<InnerNode*>(rtcThreadLocalAlloc(alloc, sizeof(InnerNode), 16));
  n->leaf = false;
  n->count = 0;
  return n;
}

void set_children(void* node, void** children, unsigned int count, void*) {
  auto* n = static_cast<InnerNode*>(node);
  n->count = std::min(count, unsigned(BVH_WIDTH));
  for (unsigned i = 0; i < n->count; ++i) n->children[i] = static_cast<BuildNode*>(children[i]);
}

void set_bounds(void* node, const RTCBounds** bounds, unsigned int count, void*) {
  for (unsigned i = 0; i < count && i < BVH_WIDTH; ++i) static_cast<InnerNode*>(node)->bounds[i] = *bounds[i];
}

void* create_leaf(RTCThreadLocalAllocator alloc, const RTCBuildPrimitive* prims, size_t count, void*) {
  size_t bytes = sizeof(LeafNode) + sizeof(unsigned) * (count ? count - 1 : 0);
  auto* n = static_cast<LeafNode*>(rtcThreadLocalAlloc(alloc, bytes, 16));
  n->leaf = true;
  n->count = unsigned(count);
  for (size_t i = 0; i < count; ++i) n->refs[i] = prim_ref(prims[i].geomID, prims[i].primID);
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

RTCBuildPrimitive make_prim(uint kind, uint index, PrimBounds b) {
  RTCBuildPrimitive p{};
  p.lower_x = b.lo.x, p.lower_y = b.lo.y, p.lower_z = b.lo.z, p.geomID = kind;
  p.upper_x = b.hi.x, p.upper_y = b.hi.y, p.upper_z = b.hi.z, p.primID = index;
  return p;
}

// Every primitive of the bounded kinds (RT_PRIM_KINDS), kind after kind.
std::vector<RTCBuildPrimitive> scene_primitives(const Scene& scene) {
  std::vector<RTCBuildPrimitive> prims;
  for_each_prim_kind(scene, [&](const PrimKind& k, const auto& v) {
    if (!k.bounded) return;
    for (size_t i = 0; i < v.size(); ++i) prims.push_back(make_prim(k.kind, uint(i), prim_bounds(v[i])));
  });
  return prims;
}

// Quantizes one axis of the child boxes lo[c], hi[c] (c < count) into dst (kernels/types.h: BvhNode): the smallest
// step that reaches them all, each plane rounded outward and checked with the device's float operations (bvh.h:
// bvh_plane), also as a device that flushes subnormal results to zero would compute it, so the quantized box holds
// the exact one on every device. Returns false where 65535 of the largest step cannot reach the farthest plane.
bool quantize_axis(BvhNode& dst, int axis, const float* lo, const float* hi, unsigned count, ushort* qlo, ushort* qhi) {
  float lo_min = INFINITY, hi_max = -INFINITY;
  for (unsigned c = 0; c < count; ++c) lo_min = std::min(lo_min, lo[c]), hi_max = std::max(hi_max, hi[c]);
  // A subnormal origin would be read as zero where a device flushes: the nearest normal float below instead.
  float origin = std::fabs(lo_min) < FLT_MIN ? (lo_min < 0 ? -FLT_MIN : 0.0f) : lo_min;
  double extent = double(hi_max) - double(origin);
  // The smallest step with 65535 steps >= extent, from 2^-126 (the smallest normal float) to 2^127 (a product past
  // FLT_MAX is infinity on every device alike, and the checks below see it). frexp: extent / 65535 = mantissa
  // 2^exponent, mantissa in [0.5, 1).
  int exponent = 0;
  double mantissa = std::frexp(extent / 65535.0, &exponent);
  for (int biased = std::max(1, exponent - (mantissa == 0.5 ? 1 : 0) + 127); biased <= 254; ++biased) {
    float step = std::ldexp(1.0f, biased - 127);
    double per_step = std::ldexp(1.0, 127 - biased);  // exact
    auto below = [&](unsigned q, float b) {
      float x = origin + float(q) * step;
      return x <= b && (std::fabs(x) >= FLT_MIN || 0.0f <= b);
    };
    auto above = [&](unsigned q, float b) {
      float x = origin + float(q) * step;
      return x >= b && (std::fabs(x) >= FLT_MIN || 0.0f >= b);
    };
    bool reached = true;
    for (unsigned c = 0; c < count && reached; ++c) {
      double l = std::floor((double(lo[c]) - origin) * per_step), h = std::ceil((double(hi[c]) - origin) * per_step);
      unsigned ql = unsigned(std::clamp(l, 0.0, 65535.0)), qh = unsigned(std::clamp(h, 0.0, 65535.0));
      while (ql > 0 && !below(ql, lo[c])) --ql;
      while (qh < 65535 && !above(qh, hi[c])) ++qh;
      reached = below(ql, lo[c]) && above(qh, hi[c]);
      qlo[c] = ushort(ql), qhi[c] = ushort(qh);
    }
    if (!reached) continue;
    dst.origin[axis] = origin;
    dst.exponents |= uint(biased) << (8 * axis);
    return true;
  }
  return false;
}

// Sets the boxes of dst's first count children.
void set_child_bounds(BvhNode& dst, const RTCBounds* b, unsigned count) {
  float lo[3][BVH_WIDTH], hi[3][BVH_WIDTH];
  for (unsigned c = 0; c < count; ++c) {
    lo[0][c] = b[c].lower_x, lo[1][c] = b[c].lower_y, lo[2][c] = b[c].lower_z;
    hi[0][c] = b[c].upper_x, hi[1][c] = b[c].upper_y, hi[2][c] = b[c].upper_z;
  }
  ushort* qlo[3] = {dst.lo_x, dst.lo_y, dst.lo_z};
  ushort* qhi[3] = {dst.hi_x, dst.hi_y, dst.hi_z};
  dst.exponents = 0;
  for (int a = 0; a < 3; ++a)
    if (!quantize_axis(dst, a, lo[a], hi[a], count, qlo[a], qhi[a]))
      throw RuntimeError("a BVH node's extent does not fit its quantized boxes");  // build_bvh checked it
}

// Subtrees of fewer inner nodes than this are written by the task that reaches them.
constexpr unsigned kParallelNodes = 512;

// The layout of a depth-first walk that writes a node, then its leaves' primitives, then its inner children side by
// side at the end of the nodes, then each of those children's subtrees in turn: child k of a node whose children
// start at node F and whose leaves end at reference P has its own children after F + (inner children) + the nodes
// below children 0 .. k-1, and its leaves' references after P + the references of those subtrees.
struct Flattener {
  Bvh& out;
  // Sets n's nodes_below, prims and height from its subtree; checks its leaves.
  static void count(InnerNode* n) {
    n->nodes_below = n->prims = 0;
    n->height = 1;
    for (unsigned c = 0; c < n->count; ++c) {
      if (n->children[c]->leaf) {
        auto* leaf = static_cast<const LeafNode*>(n->children[c]);
        if (leaf->count == 0 || leaf->count > BVH_MAX_LEAF)
          throw RuntimeError("rtcBuildBVH made a leaf of " + std::to_string(leaf->count) + " primitives");
        n->prims += leaf->count;
        continue;
      }
      auto* inner = static_cast<InnerNode*>(n->children[c]);
      count(inner);
      n->nodes_below += 1 + inner->nodes_below;
      n->prims += inner->prims;
      n->height = std::max(n->height, 1 + inner->height);
    }
  }
  // Writes n as node `index`, its children from node `first_node` and its leaves' references from `first_prim`;
  // then its inner children's subtrees, in parallel where they are large.
  void node(const InnerNode* n, uint index, uint first_node, uint first_prim) {
    BvhNode dst{};
    dst.first_prim = first_prim;
    dst.first_node = first_node;
    const InnerNode* inner[BVH_WIDTH];
    unsigned inner_count = 0;
    uint prim = first_prim;  // at most (BVH_WIDTH - 1) * BVH_MAX_LEAF past first_prim
    for (unsigned c = 0; c < n->count; ++c) {
      if (!n->children[c]->leaf) {
        inner[inner_count] = static_cast<const InnerNode*>(n->children[c]);
        dst.child[c] = uchar(BVH_CHILD_NODE | inner_count++);
        continue;
      }
      auto* leaf = static_cast<const LeafNode*>(n->children[c]);
      std::copy(leaf->refs, leaf->refs + leaf->count, out.prim_refs.begin() + prim);
      dst.child[c] = uchar(BVH_CHILD_LEAF | (leaf->count - 1) << BVH_CHILD_COUNT_SHIFT | (prim - first_prim));
      prim += leaf->count;
    }
    set_child_bounds(dst, n->bounds, n->count);
    out.nodes[index] = dst;
    uint next_node = first_node + inner_count, next_prim = prim;
    tbb::task_group tasks;
    for (unsigned k = 0; k < inner_count; ++k) {
      const InnerNode* child = inner[k];
      uint at = first_node + k, nodes = next_node, prims = next_prim;
      if (child->nodes_below >= kParallelNodes)
        tasks.run([this, child, at, nodes, prims] { node(child, at, nodes, prims); });
      else
        node(child, at, nodes, prims);
      next_node += child->nodes_below;
      next_prim += child->prims;
    }
    tasks.wait();
  }
  // The root is always an inner node (node 0), even when the whole tree is one leaf.
  void root(const BuildNode* n, const RTCBounds& bounds) {
    InnerNode parent;
    InnerNode* top = &parent;
    if (n->leaf) {
      parent.leaf = false;
      parent.count = 1;
      parent.bounds[0] = bounds;
      parent.children[0] = const_cast<BuildNode*>(n);
    } else {
      top = static_cast<InnerNode*>(const_cast<BuildNode*>(n));
    }
    count(top);
    if (top->prims > BVH_FIRST_MASK) throw RuntimeError("too many BVH primitive references for the Bvh layout");
    out.depth = int(top->height);
    out.nodes.resize(1 + size_t(top->nodes_below));
    out.prim_refs.resize(top->prims);
    node(top, 0, 1, 0);
  }
};

// prim_refs in leaf order with each triangle and sphere copied beside its reference (kernels/types.h: LeafPrim); with
// spatial splits a primitive is in several leaves, and has a copy in each. The copies are made in parallel; the
// triangles' owners then in leaf order, each (material, object, shading) numbered where it is first seen.
void leaf_prims(const Scene& scene, Bvh& out) {
  using Key = std::tuple<uint, uint, uint>;  // (material, object, shading)
  size_t n = out.prim_refs.size();
  out.leaf_prims.assign(n, LeafPrim{});
  std::vector<Key> keys(n);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 4096), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t i = r.begin(); i < r.end(); ++i) {
      uint ref = out.prim_refs[i], index = prim_index(ref);
      LeafPrim& p = out.leaf_prims[i];
      if (prim_kind(ref) == PRIM_TRIANGLE) {
        const Triangle& t = scene.triangles[index];
        keys[i] = Key{t.material, t.object, t.shading};
        p.triangle = LeafTriangle{t.v0, t.v1, t.v2};
        std::memcpy(&p.triangle.v1.w, &t.attributes, sizeof(uint));
      } else if (prim_kind(ref) == PRIM_SPHERE) {
        p.sphere = scene.spheres[index];
      }
      std::memcpy(&p.triangle.v2.w, &ref, sizeof ref);
    }
  });
  out.triangle_owners.clear();
  std::map<Key, uint> owners;  // key -> its index in triangle_owners
  Key last_key;
  uint last_owner = NO_INDEX;
  for (size_t i = 0; i < n; ++i) {
    if (prim_kind(out.prim_refs[i]) != PRIM_TRIANGLE) continue;
    if (keys[i] != last_key || last_owner == NO_INDEX) {  // neighbours in leaf order mostly share their owner
      auto owner = owners.try_emplace(keys[i], uint(out.triangle_owners.size()));
      if (owner.second)
        out.triangle_owners.push_back(
            TriangleOwner{std::get<0>(keys[i]), std::get<1>(keys[i]), std::get<2>(keys[i]), 0});
      last_key = keys[i], last_owner = owner.first->second;
    }
    std::memcpy(&out.leaf_prims[i].triangle.v0.w, &last_owner, sizeof(uint));
  }
}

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

Bvh build_bvh(const EmbreeDevice& device, const Scene& scene, BuildQuality quality) {
  Bvh out;
  auto t0 = std::chrono::steady_clock::now();
  std::vector<RTCBuildPrimitive> prims = scene_primitives(scene);
  if (prims.empty()) return out;
  RTCBounds bounds = root_bounds(prims);
  check_float_extent(scene);  // Embree's binning and the quantized boxes take the extent in float
  size_t count = prims.size();
  // Spatial splits need spare capacity in the primitive array (Embree's bvh_builder tutorial).
  if (quality == BuildQuality::high) prims.resize(2 * count);

  RTCBVH bvh = rtcNewBVH(device.get());
  RTCBuildArguments args = rtcDefaultBuildArguments();
  args.byteSize = sizeof(args);
  args.buildQuality = quality == BuildQuality::low    ? RTC_BUILD_QUALITY_LOW
                      : quality == BuildQuality::high ? RTC_BUILD_QUALITY_HIGH
                                                      : RTC_BUILD_QUALITY_MEDIUM;
  args.maxBranchingFactor = BVH_WIDTH;
  args.maxDepth = BVH_MAX_DEPTH - 8;  // Embree's large leaves (over maxLeafSize at the depth limit) add up to 8
  args.sahBlockSize = 1;
  args.minLeafSize = 1;
  args.maxLeafSize = 4;
  args.traversalCost = 1.0f;
  // One triangle test costs about half an 8-wide node test here: at 1.0 the dragon's leaves held 1.14 triangles on
  // average and its tree 163k nodes; at 0.5, 1.36 and 109k nodes, 95.8 instead of 110 B per triangle, and one ray's
  // traversal 3-9% faster on PoCL (bench/TRAVERSAL.md). Any other kind costs a node test or more (a sphere in a
  // packet is tested lane by lane, an SDF object is marched): at 0.5 soft_shadows.json's three spheres shared one
  // leaf and its packets slowed by a third, so a scene with other bounded kinds keeps 1.0.
  bool triangles_only = std::all_of(prims.begin(), prims.begin() + count,
                                    [](const RTCBuildPrimitive& p) { return p.geomID == PRIM_TRIANGLE; });
  args.intersectionCost = triangles_only ? 0.5f : 1.0f;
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

  Flattener{out}.root(static_cast<const BuildNode*>(root), bounds);
  rtcReleaseBVH(bvh);  // frees every node allocated through the thread-local allocator
  if (out.depth > BVH_MAX_DEPTH) throw RuntimeError("BVH deeper than the kernels' traversal stack");
  leaf_prims(scene, out);
  auto t2 = std::chrono::steady_clock::now();
  out.build_ms = std::chrono::duration<double, std::milli>(t1 - t0).count();
  out.flatten_ms = std::chrono::duration<double, std::milli>(t2 - t1).count();
  return out;
}

}  // namespace raytree
