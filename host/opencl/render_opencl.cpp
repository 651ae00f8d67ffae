// render_opencl.cpp: the OpenCL wavefront. For each batch of whole pixels, their camera rays (spp per pixel,
// consecutive) fill the depth-0 queue; then each wave of the ray tree reads like the algorithm:
//   intersect_closest -> shade_surface (local model; spawn shadow, reflection, refraction rays)
//   -> intersect_shadow -> accumulate -> compact_rays (children into the next wave's queue)
// and, for filters wider than the one-pixel box, accumulate keeps one frame slot per camera sample and a last
// stage, reconstruct, gathers each pixel from the samples around it (kernels/filter.h). The memory is sized by
// RayQueues (opencl/ray_queues.h: chunks, depth first); kernels are bound and launched by Kernels
// (opencl/kernels.h). Only counts are read back between waves. A Wavefront is one render; what outlives it (the
// device, the programs, the uploaded scene) is the OpenClRenderer's Session, which render_opencl uses once.
//
// A render covers a region of the image (render/region.h): the camera rays of its window (the region and the
// margin its filter reads) are generated with their pixels' indices in the whole image, the frame holds the window,
// and a wave's chunks end between frame slots, never inside one (chunk_end), so the sums a slot gets, and their
// order, do not depend on which other pixels share the render: each pixel is the same, bit for bit, as in a render
// of the whole image on the same device. An OpenClRenderer keeps one device's programs and scene for many regions.
#include "opencl/render_opencl.h"

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <optional>

#include "kernels/accumulate.h"
#include "kernels/camera.h"
#include "opencl/device_profile.h"
#include "opencl/device_scene.h"
#include "opencl/kernels.h"
#include "opencl/ray_queues.h"
#include "render/adaptive.h"
#include "render/gbuffer.h"
#include "render/region.h"
#include "scene/scene_features.h"
#include "util/errors.h"
#include "util/progress.h"
#include "util/run_limits.h"

namespace raytree {

// What an OpenClRenderer keeps across renders (render_opencl.h).
struct OpenClRenderer::Session {
  explicit Session(const std::string& device) : cl(device) {}
  OpenClSession cl;
  std::optional<Kernels> kernels;  // rebuilt when a render needs another variant or a program they lack
  bool uploaded = false;           // geometry holds the scene's BVH and primitives
  DeviceGeometry geometry;
  int light_samples = -1;     // the RenderOptions::light_samples of lights and shading; -1: none uploaded yet
  std::vector<Light> lights;  // render_lights, kept alive for the upload
  DeviceShadingData shading;
  double shading_upload_ms = 0.0;
};

namespace {

double ms_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
}

FrameWindow frame_window(const PixelRect& r, int image_width) {
  FrameWindow w{};
  w.x0 = uint(r.x0), w.y0 = uint(r.y0), w.width = uint(r.width()), w.height = uint(r.height());
  w.image_width = uint(image_width);
  return w;
}

class Wavefront {
 public:
  Wavefront(OpenClRenderer::Session& session, const Scene& scene, const RenderOptions& options, RenderStats& stats)
      : scene_(scene),
        options_(options),
        stats_(stats),
        sc_(render_constants(scene, options)),
        session_(session),
        cl_(session.cl),
        kernels_(session.kernels),
        geometry_(session.geometry),
        lights_(session.lights),
        shading_(session.shading) {}

  // The pixels of the options' region (render/region.h: render_region; the whole image by default), and their
  // G-buffer into options.gbuffer if asked for.
  Image render() {
    try {
      PixelRect region = render_region(scene_, options_);
      prepare();
      return render_pixels(region);
    } catch (const cl::Error& e) {
      cl_.fail(e);
    }
  }

  // Only what a render does before its first ray: the kernels built (or loaded) and the scene uploaded, into the
  // session (OpenClRenderer::prepare).
  void prepare_only() {
    try {
      prepare();
    } catch (const cl::Error& e) {
      cl_.fail(e);
    }
  }

 private:
  void prepare() {
    stats_.device = cl_.describe() + (options_.double_precision ? ", float64" : "") +
                    (options_.naive_intersection ? ", naive intersection" : "");
    check_gbuffer_options(options_);
    features_ = scene_features(scene_, sc_);
    refuse_known_faults();
    secondary_ = (features_ & (FEATURE_REFLECTION | FEATURE_REFRACTION)) != 0;
    if (!secondary_) sc_.max_depth = 0;  // nothing can spawn a child: the kernels then write no child slots
    auto [w, h] = render_size(scene_, options_);
    camera_ = render_camera(scene_, options_, w, h);
    filter_ = render_filter(scene_, options_);
    spp_ = camera_traced_samples(camera_);  // the rays per pixel: camera_.spp, or 1 in a progressive pass
    sample_slots_ = filter_gathers(filter_) ? spp_ : 1;
    build_kernels();
    upload_scene();
  }

  Image render_pixels(const PixelRect& region) {
    auto [w, h] = render_size(scene_, options_);
    int m = render_margin(scene_, options_);
    PixelRect win{std::max(0, region.x0 - m), std::max(0, region.y0 - m), std::min(w, region.x1 + m),
                  std::min(h, region.y1 + m)};
    window_ = frame_window(win, w);
    size_t pixels = win.pixels();
    // Chunks sized for the whole image, whatever the region: the same chunks as a whole render on this device.
    allocate(size_t(w) * size_t(h));

    auto t0 = std::chrono::steady_clock::now();
    if (options_.adaptive.on) {
      Image img = adaptive_supersample(
          win, options_.adaptive, [&](const std::vector<float4>& p) { return trace_points(p); }, stats_);
      stats_.render_ms = ms_since(t0);
      read_counters();
      finish_render_stats(stats_, scene_, options_, pixels, spp_, sc_.max_depth);
      return crop(img, win, region);
    }
    allocate_frame(pixels);
    Progress progress(options_.progress);
    size_t batch = queues_->chunk() / spp_;  // whole pixels: a pixel's samples never straddle two batches
    for (size_t first = 0; first < pixels; first += batch) {
      stop_if_cancelled();
      uint count = uint(std::min(batch, pixels - first));
      generate_camera_rays(uint(first), count);
      trace_wave(0, count * spp_);
      stats_.batches++;
      progress.update(double(first + count) / double(pixels));
    }
    Image img;
    if (sample_slots_ > 1) {
      reconstruct(region);
      img = read_frame(region.width(), region.height(), image_);
    } else {
      img = crop(read_frame(win.width(), win.height(), frame_), win, region);
    }
    read_gbuffer(win, region);
    stats_.render_ms = ms_since(t0);
    read_counters();
    finish_render_stats(stats_, scene_, options_, pixels, spp_, sc_.max_depth);
    return img;
  }

  // The pixels of `region` out of an image of the window `win`.
  static Image crop(const Image& img, const PixelRect& win, const PixelRect& region) {
    if (win == region) return img;
    Image out;
    out.width = region.width(), out.height = region.height();
    out.rgb.resize(3 * region.pixels());
    for (int y = 0; y < out.height; ++y) {
      const float* src = img.at(region.x0 - win.x0, y + region.y0 - win.y0);
      std::copy(src, src + 3 * size_t(out.width), &out.rgb[3 * size_t(y) * size_t(out.width)]);
    }
    return out;
  }

  uint shadow_slots() const { return sc_.shadow_slots; }

  // RenderOptions::cancel: drains the queue (the session stays usable) and throws RenderCancelled.
  void stop_if_cancelled() {
    if (!render_cancelled(options_)) return;
    cl_.queue.finish();
    kernels_->collect_times();
    if (features_ & FEATURE_SDF) read_sdf_counters();  // leave the session's counters at zero
    throw RenderCancelled();
  }

  void refuse_known_faults() const {
    bool packets = options_.choices.traversal == Traversal::packets;
    std::string fault = known_driver_fault(cl_.device, features_, !scene_.textures.empty(), packets);
    if (!fault.empty() && !known_fault_allowed()) throw RuntimeError(fault);
  }

  // The radiance of the camera rays through image points (adaptive supersampling), in chunks.
  std::vector<float3> trace_points(const std::vector<float4>& points) {
    cl_.doing = "uploading adaptive sample points";
    cl::Buffer pts = upload_buffer(cl_, points, "adaptive sample points");
    frame_ = cl::Buffer(cl_.context, CL_MEM_READ_WRITE, points.size() * sizeof(float4));
    cl_.queue.enqueueFillBuffer(frame_, make_float4(0, 0, 0, 0), 0, points.size() * sizeof(float4));
    size_t chunk = queues_->chunk();
    for (size_t first = 0; first < points.size(); first += chunk) {
      uint count = uint(std::min(chunk, points.size() - first));
      RayQueue& q = queues_->wave(0);
      KernelArgs<Kernel::generate_point_rays> a;
      a.cam = camera_, a.first = uint(first), a.count = count, a.points = pts;
      a.rays = q.rays, a.paths = q.paths, a.media = q.media;
      kernels_->launch(a, count);
      trace_wave(0, count);
      stats_.batches++;
    }
    cl_.doing = "reading back the adaptive samples";
    std::vector<float4> frame(points.size());
    cl_.queue.enqueueReadBuffer(frame_, CL_TRUE, 0, frame.size() * sizeof(float4), frame.data());
    std::vector<float3> out(points.size());
    for (size_t i = 0; i < frame.size(); ++i) out[i] = make_float3(frame[i].x, frame[i].y, frame[i].z);
    return out;
  }

  // Where the step of wave `wave`'s queue that starts at `off` ends: at most step() rays on (RayQueues::step: a
  // chunk, or less with glossy rays), moved back to the start of the frame slot whose items it would split (queues
  // are in slot order), unless that slot began at `off` (a slot with more items than a step is then split every
  // step() items from its start, as in any render on the device).
  uint chunk_end(size_t wave, uint off, uint count) {
    uint chunk = uint(queues_->step());
    if (count - off <= chunk) return count;
    uint end = off + chunk;
    cl_.doing = "reading the path states at a chunk's end";
    const uint block = 1024;
    std::vector<PathState> paths(block + 1);
    uint slot = 0;
    for (uint hi = end; hi > off;) {  // items [lo, hi] read, hi the first item of the next block scanned
      uint lo = hi - std::min(block, hi - off);
      queues_->read_paths(wave, lo, hi - lo + 1, paths.data());
      if (hi == end) slot = path_frame_slot(paths[hi - lo], window_, sample_slots_);
      for (uint i = hi; i > lo; --i)
        if (path_frame_slot(paths[i - 1 - lo], window_, sample_slots_) != slot) return i;
      hi = lo;
    }
    return end;
  }

  // Traces the `count` rays of wave `wave`'s queue, step by step (chunk_end), each step's children depth-first.
  void trace_wave(size_t wave, uint count) {
    for (uint off = 0, next = 0; off < count; off = next) {
      stop_if_cancelled();
      next = chunk_end(wave, off, count);
      uint n = next - off;
      RayQueue& q = queues_->wave(wave);
      bool coherent = wave == 0 && packets_;  // camera rays, and their shadow rays
      intersect_closest(q, off, n, coherent);
      shade_surface(q, off, n);
      intersect_shadow(n * shadow_slots(), coherent);
      accumulate(q, off, n);
      uint children = secondary_ ? compact_rays(n, queues_->wave(wave + 1)) : 0;
      kernels_->collect_times(stats_);
      if (features_ & FEATURE_SDF) read_sdf_counters();
      if (children) trace_wave(wave + 1, children);
    }
  }

  void build_kernels() {
    KernelVariant v;
    v.generic = options_.generic_kernels;
    v.features = stats_.features = options_.generic_kernels ? FEATURE_ALL : features_;
    v.double_precision = options_.double_precision;
    v.naive_intersection = options_.naive_intersection;
    v.extra = options_.extra_build_options;
    v.count_rays = options_.count_rays;
    media_ = (stats_.features & FEATURE_REFRACTION) != 0;  // the variant keeps medium stacks
    profile_ = device_profile(cl_, options_.choices);
    stats_.profile = profile_.describe();
    v.packets = profile_.packets;  // a single-ray device builds no packet kernels
    v.no_auto_vectorize = profile_.no_auto_vectorize;
    packets_ = v.has_packets();
    // Only the programs this render launches: compaction with secondary rays, reconstruction for gathering filters.
    std::vector<Stage> stages{Stage::generate_camera_rays, Stage::intersect_closest, Stage::shade_surface,
                              Stage::intersect_shadow, Stage::accumulate};
    if (secondary_) stages.push_back(Stage::compact_rays);
    if (sample_slots_ > 1 && !options_.adaptive.on) stages.push_back(Stage::reconstruct);
    // The session's programs serve while their variant is this render's and they hold every program it launches;
    // a rebuild of the same variant keeps the programs it had, so renders that alternate (a gathering filter or
    // not) do not rebuild each time.
    bool same_variant = kernels_ && kernel_build_options(kernels_->variant()) == kernel_build_options(v);
    std::vector<Stage> built;
    if (same_variant)
      for (const auto& [stage, ms] : kernels_->program_build_ms()) built.push_back(stage);
    bool missing = false;
    for (Stage st : stages)
      if (std::find(built.begin(), built.end(), st) == built.end()) missing = true, built.push_back(st);
    if (!same_variant || missing) kernels_.emplace(cl_, v, options_.kernel_cache, built);
    kernels_->set_work_groups(profile_.item_group, profile_.packet_group, profile_.gpu_shape);
    stats_.kernel_build_ms = kernels_->build_ms();
    for (auto& [stage, ms] : kernels_->program_build_ms()) stats_.program_build_ms.emplace_back(stage_name(stage), ms);
  }

  // Once per session; the shading data again when the light samples change.
  void upload_scene() {
    if (!session_.uploaded) geometry_ = upload_geometry(cl_, scene_, options_.bvh_quality, options_.bvh);
    session_.uploaded = true;
    stats_.bvh_build_ms = geometry_.build_ms;
    stats_.bvh_flatten_ms = geometry_.flatten_ms;
    stats_.bvh_depth = geometry_.bvh_depth;
    stats_.bvh_nodes = geometry_.num_nodes;
    stats_.geometry_bytes = geometry_.bytes;
    if (session_.light_samples != options_.light_samples) {
      auto t0 = std::chrono::steady_clock::now();
      lights_ = render_lights(scene_, options_);
      shading_ = upload_shading_data(cl_, scene_, lights_);
      session_.light_samples = options_.light_samples;
      session_.shading_upload_ms = ms_since(t0);
    }
    stats_.texture_bytes = shading_.texel_bytes;
    stats_.upload_ms = geometry_.upload_ms + session_.shading_upload_ms;
  }

  void allocate(size_t pixels) {
    QueuePlan plan;
    plan.pixels = pixels, plan.spp = spp_, plan.shadow_slots = shadow_slots(), plan.max_depth = sc_.max_depth;
    plan.child_slots = sc_.child_slots;
    plan.secondary = secondary_, plan.media = media_, plan.max_batch_pixels = options_.max_batch_pixels;
    plan.batch_rays = profile_.batch_rays, plan.step_bytes = profile_.step_bytes;
    queues_.emplace(cl_, plan);
    counters_ = counter_buffer(cl_, "ray counters");
  }

  // The frame of a region's window (its pixels), and its G-buffer.
  void allocate_frame(size_t pixels) {
    cl_.doing = "allocating the frame buffer";
    size_t slots_bytes = pixels * sample_slots_ * sizeof(float4);  // one slot per pixel, or per camera sample
    frame_ = cl::Buffer(cl_.context, CL_MEM_READ_WRITE, slots_bytes);
    if (options_.gbuffer) gbuffer_ = cl::Buffer(cl_.context, CL_MEM_WRITE_ONLY, pixels * sizeof(GBufferSample));
    cl_.queue.enqueueFillBuffer(frame_, make_float4(0, 0, 0, 0), 0, slots_bytes);
  }

  void generate_camera_rays(uint first, uint count) {
    RayQueue& q = queues_->wave(0);
    KernelArgs<Kernel::generate_camera_rays> a;
    a.cam = camera_, a.window = window_, a.first_pixel = first, a.count = count, a.tiled = uint(packets_);
    a.rays = q.rays, a.paths = q.paths, a.media = q.media;
    kernels_->launch(a, size_t(count) * spp_);
  }

  // packets: PACKET_SIZE consecutive rays per work-item (coherent rays).
  void intersect_closest(RayQueue& q, uint first, uint count, bool packets) {
    KernelArgs<Kernel::intersect_closest> a;
    a.first = first, a.count = count, a.rays = q.rays, a.hits = queues_->hits, a.geometry = &geometry_;
    if (!packets) {
      kernels_->launch(a, count);
      return;
    }
    KernelArgs<Kernel::intersect_closest_packet> p;
    p.first = first, p.count = count, p.rays = q.rays, p.hits = queues_->hits, p.geometry = &geometry_;
    kernels_->launch(p, (count + PACKET_SIZE - 1) / PACKET_SIZE);
  }

  void shade_surface(RayQueue& q, uint first, uint count) {
    KernelArgs<Kernel::shade_surface> a;
    a.first = first, a.count = count, a.rays = q.rays, a.paths = q.paths, a.media = q.media;
    a.hits = queues_->hits, a.sc = sc_, a.local_radiance = queues_->local_radiance;
    a.shadow_rays = queues_->shadow_rays, a.child_rays = queues_->child_rays, a.child_paths = queues_->child_paths;
    a.child_media = queues_->child_media, a.child_counts = queues_->child_counts, a.counters = counters_;
    a.shading = &shading_, a.geometry = &geometry_;
    a.gbuffer = gbuffer_;  // a null buffer without AOVs: no G-buffer writes
    a.gbuffer_sample_index = camera_gbuffer_sample(camera_);
    a.window = window_;
    kernels_->launch(a, count);
  }

  // packets: PACKET_SIZE items' rays toward one light per work-item, unless shadows are transmissive (those
  // follow each ray through the surfaces it crosses).
  void intersect_shadow(uint count, bool packets) {
    bool transmissive = (stats_.features & FEATURE_TRANSMISSIVE_SHADOWS) && sc_.transmissive_shadows;
    if (packets && !transmissive && count) {
      uint slots = shadow_slots(), items = count / slots;
      KernelArgs<Kernel::intersect_shadow_packet> a;
      a.count = count, a.slots = slots, a.shadow_rays = queues_->shadow_rays, a.counters = counters_;
      a.geometry = &geometry_;
      kernels_->launch(a, size_t((items + PACKET_SIZE - 1) / PACKET_SIZE) * slots);
      return;
    }
    KernelArgs<Kernel::intersect_shadow> a;
    a.count = count, a.shadow_rays = queues_->shadow_rays, a.materials = shading_.materials;
    a.transmissive = sc_.transmissive_shadows, a.counters = counters_, a.geometry = &geometry_;
    kernels_->launch(a, count);
  }

  void accumulate(RayQueue& q, uint first, uint count) {
    KernelArgs<Kernel::accumulate> a;
    a.first = first, a.count = count, a.shadow_slots = shadow_slots(), a.sample_slots = sample_slots_;
    a.paths = q.paths, a.local_radiance = queues_->local_radiance, a.shadow_rays = queues_->shadow_rays;
    a.frame = frame_, a.window = window_;
    kernels_->launch(a, count);
  }

  // The filtered pixels of `region` from the per-sample frame of the window, into image_.
  void reconstruct(const PixelRect& region) {
    cl_.doing = "allocating the reconstructed image";
    image_ = cl::Buffer(cl_.context, CL_MEM_READ_WRITE, region.pixels() * sizeof(float4));
    KernelArgs<Kernel::reconstruct> a;
    a.cam = camera_, a.filter = filter_, a.samples = frame_, a.window = window_, a.image = image_;
    a.out = frame_window(region, int(camera_.width));
    kernels_->launch(a, region.pixels());
    kernels_->collect_times(stats_);
  }

  // Compacts the live child slots of `items` shaded items into `out`; returns how many (the only read-back).
  uint compact_rays(uint items, RayQueue& out) {
    uint tiles = uint((items + SCAN_TILE - 1) / SCAN_TILE);
    RayQueues& w = *queues_;
    KernelArgs<Kernel::count_tiles> count;
    count.n = items, count.child_counts = w.child_counts, count.tile_counts = w.tile_counts;
    kernels_->launch(count, tiles);
    KernelArgs<Kernel::scan_tile_counts> scan;
    scan.num_tiles = tiles, scan.tile_counts = w.tile_counts, scan.total_out = w.total;
    kernels_->launch(scan, tiles);
    KernelArgs<Kernel::scatter_rays> scatter;
    scatter.n = items, scatter.child_slots = sc_.child_slots, scatter.child_counts = w.child_counts;
    scatter.slots = w.child_rays, scatter.slot_paths = w.child_paths;
    scatter.slot_media = w.child_media, scatter.tile_offsets = w.tile_counts;
    scatter.out_rays = out.rays, scatter.out_paths = out.paths, scatter.out_media = out.media;
    kernels_->launch(scatter, tiles);
    cl_.doing = "reading back the next wave's ray count";
    uint total = 0;
    cl_.queue.enqueueReadBuffer(w.total, CL_TRUE, 0, sizeof(uint), &total);
    return total;
  }

  Image read_frame(int w, int h, const cl::Buffer& buffer) {
    cl_.doing = "reading back the frame buffer";
    std::vector<float4> frame(size_t(w) * size_t(h));
    cl_.queue.enqueueReadBuffer(buffer, CL_TRUE, 0, frame.size() * sizeof(float4), frame.data());
    Image img;
    img.width = w;
    img.height = h;
    img.rgb.resize(3 * frame.size());
    for (size_t i = 0; i < frame.size(); ++i) {
      img.rgb[3 * i + 0] = frame[i].x;
      img.rgb[3 * i + 1] = frame[i].y;
      img.rgb[3 * i + 2] = frame[i].z;
    }
    return img;
  }

  // Read per chunk, so the 32-bit device counters cannot overflow over a long render.
  void read_sdf_counters() {
    if (!options_.count_rays) return;
    uint c[NUM_SDF_COUNTERS];
    read_and_reset_sdf_counters(cl_, geometry_, c);
    stats_.add_sdf_counters(c);
  }

  // Every pixel's G-buffer sample writes its pixel (a miss too), so the buffer needs no clearing. The window's
  // samples are read and the region's kept.
  void read_gbuffer(const PixelRect& win, const PixelRect& region) {
    if (!options_.gbuffer) return;
    cl_.doing = "reading back the G-buffer";
    std::vector<GBufferSample> all(win.pixels());
    cl_.queue.enqueueReadBuffer(gbuffer_, CL_TRUE, 0, all.size() * sizeof(GBufferSample), all.data());
    GBuffer& g = *options_.gbuffer;
    g.reset(region.width(), region.height());
    for (int y = region.y0; y < region.y1; ++y)
      for (int x = region.x0; x < region.x1; ++x)
        g.samples[size_t(y - region.y0) * size_t(g.width) + size_t(x - region.x0)] =
            all[size_t(y - win.y0) * size_t(win.width()) + size_t(x - win.x0)];
  }

  void read_counters() {
    if (!options_.count_rays) return;  // the kernels kept none (kernels/compat.h: COUNT)
    uint c[NUM_COUNTERS];
    read_counter_copies(cl_, counters_, "ray counters", NUM_COUNTERS, c, false);
    stats_.add_counters(c);
  }

  const Scene& scene_;
  const RenderOptions& options_;
  RenderStats& stats_;
  SceneConstants sc_;
  OpenClRenderer::Session& session_;
  OpenClSession& cl_;
  DeviceProfile profile_;  // this render's (device_profile: the same for the device unless the choices differ)
  std::optional<Kernels>& kernels_;
  DeviceGeometry& geometry_;
  std::vector<Light>& lights_;  // render_lights
  DeviceShadingData& shading_;
  std::optional<RayQueues> queues_;
  Camera camera_{};
  Filter filter_{};
  FrameWindow window_{};   // the pixels of the frame: the region being rendered and its margin
  uint sample_slots_ = 1;  // frame slots per pixel: 1 (box, summed in place) or spp (reconstruct gathers)
  uint features_ = 0;      // what the scene needs (scene_features.h)
  bool secondary_ = false;
  bool media_ = false;    // the kernel variant keeps medium stacks (FEATURE_REFRACTION)
  bool packets_ = false;  // camera rays and their shadow rays in packets (float32, robust intersection only)
  uint spp_ = 1;          // camera rays per pixel (camera_traced_samples)
  cl::Buffer counters_, frame_, image_;
  cl::Buffer gbuffer_;  // only when options_.gbuffer
};

}  // namespace

OpenClRenderer::OpenClRenderer(const Scene& scene, const std::string& device)
    : scene_(scene), session_(std::make_unique<Session>(device)) {}

OpenClRenderer::~OpenClRenderer() = default;

std::string OpenClRenderer::device() const { return session_->cl.describe(); }

Image OpenClRenderer::render(const RenderOptions& options, RenderStats* stats) {
  RenderStats local;
  RenderStats& s = stats ? *stats : local;
  s.backend = "opencl";
  auto [w, h] = render_size(scene_, options);
  check_image_size(w, h);
  return Wavefront(*session_, scene_, options, s).render();
}

void OpenClRenderer::prepare(const RenderOptions& options, RenderStats* stats) {
  RenderStats local;
  RenderStats& s = stats ? *stats : local;
  s.backend = "opencl";
  auto [w, h] = render_size(scene_, options);
  check_image_size(w, h);
  Wavefront(*session_, scene_, options, s).prepare_only();
}

Image render_opencl(const Scene& scene, const RenderOptions& options, RenderStats* stats) {
  auto [w, h] = render_size(scene, options);
  check_image_size(w, h);  // before opening the device, as ever
  return OpenClRenderer(scene, options.device).render(options, stats);
}

}  // namespace raytree
