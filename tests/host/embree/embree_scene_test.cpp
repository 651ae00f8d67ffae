// embree_scene_test.cpp: Embree's user geometries run the kernels' own per-primitive test (intersect_prim), so an
// SDF object traced by Embree gives the kernels' hits and is counted as the kernels count it: the same marches,
// steps, most steps of one march and capped marches, into the counters the query is given, with none into a query
// without counters.
#include <gtest/gtest.h>

#include <random>

#include "embree/embree_scene.h"
#include "render/host_shading.h"
#include "scene/sdf_build.h"
#include "test_util.h"

namespace raytree {
namespace {

TEST(EmbreeScene, SdfObjectIsTracedAndCountedAsTheKernelsDo) {
  Scene s;
  SdfExpr ball;
  ball.params = make_float4(0.5f, 0, 0, 0);
  s.object_names.push_back("ball");
  append_sdf_object(s, ball, test::add_material(s, default_material(), "m"), 0, SdfSettings{});
  EmbreeDevice device;
  Bvh bvh = build_bvh(device, s);
  EmbreeScene rtc(device, s);
  uint kernel_counts[NUM_SDF_COUNTERS] = {}, embree_counts[NUM_SDF_COUNTERS] = {};
  SceneGeometry g = host_geometry(s, &bvh);
  g.sdf_counters = kernel_counts;
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  int hits = 0;
  for (int i = 0; i < 300; ++i) {
    // From 5 away, toward a point well inside the object's bounds (so no ray only grazes them), or well outside.
    glm::vec3 o = 5.0f * glm::normalize(glm::vec3(u(rng), u(rng), u(rng)));
    glm::vec3 aim = i % 4 == 3 ? glm::vec3(3.0f, 0, 0) + glm::vec3(u(rng), u(rng), u(rng))
                               : 0.35f * glm::vec3(u(rng), u(rng), u(rng));
    if (glm::length(aim - o) < 1.0f) continue;
    Ray ray{to_float4(o, 0.0f), to_float4(glm::normalize(aim - o), INFINITY)};
    Hit k = intersect_bvh(g, ray, 0);
    Hit e = rtc.intersect(ray, 0, RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT, embree_counts);
    ASSERT_EQ(k.prim, e.prim) << "ray " << i;
    if (k.prim != PRIM_NONE) {
      EXPECT_EQ(k.t, e.t) << "ray " << i;
    }
    hits += k.prim != PRIM_NONE;
  }
  EXPECT_GT(hits, 100);
  EXPECT_GT(kernel_counts[COUNTER_SDF_MARCHES], 200u);
  for (int c = 0; c < NUM_SDF_COUNTERS; ++c) EXPECT_EQ(embree_counts[c], kernel_counts[c]) << "counter " << c;

  uint before = embree_counts[COUNTER_SDF_MARCHES];
  Ray at_centre{make_float4(0, 0, 5, 0), make_float4(0, 0, -1, INFINITY)};
  EXPECT_EQ(rtc.intersect(at_centre, 0).prim, prim_ref(PRIM_SDF, 0));  // no counters: nothing counted
  EXPECT_EQ(rtc.intersect(at_centre, 1, RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT, embree_counts).prim, 0u);
  EXPECT_EQ(embree_counts[COUNTER_SDF_MARCHES], before + 1);  // the any-hit query's march
}

}  // namespace
}  // namespace raytree
