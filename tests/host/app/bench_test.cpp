// bench_test.cpp: the `raytree bench` machinery (host/app/bench.h) on a small scene, and the ray recorder it
// replays (render.h: RayRecorder). No timing is asserted: only that every figure is there, that the two
// sides agree on every primary ray, and that the recording holds each ray of the render once.
#include <gtest/gtest.h>
#include <algorithm>

#include <unistd.h>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "app/bench.h"
#include "embree/render_embree.h"
#include "kernels/camera.h"
#include "opencl/ray_caster.h"
#include "render/render.h"
#include "test_util.h"

namespace {

using namespace raytree;
using nlohmann::json;

std::string whitted() { return std::string(RAYTREE_SCENES) + "/whitted.json"; }

std::set<std::string> keys_of(const json& j) {
  std::set<std::string> k;
  for (auto it = j.begin(); it != j.end(); ++it) k.insert(it.key());
  return k;
}

TEST(Bench, WhittedAt32x32HasEveryFigure) {
  std::filesystem::path file =
      std::filesystem::temp_directory_path() / ("raytree-bench-test-" + std::to_string(::getpid()) + ".json");
  BenchOptions o;
  o.scenes = {whitted()};
  o.width = o.height = 32;
  o.runs = 1;
  o.json_path = file.string();
  std::ostringstream out, log;
  json doc = run_bench(o, out, log);
  json written = json::parse(std::ifstream(file));
  std::filesystem::remove(file);
  EXPECT_EQ(written, doc);

  EXPECT_EQ(keys_of(doc), (std::set<std::string>{"device", "driver", "commit", "scenes"}));
  for (const char* k : {"device", "driver", "commit"}) EXPECT_FALSE(doc[k].get<std::string>().empty()) << k;
  ASSERT_TRUE(doc["scenes"].contains("whitted.json")) << doc.dump(2);
  const json& s = doc["scenes"]["whitted.json"];
  EXPECT_EQ(keys_of(s),
            (std::set<std::string>{"primary", "shadow", "reflection", "refraction", "build", "render", "variants"}));

  const std::set<std::string> packet_kind = {"opencl_mrays",     "embree1_mrays",  "ratio_vs_embree1",  "mismatches",
                                             "mismatch_referee", "embree16_mrays", "ratio_vs_embree16", "rays"};
  const std::set<std::string> single_kind = {"opencl_mrays", "embree1_mrays",    "ratio_vs_embree1",
                                             "mismatches",   "mismatch_referee", "rays"};
  for (const char* kind : {"primary", "shadow", "reflection", "refraction"}) {
    const json& k = s[kind];
    bool packets = std::string(kind) == "primary" || std::string(kind) == "shadow";
    EXPECT_EQ(keys_of(k), packets ? packet_kind : single_kind) << kind;
    EXPECT_GT(k["rays"].get<size_t>(), 0u) << kind;  // the Whitted scene has rays of every kind
    EXPECT_GT(k["opencl_mrays"].get<double>(), 0.0) << kind;
    EXPECT_GT(k["embree1_mrays"].get<double>(), 0.0) << kind;
    if (packets) {
      EXPECT_GT(k["embree16_mrays"].get<double>(), 0.0) << kind;
    }
  }
  EXPECT_EQ(s["primary"]["rays"].get<size_t>(), 32u * 32u);
  EXPECT_EQ(s["primary"]["mismatches"].get<double>(), 0.0) << log.str();
  EXPECT_TRUE(s["primary"]["mismatch_referee"].is_null());  // nothing to judge
  EXPECT_GT(s["build"]["embree_commit_ms"].get<double>(), 0.0);
  EXPECT_EQ(s["build"]["spheres"].get<size_t>(), 2u);
  EXPECT_GT(s["render"]["opencl_ms"].get<double>(), 0.0);
  EXPECT_GT(s["render"]["embree_ms"].get<double>(), 0.0);
  EXPECT_NE(out.str().find("Ray replay"), std::string::npos) << out.str();

  const json& v = s["variants"];
  EXPECT_EQ(v["variant"].get<std::string>().rfind("-DRT_FEATURES=", 0), 0u) << v.dump();
  std::vector<std::string> bits = v["features"];
  for (const char* f : {"spheres", "planes", "reflection", "refraction"})
    EXPECT_NE(std::find(bits.begin(), bits.end(), f), bits.end()) << f;
  EXPECT_EQ(std::find(bits.begin(), bits.end(), "triangles"), bits.end());  // the Whitted scene has no mesh
  for (const char* variant : {"specialized", "generic"})
    for (const char* t : {"render_ms", "cold_build_ms", "cached_build_ms", "cached_first_launch_ms"})
      EXPECT_GT(v[variant][t].get<double>(), 0.0) << variant << " " << t;
  EXPECT_GT(v["speedup"].get<double>(), 0.0);
  EXPECT_NE(out.str().find("Kernel variants"), std::string::npos) << out.str();
}

TEST(Bench, SkipsScenesThatDoNotLoad) {
  BenchOptions o;
  o.scenes = {"no-such-scene.obj.gz", whitted()};
  o.width = o.height = 8;
  o.runs = 1;
  std::ostringstream out, log;
  json doc = run_bench(o, out, log);
  EXPECT_EQ(doc["scenes"].size(), 1u);
  EXPECT_NE(log.str().find("skipping a scene that does not load: no-such-scene.obj.gz"), std::string::npos)
      << log.str();
}

// The float64 referee of `raytree bench`: on four rays with made-up OpenCL and Embree answers, whose answer its own
// is, and which ray's answer changes within one ulp (one along an edge of the triangle).
TEST(Bench, Float64JudgesMismatchesAndFindsDecisionsFinerThanTheRay) {
  Scene s;
  s.materials.push_back(test::matte({0.8f, 0.8f, 0.8f}, 0.0f, 1.0f));
  s.material_names.push_back("m");
  s.triangles.push_back(
      make_triangle(make_float4(0, 1, -1, 0), make_float4(1, 1, -1, 0), make_float4(0, 2, -1, 0), 0, 0));
  s.object_names.push_back("triangle");
  CastOptions o;
  o.double_precision = true;
  RayCaster probe(s, CastOptions{});
  if (!probe.device().fp64) GTEST_SKIP() << "skipped: cl_khr_fp64 missing on " << probe.device().name;
  RayCaster float64(s, o);
  auto ray = [](float x, float y) {
    Ray r;
    r.org = make_float4(x, y, 0, 0);
    r.dir = make_float4(0, 0, -1, INFINITY);
    return r;
  };
  Hit miss{INFINITY, PRIM_NONE, 0, 0}, at1{1.0f, 0u, 0, 0}, at2{2.0f, 0u, 0, 0};
  std::vector<Ray> rays = {ray(0.25f, 1.25f),  // inside: hit at t = 1
                           ray(0.25f, 1.25f),  // the same
                           ray(0.5f, 1.0f),    // on the edge y = 1: a hit, and a miss one ulp lower
                           ray(5.0f, 5.0f)};   // a miss
  std::vector<Hit> opencl = {at1, miss, at1, at1}, embree = {miss, at1, miss, at2};
  MismatchVerdict v = judge_mismatches(float64, rays, opencl, embree, false);
  EXPECT_EQ(v.rays, 4u);
  EXPECT_EQ(v.opencl, 2u);
  EXPECT_EQ(v.embree, 1u);
  EXPECT_EQ(v.neither, 1u);
  EXPECT_EQ(v.within_one_ulp, 1u);
  MismatchVerdict any = judge_mismatches(float64, rays, opencl, embree, true);
  EXPECT_EQ(any.opencl, 2u);  // any hit: only whether each side hit
  EXPECT_EQ(any.embree, 1u);
  EXPECT_EQ(any.neither, 1u);
  EXPECT_EQ(any.within_one_ulp, 1u);
}

RayRecorder record(const Scene& scene, const RenderOptions& o, RenderStats* stats) {
  RayRecorder rec;
  RenderOptions ro = o;
  ro.recorder = &rec;
  render_embree(scene, ro, stats);
  return rec;
}

bool same_rays(const std::vector<Ray>& a, const std::vector<Ray>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(Ray)) == 0);
}

TEST(RayRecorder, HoldsEveryRayOnceInPixelOrderRunAfterRun) {
  Scene scene = load_scene(whitted());
  RenderOptions o;
  o.width = 24, o.height = 16;
  RenderStats st;
  RayRecorder rec = record(scene, o, &st);
  EXPECT_EQ(rec.kind[RECORDED_PRIMARY].size(), st.primary_rays);
  EXPECT_EQ(rec.kind[RECORDED_SHADOW].size(), st.shadow_rays);
  EXPECT_EQ(rec.kind[RECORDED_REFLECTION].size(), st.reflection_rays);
  EXPECT_EQ(rec.kind[RECORDED_REFRACTION].size(), st.refraction_rays);
  EXPECT_EQ(rec.camera_shadow.size(), st.primary_rays * scene.lights.size());

  Camera cam = make_camera(scene.camera, o.width, o.height);
  for (int y = 0; y < o.height; ++y)
    for (int x = 0; x < o.width; ++x) {
      Ray want = camera_ray(cam, float(x) + 0.5f, float(y) + 0.5f);
      const Ray& got = rec.kind[RECORDED_PRIMARY][size_t(y * o.width + x)];
      ASSERT_EQ(std::memcmp(&want, &got, sizeof(Ray)), 0) << x << ", " << y;
    }

  RayRecorder again = record(scene, o, nullptr);
  for (int k = 0; k < NUM_RECORDED_KINDS; ++k) EXPECT_TRUE(same_rays(rec.kind[k], again.kind[k])) << k;
  EXPECT_TRUE(same_rays(rec.camera_shadow, again.camera_shadow));
}

}  // namespace
