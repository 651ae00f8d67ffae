// opencl.cpp: OpenCL error names, device listing and device selection.
#include "opencl/opencl.h"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstdlib>

#include "util/errors.h"

namespace raytree {

const char* cl_error_name(int code) {
  switch (code) {
#define RT_CL_ERR(name) \
  case name:            \
    return #name;
    RT_CL_ERR(CL_SUCCESS)
    RT_CL_ERR(CL_DEVICE_NOT_FOUND)
    RT_CL_ERR(CL_DEVICE_NOT_AVAILABLE)
    RT_CL_ERR(CL_COMPILER_NOT_AVAILABLE)
    RT_CL_ERR(CL_MEM_OBJECT_ALLOCATION_FAILURE)
    RT_CL_ERR(CL_OUT_OF_RESOURCES)
    RT_CL_ERR(CL_OUT_OF_HOST_MEMORY)
    RT_CL_ERR(CL_PROFILING_INFO_NOT_AVAILABLE)
    RT_CL_ERR(CL_MEM_COPY_OVERLAP)
    RT_CL_ERR(CL_IMAGE_FORMAT_MISMATCH)
    RT_CL_ERR(CL_IMAGE_FORMAT_NOT_SUPPORTED)
    RT_CL_ERR(CL_BUILD_PROGRAM_FAILURE)
    RT_CL_ERR(CL_MAP_FAILURE)
    RT_CL_ERR(CL_MISALIGNED_SUB_BUFFER_OFFSET)
    RT_CL_ERR(CL_EXEC_STATUS_ERROR_FOR_EVENTS_IN_WAIT_LIST)
    RT_CL_ERR(CL_COMPILE_PROGRAM_FAILURE)
    RT_CL_ERR(CL_LINKER_NOT_AVAILABLE)
    RT_CL_ERR(CL_LINK_PROGRAM_FAILURE)
    RT_CL_ERR(CL_DEVICE_PARTITION_FAILED)
    RT_CL_ERR(CL_KERNEL_ARG_INFO_NOT_AVAILABLE)
    RT_CL_ERR(CL_INVALID_VALUE)
    RT_CL_ERR(CL_INVALID_DEVICE_TYPE)
    RT_CL_ERR(CL_INVALID_PLATFORM)
    RT_CL_ERR(CL_INVALID_DEVICE)
    RT_CL_ERR(CL_INVALID_CONTEXT)
    RT_CL_ERR(CL_INVALID_QUEUE_PROPERTIES)
    RT_CL_ERR(CL_INVALID_COMMAND_QUEUE)
    RT_CL_ERR(CL_INVALID_HOST_PTR)
    RT_CL_ERR(CL_INVALID_MEM_OBJECT)
    RT_CL_ERR(CL_INVALID_IMAGE_FORMAT_DESCRIPTOR)
    RT_CL_ERR(CL_INVALID_IMAGE_SIZE)
    RT_CL_ERR(CL_INVALID_SAMPLER)
    RT_CL_ERR(CL_INVALID_BINARY)
    RT_CL_ERR(CL_INVALID_BUILD_OPTIONS)
    RT_CL_ERR(CL_INVALID_PROGRAM)
    RT_CL_ERR(CL_INVALID_PROGRAM_EXECUTABLE)
    RT_CL_ERR(CL_INVALID_KERNEL_NAME)
    RT_CL_ERR(CL_INVALID_KERNEL_DEFINITION)
    RT_CL_ERR(CL_INVALID_KERNEL)
    RT_CL_ERR(CL_INVALID_ARG_INDEX)
    RT_CL_ERR(CL_INVALID_ARG_VALUE)
    RT_CL_ERR(CL_INVALID_ARG_SIZE)
    RT_CL_ERR(CL_INVALID_KERNEL_ARGS)
    RT_CL_ERR(CL_INVALID_WORK_DIMENSION)
    RT_CL_ERR(CL_INVALID_WORK_GROUP_SIZE)
    RT_CL_ERR(CL_INVALID_WORK_ITEM_SIZE)
    RT_CL_ERR(CL_INVALID_GLOBAL_OFFSET)
    RT_CL_ERR(CL_INVALID_EVENT_WAIT_LIST)
    RT_CL_ERR(CL_INVALID_EVENT)
    RT_CL_ERR(CL_INVALID_OPERATION)
    RT_CL_ERR(CL_INVALID_GL_OBJECT)
    RT_CL_ERR(CL_INVALID_BUFFER_SIZE)
    RT_CL_ERR(CL_INVALID_MIP_LEVEL)
    RT_CL_ERR(CL_INVALID_GLOBAL_WORK_SIZE)
    RT_CL_ERR(CL_INVALID_PROPERTY)
    RT_CL_ERR(CL_INVALID_IMAGE_DESCRIPTOR)
    RT_CL_ERR(CL_INVALID_COMPILER_OPTIONS)
    RT_CL_ERR(CL_INVALID_LINKER_OPTIONS)
    RT_CL_ERR(CL_INVALID_DEVICE_PARTITION_COUNT)
#undef RT_CL_ERR
    case -1001:
      return "CL_PLATFORM_NOT_FOUND_KHR (no OpenCL platform: is an ICD such as pocl-opencl-icd installed?)";
    default:
      return "unnamed OpenCL error";
  }
}

void throw_cl_error(const cl::Error& e, const std::string& context) {
  throw RuntimeError(std::string("OpenCL error in ") + e.what() + ": " + cl_error_name(e.err()) + " (" +
                     std::to_string(e.err()) + ") while " + context);
}

// $RAYTREE_DEVICE_MEMORY_MIB in bytes, or 0 when unset. A malformed value is an error, not ignored.
static cl_ulong memory_cap() {
  const char* env = std::getenv("RAYTREE_DEVICE_MEMORY_MIB");
  if (!env || !*env) return 0;
  char* end = nullptr;
  double mib = std::strtod(env, &end);
  if (*end != '\0' || !(mib > 0.0) || mib > 1e12)
    throw InputError(std::string("RAYTREE_DEVICE_MEMORY_MIB='") + env + "': expected a positive number of MiB");
  return cl_ulong(mib * 1048576.0);
}

std::vector<DeviceInfo> list_devices() {
  std::vector<DeviceInfo> out;
  cl_ulong cap = memory_cap();
  std::vector<cl::Platform> platforms;
  try {
    cl::Platform::get(&platforms);
  } catch (const cl::Error& e) {
    if (e.err() == -1001) return out;  // no ICD installed: no devices, not an error here
    throw_cl_error(e, "listing OpenCL platforms");
  }
  for (size_t p = 0; p < platforms.size(); ++p) {
    std::vector<cl::Device> devices;
    try {
      platforms[p].getDevices(CL_DEVICE_TYPE_ALL, &devices);
    } catch (const cl::Error&) {
      continue;  // a platform without devices
    }
    for (size_t d = 0; d < devices.size(); ++d) {
      DeviceInfo info;
      info.platform_index = int(p);
      info.device_index = int(d);
      info.platform = platforms[p];
      info.device = devices[d];
      info.platform_name = platforms[p].getInfo<CL_PLATFORM_NAME>();
      info.name = devices[d].getInfo<CL_DEVICE_NAME>();
      info.vendor = devices[d].getInfo<CL_DEVICE_VENDOR>();
      info.version = devices[d].getInfo<CL_DEVICE_VERSION>();
      info.driver = devices[d].getInfo<CL_DRIVER_VERSION>();
      info.type = devices[d].getInfo<CL_DEVICE_TYPE>();
      info.is_gpu = (info.type & CL_DEVICE_TYPE_GPU) != 0;
      info.fp64 = devices[d].getInfo<CL_DEVICE_EXTENSIONS>().find("cl_khr_fp64") != std::string::npos;
      info.compute_units = devices[d].getInfo<CL_DEVICE_MAX_COMPUTE_UNITS>();
      info.global_mem = devices[d].getInfo<CL_DEVICE_GLOBAL_MEM_SIZE>();
      info.max_alloc = devices[d].getInfo<CL_DEVICE_MAX_MEM_ALLOC_SIZE>();
      info.local_mem = devices[d].getInfo<CL_DEVICE_LOCAL_MEM_SIZE>();
      info.max_work_group = devices[d].getInfo<CL_DEVICE_MAX_WORK_GROUP_SIZE>();
      info.preferred_float_width = devices[d].getInfo<CL_DEVICE_PREFERRED_VECTOR_WIDTH_FLOAT>();
      info.native_float_width = devices[d].getInfo<CL_DEVICE_NATIVE_VECTOR_WIDTH_FLOAT>();
      if (cap) info.global_mem = std::min(info.global_mem, cap), info.max_alloc = std::min(info.max_alloc, cap);
      // Strings from some drivers carry a trailing NUL; strip it so they print and compare cleanly.
      for (std::string* s : {&info.platform_name, &info.name, &info.vendor, &info.version, &info.driver})
        while (!s->empty() && s->back() == '\0') s->pop_back();
      out.push_back(info);
    }
  }
  return out;
}

std::string DeviceInfo::type_name() const {
  if (type & CL_DEVICE_TYPE_GPU) return "GPU";
  if (type & CL_DEVICE_TYPE_CPU) return "CPU";
  if (type & CL_DEVICE_TYPE_ACCELERATOR) return "accelerator";
  return "other";
}

static std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return s;
}

DeviceInfo select_device(const std::string& sel_arg) {
  std::string sel = sel_arg;
  if (sel.empty()) {
    const char* env = std::getenv("RAYTREE_DEVICE");
    if (env) sel = env;
  }
  std::vector<DeviceInfo> devices = list_devices();
  if (devices.empty()) throw RuntimeError("no OpenCL device found (install an OpenCL driver, e.g. pocl-opencl-icd)");
  if (sel.empty()) {
    for (const DeviceInfo& d : devices)
      if (d.is_gpu) return d;
    return devices.front();
  }
  int p = -1, d = -1;
  char extra = 0;
  if (std::sscanf(sel.c_str(), "%d:%d%c", &p, &d, &extra) == 2) {
    for (const DeviceInfo& info : devices)
      if (info.platform_index == p && info.device_index == d) return info;
    throw RuntimeError("no OpenCL device " + sel + " (see 'raytree devices')");
  }
  for (const DeviceInfo& info : devices)
    if (lower(info.name).find(lower(sel)) != std::string::npos) return info;
  throw RuntimeError("no OpenCL device matches '" + sel + "' (see 'raytree devices')");
}

void require_fp64(const DeviceInfo& device, const std::string& what) {
  if (!device.fp64)
    throw RuntimeError(what + " needs double precision (cl_khr_fp64), which '" + device.name + "' (" +
                       device.platform_name + ") does not support");
}

}  // namespace raytree
