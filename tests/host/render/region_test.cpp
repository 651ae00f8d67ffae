// region_test.cpp: region renders (render/region.h). Every pixel of a region, and of each tile of a plan, is the same
// bit for bit as in the render of the whole image on the same backend and device: on every shipped scene, with wide
// filters (the margin), adaptive supersampling with neighbours, area lights (random numbers), AOVs, and with chunks
// small enough to split every wave of the tree. Also: the tie rule that makes a closest hit independent of its packet
// (packets and single rays give the same image), and the tile plan (an exact cover, balanced by estimated cost).
#include <gtest/gtest.h>

#include <cstring>

#include "embree/render_embree.h"
#include "opencl/render_opencl.h"
#include "render/gbuffer.h"
#include "render/region.h"
#include "test_util.h"

namespace raytree {
namespace {

// Renders many regions of one scene with one renderer of the backend (its programs and scene kept).
class Regions {
 public:
  Regions(const std::string& backend, const Scene& s, const RenderOptions& o) : o_(o) {
    if (backend == "embree")
      embree_ = std::make_unique<EmbreeRenderer>(s);
    else
      opencl_ = std::make_unique<OpenClRenderer>(s, o_.device);
  }
  Image render(const PixelRect& r) {
    RenderOptions o = o_;
    o.region = r;
    return embree_ ? embree_->render(o) : opencl_->render(o);
  }
  RenderOptions& options() { return o_; }

 private:
  RenderOptions o_;
  std::unique_ptr<EmbreeRenderer> embree_;
  std::unique_ptr<OpenClRenderer> opencl_;
};

// The number of pixels of `part` (region r of the whole image) whose bits differ from the whole image's.
size_t differing_pixels(const Image& whole, const PixelRect& r, const Image& part) {
  EXPECT_EQ(part.width, r.width());
  EXPECT_EQ(part.height, r.height());
  size_t bad = 0;
  for (int y = r.y0; y < r.y1; ++y)
    for (int x = r.x0; x < r.x1; ++x)
      bad += std::memcmp(whole.at(x, y), part.at(x - r.x0, y - r.y0), 3 * sizeof(float)) != 0;
  return bad;
}

// Every shipped scene renderable without ../shared: JSON, NFF, OBJ and glTF.
std::vector<std::string> shipped_scenes() {
  std::vector<std::string> files = test::scene_files();
  for (const auto& e : std::filesystem::recursive_directory_iterator(RAYTREE_SCENES)) {
    std::string ext = e.path().extension().string();
    if (ext == ".obj" || ext == ".gltf" || ext == ".glb") files.push_back(e.path().string());
  }
  std::sort(files.begin(), files.end());
  return files;
}

// The render size of a scene scaled to fit w x h (as --max-size does).
void fit(const Scene& s, RenderOptions& o, int w, int h) {
  double scale = std::min({1.0, double(w) / s.camera.width, double(h) / s.camera.height});
  o.width = std::max(1, int(std::lround(s.camera.width * scale)));
  o.height = std::max(1, int(std::lround(s.camera.height * scale)));
}

// Renders the whole image, the tiles of a plan of n and a few odd regions (at the borders, one pixel, one row), and
// expects each to match the whole image bit for bit. Returns the whole image.
Image expect_regions_match(Regions& r, const Scene& s, int n, const std::string& what) {
  PixelRect all = whole_image(s, r.options());
  Image whole = r.render(all);
  std::vector<PixelRect> regions = tile_plan(s, r.options(), n);
  int w = all.x1, h = all.y1;
  regions.push_back({w - 5, 0, w, h});                      // the right border
  regions.push_back({w / 3, h / 2, w / 3 + 1, h / 2 + 1});  // one pixel
  regions.push_back({0, h - 1, w, h});                      // the last row
  regions.push_back({w / 4, h / 4, 3 * w / 4, 3 * h / 4});  // the middle
  for (const PixelRect& p : regions)
    EXPECT_EQ(differing_pixels(whole, p, r.render(p)), 0u) << what << ", region " << format_rect(p);
  return whole;
}

class RegionOnScene : public ::testing::TestWithParam<const char*> {};

// Tiles and regions of every shipped scene, at its own settings, against the whole image.
TEST_P(RegionOnScene, EveryPixelAsInTheWholeRender) {
  for (const std::string& file : shipped_scenes()) {
    Scene s = test::load_render_ready(file);
    RenderOptions o;
    fit(s, o, 64, 48);
    Regions r(GetParam(), s, o);
    expect_regions_match(r, s, 4, file);
  }
}

// A wide filter over jittered samples: the margin holds the samples the region's border pixels gather.
TEST_P(RegionOnScene, WideFilterReadsItsMargin) {
  for (const char* name : {"whitted.json", "soft_shadows.json"}) {
    Scene s = test::load_render_ready(std::string(RAYTREE_SCENES) + "/" + name);
    RenderOptions o;
    fit(s, o, 48, 36);
    o.spp = 4, o.sampling = int(SAMPLING_JITTERED), o.filter = int(FILTER_GAUSSIAN), o.filter_radius = 2.5f;
    EXPECT_EQ(render_margin(s, o), 3);
    Regions r(GetParam(), s, o);
    expect_regions_match(r, s, 5, name);
  }
}

// Adaptive supersampling with neighbours (margin 1) and with a cap too large to bind, on a scene whose area light
// draws random numbers (keyed on the point, not its place in the pass).
TEST_P(RegionOnScene, AdaptiveSamplingWithNeighbours) {
  Scene s = test::load_render_ready(std::string(RAYTREE_SCENES) + "/soft_shadows.json");
  for (int cap : {0, 25}) {
    RenderOptions o;
    fit(s, o, 48, 36);
    o.adaptive.on = true, o.adaptive.threshold = 0.05f, o.adaptive.depth = 2, o.adaptive.neighbours = true;
    o.adaptive.max_samples = cap;
    EXPECT_EQ(render_margin(s, o), 1);
    Regions r(GetParam(), s, o);
    expect_regions_match(r, s, 3, "adaptive, cap " + std::to_string(cap));
  }
}

// AOVs: the region's G-buffer is the whole G-buffer's pixels, bit for bit.
TEST_P(RegionOnScene, GBufferOfARegion) {
  Scene s = test::load_render_ready(std::string(RAYTREE_SCENES) + "/whitted.json");
  RenderOptions o;
  fit(s, o, 48, 36);
  o.spp = 4;
  GBuffer g;
  o.gbuffer = &g;
  Regions r(GetParam(), s, o);
  GBuffer* out = r.options().gbuffer;
  r.render(whole_image(s, o));
  GBuffer whole = *out;
  PixelRect p{5, 7, 30, 20};
  r.render(p);
  ASSERT_EQ(out->width, p.width());
  size_t bad = 0;
  for (int y = p.y0; y < p.y1; ++y)
    for (int x = p.x0; x < p.x1; ++x)
      bad += std::memcmp(&whole.at(x, y), &out->at(x - p.x0, y - p.y0), sizeof(GBufferSample)) != 0;
  EXPECT_EQ(bad, 0u);
}

INSTANTIATE_TEST_SUITE_P(Region, RegionOnScene, ::testing::Values("opencl", "embree"),
                         [](const ::testing::TestParamInfo<const char*>& i) { return std::string(i.param); });

// Chunks of a few pixels: the waves of glass and mirrors are split into many chunks, which end between frame slots,
// so a region gets the whole render's sums in the whole render's order. (The chunk is sized for the whole image in
// both, as it is on one device.)
TEST(Region, ChunksEndBetweenPixels) {
  Scene s = test::load_render_ready(std::string(RAYTREE_SCENES) + "/whitted.json");
  for (int spp : {1, 4}) {
    RenderOptions o;
    fit(s, o, 48, 36);
    o.spp = spp;
    o.max_batch_pixels = 7;
    Regions r("opencl", s, o);
    Image small_chunks = expect_regions_match(r, s, 3, "7-pixel chunks, spp " + std::to_string(spp));
    RenderOptions big = o;
    big.max_batch_pixels = 0;
    Image whole = render_opencl(s, big);
    EXPECT_EQ(differing_pixels(whole, whole_image(s, o), small_chunks), 0u) << "chunk size changed pixels";
  }
}

// A closest hit is the smallest (distance, primitive) pair (kernels/bvh.h: hit_is_closer), so packets and single
// rays shade the same primitive even on exact ties: the same image, bit for bit.
TEST(Region, PacketsAndSingleRaysGiveTheSameImage) {
  for (const char* name : {"cornell.json", "teapot.json", "whitted.json", "gltf/Box/Box.glb"}) {
    Scene s = test::load_render_ready(std::string(RAYTREE_SCENES) + "/" + name);
    RenderOptions o;
    fit(s, o, 96, 72);
    o.choices.traversal = Traversal::packets;
    Image packets = render_opencl(s, o);
    o.choices.traversal = Traversal::single;
    Image single = render_opencl(s, o);
    EXPECT_EQ(differing_pixels(packets, whole_image(s, o), single), 0u) << name;
  }
}

TEST(Region, BadRegionsAreRefused) {
  Scene s = test::load_render_ready(std::string(RAYTREE_SCENES) + "/whitted.json");
  RenderOptions o;
  o.width = 40, o.height = 30;
  o.region = {30, 0, 41, 10};
  test::expect_input_error([&] { render_region(s, o); }, {"region 30,0,41,10", "40x30"});
  o.region = {0, 0, 10, 10};
  o.adaptive.on = true, o.adaptive.depth = 2, o.adaptive.max_samples = 16;
  test::expect_input_error([&] { render_region(s, o); }, {"--spp 25", "--aa-depth 2"});
  test::expect_input_error([] { parse_region("1,2,3"); }, {"--region '1,2,3'"});
  test::expect_input_error([] { parse_region("5,0,5,4"); }, {"X0 < X1"});
  test::expect_input_error([] { parse_tile("4/4"); }, {"--tile '4/4'"});
}

// Tiles cover the image exactly once, for any count (up to one pixel each), the same plan every time.
TEST(TilePlan, CoversTheImageOnce) {
  Scene s = test::load_render_ready(std::string(RAYTREE_SCENES) + "/showcase.json");
  for (auto [w, h] : {std::pair{64, 48}, std::pair{7, 3}, std::pair{1, 40}})
    for (int n : {1, 2, 3, 4, 7, 16, 21}) {
      if (n > w * h) continue;
      RenderOptions o;
      o.width = w, o.height = h;
      std::vector<PixelRect> plan = tile_plan(s, o, n);
      ASSERT_EQ(plan.size(), size_t(n));
      std::vector<int> covered(size_t(w * h), 0);
      for (const PixelRect& t : plan) {
        EXPECT_FALSE(t.empty()) << n << " tiles of " << w << "x" << h;
        for (int y = t.y0; y < t.y1; ++y)
          for (int x = t.x0; x < t.x1; ++x) covered[size_t(y * w + x)]++;
      }
      EXPECT_EQ(std::count(covered.begin(), covered.end(), 1), w * h) << n << " tiles of " << w << "x" << h;
      std::vector<PixelRect> again = tile_plan(s, o, n);
      for (size_t i = 0; i < plan.size(); ++i) EXPECT_TRUE(plan[i] == again[i]);
    }
  RenderOptions o;
  o.width = 4, o.height = 2;
  test::expect_input_error([&] { tile_plan(s, o, 9); }, {"9 tiles", "4x2"});
}

// On a scene whose geometry fills the left half of the image, two tiles are cut where the estimated cost halves:
// the left tile is narrower, and the rays each tile traces (what a render costs) are nearer equal than for halves.
TEST(TilePlan, BalancesTheCost) {
  Scene s;
  s.camera.position = {0, 0, 10}, s.camera.look_at = {0, 0, 0}, s.camera.width = 64, s.camera.height = 32;
  s.camera.fov_deg = 30;
  s.lights.push_back(test::point_light({-5, 5, 10}, {1, 1, 1}, 1, 0, 0));
  Material glass = test::matte({1, 1, 1}, 0.1f, 0.5f);
  glass.kr = make_float4(0.3f, 0.3f, 0.3f, 0), glass.kt = make_float4(0.6f, 0.6f, 0.6f, 0), glass.ior = 1.5f;
  uint m = test::add_material(s, glass, "glass");
  for (int i = 0; i < 3; ++i) test::add_sphere(s, {-3.2f + 0.9f * i, 0.0f, 0.0f}, 0.45f, m);
  RenderOptions o;
  std::vector<PixelRect> plan = tile_plan(s, o, 2);
  ASSERT_EQ(plan.size(), 2u);
  EXPECT_EQ(plan[0].y1, 32);  // one band: two tiles side by side
  EXPECT_LT(plan[0].width(), 32);
  auto rays = [&](const PixelRect& r) {
    RenderStats st;
    RenderOptions ro = o;
    ro.region = r;
    render_embree(s, ro, &st);
    return double(st.total_rays());
  };
  double a = rays(plan[0]), b = rays(plan[1]);
  double ha = rays({0, 0, 32, 32}), hb = rays({32, 0, 64, 32});
  std::cout << "rays of the tiles: " << a << ", " << b << "; of the halves: " << ha << ", " << hb << "\n";
  EXPECT_LT(std::max(a, b) / std::min(a, b), std::max(ha, hb) / std::min(ha, hb));
}

}  // namespace
}  // namespace raytree
