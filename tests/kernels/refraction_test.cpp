// refraction_test.cpp: Fresnel, Snell, total internal reflection and the ray tree's child rays against
// analytic answers (kernels/refraction.h, kernels/ray_tree.h, kernels/shade.h), on the host.
#include <gtest/gtest.h>

#include "bvh/bvh_build.h"
#include "kernels/shade.h"
#include "render/host_shading.h"
#include "test_util.h"

namespace raytree {
namespace {

constexpr double kPi = 3.14159265358979323846;
float rad(double deg) { return float(deg * kPi / 180.0); }

TEST(Fresnel, NormalIncidenceGlassIsFourPercent) {
  EXPECT_NEAR(fresnel_dielectric(1.0f, 1.0f, 1.0f, 1.5f), 0.04f, 1e-6f);
  EXPECT_NEAR(fresnel_dielectric(1.0f, 1.0f, 1.5f, 1.0f), 0.04f, 1e-6f);
  EXPECT_NEAR(fresnel_schlick(1.0f, 1.0f, 1.0f, 1.5f), 0.04f, 1e-6f);
}

// R from our equations plus T from Fresnel's transmission amplitudes (computed independently) is 1.
TEST(Fresnel, ReflectancePlusTransmittanceIsOneAtEveryAngle) {
  for (auto [n1, n2] : {std::pair{1.0f, 1.5f}, std::pair{1.5f, 1.0f}, std::pair{1.33f, 1.5f}}) {
    for (int deg = 0; deg < 90; ++deg) {
      float ci = std::cos(rad(deg)), ct = refracted_cos(ci, n1, n2);
      if (ct < 0.0f) {
        EXPECT_EQ(fresnel_dielectric(ci, ct, n1, n2), 1.0f);
        continue;
      }
      double ts = 2 * n1 * ci / (n1 * ci + n2 * ct), tp = 2 * n1 * ci / (n2 * ci + n1 * ct);
      double T = (n2 * ct) / (n1 * ci) * 0.5 * (ts * ts + tp * tp);
      EXPECT_NEAR(fresnel_dielectric(ci, ct, n1, n2) + T, 1.0, 1e-5) << n1 << "->" << n2 << " at " << deg;
    }
  }
}

TEST(Refraction, TotalInternalReflectionExactlyBeyondTheCriticalAngle) {
  struct Case {
    float n1;
    double critical_deg;
  };
  for (Case c : {Case{1.5f, 41.8103149}, Case{1.333f, 48.6066524}}) {
    EXPECT_NEAR(std::asin(1.0 / c.n1) * 180.0 / kPi, c.critical_deg, 1e-4);
    EXPECT_GT(refracted_cos(std::cos(rad(c.critical_deg - 0.01)), c.n1, 1.0f), 0.0f) << c.n1;
    EXPECT_LT(refracted_cos(std::cos(rad(c.critical_deg + 0.01)), c.n1, 1.0f), 0.0f) << c.n1;
    EXPECT_LT(fresnel_dielectric(std::cos(rad(c.critical_deg - 0.01)),
                                 refracted_cos(std::cos(rad(c.critical_deg - 0.01)), c.n1, 1.0f), c.n1, 1.0f),
              1.0f);
  }
}

TEST(Refraction, SnellsLawAndGrazingIncidenceWithoutNan) {
  float3 n = make_float3(0, 0, 1);
  for (double deg : {0.0, 10.0, 30.0, 60.0, 89.0, 89.999, 90.0}) {
    float3 d = make_float3(std::sin(rad(deg)), 0.0f, -std::cos(rad(deg)));
    float ci = fmax(0.0f, -dot(d, n)), ct = refracted_cos(ci, 1.0f, 1.5f);
    ASSERT_GE(ct, 0.0f);
    float3 t = refract_dir(d, n, 1.0f, 1.5f, ct);
    ASSERT_TRUE(isfinite3(t)) << deg;
    EXPECT_NEAR(std::sin(rad(deg)), 1.5f * t.x, 1e-5f) << deg;  // n1 sin i = n2 sin t
    float F = fresnel_dielectric(ci, ct, 1.0f, 1.5f);
    EXPECT_TRUE(std::isfinite(F) && F >= 0.0f && F <= 1.0f) << deg;
  }
  EXPECT_NEAR(fresnel_dielectric(0.0f, refracted_cos(0.0f, 1.0f, 1.5f), 1.0f, 1.5f), 1.0f,
              1e-6f);  // grazing: all reflected
}

TEST(Reflection, MirrorAngleEqualsIncidence) {
  float3 n = normalize(make_float3(0.3f, 1.0f, -0.2f));
  float3 d = normalize(make_float3(1.0f, -2.0f, 0.5f));
  float3 r = reflect_dir(d, n);
  EXPECT_NEAR(dot(r, n), -dot(d, n), 1e-6f);
  EXPECT_NEAR(length(r), 1.0f, 1e-6f);
  EXPECT_NEAR(dot(cross(d, n), r), 0.0f, 1e-6f);  // in the plane of incidence
}

Material glass(float ior, uint fresnel = FRESNEL_DIELECTRIC) {
  Material m = test::matte({1, 1, 1}, 0.0f, 0.0f);
  m.kr = make_float4(1, 1, 1, 0);
  m.kt = make_float4(1, 1, 1, 0);
  m.ior = ior;
  m.fresnel = fresnel;
  return m;
}

// Traces one ray of the tree through the host copies of the kernel functions: its hit and children.
struct TreeStep {
  Hit hit;
  Ray child[2];
  PathState path[2];
  MediumStack medium[2];
};

struct HostTracer {
  Scene scene;
  Bvh bvh;
  uint counters[NUM_COUNTERS] = {};

  void build() {
    EmbreeDevice dev;
    bvh = build_bvh(dev, scene);
  }
  SceneGeometry geometry() const { return host_geometry(scene, &bvh); }
  TreeStep step(Ray ray, PathState path, MediumStack medium = air_medium()) {
    TreeStep s;
    s.hit = intersect_bvh(geometry(), ray, 0);
    ShadowRay shadow[1];
    SceneConstants sc = scene_constants(scene);
    sc.max_depth = 16;
    shade_surface_point(geometry(), ShadingData{scene.materials.data(), scene.lights.data(), nullptr, nullptr, nullptr},
                        sc, ray, s.hit, path, medium, shadow, s.child, s.path, s.medium, counters);
    return s;
  }
};

float3 f3(float4 v) { return to_float3(v); }

// A ray through a glass slab leaves parallel to its entry, shifted sideways by t sin(i - r) / cos r, with
// weight (1 - F)^2 exp(-sigma t / cos r).
TEST(RayTree, GlassSlabParallelExitLateralShiftAndAbsorption) {
  HostTracer tr;
  Material m = glass(1.5f);
  m.absorption = make_float4(0.5f, 0.0f, 0.0f, 0);
  uint g = test::add_material(tr.scene, m, "glass");
  const float thick = 2.0f;
  test::add_plane(tr.scene, {0, 1, 0}, 0.0f, g);    // top face, normal out (+y)
  test::add_plane(tr.scene, {0, -1, 0}, thick, g);  // bottom face y = -2, normal out (-y): -y . p = 2
  tr.build();
  double i = rad(35.0), r = std::asin(std::sin(i) / 1.5);
  float3 d = make_float3(float(std::sin(i)), float(-std::cos(i)), 0.0f);
  Ray ray{make_float4(-d.x * 3, -d.y * 3, 0, 0), make_float4(d.x, d.y, d.z, INFINITY)};
  TreeStep top = tr.step(ray, test::camera_path_state());
  ASSERT_GE(top.child[1].dir.w, 0.0f);
  EXPECT_EQ(top.medium[1].count, 1u);
  TreeStep bottom = tr.step(top.child[1], top.path[1], top.medium[1]);
  ASSERT_GE(bottom.child[1].dir.w, 0.0f);
  EXPECT_EQ(bottom.medium[1].count, 0u);
  float3 out = f3(bottom.child[1].dir);
  EXPECT_NEAR(out.x, d.x, 1e-6f);
  EXPECT_NEAR(out.y, d.y, 1e-6f);
  // Distance between the incoming line (through the origin) and the exit line.
  float3 exit_p = f3(bottom.child[1].org);
  float3 rel = exit_p;  // the incoming ray passes through (0, 0, 0)
  float shift = length(rel - dot(rel, d) * d);
  EXPECT_NEAR(shift, thick * std::sin(i - r) / std::cos(r), 1e-4);
  float F1 = fresnel_dielectric(float(std::cos(i)), float(std::cos(r)), 1.0f, 1.5f);
  float F2 = fresnel_dielectric(float(std::cos(r)), float(std::cos(i)), 1.5f, 1.0f);
  EXPECT_NEAR(F1, F2, 1e-6f);
  EXPECT_NEAR(bottom.path[1].weight.y, (1 - F1) * (1 - F2), 1e-5f);
  EXPECT_NEAR(bottom.path[1].weight.x, (1 - F1) * (1 - F2) * std::exp(-0.5 * thick / std::cos(r)), 1e-5f);
  EXPECT_NEAR(top.path[0].weight.x + top.path[1].weight.x, 1.0f, 1e-6f);  // kr F + kt (1 - F) = 1 at kr = kt = 1
}

TEST(RayTree, RayAlongASphereDiameterPassesUndeviated) {
  HostTracer tr;
  test::add_sphere(tr.scene, {1, 2, 3}, 1.5f, test::add_material(tr.scene, glass(1.5f), "glass"));
  tr.build();
  float3 d = normalize(make_float3(1, -1, 2));
  Ray ray{make_float4(1 - 5 * d.x, 2 - 5 * d.y, 3 - 5 * d.z, 0), make_float4(d.x, d.y, d.z, INFINITY)};
  TreeStep in = tr.step(ray, test::camera_path_state());
  ASSERT_GE(in.child[1].dir.w, 0.0f);
  TreeStep out = tr.step(in.child[1], in.path[1], in.medium[1]);
  ASSERT_GE(out.child[1].dir.w, 0.0f);
  for (const Ray& r : {in.child[1], out.child[1]}) EXPECT_NEAR(dot(f3(r.dir), d), 1.0f, 1e-6f);
  EXPECT_NEAR(out.hit.t, 3.0f, 1e-4f);  // the diameter
}

TEST(RayTree, TotalInternalReflectionInsideGlassSendsEverythingBack) {
  HostTracer tr;
  test::add_plane(tr.scene, {0, 1, 0}, 0.0f, test::add_material(tr.scene, glass(1.5f), "glass"));
  tr.build();
  MediumStack inside = push_medium(air_medium(), 0);
  double a = rad(50.0);  // beyond 41.8 degrees, from inside going up
  Ray ray{make_float4(0, -1, 0, 0), make_float4(float(std::sin(a)), float(std::cos(a)), 0, INFINITY)};
  TreeStep s = tr.step(ray, test::camera_path_state(), inside);
  EXPECT_LT(s.child[1].dir.w, 0.0f);  // no refraction
  ASSERT_GE(s.child[0].dir.w, 0.0f);
  EXPECT_NEAR(s.path[0].weight.x, 1.0f, 1e-6f);
  EXPECT_EQ(s.medium[0].count, 1u);  // still inside
  EXPECT_EQ(tr.counters[COUNTER_TOTAL_INTERNAL], 1u);
}

TEST(RayTree, FresnelNoneUsesConstantWeights) {
  HostTracer tr;
  Material m = glass(1.5f, FRESNEL_NONE);
  m.kr = make_float4(0.2f, 0.2f, 0.2f, 0);
  m.kt = make_float4(0.7f, 0.7f, 0.7f, 0);
  test::add_plane(tr.scene, {0, 1, 0}, 0.0f, test::add_material(tr.scene, m, "whitted glass"));
  tr.build();
  TreeStep s = tr.step(Ray{make_float4(0, 1, 0, 0), make_float4(0.6f, -0.8f, 0, INFINITY)}, test::camera_path_state());
  EXPECT_FLOAT_EQ(s.path[0].weight.x, 0.2f);
  EXPECT_FLOAT_EQ(s.path[1].weight.x, 0.7f);
}

// Glass holding water: the water (higher priority) overlaps the glass wall; inside the overlap the glass
// surface is no interface, and the glass/water interface refracts with n1 = 1.5, n2 = 1.33.
TEST(RayTree, NestedDielectricsFollowPriorities) {
  Scene s;
  Material g = glass(1.5f), w = glass(1.33f);
  g.priority = 1;
  w.priority = 2;
  uint gi = test::add_material(s, g, "glass"), wi = test::add_material(s, w, "water");
  MediumStack in_glass = push_medium(air_medium(), gi);
  Interface enter_water = dielectric_interface(s.materials.data(), in_glass, wi, 1);
  EXPECT_FALSE(enter_water.pass);
  EXPECT_FLOAT_EQ(enter_water.n1, 1.5f);
  EXPECT_FLOAT_EQ(enter_water.n2, 1.33f);
  MediumStack in_both = enter_water.beyond;
  Interface leave_glass = dielectric_interface(s.materials.data(), in_both, gi, 0);
  EXPECT_TRUE(leave_glass.pass);  // the glass's inner wall lies inside the water
  EXPECT_EQ(leave_glass.beyond.count, 1u);
  Interface enter_glass_again = dielectric_interface(s.materials.data(), leave_glass.beyond, gi, 1);
  EXPECT_TRUE(enter_glass_again.pass);
  Interface leave_water = dielectric_interface(s.materials.data(), enter_glass_again.beyond, wi, 0);
  EXPECT_FALSE(leave_water.pass);
  EXPECT_FLOAT_EQ(leave_water.n1, 1.33f);
  EXPECT_FLOAT_EQ(leave_water.n2, 1.5f);
  Interface leave_glass_out = dielectric_interface(s.materials.data(), leave_water.beyond, gi, 0);
  EXPECT_FALSE(leave_glass_out.pass);
  EXPECT_FLOAT_EQ(leave_glass_out.n2, 1.0f);
  EXPECT_EQ(leave_glass_out.beyond.count, 0u);
}

TEST(RayTree, DepthLimitAndWeightCutoffStopChildren) {
  HostTracer tr;
  Material mirror = test::matte({1, 1, 1}, 0, 0);
  mirror.kr = make_float4(0.5f, 0.5f, 0.5f, 0);
  test::add_plane(tr.scene, {0, 1, 0}, 0.0f, test::add_material(tr.scene, mirror, "mirror"));
  tr.build();
  Ray ray{make_float4(0, 1, 0, 0), make_float4(0, -1, 0, INFINITY)};
  PathState p = test::camera_path_state();
  p.depth = 16;  // HostTracer's limit
  EXPECT_LT(tr.step(ray, p).child[0].dir.w, 0.0f);
  EXPECT_EQ(tr.counters[COUNTER_CUT_BY_DEPTH], 1u);
  p.depth = 0;
  p.weight = make_float4(0.0015f, 0.0015f, 0.0015f, 0);  // x 0.5 falls below 1e-3
  EXPECT_LT(tr.step(ray, p).child[0].dir.w, 0.0f);
  EXPECT_EQ(tr.counters[COUNTER_CUT_BY_WEIGHT], 1u);
  p.weight = make_float4(1, 1, 1, 0);
  TreeStep s = tr.step(ray, p);
  ASSERT_GE(s.child[0].dir.w, 0.0f);
  EXPECT_EQ(s.path[0].depth, 1u);
  EXPECT_FLOAT_EQ(s.path[0].weight.x, 0.5f);
}

}  // namespace
}  // namespace raytree
