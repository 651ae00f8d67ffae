// intersect_shadow_test.cpp: the intersect_shadow stage (kernels/intersect_shadow.h) over both traversals it runs
// on: the kernels' BVH and Embree under scene_intersect (host/embree/embree_scene.h). Opaque blockers stop a shadow
// ray, transparent ones scale it by kt per crossing with transmissive shadows, free rays keep their radiance, and
// dead rays are neither traced nor counted; both traversals give the same answers.
#include <gtest/gtest.h>

#include "embree/embree_scene.h"
#include "kernels/intersect_shadow.h"
#include "render/host_shading.h"
#include "test_util.h"

namespace raytree {
namespace {

// A floor, an opaque ball above x = 0 and a glass ball (kt 0.5, 0.25, 1) above x = 3.
Scene two_balls() {
  Scene s;
  uint matte = test::add_material(s, test::matte({0.8f, 0.8f, 0.8f}, 0.1f, 0.9f), "matte");
  Material glass = test::matte({1, 1, 1}, 0.0f, 0.0f);
  glass.kt = make_float4(0.5f, 0.25f, 1.0f, 0);
  uint g = test::add_material(s, glass, "glass");
  test::add_plane(s, {0, 1, 0}, 0.0f, matte);
  test::add_sphere(s, {0, 1, 0}, 0.5f, matte);
  test::add_sphere(s, {3, 1, 0}, 0.5f, g);
  return s;
}

// Shadow rays up from the floor under the opaque ball, under the glass ball, in the open, and a dead one.
std::vector<ShadowRay> rays_up() {
  std::vector<ShadowRay> r(4);
  const float x[4] = {0.0f, 3.0f, -3.0f, 0.0f};
  for (int i = 0; i < 4; ++i) {
    r[size_t(i)].ray = Ray{make_float4(x[i], 0.001f, 0, 0), make_float4(0, 1, 0, 10)};
    r[size_t(i)].radiance = make_float4(1, 2, 4, 0);
  }
  kill_ray(&r[3].ray);
  r[3].radiance = make_float4(1, 2, 4, 0);  // kill_ray leaves the radiance alone; it must stay
  return r;
}

void expect_radiance(const ShadowRay& s, float r, float g, float b, const char* what) {
  EXPECT_EQ(s.radiance.x, r) << what;
  EXPECT_EQ(s.radiance.y, g) << what;
  EXPECT_EQ(s.radiance.z, b) << what;
}

TEST(IntersectShadow, SameAnswersOverTheBvhAndOverEmbree) {
  Scene s = two_balls();
  EmbreeDevice device;
  Bvh bvh = build_bvh(device, s);
  EmbreeScene rtc(device, s);
  struct Traversal {
    const char* name;
    SceneGeometry g;
  };
  const Traversal traversals[] = {{"bvh", host_geometry(s, &bvh)}, {"embree", rtc.geometry()}};
  for (const Traversal& t : traversals)
    for (uint transmissive : {0u, 1u}) {
      std::vector<ShadowRay> r = rays_up();
      uint counters[NUM_COUNTERS] = {};
      for (ShadowRay& ray : r) intersect_shadow_ray(t.g, s.materials.data(), transmissive, &ray, counters);
      SCOPED_TRACE(std::string(t.name) + (transmissive ? ", transmissive" : ", opaque"));
      expect_radiance(r[0], 0, 0, 0, "under the opaque ball");
      if (transmissive)
        expect_radiance(r[1], 0.25f, 0.125f, 4.0f, "through the glass ball: kt twice");
      else
        expect_radiance(r[1], 0, 0, 0, "under the glass ball, opaque shadows");
      expect_radiance(r[2], 1, 2, 4, "in the open");
      expect_radiance(r[3], 1, 2, 4, "dead");
      EXPECT_EQ(counters[COUNTER_SHADOW], 3u);  // the live ones
    }
}

}  // namespace
}  // namespace raytree
