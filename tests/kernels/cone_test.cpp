// cone_test.cpp: ray cones (kernels/cone.h): the box-filtered checker against numerical integration, the footprint
// of a cone on a tilted plane, how mirror reflection and refraction bend a cone, and a camera cone's spread.
#include <gtest/gtest.h>

#include <random>

#include "embree/render_embree.h"
#include "kernels/camera.h"
#include "kernels/shade.h"
#include "opencl/render_opencl.h"
#include "render/host_shading.h"
#include "test_util.h"

namespace raytree {
namespace {

// The share of [q - h, q + h] in odd cells, by the midpoint rule with a million steps.
double odd_share_numeric(double q, double h) {
  const int n = 1000000;
  double odd = 0.0;
  for (int i = 0; i < n; ++i) {
    double x = q - h + (i + 0.5) * (2.0 * h / n);
    odd += (long long)std::floor(x) & 1 ? 1.0 : 0.0;
  }
  return odd / n;
}

TEST(Cone, OddCellShareIsTheBoxFilterOfTheCells) {
  EXPECT_EQ(odd_cells_share(0.5f, 0.25f), 0.0f);  // inside cell 0
  EXPECT_EQ(odd_cells_share(1.5f, 0.25f), 1.0f);  // inside cell 1
  EXPECT_NEAR(odd_cells_share(1.0f, 0.5f), 0.5f, 1e-6f);
  EXPECT_NEAR(odd_cells_share(1.25f, 0.5f), 0.75f, 1e-6f);   // [0.75, 1.75]: 0.75 of it odd
  EXPECT_NEAR(odd_cells_share(-0.25f, 0.5f), 0.75f, 1e-6f);  // [-0.75, 0.25]: cell -1 is odd
  EXPECT_EQ(odd_cells_share(3.7f, 0.0f), 1.0f);              // no width: the point's cell
  EXPECT_EQ(odd_cells_share(3.7f, 2e4f), 0.5f);
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> q(-50.0f, 50.0f), h(0.001f, 6.0f);
  for (int i = 0; i < 40; ++i) {
    float qi = q(rng), hi = h(rng);
    EXPECT_NEAR(odd_cells_share(qi, hi), odd_share_numeric(qi, hi), 2e-4) << "q " << qi << " h " << hi;
  }
}

TEST(Cone, FilteredCheckerIsTheParityOfThreeAxes) {
  // Two axes half covered, one inside an even cell: half the footprint is odd.
  EXPECT_NEAR(filtered_checker(make_float3(1.0f, 0.5f, 1.0f), make_float3(0.5f, 0.0f, 0.5f)), 0.5f, 1e-6f);
  // One axis three quarters odd, the others inside an odd and an even cell: 1 - 0.75.
  EXPECT_NEAR(filtered_checker(make_float3(1.25f, 1.5f, 0.5f), make_float3(0.5f, 0.1f, 0.1f)), 0.25f, 1e-6f);
  // Point samples: exactly the parity.
  EXPECT_EQ(filtered_checker(make_float3(1.5f, 1.5f, 1.5f), make_float3(0, 0, 0)), 1.0f);
  EXPECT_EQ(filtered_checker(make_float3(1.5f, 1.5f, 0.5f), make_float3(0, 0, 0)), 0.0f);
}

TEST(Cone, FootprintOnATiltedPlaneStretchesBy1OverCos) {
  // A cone of width 2 meeting the plane y = 0 at 60 degrees from its normal, travelling in the yz plane: across the
  // ray (x) the footprint is the width, along it (z) the width / cos(60) = 2 w; the plane has no extent in y.
  const float kPi = 3.14159265f;
  float3 d = make_float3(0.0f, -std::cos(kPi / 3), std::sin(kPi / 3));
  float3 h = cone_footprint(2.0f, d, make_float3(0, 1, 0));
  EXPECT_NEAR(h.x, 1.0f, 1e-5f);
  EXPECT_NEAR(h.y, 0.0f, 1e-3f);
  EXPECT_NEAR(h.z, 2.0f, 1e-5f);
}

TEST(Cone, ConvexMirrorSpreadsByTwiceWidthOverRadius) {
  // A parallel beam (spread 0) of width w on a convex mirror of radius R leaves with spread 2 w / R: the normal
  // turns by w / R across the beam and the reflection by twice that.
  EXPECT_NEAR(reflected_spread(0.0f, 0.01f, 1.0f / 2.0f), 0.01f, 1e-7f);
  EXPECT_NEAR(reflected_spread(0.001f, 0.01f, -1.0f / 2.0f), 0.001f - 0.01f, 1e-7f);  // concave: converging
  EXPECT_EQ(reflected_spread(0.003f, 0.01f, 0.0f), 0.003f);                           // flat: unchanged
}

TEST(Cone, RefractionAtNormalIncidenceIsThinLens) {
  // At normal incidence into glass (1 -> 1.5) a parallel beam converges with spread (1/1.5 - 1) w / R (the surface's
  // power (n2 - n1) / R seen from inside, in angle per width), and an incoming spread shrinks by n1 / n2.
  float w = 0.01f, R = 2.0f;
  EXPECT_NEAR(refracted_spread(0.0f, w, 1.0f / R, 1.0f, 1.5f, 1.0f, 1.0f), (1.0f / 1.5f - 1.0f) * w / R, 1e-7f);
  EXPECT_NEAR(refracted_spread(0.003f, 0.0f, 1.0f / R, 1.0f, 1.5f, 1.0f, 1.0f), 0.002f, 1e-7f);
}

TEST(Cone, CameraSpreadIsThePixelAngleTimesTheFootprint) {
  Scene s;
  s.camera.position = glm::vec3(0, 0, 0);
  s.camera.look_at = glm::vec3(0, 0, -1);
  s.camera.fov_deg = 90.0f;
  Camera cam = make_camera(s.camera, 100, 100);
  cam.cone = 1.0f;
  // 90 degrees over 100 pixels: at the centre a pixel subtends 2 / 100 radians (tan 45 = 1, half the image is 50 px).
  EXPECT_NEAR(camera_cone_spread(cam, 50.0f, 50.0f, 1.0f), 0.02f, 1e-5f);
  EXPECT_NEAR(camera_cone_spread(cam, 50.0f, 50.0f, 0.25f), 0.005f, 1e-6f);
  cam.spp = 16;
  PathState p = camera_grid_path(cam, 50, 50, 5);
  EXPECT_NEAR(p.weight.w, 0.005f, 1e-4f);  // a sample of a 4 x 4 grid stands for a quarter pixel
  EXPECT_EQ(p.cone_width, 0.0f);
  cam.cone = 0.0f;  // cones off
  EXPECT_EQ(camera_grid_path(cam, 50, 50, 5).weight.w, 0.0f);
}

// A mirror sphere's reflection child carries the cone of width t * spread at the hit and the spread bent by 2 w / R.
TEST(Cone, ShadingHandsTheConeToTheReflectedRay) {
  Scene s;
  Material mirror = test::matte({1, 1, 1}, 0.0f, 0.0f);
  mirror.kr = make_float4(1, 1, 1, 0);
  uint m = test::add_material(s, mirror, "mirror");
  test::add_sphere(s, glm::vec3(0, 0, 0), 2.0f, m);
  RenderOptions o;
  HostShading host(s, o);
  SceneConstants sc = render_constants(s, o);
  sc.max_depth = 2;
  Ray ray;
  ray.org = make_float4(0, 0, 10, 0);
  ray.dir = make_float4(0, 0, -1, RT_INFINITY);
  Hit hit{8.0f, prim_ref(PRIM_SPHERE, 0u), 0, 0};
  PathState path = test::camera_path_state();
  path.weight.w = 0.001f;  // spread: the width at the hit is 8 * 0.001
  std::vector<ShadowRay> shadow(std::max<uint>(1, sc.shadow_slots));
  Ray child_rays[2];
  PathState child_paths[2] = {};
  MediumStack child_media[2] = {air_medium(), air_medium()};
  uint counters[NUM_COUNTERS] = {};
  shade_surface_point(host.g, host.sd, sc, ray, hit, path, air_medium(), shadow.data(), child_rays, child_paths,
                      child_media, counters);
  ASSERT_GE(child_rays[0].dir.w, 0.0f);
  EXPECT_NEAR(child_paths[0].cone_width, 0.008f, 1e-6f);
  EXPECT_NEAR(child_paths[0].weight.w, 0.001f + 2.0f * 0.008f / 2.0f, 1e-6f);
}

// At 96x72, 1 and 16 samples per pixel with cones are much closer to the converged image (256 samples with
// point-sampled textures) than without (RMSE below 0.75 times), and OpenCL and Embree agree on them.
void expect_cones_to_antialias(const Scene& s) {
  RenderOptions o;
  o.width = 96;
  o.height = 72;
  o.spp = 256;
  o.ray_cones = false;
  Image reference = render_embree(s, o);
  for (int spp : {1, 16}) {
    o.spp = spp;
    o.ray_cones = false;
    double none = image_rmse(render_embree(s, o), reference);
    o.ray_cones = true;
    Image cones = render_embree(s, o);
    double with = image_rmse(cones, reference);
    std::cout << spp << " spp: RMSE " << with << " with cones, " << none << " without\n";
    EXPECT_LT(with, 0.75 * none) << spp << " spp";
    EXPECT_LE(test::share_of_pixels_differing(render_opencl(s, o), cones), 0.01) << spp << " spp, OpenCL vs Embree";
  }
}

// The Whitted scene: a checkered floor to the horizon, seen directly, in a mirror and through glass.
TEST(Cone, ConesAntialiasTheCheckeredFloor) {
  expect_cones_to_antialias(test::load_render_ready(std::string(RAYTREE_SCENES) + "/whitted.json"));
}

// A floor of two triangles to the horizon, textured with one-texel black and white checks (8 x 8 texels per world
// unit), lit by the ambient term alone (so a pixel is its texture's mean over the pixel), seen from 0.5 above.
Scene textured_floor() {
  Scene s;
  s.camera.position = glm::vec3(0, 0.5f, 0);
  s.camera.look_at = glm::vec3(0, 0.3f, -10);
  s.camera.fov_deg = 40.0f;
  s.ambient = glm::vec3(1.0f);
  Material m = test::matte({1, 1, 1}, 1.0f, 0.0f);
  m.texture = 0;
  uint mi = test::add_material(s, m, "floor");
  TextureImage t;
  t.width = t.height = 8;
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 8; ++x) t.texels.push_back((x + y) % 2 ? make_float4(1, 1, 1, 0) : make_float4(0, 0, 0, 0));
  s.textures.push_back(t);
  float4 c[4] = {make_float4(-50, 0, 0, 0), make_float4(50, 0, 0, 0), make_float4(50, 0, -100, 0),
                 make_float4(-50, 0, -100, 0)};
  float uv[4][2] = {{0, 0}, {100, 0}, {100, 100}, {0, 100}};
  for (int k : {0, 1}) {
    int i0 = 0, i1 = k == 0 ? 1 : 2, i2 = k == 0 ? 2 : 3;
    TriangleAttributes a{};
    a.n0 = a.n1 = a.n2 = make_float4(0, 1, 0, 0);
    a.uv01 = make_float4(uv[i0][0], uv[i0][1], uv[i1][0], uv[i1][1]);
    a.uv2 = make_float4(uv[i2][0], uv[i2][1], 0, 0);
    s.triangle_attributes.push_back(a);
    Triangle tri{};
    tri.v0 = c[i0], tri.v1 = c[i1], tri.v2 = c[i2];
    tri.material = mi;
    tri.object = 0;
    tri.shading = SHADING_FLAT;
    tri.attributes = uint(s.triangle_attributes.size() - 1);
    s.triangles.push_back(tri);
  }
  s.object_names.push_back("floor");
  return s;
}

// Mip levels chosen by the cones: far texels average out instead of aliasing.
TEST(Cone, ConesPickMipLevelsOfTextures) { expect_cones_to_antialias(textured_floor()); }

}  // namespace
}  // namespace raytree
