// kernels.cpp: see kernels.h.
#include "opencl/kernels.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <thread>

#include "opencl/program_loader.h"
#include "render/render.h"
#include "scene/scene_features.h"
#include "util/errors.h"

namespace raytree {
namespace {

struct KernelInfo {
  const char* name;
  Stage stage;
  int shape;
};
#define RT_KERNEL_INFO_(name, stage, shape) {#name, Stage::stage, shape},
constexpr KernelInfo kKernelInfo[] = {RT_KERNELS(RT_KERNEL_INFO_)};
#undef RT_KERNEL_INFO_
#define RT_STAGE_NAME_(name) #name,
constexpr const char* kStageNames[] = {RT_STAGES(RT_STAGE_NAME_)};
#undef RT_STAGE_NAME_

size_t round_up(size_t n, size_t m) { return (n + m - 1) / m * m; }

// $RAYTREE_SYNC_LAUNCHES=1: wait for each launch and name it on stderr, to tell which kernel a driver fails in.
bool sync_launches() {
  static const bool on = [] {
    const char* e = std::getenv("RAYTREE_SYNC_LAUNCHES");
    return e && *e && std::string(e) != "0";
  }();
  return on;
}

// Oclgrind's compiler crashes when two programs build at once (21.10: SIGSEGV), so it builds one at a time.
size_t build_threads(const DeviceInfo& d) {
  if (d.platform_name == "Oclgrind") return 1;
  const char* e = std::getenv("RAYTREE_BUILD_THREADS");
  long n = e && *e ? std::strtol(e, nullptr, 10) : long(std::thread::hardware_concurrency());
  return size_t(std::max(1L, n));
}

}  // namespace

const char* stage_name(Stage s) { return kStageNames[size_t(s)]; }
const char* kernel_name(Kernel k) { return kKernelInfo[size_t(k)].name; }
Stage kernel_stage(Kernel k) { return kKernelInfo[size_t(k)].stage; }
int kernel_shape(Kernel k) { return kKernelInfo[size_t(k)].shape; }

// Each kernel's binding: its parameters in list order, values and buffers one argument each, a group as many
// as its object binds. Returns the number of arguments bound.
#define RT_BIND_VALUE_(T, n) k.setArg(i++, n);
#define RT_BIND_BUFFER_(T, n) k.setArg(i++, n);
#define RT_BIND_GROUP_(G, n) i = n->set_args(k, i);
#define RT_KERNEL_BIND_(name, stage, shape)                                  \
  cl_uint KernelArgs<Kernel::name>::bind(cl::Kernel& k) const {              \
    cl_uint i = 0;                                                           \
    name##_PARAMS(RT_BIND_VALUE_, RT_BIND_BUFFER_, RT_BIND_GROUP_) return i; \
  }
RT_KERNELS(RT_KERNEL_BIND_)
#undef RT_KERNEL_BIND_
#undef RT_BIND_VALUE_
#undef RT_BIND_BUFFER_
#undef RT_BIND_GROUP_

std::string kernel_build_options(const KernelVariant& v) {
  std::string o = v.generic ? "" : feature_build_option(v.features);
  if (v.double_precision) o += " -DRT_DOUBLE";
  if (v.naive_intersection) o += " -DRT_NAIVE_INTERSECT";
  if (!v.packets && !v.double_precision && !v.naive_intersection) o += " -DRT_NO_PACKETS";
  if (v.no_auto_vectorize) o += " -DRT_NO_AUTO_VECTORIZE";
  if (!v.extra.empty()) o += " " + v.extra;
  return o;
}

Kernels::Kernels(OpenClSession& cl, const KernelVariant& variant, bool use_cache, const std::vector<Stage>& stages)
    : cl_(cl), variant_(variant) {
  auto t0 = std::chrono::steady_clock::now();
  if (variant.double_precision) require_fp64(cl.device, "--precision double");
  // The programs are built concurrently, on as many threads as there are cores (clBuildProgram is thread-safe, and
  // each build is single-threaded in the drivers measured; not on Oclgrind); $RAYTREE_BUILD_THREADS=N sets the count
  // (1: one by one, to see what each program costs alone).
  const std::vector<Stage>& list = stages;
  std::vector<cl::Program> programs(list.size());
  std::vector<double> ms(list.size(), 0.0);
  std::vector<std::exception_ptr> errors(list.size());
  std::string options = kernel_build_options(variant);
  auto build = [&](size_t i) {
    try {
      auto t = std::chrono::steady_clock::now();
      ProgramLoader loader(cl.context, cl.device, use_cache, options);
      programs[i] = loader.load(std::string(stage_name(list[i])) + ".cl");
      ms[i] = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
    } catch (...) {
      errors[i] = std::current_exception();
    }
  };
  cl.doing = "building the kernels";
  {
    std::atomic<size_t> next{0};
    auto worker = [&] {
      for (size_t i; (i = next++) < list.size();) build(i);
    };
    std::vector<std::thread> threads;
    for (size_t t = 1; t < std::min(build_threads(cl.device), list.size()); ++t) threads.emplace_back(worker);
    worker();
    for (std::thread& t : threads) t.join();
  }
  for (size_t i = 0; i < list.size(); ++i) {
    cl.doing = std::string("building kernels/") + stage_name(list[i]) + ".cl";
    if (errors[i]) std::rethrow_exception(errors[i]);
    program_ms_.emplace_back(list[i], ms[i]);
    Stage s = list[i];
    std::vector<cl::Kernel> ks;
    programs[i].createKernels(&ks);
    for (cl::Kernel& k : ks) {
      std::string name = k.getInfo<CL_KERNEL_FUNCTION_NAME>();
      name = name.c_str();  // some implementations count the terminating NUL in the name's length
      for (size_t j = 0; j < kNumKernels; ++j)
        if (name == kKernelInfo[j].name && kKernelInfo[j].stage == s) {
          kernels_[j] = k;
          num_args_[j] = k.getInfo<CL_KERNEL_NUM_ARGS>();
          max_group_[j] = k.getWorkGroupInfo<CL_KERNEL_WORK_GROUP_SIZE>(cl.device.device);
          preferred_multiple_[j] = k.getWorkGroupInfo<CL_KERNEL_PREFERRED_WORK_GROUP_SIZE_MULTIPLE>(cl.device.device);
        }
    }
  }
  build_ms_ = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

cl::Kernel& Kernels::kernel(Kernel k) {
  cl::Kernel& kernel = kernels_[size_t(k)];
  if (!kernel())
    throw RuntimeError(std::string("kernel ") + kernel_name(k) + " is not in this build of kernels/" +
                       stage_name(kernel_stage(k)) + ".cl (options '" + kernel_build_options(variant_) + "') on '" +
                       cl_.device.name + "'");
  return kernel;
}

void Kernels::check_bound(Kernel k, cl_uint bound) {
  if (bound == num_args_[size_t(k)]) return;
  throw RuntimeError(std::string("kernel ") + kernel_name(k) + " takes " + std::to_string(num_args_[size_t(k)]) +
                     " arguments on '" + cl_.device.name + "', and its parameter list (kernels/stages.h) binds " +
                     std::to_string(bound));
}

void Kernels::set_work_groups(size_t items, size_t packets, bool simt) {
  item_group_ = std::max<size_t>(1, items);
  packet_group_ = std::max<size_t>(1, packets);
  simt_ = simt;
}

size_t Kernels::local_size(Kernel k) const {
  int shape = kernel_shape(k);
  if (shape != LAUNCH_ITEMS && shape != LAUNCH_PACKETS) return SCAN_GROUP;
  size_t local = shape == LAUNCH_ITEMS ? item_group_ : packet_group_;
  size_t j = size_t(k), multiple = preferred_multiple_[j];
  if (simt_ && multiple > 1) local = round_up(local, multiple);
  size_t most = max_group_[j] ? max_group_[j] : local;
  if (local > most) local = simt_ && multiple > 1 && most >= multiple ? most / multiple * multiple : most;
  return std::max<size_t>(1, local);
}

cl::Event Kernels::enqueue(Kernel k, size_t n) {
  size_t global = 0, local = 0;
  switch (kernel_shape(k)) {
    case LAUNCH_ITEMS:
    case LAUNCH_PACKETS:
      local = local_size(k), global = round_up(n, local);
      break;
    case LAUNCH_TILES:
      local = SCAN_GROUP, global = n * SCAN_GROUP;
      break;
    default:
      local = global = SCAN_GROUP;
      break;  // LAUNCH_GROUP
  }
  cl_.doing = std::string("launching kernel ") + kernel_name(k);
  cl::Event ev;
  cl_.queue.enqueueNDRangeKernel(kernels_[size_t(k)], cl::NullRange, cl::NDRange(global), cl::NDRange(local), nullptr,
                                 &ev);
  events_.emplace_back(kernel_stage(k), ev);
  if (sync_launches()) {
    std::fprintf(stderr, "raytree: launched %s (%zu x %zu)\n", kernel_name(k), global, local);
    cl_.queue.finish();
    std::fprintf(stderr, "raytree: finished %s\n", kernel_name(k));
  }
  return ev;
}

std::vector<std::pair<Stage, double>> Kernels::collect_times() {
  cl_.doing = "reading kernel profiling events";
  cl_.queue.finish();
  std::vector<std::pair<Stage, double>> times;
  for (auto& [stage, ev] : events_) {
    cl_ulong start = ev.getProfilingInfo<CL_PROFILING_COMMAND_START>();
    cl_ulong end = ev.getProfilingInfo<CL_PROFILING_COMMAND_END>();
    times.emplace_back(stage, double(end - start) * 1e-6);
  }
  events_.clear();
  return times;
}

void Kernels::collect_times(RenderStats& stats) {
  for (auto& [stage, ms] : collect_times()) stats.add_stage(stage_name(stage), ms);
}

}  // namespace raytree
