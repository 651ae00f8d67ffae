// intersect_test.cpp: the ray/primitive tests of kernels/intersect.h and the traversal of kernels/bvh.h,
// on the host, against hand-computed answers.
#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <tuple>

#include "bvh/bvh_build.h"
#include "kernels/bvh.h"
#include "render/host_shading.h"
#include "test_util.h"
#include "util/errors.h"

namespace raytree {
namespace {

TEST(Intersect, TriangleHitDistanceAndBarycentrics) {
  float t, u, v;
  ASSERT_TRUE(ray_triangle(make_float3(0.25f, 0.25f, 5), make_float3(0, 0, -1), 0, INFINITY, make_float3(0, 0, 0),
                           make_float3(1, 0, 0), make_float3(0, 1, 0), &t, &u, &v));
  EXPECT_FLOAT_EQ(t, 5.0f);
  EXPECT_FLOAT_EQ(u, 0.25f);
  EXPECT_FLOAT_EQ(v, 0.25f);
}

TEST(Intersect, TriangleMissOutsideAndBehindAndBeyondTmax) {
  float t, u, v;
  float3 a = make_float3(0, 0, 0), b = make_float3(1, 0, 0), c = make_float3(0, 1, 0);
  EXPECT_FALSE(ray_triangle(make_float3(0.8f, 0.8f, 5), make_float3(0, 0, -1), 0, INFINITY, a, b, c, &t, &u, &v));
  EXPECT_FALSE(ray_triangle(make_float3(0.2f, 0.2f, 5), make_float3(0, 0, 1), 0, INFINITY, a, b, c, &t, &u, &v));
  EXPECT_FALSE(ray_triangle(make_float3(0.2f, 0.2f, 5), make_float3(0, 0, -1), 0, 4.0f, a, b, c, &t, &u, &v));
}

// A ray through the shared edge of two triangles hits exactly one or both, never neither.
TEST(Intersect, TriangleSharedEdgeIsWatertight) {
  float3 a = make_float3(0, 0, 0), b = make_float3(1, 0, 0), c = make_float3(1, 1, 0), d = make_float3(0, 1, 0);
  int misses = 0;
  for (int i = 0; i <= 1000; ++i) {
    float s = float(i) / 1000.0f;
    float3 o = make_float3(s, s, 3.0f);  // on the diagonal a-c
    float t, u, v;
    bool h1 = ray_triangle(o, make_float3(0, 0, -1), 0, INFINITY, a, b, c, &t, &u, &v);
    bool h2 = ray_triangle(o, make_float3(0, 0, -1), 0, INFINITY, a, c, d, &t, &u, &v);
    misses += !(h1 || h2);
  }
  EXPECT_EQ(misses, 0);
}

TEST(Intersect, SphereNearRootAndFromInside) {
  float t;
  ASSERT_TRUE(ray_sphere(make_float3(0, 0, 10), make_float3(0, 0, -1), 0, INFINITY, make_float3(0, 0, 0), 2.0f, &t));
  EXPECT_FLOAT_EQ(t, 8.0f);
  ASSERT_TRUE(ray_sphere(make_float3(0, 0, 0), make_float3(0, 0, -1), 0, INFINITY, make_float3(0, 0, 0), 2.0f, &t));
  EXPECT_FLOAT_EQ(t, 2.0f);
  ASSERT_TRUE(ray_sphere(make_float3(0, 0, 10), make_float3(0, 0, -2), 0, INFINITY, make_float3(0, 0, 0), 2.0f, &t));
  EXPECT_FLOAT_EQ(t, 4.0f);  // t in units of an unnormalised direction
  EXPECT_FALSE(ray_sphere(make_float3(0, 3, 10), make_float3(0, 0, -1), 0, INFINITY, make_float3(0, 0, 0), 2.0f, &t));
}

// Haines et al. (Ray Tracing Gems ch. 7): a small sphere far away is hit where the textbook formula loses it.
TEST(Intersect, SphereSmallAndFar) {
  float t;
  ASSERT_TRUE(
      ray_sphere(make_float3(0, 0, 0), make_float3(0, 0, 1), 0, INFINITY, make_float3(0, 0.0005f, 1e4f), 0.001f, &t));
  EXPECT_NEAR(t, 1e4f - 0.001f * std::sqrt(1.0f - 0.25f), 0.01f);
}

TEST(Intersect, PlaneHitAndParallelMiss) {
  float t;
  float4 plane = make_float4(0, 1, 0, -1);  // y = -1
  ASSERT_TRUE(ray_plane(make_float3(0, 1, 0), make_float3(0, -1, 0), 0, INFINITY, plane, &t));
  EXPECT_FLOAT_EQ(t, 2.0f);
  EXPECT_FALSE(ray_plane(make_float3(0, 1, 0), make_float3(1, 0, 0), 0, INFINITY, plane, &t));
}

TEST(Intersect, BoxAxisParallelRaysAndSignedZeros) {
  float3 lo = make_float3(0, 0, 0), hi = make_float3(1, 1, 1);
  // Direction with +0 and -0 components, origin inside the slab of those axes: a hit.
  float3 d = make_float3(0.0f, -0.0f, 1.0f);
  EXPECT_EQ(ray_box(make_float3(0.5f, 0.5f, -1), safe_inverse3(d), 0, INFINITY, lo, hi), 1.0f);
  // Origin exactly on a face, moving within it: no NaN, and the box is not culled.
  EXPECT_NE(ray_box(make_float3(0.0f, 0.5f, -1), safe_inverse3(d), 0, INFINITY, lo, hi), INFINITY);
  // Outside the slab of a zero component: a miss.
  EXPECT_EQ(ray_box(make_float3(1.5f, 0.5f, -1), safe_inverse3(d), 0, INFINITY, lo, hi), INFINITY);
  // Starting inside the box.
  EXPECT_EQ(ray_box(make_float3(0.5f, 0.5f, 0.5f), safe_inverse3(d), 0, INFINITY, lo, hi), 0.0f);
}

TEST(Intersect, OffsetRayLeavesTheSurfaceAtAnyScale) {
  for (float scale : {1.0f, 1e3f, 1e6f}) {
    float3 p = make_float3(scale, -scale, 0.5f * scale);
    float3 n = normalize(make_float3(1, 2, -3));
    float3 q = offset_ray(p, n);
    EXPECT_GT(dot(q - p, n), 0.0f) << scale;
    EXPECT_LT(length(q - p), 1e-4f * scale) << scale;
  }
}

// The flattened Bvh finds the same closest hit as testing every primitive (the scene's own, by reference), naming
// its leaf copy of that primitive (bvh.h: hit_ref).
TEST(Bvh, TraversalMatchesBruteForce) {
  Scene s;
  uint m = test::add_material(s, default_material(), "m");
  unsigned seed = 1;
  auto rnd = [&] { return float((seed = seed * 1664525u + 1013904223u) >> 8) / float(1 << 24); };
  for (int i = 0; i < 300; ++i) {
    glm::vec3 c(rnd() * 10 - 5, rnd() * 10 - 5, rnd() * 10 - 5);
    s.triangles.push_back(make_triangle(to_float4(c), to_float4(c + glm::vec3(rnd(), rnd(), rnd())),
                                        to_float4(c + glm::vec3(rnd(), rnd(), rnd())), m, 0));
    if (i % 10 == 0) test::add_sphere(s, c, 0.3f * rnd() + 0.05f, m);
  }
  EmbreeDevice dev;
  for (BuildQuality q : {BuildQuality::low, BuildQuality::medium, BuildQuality::high}) {
    Bvh bvh = build_bvh(dev, s, q);
    SceneGeometry g = host_geometry(s, &bvh), flat = host_geometry(s);
    for (int r = 0; r < 500; ++r) {
      Ray ray{make_float4(rnd() * 16 - 8, rnd() * 16 - 8, -12, 0),
              make_float4(rnd() * 0.6f - 0.3f, rnd() * 0.6f - 0.3f, 1, INFINITY)};
      Hit hit = intersect_bvh(g, ray, 0);
      float best = INFINITY;
      uint best_ref = PRIM_NONE;
      for (uint i = 0; i < s.triangles.size() + s.spheres.size(); ++i) {
        uint ref = i < s.triangles.size() ? i : prim_ref(PRIM_SPHERE, uint(i - s.triangles.size()));
        float tmax = best;
        Hit h{};
        if (intersect_prim(flat, ref, to_float3(ray.org), to_float3(ray.dir), triangle_ray(to_float3(ray.dir)), 0.0f,
                           &tmax, &h))
          best = h.t, best_ref = ref;
      }
      ASSERT_EQ(hit_ref(g, hit.prim), best_ref) << "ray " << r;
      if (best_ref != PRIM_NONE) {
        ASSERT_LT(prim_index(hit.prim), bvh.leaf_prims.size()) << "ray " << r;
        EXPECT_EQ(bvh.prim_refs[prim_index(hit.prim)], best_ref) << "ray " << r;
        EXPECT_EQ(hit.t, best);
      }
      Hit any = intersect_bvh(g, ray, 1);
      EXPECT_EQ(any.prim == PRIM_NONE, best_ref == PRIM_NONE);
    }
  }
}

// The exact bounds of the primitives under reference `ref` of bvh (a leaf or an inner node).
PrimBounds subtree_bounds(const Scene& s, const Bvh& bvh, uint ref) {
  PrimBounds b{glm::vec3(INFINITY), glm::vec3(-INFINITY)};
  auto add = [&](PrimBounds p) { b.lo = glm::min(b.lo, p.lo), b.hi = glm::max(b.hi, p.hi); };
  if (bvh_is_leaf(ref)) {
    for (uint i = 0; i < bvh_leaf_count(ref); ++i) add(prim_bounds_of(s, bvh.prim_refs[bvh_leaf_first(ref) + i]));
  } else {
    for (int c = 0; c < BVH_WIDTH; ++c)
      if (bvh.nodes[ref].child[c] != BVH_CHILD_NONE) add(subtree_bounds(s, bvh, bvh_child(&bvh.nodes[ref], c)));
  }
  return b;
}

// The quantized child boxes (types.h: BvhNode) hold the primitives beneath them exactly, also as a device that
// flushes subnormal results would read them, and are no looser than a step or two per side; on scenes whose
// coordinates are tiny, subnormal, negative, far from zero, flat or huge.
TEST(Bvh, QuantizedBoxesHoldTheirPrimitives) {
  struct Case {
    const char* what;
    glm::vec3 centre;
    float spread, size;
  };
  for (Case k : {Case{"unit", {0, 0, 0}, 10, 1}, Case{"tiny", {0, 0, 0}, 1e-30f, 1e-31f},
                 Case{"subnormal", {0, 0, 0}, 1e-39f, 1e-40f}, Case{"far", {-3e7f, 1e6f, 5e4f}, 100, 1},
                 Case{"huge", {0, 0, 0}, 5e37f, 1e37f}, Case{"flat", {1, 2, 3}, 10, 0}}) {
    Scene s;
    uint m = test::add_material(s, default_material(), "m");
    unsigned seed = 7;
    auto rnd = [&] { return float((seed = seed * 1664525u + 1013904223u) >> 8) / float(1 << 24) - 0.5f; };
    for (int i = 0; i < 400; ++i) {
      glm::vec3 c = k.centre + k.spread * glm::vec3(rnd(), rnd(), k.size == 0 ? 0 : rnd());
      glm::vec3 e1 = k.size * glm::vec3(rnd(), rnd(), rnd()), e2 = k.size * glm::vec3(rnd(), rnd(), rnd());
      if (k.size == 0) e1 = glm::vec3(1, 0, 0), e2 = glm::vec3(0, 1, 0);  // all in the plane z = 3
      s.triangles.push_back(make_triangle(to_float4(c), to_float4(c + e1), to_float4(c + e2), m, 0));
    }
    EmbreeDevice dev;
    Bvh bvh = build_bvh(dev, s);
    ASSERT_FALSE(bvh.nodes.empty()) << k.what;
    size_t children = 0;
    for (const BvhNode& n : bvh.nodes) {
      const ushort* lo[3] = {n.lo_x, n.lo_y, n.lo_z};
      const ushort* hi[3] = {n.hi_x, n.hi_y, n.hi_z};
      for (int c = 0; c < BVH_WIDTH; ++c) {
        if (n.child[c] == BVH_CHILD_NONE) continue;
        ++children;
        PrimBounds exact = subtree_bounds(s, bvh, bvh_child(&n, c));
        for (int a = 0; a < 3; ++a) {
          float l = bvh_plane(&n, lo[a], a, c), h = bvh_plane(&n, hi[a], a, c);
          auto flush = [](float x) { return std::fabs(x) < FLT_MIN ? 0.0f : x; };
          ASSERT_LE(l, exact.lo[a]) << k.what << " axis " << a;
          ASSERT_LE(flush(l), exact.lo[a]) << k.what << " axis " << a;
          ASSERT_GE(h, exact.hi[a]) << k.what << " axis " << a;
          ASSERT_GE(flush(h), exact.hi[a]) << k.what << " axis " << a;
          float step = bvh_step(&n, a);
          EXPECT_LE(exact.lo[a] - l, 2 * step + 2 * FLT_MIN) << k.what << " axis " << a;
          EXPECT_LE(h - exact.hi[a], 2 * step + 2 * FLT_MIN) << k.what << " axis " << a;
        }
      }
    }
    EXPECT_GE(children, 400u / BVH_MAX_LEAF) << k.what;
  }
}

// The child bytes (types.h: BvhNode) name every node once and every primitive reference once, in a tree of mixed
// kinds and in one that is a single leaf under the root (one sphere).
TEST(Bvh, ChildBytesNameEveryNodeAndReferenceOnce) {
  for (int spheres : {1, 500}) {
    Scene s;
    uint m = test::add_material(s, default_material(), "m");
    unsigned seed = 11;
    auto rnd = [&] { return float((seed = seed * 1664525u + 1013904223u) >> 8) / float(1 << 24) - 0.5f; };
    for (int i = 0; spheres > 1 && i < 3000; ++i) {
      glm::vec3 c = 40.0f * glm::vec3(rnd(), rnd(), rnd());
      s.triangles.push_back(make_triangle(to_float4(c), to_float4(c + glm::vec3(rnd(), rnd(), 0)),
                                          to_float4(c + glm::vec3(0, rnd(), rnd())), m, 0));
    }
    for (int i = 0; i < spheres; ++i) test::add_sphere(s, 40.0f * glm::vec3(rnd(), rnd(), rnd()), 0.3f, m);
    EmbreeDevice dev;
    Bvh bvh = build_bvh(dev, s);
    std::vector<int> node_seen(bvh.nodes.size()), ref_seen(bvh.prim_refs.size());
    std::vector<std::pair<uint, int>> todo{{0u, 0}};
    node_seen[0] = 1;
    int depth = 0;
    while (!todo.empty()) {
      auto [index, d] = todo.back();
      todo.pop_back();
      const BvhNode& n = bvh.nodes[index];
      bool empty_seen = false;
      for (int c = 0; c < BVH_WIDTH; ++c) {
        if (n.child[c] == BVH_CHILD_NONE) {
          empty_seen = true;
          continue;
        }
        ASSERT_FALSE(empty_seen) << "children fill the slots from 0, node " << index;
        uint ref = bvh_child(&n, c);
        depth = std::max(depth, d + 1);
        if (!bvh_is_leaf(ref)) {
          ASSERT_LT(ref, bvh.nodes.size());
          ASSERT_EQ(node_seen[ref]++, 0) << "node " << ref;
          todo.push_back({ref, d + 1});
          continue;
        }
        ASSERT_LE(bvh_leaf_count(ref), BVH_MAX_LEAF);
        for (uint i = 0; i < bvh_leaf_count(ref); ++i) {
          ASSERT_LT(bvh_leaf_first(ref) + i, bvh.prim_refs.size());
          ASSERT_EQ(ref_seen[bvh_leaf_first(ref) + i]++, 0) << "reference " << bvh_leaf_first(ref) + i;
        }
      }
    }
    EXPECT_EQ(std::count(node_seen.begin(), node_seen.end(), 1), std::ptrdiff_t(bvh.nodes.size())) << spheres;
    EXPECT_EQ(std::count(ref_seen.begin(), ref_seen.end(), 1), std::ptrdiff_t(bvh.prim_refs.size())) << spheres;
    EXPECT_EQ(bvh.prim_refs.size(), s.triangles.size() + s.spheres.size()) << spheres;
    EXPECT_EQ(depth, bvh.depth) << spheres;
    if (spheres == 1) {
      EXPECT_EQ(bvh.nodes.size(), 1u);  // one leaf under the root
    }
  }
}

// A scene wider than float's range (whose extent neither Embree's builder nor the quantized boxes can hold) is
// refused with an error that names the axis.
TEST(Bvh, SceneWiderThanFloatIsRefused) {
  Scene s;
  uint m = test::add_material(s, default_material(), "m");
  s.triangles.push_back(
      make_triangle(make_float4(-3e38f, 0, 0, 0), make_float4(-3e38f, 1, 0, 0), make_float4(-3e38f, 0, 1, 0), m, 0));
  s.triangles.push_back(
      make_triangle(make_float4(3e38f, 0, 0, 0), make_float4(3e38f, 1, 0, 0), make_float4(3e38f, 0, 1, 0), m, 0));
  EmbreeDevice dev;
  try {
    build_bvh(dev, s);
    FAIL() << "built a BVH 6e38 wide";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("spans more than float's range on the x axis"), std::string::npos) << e.what();
  }
}

// The leaf copies (types.h: LeafTriangle) give shading back every field of the scene's triangles, through one owner
// per (material, object, shading) triple, and every triangle has one.
TEST(Bvh, LeafTrianglesGiveBackTheSceneTriangles) {
  Scene s;
  uint m0 = test::add_material(s, default_material(), "m0"), m1 = test::add_material(s, default_material(), "m1");
  TriangleAttributes a{};
  s.triangle_attributes.push_back(a);
  for (int i = 0; i < 60; ++i) {
    glm::vec3 c(float(i % 7), float(i % 5), float(i));
    Triangle t = make_triangle(to_float4(c), to_float4(c + glm::vec3(1, 0, 0)), to_float4(c + glm::vec3(0, 1, 0)),
                               i % 2 ? m1 : m0, uint(i % 3));
    if (i % 4 == 0) t.attributes = 0, t.shading = i % 8 ? SHADING_PHONG : SHADING_GOURAUD;
    s.triangles.push_back(t);
  }
  EmbreeDevice dev;
  Bvh bvh = build_bvh(dev, s);
  SceneGeometry g = host_geometry(s, &bvh);
  std::set<std::tuple<uint, uint, uint>> triples;
  std::vector<int> copies(s.triangles.size());
  ASSERT_EQ(bvh.leaf_prims.size(), s.triangles.size());
  for (uint c = 0; c < bvh.leaf_prims.size(); ++c) {
    uint ref = hit_ref(g, prim_ref(PRIM_TRIANGLE, c)), i = prim_index(ref);
    ASSERT_EQ(prim_kind(ref), PRIM_TRIANGLE);
    ASSERT_LT(i, s.triangles.size());
    ++copies[i];
    const Triangle& want = s.triangles[i];
    Triangle got = triangle_at(g, c);
    triples.insert({want.material, want.object, want.shading});
    EXPECT_EQ(got.v0.x, want.v0.x) << i;
    EXPECT_EQ(got.v1.y, want.v1.y) << i;
    EXPECT_EQ(got.v2.z, want.v2.z) << i;
    EXPECT_EQ(got.material, want.material) << i;
    EXPECT_EQ(got.object, want.object) << i;
    EXPECT_EQ(got.shading, want.shading) << i;
    EXPECT_EQ(got.attributes, want.attributes) << i;
  }
  EXPECT_EQ(bvh.triangle_owners.size(), triples.size());
  EXPECT_EQ(std::count(copies.begin(), copies.end(), 1), std::ptrdiff_t(s.triangles.size()));
}

TEST(Bvh, RaysWithNanOrInfinityAreMisses) {
  Scene s;
  test::add_sphere(s, {0, 0, 0}, 1.0f, test::add_material(s, default_material(), "m"));
  EmbreeDevice dev;
  Bvh bvh = build_bvh(dev, s);
  SceneGeometry g = host_geometry(s, &bvh);
  float nan = std::nanf("");
  EXPECT_EQ(intersect_bvh(g, Ray{make_float4(0, 0, 5, 0), make_float4(nan, 0, -1, INFINITY)}, 0).prim, PRIM_NONE);
  EXPECT_EQ(intersect_bvh(g, Ray{make_float4(INFINITY, 0, 5, 0), make_float4(0, 0, -1, INFINITY)}, 0).prim, PRIM_NONE);
  EXPECT_EQ(intersect_bvh(g, Ray{make_float4(0, 0, 5, 0), make_float4(0, 0, 0, INFINITY)}, 0).prim, PRIM_NONE);
  EXPECT_NE(intersect_bvh(g, Ray{make_float4(0, 0, 5, 0), make_float4(0, 0, -1, INFINITY)}, 0).prim, PRIM_NONE);
}

}  // namespace
}  // namespace raytree
