// device_profile.cpp: see device_profile.h. The rules, and why:
// - Traversal. A GPU (or accelerator) runs each work-item in one SIMT lane: 16 rays in float16 registers per lane
//   is the wrong shape there (register spills, uncoalesced 512-byte strides between lanes), so it traces one ray
//   per work-item. On a CPU the answer depends on the implementation's compiler: PoCL runs a work-item's float16
//   lanes as SIMD and wins with packets, Intel's runtime and rusticl vectorize across work-items and win with single
//   rays (README.md, "Devices"). No device property tells them apart, so CPUs measure both once.
// - Work-group sizes. One-item launches use 64 work-items on CPUs (measured best on PoCL and Intel's runtime: the
//   table of README.md, "Devices"), 128 on SIMT devices: a multiple of every warp or wavefront width (32, 64, and
//   Intel's 8, 16, 32) and small enough for a register-heavy traversal; Kernels rounds it up to each kernel's
//   preferred multiple and caps it at the kernel's largest work-group. Packet launches keep 8 packets per group.
// - Batch. At most 2^20 rays per chunk: four times what an H100 holds resident (132 SMs x 2048 threads), far more
//   than a CPU needs; RayQueues fits it to the device's memory.
// - Stack. The traversal stack is private (kernels/bvh.h): BVH_STACK_SIZE entries of a node reference and its
//   entry distance, bounded by the builder's depth limit, so it cannot overflow.
#include "opencl/device_profile.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>

#include <unistd.h>

#include "kernels/bvh.h"
#include "kernels/camera.h"
#include "opencl/kernels.h"
#include "opencl/program_loader.h"
#include "util/atomic_file.h"
#include "util/errors.h"

namespace fs = std::filesystem;

namespace raytree {
namespace {

constexpr int kCalibrationSize = 128;  // calibration rays: a 128 x 128 view
constexpr size_t kBatchRays = size_t(1) << 20;
// On a CPU a wave's step is faster where its rays, shadow rays and child slots stay near the caches from one stage
// to the next: on the 2-core development VM (2 x 2 MiB L2), 16 MiB steps took soft_shadows.json (24 shadow rays per
// hit) from 1411-1421 to 1081-1131 ms against whole 1M-ray chunks, and left the other scenes within their noise
// (bench/TRAVERSAL.md, round four).
constexpr size_t kCpuStepBytes = size_t(16) << 20;
// 3: the two traversals timed in turn, the fastest of kCalibrationRuns each (2 took the median of three of one, then
// of the other: on a VM whose speed drifted between them it chose single rays once in seven builds, and every whole
// render tried was then 23-50% slower than with packets; bench/TRAVERSAL.md, round five).
constexpr const char* kProfileVersion = "raytree device profile 3";
constexpr int kCalibrationRuns = 7;
// Single rays replace packets only when clearly faster: near a tie (PoCL, within the noise of a busy machine) the
// choice stays where it was, so it does not flip between runs of the calibration and images stay as they were.
constexpr double kSingleMargin = 1.2;

bool prefer_packets(double single_mrays, double packet_mrays) { return !(single_mrays > kSingleMargin * packet_mrays); }

double ms_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
}

uint64_t fnv1a(const std::string& s, uint64_t h = 1469598103934665603ull) {
  for (unsigned char c : s) h = (h ^ c) * 1099511628211ull;
  return h;
}

fs::path cache_dir() {
  const char* xdg = std::getenv("XDG_CACHE_HOME");
  const char* home = std::getenv("HOME");
  return (xdg && *xdg ? fs::path(xdg) : fs::path(home ? home : "/tmp") / ".cache") / "raytree";
}

// What a measurement found: the traversal and both rates.
struct Measured {
  bool packets = false;
  double single_mrays = 0.0, packet_mrays = 0.0;
  bool from_cache = false;
};

// One closest-hit cast of rays[0, n) through the caster's kernels, wall time in ms (some drivers, rusticl among
// them, report zero for event profiling).
double cast_ms(OpenClSession& cl, Kernels& k, const DeviceGeometry& g, const cl::Buffer& rays, const cl::Buffer& hits,
               size_t n, bool packets) {
  auto t0 = std::chrono::steady_clock::now();
  if (packets) {
    KernelArgs<Kernel::cast_rays_packet> a;
    a.count = uint(n), a.any_hit = 0, a.rays = rays, a.hits = hits, a.geometry = &g;
    k.launch(a, (n + PACKET_SIZE - 1) / PACKET_SIZE);
  } else {
    KernelArgs<Kernel::cast_rays> a;
    a.count = uint(n), a.any_hit = 0, a.rays = rays, a.hits = hits, a.geometry = &g;
    k.launch(a, n);
  }
  cl.doing = "waiting for the calibration casts";
  k.collect_times();  // waits for the launch
  return ms_since(t0);
}

double median_cast_ms(OpenClSession& cl, Kernels& k, const DeviceGeometry& g, const cl::Buffer& rays,
                      const cl::Buffer& hits, size_t n, bool packets, int runs) {
  std::vector<double> t;
  for (int r = 0; r < runs; ++r) t.push_back(cast_ms(cl, k, g, rays, hits, n, packets));
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

// The fastest of `runs` casts of rays[0, n) by each traversal, the two run in turn so that a machine whose speed
// drifts (a shared VM) slows both alike; noise only ever adds time, so the fastest run is each one's own speed.
void fastest_cast_ms(OpenClSession& cl, Kernels& k, const DeviceGeometry& g, const cl::Buffer& rays,
                     const cl::Buffer& hits, size_t n, int runs, double* single_ms, double* packet_ms) {
  *single_ms = *packet_ms = INFINITY;
  for (int r = 0; r < runs; ++r) {
    *single_ms = std::min(*single_ms, cast_ms(cl, k, g, rays, hits, n, false));
    *packet_ms = std::min(*packet_ms, cast_ms(cl, k, g, rays, hits, n, true));
  }
}

double mrays(size_t n, double ms) { return ms > 0.0 ? double(n) / (ms * 1e3) : 0.0; }

// Measures single rays against packets on the calibration mesh. A probe of 1/16 of the rays decides alone when
// one traversal is more than twice as fast (packets on rusticl are some hundred times slower: the probe keeps that
// to a fraction of a second); else the full set decides.
Measured measure_traversal(OpenClSession& cl, bool no_auto_vectorize) {
  KernelVariant v;  // the generic float32 build of kernels/cast_rays.cl, as `raytree cast`
  v.no_auto_vectorize = no_auto_vectorize;
  Kernels k(cl, v, true, {Stage::cast_rays});
  Scene scene = calibration_scene();
  DeviceGeometry g = upload_geometry(cl, scene, BuildQuality::medium);
  std::vector<Ray> rays = calibration_rays(kCalibrationSize, kCalibrationSize);
  cl::Buffer ray_buf = upload_buffer(cl, rays, "calibration rays");
  cl.doing = "allocating the calibration hits";
  cl::Buffer hit_buf(cl.context, CL_MEM_WRITE_ONLY, rays.size() * sizeof(Hit));
  size_t probe = rays.size() / 16;
  cl.doing = "measuring the traversal";
  cast_ms(cl, k, g, ray_buf, hit_buf, probe, false);  // warm-up: some drivers compile at the first launch
  cast_ms(cl, k, g, ray_buf, hit_buf, probe, true);
  double s, p;
  fastest_cast_ms(cl, k, g, ray_buf, hit_buf, probe, 3, &s, &p);
  size_t n = probe;
  if (p < 2.0 * s && s < 2.0 * p) {  // no clear answer from the probe
    fastest_cast_ms(cl, k, g, ray_buf, hit_buf, rays.size(), kCalibrationRuns, &s, &p);
    n = rays.size();
  }
  Measured m;
  m.single_mrays = mrays(n, s);
  m.packet_mrays = mrays(n, p);
  m.packets = prefer_packets(m.single_mrays, m.packet_mrays);
  return m;
}

std::string profile_key(OpenClSession& cl, bool no_auto_vectorize) {
  KernelVariant v;
  v.no_auto_vectorize = no_auto_vectorize;
  ProgramLoader loader(cl.context, cl.device, false, kernel_build_options(v));
  std::ostringstream key;
  key << kProfileVersion << '\n'
      << cl.device.platform_name << '\n'
      << cl.device.name << '\n'
      << cl.device.driver << '\n'
      << loader.options() << '\n'
      << loader.expand("cast_rays.cl");
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", (unsigned long long)fnv1a(key.str()));
  return hex;
}

bool read_cached(const fs::path& path, Measured& m) {
  std::ifstream in(path);
  std::string version;
  if (!std::getline(in, version) || version != kProfileVersion) return false;
  int packets = -1;
  in >> packets >> m.single_mrays >> m.packet_mrays;
  if (!in || (packets != 0 && packets != 1)) return false;
  m.packets = prefer_packets(m.single_mrays, m.packet_mrays);
  m.from_cache = true;
  return true;
}

void write_cached(const fs::path& path, const Measured& m) {
  std::error_code ec;
  fs::create_directories(path.parent_path(), ec);
  fs::path tmp = path;
  tmp += unique_temp_suffix();  // tasks of a farm share the cache folder across hosts
  {
    std::ofstream out(tmp);
    out << kProfileVersion << '\n' << int(m.packets) << ' ' << m.single_mrays << ' ' << m.packet_mrays << '\n';
    if (!out) return;  // an unwritable cache only costs a measurement next time
  }
  fs::rename(tmp, path, ec);
  if (ec) fs::remove(tmp, ec);
}

// The traversal measurement of a CPU device: this process's, else the cache's, else a new one.
Measured traversal_of(OpenClSession& cl, bool no_auto_vectorize) {
  static std::mutex mutex;
  static std::map<std::string, Measured> known;
  std::lock_guard<std::mutex> lock(mutex);
  std::string key = profile_key(cl, no_auto_vectorize);
  auto it = known.find(key);
  if (it != known.end()) return it->second;
  fs::path path = cache_dir() / ("profile-" + key + ".txt");
  Measured m;
  if (!read_cached(path, m)) {
    std::string doing = cl.doing;
    m = measure_traversal(cl, no_auto_vectorize);
    cl.doing = doing;
    write_cached(path, m);
  }
  return known[key] = m;
}

}  // namespace

Scene calibration_scene() {
  Scene s;
  s.path = "calibration mesh";
  s.materials.push_back(default_material());
  s.material_names.push_back("default");
  s.object_names.push_back("bumpy sphere");
  // A unit sphere with bumps, 128 x 64 segments (16,128 triangles): a closed, detailed surface that fills the view,
  // deep enough in BVH levels that traversal, not launch overhead, is measured.
  const int nu = 128, nv = 64;
  auto point = [&](int i, int j) {
    double u = 2.0 * M_PI * i / nu, v = M_PI * j / nv;
    double r = 1.0 + 0.05 * std::sin(7.0 * u) * std::sin(5.0 * v);
    return make_float4(float(r * std::sin(v) * std::cos(u)), float(r * std::cos(v)),
                       float(r * std::sin(v) * std::sin(u)), 0.0f);
  };
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i) {
      float4 a = point(i, j), b = point(i + 1, j), c = point(i + 1, j + 1), d = point(i, j + 1);
      if (j > 0) s.triangles.push_back(make_triangle(a, b, c, 0, 0));
      if (j < nv - 1) s.triangles.push_back(make_triangle(a, c, d, 0, 0));
    }
  s.camera.position = {0.0f, 0.0f, 3.0f};
  s.camera.look_at = {0.0f, 0.0f, 0.0f};
  s.camera.fov_deg = 45.0f;
  s.camera.width = s.camera.height = kCalibrationSize;
  return s;
}

std::vector<Ray> calibration_rays(int width, int height) {
  Scene s = calibration_scene();
  Camera cam = make_camera(s.camera, width, height);
  std::vector<Ray> rays;
  rays.reserve(size_t(width) * size_t(height));
  for (int ty = 0; ty < height; ty += 4)  // 4x4 pixel tiles, as a render orders camera rays for packets
    for (int tx = 0; tx < width; tx += 4)
      for (int y = ty; y < std::min(height, ty + 4); ++y)
        for (int x = tx; x < std::min(width, tx + 4); ++x) rays.push_back(camera_ray(cam, x + 0.5f, y + 0.5f));
  return rays;
}

DeviceProfile device_profile(OpenClSession& cl, const DeviceChoices& choices) {
  DeviceProfile p;
  const DeviceInfo& d = cl.device;
  bool simt = (d.type & (CL_DEVICE_TYPE_GPU | CL_DEVICE_TYPE_ACCELERATOR)) != 0;
  p.batch_rays = kBatchRays;
  p.step_bytes = simt ? 0 : kCpuStepBytes;  // a GPU needs the whole chunk in flight to fill its lanes
  p.gpu_shape = simt;
  // Intel's CPU runtime (2026.2) vectorizes the single-ray traversal across work-items wrongly: neighbouring rays
  // get each other's hits (README.md, "Devices"); its kernels are built not to be vectorized so.
  p.no_auto_vectorize = d.platform_name.find("Intel(R) OpenCL") != std::string::npos && !simt;
  if (choices.traversal != Traversal::profile) {
    p.packets = choices.traversal == Traversal::packets;
    p.traversal_from = "option";
  } else if (simt) {
    p.packets = false;
    p.traversal_from = "rule: " + d.type_name() + ", one ray per SIMT lane";
  } else {
    Measured m = traversal_of(cl, p.no_auto_vectorize);
    p.packets = m.packets;
    p.single_mrays = m.single_mrays;
    p.packet_mrays = m.packet_mrays;
    char why[160];
    std::snprintf(why, sizeof why, "%s: single %.2f, packets %.2f Mrays/s on the calibration mesh",
                  m.from_cache ? "cached measurement" : "measured", m.single_mrays, m.packet_mrays);
    p.traversal_from = why;
  }
  if (choices.work_group) {
    p.item_group = choices.work_group;
    p.group_from = "option";
  } else {
    p.item_group = simt ? 128 : 64;
    p.group_from = simt ? "rule: SIMT, a multiple of every warp width" : "rule: CPU";
  }
  p.item_group = std::max<size_t>(1, std::min(p.item_group, std::max<size_t>(1, d.max_work_group)));
  p.packet_group = std::min<size_t>(PACKET_GROUP_SIZE, std::max<size_t>(1, d.max_work_group));
  return p;
}

std::string known_driver_fault(const DeviceInfo& d, uint features, bool image_textures, bool packets) {
  if (d.platform_name != "rusticl") return "";
  int major = 0;
  if (std::sscanf(d.driver.c_str(), "%d", &major) != 1 || major >= 23) return "";
  std::vector<std::string> what;
  if (features & FEATURE_REFRACTION) what.push_back("refraction");
  if (image_textures) what.push_back("image textures");
  if (packets) what.push_back("packets (rays with NaN or infinite components)");
  if (what.empty()) return "";
  std::string list = what[0];
  for (size_t i = 1; i < what.size(); ++i) list += (i + 1 == what.size() ? " and " : ", ") + what[i];
  return "'" + d.name + "' (rusticl " + d.driver + ") gets " + list +
         " wrong (a known fault of Mesa's rusticl before 23: README.md, \"Devices\"); choose another device "
         "(raytree devices), or set RAYTREE_ALLOW_KNOWN_FAULTS=1 to run anyway";
}

bool known_fault_allowed() {
  const char* allow = std::getenv("RAYTREE_ALLOW_KNOWN_FAULTS");
  return allow && std::string(allow) == "1";
}

std::vector<std::string> DeviceProfile::lines() const {
  char stack[160];
  std::snprintf(stack, sizeof stack, "private, %d entries of a node reference and its entry distance (kernels/bvh.h)",
                BVH_STACK_SIZE);
  std::string group = "work-group: " + std::to_string(item_group) + " items (" + group_from +
                      (gpu_shape ? "; rounded up to each kernel's preferred multiple" : "") + "), " +
                      std::to_string(packet_group) + " packets";
  return {std::string("traversal: ") + (packets ? "packets of 16" : "single rays") + " (" + traversal_from + ")" +
              (no_auto_vectorize ? "; not vectorized across work-items (a fault of this compiler)" : ""),
          group,
          "batch: at most " + std::to_string(batch_rays) + " rays per chunk" +
              (step_bytes ? ", steps of at most " + std::to_string(step_bytes >> 20) + " MiB (rule: CPU caches)" : ""),
          std::string("stack: ") + stack};
}

std::string DeviceProfile::describe() const {
  std::string out;
  for (const std::string& l : lines()) out += (out.empty() ? "" : "; ") + l;
  return out;
}

std::vector<ProfileRun> measure_profile_choices(OpenClSession& cl, const Scene& scene, const std::vector<Ray>& rays,
                                                int runs) {
  std::vector<ProfileRun> out;
  KernelVariant v;
  v.no_auto_vectorize = device_profile(cl).no_auto_vectorize;
  Kernels k(cl, v, true, {Stage::cast_rays});
  DeviceGeometry g = upload_geometry(cl, scene, BuildQuality::high);
  cl::Buffer ray_buf = upload_buffer(cl, rays, "rays");
  cl.doing = "allocating the hits";
  cl::Buffer hit_buf(cl.context, CL_MEM_WRITE_ONLY, std::max<size_t>(1, rays.size()) * sizeof(Hit));
  size_t max_group = std::max<size_t>(1, cl.device.max_work_group);
  for (bool packets : {false, true}) {
    std::vector<size_t> groups =
        packets ? std::vector<size_t>{2, 4, 8, 16, 32} : std::vector<size_t>{16, 32, 64, 128, 256};
    for (size_t group : groups) {
      if (group > max_group) continue;
      if (packets)
        k.set_work_groups(64, group);
      else
        k.set_work_groups(group, PACKET_GROUP_SIZE);
      cl.doing = std::string("measuring ") + (packets ? "packets" : "single rays") + " in work-groups of " +
                 std::to_string(group);
      cast_ms(cl, k, g, ray_buf, hit_buf, rays.size(), packets);  // warm-up
      ProfileRun r;
      r.packets = packets;
      r.group = group;
      r.ms = median_cast_ms(cl, k, g, ray_buf, hit_buf, rays.size(), packets, runs);
      r.mrays = mrays(rays.size(), r.ms);
      out.push_back(r);
    }
  }
  return out;
}

}  // namespace raytree
