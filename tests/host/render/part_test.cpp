// part_test.cpp: parts and `raytree merge` (render/part.h) as a user runs them, each render its own process: tiles
// merged are the whole render bit for bit (AOV channels too, into EXR and into PNG with AOV files beside it); a part
// carries its data window and the render's settings; merge refuses, with exit 2 and nothing written, a missing tile
// (naming it), parts of other settings or scenes, a pixel two parts hold with different values, and files that are
// not parts; --skip-existing keeps a part that is already this render's and only that.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>

#include "render/part.h"
#include "test_util.h"

namespace raytree {
namespace {

namespace fs = std::filesystem;

std::string scene(const std::string& f) { return std::string(RAYTREE_SCENES) + "/" + f; }

class Parts : public ::testing::Test {
 protected:
  test::TempDir dir_{"parts"};
  std::string path(const std::string& name) const { return dir_.path(name); }
  // Renders `args` (after the scene and -o OUT), expecting success.
  void render(const std::string& sc, const std::string& out, const std::string& args) {
    test::CliResult r = test::run_raytree("render " + scene(sc) + " -o " + path(out) + " --quiet " + args);
    ASSERT_EQ(r.code, 0) << r.out;
  }
  test::CliResult merge(const std::string& parts, const std::string& out) {
    std::string list;
    std::istringstream in(parts);
    for (std::string p; in >> p;) list += path(p) + " ";
    return test::run_raytree("merge " + list + "-o " + path(out));
  }
};

// The channels of two files: the same names and the same bits.
void expect_same_pixels(const std::string& a, const std::string& b) {
  ImageFile fa = read_image_file(a), fb = read_image_file(b);
  EXPECT_EQ(fa.channels.names, fb.channels.names) << a << " / " << b;
  ASSERT_EQ(fa.channels.data.size(), fb.channels.data.size()) << a << " / " << b;
  EXPECT_EQ(std::memcmp(fa.channels.data.data(), fb.channels.data.data(), fa.channels.data.size() * sizeof(float)), 0)
      << a << " and " << b << " differ";
  EXPECT_FALSE(fb.frame.is_region());
}

const char* kSize = "--width 61 --height 37";  // not a multiple of anything

TEST_F(Parts, TilesMergeIntoTheWholeRender) {
  std::string opts = std::string(kSize) + " --spp 4 --aa jittered --filter gaussian --aov depth,normal,object";
  render("whitted.json", "whole.exr", opts);
  render("whitted.json", "whole.png", opts);
  std::string parts;
  for (int i = 0; i < 5; ++i) {
    std::string p = "tile" + std::to_string(i) + ".exr";
    render("whitted.json", p, opts + " --tile " + std::to_string(i) + "/5");
    parts += p + " ";
  }
  // A part: its data window inside the whole image, and the render's settings.
  ImageFile t = read_image_file(path("tile3.exr"));
  EXPECT_TRUE(t.frame.is_region());
  EXPECT_EQ(t.frame.full_width, 61);
  EXPECT_EQ(t.frame.full_height, 37);
  ASSERT_NE(t.attribute("raytree:tile"), nullptr);
  EXPECT_EQ(*t.attribute("raytree:tile"), "3/5");
  ASSERT_NE(t.attribute("raytree:settings"), nullptr);
  EXPECT_NE(t.attribute("raytree:settings")->find("spp=4 aa=jittered filter=gaussian"), std::string::npos)
      << *t.attribute("raytree:settings");
  EXPECT_EQ(*t.attribute("raytree:region"), std::to_string(t.frame.x0) + "," + std::to_string(t.frame.y0) + "," +
                                                std::to_string(t.frame.x0 + t.frame.width) + "," +
                                                std::to_string(t.frame.y0 + t.frame.height));
  EXPECT_EQ(t.attribute("raytree:scene_hash")->size(), 16u);

  test::CliResult r = merge(parts, "merged.exr");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("merged 5 parts"), std::string::npos) << r.out;
  expect_same_pixels(path("whole.exr"), path("merged.exr"));
  r = merge(parts + "tile2.exr", "merged.png");  // a part given twice holds the same values: accepted
  ASSERT_EQ(r.code, 0) << r.out;
  expect_same_pixels(path("whole.png"), path("merged.png"));
  for (const char* aov : {"depth", "normal", "object"})
    expect_same_pixels(path(std::string("whole.") + aov + ".exr"), path(std::string("merged.") + aov + ".exr"));
}

TEST_F(Parts, RegionsFromTheEmbreePathMergeToo) {
  render("cornell.json", "whole.exr", std::string(kSize) + " --backend embree");
  render("cornell.json", "a.exr", std::string(kSize) + " --backend embree --region 0,0,61,20");
  render("cornell.json", "b.exr", std::string(kSize) + " --backend embree --region 0,20,30,37");
  render("cornell.json", "c.exr", std::string(kSize) + " --backend embree --region 25,15,61,37");  // overlaps a, b
  test::CliResult r = merge("a.exr b.exr c.exr", "m.exr");
  ASSERT_EQ(r.code, 0) << r.out;
  expect_same_pixels(path("whole.exr"), path("m.exr"));
}

TEST_F(Parts, MergeRefusesWhatWouldNotBeTheRender) {
  for (int i : {0, 1, 3})
    render("whitted.json", "t" + std::to_string(i) + ".exr",
           std::string(kSize) + " --tile " + std::to_string(i) + "/4");
  // A missing tile: named, exit 2, nothing written.
  test::CliResult r = merge("t0.exr t1.exr t3.exr", "out.exr");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("missing tile 2 of 4"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("--tile I/4"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(path("out.exr")));
  // A part of other settings, and of another scene.
  render("whitted.json", "spp4.exr", std::string(kSize) + " --spp 4 --tile 2/4");
  r = merge("t0.exr t1.exr spp4.exr t3.exr", "out.exr");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("raytree:settings"), std::string::npos) << r.out;
  render("cornell.json", "other.exr", std::string(kSize) + " --tile 2/4");
  r = merge("t0.exr t1.exr other.exr t3.exr", "out.exr");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("raytree:scene_hash"), std::string::npos) << r.out;
  // A pixel held twice with different values: a forged copy of tile 1 with one pixel changed.
  ImageFile f = read_image_file(path("t1.exr"));
  f.channels.data[0] += 0.25f;
  Channels rest;
  Image frame = f.frame;
  frame.rgb.resize(size_t(frame.width) * size_t(frame.height) * 3);
  for (size_t i = 0; i < frame.rgb.size(); ++i) frame.rgb[i] = f.channels.data[i];
  write_exr_channels(path("forged.exr"), frame, true, rest, f.attributes);
  render("whitted.json", "t2.exr", std::string(kSize) + " --tile 2/4");
  r = merge("t0.exr t1.exr t2.exr t3.exr forged.exr", "out.exr");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("both hold pixel (" + std::to_string(f.frame.x0) + ", " + std::to_string(f.frame.y0) + ")"),
            std::string::npos)
      << r.out;
  // Not a part: a whole render carries no settings; a PNG cannot.
  render("whitted.json", "plain.exr", kSize);
  r = merge("plain.exr", "out.exr");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("not a part of a raytree render"), std::string::npos) << r.out;
  render("whitted.json", "crop.png", std::string(kSize) + " --region 0,0,10,10");
  r = merge("crop.png", "out.exr");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_FALSE(fs::exists(path("out.exr")));
  ImageFile crop = read_image_file(path("crop.png"));
  EXPECT_EQ(crop.frame.width, 10);
  // The four tiles do merge.
  r = merge("t0.exr t1.exr t2.exr t3.exr", "out.exr");
  EXPECT_EQ(r.code, 0) << r.out;
}

TEST_F(Parts, SkipExistingKeepsOnlyThisRendersPart) {
  std::string args = std::string(kSize) + " --tile 1/3 --skip-existing";
  render("whitted.json", "p.exr", args);
  auto time = fs::last_write_time(path("p.exr"));
  test::CliResult r = test::run_raytree("render " + scene("whitted.json") + " -o " + path("p.exr") + " " + args);
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("kept " + path("p.exr")), std::string::npos) << r.out;
  EXPECT_EQ(fs::last_write_time(path("p.exr")), time);
  // Another tile, other settings, or a file that is not a part: rendered again.
  for (std::string other : {std::string(kSize) + " --tile 2/3", std::string(kSize) + " --tile 1/3 --depth 2"}) {
    r = test::run_raytree("render " + scene("whitted.json") + " -o " + path("p.exr") + " " + other +
                          " --skip-existing");
    EXPECT_EQ(r.code, 0) << r.out;
    EXPECT_EQ(r.out.find("kept"), std::string::npos) << other << ": " << r.out;
  }
  test::TempDir junk("junk");
  std::string bad = junk.write("p.exr", "not an image");
  r = test::run_raytree("render " + scene("whitted.json") + " -o " + bad + " " + args);
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(r.out.find("kept"), std::string::npos) << r.out;
  EXPECT_TRUE(read_image_file(bad).frame.is_region());
}

TEST_F(Parts, BadRegionsAndTilesExitTwo) {
  for (std::string args : {"--region 0,0,62,10", "--region 5,5,5,9", "--tile 3/3", "--tile 1/0",
                           "--tile 0/3 --region 0,0,1,1", "--tile 5000/5000"}) {
    test::CliResult r =
        test::run_raytree("render " + scene("whitted.json") + " -o " + path("x.exr") + " " + kSize + " " + args);
    EXPECT_EQ(r.code, 2) << args << ": " << r.out;
    EXPECT_FALSE(fs::exists(path("x.exr"))) << args;
  }
}

}  // namespace
}  // namespace raytree
