// sdf_render_test.cpp: SDF objects rendered end to end on both backends: an SDF sphere renders like the analytic
// sphere it replaces (opaque, mirror and glass: shadow, reflection and refraction rays on SDF hits), the
// showcase scene matches between OpenCL and Embree, and both count the same marches for --stats.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <glm/gtc/matrix_transform.hpp>

#include "embree/render_embree.h"
#include "kernels/sdf.h"
#include "opencl/render_opencl.h"
#include "query/cast.h"
#include "scene/scene_features.h"
#include "scene/sdf_build.h"
#include "test_util.h"

namespace raytree {
namespace {

// A checkered floor and three balls (matte, mirror, glass), as analytic spheres or as SDF spheres.
Scene three_balls(bool sdf) {
  Scene s;
  s.camera.position = glm::vec3(0, 1.6f, 4.5f);
  s.camera.look_at = glm::vec3(0, 0.5f, 0);
  s.camera.fov_deg = 45.0f;
  s.ambient = glm::vec3(0.1f);
  s.background = glm::vec3(0.1f, 0.1f, 0.15f);
  Material floor = test::matte(glm::vec3(0.8f), 0.2f, 0.8f);
  floor.pattern = PATTERN_CHECKER;
  floor.color2 = make_float4(0.2f, 0.2f, 0.3f, 0);
  floor.pattern_scale = 0.5f;
  Material mirror = test::matte(glm::vec3(0.9f), 0.0f, 0.1f);
  mirror.kr = make_float4(0.8f, 0.8f, 0.8f, 0);
  Material glass = test::matte(glm::vec3(1.0f), 0.0f, 0.0f);
  glass.kr = make_float4(1, 1, 1, 0);
  glass.kt = make_float4(1, 1, 1, 0);
  glass.ior = 1.5f;
  glass.fresnel = FRESNEL_DIELECTRIC;
  uint mats[3] = {test::add_material(s, test::matte(glm::vec3(0.8f, 0.2f, 0.1f), 0.2f, 0.8f), "red"),
                  test::add_material(s, mirror, "mirror"), test::add_material(s, glass, "glass")};
  test::add_plane(s, glm::vec3(0, 1, 0), 0.0f, test::add_material(s, floor, "floor"));
  glm::vec3 centres[3] = {{-1.2f, 0.5f, -0.3f}, {0.0f, 0.5f, -0.8f}, {1.1f, 0.5f, 0.4f}};
  for (int i = 0; i < 3; ++i) {
    if (!sdf) {
      test::add_sphere(s, centres[i], 0.5f, mats[i]);
      continue;
    }
    SdfExpr e;
    e.params = make_float4(0.5f, 0, 0, 0);
    e.transform = glm::translate(glm::mat4(1.0f), centres[i]);
    s.object_names.push_back("sdf ball");
    append_sdf_object(s, e, mats[i], uint(s.object_names.size() - 1), SdfSettings{});
  }
  s.lights.push_back(test::point_light(glm::vec3(2, 5, 3), glm::vec3(30), 1, 0, 1));
  return s;
}

// Differences are confined to silhouettes and the edges of shadows and refracted checkers, where the SDF hit
// (up to eps before the exact one) lands in the neighbouring pixel: at most 1% of pixels differ by more than
// 2/255 (0.4% measured).
TEST(SdfRender, AnSdfSphereRendersLikeTheAnalyticSphere) {
  Scene analytic = three_balls(false), sdf = three_balls(true);
  RenderOptions o;
  o.count_rays = true;  // the test reads the ray counters
  o.width = 64;
  o.height = 64;
  for (const char* backend : {"opencl", "embree"}) {
    bool cl = std::string(backend) == "opencl";
    RenderStats st;
    Image a = cl ? render_opencl(analytic, o) : render_embree(analytic, o);
    Image b = cl ? render_opencl(sdf, o, &st) : render_embree(sdf, o, &st);
    double share = test::share_of_pixels_differing(a, b);
    std::cout << backend << ": sdf balls vs analytic balls 64x64: " << 100.0 * share
              << "% of pixels differ by more than 2/255; mean " << double(st.sdf_steps) / double(st.sdf_marches)
              << " steps, max " << st.sdf_max_steps << ", capped " << st.sdf_capped << "\n";
    EXPECT_LE(share, 0.01) << backend;
    EXPECT_GT(st.refraction_rays, 0u);
    EXPECT_GT(st.reflection_rays, 0u);
  }
}

TEST(SdfRender, ShowcaseMatchesBetweenBackendsAndCountsMarchesAlike) {
  Scene s = test::load_render_ready(std::string(RAYTREE_SCENES) + "/sdf_csg.json");
  EXPECT_TRUE(scene_features(s, render_constants(s, RenderOptions{})) & FEATURE_SDF);
  RenderOptions o;
  o.count_rays = true;  // the test reads the ray counters
  o.width = 64;
  o.height = 48;
  RenderStats sc, se;
  Image cl = render_opencl(s, o, &sc), em = render_embree(s, o, &se);
  double share = test::share_of_pixels_differing(cl, em);
  std::cout << "sdf_csg.json 64x48: " << 100.0 * share << "% of pixels differ by more than 2/255; marches opencl "
            << sc.sdf_marches << " embree " << se.sdf_marches << "\n";
  EXPECT_LE(share, 0.001);  // the metric of Parity.OpenClMatchesEmbreeOnEveryScene
  ASSERT_GT(sc.sdf_marches, 0u);
  // Marches depend on the traversal order (a closer hit found first shortens later rays): Embree's BVH and the
  // kernels' Bvh visit the same primitives in different orders, and measure 3% apart here.
  EXPECT_NEAR(double(sc.sdf_marches), double(se.sdf_marches), 0.1 * double(se.sdf_marches));
  EXPECT_NEAR(double(sc.sdf_steps), double(se.sdf_steps), 0.1 * double(se.sdf_steps));
  EXPECT_LE(sc.sdf_max_steps, uint(SDF_MAX_STEPS));
  EXPECT_LE(double(sc.sdf_capped), 0.01 * double(sc.sdf_marches));
}

// `raytree cast` answers SDF hits alike on OpenCL (float and double) and Embree, numbered after the planes.
TEST(SdfRender, CastNumbersSdfHitsAfterThePlanes) {
  Scene s = test::load_render_ready(std::string(RAYTREE_SCENES) + "/sdf_csg.json");
  std::vector<Ray> rays = {Ray{make_float4(0, 1.05f, 5, 0), make_float4(0, 0, -1, INFINITY)},   // the carved cube
                           Ray{make_float4(0, 0.55f, 5, 0), make_float4(0, 0, -1, INFINITY)}};  // the glass blob
  uint first_sdf = uint(s.triangles.size() + s.spheres.size() + s.planes.size());
  CastOptions o;
  std::vector<Hit> cl = cast_rays(s, rays, o);
  o.double_precision = true;
  std::vector<Hit> dbl = cast_rays(s, rays, o);
  o.double_precision = false;
  o.backend = "embree";
  std::vector<Hit> em = cast_rays(s, rays, o);
  for (size_t i = 0; i < rays.size(); ++i) {
    ASSERT_EQ(prim_kind(cl[i].prim), PRIM_SDF) << i;
    EXPECT_EQ(prim_id(s, cl[i].prim), first_sdf + uint(i));
    EXPECT_EQ(em[i].prim, cl[i].prim);
    EXPECT_EQ(dbl[i].prim, cl[i].prim);
    EXPECT_EQ(em[i].t, cl[i].t);  // the same float code
    EXPECT_NEAR(dbl[i].t, cl[i].t, 1e-5f);
  }
  EXPECT_NEAR(cl[0].t, 5.0f + 1.3f - 0.55f / std::cos(glm::radians(30.0f)), 1e-3f);  // the front edge's face at x = 0
}

std::string run(const std::string& args) {
  FILE* p = popen((std::string(RAYTREE_EXE) + " " + args + " 2>&1").c_str(), "r");
  std::string out;
  char buf[4096];
  size_t n;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, n);
  EXPECT_EQ(pclose(p), 0) << out;
  return out;
}

TEST(SdfRender, InfoAndStatsReportSdfs) {
  test::TempDir dir("sdf-cli");
  std::string scene = std::string(RAYTREE_SCENES) + "/sdf_csg.json";
  std::string info = run("info " + scene);
  EXPECT_NE(info.find("features: triangles spheres planes sdf "), std::string::npos) << info;
  EXPECT_NE(info.find("sdf)"), std::string::npos) << info;  // the kernel variant's bits end with sdf
  std::string stats = run("render " + scene + " -o " + dir.path("s.png") + " --width 32 --height 24 --stats --quiet");
  EXPECT_NE(stats.find("sdf marching: mean "), std::string::npos) << stats;
  EXPECT_NE(stats.find(" capped "), std::string::npos) << stats;
}

}  // namespace
}  // namespace raytree
