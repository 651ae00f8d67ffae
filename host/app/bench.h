// bench.h: `raytree bench`: how fast the OpenCL kernels find hits compared with Embree, on the rays of a real
// render. For each scene, one Embree render records its rays by kind (primary, shadow, reflection,
// refraction; render.h: RayRecorder); each kind is then replayed through the cast_rays kernel (closest hit,
// any hit for shadow rays; the kernel's own time from event profiling), through Embree one ray at a time
// (rtcIntersect1 / rtcOccluded1 over all cores with TBB), and for primary and shadow rays through Embree in
// coherent 4x4-tile packets (rtcIntersect16 / rtcOccluded16). Planes are part of every query on every path.
// Each figure is the median of `runs` runs after one warm-up. The hits of both sides are compared.
// Also timed: the BVH build, flatten and upload, Embree's scene build, and whole renders on both backends.
#pragma once

#include <iosfwd>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "bvh/bvh_build.h"
#include "scene/scene.h"

namespace raytree {

class RayCaster;

struct BenchOptions {
  std::vector<std::string> scenes;  // empty: default_bench_scenes()
  int width = 512, height = 512;
  std::string device;  // OpenCL device selector
  int runs = 5;        // timed runs after the warm-up; the median is reported
  bool kernel_cache = true;
  // The OpenCL BVH's quality. Medium is what Embree's rtcCommitScene builds for the Embree path: with
  // RTC_SCENE_FLAG_ROBUST (which the path needs) Embree 3 takes its binned-SAH builder without spatial splits
  // whatever the scene's build quality (measured on the dragon: a robust commit at high takes what one at medium
  // does, 205-315 ms, against 816-977 ms without the flag), so medium compares like with like.
  BuildQuality bvh_quality = BuildQuality::medium;
  std::string json_path;  // if set, where the document below is written (checked before any work)
};

// The default scenes that exist: the large ones under ../shared/scenes (looked for relative to the current
// directory, then to the source tree) and scenes/whitted.json. Says on `log` which are missing.
std::vector<std::string> default_bench_scenes(std::ostream& log);

// Benchmarks every scene (the default ones if none are given), printing tables to `out` and progress and
// skipped scenes (those that fail to load) to `log`. Returns the document `--json` writes (to json_path):
// {"device", "driver", "commit", "scenes": {FILE_NAME: {"primary", "shadow", "reflection", "refraction",
// "build", "render"}}} (README.md, "Benchmarks", says what each figure is).
nlohmann::json run_bench(const BenchOptions& options, std::ostream& out, std::ostream& log);

// What the float64 kernels say of rays on which OpenCL (float32) and Embree disagree: whose answer they give on
// each ray (bench.cpp same_hit), and on how many their own answer changes when the ray moves by one ulp in one of
// its six components (origin or direction, either way): a decision finer than the ray itself, which no float32
// test can be relied on to take the same way.
struct MismatchVerdict {
  size_t rays = 0;                             // the mismatching rays judged
  size_t opencl = 0, embree = 0, neither = 0;  // rays whose float64 answer is OpenCL's, Embree's, neither's
  size_t within_one_ulp = 0;                   // rays whose float64 answer changes within one ulp of the ray
};

// Judges rays[i], on which OpenCL found opencl[i] and Embree embree[i], with `float64` (a RayCaster with
// CastOptions::double_precision) in one cast of 13 rays per ray.
MismatchVerdict judge_mismatches(RayCaster& float64, const std::vector<Ray>& rays, const std::vector<Hit>& opencl,
                                 const std::vector<Hit>& embree, bool any_hit);

// Writes the document to `path`, whole or not at all.
void write_bench_json(const std::string& path, const nlohmann::json& doc);

}  // namespace raytree
