// scene_features_test.cpp: a scene's feature set, the kernel variant it selects, and the rule that a
// specialized variant renders exactly what the generic one does.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <sstream>

#include "opencl/program_loader.h"
#include "opencl/render_opencl.h"
#include "scene/scene_features.h"
#include "test_util.h"

namespace raytree {
namespace {

bool has(const std::vector<std::string>& v, const std::string& name) {
  return std::find(v.begin(), v.end(), name) != v.end();
}

Scene matte_teapot() {
  Scene s = load_scene(std::string(RAYTREE_SCENES) + "/teapot.obj");  // a bare mesh: default material and light
  s.lights.assign(1, test::point_light({3, 5, 8}, {40, 40, 40}, 0, 0, 1));
  return s;
}

TEST(SceneFeatures, MatteMeshNeedsNoRefractionFresnelOrSpheres) {
  Scene s = matte_teapot();
  SceneConstants sc = render_constants(s, RenderOptions{});
  std::vector<std::string> names = scene_feature_names(s, sc);
  for (const char* absent :
       {"refraction", "fresnel", "spheres", "planes", "reflection", "spot-lights", "transparent-shadows"})
    EXPECT_FALSE(has(names, absent)) << absent;
  EXPECT_TRUE(has(names, "triangles"));
  EXPECT_TRUE(has(names, "point-lights"));
  EXPECT_EQ(scene_features(s, sc), FEATURE_TRIANGLES);  // a bare OBJ without normals is flat
}

TEST(SceneFeatures, WhittedSceneNeedsTheRayTreeButNoTriangles) {
  Scene s = load_scene(std::string(RAYTREE_SCENES) + "/whitted.json");
  SceneConstants sc = render_constants(s, RenderOptions{});
  uint f = scene_features(s, sc);
  EXPECT_EQ(f & (FEATURE_TRIANGLES | FEATURE_SPOT_LIGHTS | FEATURE_TRANSMISSIVE_SHADOWS), 0u);
  EXPECT_EQ(f & (FEATURE_SPHERES | FEATURE_PLANES | FEATURE_REFLECTION | FEATURE_REFRACTION),
            FEATURE_SPHERES | FEATURE_PLANES | FEATURE_REFLECTION | FEATURE_REFRACTION);
  EXPECT_TRUE(has(scene_feature_names(s, sc), "fresnel"));
  sc.max_depth = 0;  // no secondary rays: no ray-tree features at all
  EXPECT_EQ(scene_features(s, sc) & (FEATURE_REFLECTION | FEATURE_REFRACTION), 0u);
}

// Specialized and generic kernels give the same image (linear float, max difference 1e-6) on every scene.
TEST(SceneFeatures, SpecializedKernelsRenderExactlyWhatGenericOnesDo) {
  std::vector<std::string> files = test::scene_files();
  ASSERT_GE(files.size(), 6u);
  for (const std::string& f : files) {
    Scene s = test::load_render_ready(f);
    RenderOptions o;
    o.width = 64;
    o.height = 48;
    RenderStats ss, sg;
    Image specialized = render_opencl(s, o, &ss);
    o.generic_kernels = true;
    Image generic = render_opencl(s, o, &sg);
    EXPECT_EQ(sg.features, FEATURE_ALL);
    float worst = 0.0f;
    for (size_t i = 0; i < generic.rgb.size(); ++i)
      worst = std::max(worst, std::fabs(generic.rgb[i] - specialized.rgb[i]));
    std::cout << std::filesystem::path(f).filename().string() << ": variant " << feature_build_option(ss.features)
              << ", max difference from generic " << worst << "\n";
    EXPECT_LE(worst, 1e-6f) << f;
  }
}

TEST(SceneFeatures, TheCacheKeyChangesWithTheFeatureSet) {
  std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("raytree-variant-cache-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  setenv("XDG_CACHE_HOME", dir.c_str(), 1);
  DeviceInfo dev = select_device("");
  cl::Context ctx(dev.device);
  ProgramLoader a(ctx, dev, true, feature_build_option(FEATURE_TRIANGLES));
  a.load("intersect_closest.cl");
  ProgramLoader b(ctx, dev, true, feature_build_option(FEATURE_TRIANGLES | FEATURE_SPHERES));
  b.load("intersect_closest.cl");
  EXPECT_EQ(b.cache_hits(), 0);
  ProgramLoader again(ctx, dev, true, feature_build_option(FEATURE_TRIANGLES));
  again.load("intersect_closest.cl");
  EXPECT_EQ(again.cache_hits(), 1);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace raytree
