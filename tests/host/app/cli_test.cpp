// cli_test.cpp: the raytree program as a user runs it: exit codes, messages, and outputs written whole or
// not at all.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "test_util.h"

#include <nlohmann/json.hpp>

#include "render/image_io.h"

namespace {

namespace fs = std::filesystem;

using Result = raytree::test::CliResult;

Result run(const std::string& args) { return raytree::test::run_raytree(args); }

class Cli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("raytree-cli-test-" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override {
    fs::permissions(dir_, fs::perms::owner_all);
    fs::remove_all(dir_);
  }
  fs::path dir_;
};

std::string scenes(const std::string& f) { return std::string(RAYTREE_SCENES) + "/" + f; }

TEST_F(Cli, DevicesListsPocl) {
  Result r = run("devices");
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("Portable Computing Language"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("compute units"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("fp64"), std::string::npos) << r.out;
}

TEST_F(Cli, RendersPngAndExrWithStats) {
  fs::path png = dir_ / "w.png", exr = dir_ / "w.exr";
  Result r =
      run("render " + scenes("whitted.json") + " -o " + png.string() + " --width 64 --height 48 --stats --quiet");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(fs::exists(png));
  EXPECT_NE(r.out.find("camera rays: 3072\n"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("refraction rays: "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("rays at depth 1: "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("stage intersect_shadow"), std::string::npos) << r.out;
  r = run("render " + scenes("whitted.json") + " -o " + exr.string() +
          " --width 64 --height 48 --backend embree --quiet");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(fs::exists(exr));
  EXPECT_EQ(r.out, "");  // --quiet
}

TEST_F(Cli, SamplingOptionsAndTheirStats) {
  fs::path png = dir_ / "s.png";
  Result r = run("render " + scenes("soft_shadows.json") + " -o " + png.string() +
                 " --width 32 --height 24 --spp 9 --aa regular --light-samples 5 --stats --quiet");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("camera rays: 6912\n"), std::string::npos) << r.out;  // 32 x 24 x 9
  EXPECT_NE(r.out.find("samples per pixel: mean 9 max 9\n"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("shadow rays toward light 0 (quad, 4 samples): "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("shadow rays toward light 1 (line, 5 samples): "), std::string::npos) << r.out;
  EXPECT_EQ(run("render " + scenes("whitted.json") + " -o " + png.string() + " --spp 8").code, 2);
  EXPECT_EQ(run("render " + scenes("whitted.json") + " -o " + png.string() + " --aa random").code, 2);
  r = run("render " + scenes("soft_shadows.json") + " -o " + png.string() +
          " --width 32 --height 24 --aa adaptive --aa-threshold 0.05 --aa-depth 2 --spp 9 --stats --quiet");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("samples per pixel: mean "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(" max 9\n"), std::string::npos) << r.out;  // the cap on a pixel's share
  EXPECT_EQ(run("render " + scenes("whitted.json") + " -o " + png.string() + " --aa adaptive --aa-depth 9").code, 2);
  EXPECT_EQ(run("render " + scenes("whitted.json") + " -o " + png.string() + " --aa adaptive --aa-contrast gamma").code,
            2);
  r = run("render " + scenes("whitted.json") + " -o " + png.string() +
          " --width 32 --height 24 --aa adaptive --aa-depth 3 --aa-centre --aa-neighbours --aa-contrast display --spp "
          "16 --stats --quiet");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find(" max 16\n"), std::string::npos) << r.out;
  r = run("render " + scenes("whitted.json") + " -o " + png.string() +
          " --width 32 --height 24 --spp 4 --filter gaussian --filter-radius 2 --quiet");
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(run("render " + scenes("whitted.json") + " -o " + png.string() + " --filter mitchell").code, 2);
  EXPECT_EQ(run("render " + scenes("whitted.json") + " -o " + png.string() + " --texture-filter mipmap").code, 2);
  {  // point-sampled checks differ from cone-filtered ones (the floor towards the horizon)
    std::filesystem::path none = png.parent_path() / "none.exr", cone = png.parent_path() / "cone.exr";
    std::string common = " --width 32 --height 24 --quiet --texture-filter ";
    ASSERT_EQ(run("render " + scenes("whitted.json") + " -o " + none.string() + common + "none").code, 0);
    ASSERT_EQ(run("render " + scenes("whitted.json") + " -o " + cone.string() + common + "cone").code, 0);
    EXPECT_GT(raytree::test::share_of_pixels_differing(raytree::read_image(none.string()),
                                                       raytree::read_image(cone.string())),
              0.02);
  }
  EXPECT_EQ(run("render " + scenes("whitted.json") + " -o " + png.string() + " --filter tent --filter-radius 20").code,
            2);
  r = run("render " + scenes("whitted.json") + " -o " + png.string() +
          " --width 32 --height 24 --aa adaptive --filter tent --quiet");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("box filter only"), std::string::npos) << r.out;
  r = run("info " + scenes("soft_shadows.json"));
  EXPECT_NE(r.out.find("area-lights line-lights"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("antialiasing-jittered-4spp"), std::string::npos) << r.out;
}

// The knobs of bench/speed_error.sh: --precision, --intersect and --min-weight reach the render and its stats.
TEST_F(Cli, RenderPrecisionIntersectionAndWeightCutoff) {
  fs::path png = dir_ / "p.png";
  std::string base =
      "render " + scenes("whitted.json") + " -o " + png.string() + " --width 32 --height 24 --stats --quiet";
  Result r = run(base + " --precision double --min-weight 0.25");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find(", float64\n"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("weight cutoff 0.25;"), std::string::npos) << r.out;
  r = run(base + " --intersect naive");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find(", naive intersection\n"), std::string::npos) << r.out;
  EXPECT_EQ(run(base + " --backend embree --precision double").code, 2);
}

TEST_F(Cli, StatsGiveTheSceneItsLoadTimeAndDeviceMemory) {
  fs::path png = dir_ / "s.png";
  Result r = run("render " + scenes("whitted.json") + " -o " + png.string() + " --max-size 40x40 --stats --quiet");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("scene: 0 triangles, 2 spheres, 1 planes, 2 lights, load "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("image: 40x30,"), std::string::npos) << r.out;  // 640x480 scaled down to fit 40x40
  EXPECT_NE(r.out.find("device memory: geometry "), std::string::npos) << r.out;
  r = run("render " + scenes("teapot.json") + " -o " + png.string() +
          " --max-size 40x40 --stats --quiet --backend embree");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find(" triangles, 0 spheres, "), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("device memory"), std::string::npos) << r.out;  // the Embree path has none
  r = run("render " + scenes("whitted.json") + " -o " + png.string() +
          " --max-size 4000x4000 --width 30 --height 20 --stats --quiet");
  EXPECT_NE(r.out.find("image: 30x20,"), std::string::npos) << r.out;  // never scaled up
  r = run("render " + scenes("whitted.json") + " -o " + png.string() + " --max-size 40");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("WxH"), std::string::npos) << r.out;
}

// A scene wider than float's range on an axis is bad input on both backends (the OpenCL path's rtcBuildBVH asserted
// on one), and no image is written.
TEST_F(Cli, SceneWiderThanFloatIsAnError) {
  fs::path obj = dir_ / "wide.obj", png = dir_ / "wide.png";
  std::ofstream(obj) << "v -3e38 0 0\nv -3e38 1 0\nv -3e38 0 1\nv 3e38 0 0\nv 3e38 1 0\nv 3e38 0 1\nf 1 2 3\nf 4 5 6\n";
  for (const char* backend : {"opencl", "embree"}) {
    Result r = run("render " + obj.string() + " -o " + png.string() + " --width 8 --height 8 --backend " + backend);
    EXPECT_EQ(r.code, 2) << backend << ": " << r.out;
    EXPECT_NE(r.out.find("wide.obj: the scene spans more than float's range on the x axis"), std::string::npos)
        << backend << ": " << r.out;
    EXPECT_FALSE(fs::exists(png)) << backend;
  }
}

TEST_F(Cli, RunsFromAnyWorkingDirectory) {
  fs::path png = dir_ / "c.png";
  Result r = run("render " + scenes("whitted.json") + " -o " + png.string() +
                 " --width 16 --height 16 --quiet --no-kernel-cache");
  std::string cmd = "cd / && " + std::string(RAYTREE_EXE) + " render " + scenes("whitted.json") + " -o " +
                    png.string() + " --width 16 --height 16 --quiet";
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(std::system(cmd.c_str()), 0);
}

TEST_F(Cli, BadSceneExitsTwoWithTheMessage) {
  std::ofstream(dir_ / "bad.json") << R"({"version": 1, "camera": {"position": [0, 0, 5], "look_at": [0, 0, 0]},
    "objects": [{"type": "sphere", "center": [0, 0, 0], "radius": -2}]})";
  fs::path out = dir_ / "x.png";
  Result r = run("render " + (dir_ / "bad.json").string() + " -o " + out.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("bad.json: /objects/0/radius: must be > 0"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(out));
  r = run("render " + (dir_ / "does-not-exist.json").string() + " -o " + out.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("does-not-exist.json: cannot open"), std::string::npos) << r.out;
}

TEST_F(Cli, BadUsageExitsTwo) {
  EXPECT_EQ(run("").code, 2);
  EXPECT_EQ(run("render").code, 2);
  EXPECT_EQ(run("render " + scenes("whitted.json") + " -o x.png --backend vulkan").code, 2);
  EXPECT_EQ(run("render " + scenes("whitted.json") + " -o x.png --width 0").code, 2);
  Result r = run("render " + scenes("whitted.json") + " -o " + (dir_ / "x.bmp").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("unsupported output format"), std::string::npos) << r.out;
  EXPECT_EQ(run("--help").code, 0);
}

TEST_F(Cli, UnwritableOutputExitsOneAndLeavesNothing) {
  fs::path ro = dir_ / "ro";
  fs::create_directories(ro);
  fs::permissions(ro, fs::perms::owner_read | fs::perms::owner_exec);
  Result r =
      run("render " + scenes("whitted.json") + " -o " + (ro / "w.png").string() + " --width 16 --height 16 --quiet");
  bool root_can_write = ::geteuid() == 0;  // root ignores directory permissions: use a missing directory too
  if (!root_can_write) {
    EXPECT_EQ(r.code, 1) << r.out;
    EXPECT_TRUE(fs::is_empty(ro));
  }
  fs::path missing = dir_ / "no" / "such" / "dir" / "w.png";
  r = run("render " + scenes("whitted.json") + " -o " + missing.string() + " --width 16 --height 16 --quiet");
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("cannot write image"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(dir_ / "no"));
  // A path that is a directory: the render fails at the end, and the directory is untouched.
  fs::create_directories(dir_ / "isdir.png");
  r = run("render " + scenes("whitted.json") + " -o " + (dir_ / "isdir.png").string() +
          " --width 16 --height 16 --quiet");
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_TRUE(fs::is_directory(dir_ / "isdir.png"));
  EXPECT_TRUE(fs::is_empty(dir_ / "isdir.png"));
  for (const auto& e : fs::directory_iterator(dir_))
    EXPECT_EQ(e.path().string().find(".tmp"), std::string::npos) << e.path();
}

TEST_F(Cli, InfoPrintsCountsFeaturesAndTheVariant) {
  Result r = run("info " + scenes("whitted.json"));
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("spheres: 2\n"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("features: spheres planes reflection refraction fresnel"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("kernel variant: -DRT_FEATURES="), std::string::npos) << r.out;
  r = run("info " + scenes("teapot.obj"));
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(r.out.find("refraction"), std::string::npos) << r.out;
  EXPECT_EQ(run("info " + scenes("nope.json")).code, 2);
}

std::vector<std::string> lines_of(const fs::path& p) {
  std::ifstream in(p);
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  return lines;
}

TEST_F(Cli, CastWritesOneLinePerRayOnEveryBackend) {
  std::ofstream(dir_ / "rays.txt") << "# a comment\n"
                                      "0 1 5 0 0 -1   # hits the glass sphere\n"
                                      "0 1 5 0 0 -1 0 2\n"
                                      "nan 0 0 0 0 1\n"
                                      "0 1 5 inf 0 -1\n"
                                      "0 1 5 0 0 0\n"
                                      "\n"
                                      "0 0.5 5 0 -1e-40 -1\n"
                                      "0 3 0 0 -1 0\n";
  for (std::string flags :
       {"", " --precision double", " --backend embree", " --backend embree --embree-triangles raytree"}) {
    fs::path out = dir_ / "hits.txt";
    Result r = run("cast " + scenes("whitted.json") + " --rays " + (dir_ / "rays.txt").string() + " -o " +
                   out.string() + flags + " --quiet");
    ASSERT_EQ(r.code, 0) << flags << r.out;
    std::vector<std::string> l = lines_of(out);
    ASSERT_EQ(l.size(), 7u) << flags;
    EXPECT_EQ(l[0].substr(0, 10), "2.78153419") << flags;  // t prim_id object_id u v
    EXPECT_NE(l[0].find(" 0 1 0 0"), std::string::npos) << flags << l[0];
    for (int i : {1, 2, 3, 4, 5}) EXPECT_EQ(l[size_t(i)], "miss") << flags << " ray " << i;
    EXPECT_EQ(l[6], "3 2 0 0 0") << flags;  // the floor plane: prim id after the two spheres, object 0
    r = run("cast " + scenes("whitted.json") + " --rays " + (dir_ / "rays.txt").string() + " -o " + out.string() +
            flags + " --any --quiet");
    ASSERT_EQ(r.code, 0) << r.out;
    l = lines_of(out);
    EXPECT_EQ(l, (std::vector<std::string>{"1", "0", "0", "0", "0", "0", "1"})) << flags;
  }
}

TEST_F(Cli, CastReadsBinaryRaysAndRejectsBadRayFiles) {
  float ray[8] = {0, 1, 5, 0, 0, -1, 0, INFINITY};
  std::ofstream(dir_ / "rays.bin", std::ios::binary).write(reinterpret_cast<const char*>(ray), sizeof ray);
  fs::path out = dir_ / "hits.txt";
  Result r = run("cast " + scenes("whitted.json") + " --rays " + (dir_ / "rays.bin").string() + " -o " + out.string() +
                 " --quiet");
  ASSERT_EQ(r.code, 0) << r.out;
  ASSERT_EQ(lines_of(out).size(), 1u);
  std::ofstream(dir_ / "short.bin", std::ios::binary).write(reinterpret_cast<const char*>(ray), 20);
  r = run("cast " + scenes("whitted.json") + " --rays " + (dir_ / "short.bin").string() + " -o " + out.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("short.bin: 20 bytes is not a whole number of rays"), std::string::npos) << r.out;
  std::ofstream(dir_ / "bad.txt") << "0 0 0 0 0 1\n0 0 0 0 x 1\n";
  r = run("cast " + scenes("whitted.json") + " --rays " + (dir_ / "bad.txt").string() + " -o " +
          (dir_ / "h2.txt").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("bad.txt:2: expected"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(dir_ / "h2.txt"));
  // A negative tmin (which Embree's traversal asserts against) is bad input on every backend, before any cast.
  std::ofstream(dir_ / "behind.txt") << "0 1 5 0 0 -1\n0 1 5 0 0 -1 -0.001 4\n";
  float behind[8] = {0, 1, 5, 0, 0, -1, -0.5f, INFINITY};
  std::ofstream(dir_ / "behind.bin", std::ios::binary).write(reinterpret_cast<const char*>(behind), sizeof behind);
  for (std::string flags : {"", " --backend embree"}) {
    r = run("cast " + scenes("whitted.json") + " --rays " + (dir_ / "behind.txt").string() + " -o " +
            (dir_ / "h4.txt").string() + flags);
    EXPECT_EQ(r.code, 2) << flags << r.out;
    EXPECT_NE(r.out.find("behind.txt:2: tmin -0.001000 is negative"), std::string::npos) << flags << r.out;
    EXPECT_FALSE(fs::exists(dir_ / "h4.txt")) << flags;
    r = run("cast " + scenes("whitted.json") + " --rays " + (dir_ / "behind.bin").string() + " -o " +
            (dir_ / "h4.txt").string() + flags);
    EXPECT_EQ(r.code, 2) << flags << r.out;
    EXPECT_NE(r.out.find("behind.bin: ray 0: tmin -0.500000 is negative"), std::string::npos) << flags << r.out;
  }
  std::ofstream(dir_ / "seven.txt") << "0 0 0 0 0 1 0\n";
  EXPECT_EQ(run("cast " + scenes("whitted.json") + " --rays " + (dir_ / "seven.txt").string() + " -o " +
                (dir_ / "h3.txt").string())
                .code,
            2);
}

// An output that is a pipe or a device (/dev/null, /dev/stdout) is written in place: renaming a temporary file over it
// would replace it (as root, `-o /dev/null` turned /dev/null into a file). Images, written whole, refuse it.
TEST_F(Cli, OutputsToAPipeAreWrittenInPlaceAndImagesRefuseThem) {
  fs::path fifo = dir_ / "hits.fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  int fd = ::open(fifo.c_str(), O_RDWR | O_NONBLOCK);  // the reading end, open before the cast: it never blocks
  ASSERT_GE(fd, 0);
  std::ofstream(dir_ / "one.txt") << "0 1 5 0 0 -1\n";
  Result r = run("cast " + scenes("whitted.json") + " --rays " + (dir_ / "one.txt").string() + " -o " + fifo.string() +
                 " --quiet");
  char buf[256];
  ssize_t n = ::read(fd, buf, sizeof buf);  // one line, well within the pipe's buffer
  ::close(fd);
  std::string got = n > 0 ? std::string(buf, size_t(n)) : "";
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(got.substr(0, 10), "2.78153419") << got;
  EXPECT_TRUE(fs::is_fifo(fifo));
  fs::path image = dir_ / "image.png";
  ASSERT_EQ(::mkfifo(image.c_str(), 0600), 0);
  r = run("render " + scenes("whitted.json") + " --width 8 --height 8 -o " + image.string());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("image.png: not a regular file"), std::string::npos) << r.out;
  EXPECT_TRUE(fs::is_fifo(image));
}

TEST_F(Cli, PickPrintsWhatEachPixelSees) {
  // Whitted's scene at 640x480: pixel (320, 400) sees the checkered floor (object 0, the plane), (10, 10) the sky.
  Result r = run("pick " + scenes("whitted.json") + " 320 400 10 10");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(r.out.rfind("320 400: object 0 \"floor\", plane 0, material 0 \"checker\", point ", 0), 0u) << r.out;
  EXPECT_NE(r.out.find("\n10 10: miss\n"), std::string::npos) << r.out;
  std::ofstream(dir_ / "pixels.txt") << "320 400\n# sky\n10 10\n";
  for (const char* backend : {"opencl", "embree"}) {
    r = run("pick " + scenes("whitted.json") + " --pixels " + (dir_ / "pixels.txt").string() + " --json --backend " +
            backend);
    ASSERT_EQ(r.code, 0) << r.out;
    nlohmann::json j = nlohmann::json::parse(r.out);
    ASSERT_EQ(j.size(), 2u) << backend;
    EXPECT_EQ(j[0]["object"]["name"], "floor") << backend;
    EXPECT_EQ(j[0]["primitive"]["kind"], "plane") << backend;
    EXPECT_NEAR(j[0]["point"][1].get<double>(), 0.0, 1e-6) << backend;
    EXPECT_EQ(j[1]["hit"], false) << backend;
  }
  r = run("pick " + scenes("whitted.json") + " 640 0");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("pixel (640, 0) is outside the 640x480 image"), std::string::npos) << r.out;
  EXPECT_EQ(run("pick " + scenes("whitted.json") + " 10 10 --width 8 --height 8").code, 2);
  EXPECT_EQ(run("pick " + scenes("whitted.json") + " 10").code, 2);
  EXPECT_EQ(run("pick " + scenes("whitted.json") + " 10 ten").code, 2);
  EXPECT_EQ(run("pick " + scenes("whitted.json")).code, 2);
}

TEST_F(Cli, RenderWritesAovs) {
  fs::path exr = dir_ / "a.exr", png = dir_ / "b.png";
  Result r = run("render " + scenes("whitted.json") + " -o " + exr.string() +
                 " --width 32 --height 24 --aov depth,position,normal,albedo,object,material --quiet");
  ASSERT_EQ(r.code, 0) << r.out;
  int w = 0, h = 0;
  raytree::Channels ch = raytree::read_channels(exr.string(), &w, &h);
  EXPECT_EQ(w, 32);
  std::vector<std::string> names = ch.names;
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{"B", "G", "N.X", "N.Y", "N.Z", "P.X", "P.Y", "P.Z", "R", "Z", "albedo.B",
                                             "albedo.G", "albedo.R", "materialId", "objectId"}));
  r = run("render " + scenes("whitted.json") + " -o " + png.string() +
          " --width 32 --height 24 --aov object,depth --quiet --backend embree");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(fs::exists(png));
  EXPECT_TRUE(fs::exists(dir_ / "b.depth.exr"));
  EXPECT_TRUE(fs::exists(dir_ / "b.object.exr"));
  EXPECT_FALSE(fs::exists(dir_ / "b.normal.exr"));
  r = run("render " + scenes("whitted.json") + " -o " + png.string() + " --aov depth,colour");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("--aov: unknown AOV 'colour'"), std::string::npos) << r.out;
  EXPECT_EQ(run("render " + scenes("whitted.json") + " -o " + png.string() + " --aov depth --aa adaptive").code, 2);
}

}  // namespace
