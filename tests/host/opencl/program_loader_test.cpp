// program_loader_test.cpp: include expansion, build-log reporting with file and line, and the binary cache.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

#include "opencl/program_loader.h"
#include "util/errors.h"

namespace raytree {
namespace {

TEST(ProgramLoader, ExpandsIncludesOnceWithLineMarkers) {
  DeviceInfo dev = select_device("");
  ProgramLoader loader(cl::Context(dev.device), dev, false);
  std::string src = loader.expand("intersect_closest.cl");
  EXPECT_NE(src.find("#pragma OPENCL FP_CONTRACT OFF"), std::string::npos);
  EXPECT_NE(src.find("#line 1 \"types.h\""), std::string::npos);
  EXPECT_NE(src.find("#line 1 \"bvh.h\""), std::string::npos);
  EXPECT_EQ(src.find("#include \""), std::string::npos);
  EXPECT_EQ(src.find("#line 1 \"compat.h\""), src.rfind("#line 1 \"compat.h\""));  // included once
}

TEST(ProgramLoader, BuildFailureNamesTheKernelFileAndLine) {
  DeviceInfo dev = select_device("");
  ProgramLoader loader(cl::Context(dev.device), dev, false);
  try {
    loader.load_text("broken.cl",
                     "#include \"types.h\"\n\n__kernel void k(__global uint* o) { o[0] = no_such_function(); }\n");
    FAIL() << "the build should fail";
  } catch (const RuntimeError& e) {
    std::string msg = e.what();
    EXPECT_NE(msg.find("kernels/broken.cl"), std::string::npos) << msg;
    EXPECT_NE(msg.find("for '" + dev.name + "'"), std::string::npos) << msg;  // names the device
    EXPECT_NE(msg.find("CL_BUILD_PROGRAM_FAILURE"), std::string::npos) << msg;
    EXPECT_NE(msg.find("broken.cl:3"), std::string::npos) << msg;  // the log points at the right line
    EXPECT_NE(msg.find("no_such_function"), std::string::npos) << msg;
  }
}

TEST(ProgramLoader, SecondLoadComesFromTheBinaryCache) {
  std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("raytree-cache-test-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  setenv("XDG_CACHE_HOME", dir.c_str(), 1);
  DeviceInfo dev = select_device("");
  cl::Context ctx(dev.device);
  ProgramLoader first(ctx, dev, true);
  first.load("accumulate.cl");
  EXPECT_EQ(first.cache_hits(), 0);
  ProgramLoader second(ctx, dev, true);
  cl::Program p = second.load("accumulate.cl");
  EXPECT_EQ(second.cache_hits(), 1);
  cl::Kernel k(p, "accumulate");  // the cached binary is usable
  ProgramLoader other_options(ctx, dev, true, "-DRAYTREE_TEST_OPTION=1");
  other_options.load("accumulate.cl");
  EXPECT_EQ(other_options.cache_hits(), 0);  // the key includes the build options
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace raytree
