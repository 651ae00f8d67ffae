// robustness_report.cpp: the numerical hard cases (tests/robustness_cases.h) on every backend: wrong
// answers, and the error of hit distances against the float64 OpenCL build; then what the robust choices
// cost: throughput of the robust and the naive (Moeller-Trumbore, plain slab) OpenCL kernels on the dragon,
// median of 5 kernel times. Usage: raytree_robustness [DRAGON.ply.gz]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "kernels/camera.h"
#include "query/cast.h"
#include "robustness_cases.h"

using namespace raytree;

namespace {

struct Variant {
  const char* name;
  CastOptions options;
};

std::vector<Variant> variants() {
  CastOptions f32, naive, f64, em, emw;
  naive.naive_intersection = true;
  f64.double_precision = true;
  em.backend = emw.backend = "embree";
  emw.embree_watertight = true;
  return {{"opencl-f32", f32},
          {"opencl-f32-naive", naive},
          {"opencl-f64", f64},
          {"embree", em},
          {"embree-watertight", emw}};
}

// Max and mean relative error of t against the reference, over rays both hit.
std::pair<double, double> t_error(const std::vector<Hit>& a, const std::vector<Hit>& ref) {
  double max = 0, sum = 0;
  size_t n = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    if (a[i].prim == PRIM_NONE || ref[i].prim == PRIM_NONE) continue;
    double e = std::fabs(double(a[i].t) - double(ref[i].t)) / std::fmax(1.0, std::fabs(double(ref[i].t)));
    max = std::fmax(max, e), sum += e, ++n;
  }
  return {max, n ? sum / double(n) : 0.0};
}

void report_cases() {
  std::printf("%-58s %-18s %10s %12s %12s\n", "case", "backend", "wrong", "max rel err", "mean rel err");
  for (robustness::Case& c : robustness::all_cases()) {
    std::ostringstream warn;
    drop_invalid_primitives(c.scene, warn);
    std::vector<std::vector<Hit>> results;
    std::vector<Variant> vs = variants();
    for (Variant& v : vs) {
      v.options.any_hit = c.any_hit;
      results.push_back(cast_rays(c.scene, c.rays, v.options));
    }
    for (size_t k = 0; k < vs.size(); ++k) {
      size_t wrong = c.failures(c.scene, c.rays, results[k]);
      auto [mx, mean] = c.any_hit ? std::pair{0.0, 0.0} : t_error(results[k], results[2]);
      std::printf("%-58s %-18s %10zu %12.3g %12.3g\n", c.name.c_str(), vs[k].name, wrong, mx, mean);
    }
  }
}

double median_kernel_ms(const Scene& s, const std::vector<Ray>& rays, CastOptions o, std::string* device) {
  std::vector<double> ms;
  for (int run = 0; run < 6; ++run) {
    CastStats st;
    cast_rays(s, rays, o, &st);
    if (run > 0) ms.push_back(st.kernel_ms);  // the first run is the warm-up
    *device = st.device;
  }
  std::sort(ms.begin(), ms.end());
  return ms[ms.size() / 2];
}

void report_throughput(const std::string& path) {
  if (!std::filesystem::exists(path)) {
    std::printf("\n%s not found: no throughput comparison\n", path.c_str());
    return;
  }
  Scene s = load_scene(path);
  std::ostringstream warn;
  drop_invalid_primitives(s, warn);
  const int w = 512, h = 512;
  Camera cam = make_camera(s.camera, w, h);
  std::vector<Ray> rays;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) rays.push_back(camera_ray(cam, float(x) + 0.5f, float(y) + 0.5f));
  std::printf("\nprimary rays on %s (%zu triangles), %dx%d, median of 5 kernel times:\n", path.c_str(),
              s.triangles.size(), w, h);
  for (const Variant& v : variants()) {
    if (v.options.double_precision) continue;
    std::string device;
    double ms = median_kernel_ms(s, rays, v.options, &device);
    std::printf("  %-18s %8.2f Mrays/s  (%s)\n", v.name, double(rays.size()) / (ms * 1e3), device.c_str());
  }
}

}  // namespace

int main(int argc, char** argv) {
  report_cases();
  report_throughput(argc > 1 ? argv[1] : "../shared/scenes/stanford_dragon/dragon_vrip.ply.gz");
}
