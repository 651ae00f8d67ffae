// shade_test.cpp: the local model of kernels/shade.h against values computed by hand.
#include <gtest/gtest.h>

#include "kernels/shade.h"
#include "render/host_shading.h"
#include "test_util.h"

namespace raytree {
namespace {

constexpr float kPi = 3.14159265358979f;

float3 unit_at_angle(float deg) {  // in the xz plane, deg from +z toward +x
  return make_float3(std::sin(deg * kPi / 180.0f), 0.0f, std::cos(deg * kPi / 180.0f));
}

TEST(Shade, LambertAt60DegreesIsOneHalf) {
  Material m = test::matte({1, 1, 1}, 0.0f, 1.0f);
  float3 c = direct_light(&m, make_float3(1, 1, 1), make_float3(0, 0, 1), unit_at_angle(60.0f), make_float3(0, 0, 1),
                          make_float3(1, 1, 1));
  EXPECT_NEAR(c.x, 0.5f, 1e-6f);
  EXPECT_NEAR(c.y, 0.5f, 1e-6f);
}

TEST(Shade, DiffuseIsPerChannelWithObjectColour) {
  Material m = test::matte({0.2f, 0.4f, 0.8f}, 0.0f, 0.5f);
  float3 od = to_float3(m.color);
  float3 c = direct_light(&m, od, make_float3(0, 0, 1), make_float3(0, 0, 1), make_float3(0, 0, 1),
                          make_float3(2.0f, 1.0f, 0.5f));
  EXPECT_NEAR(c.x, 2.0f * 0.5f * 0.2f, 1e-6f);
  EXPECT_NEAR(c.y, 1.0f * 0.5f * 0.4f, 1e-6f);
  EXPECT_NEAR(c.z, 0.5f * 0.5f * 0.8f, 1e-6f);
}

TEST(Shade, LightBehindTheSurfaceGivesNothing) {
  Material m = test::matte({1, 1, 1}, 0.0f, 1.0f);
  m.ks = 1.0f;
  float3 c = direct_light(&m, make_float3(1, 1, 1), make_float3(0, 0, 1), unit_at_angle(100.0f), make_float3(0, 0, 1),
                          make_float3(1, 1, 1));
  EXPECT_EQ(c.x, 0.0f);
}

TEST(Shade, PointLightAttenuation) {
  Light l = test::point_light({0, 0, 4}, {10, 20, 30}, 1.0f, 0.5f, 0.25f);
  float3 dir, ip;
  float dist;
  ASSERT_TRUE(light_incidence(&l, to_float3(l.position), make_float3(0, 0, 0), &dir, &dist, &ip));
  float att = 1.0f / (1.0f + 0.5f * 4.0f + 0.25f * 16.0f);  // 1/7
  EXPECT_NEAR(dist, 4.0f, 1e-6f);
  EXPECT_NEAR(dir.z, 1.0f, 1e-6f);
  EXPECT_NEAR(ip.x, 10.0f * att, 1e-5f);
  EXPECT_NEAR(ip.z, 30.0f * att, 1e-5f);
}

TEST(Shade, DirectionalLightHasNoAttenuationAndInfiniteDistance) {
  Light l{};
  l.type = LIGHT_DIRECTIONAL;
  l.direction = make_float4(0, -1, 0, 0);
  l.intensity = make_float4(0.7f, 0.7f, 0.7f, 0);
  float3 dir, ip;
  float dist;
  ASSERT_TRUE(light_incidence(&l, to_float3(l.position), make_float3(100, -50, 3), &dir, &dist, &ip));
  EXPECT_EQ(dir.y, 1.0f);
  EXPECT_TRUE(std::isinf(dist));
  EXPECT_EQ(ip.x, 0.7f);
}

TEST(Shade, SpotConeInsideEdgeAndOutside) {
  Light l{};
  l.type = LIGHT_SPOT;
  l.position = make_float4(0, 0, 0, 0);
  l.direction = make_float4(0, 0, 1, 0);
  l.intensity = make_float4(1, 1, 1, 0);
  l.kc = 1.0f;
  l.cos_inner = std::cos(10.0f * kPi / 180.0f);
  l.cos_outer = std::cos(20.0f * kPi / 180.0f);
  l.falloff = 2.0f;
  float3 dir, ip;
  float dist;
  ASSERT_TRUE(light_incidence(&l, to_float3(l.position), unit_at_angle(5.0f) * 3.0f, &dir, &dist, &ip));
  EXPECT_NEAR(ip.x, 1.0f, 1e-6f);  // inside the inner cone: full intensity
  ASSERT_TRUE(light_incidence(&l, to_float3(l.position), unit_at_angle(15.0f) * 3.0f, &dir, &dist, &ip));
  float t = (std::cos(15.0f * kPi / 180.0f) - l.cos_outer) / (l.cos_inner - l.cos_outer);
  EXPECT_NEAR(ip.x, t * t, 1e-4f);
  EXPECT_FALSE(light_incidence(&l, to_float3(l.position), unit_at_angle(25.0f) * 3.0f, &dir, &dist,
                               &ip));  // outside: no shadow ray
}

// With the light at 30 degrees on one side of n and the viewer at 30 + delta on the other, r.v = cos(delta)
// while h.n = cos(delta / 2): both peak at the mirror direction, Blinn's highlight is twice as wide.
TEST(Shade, PhongAndBlinnHighlightPositionAndWidth) {
  float3 n = make_float3(0, 0, 1), l = unit_at_angle(-30.0f);
  EXPECT_NEAR(specular_term(SPECULAR_PHONG, 50.0f, n, l, unit_at_angle(30.0f)), 1.0f, 1e-5f);
  EXPECT_NEAR(specular_term(SPECULAR_BLINN, 50.0f, n, l, unit_at_angle(30.0f)), 1.0f, 1e-5f);
  for (float delta : {2.0f, 5.0f, 10.0f}) {
    float3 v = unit_at_angle(30.0f + delta);
    float d = delta * kPi / 180.0f;
    EXPECT_NEAR(specular_term(SPECULAR_PHONG, 50.0f, n, l, v), std::pow(std::cos(d), 50.0f), 1e-4f);
    EXPECT_NEAR(specular_term(SPECULAR_BLINN, 50.0f, n, l, v), std::pow(std::cos(d / 2), 50.0f), 1e-4f);
  }
}

TEST(Shade, MetalHighlightTakesTheObjectColour) {
  Material m = test::matte({1.0f, 0.5f, 0.0f}, 0.0f, 0.0f);
  m.ks = 1.0f;
  m.shininess = 10.0f;
  float3 n = make_float3(0, 0, 1), od = to_float3(m.color);
  float3 plastic = direct_light(&m, od, n, n, n, make_float3(1, 1, 1));
  m.highlight = HIGHLIGHT_METAL;
  float3 metal = direct_light(&m, od, n, n, n, make_float3(1, 1, 1));
  EXPECT_NEAR(plastic.z, 1.0f, 1e-6f);
  EXPECT_NEAR(metal.x, 1.0f, 1e-6f);
  EXPECT_NEAR(metal.y, 0.5f, 1e-6f);
  EXPECT_NEAR(metal.z, 0.0f, 1e-6f);
}

// shade_surface_point sums the lights: one shadow ray per light carrying exactly that light's term, and
// the ambient + emission part returned directly.
TEST(Shade, LightsSumOneShadowRayEach) {
  Scene s;
  uint mat = test::add_material(s, test::matte({0.5f, 0.5f, 0.5f}, 0.4f, 1.0f), "m");
  s.materials[mat].emission = make_float4(0.01f, 0.02f, 0.03f, 0);
  test::add_plane(s, {0, 1, 0}, 0.0f, mat);
  s.ambient = glm::vec3(0.5f);
  s.lights.push_back(test::point_light({0, 2, 0}, {4, 4, 4}, 0, 0, 1));  // straight above at 2: Ip = 1
  s.lights.push_back(test::point_light({2, 2, 0}, {8, 8, 8}, 0, 0, 1));  // 45 degrees at 2 sqrt 2: Ip = 1
  SceneGeometry g = host_geometry(s);
  SceneConstants sc = scene_constants(s);
  Ray ray{make_float4(0, 1, 0, 0), make_float4(0, -1, 0, INFINITY)};
  Hit hit{1.0f, prim_ref(PRIM_PLANE, 0u), 0, 0};
  ShadowRay shadow[2];
  Ray child_rays[2];
  PathState child_paths[2];
  MediumStack child_media[2];
  uint counters[NUM_COUNTERS] = {};
  float3 local = shade_surface_point(g, ShadingData{s.materials.data(), s.lights.data(), nullptr, nullptr, nullptr}, sc,
                                     ray, hit, test::camera_path_state(), air_medium(), shadow, child_rays, child_paths,
                                     child_media, counters);
  EXPECT_LT(child_rays[0].dir.w, 0.0f);  // a matte surface spawns no children
  EXPECT_LT(child_rays[1].dir.w, 0.0f);
  EXPECT_NEAR(local.x, 0.01f + 0.4f * 0.5f * 0.5f, 1e-6f);
  EXPECT_NEAR(local.z, 0.03f + 0.4f * 0.5f * 0.5f, 1e-6f);
  EXPECT_NEAR(shadow[0].radiance.x, 0.5f * 1.0f, 1e-5f);
  EXPECT_NEAR(shadow[1].radiance.x, 0.5f * std::cos(kPi / 4), 1e-5f);
  EXPECT_NEAR(shadow[0].ray.dir.w, 2.0f, 1e-5f);
  EXPECT_NEAR(shadow[1].ray.dir.w, 2.0f * std::sqrt(2.0f), 1e-5f);
}

TEST(Shade, CheckerAlternatesAndIsStableOnACellBoundaryPlane) {
  Material m = test::matte({1, 0, 0}, 0, 1);
  m.pattern = PATTERN_CHECKER;
  m.color2 = make_float4(0, 0, 1, 0);
  m.pattern_scale = 1.0f;
  SurfacePoint sp{};
  sp.ng = make_float3(0, 1, 0);
  sp.p = make_float3(0.5f, 0.0f, 0.5f);
  float3 a = material_color(ShadingData{}, &m, sp);
  sp.p = make_float3(0.5f, -1e-7f, 0.5f);  // rounding noise below the plane must not flip the colour
  float3 b = material_color(ShadingData{}, &m, sp);
  sp.p = make_float3(1.5f, 0.0f, 0.5f);
  float3 c = material_color(ShadingData{}, &m, sp);
  EXPECT_EQ(a.x, b.x);
  EXPECT_NE(a.x, c.x);
}

}  // namespace
}  // namespace raytree
