// robustness_test.cpp: every class of ../shared/ROBUSTNESS.md on the OpenCL backend in float32 (one ray per
// work-item, and in packets) and float64 and on the Embree path, each with its pass criterion: zero wrong answers
// (tests/robustness_cases.h). Class 7 (sphere tracing) waits for SDF objects; class 5 (refraction) is tested on the
// host in tests/kernels/refraction_test.cpp and on the devices below.
#include <gtest/gtest.h>

#include <functional>
#include <sstream>

#include "embree/render_embree.h"
#include "opencl/device_profile.h"
#include "opencl/opencl.h"
#include "opencl/render_opencl.h"
#include "robustness_cases.h"
#include "test_util.h"

namespace raytree {
namespace {

struct Backend {
  const char* name;
  const char* backend;
  bool double_precision;
  bool embree_watertight;
  bool packets;  // OpenCL: consecutive rays in packets (kernels/bvh_packet.h)
};
const Backend kBackends[] = {{"opencl-float32", "opencl", false, false, false},
                             {"opencl-float32-packets", "opencl", false, false, true},
                             {"opencl-float64", "opencl", true, false, false},
                             {"embree", "embree", false, false, false},
                             {"embree-watertight", "embree", false, true, false}};

std::vector<Hit> cast(const robustness::Case& c, const Backend& b) {
  CastOptions o;
  o.backend = b.backend;
  o.double_precision = b.double_precision;
  o.embree_watertight = b.embree_watertight;
  o.packets = b.packets;
  o.any_hit = c.any_hit;
  return cast_rays(c.scene, c.rays, o);
}

// Zero wrong answers on every backend. The one exception is stated, not hidden: Embree's own triangle
// test, even in robust mode, lets some rays aimed exactly at a vertex through (RenderKit/embree issues 174,
// 181, 387); there it must be exact everywhere else, and its vertex leaks stay below 1% of those rays
// (measured: 0.48% near the origin, 0.06% far from it). "embree-watertight" (Embree's BVH with raytree's
// triangle test) has none.
// On a device without cl_khr_fp64 (tests/devices.sh selects each device through RAYTREE_DEVICE) the float64 backend
// is left out and the test is marked skipped, after every other backend was checked.
void expect_no_failures(robustness::Case c) {
  std::ostringstream warnings;
  drop_invalid_primitives(c.scene, warnings);
  DeviceInfo device = select_device("");
  bool skipped_fp64 = false;
  std::string packet_fault = known_fault_allowed() ? "" : known_driver_fault(device, 0, false, true);
  for (const Backend& b : kBackends) {
    if (b.double_precision && !device.fp64) {
      skipped_fp64 = true;
      continue;
    }
    if (b.packets && !packet_fault.empty()) continue;  // refused: skipped below
    std::vector<Hit> hits = cast(c, b);
    size_t wrong = c.failures(c.scene, c.rays, hits);
    std::cout << c.name << " on " << b.name << ": " << wrong << " wrong of " << c.rays.size() << " rays\n";
    if (std::string(b.name) != "embree" || c.at_vertex.empty()) {
      EXPECT_EQ(wrong, 0u) << c.name << " on " << b.name;
      continue;
    }
    size_t off_vertex = 0, vertex_rays = 0, vertex_leaks = 0;
    for (size_t i = 0; i < hits.size(); ++i) {
      bool leak = hits[i].prim == PRIM_NONE;
      vertex_rays += c.at_vertex[i];
      (c.at_vertex[i] ? vertex_leaks : off_vertex) += leak;
    }
    std::cout << "  embree: " << vertex_leaks << " leaks at exact vertices, " << off_vertex << " elsewhere\n";
    EXPECT_EQ(off_vertex, 0u) << c.name;
    EXPECT_LE(vertex_leaks, vertex_rays / 100) << c.name;
  }
  if (!packet_fault.empty()) GTEST_SKIP() << "skipped: opencl-float32-packets refused: " << packet_fault;
  if (skipped_fp64) GTEST_SKIP() << "skipped: cl_khr_fp64 missing on '" << device.name << "' (opencl-float64 not run)";
}

TEST(Robustness, WatertightSphereNearTheOrigin) {
  expect_no_failures(robustness::watertight_sphere({0, 0, 0}, 1.0f, 56));
}
TEST(Robustness, WatertightSphereFarFromTheOrigin) {
  expect_no_failures(robustness::watertight_sphere({148376.0f, 1234.0f, -223423.0f}, 10.0f, 56));
}
TEST(Robustness, SlabTestWithAxisParallelRaysOnNodeFaces) { expect_no_failures(robustness::slab_axis_parallel()); }
TEST(Robustness, NoShadowAcneAndContactShadowsAtEveryScale) {
  for (float offset : {0.0f, 1e2f, 1e4f, 1e5f, 1e6f}) expect_no_failures(robustness::self_intersection(offset));
}
TEST(Robustness, RaysLeavingASliverMissItAndRaysReturningHitIt) { expect_no_failures(robustness::sliver_crossings()); }
TEST(Robustness, SmallFarSphere) { expect_no_failures(robustness::small_far_sphere()); }
TEST(Robustness, HugeNearSphere) { expect_no_failures(robustness::huge_near_sphere()); }
TEST(Robustness, InvalidGeometryIsDroppedAndInvalidRaysMiss) {
  robustness::Case c = robustness::invalid_geometry_and_rays();
  std::ostringstream warnings;
  EXPECT_EQ(drop_invalid_primitives(c.scene, warnings), 50u);
  EXPECT_EQ(c.scene.triangles.size(), 10000u);  // the identical ones stay: they are valid
  EXPECT_NE(warnings.str().find("dropped 50"), std::string::npos) << warnings.str();
  expect_no_failures(c);
}

// One camera ray, leaving glass through a plane at a chosen angle: total internal reflection exactly
// beyond the critical angle, refraction just below it (on the devices, through the render path).
unsigned long long total_internal_reflections(const char* backend, float ior, double degrees) {
  Scene s;
  Material glass = test::matte({1, 1, 1}, 0, 0);
  glass.kr = glass.kt = make_float4(1, 1, 1, 0);
  glass.ior = ior;
  glass.fresnel = FRESNEL_DIELECTRIC;
  test::add_plane(s, {0, 1, 0}, 0.0f, test::add_material(s, glass, "glass"));  // the glass is below y = 0
  double a = degrees * M_PI / 180.0;
  s.camera.position = {0, -1, 0};
  s.camera.look_at = {float(std::sin(a)), float(-1 + std::cos(a)), 0};
  s.camera.up = {0, 0, 1};
  s.ray_tree.max_depth = 1;
  RenderOptions o;
  o.count_rays = true;  // the test reads the ray counters
  o.width = o.height = 1;
  RenderStats st;
  if (std::string(backend) == "embree")
    render_embree(s, o, &st);
  else
    render_opencl(s, o, &st);
  return st.total_internal;
}

TEST(Robustness, CriticalAngleOnTheDevices) {
  for (const char* b : {"opencl", "embree"}) {
    for (auto [ior, critical] : {std::pair{1.5f, 41.8103149}, std::pair{1.333f, 48.6066524}}) {
      EXPECT_EQ(total_internal_reflections(b, ior, critical - 0.01), 0u) << b << " n = " << ior;
      EXPECT_EQ(total_internal_reflections(b, ior, critical + 0.01), 1u) << b << " n = " << ior;
      EXPECT_EQ(total_internal_reflections(b, ior, 89.99), 1u) << b << " grazing";
    }
  }
}

// A ray that enters a solid glass sphere from outside leaves it without total internal reflection.
TEST(Robustness, NoTotalInternalReflectionOnTheFirstExitOfASphere) {
  Scene s;
  Material glass = test::matte({1, 1, 1}, 0, 0);
  glass.kr = glass.kt = make_float4(1, 1, 1, 0);
  glass.ior = 1.9f;
  glass.fresnel = FRESNEL_DIELECTRIC;
  test::add_sphere(s, {0, 0, 0}, 1.0f, test::add_material(s, glass, "glass"));
  s.camera.position = {0, 0, 4};
  s.camera.fov_deg = 40;
  s.ray_tree.max_depth = 1;
  RenderOptions o;
  o.count_rays = true;  // the test reads the ray counters
  o.width = o.height = 96;
  for (int backend = 0; backend < 2; ++backend) {
    RenderStats st;
    if (backend)
      render_embree(s, o, &st);
    else
      render_opencl(s, o, &st);
    EXPECT_GT(st.refraction_rays, 1000u);
    EXPECT_EQ(st.total_internal, 0u) << (backend ? "embree" : "opencl");
  }
}

// A plane lit by a directional light 1e5 units from the origin renders as one flat colour: no acne.
TEST(Robustness, LitPlaneFarFromTheOriginHasNoAcne) {
  Scene s;
  glm::vec3 c(1e5f, 1e5f, -1e5f);
  Material m = test::matte({0.8f, 0.8f, 0.8f}, 0.0f, 1.0f);
  s.materials.push_back(m);
  s.material_names.push_back("m");
  for (int i = 0; i < 4; ++i) {  // a tessellated plane (triangles), 400 wide
    float x0 = -200.0f + 100.0f * i;
    for (int j = 0; j < 4; ++j) {
      float z0 = -200.0f + 100.0f * j;
      float4 a = to_float4(c + glm::vec3(x0, 0, z0)), b = to_float4(c + glm::vec3(x0, 0, z0 + 100)),
             d = to_float4(c + glm::vec3(x0 + 100, 0, z0 + 100)), e = to_float4(c + glm::vec3(x0 + 100, 0, z0));
      s.triangles.push_back(make_triangle(a, b, d, 0, 0));
      s.triangles.push_back(make_triangle(a, d, e, 0, 0));
    }
  }
  s.object_names.push_back("plane");
  Light sun{};
  sun.type = LIGHT_DIRECTIONAL;
  sun.direction = to_float4(glm::normalize(glm::vec3(0.3f, -1.0f, 0.2f)));
  sun.intensity = make_float4(1, 1, 1, 0);
  s.lights.push_back(sun);
  s.camera.position = c + glm::vec3(0, 60, 80);
  s.camera.look_at = c;
  s.camera.fov_deg = 50;
  float expected = 0.8f * glm::dot(glm::normalize(glm::vec3(0.3f, -1.0f, 0.2f)), glm::vec3(0, -1, 0));
  RenderOptions o;
  o.width = 96;
  o.height = 72;
  for (const Image& img : {render_opencl(s, o), render_embree(s, o)}) {
    size_t acne = 0;
    for (size_t i = 0; i < img.rgb.size(); i += 3) acne += std::fabs(img.rgb[i] - expected) > 1.0f / 255.0f;
    EXPECT_EQ(acne, 0u);
  }
}

// Device differences: float32, float64 and Embree give the same hit decisions on random rays at the
// teapot, but for rays grazing edges (at most 1e-4 of them).
TEST(Robustness, BackendsAgreeOnHitDecisions) {
  Scene s = load_scene(std::string(RAYTREE_SCENES) + "/teapot.json");
  std::vector<Ray> rays;
  unsigned seed = 5;
  auto u = [&] { return float((seed = seed * 1664525u + 1013904223u) >> 8) / float(1 << 24); };
  for (int i = 0; i < 100000; ++i) {
    glm::vec3 o(4 * u() - 2, 3 * u(), 4);
    glm::vec3 t(3.2f * u() - 1.6f, 1.6f * u(), 2 * u() - 1);
    rays.push_back(Ray{to_float4(o, 0.0f), to_float4(t - o, INFINITY)});
  }
  std::vector<std::vector<Hit>> results;
  std::vector<const Backend*> cast_on;
  DeviceInfo device = select_device("");
  for (const Backend& b : kBackends) {
    if (b.double_precision && !device.fp64) continue;  // skipped below, after the others are compared
    cast_on.push_back(&b);
    CastOptions o;
    o.backend = b.backend;
    o.double_precision = b.double_precision;
    o.embree_watertight = b.embree_watertight;
    results.push_back(cast_rays(s, rays, o));
  }
  for (size_t k = 1; k < results.size(); ++k) {
    size_t differ = 0, hits = 0;
    for (size_t i = 0; i < rays.size(); ++i) {
      differ += (results[0][i].prim == PRIM_NONE) != (results[k][i].prim == PRIM_NONE);
      hits += results[0][i].prim != PRIM_NONE;
    }
    std::cout << cast_on[0]->name << " vs " << cast_on[k]->name << ": " << differ << " of " << rays.size()
              << " hit decisions differ (" << hits << " hits)\n";
    EXPECT_GT(hits, rays.size() / 10);
    EXPECT_LE(differ, rays.size() / 10000) << cast_on[k]->name;
  }
  if (!device.fp64) GTEST_SKIP() << "skipped: cl_khr_fp64 missing on '" << device.name << "' (opencl-float64 not run)";
}

}  // namespace
}  // namespace raytree
