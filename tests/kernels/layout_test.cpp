// layout_test.cpp: the device sees the shared types (kernels/types.h) with the host's sizes and offsets.
#include <gtest/gtest.h>

#include <cstddef>

#include "kernels/types.h"
#include "opencl/opencl.h"
#include "opencl/program_loader.h"

namespace raytree {
namespace {

TEST(Layout, DeviceMatchesHost) {
  std::vector<std::string> names;
  std::vector<uint> host;
#define HOST_SIZE(T) names.push_back("sizeof(" #T ")"), host.push_back(uint(sizeof(T)));
#define HOST_OFFSET(T, f) names.push_back("offsetof(" #T ", " #f ")"), host.push_back(uint(offsetof(T, f)));
  RT_LAYOUT_LIST(HOST_SIZE, HOST_OFFSET)

  DeviceInfo dev = select_device("");
  cl::Context ctx(dev.device);
  cl::CommandQueue queue(ctx, dev.device);
  ProgramLoader loader(ctx, dev, true);
  cl::Kernel k(loader.load("layout_probe.cl"), "layout_probe");
  cl::Buffer out(ctx, CL_MEM_WRITE_ONLY, host.size() * sizeof(uint));
  k.setArg(0, out);
  queue.enqueueNDRangeKernel(k, cl::NullRange, cl::NDRange(1), cl::NDRange(1));
  std::vector<uint> device(host.size());
  queue.enqueueReadBuffer(out, CL_TRUE, 0, device.size() * sizeof(uint), device.data());
  for (size_t i = 0; i < host.size(); ++i) EXPECT_EQ(device[i], host[i]) << names[i] << " on " << dev.name;
}

}  // namespace
}  // namespace raytree
