// render.h: what a render takes and gives, for both backends: the OpenCL wavefront (opencl/render_opencl.h) and
// the Embree reference path (embree/render_embree.h), which shade with the same functions (kernels/shade.h).
#pragma once

#include <atomic>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "bvh/bvh_build.h"
#include "render/device_choices.h"
#include "scene/scene.h"

namespace raytree {

struct RayRecorder;
struct GBuffer;

// Adaptive supersampling (host/render/adaptive.h), instead of the n x n grid when `on`.
struct AdaptiveSampling {
  bool on = false;
  float threshold = 0.1f;   // split where the samples' largest per-channel spread exceeds this
  int depth = 2;            // at most this many splits deep (squares 1 / 2^depth of a pixel wide), 0 to 8
  int max_samples = 0;      // the cap on the samples charged to one pixel (shared ones once, see adaptive.h); 0: none
  bool centre = false;      // also trace each pixel's centre before the first split
  bool perceptual = false;  // compare display values (clamped, sRGB-encoded) instead of linear radiance
  bool neighbours = false;  // the first split also where one of the 8 neighbouring pixels exceeds the threshold
};

// A rectangle of pixels, [x0, x1) x [y0, y1), (0, 0) the top-left; empty when x1 <= x0 or y1 <= y0.
struct PixelRect {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  int width() const { return x1 > x0 ? x1 - x0 : 0; }
  int height() const { return y1 > y0 ? y1 - y0 : 0; }
  bool empty() const { return width() == 0 || height() == 0; }
  size_t pixels() const { return size_t(width()) * size_t(height()); }
  bool contains(int x, int y) const { return x >= x0 && x < x1 && y >= y0 && y < y1; }
  bool operator==(const PixelRect& o) const { return x0 == o.x0 && y0 == o.y0 && x1 == o.x1 && y1 == o.y1; }
};

struct RenderOptions {
  int width = 0, height = 0;      // 0: the scene's camera resolution
  int max_depth = -1;             // the ray tree's depth limit; -1: the scene's
  float min_weight = -1.0f;       // the ray tree's weight cutoff; < 0: the scene's
  std::string device;             // OpenCL device selector (see select_device)
  bool kernel_cache = true;       // the persistent program-binary cache
  bool generic_kernels = false;   // compile every feature in, not only the scene's (scene_features.h)
  DeviceChoices choices;          // OpenCL: overrides of the device profile's traversal and work-group size
  bool double_precision = false;  // OpenCL only: intersection and traversal in double (-DRT_DOUBLE; needs cl_khr_fp64)
  bool naive_intersection =
      false;  // OpenCL only: Moeller-Trumbore and plain slabs (-DRT_NAIVE_INTERSECT; comparisons only)
  // RenderStats' ray counters (rays by kind, depth and light, cuts, SDF marches). The kernels keep them with global
  // atomics that cost a quarter of shade_surface's time, so OpenCL counts only when asked (--stats, raytree bench,
  // the viewer's Mrays/s); the Embree path always counts (per-thread arrays). Unasked, OpenCL's counters are 0.
  bool count_rays = false;
  std::string extra_build_options;  // appended to the kernels' build options (benchmarks: a nonce for cold builds)
  bool progress = false;            // a progress line on stderr for renders longer than about a second
  BuildQuality bvh_quality = BuildQuality::medium;
  size_t max_batch_pixels = 0;  // 0: sized from the device's memory
  int spp = 0;                  // camera samples per pixel, a square; 0: the scene's (Scene::sampling)
  int sampling = -1;            // SAMPLING_REGULAR or SAMPLING_JITTERED; -1: the scene's
  int light_samples = 0;        // shadow rays per area or line light (light_sample_count); 0: each light's own
  int glossy_samples = 0;       // glossy rays per lobe of every rough Cook-Torrance material; 0: each material's own
  int filter = -1;              // FILTER_BOX, FILTER_TENT or FILTER_GAUSSIAN; -1: the scene's
  float filter_radius = 0.0f;   // pixels; 0: the scene's, else the filter's default
  AdaptiveSampling adaptive;
  bool ray_cones = true;  // texture antialiasing: each sample's ray cone box-filters the checker (kernels/cone.h)
  RayRecorder* recorder = nullptr;  // render_embree only, grid sampling only: where to record every ray it traces
  GBuffer* gbuffer =
      nullptr;  // where to write the primary-hit AOVs (host/render/gbuffer.h), if wanted; grid sampling only
  // The pixels to render (render/region.h): empty for the whole image. Each is the same, bit for bit, as in the
  // whole image's render; the image (and G-buffer) holds only them.
  PixelRect region;
  const Bvh* bvh =
      nullptr;  // OpenCL: a BVH already built for the scene at bvh_quality (devices of one render share it)
  // A progressive pass (raytree view): trace only camera sample `sample_index` of each pixel's spp grid, with the
  // ray, weight (1 / spp) and random numbers the whole render gives it, box-filtered. The passes 0 .. spp - 1 of
  // a render sum to its box-filtered image (kernels/camera.h: camera_traced_samples). The G-buffer can be asked
  // for only in the pass of its own sample (camera_gbuffer_sample). -1: every sample.
  int sample_index = -1;
  // When set and it becomes true, the render stops at its next batch, wave chunk or row and throws RenderCancelled
  // (raytree view: input during a long frame).
  const std::atomic<bool>* cancel = nullptr;
};

// What a render throws when RenderOptions::cancel stopped it; it leaves the renderer usable.
struct RenderCancelled : std::runtime_error {
  RenderCancelled() : std::runtime_error("render cancelled") {}
};

// Whether `o.cancel` asks the render to stop.
inline bool render_cancelled(const RenderOptions& o) { return o.cancel && o.cancel->load(std::memory_order_relaxed); }

// The rays of one render_embree by kind, for replay benchmarks (host/app/bench.h). Each list is in pixel order
// (row by row; within a pixel, its tree depth first), the same run after run, and holds as many rays as
// RenderStats counts: camera rays as primary, pass-through continuations (nested dielectrics) as
// refraction. camera_shadow[c * shadow_slots + j] is the shadow ray in slot j (kernels/shade.h) from the hit of
// camera ray c (pixel by pixel, spp per pixel), dead (dir.w < 0) where there is none: the coherent shadow rays
// of a 4x4 tile; it is left empty for renders of more than 1 spp.
enum RecordedKind { RECORDED_PRIMARY, RECORDED_SHADOW, RECORDED_REFLECTION, RECORDED_REFRACTION, NUM_RECORDED_KINDS };

struct RayRecorder {
  std::vector<Ray> kind[NUM_RECORDED_KINDS];
  std::vector<Ray> camera_shadow;
  void append(const RayRecorder& other);
};

// A linear RGB image; pixel (x, y) is at rgb[3 * (y * width + x)], (0, 0) top-left. A region of a larger image (a
// region render, render/region.h) says where it lies: at (x0, y0) of a full_width x full_height image (OpenEXR's data
// window inside its display window); full_width 0 means the image is whole.
struct Image {
  int width = 0, height = 0;
  std::vector<float> rgb;
  int x0 = 0, y0 = 0, full_width = 0, full_height = 0;
  bool is_region() const { return full_width > 0; }
  float* at(int x, int y) { return &rgb[3 * (size_t(y) * size_t(width) + size_t(x))]; }
  const float* at(int x, int y) const { return &rgb[3 * (size_t(y) * size_t(width) + size_t(x))]; }
};

struct RenderStats {
  std::string backend, device;
  std::string profile;  // OpenCL: the device profile in use (opencl/device_profile.h: DeviceProfile::describe)
  unsigned long long primary_rays = 0, shadow_rays = 0, reflection_rays = 0, refraction_rays = 0;
  unsigned long long cut_by_weight = 0, cut_by_depth = 0, total_internal = 0;
  std::vector<unsigned long long> shadow_rays_per_light;  // live shadow rays toward light j (the last counts the rest)
  double samples_per_pixel_mean = 0.0;
  int samples_per_pixel_max = 0;
  std::vector<unsigned long long> rays_per_depth;  // rays shaded at each depth of the tree
  int max_depth = 0;
  float min_weight = 0.0f;
  std::vector<std::pair<std::string, double>> stage_ms;  // per wavefront stage, summed over batches
  double bvh_build_ms = 0.0, bvh_flatten_ms = 0.0, upload_ms = 0.0, render_ms = 0.0;
  int batches = 0, bvh_depth = 0;
  uint features = 0;                                             // the kernel variant's FEATURE_* mask
  double kernel_build_ms = 0.0;                                  // building or loading the programs
  std::vector<std::pair<std::string, double>> program_build_ms;  // OpenCL: each program's build (or load) ms
  size_t bvh_nodes = 0;
  size_t geometry_bytes = 0;  // OpenCL: device memory of the BVH and the primitives (DeviceGeometry::bytes)
  size_t texture_bytes = 0;   // OpenCL: device memory of the texels, mip levels included (texture_buffers)
  void add_stage(const std::string& name, double ms);
  void add_counters(const uint* counters);  // NUM_COUNTERS device or host counters (kernels/types.h)
  // Sphere tracing (kernels/sdf.h): marches through SDF bounds, their steps, the most steps of one, capped ones.
  unsigned long long sdf_marches = 0, sdf_steps = 0, sdf_max_steps = 0, sdf_capped = 0;
  void add_sdf_counters(const unsigned long long* c);  // NUM_SDF_COUNTERS (kernels/types.h: COUNTER_SDF_*)
  void add_sdf_counters(const uint* c);                // the same from 32-bit device or host counters
  // Adds another worker's rays, counters and stage times of the same render (farm/render_devices.h).
  void add_render(const RenderStats& other);
  unsigned long long total_rays() const { return primary_rays + shadow_rays + reflection_rays + refraction_rays; }
};

// The lights of a render: the scene's, with the options' light sample count applied (light_sample_count).
std::vector<Light> render_lights(const Scene& scene, const RenderOptions& o);

// The camera samples per pixel of a render (a square from 1 to kMaxSpp) and their placement; adaptive renders
// trace one camera ray per point they ask for.
int render_spp(const Scene& scene, const RenderOptions& o);
uint render_sampling(const Scene& scene, const RenderOptions& o);

// The reconstruction filter of a render (kernels/filter.h), and whether it needs one frame slot per camera sample
// and the reconstruct stage (every filter but the one-pixel box, which sums each pixel's samples in place).
// Adaptive renders take only the one-pixel box; a progressive pass (RenderOptions::sample_index) is the box.
Filter render_filter(const Scene& scene, const RenderOptions& o);
inline bool filter_gathers(const Filter& f) { return !(f.type == FILTER_BOX && f.radius == 0.5f); }

// The device camera of a render of width x height pixels: make_camera with the render's sampling and its
// progressive pass (RenderOptions::sample_index; InputError if that is not a sample of the grid, is combined with
// adaptive sampling, or asks for the G-buffer in another sample's pass).
Camera render_camera(const Scene& scene, const RenderOptions& o, int width, int height);

// The scene constants of a render: the scene's, with the options' depth limit, the shadow slots of
// render_lights, and the weight cutoff divided by spp (a camera sample starts at weight 1 / spp, so the ray
// tree of each sample is the one a single sample would have).
SceneConstants render_constants(const Scene& scene, const RenderOptions& o);

// The weight cutoff of a render, per camera sample: the options', else the scene's.
inline float render_min_weight(const Scene& scene, const RenderOptions& o) {
  return o.min_weight >= 0.0f ? o.min_weight : scene.ray_tree.min_weight;
}

// What both backends report at the end of a render of `pixels` pixels at spp camera samples each (the samples it
// traces: 1 in a progressive pass, camera_traced_samples): a grid render's camera rays and samples per pixel
// (adaptive_supersample reports an adaptive render's), the ray tree's depth limit and its weight cutoff.
void finish_render_stats(RenderStats& st, const Scene& scene, const RenderOptions& o, size_t pixels, uint spp,
                         uint max_depth);

// Throws InputError if the options ask for a G-buffer that the render cannot give (adaptive sampling).
void check_gbuffer_options(const RenderOptions& o);

// All textures of a scene in one texel buffer, as the kernels read them (kernels/surface.h).
struct TextureBuffers {
  std::vector<TextureInfo> info;
  std::vector<float4> texels;
};
TextureBuffers texture_buffers(const Scene& scene);

// The resolution a render will use.
inline std::pair<int, int> render_size(const Scene& scene, const RenderOptions& o) {
  return {o.width > 0 ? o.width : scene.camera.width, o.height > 0 ? o.height : scene.camera.height};
}

}  // namespace raytree
