// progressive_pass_test.cpp: the render API that raytree view refines with. A progressive pass
// (RenderOptions::sample_index) traces one sample of each pixel's grid exactly as the whole render does, so the
// spp passes sum to the box-filtered spp render: bit for bit on the Embree path (it adds a pixel's samples in
// sample order, as the sum of the passes does) and within float rounding on OpenCL (the wavefront adds them depth
// by depth: each partial sum may round differently). The G-buffer comes with the pass of its own sample, the same
// bits as the whole render's. A renderer session (OpenClRenderer, EmbreeRenderer) gives the images of fresh
// renders after camera changes, and a cancelled render leaves it usable.
#include <gtest/gtest.h>

#include <cstring>

#include "embree/render_embree.h"
#include "kernels/camera.h"
#include "opencl/render_opencl.h"
#include "render/gbuffer.h"
#include "test_util.h"

namespace raytree {
namespace {

Image render_with(const std::string& backend, const Scene& s, const RenderOptions& o) {
  return backend == "embree" ? render_embree(s, o) : render_opencl(s, o);
}

// The largest difference between two images, relative to the larger value (at least 1).
double max_relative_difference(const Image& a, const Image& b) {
  double worst = 0.0;
  for (size_t i = 0; i < a.rgb.size(); ++i)
    worst = std::max(worst, std::fabs(double(a.rgb[i]) - double(b.rgb[i])) /
                                std::max({1.0, std::fabs(double(a.rgb[i])), std::fabs(double(b.rgb[i]))}));
  return worst;
}

bool same_bits(const Image& a, const Image& b) {
  return a.width == b.width && a.height == b.height && a.rgb.size() == b.rgb.size() &&
         std::memcmp(a.rgb.data(), b.rgb.data(), a.rgb.size() * sizeof(float)) == 0;
}

// The sum of the passes s = 0 .. spp - 1, added in sample order.
Image sum_of_passes(const std::string& backend, const Scene& s, RenderOptions o) {
  int spp = render_spp(s, o);
  Image sum;
  for (int i = 0; i < spp; ++i) {
    o.sample_index = i;
    Image pass = render_with(backend, s, o);
    if (i == 0) {
      sum = pass;
      std::fill(sum.rgb.begin(), sum.rgb.end(), 0.0f);
    }
    for (size_t k = 0; k < sum.rgb.size(); ++k) sum.rgb[k] += pass.rgb[k];
  }
  return sum;
}

struct PassCase {
  const char* scene;
  int spp;
  int sampling;
};

class ProgressivePass : public ::testing::TestWithParam<std::string> {};

TEST_P(ProgressivePass, PassesSumToTheWholeRender) {
  // Refraction and two lights (whitted), and area lights sampled per camera sample (soft_shadows: their random
  // keys include the sample index, so a pass must keep its sample's index).
  for (PassCase c :
       {PassCase{"whitted.json", 4, int(SAMPLING_JITTERED)}, PassCase{"whitted.json", 9, int(SAMPLING_REGULAR)},
        PassCase{"soft_shadows.json", 4, int(SAMPLING_JITTERED)}}) {
    SCOPED_TRACE(std::string(c.scene) + " at " + std::to_string(c.spp) + " spp");
    Scene s = test::load_render_ready(std::string(RAYTREE_SCENES) + "/" + c.scene);
    RenderOptions o;
    o.width = 48, o.height = 36, o.spp = c.spp, o.sampling = c.sampling, o.filter = int(FILTER_BOX);
    Image whole = render_with(GetParam(), s, o);
    Image sum = sum_of_passes(GetParam(), s, o);
    if (GetParam() == "embree") {
      EXPECT_TRUE(same_bits(whole, sum)) << "max relative difference " << max_relative_difference(whole, sum);
    } else {
      // spp partial sums of a few terms each, each rounded: a few float ulps (2^-24 = 6e-8) at most.
      EXPECT_LE(max_relative_difference(whole, sum), 1e-6);
      EXPECT_EQ(test::share_of_pixels_differing(whole, sum, 0.0f), 0.0);  // the same PNG
    }
  }
}

TEST_P(ProgressivePass, APassIsOneSampleOfTheGrid) {
  Scene s = test::load_render_ready(std::string(RAYTREE_SCENES) + "/whitted.json");
  RenderOptions o;
  o.width = 40, o.height = 30, o.spp = 4, o.sampling = int(SAMPLING_JITTERED);
  RenderStats st;
  o.sample_index = 2;
  Image pass = GetParam() == "embree" ? render_embree(s, o, &st) : render_opencl(s, o, &st);
  EXPECT_EQ(st.primary_rays, 40u * 30u);
  EXPECT_EQ(st.samples_per_pixel_max, 1);
  EXPECT_EQ(st.samples_per_pixel_mean, 1.0);
  // The ray tree's limits (finish_render_stats) are the whole render's.
  RenderOptions whole_o = o;
  whole_o.sample_index = -1;
  RenderStats whole;
  if (GetParam() == "embree")
    render_embree(s, whole_o, &whole);
  else
    render_opencl(s, whole_o, &whole);
  EXPECT_EQ(whole.primary_rays, 4u * 40u * 30u);
  EXPECT_EQ(st.max_depth, whole.max_depth);
  EXPECT_EQ(st.min_weight, whole.min_weight);
  EXPECT_GT(st.max_depth, 0);
  // Another sample of the same grid lands elsewhere in the pixel: a different image, of the same brightness.
  o.sample_index = 1;
  Image other = render_with(GetParam(), s, o);
  EXPECT_GT(test::share_of_pixels_differing(pass, other, 0.0f), 0.01);
}

TEST_P(ProgressivePass, TheGBufferComesWithItsOwnSample) {
  Scene s = test::load_render_ready(std::string(RAYTREE_SCENES) + "/whitted.json");
  for (int spp : {1, 4, 9}) {
    SCOPED_TRACE(std::to_string(spp) + " spp");
    RenderOptions o;
    o.width = 40, o.height = 30, o.spp = spp, o.sampling = int(SAMPLING_JITTERED);
    GBuffer whole, pass;
    o.gbuffer = &whole;
    render_with(GetParam(), s, o);
    Camera cam = render_camera(s, o, 40, 30);
    o.gbuffer = &pass;
    o.sample_index = int(camera_gbuffer_sample(cam));
    render_with(GetParam(), s, o);
    ASSERT_EQ(whole.samples.size(), pass.samples.size());
    EXPECT_EQ(std::memcmp(whole.samples.data(), pass.samples.data(), whole.samples.size() * sizeof(GBufferSample)), 0);
  }
}

TEST_P(ProgressivePass, BadPassesAreRefused) {
  Scene s = test::load_render_ready(std::string(RAYTREE_SCENES) + "/whitted.json");
  RenderOptions o;
  o.width = 8, o.height = 8, o.spp = 4;
  o.sample_index = 4;
  test::expect_input_error([&] { render_with(GetParam(), s, o); }, {"sample 4", "4 samples"});
  GBuffer g;
  o.gbuffer = &g;
  o.sample_index = 0;  // the G-buffer's sample is 3 for a 2 x 2 grid
  test::expect_input_error([&] { render_with(GetParam(), s, o); }, {"G-buffer", "sample 3"});
  o.gbuffer = nullptr;
  o.adaptive.on = true;
  o.spp = 0;
  test::expect_input_error([&] { render_with(GetParam(), s, o); }, {"adaptive"});
}

TEST_P(ProgressivePass, AGatheringFilterBecomesTheBoxInAPass) {
  Scene s = test::load_render_ready(std::string(RAYTREE_SCENES) + "/whitted.json");
  RenderOptions o;
  o.width = 24, o.height = 18, o.spp = 4, o.filter = int(FILTER_TENT);
  Image tent_sum = sum_of_passes(GetParam(), s, o);
  o.filter = int(FILTER_BOX);
  Image box = render_with(GetParam(), s, o);
  EXPECT_LE(max_relative_difference(box, tent_sum), 1e-6);
}

// One session, frame after frame: each frame is the image of a fresh render of the same camera.
TEST_P(ProgressivePass, ARendererSessionGivesTheFreshRendersImages) {
  Scene s = test::load_render_ready(std::string(RAYTREE_SCENES) + "/whitted.json");
  RenderOptions o;
  o.width = 40, o.height = 30;
  std::unique_ptr<OpenClRenderer> cl;
  std::unique_ptr<EmbreeRenderer> rtc;
  if (GetParam() == "embree")
    rtc = std::make_unique<EmbreeRenderer>(s);
  else
    cl = std::make_unique<OpenClRenderer>(s, o.device);
  auto frame = [&](const RenderOptions& ro) { return rtc ? rtc->render(ro) : cl->render(ro); };
  EXPECT_TRUE(same_bits(frame(o), render_with(GetParam(), s, o)));
  Scene moved = s;
  moved.camera.position += glm::vec3(0.7f, 0.2f, -0.5f);
  s.camera = moved.camera;  // what raytree view does between frames
  Image after = frame(o);
  EXPECT_TRUE(same_bits(after, render_with(GetParam(), moved, o)));
  // Other options per frame: the depth limit (0 needs another kernel variant), the samples, the G-buffer.
  RenderOptions d = o;
  d.max_depth = 0;
  EXPECT_TRUE(same_bits(frame(d), render_with(GetParam(), moved, d)));
  d.max_depth = 2, d.spp = 4, d.light_samples = 4;
  GBuffer g1, g2;
  d.gbuffer = &g1;
  Image a = frame(d);
  d.gbuffer = &g2;
  EXPECT_TRUE(same_bits(a, render_with(GetParam(), moved, d)));
  EXPECT_EQ(std::memcmp(g1.samples.data(), g2.samples.data(), g1.samples.size() * sizeof(GBufferSample)), 0);
  EXPECT_TRUE(same_bits(frame(o), after));
  // A gathering filter needs the reconstruct program, which the session's kernels (built for the box) lack.
  RenderOptions t = o;
  t.spp = 4, t.filter = int(FILTER_TENT);
  RenderStats ts;
  Image tent = rtc ? rtc->render(t, &ts) : cl->render(t, &ts);
  EXPECT_TRUE(same_bits(tent, render_with(GetParam(), moved, t)));
  if (cl) {
    bool reconstruct = false;
    for (const auto& [program, ms] : ts.program_build_ms) reconstruct |= program == "reconstruct";
    EXPECT_TRUE(reconstruct);
  }
  EXPECT_TRUE(same_bits(frame(o), after));
}

TEST_P(ProgressivePass, ACancelledRenderLeavesTheSessionUsable) {
  Scene s = test::load_render_ready(std::string(RAYTREE_SCENES) + "/whitted.json");
  RenderOptions o;
  o.width = 40, o.height = 30, o.max_batch_pixels = 64;  // many batches: the flag is seen at the first
  std::atomic<bool> cancel{true};
  o.cancel = &cancel;
  std::unique_ptr<OpenClRenderer> cl;
  std::unique_ptr<EmbreeRenderer> rtc;
  if (GetParam() == "embree")
    rtc = std::make_unique<EmbreeRenderer>(s);
  else
    cl = std::make_unique<OpenClRenderer>(s, o.device);
  auto frame = [&](const RenderOptions& ro) { return rtc ? rtc->render(ro) : cl->render(ro); };
  EXPECT_THROW(frame(o), RenderCancelled);
  cancel = false;
  RenderStats st;
  Image img = rtc ? rtc->render(o, &st) : cl->render(o, &st);
  o.cancel = nullptr;
  EXPECT_TRUE(same_bits(img, render_with(GetParam(), s, o)));
  EXPECT_EQ(st.primary_rays, 40u * 30u);
}

INSTANTIATE_TEST_SUITE_P(Backends, ProgressivePass, ::testing::Values("opencl", "embree"));

}  // namespace
}  // namespace raytree
