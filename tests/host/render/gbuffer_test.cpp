// gbuffer_test.cpp: the primary-hit AOVs (render --aov) against analytic answers on both backends (the depth of a
// plane facing the camera, a sphere's normals, albedo and ids), OpenCL against Embree on shipped scenes, the
// supersampling rule (the centre sample), the AOV channels and files, and bad AOV names.
#include <gtest/gtest.h>

#include "embree/render_embree.h"
#include "kernels/camera.h"
#include "opencl/render_opencl.h"
#include "render/gbuffer.h"
#include "test_util.h"

namespace raytree {
namespace {

using Renderer = Image (*)(const Scene&, const RenderOptions&, RenderStats*);
const std::pair<const char*, Renderer> kBackends[] = {{"opencl", render_opencl}, {"embree", render_embree}};

// A camera at the origin looking down -z, fov 60, w x h; a plane z = -4 facing it and, if `sphere`, a unit
// sphere at (0.5, 0, -3) in front of it.
Scene facing_scene(int w, int h, bool sphere) {
  Scene s;
  s.path = "gbuffer";
  s.camera.position = {0, 0, 0};
  s.camera.look_at = {0, 0, -1};
  s.camera.fov_deg = 60.0f;
  s.camera.width = w, s.camera.height = h;
  s.ambient = glm::vec3(0.1f);
  uint wall = test::add_material(s, test::matte({0.2f, 0.4f, 0.6f}, 0.2f, 0.8f), "wall");
  uint ball = test::add_material(s, test::matte({0.9f, 0.5f, 0.1f}, 0.2f, 0.8f), "ball");
  test::add_plane(s, {0, 0, 1}, -4.0f, wall);
  if (sphere) test::add_sphere(s, {0.5f, 0, -3}, 1.0f, ball);
  s.lights.push_back(test::point_light({0, 2, 0}, glm::vec3(1), 1, 0, 0));
  return s;
}

GBuffer render_gbuffer(Renderer render, const Scene& s, RenderOptions o = {}) {
  GBuffer g;
  o.gbuffer = &g;
  render(s, o, nullptr);
  return g;
}

glm::vec3 xyz(float4 v) { return glm::vec3(v.x, v.y, v.z); }

TEST(GBuffer, DepthOfAPlaneFacingTheCamera) {
  Scene s = facing_scene(32, 24, false);
  Camera cam = make_camera(s.camera, 32, 24);
  for (auto [name, render] : kBackends) {
    GBuffer g = render_gbuffer(render, s);
    ASSERT_EQ(g.width, 32);
    ASSERT_EQ(g.height, 24);
    double worst = 0.0;
    for (int y = 0; y < 24; ++y)
      for (int x = 0; x < 32; ++x) {
        const GBufferSample& p = g.at(x, y);
        Ray r = camera_ray(cam, float(x) + 0.5f, float(y) + 0.5f);
        float depth = 4.0f / -r.dir.z;  // the distance to z = -4 along the unit direction
        worst = std::max(worst, double(std::fabs(p.position.w - depth) / depth));
        EXPECT_NEAR(p.position.z, -4.0f, 1e-5f);
        EXPECT_NEAR(p.position.x, depth * r.dir.x, 1e-4f);
        EXPECT_EQ(xyz(p.normal), glm::vec3(0, 0, 1));
        EXPECT_EQ(xyz(p.albedo), glm::vec3(0.2f, 0.4f, 0.6f));
        EXPECT_EQ(p.object, 0u);
        EXPECT_EQ(p.material, 0u);
        EXPECT_EQ(p.prim, prim_ref(PRIM_PLANE, 0u));
      }
    std::printf("%s: largest relative depth error on the plane %.3g\n", name, worst);
    EXPECT_LT(worst, 1e-6) << name;
    EXPECT_GT(g.at(0, 0).position.w, g.at(16, 12).position.w * 1.1f) << name << ": corners are farther than the centre";
  }
}

TEST(GBuffer, SphereNormalsAlbedoIdsAndMisses) {
  Scene s = facing_scene(33, 33, true);
  s.planes.clear();  // only the sphere: everything else misses
  for (auto [name, render] : kBackends) {
    GBuffer g = render_gbuffer(render, s);
    int hits = 0, misses = 0;
    for (int y = 0; y < 33; ++y)
      for (int x = 0; x < 33; ++x) {
        const GBufferSample& p = g.at(x, y);
        if (p.prim == PRIM_NONE) {
          ++misses;
          EXPECT_TRUE(std::isinf(p.position.w) && p.position.w > 0);
          EXPECT_EQ(xyz(p.position), glm::vec3(0));
          EXPECT_EQ(xyz(p.normal), glm::vec3(0));
          EXPECT_EQ(xyz(p.albedo), glm::vec3(0));
          EXPECT_EQ(p.object, NO_INDEX);
          EXPECT_EQ(p.material, NO_INDEX);
          continue;
        }
        ++hits;
        glm::vec3 pos = xyz(p.position), n = xyz(p.normal), c(0.5f, 0, -3);
        EXPECT_NEAR(glm::length(pos - c), 1.0f, 1e-5f);
        EXPECT_NEAR(glm::length(n - (pos - c)), 0.0f, 1e-5f) << "normal at " << x << " " << y;
        EXPECT_LT(glm::dot(n, pos), 0.0f) << "the normal faces the camera";
        EXPECT_NEAR(p.position.w, glm::length(pos), 1e-5f);
        EXPECT_EQ(xyz(p.albedo), glm::vec3(0.9f, 0.5f, 0.1f));
        EXPECT_EQ(p.object, 1u);
        EXPECT_EQ(p.material, 1u);
        EXPECT_EQ(p.prim, prim_ref(PRIM_SPHERE, 0u));
      }
    EXPECT_GT(hits, 50) << name;
    EXPECT_GT(misses, 500) << name;
    // Pixel (x, y) whose centre ray meets the sphere's front point nearest the camera axis: the centre pixel's ray
    // is the axis, -z; it meets the sphere at (0, 0, -3 + sqrt(0.75)) with normal (-0.5, 0, sqrt(0.75)).
    const GBufferSample& mid = g.at(16, 16);
    EXPECT_NEAR(mid.position.w, 3.0f - std::sqrt(0.75f), 1e-5f) << name;
    EXPECT_NEAR(mid.normal.x, -0.5f, 1e-5f) << name;
    EXPECT_NEAR(mid.normal.z, std::sqrt(0.75f), 1e-5f) << name;
  }
}

// The G-buffer comes from each pixel's centre sample: with 3 x 3 regular samples that is the pixel's centre ray,
// the same as at 1 spp; with 2 x 2 it is sample 3, at (x + 0.75, y + 0.75). The image itself is the same with or
// without AOVs.
TEST(GBuffer, SupersamplingTakesTheCentreSample) {
  Scene s = facing_scene(24, 16, true);
  for (auto [name, render] : kBackends) {
    GBuffer one = render_gbuffer(render, s);
    RenderOptions o;
    o.spp = 9;
    GBuffer nine = render_gbuffer(render, s, o);
    for (size_t i = 0; i < one.samples.size(); ++i) {
      ASSERT_EQ(nine.samples[i].prim, one.samples[i].prim) << name << " pixel " << i;
      EXPECT_NEAR(nine.samples[i].position.w, one.samples[i].position.w, 1e-5f) << name << " pixel " << i;
    }
    o.spp = 4;
    GBuffer four = render_gbuffer(render, s, o);
    Camera cam = render_camera(s, o, 24, 16);
    EXPECT_EQ(camera_gbuffer_sample(cam), 3u);
    for (int y = 0; y < 16; ++y)
      for (int x = 0; x < 24; ++x) {
        const GBufferSample& p = four.at(x, y);
        if (p.prim != prim_ref(PRIM_PLANE, 0u)) continue;
        Ray r = camera_ray(cam, float(x) + 0.75f, float(y) + 0.75f);
        EXPECT_NEAR(p.position.w, 4.0f / -r.dir.z, 1e-5f) << name << " " << x << " " << y;
      }
    Image without = render(s, o, nullptr);
    o.gbuffer = &four;
    Image with = render(s, o, nullptr);
    EXPECT_EQ(with.rgb, without.rgb) << name << ": AOVs change the image";
  }
}

// OpenCL against Embree on Whitted's scene (checker, glass, mirror), the teapot (triangles with Phong normals) and
// the SDF scene (sphere-traced CSG, gradient normals): the same object at all but a few silhouette pixels, and there
// the same depth, normal and albedo to float rounding (Embree's triangle test rounds differently from the kernels').
TEST(GBuffer, OpenClMatchesEmbree) {
  for (const char* file : {"whitted.json", "teapot.json", "sdf_csg.json"}) {
    Scene s = test::load_render_ready(std::string(RAYTREE_SCENES) + "/" + file);
    RenderOptions o;
    o.width = 64, o.height = 48;
    GBuffer a = render_gbuffer(render_opencl, s, o), b = render_gbuffer(render_embree, s, o);
    ASSERT_EQ(a.samples.size(), b.samples.size());
    size_t other_object = 0, differ = 0, hits = 0;
    for (size_t i = 0; i < a.samples.size(); ++i) {
      const GBufferSample &p = a.samples[i], &q = b.samples[i];
      if (p.object != q.object || p.material != q.material || (p.prim == PRIM_NONE) != (q.prim == PRIM_NONE)) {
        ++other_object;
        continue;
      }
      if (p.prim == PRIM_NONE) continue;
      ++hits;
      bool same = std::fabs(p.position.w - q.position.w) <= 1e-4f * q.position.w &&
                  glm::length(xyz(p.normal) - xyz(q.normal)) <= 1e-3f &&
                  glm::length(xyz(p.albedo) - xyz(q.albedo)) <= 1e-5f;
      differ += !same;
    }
    std::printf("OpenCL vs Embree AOVs, 64x48 %s: %zu pixels see another object, %zu of %zu hits differ\n", file,
                other_object, differ, hits);
    EXPECT_GT(hits, 1000u) << file;
    EXPECT_LE(other_object, 3u) << file;  // 0.1% of the pixels
    EXPECT_LE(differ, 3u) << file;
  }
}

TEST(GBuffer, AdaptiveSamplingIsRefused) {
  Scene s = facing_scene(8, 8, false);
  RenderOptions o;
  o.adaptive.on = true;
  for (auto [name, render] : kBackends)
    test::expect_input_error([&] { render_gbuffer(render, s, o); }, {"--aov", "adaptive"}, name);
}

TEST(GBuffer, ParsesAovNames) {
  EXPECT_EQ(parse_aovs("depth"), uint(AOV_DEPTH));
  EXPECT_EQ(parse_aovs("material,depth,normal"), uint(AOV_MATERIAL | AOV_DEPTH | AOV_NORMAL));
  EXPECT_EQ(parse_aovs("depth,position,normal,albedo,object,material"), 63u);
  for (const char* bad : {"", "depth,", "Depth", "depth,color", "z"})
    test::expect_input_error([&] { parse_aovs(bad); }, {"--aov", "unknown AOV", "depth, position, normal"}, bad);
}

TEST(GBuffer, ChannelsAndFiles) {
  Scene s = facing_scene(16, 12, true);
  Image img = render_opencl(s, RenderOptions{}, nullptr);
  GBuffer g = render_gbuffer(render_opencl, s);
  Channels ch = aov_channels(g, AOV_DEPTH | AOV_OBJECT | AOV_ALBEDO);
  ASSERT_EQ(ch.names, (std::vector<std::string>{"Z", "albedo.R", "albedo.G", "albedo.B", "objectId"}));
  EXPECT_EQ(ch.data.size(), 16u * 12u * 5u);
  EXPECT_EQ(aov_path("dir/out.png", "depth"), "dir/out.depth.exr");
  EXPECT_EQ(aov_path("out.hdr", "normal"), "out.normal.exr");

  test::TempDir dir("gbuffer");
  write_image_and_aovs(dir.path("a.exr"), img, g, AOV_DEPTH | AOV_OBJECT | AOV_MATERIAL);
  int w = 0, h = 0;
  Channels got = read_channels(dir.path("a.exr"), &w, &h);
  ASSERT_EQ(w, 16);
  ASSERT_EQ(h, 12);
  auto channel = [&](const std::string& name, int x, int y) {
    auto it = std::find(got.names.begin(), got.names.end(), name);
    EXPECT_NE(it, got.names.end()) << name;
    size_t c = size_t(it - got.names.begin());
    return got.data[(size_t(y) * 16 + size_t(x)) * got.names.size() + c];
  };
  EXPECT_EQ(got.names.size(), 6u);
  EXPECT_EQ(channel("R", 3, 4), img.at(3, 4)[0]);
  EXPECT_EQ(channel("Z", 3, 4), g.at(3, 4).position.w);
  EXPECT_EQ(channel("objectId", 3, 4), float(g.at(3, 4).object));
  EXPECT_EQ(channel("materialId", 3, 4), float(g.at(3, 4).material));

  write_image_and_aovs(dir.path("b.png"), img, g, AOV_NORMAL | AOV_POSITION);
  EXPECT_TRUE(std::filesystem::exists(dir.path("b.png")));
  Channels n = read_channels(dir.path("b.normal.exr"), &w, &h);
  EXPECT_EQ(n.names, (std::vector<std::string>{"N.X", "N.Y", "N.Z"}));
  EXPECT_EQ(n.data[(4 * 16 + 3) * 3 + 2], g.at(3, 4).normal.z);
  EXPECT_TRUE(std::filesystem::exists(dir.path("b.position.exr")));
  EXPECT_FALSE(std::filesystem::exists(dir.path("b.depth.exr")));
}

}  // namespace
}  // namespace raytree
