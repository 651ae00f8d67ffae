// bench_variants.cpp: see bench_variants.h.
#include "app/bench_variants.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ostream>

#include "opencl/render_opencl.h"
#include "scene/scene_features.h"

namespace raytree {
namespace {

double median_render_ms(const Scene& s, const RenderOptions& o, int runs) {
  std::vector<double> ms;
  for (int run = 0; run <= runs; ++run) {  // the first is the warm-up
    RenderStats st;
    render_opencl(s, o, &st);
    if (run > 0) ms.push_back(st.render_ms);
  }
  std::sort(ms.begin(), ms.end());
  return ms[(ms.size() - 1) / 2];
}

// The programs' build (or cache load) time and the whole time of a render of 8x8 pixels, in a fresh session.
std::pair<double, double> build_and_first_launch_ms(const Scene& s, RenderOptions o) {
  o.width = o.height = 8;
  RenderStats st;
  auto t0 = std::chrono::steady_clock::now();
  render_opencl(s, o, &st);
  return {st.kernel_build_ms, std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count()};
}

void time_builds(const Scene& s, RenderOptions o, VariantTimes& t) {
  o.kernel_cache = false;
  o.extra_build_options =
      "-DRT_COLD_BUILD_NONCE=" + std::to_string(std::chrono::steady_clock::now().time_since_epoch().count());
  t.cold_build_ms = build_and_first_launch_ms(s, o).first;
  o.kernel_cache = true;
  o.extra_build_options.clear();
  build_and_first_launch_ms(s, o);  // fills the cache
  std::tie(t.cached_build_ms, t.cached_first_launch_ms) = build_and_first_launch_ms(s, o);
}

}  // namespace

VariantResult bench_variants(const Scene& scene, const RenderOptions& ro, int runs, double specialized_ms) {
  VariantResult v;
  v.features = scene_features(scene, render_constants(scene, ro));
  v.specialized.render_ms = specialized_ms;
  RenderOptions generic = ro;
  generic.generic_kernels = true;
  v.generic.render_ms = median_render_ms(scene, generic, runs);
  time_builds(scene, ro, v.specialized);
  time_builds(scene, generic, v.generic);
  return v;
}

nlohmann::json variants_json(const VariantResult& v) {
  auto times = [](const VariantTimes& t) {
    return nlohmann::json{{"render_ms", t.render_ms},
                          {"cold_build_ms", t.cold_build_ms},
                          {"cached_build_ms", t.cached_build_ms},
                          {"cached_first_launch_ms", t.cached_first_launch_ms}};
  };
  return {{"variant", feature_build_option(v.features)},
          {"features", feature_bit_names(v.features)},
          {"specialized", times(v.specialized)},
          {"generic", times(v.generic)},
          {"speedup", v.specialized.render_ms > 0.0 ? nlohmann::json(v.generic.render_ms / v.specialized.render_ms)
                                                    : nlohmann::json(nullptr)}};
}

void print_variants_table(std::ostream& out, const std::vector<std::pair<std::string, VariantResult>>& results,
                          int runs) {
  out << "\nKernel variants: render ms (median of " << runs
      << "), specialized (only the scene's features) and generic\n"
         "(every feature); programs built cold, loaded from the binary cache, and a whole 8x8 render with cached "
         "programs.\n";
  char line[256];
  std::snprintf(line, sizeof line, "%-22s %10s %10s %6s %11s %11s %11s %11s\n", "scene", "spec ms", "gen ms", "gen/sp",
                "cold spec", "cold gen", "cached", "first 8x8");
  out << line;
  for (const auto& [name, v] : results) {
    std::snprintf(line, sizeof line, "%-22s %10.1f %10.1f %6.2f %11.0f %11.0f %11.1f %11.1f\n", name.c_str(),
                  v.specialized.render_ms, v.generic.render_ms,
                  v.specialized.render_ms > 0.0 ? v.generic.render_ms / v.specialized.render_ms : 0.0,
                  v.specialized.cold_build_ms, v.generic.cold_build_ms, v.specialized.cached_build_ms,
                  v.specialized.cached_first_launch_ms);
    out << line;
  }
}

}  // namespace raytree
