// bench.cpp: see bench.h. Each scene goes: record (one Embree render with a RayRecorder) -> replay each kind
// on OpenCL, Embree 1-wide and, for primary and shadow rays, Embree 16-wide -> compare hits -> time the
// builds -> time whole renders on both backends. Times are medians of BenchOptions::runs after a warm-up.
#include "app/bench.h"
#include "app/bench_variants.h"

#include "util/atomic_file.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <optional>
#include <ostream>

#include "embree/embree_scene.h"
#include "embree/render_embree.h"
#include "opencl/ray_caster.h"
#include "opencl/render_opencl.h"
#include "render/render.h"
#include "util/errors.h"

namespace raytree {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using nlohmann::json;

constexpr int kTile = 4, kLanes = kTile * kTile;
constexpr float kRelativeT = 1e-4f;  // closest hits on different primitives agree within this

const char* const kDefaultScenes[] = {"../shared/scenes/stanford_dragon/dragon_vrip.ply.gz",
                                      "../shared/scenes/sponza_dabrovic/sponza.obj.gz",
                                      "../shared/scenes/sibenik/sibenik.obj",
                                      "../shared/scenes/stanford_bunny/stanford-bunny.obj",
                                      "../shared/scenes/spd_haines/balls.nff",
                                      "scenes/whitted.json"};

double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

template <class F>
double wall_ms(F&& f) {
  auto t0 = Clock::now();
  f();
  return ms_since(t0);
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  size_t n = v.size();
  return n == 0 ? 0.0 : n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// One warm-up, then the median of `runs` runs; run() returns the time of one run in ms.
double median_ms(int runs, const std::function<double()>& run) {
  run();
  std::vector<double> t;
  for (int i = 0; i < runs; ++i) t.push_back(run());
  return median(t);
}

double mrays(size_t rays, double ms) { return ms > 0.0 ? double(rays) / (ms * 1e3) : 0.0; }

// ---- Rays in packets ----

// Rays in packets of 16 lanes, one packet per 4x4 pixel tile (and per light, for shadow rays). Lanes outside
// the image or without a ray (a dead shadow ray) are invalid.
struct Packets {
  std::vector<Ray> lanes;
  std::vector<int> valid;
  size_t count() const { return lanes.size() / kLanes; }
};

// by_pixel[p * per_pixel + j] is ray j of pixel p (dir.w < 0: none). Tiles go row by row; within a tile, for
// each j, the 16 pixels row by row.
Packets tile_packets(const std::vector<Ray>& by_pixel, size_t per_pixel, int w, int h) {
  Packets p;
  for (int ty = 0; ty < h; ty += kTile)
    for (int tx = 0; tx < w; tx += kTile)
      for (size_t j = 0; j < per_pixel; ++j)
        for (int k = 0; k < kLanes; ++k) {
          int x = tx + k % kTile, y = ty + k / kTile;
          bool inside = x < w && y < h;
          Ray r = inside ? by_pixel[(size_t(y) * size_t(w) + size_t(x)) * per_pixel + j] : Ray{};
          p.lanes.push_back(r);
          p.valid.push_back(inside && !ray_is_dead(r));
        }
  return p;
}

// The valid lanes' elements, in packet order.
template <class T>
std::vector<T> live(const Packets& p, const std::vector<T>& per_lane) {
  std::vector<T> out;
  for (size_t i = 0; i < per_lane.size(); ++i)
    if (p.valid[i]) out.push_back(per_lane[i]);
  return out;
}

// ---- The three ways of casting ----

// Embree one ray at a time over all cores; any_hit: rtcOccluded1, reported as prim 0 or PRIM_NONE.
void embree1(const EmbreeScene& rtc, const std::vector<Ray>& rays, bool any_hit, RTCIntersectContextFlags flags,
             std::vector<Hit>& hits) {
  tbb::parallel_for(tbb::blocked_range<size_t>(0, rays.size(), 256), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t i = r.begin(); i < r.end(); ++i) hits[i] = rtc.intersect(rays[i], any_hit, flags);
  });
}

// Embree 16 rays at a time (one packet per call, COHERENT) over all cores; hits per lane.
void embree16(const EmbreeScene& rtc, const Packets& p, bool any_hit, std::vector<Hit>& lane_hits) {
  tbb::parallel_for(tbb::blocked_range<size_t>(0, p.count(), 16), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t i = r.begin(); i < r.end(); ++i) {
      const int* valid = &p.valid[i * kLanes];
      const Ray* rays = &p.lanes[i * kLanes];
      Hit* hits = &lane_hits[i * kLanes];
      if (!any_hit) {
        rtc.intersect_closest16(valid, rays, hits);
        continue;
      }
      bool occluded[kLanes];
      rtc.occluded16(valid, rays, occluded);
      for (int k = 0; k < kLanes; ++k)
        if (valid[k]) hits[k] = occlusion_hit(rays[k], occluded[k]);
    }
  });
}

// ---- Comparing hits ----

bool same_hit(const Hit& a, const Hit& b, bool any_hit) {
  bool ha = a.prim != PRIM_NONE, hb = b.prim != PRIM_NONE;
  if (ha != hb) return false;
  if (!ha || any_hit || a.prim == b.prim) return true;
  return std::fabs(a.t - b.t) <= kRelativeT * std::max(std::fabs(a.t), std::fabs(b.t));
}

std::string describe_hit(const Hit& h) {
  if (h.prim == PRIM_NONE) return "miss";
  char buf[64];
  std::snprintf(buf, sizeof buf, "t %.9g prim %u:%u", double(h.t), prim_kind(h.prim), prim_index(h.prim));
  return buf;
}

// The rays on which a and b disagree; the first few go to `log`.
std::vector<size_t> find_mismatches(const std::vector<Ray>& rays, const std::vector<Hit>& a, const std::vector<Hit>& b,
                                    bool any_hit, const std::string& what, std::ostream& log) {
  std::vector<size_t> at;
  for (size_t i = 0; i < rays.size(); ++i) {
    if (same_hit(a[i], b[i], any_hit)) continue;
    at.push_back(i);
    if (at.size() <= 3) {
      const Ray& r = rays[i];
      char buf[200];
      std::snprintf(buf, sizeof buf, "(%.9g %.9g %.9g) dir (%.9g %.9g %.9g) t [%.9g, %.9g]", double(r.org.x),
                    double(r.org.y), double(r.org.z), double(r.dir.x), double(r.dir.y), double(r.dir.z),
                    double(r.org.w), double(r.dir.w));
      log << "bench: " << what << " mismatch on ray " << i << " " << buf << ": " << describe_hit(a[i]) << " vs "
          << describe_hit(b[i]) << "\n";
    }
  }
  return at;
}

// The ray with one of its six components (origin x, y, z, direction x, y, z: c / 2) one ulp up (c even) or down.
Ray moved_by_one_ulp(Ray r, int c) {
  float* v = c / 2 < 3 ? &r.org.x : &r.dir.x;
  float& x = v[(c / 2) % 3];
  x = std::nextafter(x, c % 2 ? -INFINITY : INFINITY);
  return r;
}

}  // namespace

MismatchVerdict judge_mismatches(RayCaster& float64, const std::vector<Ray>& rays, const std::vector<Hit>& opencl,
                                 const std::vector<Hit>& embree, bool any_hit) {
  constexpr int kMoves = 12;
  std::vector<Ray> cast;
  for (const Ray& r : rays) {
    cast.push_back(r);
    for (int c = 0; c < kMoves; ++c) cast.push_back(moved_by_one_ulp(r, c));
  }
  std::vector<Hit> hits = float64.cast(cast, any_hit);
  MismatchVerdict v;
  v.rays = rays.size();
  for (size_t i = 0; i < rays.size(); ++i) {
    const Hit* h = &hits[i * (kMoves + 1)];
    if (same_hit(h[0], opencl[i], any_hit))
      v.opencl++;
    else if (same_hit(h[0], embree[i], any_hit))
      v.embree++;
    else
      v.neither++;
    for (int c = 1; c <= kMoves; ++c)
      if (!same_hit(h[c], h[0], any_hit)) {
        v.within_one_ulp++;
        break;
      }
  }
  return v;
}

namespace {

// ---- Replaying one kind of ray ----

struct Replayers {
  RayCaster& caster;
  const EmbreeScene& embree;
  int runs;
  std::ostream& log;
  // The float64 kernels that judge mismatches (judge_mismatches): set up at the first mismatch of a scene, as
  // they build the BVH again; or why there are none.
  const Scene& scene;
  CastOptions options;
  std::optional<RayCaster> float64 = std::nullopt;
  std::string no_float64 = "";
};

// The float64 kernels' verdict on the rays `at` of `rays` (none if there are none); "skipped: ..." in *skipped
// where the device has no float64.
std::optional<MismatchVerdict> referee(Replayers& r, const std::vector<Ray>& rays, const std::vector<Hit>& opencl,
                                       const std::vector<Hit>& embree, bool any_hit, const std::vector<size_t>& at,
                                       std::string* skipped) {
  if (at.empty()) return std::nullopt;
  if (!r.float64 && r.no_float64.empty()) {
    if (!r.caster.device().fp64) {
      r.no_float64 = "skipped: '" + r.caster.device().name + "' has no cl_khr_fp64";
    } else {
      CastOptions d = r.options;
      d.double_precision = true;
      r.float64.emplace(r.scene, d);
    }
  }
  if (!r.float64) {
    *skipped = r.no_float64;
    return std::nullopt;
  }
  std::vector<Ray> sub;
  std::vector<Hit> a, b;
  for (size_t i : at) sub.push_back(rays[i]), a.push_back(opencl[i]), b.push_back(embree[i]);
  return judge_mismatches(*r.float64, sub, a, b, any_hit);
}

// coherent: the rays come in packets (4x4 tiles), traced as the device profile traces a render's coherent rays
// (cast_rays_packet, or one ray per work-item).
double opencl_ms(Replayers& r, const std::vector<Ray>& rays, bool any_hit, bool coherent, std::vector<Hit>& hits) {
  bool packets = coherent && r.caster.profile().packets;
  return median_ms(r.runs, [&] {
    CastStats st;
    hits = r.caster.cast(rays, any_hit, &st, packets);
    return st.kernel_ms;
  });
}

struct KindResult {
  std::string name;
  bool any_hit = false;
  size_t rays = 0, mismatches = 0;         // OpenCL against Embree 1-wide
  std::optional<MismatchVerdict> verdict;  // the float64 kernels' on the mismatches (referee)
  std::string referee_skipped;             // or why they did not judge
  double opencl_ms = 0.0, embree1_ms = 0.0;
  // Primary and shadow rays: the rays in packets (the valid lanes), OpenCL and Embree 16-wide on them.
  bool packets = false;
  size_t packet_rays = 0, packet_mismatches = 0;
  double opencl_packet_ms = 0.0, embree16_ms = 0.0;
};

// OpenCL and Embree 1-wide on `rays`; the OpenCL hits go to *opencl_hits if given.
KindResult replay(Replayers& r, const std::string& name, const std::vector<Ray>& rays, bool any_hit,
                  RTCIntersectContextFlags flags, std::vector<Hit>* opencl_hits = nullptr) {
  bool coherent = flags == RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  KindResult k;
  k.name = name;
  k.any_hit = any_hit;
  k.rays = rays.size();
  if (rays.empty()) return k;
  r.log << "bench:   " << name << ": " << rays.size() << " rays\n";
  std::vector<Hit> cl_hits, em_hits(rays.size());
  k.opencl_ms = opencl_ms(r, rays, any_hit, coherent, cl_hits);
  k.embree1_ms = median_ms(r.runs, [&] { return wall_ms([&] { embree1(r.embree, rays, any_hit, flags, em_hits); }); });
  std::vector<size_t> at = find_mismatches(rays, cl_hits, em_hits, any_hit, name + " OpenCL/Embree1", r.log);
  k.mismatches = at.size();
  k.verdict = referee(r, rays, cl_hits, em_hits, any_hit, at, &k.referee_skipped);
  if (opencl_hits) *opencl_hits = std::move(cl_hits);
  return k;
}

// Embree 16-wide on the packets, against OpenCL on the same rays (already cast if `cast` holds their hits).
void replay_packets(Replayers& r, const Packets& p, KindResult& k, const std::vector<Hit>* cast = nullptr) {
  std::vector<Ray> rays = live(p, p.lanes);
  k.packets = true;
  k.packet_rays = rays.size();
  if (rays.empty()) return;
  std::vector<Hit> cl_hits, lane_hits(p.lanes.size());
  if (cast) {
    cl_hits = *cast;
    k.opencl_packet_ms = k.opencl_ms;
  } else {
    k.opencl_packet_ms = opencl_ms(r, rays, k.any_hit, true, cl_hits);
  }
  k.embree16_ms = median_ms(r.runs, [&] { return wall_ms([&] { embree16(r.embree, p, k.any_hit, lane_hits); }); });
  k.packet_mismatches =
      find_mismatches(rays, cl_hits, live(p, lane_hits), k.any_hit, k.name + " OpenCL/Embree16", r.log).size();
}

// ---- Builds and renders ----

struct BuildResult {
  size_t triangles = 0, spheres = 0, planes = 0;
  double bvh_build_ms = 0.0, bvh_flatten_ms = 0.0, upload_ms = 0.0, embree_commit_ms = 0.0;
  size_t device_bytes = 0, bvh_nodes = 0;
  int bvh_depth = 0;
};

struct RenderTimes {
  double ms = 0.0;  // the median render time
  RenderStats run;  // the run at the median (the lower one for an even count)
};

RenderTimes time_renders(int runs, bool warm_up, const std::function<RenderStats()>& render) {
  if (warm_up) render();
  std::vector<RenderStats> all;
  std::vector<double> t;
  for (int i = 0; i < runs; ++i) {
    all.push_back(render());
    t.push_back(all.back().render_ms);
  }
  std::sort(all.begin(), all.end(),
            [](const RenderStats& a, const RenderStats& b) { return a.render_ms < b.render_ms; });
  return {median(t), all[(all.size() - 1) / 2]};
}

// The OpenCL render's kernel time in intersection (intersect_closest, intersect_shadow) and in the rest.
std::pair<double, double> intersection_split(const RenderStats& s) {
  double intersect = 0.0, other = 0.0;
  for (const auto& [stage, ms] : s.stage_ms)
    (stage == "intersect_closest" || stage == "intersect_shadow" ? intersect : other) += ms;
  return {intersect, other};
}

// ---- One scene ----

struct SceneResult {
  std::string name;
  int width = 0, height = 0;
  KindResult kinds[NUM_RECORDED_KINDS];
  BuildResult build;
  RenderTimes opencl, embree;
  RenderTimes opencl_counted;  // OpenCL renders with the ray counters on (as with --stats): the rays, and their cost
  VariantResult variants;
};

RenderOptions render_options(const BenchOptions& o) {
  RenderOptions ro;
  ro.width = o.width;
  ro.height = o.height;
  ro.device = o.device;
  ro.kernel_cache = o.kernel_cache;
  ro.bvh_quality = o.bvh_quality;
  ro.count_rays = false;  // timed as `render` without --stats; one more render counts (bench_scene)
  return ro;
}

// The recording must hold the rays the render counted (the packets index it by pixel).
void check_recording(const RayRecorder& rec, const RenderStats& st, size_t shadow_slots) {
  unsigned long long want[NUM_RECORDED_KINDS] = {st.primary_rays, st.shadow_rays, st.reflection_rays,
                                                 st.refraction_rays};
  for (int k = 0; k < NUM_RECORDED_KINDS; ++k)
    if (rec.kind[k].size() != want[k])
      throw RuntimeError("bench: recorded " + std::to_string(rec.kind[k].size()) + " rays of kind " +
                         std::to_string(k) + ", but the render counted " + std::to_string(want[k]));
  if (rec.camera_shadow.size() != st.primary_rays * shadow_slots)
    throw RuntimeError("bench: recorded " + std::to_string(rec.camera_shadow.size()) +
                       " shadow rays of camera hits, expected " + std::to_string(st.primary_rays * shadow_slots));
}

void replay_all(const Scene& scene, const BenchOptions& o, const RayRecorder& rec, uint shadow_slots, SceneResult& res,
                std::ostream& log) {
  CastOptions co;
  co.device = o.device;
  co.kernel_cache = o.kernel_cache;
  co.bvh_quality = o.bvh_quality;
  RayCaster caster(scene, co);
  EmbreeDevice device;
  EmbreeScene embree(device, scene);
  const DeviceGeometry& g = caster.geometry();
  BuildResult& b = res.build;
  b.bvh_build_ms = g.build_ms, b.bvh_flatten_ms = g.flatten_ms, b.upload_ms = g.upload_ms;
  b.device_bytes = g.bytes, b.bvh_nodes = g.num_nodes, b.bvh_depth = g.bvh_depth;
  b.embree_commit_ms = embree.commit_ms();

  Replayers r{caster, embree, o.runs, log, scene, co};
  Packets primary = tile_packets(rec.kind[RECORDED_PRIMARY], 1, res.width, res.height);
  Packets shadow = tile_packets(rec.camera_shadow, shadow_slots, res.width, res.height);
  std::vector<Hit> primary_hits;
  res.kinds[RECORDED_PRIMARY] =
      replay(r, "primary", live(primary, primary.lanes), false, RTC_INTERSECT_CONTEXT_FLAG_COHERENT, &primary_hits);
  replay_packets(r, primary, res.kinds[RECORDED_PRIMARY], &primary_hits);
  res.kinds[RECORDED_SHADOW] =
      replay(r, "shadow", rec.kind[RECORDED_SHADOW], true, RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT);
  replay_packets(r, shadow, res.kinds[RECORDED_SHADOW]);
  res.kinds[RECORDED_REFLECTION] =
      replay(r, "reflection", rec.kind[RECORDED_REFLECTION], false, RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT);
  res.kinds[RECORDED_REFRACTION] =
      replay(r, "refraction", rec.kind[RECORDED_REFRACTION], false, RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT);
  device.check("replaying rays");
}

SceneResult bench_scene(const Scene& scene, const std::string& name, const BenchOptions& o, std::ostream& log) {
  SceneResult res;
  res.name = name;
  res.width = o.width, res.height = o.height;
  res.build.triangles = scene.triangles.size(), res.build.spheres = scene.spheres.size();
  res.build.planes = scene.planes.size();
  RenderOptions ro = render_options(o);

  log << "bench: " << name << ": recording the rays of an Embree render\n";
  RayRecorder rec;
  RenderOptions recording = ro;
  recording.recorder = &rec;
  recording.count_rays = true;  // checked against the recording
  recording.spp = 1;            // one camera ray per pixel, whatever the scene's sampling: the packets are its tiles
  recording.adaptive.on = false;
  RenderStats rec_stats;
  render_embree(scene, recording, &rec_stats);                   // also the Embree render's warm-up
  uint slots = render_constants(scene, recording).shadow_slots;  // shadow rays per camera hit (sampled lights: more)
  check_recording(rec, rec_stats, slots);

  log << "bench: " << name << ": replaying\n";
  replay_all(scene, o, rec, slots, res, log);

  log << "bench: " << name << ": rendering\n";
  res.opencl = time_renders(o.runs, true, [&] {
    RenderStats st;
    render_opencl(scene, ro, &st);
    return st;
  });
  res.embree = time_renders(o.runs, false, [&] {
    RenderStats st;
    render_embree(scene, ro, &st);
    return st;
  });
  RenderOptions counted = ro;
  counted.count_rays = true;
  res.opencl_counted = time_renders(o.runs, true, [&] {
    RenderStats st;
    render_opencl(scene, counted, &st);
    return st;
  });
  log << "bench: " << name << ": kernel variants\n";
  res.variants = bench_variants(scene, ro, o.runs, res.opencl.ms);
  return res;
}

// ---- JSON ----

json rate_or_null(size_t rays, double ms) { return rays ? json(mrays(rays, ms)) : json(nullptr); }

json ratio_or_null(size_t rays, double cl_ms, double em_ms) {
  return rays && cl_ms > 0.0 ? json(em_ms / cl_ms) : json(nullptr);
}

// null without mismatches.
json referee_json(const KindResult& k) {
  if (k.mismatches == 0) return nullptr;
  if (!k.verdict) return {{"skipped", k.referee_skipped}};
  const MismatchVerdict& v = *k.verdict;
  return {{"rays", v.rays},
          {"float64_agrees_with_opencl", v.opencl},
          {"float64_agrees_with_embree", v.embree},
          {"float64_agrees_with_neither", v.neither},
          {"changes_within_one_ulp", v.within_one_ulp}};
}

json kind_json(const KindResult& k) {
  json j = {{"opencl_mrays", rate_or_null(k.rays, k.opencl_ms)},
            {"embree1_mrays", rate_or_null(k.rays, k.embree1_ms)},
            {"ratio_vs_embree1", ratio_or_null(k.rays, k.opencl_ms, k.embree1_ms)},
            {"mismatches", k.rays ? double(k.mismatches) / double(k.rays) : 0.0},
            {"mismatch_referee", referee_json(k)},
            {"rays", k.rays}};
  if (k.packets) {
    j["embree16_mrays"] = rate_or_null(k.packet_rays, k.embree16_ms);
    j["ratio_vs_embree16"] = ratio_or_null(k.packet_rays, k.opencl_packet_ms, k.embree16_ms);
  }
  return j;
}

json build_json(const BuildResult& b, BuildQuality quality) {
  size_t prims = b.triangles + b.spheres;
  return {{"quality", build_quality_name(quality)},
          {"triangles", b.triangles},
          {"spheres", b.spheres},
          {"planes", b.planes},
          {"bvh_nodes", b.bvh_nodes},
          {"bvh_depth", b.bvh_depth},
          {"bvh_build_ms", b.bvh_build_ms},
          {"bvh_flatten_ms", b.bvh_flatten_ms},
          {"upload_ms", b.upload_ms},
          {"device_bytes", b.device_bytes},
          {"bytes_per_triangle",
           b.triangles && !b.spheres ? json(double(b.device_bytes) / double(b.triangles)) : json(nullptr)},
          {"bytes_per_primitive", prims ? json(double(b.device_bytes) / double(prims)) : json(nullptr)},
          {"embree_commit_ms", b.embree_commit_ms}};
}

json render_json(const SceneResult& s) {
  auto [intersect, other] = intersection_split(s.opencl.run);
  double stages = intersect + other;
  return {{"width", s.width},
          {"height", s.height},
          {"opencl_ms", s.opencl.ms},
          {"embree_ms", s.embree.ms},
          {"time_ratio_vs_embree", s.embree.ms > 0.0 ? json(s.opencl.ms / s.embree.ms) : json(nullptr)},
          {"opencl_rays", s.opencl_counted.run.total_rays()},
          {"opencl_counted_ms", s.opencl_counted.ms},
          {"embree_rays", s.embree.run.total_rays()},
          {"opencl_intersect_ms", intersect},
          {"opencl_other_stages_ms", other},
          {"opencl_host_ms", s.opencl.run.render_ms - stages},
          {"intersect_share", stages > 0.0 ? json(intersect / stages) : json(nullptr)}};
}

json scene_json(const SceneResult& s, BuildQuality quality) {
  json j;
  const char* keys[NUM_RECORDED_KINDS] = {"primary", "shadow", "reflection", "refraction"};
  for (int k = 0; k < NUM_RECORDED_KINDS; ++k) j[keys[k]] = kind_json(s.kinds[k]);
  j["build"] = build_json(s.build, quality);
  j["render"] = render_json(s);
  j["variants"] = variants_json(s.variants);
  return j;
}

// ---- Tables ----

std::string fixed(double v, int decimals = 2) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

std::string rate_cell(size_t rays, double ms) { return rays ? fixed(mrays(rays, ms)) : "-"; }
std::string ratio_cell(size_t rays, double cl_ms, double em_ms) {
  return rays && cl_ms > 0.0 ? fixed(em_ms / cl_ms) : "-";
}

void print_replay_table(std::ostream& out, const std::vector<SceneResult>& results, int runs) {
  out << "\nRay replay: Mrays/s, median of " << runs
      << " runs after a warm-up. CL/E1, CL/E16: OpenCL throughput over\n"
         "Embree's (> 1: OpenCL faster). E16 and CL/E16 are on the packet set: all primary rays in 4x4 tiles; the\n"
         "shadow rays of the camera rays' hits in 4x4 tiles per light (packet rays), OpenCL measured on the same "
         "rays.\n";
  char line[256];
  std::snprintf(line, sizeof line, "%-22s %-10s %9s %8s %8s %6s %-18s %8s %8s %6s\n", "scene", "kind", "rays", "OpenCL",
                "Embree1", "CL/E1", "mismatches", "packet", "Embree16", "CL/E16");
  out << line;
  for (const SceneResult& s : results)
    for (const KindResult& k : s.kinds) {
      std::string mm =
          std::to_string(k.mismatches) + " (" + (k.rays ? fixed(double(k.mismatches) / double(k.rays), 6) : "0") + ")";
      std::string packet = k.packets ? std::to_string(k.packet_rays) : "";
      std::string e16 = k.packets ? rate_cell(k.packet_rays, k.embree16_ms) : "";
      std::string r16 = k.packets ? ratio_cell(k.packet_rays, k.opencl_packet_ms, k.embree16_ms) : "";
      std::snprintf(line, sizeof line, "%-22s %-10s %9zu %8s %8s %6s %-18s %8s %8s %6s\n", s.name.c_str(),
                    k.name.c_str(), k.rays, rate_cell(k.rays, k.opencl_ms).c_str(),
                    rate_cell(k.rays, k.embree1_ms).c_str(), ratio_cell(k.rays, k.opencl_ms, k.embree1_ms).c_str(),
                    mm.c_str(), packet.c_str(), e16.c_str(), r16.c_str());
      out << line;
      if (k.verdict) {
        const MismatchVerdict& v = *k.verdict;
        out << "    (float64 on the " << v.rays << " mismatch" << (v.rays == 1 ? "" : "es") << ": Embree's answer on "
            << v.embree << ", OpenCL's on " << v.opencl << ", neither on " << v.neither << "; on " << v.within_one_ulp
            << " it changes within one ulp of the ray)\n";
      } else if (k.mismatches) {
        out << "    (float64 referee " << k.referee_skipped << ")\n";
      }
      if (k.packets && k.packet_mismatches)
        out << "    (" << k.packet_mismatches << " mismatches between OpenCL and Embree16 on the packet rays)\n";
    }
}

void print_build_table(std::ostream& out, const std::vector<SceneResult>& results, BuildQuality quality) {
  out << "\nBuilds (one each): the OpenCL BVH (rtcBuildBVH at quality " << build_quality_name(quality)
      << " + flatten + upload) and Embree's robust rtcCommitScene (binned SAH, no spatial splits);\n"
         "device memory of the BVH and the primitives, per primitive (per triangle in triangle-only scenes).\n";
  char line[256];
  std::snprintf(line, sizeof line, "%-22s %9s %7s %9s %9s %9s %10s %8s %11s\n", "scene", "triangles", "spheres",
                "build ms", "flatten", "upload", "device MiB", "B/prim", "Embree ms");
  out << line;
  for (const SceneResult& s : results) {
    const BuildResult& b = s.build;
    size_t prims = b.triangles + b.spheres;
    std::string per_prim = prims ? fixed(double(b.device_bytes) / double(prims), 1) : "-";
    std::snprintf(line, sizeof line, "%-22s %9zu %7zu %9.1f %9.1f %9.1f %10.2f %8s %11.1f\n", s.name.c_str(),
                  b.triangles, b.spheres, b.bvh_build_ms, b.bvh_flatten_ms, b.upload_ms,
                  double(b.device_bytes) / 1048576.0, per_prim.c_str(), b.embree_commit_ms);
    out << line;
  }
}

void print_render_table(std::ostream& out, const std::vector<SceneResult>& results, int runs) {
  out << "\nRenders (RenderStats::render_ms, median of " << runs
      << "): CL/E = OpenCL time over Embree's (> 1: OpenCL slower);\n"
         "OpenCL kernel time split into intersection (intersect_closest + intersect_shadow) and the other stages\n"
         "(camera rays, shading, accumulation, compaction); host = render time not in any kernel; stats = OpenCL time\n"
         "with the ray counters on (--stats).\n";
  char line[256];
  std::snprintf(line, sizeof line, "%-22s %9s %10s %10s %6s %10s %10s %9s %7s %9s\n", "scene", "size", "OpenCL ms",
                "Embree ms", "CL/E", "intersect", "other", "host", "isect%", "stats ms");
  out << line;
  for (const SceneResult& s : results) {
    auto [intersect, other] = intersection_split(s.opencl.run);
    std::string size = std::to_string(s.width) + "x" + std::to_string(s.height);
    double share = intersect + other > 0.0 ? 100.0 * intersect / (intersect + other) : 0.0;
    std::snprintf(line, sizeof line, "%-22s %9s %10.1f %10.1f %6.2f %10.1f %10.1f %9.1f %6.1f%% %9.1f\n",
                  s.name.c_str(), size.c_str(), s.opencl.ms, s.embree.ms,
                  s.embree.ms > 0.0 ? s.opencl.ms / s.embree.ms : 0.0, intersect, other,
                  s.opencl.run.render_ms - intersect - other, share, s.opencl_counted.ms);
    out << line;
  }
}

// ---- Setup ----

std::string first_line_of(const std::string& command) {
  FILE* p = popen(command.c_str(), "r");
  if (!p) return "";
  char buf[256] = {};
  std::string line = fgets(buf, sizeof buf, p) ? buf : "";
  pclose(p);
  while (!line.empty() && (line.back() == '\n' || line.back() == '\r')) line.pop_back();
  return line;
}

// The source tree's HEAD now, else the one at configure time, else "unknown".
std::string git_commit() {
  std::string head = first_line_of("git -C '" RAYTREE_SOURCE_DIR "' rev-parse HEAD 2>/dev/null");
  if (head.size() == 40) return head;
  std::string configured = RAYTREE_GIT_COMMIT;
  return configured.empty() ? "unknown" : configured;
}

std::string cpu_name() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("model name", 0) == 0 && line.find(':') != std::string::npos) return line.substr(line.find(':') + 2);
  return "unknown CPU";
}

std::optional<Scene> load_for_bench(const std::string& path, std::ostream& log) {
  try {
    Scene scene = load_scene(path);
    drop_invalid_primitives(scene, log);
    return scene;
  } catch (const std::exception& e) {
    log << "bench: skipping a scene that does not load: " << e.what() << "\n";
    return std::nullopt;
  }
}

// The scene's key in the JSON: its file name, or its path if another scene has the same name.
std::string scene_key(const std::string& path, const json& scenes) {
  std::string name = fs::path(path).filename().string();
  return scenes.contains(name) ? path : name;
}

void check_json_path(const std::string& path) {
  if (path.empty()) return;
  fs::path parent = fs::path(path).parent_path();
  if (!parent.empty() && !fs::is_directory(parent)) throw InputError(path + ": the directory does not exist");
}

}  // namespace

std::vector<std::string> default_bench_scenes(std::ostream& log) {
  std::vector<std::string> found;
  for (const char* rel : kDefaultScenes) {
    std::string hit;
    for (const fs::path& base : {fs::current_path(), fs::path(RAYTREE_SOURCE_DIR)})
      if (hit.empty() && fs::exists(base / rel)) hit = (base / rel).lexically_normal().string();
    if (hit.empty())
      log << "bench: " << rel << " not found (looked in " << fs::current_path().string() << " and "
          << RAYTREE_SOURCE_DIR << ")\n";
    else
      found.push_back(hit);
  }
  return found;
}

json run_bench(const BenchOptions& o, std::ostream& out, std::ostream& log) {
  check_json_path(o.json_path);
  std::vector<std::string> paths = o.scenes.empty() ? default_bench_scenes(log) : o.scenes;
  DeviceInfo dev = select_device(o.device);
  json doc = {{"device", dev.name + " (" + dev.platform_name + ")"},
              {"driver", dev.driver},
              {"commit", git_commit()},
              {"scenes", json::object()}};
  out << "OpenCL: " << doc["device"].get<std::string>() << ", driver " << dev.driver << "\n"
      << "Embree: " << RTC_VERSION_STRING << ", " << tbb::this_task_arena::max_concurrency() << " TBB threads on "
      << cpu_name() << " (robust mode: binned SAH, no spatial splits)\n"
      << "commit: " << doc["commit"].get<std::string>() << std::endl;
  std::vector<SceneResult> results;
  for (const std::string& path : paths) {
    std::optional<Scene> scene = load_for_bench(path, log);
    if (!scene) continue;
    std::string key = scene_key(path, doc["scenes"]);
    results.push_back(bench_scene(*scene, key, o, log));
    doc["scenes"][key] = scene_json(results.back(), o.bvh_quality);
  }
  if (results.empty()) throw InputError("bench: no scene could be loaded");
  print_replay_table(out, results, o.runs);
  print_build_table(out, results, o.bvh_quality);
  print_render_table(out, results, o.runs);
  std::vector<std::pair<std::string, VariantResult>> variants;
  for (const SceneResult& s : results) variants.emplace_back(s.name, s.variants);
  print_variants_table(out, variants, o.runs);
  if (!o.json_path.empty()) write_bench_json(o.json_path, doc);
  return doc;
}

void write_bench_json(const std::string& path, const json& doc) {
  write_file_atomically(path, doc.dump(2) + "\n", "the benchmark results");
}

}  // namespace raytree
