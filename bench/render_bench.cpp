// render_bench.cpp: render time of the OpenCL wavefront against the Embree path on the same scene, same
// resolution, in one run, printed as a ratio. The time is the render loop (RenderStats::render_ms: rays,
// shading, accumulation and read-back), after one warm-up render that also compiles the kernels; scene
// loading, BVH build and context creation are reported by `raytree render --stats` instead.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <map>

#include "embree/render_embree.h"
#include "opencl/render_opencl.h"
#include "render/render.h"

using namespace raytree;

namespace {

const char* kScenes[] = {"whitted.json", "cornell.json", "teapot.json"};

void bm_render(benchmark::State& state, std::string scene_file, std::string backend) {
  Scene scene = load_scene(std::string(RAYTREE_SCENES) + "/" + scene_file);
  RenderOptions o;
  o.width = 512;
  o.height = 384;
  auto render = [&](RenderStats* st) {
    return backend == "opencl" ? render_opencl(scene, o, st) : render_embree(scene, o, st);
  };
  RenderStats warm;
  render(&warm);
  unsigned long long rays = 0;
  for (auto _ : state) {
    RenderStats st;
    render(&st);
    state.SetIterationTime(st.render_ms * 1e-3);
    rays = st.primary_rays + st.shadow_rays;
  }
  state.counters["Mrays/s"] = benchmark::Counter(double(rays) * 1e-6, benchmark::Counter::kIsIterationInvariantRate);
  state.SetLabel(warm.device);
}

// Prints the usual table, then the OpenCL/Embree ratio of median times for each scene.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& r : runs)
      if (r.aggregate_name == "median") medians_[r.run_name.function_name] = r.GetAdjustedRealTime();
  }
  void Finalize() override {
    ConsoleReporter::Finalize();
    std::printf("\nOpenCL / Embree render time (median; > 1 means OpenCL is slower):\n");
    for (const char* s : kScenes) {
      auto cl = medians_.find(std::string("render/") + s + "/opencl");
      auto em = medians_.find(std::string("render/") + s + "/embree");
      if (cl != medians_.end() && em != medians_.end()) std::printf("  %-14s %.2f\n", s, cl->second / em->second);
    }
  }

 private:
  std::map<std::string, double> medians_;
};

}  // namespace

int main(int argc, char** argv) {
  for (const char* s : kScenes)
    for (const char* b : {"opencl", "embree"})
      benchmark::RegisterBenchmark((std::string("render/") + s + "/" + b).c_str(), bm_render, s, b)
          ->UseManualTime()
          ->Unit(benchmark::kMillisecond)
          ->Repetitions(5)
          ->ReportAggregatesOnly(true);
  benchmark::Initialize(&argc, argv);
  RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
}
