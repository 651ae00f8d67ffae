// render_embree.cpp: the Embree reference path. Each pixel's ray tree is walked on the host through the kernels' own
// stages, in the wavefront's order (host/opencl/render_opencl.cpp): intersect_closest (scene_intersect),
// shade_surface (kernels/shade.h), intersect_shadow (kernels/intersect_shadow.h), accumulate (kernels/accumulate.h),
// then the live children; only traversal differs, Embree's under scene_intersect (EmbreeScene::geometry), over all
// cores with TBB. So the images differ from the OpenCL path's only by intersection rounding and the order of sums.
// An EmbreeRenderer keeps the Embree scene and the host shading data across renders; render_embree uses one once.
// A render traces the pixels of its region's window (the region and its margin, render/region.h) and keeps the
// region's: every pixel is a pure function of its own samples (and, for filters and adaptive sampling, of those in
// the margin), so it is the same, bit for bit, as in a render of the whole image.
#include <tbb/parallel_for.h>
#include <chrono>
#include <cmath>
#include <memory>
#include <mutex>
#include <optional>

#include "embree/embree_scene.h"
#include "embree/render_embree.h"
#include "kernels/accumulate.h"
#include "kernels/camera.h"
#include "kernels/filter.h"
#include "kernels/gbuffer.h"
#include "kernels/intersect_shadow.h"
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

// How a ray of the tree is recorded: pass-through continuations keep their parent's kind, and are counted
// (COUNTER_REFRACTION) and recorded as refraction rays.
RecordedKind recorded_kind(uint path_kind) {
  return path_kind == RAY_REFLECTION ? RECORDED_REFLECTION : RECORDED_REFRACTION;
}

// One thread's tracer: ray trees, one camera sample at a time, counted into its own counters.
struct PixelTracer {
  PixelTracer(const EmbreeScene& rtc, const ShadingData& sd, const SceneConstants& sc)
      : g(rtc.geometry(sdf_counters)),
        sd(sd),
        sc(sc),
        shadow(std::max<size_t>(1, sc.shadow_slots)),
        child_rays(sc.child_slots),
        child_paths(sc.child_slots),
        child_media(sc.child_slots) {}
  PixelTracer(const PixelTracer&) = delete;  // g points at sdf_counters
  PixelTracer& operator=(const PixelTracer&) = delete;

  uint counters[NUM_COUNTERS] = {};
  uint sdf_counters[NUM_SDF_COUNTERS] = {};  // since the last flush_sdf
  SceneGeometry g;
  ShadingData sd;
  SceneConstants sc;
  std::vector<ShadowRay> shadow;
  std::vector<Ray> child_rays;  // sc.child_slots each: 2, or 2 N with glossy rays
  std::vector<PathState> child_paths;
  std::vector<MediumStack> child_media;
  struct TreeRay {
    Ray ray;
    PathState path;
    MediumStack medium;
  };
  std::vector<TreeRay> stack;
  RayRecorder* record = nullptr;  // this row's rays, if recording
  bool one_sample = true;         // 1 spp: camera_shadow is recorded only then (one camera ray per pixel)

  // The radiance of one camera sample's ray tree, depth first. aov, if not null, gets the camera ray's primary hit
  // (kernels/gbuffer.h), as shade_surface.cl writes it.
  float3 trace(Ray camera, PathState start, GBufferSample* aov = nullptr) {
    float4 c = make_float4(0, 0, 0, 0);
    stack.assign(1, {camera, start, air_medium()});
    for (bool camera_hit = true; !stack.empty(); camera_hit = false) {
      auto [ray, path, medium] = stack.back();
      stack.pop_back();
      if (record) record->kind[camera_hit ? RECORDED_PRIMARY : recorded_kind(path.kind)].push_back(ray);
      Hit hit = scene_intersect(g, ray, 0);  // intersect_closest
      if (aov && camera_hit) *aov = gbuffer_sample(g, sd, ray, hit);
      for (size_t k = 0; k < child_rays.size(); ++k) {  // dead unless shading spawns a child (none at depth limit 0)
        kill_ray(&child_rays[k]);
        child_paths[k] = PathState{};
        child_media[k] = air_medium();
      }
      float3 local = shade_surface_point(g, sd, sc, ray, hit, path, medium, shadow.data(), child_rays.data(),
                                         child_paths.data(), child_media.data(), counters);  // shade_surface
      if (record) record_shadow_rays(camera_hit);
      for (size_t j = 0; j < sc.shadow_slots; ++j)  // intersect_shadow
        intersect_shadow_ray(g, sd.materials, sc.transmissive_shadows, &shadow[j], counters);
      c = add_shadow_radiance(c + make_float4(local.x, local.y, local.z, 0.0f), shadow.data(), sc.shadow_slots);
      for (size_t k = child_rays.size(); k-- > 0;)  // the live children, in slot order (reflection first)
        if (!ray_is_dead(child_rays[k])) stack.push_back({child_rays[k], child_paths[k], child_media[k]});
    }
    return to_float3(c);
  }

  void record_shadow_rays(bool camera_hit) {
    for (size_t j = 0; j < sc.shadow_slots; ++j) {
      if (camera_hit && one_sample) record->camera_shadow.push_back(shadow[j].ray);
      if (!ray_is_dead(shadow[j].ray)) record->kind[RECORDED_SHADOW].push_back(shadow[j].ray);
    }
  }

  // Adds the sphere-tracing counters to st and zeroes them, before 32 bits can overflow (after each camera sample).
  void flush_sdf(RenderStats& st, std::mutex& mutex) {
    if (sdf_counters[COUNTER_SDF_MARCHES] == 0) return;  // nothing counted: no SDF object was reached
    std::lock_guard<std::mutex> lock(mutex);
    st.add_sdf_counters(sdf_counters);
    std::fill(std::begin(sdf_counters), std::end(sdf_counters), 0u);
  }
};

void check_embree_options(const RenderOptions& options) {
  if (options.double_precision || options.naive_intersection)
    throw InputError("--precision and --intersect apply to the OpenCL backend only");
  check_gbuffer_options(options);
}

}  // namespace

struct EmbreeRenderer::Session {
  EmbreeDevice device;
  std::optional<EmbreeScene> rtc;
  double build_ms = 0.0;
  int light_samples = -1;             // the RenderOptions::light_samples of `host`
  std::unique_ptr<HostShading> host;  // render_lights and the texels, as the kernels read them
};

EmbreeRenderer::EmbreeRenderer(const Scene& scene) : scene_(scene), session_(std::make_unique<Session>()) {
  auto t0 = std::chrono::steady_clock::now();
  session_->rtc.emplace(session_->device, scene);
  session_->build_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

EmbreeRenderer::~EmbreeRenderer() = default;

Image EmbreeRenderer::render(const RenderOptions& options, RenderStats* stats) {
  const Scene& scene = scene_;
  RenderStats local;
  RenderStats& st = stats ? *stats : local;
  st.backend = "embree";
  check_embree_options(options);
  st.device = "Embree " RTC_VERSION_STRING " on the host CPU (TBB)";
  const EmbreeDevice& device = session_->device;
  const EmbreeScene& rtc = *session_->rtc;
  st.bvh_build_ms = session_->build_ms;

  auto [w, h] = render_size(scene, options);
  check_image_size(w, h);
  PixelRect region = render_region(scene, options);
  int margin = render_margin(scene, options);
  PixelRect win{std::max(0, region.x0 - margin), std::max(0, region.y0 - margin), std::min(w, region.x1 + margin),
                std::min(h, region.y1 + margin)};
  FrameWindow fw{uint(win.x0), uint(win.y0), uint(win.width()), uint(win.height()), uint(w), 0, 0, 0};
  Camera cam = render_camera(scene, options, w, h);
  uint spp = camera_traced_samples(cam);  // camera rays per pixel: cam.spp, or 1 in a progressive pass
  Filter filter = render_filter(scene, options);
  bool gather = filter_gathers(filter);  // as render_opencl: one slot per sample, then reconstruct_pixel
  std::vector<float4> samples(gather ? win.pixels() * spp : 0);
  SceneConstants sc = render_constants(scene, options);
  if (!session_->host || session_->light_samples != options.light_samples) {
    session_->host = std::make_unique<HostShading>(scene, options);
    session_->light_samples = options.light_samples;
  }
  const ShadingData& sd = session_->host->sd;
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
        PixelTracer tracer(rtc, sd, sc);
        for (size_t i = begin; i < std::min(points.size(), begin + 256); ++i) {
          out[i] = tracer.trace(camera_ray(cam, points[i].x, points[i].y), camera_point_path(cam, uint(i), points[i]));
          tracer.flush_sdf(st, mutex);
        }
        std::lock_guard<std::mutex> lock(mutex);
        for (int k = 0; k < NUM_COUNTERS; ++k) counters[k] += tracer.counters[k];
      });
      return out;
    };
    img = adaptive_supersample(win, options.adaptive, trace_points, st);
  } else {
    tbb::parallel_for(win.y0, win.y1, [&](int y) {
      if (render_cancelled(options)) return;  // thrown below, once every row has stopped
      PixelTracer tracer(rtc, sd, sc);
      if (options.recorder) tracer.record = &rows[size_t(y - win.y0)];
      tracer.one_sample = spp == 1;
      for (int x = win.x0; x < win.x1; ++x) {
        uint slot = uint(y - win.y0) * uint(win.width()) + uint(x - win.x0);  // the pixel's in the window
        float3 c = make_float3(0, 0, 0);
        GBufferSample* aov =
            options.gbuffer && region.contains(x, y)
                ? &options.gbuffer->samples[size_t(y - region.y0) * size_t(region.width()) + size_t(x - region.x0)]
                : nullptr;
        for (uint j = 0; j < spp; ++j) {  // the same samples as generate_camera_rays, summed in sample order
          uint s = camera_traced_sample(cam, j);
          float3 v = tracer.trace(camera_sample_ray(cam, uint(x), uint(y), s),
                                  camera_grid_path(cam, uint(x), uint(y), s), s == aov_sample ? aov : nullptr);
          if (gather) samples[frame_slot(slot, s, spp)] = make_float4(v.x, v.y, v.z, 0.0f);
          c += v;
          tracer.flush_sdf(st, mutex);
        }
        float* px = &img.rgb[3 * size_t(slot)];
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
  if (render_cancelled(options)) throw RenderCancelled();
  Image out;  // the region's pixels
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
  st.render_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t1).count();
  if (options.recorder) {
    *options.recorder = RayRecorder{};
    for (const RayRecorder& row : rows) options.recorder->append(row);
  }
  st.add_counters(counters);
  finish_render_stats(st, scene, options, win.pixels(), spp, sc.max_depth);
  st.add_stage("trace_and_shade", st.render_ms);
  device.check("rendering");
  return out;
}

Image render_embree(const Scene& scene, const RenderOptions& options, RenderStats* stats) {
  check_embree_options(options);  // before building the Embree scene, as ever
  return EmbreeRenderer(scene).render(options, stats);
}

}  // namespace raytree
