// microfacet_render_test.cpp: Cook-Torrance materials and glossy rays rendered on both backends: a hand-computed pixel,
// a mirror metal bit for bit Whitted's Schlick metal, the white furnace (no pixel gains energy), glossy estimates that
// agree at any N (unbiased), and parity on a scene with every light kind. Small images (<= 64x64).
#include <gtest/gtest.h>

#include "embree/render_embree.h"
#include "opencl/render_opencl.h"
#include "scene/scene_features.h"
#include "test_util.h"

namespace raytree {
namespace {

Image render_with(const std::string& backend, const Scene& s, const RenderOptions& o, RenderStats* st = nullptr) {
  return backend == "embree" ? render_embree(s, o, st) : render_opencl(s, o, st);
}

Material cook_torrance(glm::vec3 base, float metallic, float roughness, float transmission = 0.0f) {
  Material m = default_material();
  m.model = MODEL_COOK_TORRANCE;
  m.color = to_float4(base);
  m.ka = 0.0f;
  m.kd = m.ks = 0.0f;
  m.metallic = metallic;
  m.roughness = roughness;
  m.transmission = transmission;
  float kt = transmission * (1.0f - metallic);
  if (kt > 0.0f) m.kt = make_float4(kt, kt, kt, 0.0f), m.fresnel = FRESNEL_DIELECTRIC;
  return m;
}

// A unit sphere at the origin seen from +z, 33x33 (the centre pixel's ray is the axis), 30 degrees.
Scene sphere_scene(const Material& m) {
  Scene s;
  s.camera.position = {0, 0, 4};
  s.camera.look_at = {0, 0, 0};
  s.camera.fov_deg = 30.0f;
  s.camera.width = s.camera.height = 33;
  test::add_sphere(s, {0, 0, 0}, 1.0f, test::add_material(s, m, "sphere"));
  return s;
}

class MicrofacetPixels : public ::testing::TestWithParam<const char*> {};

// A headlight (a point light at the camera, no falloff): at the sphere's centre pixel n = v = l, so h = n, v.h = 1,
// F_d = f0 = 0.04, D = 1 / (pi alpha^2), V = 1 / 4, and the pixel is pi (0.96 base / pi + 0.04 D V) Ip
// = Ip (0.96 base + 0.01 / alpha^2).
TEST_P(MicrofacetPixels, HeadlitCentreIsTheHandComputedBrdf) {
  Scene s = sphere_scene(cook_torrance({0.5f, 0.25f, 1.0f}, 0.0f, 0.6f));
  s.lights.push_back(test::point_light({0, 0, 4}, {0.8f, 0.8f, 0.8f}, 1, 0, 0));
  s.ray_tree.max_depth = 0;
  Image img = render_with(GetParam(), s, RenderOptions{});
  float alpha = 0.36f, spec = 0.01f / (alpha * alpha);
  const float* p = img.at(16, 16);
  EXPECT_NEAR(p[0], 0.8f * (0.96f * 0.5f + spec), 1e-5f);
  EXPECT_NEAR(p[1], 0.8f * (0.96f * 0.25f + spec), 1e-5f);
  EXPECT_NEAR(p[2], 0.8f * (0.96f * 1.0f + spec), 1e-5f);
}

// Roughness 0: a mirror. A Cook-Torrance metal reflects as Whitted's Schlick metal (kr 1, fresnel schlick, metal
// highlight, no diffuse or highlight of its own): the same image, bit for bit, on each backend.
TEST_P(MicrofacetPixels, RoughnessZeroIsTheMirrorImageBitForBit) {
  auto scene = [](const Material& ball) {
    Scene s;
    s.camera.position = {0, 1.5f, 5};
    s.camera.look_at = {0, 0.8f, 0};
    s.camera.width = 64, s.camera.height = 48;
    s.ambient = {0.1f, 0.1f, 0.1f};
    s.background = {0.2f, 0.3f, 0.5f};
    Material floor = test::matte({0.8f, 0.8f, 0.8f}, 0.2f, 0.8f);
    floor.pattern = PATTERN_CHECKER, floor.color2 = make_float4(0.1f, 0.1f, 0.1f, 0), floor.pattern_scale = 0.5f;
    test::add_plane(s, {0, 1, 0}, 0.0f, test::add_material(s, floor, "floor"));
    test::add_sphere(s, {0, 1, 0}, 1.0f, test::add_material(s, ball, "ball"));
    test::add_sphere(s, {1.8f, 0.5f, 0.5f}, 0.5f,
                     test::add_material(s, test::matte({0.9f, 0.2f, 0.1f}, 0.1f, 0.9f), "red"));
    s.lights.push_back(test::point_light({3, 5, 4}, {1, 1, 1}, 1, 0, 0));
    return s;
  };
  Material whitted = default_material();
  whitted.color = make_float4(0.95f, 0.64f, 0.54f, 0), whitted.ka = 0.1f, whitted.kd = 0.0f, whitted.ks = 0.0f;
  whitted.kr = make_float4(1, 1, 1, 0), whitted.highlight = HIGHLIGHT_METAL, whitted.fresnel = FRESNEL_SCHLICK;
  Material ct = cook_torrance({0.95f, 0.64f, 0.54f}, 1.0f, 0.0f);
  ct.ka = 0.1f;
  Scene a = scene(whitted), b = scene(ct);
  ASSERT_NE(scene_features(b, scene_constants(b)) & FEATURE_MICROFACET, 0u);
  Image ia = render_with(GetParam(), a, RenderOptions{}), ib = render_with(GetParam(), b, RenderOptions{});
  EXPECT_EQ(ia.rgb, ib.rgb);
  EXPECT_GT(test::share_of_pixels_differing(ia, render_with(GetParam(), scene(test::matte({1, 1, 1}, 0, 1)), {})), 0.05)
      << "the mirror shows something";
}

// The white furnace: no light but a uniform background of radiance 1, ambient 0. A white rough metal returns at most
// what it receives (each glossy ray weighs F G2 / G1 <= 1 / N), a rough glass sphere, traced 8 deep, at most that
// within the noise of 64 rays per lobe (at 16, one pixel of 150 reaches 1.075 in some
// random-number layouts); both lose only a little (single scattering's masking, the depth limit).
TEST_P(MicrofacetPixels, WhiteFurnaceNoPixelGainsEnergy) {
  struct Case {
    Material m;
    float most, least_mean;
    int glossy;
  } cases[] = {{cook_torrance({1, 1, 1}, 1.0f, 0.5f), 1.0f + 1e-5f, 0.9f, 16},
               {cook_torrance({1, 1, 1}, 0.0f, 0.3f, 1.0f), 1.06f, 0.85f, 64}};
  for (const Case& c : cases) {
    Scene s = sphere_scene(c.m);
    s.background = {1, 1, 1};
    s.ray_tree.max_depth = 8;
    s.ray_tree.min_weight = 0.0f;
    RenderOptions o;
    o.glossy_samples = c.glossy;
    Image img = render_with(GetParam(), s, o);
    double sum = 0.0;
    int n = 0;
    for (int y = 0; y < 33; ++y)
      for (int x = 0; x < 33; ++x) {
        float r = std::hypot(x + 0.5f - 16.5f, y + 0.5f - 16.5f);
        if (r > 7.0f) continue;  // well inside the sphere's disc (radius 7.6 pixels)
        const float* p = img.at(x, y);
        EXPECT_LE(p[0], c.most) << x << " " << y;
        sum += p[0], ++n;
      }
    EXPECT_GE(sum / n, c.least_mean);
    EXPECT_LE(sum / n, 1.0);
    std::printf("white furnace, %s: mean %.4f\n", c.m.transmission > 0 ? "rough glass" : "rough metal", sum / n);
  }
}

// Adaptive supersampling traces image points, whose paths keep their slot in the pass in `sample` (types.h:
// POINT_SAMPLE): their glossy rays must keep it too and take a key of their own elsewhere (ray_tree.h:
// make_glossy_child), or their radiance lands in other points' slots. A rough metal in the white furnace gives the same
// image adaptively as with 16 regular samples, within the noise of 8 glossy rays per point.
TEST_P(MicrofacetPixels, AdaptiveSamplingTracesEachPointsGlossyRays) {
  Scene s = sphere_scene(cook_torrance({1, 1, 1}, 1.0f, 0.5f));
  s.background = {1, 1, 1};
  RenderOptions o;
  o.glossy_samples = 8;
  o.spp = 16;
  Image regular = render_with(GetParam(), s, o);
  o.adaptive.on = true, o.adaptive.threshold = 0.02f, o.adaptive.depth = 2, o.adaptive.max_samples = 16;
  Image adaptive = render_with(GetParam(), s, o);
  double sum = 0.0, worst = 0.0;
  int n = 0;
  for (int y = 0; y < 33; ++y)
    for (int x = 0; x < 33; ++x) {
      if (std::hypot(x + 0.5f - 16.5f, y + 0.5f - 16.5f) > 7.0f) continue;  // inside the sphere's disc
      double d = double(adaptive.at(x, y)[0]) - double(regular.at(x, y)[0]);
      sum += d, worst = std::max(worst, std::fabs(d)), ++n;
      EXPECT_LE(adaptive.at(x, y)[0], 1.0f + 1e-5f) << x << " " << y;  // F G2 / G1 / N <= 1 / N per ray
    }
  std::printf("adaptive against 16 regular samples, rough metal: mean difference %.4f, worst %.4f\n", sum / n, worst);
  EXPECT_LE(std::fabs(sum / n), 0.01);
  EXPECT_LE(worst, 0.1);
}

// Distribution ray tracing is unbiased: the mean of a rough metal sphere reflecting an emitter agrees at 4, 64 and 256
// glossy rays (within the noise of 4), and 64 rays are less noisy than 4 against 256.
TEST_P(MicrofacetPixels, GlossyEstimatesAgreeAtAnyN) {
  Scene s = sphere_scene(cook_torrance({0.9f, 0.9f, 0.9f}, 1.0f, 0.35f));
  Material glow = test::matte({0, 0, 0}, 0, 0);
  glow.emission = make_float4(2, 2, 2, 0);
  test::add_sphere(s, {0, 3, 1.5f}, 1.2f, test::add_material(s, glow, "glow"));
  auto render_n = [&](int n) {
    RenderOptions o;
    o.glossy_samples = n;
    return render_with(GetParam(), s, o);
  };
  Image i4 = render_n(4), i64 = render_n(64), i256 = render_n(256);
  auto mean = [](const Image& img) {
    double m = 0;
    for (float v : img.rgb) m += v;
    return m / double(img.rgb.size());
  };
  // About 180 sphere pixels: 720 rays at N = 4 see the emitter with a relative noise of a few per cent.
  EXPECT_NEAR(mean(i4), mean(i256), 0.04 * mean(i256));
  EXPECT_NEAR(mean(i64), mean(i256), 0.01 * mean(i256));
  EXPECT_LT(image_rmse(i64, i256), 0.5 * image_rmse(i4, i256));
}

INSTANTIATE_TEST_SUITE_P(Backends, MicrofacetPixels, ::testing::Values("opencl", "embree"));

// Every light kind on Cook-Torrance materials (rough metal, rough plastic, rough glass, thin glass), with glossy rays:
// OpenCL and Embree within the parity tolerance, and the same ray counts.
TEST(MicrofacetParity, EveryLightKindOnBothBackends) {
  Scene s;
  s.camera.position = {0, 2, 6};
  s.camera.look_at = {0, 0.7f, 0};
  s.camera.width = 64, s.camera.height = 40;
  s.background = {0.1f, 0.1f, 0.15f};
  Material floor = cook_torrance({0.7f, 0.7f, 0.7f}, 0.0f, 0.7f);
  floor.pattern = PATTERN_CHECKER, floor.color2 = make_float4(0.2f, 0.2f, 0.2f, 0), floor.pattern_scale = 0.5f;
  test::add_plane(s, {0, 1, 0}, 0.0f, test::add_material(s, floor, "floor"));
  test::add_sphere(s, {-1.6f, 0.7f, 0}, 0.7f, test::add_material(s, cook_torrance({1, 0.78f, 0.34f}, 1, 0.3f), "gold"));
  test::add_sphere(s, {0, 0.7f, 0}, 0.7f, test::add_material(s, cook_torrance({0.8f, 0.1f, 0.1f}, 0, 0.45f), "red"));
  test::add_sphere(s, {1.6f, 0.7f, 0}, 0.7f, test::add_material(s, cook_torrance({1, 1, 1}, 0, 0.2f, 1), "glass"));
  Material thin = cook_torrance({0.6f, 0.9f, 0.6f}, 0, 0.3f, 1);
  thin.thin = 1;
  test::add_sphere(s, {0.8f, 0.35f, 1.3f}, 0.35f, test::add_material(s, thin, "thin"));
  s.lights.push_back(test::point_light({3, 5, 4}, {10, 10, 10}, 0, 0, 1));
  Light dir{};
  dir.type = LIGHT_DIRECTIONAL, dir.direction = make_float4(0.3f, -1, -0.2f, 0), dir.kc = 1;
  dir.direction = to_float4(glm::normalize(to_vec3(dir.direction)));
  dir.intensity = make_float4(0.3f, 0.3f, 0.35f, 0);
  s.lights.push_back(dir);
  Light spot = test::point_light({-2, 4, 2}, {8, 8, 6}, 0, 0, 1);
  spot.type = LIGHT_SPOT, spot.direction = to_float4(glm::normalize(glm::vec3(2, -4, -2)));
  spot.cos_inner = std::cos(0.2f), spot.cos_outer = std::cos(0.4f), spot.falloff = 1;
  s.lights.push_back(spot);
  Light quad{};
  quad.type = LIGHT_QUAD, quad.position = make_float4(-0.5f, 3, -0.5f, 0), quad.edge1 = make_float4(0, 0, 1, 0);
  quad.edge2 = make_float4(1, 0, 0, 0), quad.direction = make_float4(0, -1, 0, 0),
  quad.intensity = make_float4(1, 1, 1, 0);
  quad.samples = 4;
  s.lights.push_back(quad);
  Light line = test::point_light({-2, 2.5f, 1}, {2, 1.5f, 1}, 1, 0, 0);
  line.type = LIGHT_LINE, line.edge1 = make_float4(1, 0, 0, 0), line.samples = 2;
  s.lights.push_back(line);
  RenderOptions o;
  o.count_rays = true;  // the test reads the ray counters
  o.glossy_samples = 8;
  RenderStats sc, se;
  Image cl = render_opencl(s, o, &sc), em = render_embree(s, o, &se);
  double share = test::share_of_pixels_differing(cl, em);
  std::cout << "parity, Cook-Torrance and every light kind: " << 100.0 * share << "% of pixels differ\n";
  EXPECT_LE(share, 0.001);
  EXPECT_GT(sc.reflection_rays, 8u * 64u * 40u / 4u);  // glossy rays on most hits
  EXPECT_NEAR(double(sc.reflection_rays), double(se.reflection_rays), 0.01 * double(se.reflection_rays));
  EXPECT_NEAR(double(sc.refraction_rays), double(se.refraction_rays), 0.01 * double(se.refraction_rays));
}

}  // namespace
}  // namespace raytree
