// kernels.h: the host side of kernels/stages.h, the one place that knows how raytree's kernels are built,
// bound and launched. Kernel and Stage name every kernel and program (no name strings elsewhere);
// KernelArgs<Kernel::K> has one field per parameter of kernel K, generated from K's parameter list, and
// Kernels::launch binds them in that list's order, so no argument can be bound out of place; the launch size
// comes from the kernel's shape. kernel_build_options is the build-option string of every kernel variant
// (render, cast and bench all build through it).
#pragma once

#include <array>
#include <initializer_list>
#include <string>
#include <utility>
#include <vector>

#include "kernels/stages.h"
#include "opencl/device_scene.h"

namespace raytree {

struct RenderStats;

#define RT_ENUM_STAGE_(name) name,
enum class Stage { RT_STAGES(RT_ENUM_STAGE_) };
#undef RT_ENUM_STAGE_
#define RT_ENUM_KERNEL_(name, stage, shape) name,
enum class Kernel { RT_KERNELS(RT_ENUM_KERNEL_) };
#undef RT_ENUM_KERNEL_
#define RT_COUNT_KERNEL_(name, stage, shape) +1
constexpr size_t kNumKernels = 0 RT_KERNELS(RT_COUNT_KERNEL_);
#undef RT_COUNT_KERNEL_

const char* stage_name(Stage s);    // its program is kernels/<name>.cl
const char* kernel_name(Kernel k);  // the kernel function's name
Stage kernel_stage(Kernel k);       // the program it is in
int kernel_shape(Kernel k);         // LAUNCH_* (kernels/stages.h)

// The parameter groups of kernels/stages.h (GROUP(G, n)), each bound by one host object: G_GROUP is its type.
using SCENE_GEOMETRY_GROUP = DeviceGeometry;
using SHADING_DATA_GROUP = DeviceShadingData;

// One field per parameter of kernel K, named as in its list: values as themselves, buffers as cl::Buffer (a
// default-constructed one binds a null pointer), groups as a pointer to the object that binds them.
template <Kernel K>
struct KernelArgs;
#define RT_ARG_VALUE_(T, n) T n{};
#define RT_ARG_BUFFER_(T, n) cl::Buffer n;
#define RT_ARG_GROUP_(G, n) const G##_GROUP* n = nullptr;
#define RT_KERNEL_ARGS_(name, stage, shape)                                                        \
  template <>                                                                                      \
  struct KernelArgs<Kernel::name> {                                                                \
    static constexpr Kernel kernel = Kernel::name;                                                 \
    name##_PARAMS(RT_ARG_VALUE_, RT_ARG_BUFFER_, RT_ARG_GROUP_) cl_uint bind(cl::Kernel& k) const; \
  };
RT_KERNELS(RT_KERNEL_ARGS_)
#undef RT_KERNEL_ARGS_
#undef RT_ARG_VALUE_
#undef RT_ARG_BUFFER_
#undef RT_ARG_GROUP_

// What distinguishes one build of the kernels from another.
struct KernelVariant {
  bool generic = true;  // every feature compiled in; else only `features` (-DRT_FEATURES, scene_features.h)
  uint features = FEATURE_ALL;
  bool double_precision = false;    // -DRT_DOUBLE: intersection and traversal in double (needs cl_khr_fp64)
  bool naive_intersection = false;  // -DRT_NAIVE_INTERSECT: Moeller-Trumbore and plain slabs (comparisons only)
  bool packets = true;              // build the packet kernels; false: -DRT_NO_PACKETS (single-ray devices)
  bool no_auto_vectorize = false;   // -DRT_NO_AUTO_VECTORIZE (kernels/stages.h: TRAVERSAL_KERNEL; Intel's CPU runtime)
  bool count_rays = false;          // -DRT_COUNT_RAYS: the stages keep the --stats counters (kernels/compat.h: COUNT)
  std::string extra;                // appended (benchmarks: a nonce that misses every cache)
  // Packet kernels exist only in float32 programs with the robust intersection (kernels/bvh_packet.h).
  bool has_packets() const { return packets && !double_precision && !naive_intersection; }
};

// The build options of a variant, after ProgramLoader's own (-cl-std=CL1.2).
std::string kernel_build_options(const KernelVariant& v);

// The programs of some stages for one variant on one device, their kernels, and their launches. Each launch's
// event is kept under its stage until collect_times.
class Kernels {
 public:
  Kernels(OpenClSession& cl, const KernelVariant& variant, bool use_cache, const std::vector<Stage>& stages);

  const KernelVariant& variant() const { return variant_; }
  double build_ms() const { return build_ms_; }  // wall time of building (or loading) every program
  // Each program's own build or load time in ms, in the order given (they are built concurrently).
  const std::vector<std::pair<Stage, double>>& program_build_ms() const { return program_ms_; }

  // Work-items per work-group of LAUNCH_ITEMS and LAUNCH_PACKETS launches (the device profile's; by default
  // STAGE_GROUP_SIZE and PACKET_GROUP_SIZE). simt: rounded up to each kernel's preferred work-group multiple.
  // Each is capped at the kernel's largest work-group on the device; LAUNCH_TILES and LAUNCH_GROUP kernels keep
  // SCAN_GROUP, which their local arrays are sized by.
  void set_work_groups(size_t items, size_t packets, bool simt = false);
  size_t local_size(Kernel k) const;

  // Binds `a` to its kernel and launches it over `n` units of its shape (LAUNCH_ITEMS: items; LAUNCH_PACKETS:
  // packets; LAUNCH_TILES: tiles; LAUNCH_GROUP: ignored); nothing when n is 0. Returns the launch's event.
  template <Kernel K>
  cl::Event launch(const KernelArgs<K>& a, size_t n) {
    if (n == 0) return cl::Event();
    cl::Kernel& k = kernel(K);
    cl_.doing = std::string("binding the arguments of kernel ") + kernel_name(K);
    check_bound(K, a.bind(k));
    return enqueue(K, n);
  }

  // Waits for the launches so far and gives each one's time (event profiling), in ms, under its stage; the
  // second form adds them to stats.
  std::vector<std::pair<Stage, double>> collect_times();
  void collect_times(RenderStats& stats);

 private:
  cl::Kernel& kernel(Kernel k);
  void check_bound(Kernel k, cl_uint bound);
  cl::Event enqueue(Kernel k, size_t n);

  OpenClSession& cl_;
  KernelVariant variant_;
  double build_ms_ = 0.0;
  std::vector<std::pair<Stage, double>> program_ms_;
  std::array<cl::Kernel, kNumKernels> kernels_;  // null where the program has no such kernel (packets)
  std::array<cl_uint, kNumKernels> num_args_{};
  std::array<size_t, kNumKernels> max_group_{}, preferred_multiple_{};
  size_t item_group_ = STAGE_GROUP_SIZE, packet_group_ = PACKET_GROUP_SIZE;
  bool simt_ = false;
  std::vector<std::pair<Stage, cl::Event>> events_;
};

}  // namespace raytree
