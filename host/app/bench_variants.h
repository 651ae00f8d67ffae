// bench_variants.h: the kernel-variant part of `raytree bench` (issue "model only what a scene needs"): the
// scene's specialized kernels against the generic variant on the same render (median render times), and the
// programs' build times: cold (a nonce in the build options misses raytree's binary cache and PoCL's own),
// from raytree's binary cache, and the first render of a tiny image with cached programs, in a fresh session.
#pragma once

#include <iosfwd>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "render/render.h"

namespace raytree {

struct VariantTimes {
  double render_ms = 0.0;               // median render time (RenderStats::render_ms)
  double cold_build_ms = 0.0;           // building every stage's program from source
  double cached_build_ms = 0.0;         // loading them from the binary cache
  double cached_first_launch_ms = 0.0;  // a whole 8x8 render with cached programs: session, upload, first launches
};

struct VariantResult {
  uint features = 0;  // the specialized variant's FEATURE_* mask
  VariantTimes specialized, generic;
};

// `specialized_ms` is the median of the specialized renders the bench has already timed with `ro`.
VariantResult bench_variants(const Scene& scene, const RenderOptions& ro, int runs, double specialized_ms);

nlohmann::json variants_json(const VariantResult& v);

void print_variants_table(std::ostream& out, const std::vector<std::pair<std::string, VariantResult>>& results,
                          int runs);

}  // namespace raytree
