// adaptive_test.cpp: Whitted's adaptive supersampling (host/render/adaptive.h) against a converged reference: on the
// Whitted scene and a mesh scene, at a cap of 16 samples per pixel, it traces few samples per pixel on average and
// its RMSE stays close to that of 16 uniform samples per pixel.
#include <gtest/gtest.h>

#include <iomanip>

#include "embree/render_embree.h"
#include "test_util.h"

namespace raytree {
namespace {

struct AdaptiveCase {
  const char* scene;
  int width, height;
  float threshold;
  int depth;
  bool centre, neighbours;              // AdaptiveSampling::centre and ::neighbours
  bool display;                         // AdaptiveSampling::perceptual
  double max_mean_spp, max_rmse_ratio;  // the bounds it must meet
};

class AdaptiveTarget : public ::testing::TestWithParam<AdaptiveCase> {};

std::string case_name(const ::testing::TestParamInfo<AdaptiveCase>& i) {
  const AdaptiveCase& c = i.param;
  std::string scene = c.scene;
  return scene.substr(0, scene.find('.')) + "_" + std::to_string(c.width) + "x" + std::to_string(c.height) + "_t" +
         std::to_string(int(c.threshold * 100 + 0.5f)) + "_depth" + std::to_string(c.depth) +
         (c.centre ? "_centre" : "") + (c.neighbours ? "_neighbours" : "") + (c.display ? "_display" : "");
}

void PrintTo(const AdaptiveCase& c, std::ostream* os) { *os << case_name({c, 0}); }

// Every image with the renderer's defaults (ray cones on), on the Embree path: the reference is 16 x 16 regular
// samples per pixel, which share no sample position with the 4 x 4 grid or the adaptive lattice (a 12 x 12 grid
// would hold the 4 x 4 one, and flatter uniform sampling's error by a fifth).
TEST_P(AdaptiveTarget, FewSamplesAndTheErrorOfSixteen) {
  const AdaptiveCase& c = GetParam();
  Scene s = test::load_render_ready(std::string(RAYTREE_SCENES) + "/" + c.scene);
  RenderOptions o;
  o.width = c.width;
  o.height = c.height;
  o.spp = 256;
  Image reference = render_embree(s, o);
  o.spp = 16;
  Image uniform = render_embree(s, o);
  o.spp = 0;
  o.adaptive.on = true;
  o.adaptive.threshold = c.threshold;
  o.adaptive.depth = c.depth;
  o.adaptive.centre = c.centre;
  o.adaptive.neighbours = c.neighbours;
  o.adaptive.perceptual = c.display;
  o.adaptive.max_samples = 16;
  RenderStats st;
  Image adaptive = render_embree(s, o, &st);
  double ratio = image_rmse(adaptive, reference) / image_rmse(uniform, reference);
  std::cout << case_name({c, 0}) << ": samples per pixel mean " << std::setprecision(3) << st.samples_per_pixel_mean
            << " max " << st.samples_per_pixel_max << "; RMSE " << image_rmse(adaptive, reference) << " against "
            << image_rmse(uniform, reference) << " for 16 uniform (ratio " << ratio << ")\n";
  EXPECT_LE(st.samples_per_pixel_mean, c.max_mean_spp);
  EXPECT_LE(st.samples_per_pixel_max, 16);
  EXPECT_LE(ratio, c.max_rmse_ratio);
}

// The first case is the goal: on the Whitted scene, at most 4 samples per pixel on average for at most 1.1 times the
// RMSE of 16 uniform ones. It runs at 320x240 (half the scene's own 640x480), larger than the other rendering tests:
// the share of pixels holding an edge grows as the image shrinks (at 128x96 the same settings take 5.8 samples per
// pixel), so a smaller image would test another scene. The others are regression bounds a few percent above what
// was measured (README.md, "Antialiasing and area lights"): plain corner sampling (Whitted's) and the mesh scene,
// whose floor's dim checks, below a linear threshold, need the pixel centres and display contrast.
INSTANTIATE_TEST_SUITE_P(
    Scenes, AdaptiveTarget,
    ::testing::Values(AdaptiveCase{"whitted.json", 320, 240, 0.06f, 2, false, true, false, 4.0, 1.1},
                      AdaptiveCase{"whitted.json", 64, 48, 0.1f, 2, false, false, false, 6.5, 1.95},
                      AdaptiveCase{"teapot.json", 64, 48, 0.05f, 2, true, true, false, 7.7, 1.22},
                      AdaptiveCase{"teapot.json", 64, 48, 0.1f, 2, true, true, true, 7.0, 1.47}),
    case_name);

}  // namespace
}  // namespace raytree
