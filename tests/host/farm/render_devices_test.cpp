// render_devices_test.cpp: one image on several workers (farm/render_devices.h), each render its own process (the
// OpenCL platforms are set up by environment: two PoCL devices with POCL_DEVICES, Intel's CPU runtime by an ICD
// file). On devices that round alike the image, AOVs included, is the one-device render bit for bit; where workers
// round differently (the Embree path, Intel's runtime against PoCL) every pixel is bit for bit one worker's own
// whole-image value, so the image differs from either by at most as much as they differ from each other.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>

#include "test_util.h"

namespace raytree {
namespace {

namespace fs = std::filesystem;

const std::string kTwoPocl = "POCL_DEVICES='pthread pthread'";
const std::string kArgs = " --width 64 --height 48 --quiet --stats ";

std::string scene(const std::string& f) { return std::string(RAYTREE_SCENES) + "/" + f; }

// Whether every pixel of `mixed` has exactly the bits of one of `singles`; counts the pixels of each.
std::vector<size_t> pixels_from(const std::string& mixed, const std::vector<std::string>& singles) {
  ImageFile m = read_image_file(mixed);
  std::vector<ImageFile> s;
  for (const std::string& f : singles) s.push_back(read_image_file(f));
  size_t nc = m.channels.names.size(), n = m.channels.data.size() / nc;
  std::vector<size_t> counts(singles.size() + 1, 0);  // the last: pixels from none of them
  for (size_t i = 0; i < n; ++i) {
    size_t k = 0;
    while (k < s.size() && std::memcmp(&m.channels.data[i * nc], &s[k].channels.data[i * nc], nc * sizeof(float)) != 0)
      ++k;
    counts[k]++;
  }
  return counts;
}

// The share lines of --stats: one per worker, with its tile count; returns the tiles in all.
int worker_tiles(const std::string& out, int workers) {
  int seen = 0, tiles = 0;
  for (size_t at = out.find("worker "); at != std::string::npos; at = out.find("worker ", at + 1)) {
    size_t colon = out.find("): ", at);
    tiles += std::atoi(out.c_str() + colon + 3);
    ++seen;
  }
  EXPECT_EQ(seen, workers) << out;
  return tiles;
}

TEST(Devices, TwoPoclDevicesGiveTheOneDeviceImage) {
  test::TempDir dir("devices");
  for (std::string extra : {"", "--spp 4 --filter gaussian --aov depth,normal,object"}) {
    test::CliResult one =
        test::run_raytree("render " + scene("whitted.json") + " -o " + dir.path("one.exr") + kArgs + extra, kTwoPocl);
    ASSERT_EQ(one.code, 0) << one.out;
    test::CliResult two = test::run_raytree(
        "render " + scene("whitted.json") + " -o " + dir.path("two.exr") + kArgs + extra + " --device all", kTwoPocl);
    ASSERT_EQ(two.code, 0) << two.out;
    EXPECT_GT(worker_tiles(two.out, 2), 1) << two.out;
    std::vector<size_t> c = pixels_from(dir.path("two.exr"), {dir.path("one.exr")});
    EXPECT_EQ(c[1], 0u) << "pixels that differ from the one-device render, " << extra;
  }
}

TEST(Devices, TheEmbreePathAsOneMoreWorker) {
  test::TempDir dir("devices-embree");
  std::string sc = scene("showcase.json");
  ASSERT_EQ(test::run_raytree("render " + sc + " -o " + dir.path("cl.exr") + kArgs).code, 0);
  ASSERT_EQ(test::run_raytree("render " + sc + " -o " + dir.path("em.exr") + kArgs + "--backend embree").code, 0);
  test::CliResult r = test::run_raytree("render " + sc + " -o " + dir.path("mix.exr") + kArgs + "--device 0:0,embree");
  ASSERT_EQ(r.code, 0) << r.out;
  worker_tiles(r.out, 2);
  EXPECT_NE(r.out.find("worker embree (Embree"), std::string::npos) << r.out;
  std::vector<size_t> c = pixels_from(dir.path("mix.exr"), {dir.path("cl.exr"), dir.path("em.exr")});
  std::cout << "pixels as OpenCL's: " << c[0] << ", as Embree's only: " << c[1] << ", neither: " << c[2] << "\n";
  EXPECT_EQ(c[2], 0u);
}

// PoCL and Intel's CPU runtime (installed by .ci/install into /opt/raytree-intel) in one render.
TEST(Devices, PoclAndIntelsRuntime) {
  std::string intel = "/opt/raytree-intel/lib";
  if (!fs::exists(intel + "/libintelocl.so")) GTEST_SKIP() << "skipped: Intel OpenCL runtime missing";
  test::TempDir dir("devices-intel");
  std::string icd = dir.path("icd");
  fs::create_directories(icd);
  fs::copy_file("/etc/OpenCL/vendors/pocl.icd", icd + "/pocl.icd");
  dir.write("icd/intel.icd", intel + "/libintelocl.so\n");
  std::string env = "OCL_ICD_VENDORS=" + icd + " LD_LIBRARY_PATH=" + intel;
  test::CliResult list = test::run_raytree("devices", env);
  ASSERT_NE(list.out.find("Intel(R) OpenCL"), std::string::npos) << list.out;
  std::string sc = scene("whitted.json");
  // Each platform's first device, as P:D (the platforms' order is the ICD loader's).
  auto device_of = [&](const std::string& platform) {
    size_t at = list.out.find(platform);
    EXPECT_NE(at, std::string::npos) << list.out;
    size_t p = list.out.rfind("platform ", at);
    return std::to_string(std::atoi(list.out.c_str() + p + 9)) + ":0";
  };
  ASSERT_EQ(
      test::run_raytree(
          "render " + sc + " -o " + dir.path("intel.exr") + kArgs + "--device " + device_of("Intel(R) OpenCL"), env)
          .code,
      0);
  ASSERT_EQ(test::run_raytree("render " + sc + " -o " + dir.path("pocl.exr") + kArgs + "--device " +
                                  device_of("Portable Computing Language"),
                              env)
                .code,
            0);
  test::CliResult r = test::run_raytree("render " + sc + " -o " + dir.path("mix.exr") + kArgs + "--device all", env);
  ASSERT_EQ(r.code, 0) << r.out;
  worker_tiles(r.out, 2);
  std::vector<size_t> c = pixels_from(dir.path("mix.exr"), {dir.path("intel.exr"), dir.path("pocl.exr")});
  std::cout << "pixels as Intel's runtime's: " << c[0] << ", as PoCL's only: " << c[1] << ", neither: " << c[2] << "\n";
  EXPECT_EQ(c[2], 0u);
  Image a = read_image(dir.path("intel.exr")), b = read_image(dir.path("pocl.exr"));
  std::cout << "Intel's runtime against PoCL: largest difference " << max_abs_difference(a, b) << ", "
            << 100.0 * share_of_pixels_differing(a, b) << "% of pixels more than 2/255 apart\n";
}

TEST(Devices, BadListsExitTwo) {
  test::TempDir dir("devices-bad");
  for (std::string args : {"--device 0:0,0:0", "--device all,", "--device all --backend embree"}) {
    test::CliResult r =
        test::run_raytree("render " + scene("whitted.json") + " -o " + dir.path("x.exr") + kArgs + args);
    EXPECT_EQ(r.code, 2) << args << ": " << r.out;
  }
  test::CliResult r =
      test::run_raytree("render " + scene("whitted.json") + " -o " + dir.path("x.exr") + kArgs + "--device 0:0,9:9");
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("no OpenCL device 9:9"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace raytree
