// render_test.cpp: rendered pixels against hand-computed values of the model on both backends, image
// parity between the OpenCL and Embree paths on every scene in scenes/ (the JSON ones and the NFF one), and
// determinism.
#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>

#include "embree/render_embree.h"
#include "kernels/camera.h"
#include "opencl/render_opencl.h"
#include "test_util.h"

namespace raytree {
namespace {

// A unit sphere at the origin above the plane y = -2, seen from (0, 0, 5); a point light at (0, 0, 10) with
// 1/d^2 falloff and a directional light straight down (which the sphere shadows on the plane).
struct AnalyticScene {
  Scene scene;
  glm::vec3 sphere_od{0.8f, 0.6f, 0.4f}, plane_od{0.5f, 0.5f, 0.5f};
  float sphere_ka = 0.2f, sphere_kd = 0.5f, plane_ka = 0.3f, plane_kd = 0.9f, ia = 0.1f;
  glm::vec3 light_pos{0.0f, 0.0f, 10.0f};
  float light_i = 81.0f, sun_i = 0.5f;

  AnalyticScene() {
    scene.path = "analytic";
    scene.camera.position = {0, 0, 5};
    scene.camera.look_at = {0, 0, 0};
    scene.camera.fov_deg = 60.0f;
    scene.camera.width = scene.camera.height = 65;
    scene.ambient = glm::vec3(ia);
    uint ms = test::add_material(scene, test::matte(sphere_od, sphere_ka, sphere_kd), "sphere");
    uint mp = test::add_material(scene, test::matte(plane_od, plane_ka, plane_kd), "plane");
    test::add_sphere(scene, {0, 0, 0}, 1.0f, ms);
    test::add_plane(scene, {0, 1, 0}, -2.0f, mp);
    scene.lights.push_back(test::point_light(light_pos, glm::vec3(light_i), 0, 0, 1));
    Light sun{};
    sun.type = LIGHT_DIRECTIONAL;
    sun.direction = make_float4(0, -1, 0, 0);
    sun.intensity = make_float4(sun_i, sun_i, sun_i, 0);
    scene.lights.push_back(sun);
  }

  // Where the ray of pixel (x, y) meets the plane, assuming it misses the sphere.
  glm::vec3 plane_point(int x, int y) const {
    Ray r = camera_ray(make_camera(scene.camera, 65, 65), float(x) + 0.5f, float(y) + 0.5f);
    glm::vec3 o(r.org.x, r.org.y, r.org.z), d(r.dir.x, r.dir.y, r.dir.z);
    EXPECT_GT(segment_distance_to_origin(o, o + 100.0f * d), 1.0f) << "pixel ray hits the sphere";
    return o + ((-2.0f - o.y) / d.y) * d;
  }

  static float segment_distance_to_origin(glm::vec3 a, glm::vec3 b) {
    glm::vec3 ab = b - a;
    float t = glm::clamp(-glm::dot(a, ab) / glm::dot(ab, ab), 0.0f, 1.0f);
    return glm::length(a + t * ab);
  }

  // The model evaluated by hand at a point of the plane.
  glm::vec3 plane_radiance(glm::vec3 p) const {
    glm::vec3 c = plane_ka * ia * plane_od;
    glm::vec3 v = light_pos - p;
    float d = glm::length(v);
    if (segment_distance_to_origin(p, light_pos) > 1.0f) c += plane_kd * plane_od * (light_i / (d * d)) * (v.y / d);
    if (p.x * p.x + p.z * p.z > 1.0f) c += plane_kd * plane_od * sun_i;  // the sun's shadow is the unit disc
    return c;
  }
};

void expect_pixel(const Image& img, int x, int y, glm::vec3 expected, const char* what) {
  const float* px = img.at(x, y);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(px[c], expected[c], 1.0f / 255.0f) << what << " channel " << c;
}

class AnalyticPixels : public ::testing::TestWithParam<const char*> {};

TEST_P(AnalyticPixels, MatchTheHandComputedModel) {
  AnalyticScene a;
  RenderOptions o;
  Image img = std::string(GetParam()) == "embree" ? render_embree(a.scene, o) : render_opencl(a.scene, o);
  // The sphere's centre, lit head-on by the point light 9 units away (Ip = 81 / 81 = 1); the sun grazes it.
  expect_pixel(img, 32, 32, a.sphere_od * (a.sphere_ka * a.ia + a.sphere_kd * 1.0f), "sphere centre");
  // A plane point in the open, lit by both lights at known angles and distance.
  glm::vec3 p = a.plane_point(8, 60);
  ASSERT_GT(p.x * p.x + p.z * p.z, 1.0f);
  expect_pixel(img, 8, 60, a.plane_radiance(p), "lit plane");
  // A plane point in the sphere's shadow from the sun: ambient plus the point light only.
  int shadow_row = -1;
  for (int y = 64; y > 32 && shadow_row < 0; --y) {
    glm::vec3 q = a.plane_point(32, y);
    if (q.x * q.x + q.z * q.z < 0.5f) shadow_row = y;
  }
  ASSERT_GE(shadow_row, 0);
  glm::vec3 q = a.plane_point(32, shadow_row);
  glm::vec3 expected = a.plane_radiance(q);
  ASSERT_LT(expected.x, a.plane_radiance(glm::vec3(3.0f, -2.0f, q.z)).x - 0.1f);  // the shadow is a real one
  expect_pixel(img, 32, shadow_row, expected, "shadowed plane");
}

INSTANTIATE_TEST_SUITE_P(Backends, AnalyticPixels, ::testing::Values("opencl", "embree"));

// Every scene in scenes/ (JSON and NFF): at most 0.1% of pixels may differ by more than 2/255 in any channel.
TEST(Parity, OpenClMatchesEmbreeOnEveryScene) {
  std::vector<std::string> files = test::scene_files();
  ASSERT_GE(files.size(), 6u);
  for (const std::string& f : files) {
    Scene s = test::load_render_ready(f);
    RenderOptions o;
    o.width = 128;
    o.height = std::max(1, 128 * s.camera.height / s.camera.width);
    Image cl = render_opencl(s, o), em = render_embree(s, o);
    double share = test::share_of_pixels_differing(cl, em);
    std::cout << "parity " << std::filesystem::path(f).filename().string() << " " << o.width << "x" << o.height << ": "
              << 100.0 * share << "% of pixels differ by more than 2/255\n";
    EXPECT_LE(share, 0.001) << f;
  }
}

TEST(Determinism, SameImageRunAfterRunAndAcrossBatchSizes) {
  Scene s = load_scene(std::string(RAYTREE_SCENES) + "/showcase.json");
  RenderOptions o;
  o.count_rays = true;  // the test reads the ray counters
  o.width = 96;
  o.height = 72;
  RenderStats sa;
  Image a = render_opencl(s, o, &sa), b = render_opencl(s, o);
  EXPECT_EQ(a.rgb, b.rgb);
  o.max_batch_pixels = 1000;  // 7 batches, the last one partial; deeper waves split into chunks too
  RenderStats sc;
  Image c = render_opencl(s, o, &sc);
  EXPECT_EQ(sc.batches, 7);
  EXPECT_EQ(sc.refraction_rays, sa.refraction_rays);
  EXPECT_EQ(sc.shadow_rays, sa.shadow_rays);
  for (size_t i = 0; i < a.rgb.size(); ++i) ASSERT_NEAR(a.rgb[i], c.rgb[i], 1e-5f * (1.0f + std::fabs(a.rgb[i]))) << i;
  Image d = render_opencl(s, o);
  EXPECT_EQ(c.rgb, d.rgb);
}

// No NaN or infinity in any pixel of any scene, on either backend (the float image, before clamping).
TEST(Robustness, NoNanOrInfinityInAnyScene) {
  for (const std::string& f : test::scene_files()) {
    Scene s = test::load_render_ready(f);
    RenderOptions o;
    o.width = 64;
    o.height = 48;
    for (const Image& img : {render_opencl(s, o), render_embree(s, o)}) {
      size_t bad = 0;
      for (float v : img.rgb) bad += !std::isfinite(v);
      EXPECT_EQ(bad, 0u) << f;
    }
  }
}

TEST(Stats, CountsPrimaryAndShadowRaysAlikeOnBothBackends) {
  AnalyticScene a;
  RenderOptions o;
  o.count_rays = true;  // the test reads the ray counters
  RenderStats sc, se;
  render_opencl(a.scene, o, &sc);
  render_embree(a.scene, o, &se);
  EXPECT_EQ(sc.primary_rays, 65u * 65u);
  EXPECT_EQ(se.primary_rays, 65u * 65u);
  EXPECT_GT(sc.shadow_rays, 65u * 65u / 2);
  EXPECT_NEAR(double(sc.shadow_rays), double(se.shadow_rays), 0.001 * double(se.shadow_rays));
  EXPECT_EQ(sc.stage_ms.size(), 5u);
}

// The counters are compiled into the kernels only when asked (kernels/compat.h: COUNT); counting or not, the image
// is the same bit for bit, and unasked the OpenCL counters stay 0. (A scene without refraction, which every device of
// the device matrix renders.)
TEST(Stats, CountingRaysDoesNotChangeTheImage) {
  AnalyticScene a;
  RenderOptions o;
  RenderStats counted, uncounted;
  o.count_rays = true;
  Image counted_image = render_opencl(a.scene, o, &counted);
  o.count_rays = false;
  Image uncounted_image = render_opencl(a.scene, o, &uncounted);
  EXPECT_EQ(counted_image.rgb, uncounted_image.rgb);
  EXPECT_GT(counted.shadow_rays, 65u * 65u / 2);
  EXPECT_EQ(uncounted.shadow_rays, 0u);
  EXPECT_EQ(uncounted.primary_rays, 65u * 65u);  // known without counting
}

}  // namespace
}  // namespace raytree
