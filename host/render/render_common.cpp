// render_common.cpp: what both backends share on the host: statistics and the render constants.
#include <algorithm>
#include <cmath>

#include "kernels/camera.h"
#include "util/errors.h"

#include "render/render.h"

namespace raytree {

void RenderStats::add_stage(const std::string& name, double ms) {
  for (auto& [n, t] : stage_ms)
    if (n == name) {
      t += ms;
      return;
    }
  stage_ms.emplace_back(name, ms);
}

void RenderStats::add_counters(const uint* c) {
  shadow_rays += c[COUNTER_SHADOW];
  reflection_rays += c[COUNTER_REFLECTION];
  refraction_rays += c[COUNTER_REFRACTION];
  cut_by_weight += c[COUNTER_CUT_BY_WEIGHT];
  cut_by_depth += c[COUNTER_CUT_BY_DEPTH];
  total_internal += c[COUNTER_TOTAL_INTERNAL];
  rays_per_depth.resize(MAX_TREE_DEPTH + 1, 0);
  for (int d = 0; d <= MAX_TREE_DEPTH; ++d) rays_per_depth[size_t(d)] += c[COUNTER_DEPTH_BASE + d];
  while (!rays_per_depth.empty() && rays_per_depth.back() == 0) rays_per_depth.pop_back();
  shadow_rays_per_light.resize(MAX_COUNTED_LIGHTS, 0);
  for (int j = 0; j < MAX_COUNTED_LIGHTS; ++j) shadow_rays_per_light[size_t(j)] += c[COUNTER_LIGHT_BASE + j];
}

void RenderStats::add_sdf_counters(const uint* c) {
  unsigned long long wide[NUM_SDF_COUNTERS];
  for (int k = 0; k < NUM_SDF_COUNTERS; ++k) wide[k] = c[k];
  add_sdf_counters(wide);
}

void RenderStats::add_sdf_counters(const unsigned long long* c) {
  sdf_marches += c[COUNTER_SDF_MARCHES];
  sdf_steps += c[COUNTER_SDF_STEPS];
  sdf_max_steps = std::max(sdf_max_steps, c[COUNTER_SDF_MAX_STEPS]);
  sdf_capped += c[COUNTER_SDF_CAPPED];
}

void RenderStats::add_render(const RenderStats& o) {
  primary_rays += o.primary_rays, shadow_rays += o.shadow_rays, reflection_rays += o.reflection_rays;
  refraction_rays += o.refraction_rays, cut_by_weight += o.cut_by_weight, cut_by_depth += o.cut_by_depth;
  total_internal += o.total_internal;
  auto add_vector = [](std::vector<unsigned long long>& a, const std::vector<unsigned long long>& b) {
    a.resize(std::max(a.size(), b.size()), 0);
    for (size_t i = 0; i < b.size(); ++i) a[i] += b[i];
  };
  add_vector(shadow_rays_per_light, o.shadow_rays_per_light);
  add_vector(rays_per_depth, o.rays_per_depth);
  samples_per_pixel_mean = o.samples_per_pixel_mean;
  samples_per_pixel_max = std::max(samples_per_pixel_max, o.samples_per_pixel_max);
  max_depth = o.max_depth, min_weight = o.min_weight;
  for (const auto& [name, ms] : o.stage_ms) add_stage(name, ms);
  batches += o.batches;
  sdf_marches += o.sdf_marches, sdf_steps += o.sdf_steps, sdf_capped += o.sdf_capped;
  sdf_max_steps = std::max(sdf_max_steps, o.sdf_max_steps);
}

void RayRecorder::append(const RayRecorder& other) {
  for (int k = 0; k < NUM_RECORDED_KINDS; ++k)
    kind[k].insert(kind[k].end(), other.kind[k].begin(), other.kind[k].end());
  camera_shadow.insert(camera_shadow.end(), other.camera_shadow.begin(), other.camera_shadow.end());
}

std::vector<Light> render_lights(const Scene& scene, const RenderOptions& o) {
  std::vector<Light> lights = scene.lights;
  for (Light& l : lights)
    l.samples = o.light_samples > 0 ? light_sample_count(l.type, o.light_samples) : std::max(1u, l.samples);
  return lights;
}

int render_spp(const Scene& scene, const RenderOptions& o) {
  if (o.adaptive.on) return 1;
  int spp = o.spp > 0 ? o.spp : scene.sampling.spp;
  int n = int(std::lround(std::sqrt(double(spp))));
  if (spp < 1 || spp > kMaxSpp || n * n != spp)
    throw InputError("samples per pixel must be a square from 1 to " + std::to_string(kMaxSpp) + ", not " +
                     std::to_string(spp));
  return spp;
}

uint render_sampling(const Scene& scene, const RenderOptions& o) {
  return o.sampling >= 0 ? uint(o.sampling) : scene.sampling.mode;
}

// The default radius of each filter type, in pixels.
static float default_filter_radius(uint type) {
  return type == FILTER_TENT ? 1.0f : type == FILTER_GAUSSIAN ? 1.5f : 0.5f;
}

Filter render_filter(const Scene& scene, const RenderOptions& o) {
  const SamplingSettings& s = scene.sampling;
  Filter f{};
  if (o.sample_index >= 0) {  // a progressive pass: each pixel is its own sample (RenderOptions::sample_index)
    f.type = FILTER_BOX, f.radius = 0.5f, f.alpha = 1.0f / (2.0f * s.filter_sigma * s.filter_sigma);
    return f;
  }
  f.type = o.filter >= 0 ? uint(o.filter) : s.filter;
  f.radius = o.filter_radius > 0.0f                   ? o.filter_radius
             : o.filter < 0 && s.filter_radius > 0.0f ? s.filter_radius
                                                      : default_filter_radius(f.type);
  f.alpha = 1.0f / (2.0f * s.filter_sigma * s.filter_sigma);
  if (!(f.radius >= 0.5f && f.radius <= 8.0f)) throw InputError("the filter radius must be from 0.5 to 8 pixels");
  if (o.adaptive.on && filter_gathers(f))
    throw InputError(
        "adaptive supersampling reconstructs with the one-pixel box filter only (no --filter or sampling.filter)");
  return f;
}

Camera render_camera(const Scene& scene, const RenderOptions& o, int width, int height) {
  Camera cam = make_camera(scene.camera, width, height);
  cam.spp = uint(render_spp(scene, o));
  cam.sampling = render_sampling(scene, o);
  cam.cone = o.ray_cones ? 1.0f : 0.0f;
  if (o.sample_index >= 0) {
    if (o.adaptive.on) throw InputError("a progressive pass (sample_index) needs grid sampling, not adaptive");
    if (uint(o.sample_index) >= cam.spp)
      throw InputError("progressive pass of sample " + std::to_string(o.sample_index) + ", but a pixel has " +
                       std::to_string(cam.spp) + " samples");
    if (o.gbuffer && uint(o.sample_index) != camera_gbuffer_sample(cam))
      throw InputError("the G-buffer comes from sample " + std::to_string(camera_gbuffer_sample(cam)) +
                       ", not from the pass of sample " + std::to_string(o.sample_index));
    cam.sample_pass = uint(o.sample_index) + 1u;
  }
  return cam;
}

SceneConstants render_constants(const Scene& scene, const RenderOptions& o) {
  SceneConstants sc = scene_constants(scene);
  int depth = o.max_depth >= 0 ? o.max_depth : scene.ray_tree.max_depth;
  sc.max_depth = uint(std::min(depth, MAX_TREE_DEPTH));
  sc.shadow_slots = 0;
  for (const Light& l : render_lights(scene, o)) sc.shadow_slots += l.samples;
  sc.min_weight = render_min_weight(scene, o) / float(render_spp(scene, o));
  if (o.glossy_samples > 0) {
    sc.glossy_samples = uint(std::min(o.glossy_samples, kMaxGlossySamples));
    sc.glossy_override = 1;
    sc.child_slots = glossy_child_slots(scene, sc.glossy_samples, true);
  }
  return sc;
}

void finish_render_stats(RenderStats& st, const Scene& scene, const RenderOptions& o, size_t pixels, uint spp,
                         uint max_depth) {
  if (!o.adaptive.on) {
    st.primary_rays = (unsigned long long)pixels * spp;
    st.samples_per_pixel_mean = double(spp);
    st.samples_per_pixel_max = int(spp);
  }
  st.max_depth = int(max_depth);
  st.min_weight = render_min_weight(scene, o);
}

void check_gbuffer_options(const RenderOptions& o) {
  if (o.gbuffer && o.adaptive.on)
    throw InputError(
        "--aov cannot be combined with --aa adaptive (its samples are not tied to pixels); use --aa regular or "
        "jittered");
}

namespace {

// The next mip level of a w x h level at `src`: max(1, w / 2) x max(1, h / 2), each texel the mean of the source
// texels it covers (x from x * w / w2 to (x + 1) * w / w2, so at odd sizes every source texel is counted once).
std::vector<float4> half_level(const float4* src, int w, int h, int& w2, int& h2) {
  w2 = std::max(1, w / 2), h2 = std::max(1, h / 2);
  std::vector<float4> out(size_t(w2) * size_t(h2));
  for (int y = 0; y < h2; ++y)
    for (int x = 0; x < w2; ++x) {
      int x0 = x * w / w2, x1 = (x + 1) * w / w2, y0 = y * h / h2, y1 = (y + 1) * h / h2;
      float4 sum = make_float4(0, 0, 0, 0);
      for (int j = y0; j < y1; ++j)
        for (int i = x0; i < x1; ++i) sum = sum + src[size_t(j) * size_t(w) + size_t(i)];
      out[size_t(y) * size_t(w2) + size_t(x)] = sum * (1.0f / float((x1 - x0) * (y1 - y0)));
    }
  return out;
}

}  // namespace

TextureBuffers texture_buffers(const Scene& scene) {
  TextureBuffers b;
  for (const TextureImage& t : scene.textures) {
    TextureInfo info{uint(b.texels.size()), uint(t.width), uint(t.height), 1};
    b.texels.insert(b.texels.end(), t.texels.begin(), t.texels.end());
    int w = t.width, h = t.height;
    while (w > 1 || h > 1) {  // the mip chain, level after level (kernels/surface.h: texture_level)
      int w2 = 0, h2 = 0;
      std::vector<float4> next = half_level(&b.texels[b.texels.size() - size_t(w) * size_t(h)], w, h, w2, h2);
      b.texels.insert(b.texels.end(), next.begin(), next.end());
      w = w2, h = h2;
      ++info.levels;
    }
    b.info.push_back(info);
  }
  return b;
}

}  // namespace raytree
