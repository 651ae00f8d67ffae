// opencl.h: the one place that configures the Khronos C++ bindings (OpenCL 1.2, exceptions on), plus the
// helpers every OpenCL caller needs: error names, device listing and selection.
#pragma once

#define CL_HPP_TARGET_OPENCL_VERSION 120
#define CL_HPP_MINIMUM_OPENCL_VERSION 120
#define CL_HPP_ENABLE_EXCEPTIONS
#include <CL/opencl.hpp>

#include <string>
#include <vector>

namespace raytree {

// "CL_OUT_OF_RESOURCES" for -5, and so on; "CL error N" for codes the standard does not name.
const char* cl_error_name(int code);

// Turns a cl::Error into a RuntimeError naming the call, the error and the context (e.g. the kernel).
[[noreturn]] void throw_cl_error(const cl::Error& e, const std::string& context);

struct DeviceInfo {
  int platform_index = 0, device_index = 0;
  cl::Platform platform;
  cl::Device device;
  std::string platform_name, name, vendor, version, driver;
  bool is_gpu = false, fp64 = false;
  cl_device_type type = 0;
  cl_uint compute_units = 0;
  cl_ulong global_mem = 0, max_alloc = 0, local_mem = 0;
  size_t max_work_group = 0;
  cl_uint preferred_float_width = 0, native_float_width = 0;  // CL_DEVICE_{PREFERRED,NATIVE}_VECTOR_WIDTH_FLOAT
  std::string type_name() const;                              // "GPU", "CPU", "accelerator" or "other"
};

// Every device of every platform. $RAYTREE_DEVICE_MEMORY_MIB, if set, caps the global memory and the largest
// allocation raytree assumes of each device (to share a device, or to test what does not fit).
std::vector<DeviceInfo> list_devices();

// SEL is "P:D" (platform:device index) or a case-insensitive substring of the device name; empty means
// $RAYTREE_DEVICE, else the first GPU, else the first CPU device. Throws RuntimeError if none matches.
DeviceInfo select_device(const std::string& sel);

// Throws RuntimeError naming the device if it lacks cl_khr_fp64, which `what` (e.g. "--precision double") needs.
void require_fp64(const DeviceInfo& device, const std::string& what);

}  // namespace raytree
