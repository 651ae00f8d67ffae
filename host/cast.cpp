// cast.cpp: see cast.h.
#include "cast.h"

#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <tbb/parallel_for.h>
#include <unistd.h>

#include "../kernels/bvh2.h"
#include "atomic_file.h"
#include "device_scene.h"
#include "embree_scene.h"
#include "errors.h"
#include "run_limits.h"
#include "program_loader.h"

namespace raytree {
namespace {

constexpr size_t kGroupSize = 64;

std::vector<Hit> cast_opencl(const Scene& scene, const std::vector<Ray>& rays, const CastOptions& o, CastStats& st) {
  RayCaster caster(scene, o);
  st.device = caster.describe();
  return caster.cast(rays, o.any_hit, &st);
}

std::vector<Hit> cast_embree(const Scene& scene, const std::vector<Ray>& rays, const CastOptions& o, CastStats& st) {
  st.device = std::string("Embree " RTC_VERSION_STRING " on the host CPU (TBB, robust mode") +
              (o.embree_watertight ? ", raytree's watertight triangles)" : ")");
  EmbreeDevice device;
  EmbreeScene rtc(device, scene, o.embree_watertight);
  std::vector<Hit> hits(rays.size());
  auto t0 = std::chrono::steady_clock::now();
  tbb::parallel_for(size_t(0), rays.size(), [&](size_t i) {
    if (!o.any_hit) {
      hits[i] = rtc.intersect_closest(rays[i]);
    } else {
      hits[i] = Hit{rays[i].dir.w, PRIM_NONE, 0.0f, 0.0f};
      if (rtc.occluded(rays[i])) hits[i].prim = 0;
    }
  });
  st.kernel_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  device.check("casting rays");
  return hits;
}

// Parses one number of a ray line; nan, inf, -inf and denormals are valid.
bool parse_number(const char*& p, float& out) {
  while (*p == ' ' || *p == '\t' || *p == '\r') ++p;
  if (!*p) return false;
  char* end = nullptr;
  errno = 0;
  out = std::strtof(p, &end);
  if (end == p) return false;
  p = end;
  return *p == 0 || *p == ' ' || *p == '\t' || *p == '\r';
}

std::vector<Ray> read_text_rays(const std::string& path) {
  check_input_file(path);
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open the rays file");
  std::vector<Ray> rays;
  std::string line;
  for (int line_no = 1; std::getline(in, line); ++line_no) {
    size_t hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    float v[8];
    int n = 0;
    const char* p = line.c_str();
    while (n < 8 && parse_number(p, v[n])) ++n;
    while (*p == ' ' || *p == '\t' || *p == '\r') ++p;
    if (n == 0 && *p == 0) continue;  // blank or comment
    if (*p != 0 || (n != 6 && n != 8))
      throw InputError(path + ":" + std::to_string(line_no) + ": expected 'ox oy oz dx dy dz [tmin tmax]' (6 or 8 numbers)");
    if (n == 6) v[6] = 0.0f, v[7] = INFINITY;
    rays.push_back(Ray{make_float4(v[0], v[1], v[2], v[6]), make_float4(v[3], v[4], v[5], v[7])});
  }
  return rays;
}

std::vector<Ray> read_binary_rays(const std::string& path) {
  check_input_file(path);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open the rays file");
  std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (bytes.size() % 32 != 0)
    throw InputError(path + ": " + std::to_string(bytes.size()) + " bytes is not a whole number of rays (32 bytes each)");
  std::vector<Ray> rays(bytes.size() / 32);
  for (size_t i = 0; i < rays.size(); ++i) {
    float v[8];
    for (int k = 0; k < 8; ++k) {
      uint32_t u = 0;
      for (int b = 0; b < 4; ++b) u |= uint32_t((unsigned char)bytes[32 * i + 4 * size_t(k) + size_t(b)]) << (8 * b);
      std::memcpy(&v[k], &u, 4);
    }
    rays[i] = Ray{make_float4(v[0], v[1], v[2], v[6]), make_float4(v[3], v[4], v[5], v[7])};
  }
  return rays;
}

}  // namespace

RayCaster::RayCaster(const Scene& scene, const CastOptions& o)
    : cl_(o.device), double_precision_(o.double_precision), naive_(o.naive_intersection) {
  try {
    if (o.double_precision) require_fp64(cl_.device, "--precision double");
    std::string options = std::string(o.double_precision ? "-DRT_DOUBLE " : "") + (o.naive_intersection ? "-DRT_NAIVE_INTERSECT" : "");
    ProgramLoader loader(cl_.context, cl_.device, o.kernel_cache, options);
    cl_.doing = "building kernels/cast_rays.cl";
    kernel_ = cl::Kernel(loader.load("cast_rays.cl"), "cast_rays");
    geometry_ = upload_geometry(cl_, scene, o.bvh_quality);
  } catch (const cl::Error& e) {
    cl_.fail(e);
  }
}

std::string RayCaster::describe() const {
  return cl_.describe() + (double_precision_ ? ", float64" : ", float32") + (naive_ ? ", naive intersection" : "");
}

std::vector<Hit> RayCaster::cast(const std::vector<Ray>& rays, bool any_hit, CastStats* stats) {
  CastStats local;
  CastStats& st = stats ? *stats : local;
  st.device = describe();
  auto t0 = std::chrono::steady_clock::now();
  try {
    std::vector<Hit> hits = cast_all(rays, any_hit, st);
    st.total_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    return hits;
  } catch (const cl::Error& e) {
    cl_.fail(e);
  }
}

std::vector<Hit> RayCaster::cast_all(const std::vector<Ray>& rays, bool any_hit, CastStats& st) {
  std::vector<Hit> hits(rays.size());
  st.kernel_ms = 0.0;
  if (rays.empty()) return hits;
  cl::Buffer ray_buf = upload_buffer(cl_, rays, "rays");
  cl::Buffer hit_buf(cl_.context, CL_MEM_WRITE_ONLY, rays.size() * sizeof(Hit));
  kernel_.setArg(0, uint(rays.size()));
  kernel_.setArg(1, uint(any_hit ? 1 : 0));
  kernel_.setArg(2, ray_buf);
  kernel_.setArg(3, hit_buf);
  geometry_.set_args(kernel_, 4);
  cl_.doing = "launching kernel cast_rays";
  size_t global = (rays.size() + kGroupSize - 1) / kGroupSize * kGroupSize;
  cl::Event ev;
  cl_.queue.enqueueNDRangeKernel(kernel_, cl::NullRange, cl::NDRange(global), cl::NDRange(kGroupSize), nullptr, &ev);
  cl_.doing = "reading back the hits";
  cl_.queue.enqueueReadBuffer(hit_buf, CL_TRUE, 0, hits.size() * sizeof(Hit), hits.data());
  st.kernel_ms = double(ev.getProfilingInfo<CL_PROFILING_COMMAND_END>() - ev.getProfilingInfo<CL_PROFILING_COMMAND_START>()) * 1e-6;
  return hits;
}

std::vector<Hit> cast_rays(const Scene& scene, const std::vector<Ray>& rays, const CastOptions& options, CastStats* stats) {
  CastStats local;
  CastStats& st = stats ? *stats : local;
  auto t0 = std::chrono::steady_clock::now();
  std::vector<Hit> hits = options.backend == "embree" ? cast_embree(scene, rays, options, st) : cast_opencl(scene, rays, options, st);
  st.total_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return hits;
}

std::vector<Ray> read_rays(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  return ext == ".bin" ? read_binary_rays(path) : read_text_rays(path);
}

uint prim_id(const Scene& scene, uint ref) {
  uint kind = ref >> PRIM_KIND_SHIFT, index = ref & PRIM_INDEX_MASK;
  if (kind == PRIM_TRIANGLE) return index;
  if (kind == PRIM_SPHERE) return uint(scene.triangles.size()) + index;
  if (kind == PRIM_SDF) return uint(scene.triangles.size() + scene.spheres.size() + scene.planes.size()) + index;
  return uint(scene.triangles.size() + scene.spheres.size()) + index;
}

void write_hits(const std::string& path, const Scene& scene, const std::vector<Hit>& hits, bool any_hit) {
  std::string text;
  text.reserve(hits.size() * 40);
  char buf[160];
  for (const Hit& h : hits) {
    if (any_hit) {
      text += h.prim == PRIM_NONE ? "0\n" : "1\n";
    } else if (h.prim == PRIM_NONE) {
      text += "miss\n";
    } else {
      std::snprintf(buf, sizeof buf, "%.9g %u %u %.9g %.9g\n", double(h.t), prim_id(scene, h.prim), prim_owner(scene, h.prim).object,
                    double(h.u), double(h.v));
      text += buf;
    }
  }
  write_file_atomically(path, text, "the hits file");
}

}  // namespace raytree
