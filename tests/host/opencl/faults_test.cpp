// faults_test.cpp: a missing or misbehaving device and inputs past the limits give a clear message naming the
// device and what failed, the documented exit code (1 for the device, 2 for bad input), and no output file.
#include <gtest/gtest.h>
#include <zlib.h>

#include <cstdlib>
#include <filesystem>

#include "opencl/device_scene.h"
#include "opencl/program_loader.h"
#include "opencl/render_opencl.h"
#include "test_util.h"
#include "util/run_limits.h"

namespace raytree {
namespace {

namespace fs = std::filesystem;
using test::run_raytree;

class Faults : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("raytree-faults-test-" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string out(const char* name) const { return (dir_ / name).string(); }
  fs::path dir_;
};

std::string scene(const char* f) { return std::string(RAYTREE_SCENES) + "/" + f; }

void expect_has(const std::string& text, const std::string& what) {
  EXPECT_NE(text.find(what), std::string::npos) << text;
}

TEST_F(Faults, NoOpenClPlatformExitsOneAndWritesNothing) {
  fs::create_directories(dir_ / "no-icds");
  std::string env = "OCL_ICD_VENDORS=" + (dir_ / "no-icds").string();
  test::CliResult r =
      run_raytree("render " + scene("whitted.json") + " -o " + out("w.png") + " --width 8 --height 8 --quiet", env);
  EXPECT_EQ(r.code, 1);
  expect_has(r.out, "no OpenCL device found");
  EXPECT_FALSE(fs::exists(out("w.png")));
  EXPECT_EQ(run_raytree("devices", env).code, 1);
  // The Embree path needs no OpenCL.
  EXPECT_EQ(run_raytree("render " + scene("whitted.json") + " -o " + out("e.png") +
                            " --width 8 --height 8 --quiet --backend embree",
                        env)
                .code,
            0);
}

TEST_F(Faults, SceneLargerThanTheDeviceMemoryExitsOneNamingTheDevice) {
  DeviceInfo dev = select_device("");
  test::CliResult r =
      run_raytree("render " + scene("teapot.json") + " -o " + out("t.png") + " --width 8 --height 8 --quiet",
                  "RAYTREE_DEVICE_MEMORY_MIB=0.05");
  EXPECT_EQ(r.code, 1);
  expect_has(r.out, "the scene does not fit '" + dev.name + "'");
  expect_has(r.out, "its geometry needs");
  EXPECT_FALSE(fs::exists(out("t.png")));
  EXPECT_EQ(run_raytree("devices", "RAYTREE_DEVICE_MEMORY_MIB=lots").code, 2);
}

// With little device memory the rays are split into more batches; the image is the same.
TEST_F(Faults, LittleDeviceMemorySplitsTheRenderIntoBatchesWithTheSameImage) {
  Scene s = test::load_render_ready(scene("whitted.json"));
  RenderOptions o;
  o.width = o.height = 64;
  o.kernel_cache = true;
  RenderStats whole, split;
  Image a = render_opencl(s, o, &whole);
  setenv("RAYTREE_DEVICE_MEMORY_MIB", "2", 1);
  Image b = render_opencl(s, o, &split);
  unsetenv("RAYTREE_DEVICE_MEMORY_MIB");
  EXPECT_EQ(whole.batches, 1);
  EXPECT_GT(split.batches, 1);
  EXPECT_EQ(a.rgb, b.rgb);
}

TEST_F(Faults, DoublePrecisionOnADeviceWithoutFp64NamesTheDevice) {
  DeviceInfo dev = select_device("");
  dev.fp64 = false;
  try {
    require_fp64(dev, "--precision double");
    FAIL() << "expected an error";
  } catch (const RuntimeError& e) {
    expect_has(e.what(), "--precision double needs double precision (cl_khr_fp64)");
    expect_has(e.what(), "'" + dev.name + "'");
  }
  dev.fp64 = true;
  EXPECT_NO_THROW(require_fp64(dev, "--precision double"));
}

// An enqueue the driver refuses (a kernel launched without its arguments) is reported with the OpenCL error's
// name, the kernel and the device.
TEST_F(Faults, EnqueueErrorNamesTheErrorTheKernelAndTheDevice) {
  OpenClSession cl("");
  ProgramLoader loader(cl.context, cl.device, false);
  cl::Program program = loader.load_text("fault.cl", "__kernel void needs_args(__global uint* o) { o[0] = 1u; }\n");
  cl::Kernel k(program, "needs_args");
  cl.doing = "launching kernel needs_args";
  try {
    try {
      cl.queue.enqueueNDRangeKernel(k, cl::NullRange, cl::NDRange(64), cl::NDRange(64));
      cl.queue.finish();
    } catch (const cl::Error& e) {
      cl.fail(e);
    }
    FAIL() << "expected an error";
  } catch (const RuntimeError& e) {
    expect_has(e.what(), "CL_INVALID_KERNEL_ARGS");
    expect_has(e.what(), "launching kernel needs_args on '" + cl.device.name + "'");
  }
}

TEST_F(Faults, ImagesPastThePixelLimitExitTwo) {
  test::CliResult r = run_raytree("render " + scene("whitted.json") + " -o " + out("w.png") +
                                  " --width 17 --height 16 --max-pixels 256 --quiet");
  EXPECT_EQ(r.code, 2);
  expect_has(r.out, "the image 17x16 has 272 pixels, more than the limit of 256 (--max-pixels raises it)");
  EXPECT_FALSE(fs::exists(out("w.png")));
  EXPECT_EQ(run_raytree("render " + scene("whitted.json") + " -o " + out("w.png") +
                        " --width 16 --height 16 --max-pixels 256 --quiet")
                .code,
            0);
}

TEST_F(Faults, InputsPastTheSizeLimitExitTwoNamingTheFile) {
  test::CliResult r = run_raytree("--max-input-mib 0.01 info " + scene("teapot.json"));
  EXPECT_EQ(r.code, 2);
  expect_has(r.out, "teapot.obj: the file exceeds the input size limit");
  EXPECT_EQ(run_raytree("--max-input-mib 1 info " + scene("teapot.json")).code, 0);
}

// 64 MiB of zeros gzip to about 64 KiB: the limit applies to what the file decompresses to.
TEST_F(Faults, GzipBombStopsAtTheInputLimit) {
  std::string bomb = out("bomb.obj.gz");
  gzFile f = gzopen(bomb.c_str(), "wb9");
  ASSERT_NE(f, nullptr);
  std::string zeros(1 << 20, '\0');
  for (int i = 0; i < 64; ++i) ASSERT_EQ(gzwrite(f, zeros.data(), unsigned(zeros.size())), int(zeros.size()));
  gzclose(f);
  ASSERT_LT(fs::file_size(bomb), 1u << 20);
  test::CliResult r = run_raytree("--max-input-mib 8 info " + bomb);
  EXPECT_EQ(r.code, 2);
  expect_has(r.out, "its decompressed contents exceed the input size limit of 8 MiB");
}

}  // namespace
}  // namespace raytree
