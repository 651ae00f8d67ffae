// sampling_test.cpp: antialiasing (regular and jittered supersampling against analytic edge coverage), area lights
// (against the analytic irradiance of a polygon and a disc), and determinism with both, on both backends.
#include <gtest/gtest.h>

#include <iomanip>
#include <sstream>

#include "edge_scene.h"
#include "embree/render_embree.h"
#include "kernels/camera.h"
#include "opencl/render_opencl.h"
#include "test_util.h"

namespace raytree {
namespace {

Image render_with(const std::string& backend, const Scene& s, const RenderOptions& o) {
  return backend == "embree" ? render_embree(s, o) : render_opencl(s, o);
}

struct CoverageError {
  double max_abs = 0.0, mean = 0.0,
         mean_abs = 0.0;  // over the pixels the edge crosses: worst, signed and absolute mean
  int edge_pixels = 0;
};

CoverageError coverage_error(const test::EdgeScene& e, const Image& img) {
  CoverageError r;
  double sum = 0.0, sum_abs = 0.0;
  for (int y = 0; y < e.h; ++y)
    for (int x = 0; x < e.w; ++x) {
      double expected = e.coverage(x, y), got = img.at(x, y)[0];
      double err = got - expected;
      r.max_abs = std::max(r.max_abs, std::fabs(err));
      if (expected > 0.0 && expected < 1.0) {
        sum += err;
        sum_abs += std::fabs(err);
        r.edge_pixels++;
      }
    }
  r.mean = sum / std::max(1, r.edge_pixels);
  r.mean_abs = sum_abs / std::max(1, r.edge_pixels);
  return r;
}

class Coverage : public ::testing::TestWithParam<const char*> {};

// 16 regular samples: the 4 x 4 grid's samples project onto the edge's normal at 16 evenly spaced offsets, and the
// edge's positions fall midway between them, so every pixel gets its exact coverage (within 0.02).
TEST_P(Coverage, SixteenRegularSamplesGiveTheAnalyticCoverage) {
  test::EdgeScene e;
  RenderOptions o;
  o.spp = 16;
  o.sampling = SAMPLING_REGULAR;
  CoverageError err = coverage_error(e, render_with(GetParam(), e.scene, o));
  EXPECT_GE(err.edge_pixels, e.h);  // one per row at least
  EXPECT_LE(err.max_abs, 0.02);
}

// 16 jittered samples: each pixel's estimate is unbiased, with the error of the few strata the edge crosses. Their
// mean over the edge's pixels is within 0.02 of the analytic coverage, and no pixel is off by more than 5 of its 16
// strata could make it.
TEST_P(Coverage, SixteenJitteredSamplesGiveTheAnalyticCoverage) {
  test::EdgeScene e;
  RenderOptions o;
  o.spp = 16;
  o.sampling = SAMPLING_JITTERED;
  CoverageError err = coverage_error(e, render_with(GetParam(), e.scene, o));
  std::cout << GetParam() << " jittered: mean error " << std::setprecision(4) << err.mean << ", mean absolute "
            << err.mean_abs << ", worst " << err.max_abs << " over " << err.edge_pixels << " edge pixels\n";
  EXPECT_GE(err.edge_pixels, e.h);  // one per row at least
  EXPECT_LE(std::fabs(err.mean), 0.02);
  EXPECT_LE(err.max_abs, 5.0 / 16.0);
}

// One sample is the pixel centre: coverage 0 or 1 only.
TEST_P(Coverage, OneSampleIsThePixelCentre) {
  test::EdgeScene e;
  Image img = render_with(GetParam(), e.scene, RenderOptions{});
  for (int y = 0; y < e.h; ++y)
    for (int x = 0; x < e.w; ++x)
      ASSERT_EQ(img.at(x, y)[0], x + 0.5 > e.edge_x(y + 0.5) ? 1.0f : 0.0f) << x << "," << y;
}

INSTANTIATE_TEST_SUITE_P(Backends, Coverage, ::testing::Values("opencl", "embree"));

class Adaptive : public ::testing::TestWithParam<const char*> {};

// Whitted's adaptive supersampling on the edge: pixels away from it keep their shared corners, the edge's pixels are
// split down to the depth limit, and their coverage comes out within 0.02 of the analytic one.
// The edge is moved by 1/64 pixel so that no lattice point (a multiple of 1/8) lies on it.
TEST_P(Adaptive, RefinesOnlyAlongTheEdge) {
  test::EdgeScene e(10.25 + 1.0 / 64.0);
  RenderOptions o;
  o.adaptive.on = true;
  o.adaptive.threshold = 0.1f;
  o.adaptive.depth = 3;
  RenderStats st;
  Image img = std::string(GetParam()) == "embree" ? render_embree(e.scene, o, &st) : render_opencl(e.scene, o, &st);
  CoverageError err = coverage_error(e, img);
  std::cout << GetParam() << " adaptive depth 3: samples per pixel mean " << st.samples_per_pixel_mean << " max "
            << st.samples_per_pixel_max << "; coverage mean absolute error " << err.mean_abs << ", worst "
            << err.max_abs << "\n";
  EXPECT_GT(st.samples_per_pixel_max, 16);  // split 3 deep somewhere: more than a full 2-deep split's share, 16
  EXPECT_LE(st.samples_per_pixel_max, 64);  // a full 3-deep split's share
  EXPECT_LT(st.samples_per_pixel_mean, 12.0);
  EXPECT_LE(err.max_abs, 0.02);
  for (int y = 0; y < e.h; ++y)
    for (int x = 0; x < e.w; ++x)
      if (x + 1 < e.edge_x(y) - 1.0 || x > e.edge_x(y + 1) + 1.0) {
        ASSERT_EQ(img.at(x, y)[0], x > e.edge_x(y) ? 1.0f : 0.0f);
      }
}

INSTANTIATE_TEST_SUITE_P(Backends, Adaptive, ::testing::Values("opencl", "embree"));

// The cap (--spp with --aa adaptive) holds, renders are bit-identical run after run, and the backends agree.
TEST(AdaptiveSampling, CapDeterminismAndParity) {
  Scene s = load_scene(std::string(RAYTREE_SCENES) + "/soft_shadows.json");
  RenderOptions o;
  o.width = 96;
  o.height = 72;
  o.adaptive.on = true;
  o.adaptive.threshold = 0.05f;
  o.adaptive.depth = 3;
  o.adaptive.max_samples = 9;  // a share of 9 samples: the corners and about two splits
  RenderStats st, se;
  Image a = render_opencl(s, o, &st), b = render_opencl(s, o), e = render_embree(s, o, &se);
  EXPECT_EQ(a.rgb, b.rgb);
  EXPECT_LE(st.samples_per_pixel_max, 9);
  EXPECT_GT(st.samples_per_pixel_max, 4);
  EXPECT_EQ(st.samples_per_pixel_mean, se.samples_per_pixel_mean);
  double share = test::share_of_pixels_differing(a, e);
  std::cout << "adaptive parity soft_shadows.json 96x72: " << 100.0 * share
            << "% of pixels differ by more than 2/255\n";
  EXPECT_LE(share, 0.001);
}

using dvec3 = glm::dvec3;

// The irradiance at p (normal n) from a Lambertian polygon of radiance L (Lambert's formula):
// E = L / 2 * |sum_i angle(r_i, r_i+1) n . (r_i x r_i+1) / |r_i x r_i+1||, r_i = v_i - p. This is the integral of
// L cos_surface cos_light / d^2 over the polygon that raytree's area-light samples estimate.
double polygon_irradiance(const std::vector<dvec3>& verts, dvec3 p, dvec3 n, double radiance) {
  double sum = 0.0;
  for (size_t i = 0; i < verts.size(); ++i) {
    dvec3 a = glm::normalize(verts[i] - p), b = glm::normalize(verts[(i + 1) % verts.size()] - p);
    dvec3 c = glm::cross(a, b);
    sum += std::acos(std::clamp(glm::dot(a, b), -1.0, 1.0)) * glm::dot(n, c / glm::length(c));
  }
  return 0.5 * radiance * std::fabs(sum);
}

// A matte white plane y = 0 (kd 1, no ambient) under an area light facing down, seen from above.
struct AreaLightScene {
  Scene scene;
  int size = 33;

  explicit AreaLightScene(const Light& light) {
    scene.path = "area light";
    scene.camera.position = {0, 6, 0};
    scene.camera.look_at = {0, 0, 0};
    scene.camera.up = {0, 0, -1};
    scene.camera.fov_deg = 50.0f;
    scene.camera.width = scene.camera.height = size;
    uint m = test::add_material(scene, test::matte({1, 1, 1}, 0.0f, 1.0f), "white");
    test::add_plane(scene, {0, 1, 0}, 0.0f, m);
    scene.lights.push_back(light);
  }

  dvec3 plane_point(int x, int y) const {
    Ray r = camera_ray(make_camera(scene.camera, size, size), float(x) + 0.5f, float(y) + 0.5f);
    dvec3 o(r.org.x, r.org.y, r.org.z), d(r.dir.x, r.dir.y, r.dir.z);
    return o + (-o.y / d.y) * d;
  }
};

const double kRadiance = 3.0;

Light quad_light() {
  Light l{};
  l.type = LIGHT_QUAD;
  l.position = make_float4(-0.5f, 1.5f, -0.7f, 0);
  l.edge1 = make_float4(1.2f, 0, 0, 0);
  l.edge2 = make_float4(0, 0, 1.0f, 0);  // edge1 x edge2 = -y: it shines down
  l.direction = make_float4(0, -1, 0, 0);
  l.intensity = make_float4(float(kRadiance), float(kRadiance), float(kRadiance), 0);
  l.samples = 16;
  return l;
}

class AreaLight : public ::testing::TestWithParam<const char*> {};

// 256 stratified shadow samples (--light-samples 256) match Lambert's polygon formula within 1%, below the light and
// off to its side.
TEST_P(AreaLight, QuadLightMatchesThePolygonFormula) {
  AreaLightScene a(quad_light());
  RenderOptions o;
  o.light_samples = 256;
  Image img = render_with(GetParam(), a.scene, o);
  std::vector<dvec3> verts = {{-0.5, 1.5, -0.7}, {0.7, 1.5, -0.7}, {0.7, 1.5, 0.3}, {-0.5, 1.5, 0.3}};
  for (auto [x, y] : {std::pair{16, 16}, std::pair{4, 25}, std::pair{28, 9}}) {
    double expected = polygon_irradiance(verts, a.plane_point(x, y), {0, 1, 0}, kRadiance);
    std::cout << GetParam() << " pixel " << x << "," << y << ": " << img.at(x, y)[0] << " against " << expected
              << ", relative error " << (img.at(x, y)[0] - expected) / expected << "\n";
    EXPECT_NEAR(img.at(x, y)[0], expected, 0.01 * expected) << "pixel " << x << "," << y;
  }
}

// A triangle light (vertices counter-clockwise seen from below) by the same polygon formula.
TEST_P(AreaLight, TriangleLightMatchesThePolygonFormula) {
  Light l{};
  l.type = LIGHT_TRIANGLE;
  std::vector<dvec3> verts = {{-0.6, 1.2, -0.4}, {0.9, 1.2, -0.5}, {0.1, 1.2, 0.8}};
  l.position = make_float4(-0.6f, 1.2f, -0.4f, 0);
  l.edge1 = make_float4(1.5f, 0, -0.1f, 0);
  l.edge2 = make_float4(0.7f, 0, 1.2f, 0);  // edge1 x edge2 points down
  l.intensity = make_float4(float(kRadiance), float(kRadiance), float(kRadiance), 0);
  l.samples = 256;
  AreaLightScene a(l);
  Image img = render_with(GetParam(), a.scene, RenderOptions{});
  for (auto [x, y] : {std::pair{16, 16}, std::pair{6, 10}, std::pair{25, 27}}) {
    double expected = polygon_irradiance(verts, a.plane_point(x, y), {0, 1, 0}, kRadiance);
    std::cout << GetParam() << " pixel " << x << "," << y << ": " << img.at(x, y)[0] << " against " << expected
              << ", relative error " << (img.at(x, y)[0] - expected) / expected << "\n";
    EXPECT_NEAR(img.at(x, y)[0], expected, 0.01 * expected) << "pixel " << x << "," << y;
  }
}

// A line light: intensity I spread evenly along the segment, each piece falling off as 1/d^2, so the plane gets
// (1 / length) * integral of I cos_surface / d^2 along it (computed here in double by the midpoint rule).
TEST_P(AreaLight, LineLightMatchesItsIntegral) {
  Light l{};
  l.type = LIGHT_LINE;
  dvec3 from(-1.0, 1.0, 0.3), to(1.2, 1.4, -0.2);
  l.position = make_float4(float(from.x), float(from.y), float(from.z), 0);
  l.edge1 = make_float4(float(to.x - from.x), float(to.y - from.y), float(to.z - from.z), 0);
  l.intensity = make_float4(2, 2, 2, 0);
  l.kq = 1.0f;
  l.samples = 256;
  AreaLightScene a(l);
  Image img = render_with(GetParam(), a.scene, RenderOptions{});
  for (auto [x, y] : {std::pair{16, 16}, std::pair{3, 29}}) {
    dvec3 p = a.plane_point(x, y);
    const int steps = 100000;
    double sum = 0.0;
    for (int k = 0; k < steps; ++k) {
      dvec3 v = from + (k + 0.5) / steps * (to - from) - p;
      double d = glm::length(v);
      sum += 2.0 * (v.y / d) / (d * d);
    }
    double expected = sum / steps;
    std::cout << GetParam() << " pixel " << x << "," << y << ": " << img.at(x, y)[0] << " against " << expected
              << ", relative error " << (img.at(x, y)[0] - expected) / expected << "\n";
    EXPECT_NEAR(img.at(x, y)[0], expected, 0.01 * expected) << "pixel " << x << "," << y;
  }
}

// A disc of radius R at height h seen from straight below: E = L pi R^2 / (h^2 + R^2).
TEST_P(AreaLight, DiscLightMatchesTheOnAxisFormula) {
  Light l{};
  l.type = LIGHT_DISC;
  double radius = 0.8, height = 1.5;
  l.position = make_float4(0, float(height), 0, 0);
  l.direction = make_float4(0, -1, 0, 0);
  l.edge1 = make_float4(float(radius), 0, 0, 0);
  l.edge2 = make_float4(0, 0, float(radius), 0);
  l.intensity = make_float4(float(kRadiance), float(kRadiance), float(kRadiance), 0);
  l.samples = 256;
  AreaLightScene a(l);
  Image img = render_with(GetParam(), a.scene, RenderOptions{});
  dvec3 p = a.plane_point(16, 16);
  double h = height - p.y, r2 = radius * radius, off = std::hypot(p.x, p.z);
  ASSERT_LT(off, 0.01);
  double expected = kRadiance * M_PI * r2 / (h * h + r2);
  EXPECT_NEAR(img.at(16, 16)[0], expected, 0.01 * expected);
}

// The light shines down only: from above it, nothing.
TEST_P(AreaLight, IsOneSided) {
  Light l = quad_light();
  std::swap(l.edge1, l.edge2);  // now it faces up
  AreaLightScene a(l);
  Image img = render_with(GetParam(), a.scene, RenderOptions{});
  for (float v : img.rgb) ASSERT_EQ(v, 0.0f);
}

INSTANTIATE_TEST_SUITE_P(Backends, AreaLight, ::testing::Values("opencl", "embree"));

TEST(AreaLight, SampleCountsAreRoundedToSquaresAndTheSlotsSumThem) {
  EXPECT_EQ(light_sample_count(LIGHT_QUAD, 10), 9u);
  EXPECT_EQ(light_sample_count(LIGHT_DISC, 13), 16u);
  EXPECT_EQ(light_sample_count(LIGHT_LINE, 10), 10u);
  EXPECT_EQ(light_sample_count(LIGHT_POINT, 10), 1u);
  Scene s = load_scene(std::string(RAYTREE_SCENES) + "/soft_shadows.json");
  RenderOptions o;
  uint slots = 0;
  for (const Light& l : render_lights(s, o)) slots += l.samples;
  EXPECT_EQ(render_constants(s, o).shadow_slots, slots);
  o.light_samples = 5;  // 4 for area lights, 5 for line lights, 1 for the others
  uint expected = 0;
  for (const Light& l : s.lights) expected += light_sample_count(l.type, 5);
  EXPECT_EQ(render_constants(s, o).shadow_slots, expected);
}

// Jittered samples and area lights are a pure function of the scene: bit-identical run after run and across batch
// sizes of whole pixels; and the two backends agree by the Parity test's measure.
TEST(SamplingDeterminism, JitteredAreaLightRendersAreIdenticalAndAgreeAcrossBackends) {
  Scene s = load_scene(std::string(RAYTREE_SCENES) + "/soft_shadows.json");
  ASSERT_EQ(s.sampling.spp, 4);
  ASSERT_EQ(s.sampling.mode, SAMPLING_JITTERED);
  RenderOptions o;
  o.count_rays = true;  // the test reads the ray counters
  o.width = 96;
  o.height = 72;
  RenderStats st;
  Image a = render_opencl(s, o, &st), b = render_opencl(s, o);
  EXPECT_EQ(a.rgb, b.rgb);
  EXPECT_EQ(st.primary_rays, 96u * 72u * 4u);
  EXPECT_EQ(st.samples_per_pixel_max, 4);
  Image e1 = render_embree(s, o), e2 = render_embree(s, o);
  EXPECT_EQ(e1.rgb, e2.rgb);
  double share = test::share_of_pixels_differing(a, e1);
  std::cout << "parity soft_shadows.json 96x72: " << 100.0 * share << "% of pixels differ by more than 2/255\n";
  EXPECT_LE(share, 0.001);
  o.max_batch_pixels = 1000;
  RenderStats sc;
  Image c = render_opencl(s, o, &sc);
  EXPECT_EQ(sc.batches, 7);
  EXPECT_EQ(sc.shadow_rays, st.shadow_rays);
  for (size_t i = 0; i < a.rgb.size(); ++i) ASSERT_NEAR(a.rgb[i], c.rgb[i], 1e-5f * (1.0f + std::fabs(a.rgb[i]))) << i;
}

// --stats' figures: samples per pixel and shadow rays per light, counted alike on both backends.
TEST(SamplingStats, ShadowRaysPerLightAddUpOnBothBackends) {
  Scene s = load_scene(std::string(RAYTREE_SCENES) + "/soft_shadows.json");
  RenderOptions o;
  o.count_rays = true;  // the test reads the ray counters
  o.width = 48;
  o.height = 36;
  RenderStats sc, se;
  render_opencl(s, o, &sc);
  render_embree(s, o, &se);
  for (const RenderStats* st : {&sc, &se}) {
    unsigned long long sum = 0;
    for (unsigned long long n : st->shadow_rays_per_light) sum += n;
    EXPECT_EQ(sum, st->shadow_rays);
    EXPECT_EQ(st->samples_per_pixel_mean, 4.0);
  }
  for (size_t j = 0; j < s.lights.size(); ++j)
    EXPECT_NEAR(double(sc.shadow_rays_per_light[j]), double(se.shadow_rays_per_light[j]),
                0.002 * double(se.shadow_rays_per_light[j]) + 2.0)
        << j;
}

}  // namespace
}  // namespace raytree
