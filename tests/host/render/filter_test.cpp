// filter_test.cpp: the reconstruction filters (kernels/filter.h): normalisation (a constant image stays constant),
// the filtered coverage of a straight edge against the integral of the filter over the half-plane, determinism and
// OpenCL / Embree parity.
#include <gtest/gtest.h>

#include <iomanip>

#include "edge_scene.h"
#include "embree/render_embree.h"
#include "kernels/filter.h"
#include "opencl/render_opencl.h"
#include "test_util.h"

namespace raytree {
namespace {

Image render_with(const std::string& backend, const Scene& s, const RenderOptions& o, RenderStats* st = nullptr) {
  return backend == "embree" ? render_embree(s, o, st) : render_opencl(s, o, st);
}

struct FilterCase {
  const char* backend;
  uint type;
  float radius;
};

std::string case_name(const ::testing::TestParamInfo<FilterCase>& i) {
  const char* names[] = {"box", "tent", "gaussian"};
  return std::string(i.param.backend) + "_" + names[i.param.type] + "_r" + std::to_string(int(i.param.radius * 10));
}

// The integral of the 1-D filter (kernels/filter.h's filter_1d) over (t, radius], in closed form.
double filter_tail(const Filter& f, double t) {
  double r = f.radius;
  t = std::clamp(t, -r, r);
  if (f.type == FILTER_BOX) return r - t;
  if (f.type == FILTER_TENT) return t >= 0 ? (r - t) * (r - t) / 2 : r * r - (r + t) * (r + t) / 2;
  double a = f.alpha, e = std::exp(-a * r * r), k = 0.5 * std::sqrt(M_PI / a);
  auto cdf = [&](double u) { return k * (std::erf(std::sqrt(a) * u) + std::erf(std::sqrt(a) * r)) - e * (u + r); };
  return cdf(r) - cdf(t);
}

// The filtered coverage of pixel (px, py): the filter f(u) f(v) integrated over the white half-plane x > edge_x(y)
// around the pixel centre, over its integral; in v by the midpoint rule, in u in closed form.
double filtered_coverage(const test::EdgeScene& e, const Filter& f, int px, int py) {
  const int steps = 2000;
  double cx = px + 0.5, cy = py + 0.5, sum = 0.0, total = 0.0;
  for (int k = 0; k < steps; ++k) {
    double v = -f.radius + (k + 0.5) * 2.0 * f.radius / steps;
    double fv = filter_1d(f, float(v));
    sum += fv * filter_tail(f, e.edge_x(cy + v) - cx);
    total += fv * filter_tail(f, -f.radius);
  }
  return sum / total;
}

class FilteredEdge : public ::testing::TestWithParam<FilterCase> {};

// 16 regular samples per pixel; every pixel whose filter support lies inside the image gets the filtered analytic
// coverage within 0.02.
TEST_P(FilteredEdge, MatchesTheFilterIntegratedOverTheHalfPlane) {
  test::EdgeScene e;
  RenderOptions o;
  o.spp = 16;
  o.filter = int(GetParam().type);
  o.filter_radius = GetParam().radius;
  Filter f = render_filter(e.scene, o);
  Image img = render_with(GetParam().backend, e.scene, o);
  int margin = int(std::ceil(f.radius)), edge_pixels = 0;
  double worst = 0.0;
  for (int y = margin; y < e.h - margin; ++y)
    for (int x = margin; x < e.w - margin; ++x) {
      double expected = filtered_coverage(e, f, x, y);
      worst = std::max(worst, std::fabs(img.at(x, y)[0] - expected));
      edge_pixels += expected > 0.001 && expected < 0.999;
    }
  std::cout << case_name({GetParam(), 0}) << ": worst error " << std::setprecision(3) << worst << " over "
            << edge_pixels << " pixels the filter sees the edge from\n";
  EXPECT_GE(edge_pixels, 2 * (e.h - 2 * margin));  // the filter reaches beyond the pixels the edge crosses
  EXPECT_LE(worst, 0.02);
}

// A constant image stays constant under every filter, at the borders too (the weights are normalised where the
// support leaves the image): within float rounding of the weighted sum.
TEST_P(FilteredEdge, KeepsAConstantImageConstant) {
  test::EdgeScene e(-500.0);  // the white side covers the whole image
  RenderOptions o;
  o.spp = 9;
  o.sampling = SAMPLING_JITTERED;
  o.filter = int(GetParam().type);
  o.filter_radius = GetParam().radius;
  Image img = render_with(GetParam().backend, e.scene, o);
  float worst = 0.0f;
  for (float v : img.rgb) worst = std::max(worst, std::fabs(v - 1.0f));
  EXPECT_LE(worst, 4e-6f);
}

INSTANTIATE_TEST_SUITE_P(
    Filters, FilteredEdge,
    ::testing::Values(FilterCase{"opencl", FILTER_TENT, 1.0f}, FilterCase{"embree", FILTER_TENT, 1.0f},
                      FilterCase{"opencl", FILTER_GAUSSIAN, 1.5f}, FilterCase{"embree", FILTER_GAUSSIAN, 1.5f},
                      FilterCase{"opencl", FILTER_TENT, 2.0f}, FilterCase{"opencl", FILTER_BOX, 1.0f},
                      FilterCase{"embree", FILTER_BOX, 1.0f}),
    case_name);

// Filtered renders of the Whitted scene are bit-identical run after run on OpenCL and agree with the Embree path
// (at most 0.1% of pixels more than 2/255 apart, as the other parity tests).
TEST(FilterParity, WhittedSceneAgreesAcrossBackendsAndRuns) {
  Scene s = test::load_render_ready(std::string(RAYTREE_SCENES) + "/whitted.json");
  for (uint type : {FILTER_TENT, FILTER_GAUSSIAN}) {
    RenderOptions o;
    o.width = 64;
    o.height = 48;
    o.spp = 4;
    o.sampling = SAMPLING_JITTERED;
    o.filter = int(type);
    Image a = render_opencl(s, o), b = render_opencl(s, o), c = render_embree(s, o);
    EXPECT_EQ(a.rgb, b.rgb) << type;
    double share = test::share_of_pixels_differing(a, c);
    std::cout << "filter " << type << " parity whitted.json 64x48: " << 100.0 * share
              << "% of pixels differ by more than 2/255\n";
    EXPECT_LE(share, 0.001) << type;
  }
}

// The filter reaches the scene file and the defaults apply; adaptive supersampling refuses a wide filter.
TEST(FilterOptions, SceneSettingsDefaultsAndRefusals) {
  Scene s;
  RenderOptions o;
  EXPECT_EQ(render_filter(s, o).type, FILTER_BOX);
  EXPECT_EQ(render_filter(s, o).radius, 0.5f);
  s.sampling.filter = FILTER_GAUSSIAN;
  EXPECT_EQ(render_filter(s, o).radius, 1.5f);
  EXPECT_FLOAT_EQ(render_filter(s, o).alpha, 2.0f);  // sigma 0.5
  s.sampling.filter_radius = 2.5f;
  EXPECT_EQ(render_filter(s, o).radius, 2.5f);
  o.filter = int(FILTER_TENT);  // the command line's filter takes its own default radius, not the scene's
  EXPECT_EQ(render_filter(s, o).radius, 1.0f);
  o.adaptive.on = true;
  test::expect_input_error([&] { render_filter(s, o); }, {"adaptive", "box"});
}

}  // namespace
}  // namespace raytree
