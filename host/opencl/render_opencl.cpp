// render_opencl.cpp: the OpenCL wavefront. For each batch of whole pixels, their camera rays (spp per pixel,
// consecutive) fill the depth-0 queue;
// then each wave of the ray tree reads like the algorithm:
//   intersect_closest -> shade_surface (local model; spawn shadow, reflection, refraction rays)
//   -> intersect_shadow -> accumulate -> compact_rays (children into the next wave's queue)
// and, for filters wider than the one-pixel box, accumulate keeps one frame slot per camera sample and a last
// stage, reconstruct, gathers each pixel from the samples around it (kernels/filter.h).
// Waves run over chunks of at most `chunk_` rays, so every buffer is sized by construction: a chunk of n
// rays has at most 2n children, which is the capacity of each wave's queue; the next wave is traced
// depth-first before the next chunk. Only counts are read back between waves.
#include <algorithm>
#include <chrono>

#include "kernels/bvh4.h"
#include "kernels/camera.h"
#include "opencl/device_scene.h"
#include "opencl/program_loader.h"
#include "opencl/render_opencl.h"
#include "render/adaptive.h"
#include "render/gbuffer.h"
#include "render/render.h"
#include "scene/scene_features.h"
#include "util/errors.h"
#include "util/progress.h"
#include "util/run_limits.h"

namespace raytree {
namespace {

constexpr size_t kGroupSize = 64;   // every launch; compact_rays.cl's SCAN_GROUP
constexpr size_t kScanTile = 512;   // compact_rays.cl's SCAN_TILE
constexpr size_t kPacketGroup = 8;  // packet kernels: packets per work-group
const char* const kStages[] = {"generate_camera_rays", "intersect_closest", "shade_surface", "intersect_shadow",
                               "accumulate",           "compact_rays",      "reconstruct"};

double ms_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
}

// A wave's rays and their states; media (the medium stacks) only in variants with FEATURE_REFRACTION (else a
// null buffer, which the kernels never touch).
struct RayQueue {
  cl::Buffer rays, paths, media;
};

class Wavefront {
 public:
  Wavefront(const Scene& scene, const RenderOptions& options, RenderStats& stats)
      : scene_(scene), options_(options), stats_(stats), sc_(render_constants(scene, options)), cl_(options.device) {}

  Image render() {
    try {
      return render_all();
    } catch (const cl::Error& e) {
      cl_.fail(e);
    }
  }

 private:
  Image render_all() {
    stats_.device = cl_.describe() + (options_.double_precision ? ", float64" : "") +
                    (options_.naive_intersection ? ", naive intersection" : "");
    check_gbuffer_options(options_);
    features_ = scene_features(scene_, sc_);
    secondary_ = (features_ & (FEATURE_REFLECTION | FEATURE_REFRACTION)) != 0;
    if (!secondary_) sc_.max_depth = 0;  // nothing can spawn a child: the kernels then write no child slots
    build_kernels();
    upload_scene();
    auto [w, h] = render_size(scene_, options_);
    camera_ = render_camera(scene_, options_, w, h);
    filter_ = render_filter(scene_, options_);
    spp_ = camera_.spp;
    sample_slots_ = filter_gathers(filter_) ? spp_ : 1;
    size_t pixels = size_t(w) * size_t(h);
    chunk_ = chunk_size(pixels);
    allocate(pixels);

    auto t0 = std::chrono::steady_clock::now();
    if (options_.adaptive.on) {
      Image img = adaptive_supersample(
          w, h, options_.adaptive, [&](const std::vector<float4>& p) { return trace_points(p); }, stats_);
      stats_.render_ms = ms_since(t0);
      read_counters();
      return img;
    }
    Progress progress(options_.progress);
    size_t batch = chunk_ / spp_;  // whole pixels: a pixel's samples never straddle two batches
    for (size_t first = 0; first < pixels; first += batch) {
      uint count = uint(std::min(batch, pixels - first));
      generate_camera_rays(uint(first), count);
      trace_wave(0, count * spp_);
      stats_.batches++;
      progress.update(double(first + count) / double(pixels));
    }
    if (sample_slots_ > 1) reconstruct(pixels);
    Image img = read_frame(w, h, sample_slots_ > 1 ? image_ : frame_);
    read_gbuffer(w, h);
    stats_.render_ms = ms_since(t0);
    stats_.primary_rays = pixels * spp_;
    stats_.samples_per_pixel_mean = double(spp_);
    stats_.samples_per_pixel_max = int(spp_);
    read_counters();
    return img;
  }

  uint shadow_slots() const { return sc_.shadow_slots; }

  // The radiance of the camera rays through image points (adaptive supersampling), in chunks of chunk_.
  std::vector<float3> trace_points(const std::vector<float4>& points) {
    cl_.doing = "uploading adaptive sample points";
    cl::Buffer pts = upload_buffer(cl_, points, "adaptive sample points");
    frame_ = cl::Buffer(cl_.context, CL_MEM_READ_WRITE, points.size() * sizeof(float4));
    cl_.queue.enqueueFillBuffer(frame_, make_float4(0, 0, 0, 0), 0, points.size() * sizeof(float4));
    for (size_t first = 0; first < points.size(); first += chunk_) {
      uint count = uint(std::min(chunk_, points.size() - first));
      RayQueue& q = queue_at(0);
      args("generate_point_rays", camera_, uint(first), count, pts, q.rays, q.paths, q.media);
      launch("generate_camera_rays", "generate_point_rays", count);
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

  // Traces the `count` rays of wave `wave`'s queue, chunk by chunk, each chunk's children depth-first.
  void trace_wave(size_t wave, uint count) {
    for (uint off = 0; off < count; off += uint(chunk_)) {
      uint n = std::min(uint(chunk_), count - off);
      RayQueue& q = queue_at(wave);
      bool coherent = wave == 0 && packets_;  // camera rays, and their shadow rays
      intersect_closest(q, off, n, coherent);
      shade_surface(q, off, n);
      intersect_shadow(n * shadow_slots(), coherent);
      accumulate(q, off, n);
      uint children = secondary_ ? compact_rays(2 * n, queue_at(wave + 1)) : 0;
      collect_stage_times();
      if (features_ & FEATURE_SDF) read_sdf_counters();
      if (children) trace_wave(wave + 1, children);
    }
  }

  void build_kernels() {
    auto t0 = std::chrono::steady_clock::now();
    stats_.features = options_.generic_kernels ? FEATURE_ALL : features_;
    media_ = (stats_.features & FEATURE_REFRACTION) != 0;
    if (options_.double_precision) require_fp64(cl_.device, "--precision double");
    packets_ =
        options_.packets && !options_.double_precision && !options_.naive_intersection;  // packets: float32, robust
    std::string precision = std::string(options_.double_precision ? " -DRT_DOUBLE" : "") +
                            (options_.naive_intersection ? " -DRT_NAIVE_INTERSECT" : "");
    ProgramLoader loader(cl_.context, cl_.device, options_.kernel_cache,
                         (options_.generic_kernels ? "" : feature_build_option(stats_.features)) + precision + " " +
                             options_.extra_build_options);
    for (const char* stage : kStages) {
      cl_.doing = std::string("building kernels/") + stage + ".cl";
      cl::Program program = loader.load(std::string(stage) + ".cl");
      std::vector<cl::Kernel> ks;
      program.createKernels(&ks);
      for (cl::Kernel& k : ks) kernels_.emplace_back(k.getInfo<CL_KERNEL_FUNCTION_NAME>(), k);
    }
    stats_.kernel_build_ms = ms_since(t0);
  }

  cl::Kernel& kernel(const std::string& name) {
    for (auto& [n, k] : kernels_)
      if (n == name || n == name + '\0') return k;
    throw RuntimeError("no kernel " + name);
  }

  void upload_scene() {
    geometry_ = upload_geometry(cl_, scene_, options_.bvh_quality);
    stats_.bvh_build_ms = geometry_.build_ms;
    stats_.bvh_flatten_ms = geometry_.flatten_ms;
    stats_.bvh_depth = geometry_.bvh_depth;
    stats_.bvh_nodes = geometry_.num_nodes;
    stats_.geometry_bytes = geometry_.bytes;
    stats_.max_depth = int(sc_.max_depth);
    stats_.min_weight = render_min_weight(scene_, options_);
    auto t0 = std::chrono::steady_clock::now();
    materials_ = upload_buffer(cl_, scene_.materials, "materials");
    lights_host_ = render_lights(scene_, options_);  // kept: the upload may read it after this returns
    lights_ = upload_buffer(cl_, lights_host_, "lights");
    attributes_ = upload_buffer(cl_, scene_.triangle_attributes, "triangle attributes");
    TextureBuffers tex = texture_buffers(scene_);
    textures_ = upload_buffer(cl_, tex.info, "texture descriptors");
    texels_ = upload_buffer(cl_, tex.texels, "texels");
    stats_.texture_bytes = tex.texels.size() * sizeof(float4);
    cl_.queue.finish();
    stats_.upload_ms = geometry_.upload_ms + ms_since(t0);
  }

  // Device bytes of one ray's state in a queue: its ray, path state and, in variants that keep one, medium stack.
  size_t ray_state_bytes() const { return sizeof(Ray) + sizeof(PathState) + (media_ ? sizeof(MediumStack) : 0); }

  // Device bytes per ray of a chunk: its scratch plus one wave queue for each level the tree may reach.
  size_t bytes_per_chunk_ray(size_t levels) const {
    size_t queue = (secondary_ ? 2 : 1) * ray_state_bytes();
    size_t scratch = sizeof(Hit) + sizeof(float4) + shadow_slots() * sizeof(ShadowRay) + (secondary_ ? queue : 0);
    return scratch + levels * queue;
  }

  // The most rays per chunk whose buffers fit a quarter of the device memory and its largest allocation: a whole
  // number of pixels' camera samples.
  size_t chunk_size(size_t pixels) const {
    if (options_.max_batch_pixels) return std::min(pixels, options_.max_batch_pixels) * spp_;
    size_t rays = pixels * spp_;
    size_t levels = secondary_ ? 2 * (size_t(sc_.max_depth) + 1) : 1;
    size_t by_memory = size_t(cl_.device.global_mem / 4) / bytes_per_chunk_ray(levels);
    size_t biggest = std::max({2 * sizeof(PathState), std::max<size_t>(1, shadow_slots()) * sizeof(ShadowRay)});
    size_t by_alloc = size_t(cl_.device.max_alloc) / biggest;
    size_t chunk = std::min({rays, by_memory, by_alloc, size_t(1) << 20});
    chunk = std::max<size_t>(kGroupSize, chunk / kGroupSize * kGroupSize);
    return std::max<size_t>(spp_, chunk / spp_ * spp_);
  }

  void allocate(size_t pixels) {
    cl_.doing = "allocating the wavefront queues";
    size_t shadow = std::max<size_t>(1, chunk_ * shadow_slots());
    hits_ = cl::Buffer(cl_.context, CL_MEM_READ_WRITE, chunk_ * sizeof(Hit));
    local_radiance_ = cl::Buffer(cl_.context, CL_MEM_READ_WRITE, chunk_ * sizeof(float4));
    shadow_rays_ = cl::Buffer(cl_.context, CL_MEM_READ_WRITE, shadow * sizeof(ShadowRay));
    size_t slots = secondary_ ? 2 * chunk_ : 1;  // no child slots without secondary rays
    child_rays_ = cl::Buffer(cl_.context, CL_MEM_READ_WRITE, slots * sizeof(Ray));
    child_paths_ = cl::Buffer(cl_.context, CL_MEM_READ_WRITE, slots * sizeof(PathState));
    if (media_) child_media_ = cl::Buffer(cl_.context, CL_MEM_READ_WRITE, slots * sizeof(MediumStack));
    tile_counts_ = cl::Buffer(cl_.context, CL_MEM_READ_WRITE, ((slots + kScanTile - 1) / kScanTile) * sizeof(uint));
    counters_ = cl::Buffer(cl_.context, CL_MEM_READ_WRITE, NUM_COUNTERS * sizeof(uint));
    total_ = cl::Buffer(cl_.context, CL_MEM_READ_WRITE, sizeof(uint));
    size_t slots_bytes = pixels * sample_slots_ * sizeof(float4);  // one slot per pixel, or per camera sample
    frame_ = cl::Buffer(cl_.context, CL_MEM_READ_WRITE, slots_bytes);
    if (options_.gbuffer) gbuffer_ = cl::Buffer(cl_.context, CL_MEM_WRITE_ONLY, pixels * sizeof(GBufferSample));
    cl_.queue.enqueueFillBuffer(counters_, uint(0), 0, NUM_COUNTERS * sizeof(uint));
    cl_.queue.enqueueFillBuffer(frame_, make_float4(0, 0, 0, 0), 0, slots_bytes);
  }

  // The queue of wave `wave`, allocated when first reached (most scenes never reach deep waves).
  RayQueue& queue_at(size_t wave) {
    while (queues_.size() <= wave) {
      cl_.doing = "allocating the queue of wave " + std::to_string(queues_.size());
      size_t capacity = secondary_ ? 2 * chunk_ : chunk_;
      queues_.push_back(
          {cl::Buffer(cl_.context, CL_MEM_READ_WRITE, capacity * sizeof(Ray)),
           cl::Buffer(cl_.context, CL_MEM_READ_WRITE, capacity * sizeof(PathState)),
           media_ ? cl::Buffer(cl_.context, CL_MEM_READ_WRITE, capacity * sizeof(MediumStack)) : cl::Buffer()});
    }
    return queues_[wave];
  }

  cl_uint set_geometry_args(cl::Kernel& k, cl_uint i) { return geometry_.set_args(k, i); }

  template <class... Args>
  cl::Kernel& args(const char* name, const Args&... a) {
    cl::Kernel& k = kernel(name);
    cl_uint i = 0;
    (k.setArg(i++, a), ...);
    return k;
  }

  void launch(const char* stage, const char* name, size_t items, size_t global = 0) {
    if (items == 0) return;
    cl_.doing = std::string("launching kernel ") + name;
    if (global == 0) global = (items + kGroupSize - 1) / kGroupSize * kGroupSize;
    cl::Event ev;
    cl_.queue.enqueueNDRangeKernel(kernel(name), cl::NullRange, cl::NDRange(global), cl::NDRange(kGroupSize), nullptr,
                                   &ev);
    events_.emplace_back(stage, ev);
  }

  // `packets` work-items of packet kernels, in small work-groups (each item is a whole packet's work).
  void launch_packets(const char* stage, const char* name, size_t packets) {
    if (packets == 0) return;
    size_t global = (packets + kPacketGroup - 1) / kPacketGroup * kPacketGroup;
    cl_.doing = std::string("launching kernel ") + name;
    cl::Event ev;
    cl_.queue.enqueueNDRangeKernel(kernel(name), cl::NullRange, cl::NDRange(global), cl::NDRange(kPacketGroup), nullptr,
                                   &ev);
    events_.emplace_back(stage, ev);
  }

  void generate_camera_rays(uint first, uint count) {
    RayQueue& q = queue_at(0);
    args("generate_camera_rays", camera_, first, count, uint(packets_), q.rays, q.paths, q.media);
    launch("generate_camera_rays", "generate_camera_rays", size_t(count) * spp_);
  }

  // packets: PACKET_SIZE consecutive rays per work-item (coherent rays).
  void intersect_closest(RayQueue& q, uint first, uint count, bool packets) {
    const char* name = packets ? "intersect_closest_packet" : "intersect_closest";
    set_geometry_args(args(name, first, count, q.rays, hits_), 4);
    if (packets)
      launch_packets("intersect_closest", name, (count + PACKET_SIZE - 1) / PACKET_SIZE);
    else
      launch("intersect_closest", name, count);
  }

  void shade_surface(RayQueue& q, uint first, uint count) {
    cl::Kernel& k =
        args("shade_surface", first, count, q.rays, q.paths, q.media, hits_, sc_, local_radiance_, shadow_rays_,
             child_rays_, child_paths_, child_media_, counters_, materials_, lights_, attributes_, textures_, texels_);
    cl_uint i = set_geometry_args(k, 18);
    if (options_.gbuffer)
      k.setArg(i, gbuffer_);
    else
      k.setArg(i, sizeof(cl_mem), nullptr);  // a null pointer: no G-buffer writes
    k.setArg(i + 1, camera_gbuffer_sample(camera_));
    launch("shade_surface", "shade_surface", count);
  }

  // packets: PACKET_SIZE items' rays toward one light per work-item, unless shadows are transmissive (those
  // follow each ray through the surfaces it crosses).
  void intersect_shadow(uint count, bool packets) {
    bool transmissive = (stats_.features & FEATURE_TRANSMISSIVE_SHADOWS) && sc_.transmissive_shadows;
    if (packets && !transmissive && count) {
      uint slots = shadow_slots(), items = count / slots;
      set_geometry_args(args("intersect_shadow_packet", count, slots, shadow_rays_, counters_), 4);
      launch_packets("intersect_shadow", "intersect_shadow_packet",
                     size_t((items + PACKET_SIZE - 1) / PACKET_SIZE) * slots);
      return;
    }
    set_geometry_args(args("intersect_shadow", count, shadow_rays_, materials_, sc_.transmissive_shadows, counters_),
                      5);
    launch("intersect_shadow", "intersect_shadow", count);
  }

  void accumulate(RayQueue& q, uint first, uint count) {
    args("accumulate", first, count, shadow_slots(), sample_slots_, q.paths, local_radiance_, shadow_rays_, frame_);
    launch("accumulate", "accumulate", count);
  }

  // The filtered image of the per-sample frame, into image_.
  void reconstruct(size_t pixels) {
    cl_.doing = "allocating the reconstructed image";
    image_ = cl::Buffer(cl_.context, CL_MEM_READ_WRITE, pixels * sizeof(float4));
    args("reconstruct", camera_, filter_, frame_, image_);
    launch("reconstruct", "reconstruct", pixels);
    collect_stage_times();
  }

  // Compacts the live ones of `slots` child slots into `out`; returns how many (the only read-back).
  uint compact_rays(uint slots, RayQueue& out) {
    uint tiles = uint((slots + kScanTile - 1) / kScanTile);
    args("count_tiles", slots, child_rays_, tile_counts_);
    launch("compact_rays", "count_tiles", slots, size_t(tiles) * kGroupSize);
    args("scan_tile_counts", tiles, tile_counts_, total_);
    launch("compact_rays", "scan_tile_counts", 1, kGroupSize);
    args("scatter_rays", slots, child_rays_, child_paths_, child_media_, tile_counts_, out.rays, out.paths, out.media);
    launch("compact_rays", "scatter_rays", slots, size_t(tiles) * kGroupSize);
    cl_.doing = "reading back the next wave's ray count";
    uint total = 0;
    cl_.queue.enqueueReadBuffer(total_, CL_TRUE, 0, sizeof(uint), &total);
    return total;
  }

  void collect_stage_times() {
    cl_.doing = "reading kernel profiling events";
    cl_.queue.finish();
    for (auto& [stage, ev] : events_) {
      cl_ulong start = ev.getProfilingInfo<CL_PROFILING_COMMAND_START>();
      cl_ulong end = ev.getProfilingInfo<CL_PROFILING_COMMAND_END>();
      stats_.add_stage(stage, double(end - start) * 1e-6);
    }
    events_.clear();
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
    uint c[NUM_SDF_COUNTERS];
    read_and_reset_sdf_counters(cl_, geometry_, c);
    unsigned long long wide[NUM_SDF_COUNTERS];
    for (int k = 0; k < NUM_SDF_COUNTERS; ++k) wide[k] = c[k];
    stats_.add_sdf_counters(wide);
  }

  // Every pixel's G-buffer sample writes its pixel (a miss too), so the buffer needs no clearing.
  void read_gbuffer(int w, int h) {
    if (!options_.gbuffer) return;
    cl_.doing = "reading back the G-buffer";
    options_.gbuffer->reset(w, h);
    cl_.queue.enqueueReadBuffer(gbuffer_, CL_TRUE, 0, options_.gbuffer->samples.size() * sizeof(GBufferSample),
                                options_.gbuffer->samples.data());
  }

  void read_counters() {
    cl_.doing = "reading the ray counters";
    uint c[NUM_COUNTERS];
    cl_.queue.enqueueReadBuffer(counters_, CL_TRUE, 0, sizeof c, c);
    stats_.add_counters(c);
  }

  const Scene& scene_;
  const RenderOptions& options_;
  RenderStats& stats_;
  SceneConstants sc_;
  OpenClSession cl_;
  DeviceGeometry geometry_;
  std::vector<std::pair<std::string, cl::Kernel>> kernels_;
  std::vector<std::pair<const char*, cl::Event>> events_;
  Camera camera_{};
  Filter filter_{};
  uint sample_slots_ = 1;  // frame slots per pixel: 1 (box, summed in place) or spp (reconstruct gathers)
  uint features_ = 0;      // what the scene needs (scene_features.h)
  bool secondary_ = false;
  bool media_ = false;
  bool packets_ = false;  // camera rays and their shadow rays in packets (float32, robust intersection only)  // the
                          // kernel variant keeps medium stacks (FEATURE_REFRACTION)
  size_t chunk_ = 0;      // rays per chunk, a multiple of spp_
  uint spp_ = 1;
  std::vector<Light> lights_host_;
  cl::Buffer materials_, lights_, attributes_, textures_, texels_;
  std::vector<RayQueue> queues_;
  cl::Buffer hits_, local_radiance_, shadow_rays_, child_rays_, child_paths_, child_media_, tile_counts_, counters_,
      total_, frame_, image_;
  cl::Buffer gbuffer_;  // only when options_.gbuffer
};

}  // namespace

Image render_opencl(const Scene& scene, const RenderOptions& options, RenderStats* stats) {
  RenderStats local;
  RenderStats& s = stats ? *stats : local;
  s.backend = "opencl";
  auto [w, h] = render_size(scene, options);
  check_image_size(w, h);
  return Wavefront(scene, options, s).render();
}

}  // namespace raytree
