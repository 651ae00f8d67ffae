// render_embree.cpp: the Embree reference path. The same scene is intersected by Embree's own
// rtcIntersect1/rtcOccluded1 (triangles as an Embree triangle mesh, spheres as a user geometry calling the
// kernels' ray_sphere, planes tested beside with the kernels' ray_plane), over all cores with TBB, and
// shaded with the same functions as the kernels (kernels/shade.h), so the images differ only by
// intersection rounding.
#include <tbb/parallel_for.h>
#include <chrono>
#include <cmath>
#include <mutex>

#include "embree/embree_scene.h"
#include "embree/render_embree.h"
#include "kernels/camera.h"
#include "kernels/filter.h"
#include "kernels/gbuffer.h"
#include "kernels/shade.h"
#include "render/adaptive.h"
#include "render/gbuffer.h"
#include "render/host_shading.h"
#include "render/region.h"
#include "render/render.h"
#include "util/errors.h"
#include "util/progress.h"
#include "util/run_limits.h"

namespace raytree {
namespace {

// kernels/shade.h's shadow_transmittance, with Embree's queries.
float3 shadow_transmittance(const EmbreeScene& scene, const Scene& s, Ray r) {
  float3 zero = make_float3(0, 0, 0), t = make_float3(1, 1, 1);
  if (!s.ray_tree.transmissive_shadows) return scene.occluded(r) ? zero : t;
  for (int i = 0; i < MAX_SHADOW_CROSSINGS; ++i) {
    Hit h = scene.intersect_closest(r);
    if (h.prim == PRIM_NONE) return t;
    const Material& m = s.materials[prim_material(host_geometry(s), h.prim)];
    if (!is_dielectric(&m)) return zero;
    t = t * to_float3(m.kt);
    if (max3(t) <= 0.0f) return zero;
    r.org.w = std::nextafter(h.t, INFINITY);  // as in the kernels: tnear is inclusive
  }
  return zero;
}

// How a ray of the tree is recorded: pass-through continuations keep their parent's kind, and are counted
// (COUNTER_REFRACTION) and recorded as refraction rays.
RecordedKind recorded_kind(uint path_kind) {
  return path_kind == RAY_REFLECTION ? RECORDED_REFLECTION : RECORDED_REFRACTION;
}

// One pixel's ray tree, walked with an explicit stack, shaded by kernels/shade.h like the kernels.
struct PixelTracer {
  const EmbreeScene& rtc;
  const Scene& scene;
  SceneGeometry g;
  ShadingData sd;
  SceneConstants sc;
  std::vector<ShadowRay> shadow;
  struct TreeRay {
    Ray ray;
    PathState path;
    MediumStack medium;
  };
  std::vector<TreeRay> stack;
  uint counters[NUM_COUNTERS] = {};
  RayRecorder* record = nullptr;  // this row's rays, if recording
  bool one_sample = true;         // 1 spp: camera_shadow is recorded only then (one camera ray per pixel)

  // aov, if not null, gets the camera ray's primary hit (kernels/gbuffer.h), as shade_surface.cl writes it.
  float3 trace(Ray camera, PathState start, GBufferSample* aov = nullptr) {
    float3 c = make_float3(0, 0, 0);
    stack.assign(1, {camera, start, air_medium()});
    for (bool camera_hit = true; !stack.empty(); camera_hit = false) {
      auto [ray, path, medium] = stack.back();
      stack.pop_back();
      if (record) record->kind[camera_hit ? RECORDED_PRIMARY : recorded_kind(path.kind)].push_back(ray);
      Hit hit = rtc.intersect_closest(ray);
      if (aov && camera_hit) *aov = gbuffer_sample(g, sd, ray, hit);
      Ray child_rays[2];  // dead unless shading spawns a child (it writes none at depth limit 0)
      kill_ray(&child_rays[0]);
      kill_ray(&child_rays[1]);
      PathState child_paths[2] = {};
      MediumStack child_media[2] = {air_medium(), air_medium()};
      c += shade_surface_point(g, sd, sc, ray, hit, path, medium, shadow.data(), child_rays, child_paths, child_media,
                               counters);
      for (size_t j = 0; j < sc.shadow_slots; ++j) {
        if (record && camera_hit && one_sample) record->camera_shadow.push_back(shadow[j].ray);
        if (shadow[j].ray.dir.w < 0.0f) continue;
        if (record) record->kind[RECORDED_SHADOW].push_back(shadow[j].ray);
        ++counters[COUNTER_SHADOW];
        c += to_float3(shadow[j].radiance) * shadow_transmittance(rtc, scene, shadow[j].ray);
      }
      for (int k = 1; k >= 0; --k)
        if (child_rays[k].dir.w >= 0.0f) stack.push_back({child_rays[k], child_paths[k], child_media[k]});
    }
    return c;
  }
};

}  // namespace

struct EmbreeRenderer::Setup {
  Setup(const Scene& s, const RenderOptions& o) : rtc(device, s), host(s, o) {}
  EmbreeDevice device;
  EmbreeScene rtc;
  HostShading host;
};

EmbreeRenderer::EmbreeRenderer(const Scene& scene, const RenderOptions& options, RenderStats& stats)
    : scene_(scene), options_(options), stats_(stats) {
  stats_.backend = "embree";
  if (options.double_precision || options.naive_intersection)
    throw InputError("--precision and --intersect apply to the OpenCL backend only");
  stats_.device = "Embree " RTC_VERSION_STRING " on the host CPU (TBB)";
  check_gbuffer_options(options);
  auto [w, h] = render_size(scene, options);
  check_image_size(w, h);
  auto t0 = std::chrono::steady_clock::now();
  setup_ = std::make_unique<Setup>(scene, options);
  stats_.bvh_build_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

EmbreeRenderer::~EmbreeRenderer() = default;

// The pixels of the region's window (the region and its margin, render/region.h) are traced, and the region's kept:
// every pixel is a pure function of its own samples (and, for filters and adaptive sampling, of those in the margin).
Image EmbreeRenderer::render(const PixelRect& region) {
  const Scene& scene = scene_;
  const RenderOptions& options = options_;
  RenderStats& st = stats_;
  const EmbreeScene& rtc = setup_->rtc;
  auto [w, h] = render_size(scene, options);
  int margin = render_margin(scene, options);
  PixelRect win{std::max(0, region.x0 - margin), std::max(0, region.y0 - margin), std::min(w, region.x1 + margin),
                std::min(h, region.y1 + margin)};
  FrameWindow fw{uint(win.x0), uint(win.y0), uint(win.width()), uint(win.height()), uint(w), 0, 0, 0};
  Camera cam = render_camera(scene, options, w, h);
  uint spp = cam.spp;
  Filter filter = render_filter(scene, options);
  bool gather = filter_gathers(filter);  // as render_opencl: one slot per sample, then reconstruct_pixel
  std::vector<float4> samples(gather ? win.pixels() * spp : 0);
  SceneConstants sc = render_constants(scene, options);
  const SceneGeometry& g = setup_->host.g;
  const ShadingData& sd = setup_->host.sd;
  if (options.gbuffer) options.gbuffer->reset(region.width(), region.height());
  uint aov_sample = camera_gbuffer_sample(cam);
  Image img;  // the window's pixels, then the region's
  img.width = win.width();
  img.height = win.height();
  img.rgb.assign(3 * win.pixels(), 0.0f);
  std::mutex mutex;
  uint counters[NUM_COUNTERS] = {};
  std::atomic<int> rows_done{0};
  Progress progress(options.progress);
  std::vector<RayRecorder> rows(options.recorder ? size_t(win.height()) : 0);  // one per row, kept in order

  auto t1 = std::chrono::steady_clock::now();
  if (options.adaptive.on) {  // as render_opencl: each point's random numbers are keyed on the point
    auto trace_points = [&](const std::vector<float4>& points) {
      std::vector<float3> out(points.size());
      tbb::parallel_for(size_t(0), points.size(), size_t(256), [&](size_t begin) {
        PixelTracer tracer{rtc, scene, g, sd, sc, std::vector<ShadowRay>(std::max<size_t>(1, sc.shadow_slots)), {}};
        for (size_t i = begin; i < std::min(points.size(), begin + 256); ++i)
          out[i] = tracer.trace(camera_ray(cam, points[i].x, points[i].y), camera_point_path(cam, uint(i), points[i]));
        std::lock_guard<std::mutex> lock(mutex);
        for (int k = 0; k < NUM_COUNTERS; ++k) counters[k] += tracer.counters[k];
      });
      return out;
    };
    img = adaptive_supersample(win, options.adaptive, trace_points, st);
  } else {
    tbb::parallel_for(win.y0, win.y1, [&](int y) {
      PixelTracer tracer{rtc, scene, g, sd, sc, std::vector<ShadowRay>(std::max<size_t>(1, sc.shadow_slots)), {}};
      if (options.recorder) tracer.record = &rows[size_t(y - win.y0)];
      tracer.one_sample = spp == 1;
      for (int x = win.x0; x < win.x1; ++x) {
        size_t slot = size_t(y - win.y0) * size_t(win.width()) + size_t(x - win.x0);
        float3 c = make_float3(0, 0, 0);
        GBufferSample* aov =
            options.gbuffer && region.contains(x, y)
                ? &options.gbuffer->samples[size_t(y - region.y0) * size_t(region.width()) + size_t(x - region.x0)]
                : nullptr;
        for (uint s = 0; s < spp; ++s) {  // the same samples as generate_camera_rays, summed in sample order
          float3 v = tracer.trace(camera_sample_ray(cam, uint(x), uint(y), s),
                                  camera_grid_path(cam, uint(x), uint(y), s), s == aov_sample ? aov : nullptr);
          if (gather) samples[slot * spp + s] = make_float4(v.x, v.y, v.z, 0.0f);
          c += v;
        }
        float* px = &img.rgb[3 * slot];
        px[0] = c.x, px[1] = c.y, px[2] = c.z;
      }
      {
        std::lock_guard<std::mutex> lock(mutex);
        for (int k = 0; k < NUM_COUNTERS; ++k) counters[k] += tracer.counters[k];
      }
      int done = ++rows_done;
      if (y % 16 == 0) progress.update(double(done) / double(win.height()));
    });
  }
  Image out;
  out.width = region.width();
  out.height = region.height();
  out.rgb.resize(3 * region.pixels());
  tbb::parallel_for(region.y0, region.y1, [&](int y) {
    for (int x = region.x0; x < region.x1; ++x) {
      float* px = &out.rgb[3 * (size_t(y - region.y0) * size_t(region.width()) + size_t(x - region.x0))];
      if (gather) {
        float4 c = reconstruct_pixel(cam, filter, samples.data(), fw, x, y);
        px[0] = c.x, px[1] = c.y, px[2] = c.z;
      } else {
        const float* c = &img.rgb[3 * (size_t(y - win.y0) * size_t(win.width()) + size_t(x - win.x0))];
        px[0] = c[0], px[1] = c[1], px[2] = c[2];
      }
    }
  });
  st.render_ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t1).count();
  if (options.recorder) {
    *options.recorder = RayRecorder{};
    for (const RayRecorder& row : rows) options.recorder->append(row);
  }
  if (!options.adaptive.on) {
    st.primary_rays += (unsigned long long)win.pixels() * spp;
    st.samples_per_pixel_mean = double(spp);
    st.samples_per_pixel_max = int(spp);
  }
  st.add_counters(counters);
  unsigned long long sdf[NUM_SDF_COUNTERS], since[NUM_SDF_COUNTERS];
  rtc.sdf_counters(sdf);  // counted since the scene was made: this render's are the difference
  for (int k = 0; k < NUM_SDF_COUNTERS; ++k)
    since[k] = k == COUNTER_SDF_MAX_STEPS ? sdf[k] : sdf[k] - sdf_seen_[k], sdf_seen_[k] = sdf[k];
  st.add_sdf_counters(since);
  st.max_depth = int(sc.max_depth);
  st.min_weight = render_min_weight(scene, options);
  st.stage_ms.clear();
  st.add_stage("trace_and_shade", st.render_ms);
  setup_->device.check("rendering");
  return out;
}

Image render_embree(const Scene& scene, const RenderOptions& options, RenderStats* stats) {
  RenderStats local;
  RenderStats& st = stats ? *stats : local;
  EmbreeRenderer r(scene, options, st);
  return r.render(render_region(scene, options));
}

}  // namespace raytree
