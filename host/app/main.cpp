// main.cpp: the raytree command line. Exit codes: 0 ok; 1 runtime failure (no usable device, a device
// error, an output that cannot be written); 2 bad usage or bad input.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>

#include <unistd.h>

#include "app/bench.h"
#include "app/devices.h"
#include "app/view/display.h"
#include "app/view/terminal_image.h"
#include "app/view/view.h"
#include "embree/render_embree.h"
#include "farm/render_devices.h"
#include "opencl/opencl.h"
#include "opencl/render_opencl.h"
#include "query/cast.h"
#include "query/pick.h"
#include "render/gbuffer.h"
#include "render/image_io.h"
#include "render/part.h"
#include "render/region.h"
#include "render/render.h"
#include "scene/floating_origin.h"
#include "scene/ray_file.h"
#include "scene/scene_features.h"
#include "util/errors.h"
#include "util/run_limits.h"

using namespace raytree;

namespace {

std::string join(const std::vector<std::string>& v) {
  std::string out;
  for (const std::string& s : v) out += (out.empty() ? "" : " ") + s;
  return out.empty() ? "none" : out;
}

double ms_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
}

// What was loaded and how long it took (reading and parsing the files, computed normals, dropping invalid primitives).
void print_scene_stats(const Scene& s, double load_ms) {
  std::printf("scene: %zu triangles, %zu spheres, %zu planes, %zu lights, load %.2f ms\n", s.triangles.size(),
              s.spheres.size(), s.planes.size(), s.lights.size(), load_ms);
  if (!s.sdf_objects.empty()) std::printf("sdf objects: %zu (%zu nodes)\n", s.sdf_objects.size(), s.sdf_nodes.size());
  std::fputs(describe_frame(s).c_str(), stdout);
}

// The OpenCL device memory of the scene: the geometry (BVH nodes, primitive references, primitives), the triangle
// attributes and the texels (mip levels included). The Embree path keeps the scene on the host.
void print_device_memory(const RenderStats& st, const Scene& s) {
  if (st.geometry_bytes == 0) return;
  size_t prims = std::max<size_t>(1, s.triangles.size() + s.spheres.size());
  size_t attributes = s.triangle_attributes.size() * sizeof(TriangleAttributes);
  const double mib = 1048576.0;
  std::printf(
      "device memory: geometry %.2f MiB (%.1f bytes per triangle or sphere), triangle attributes %.2f MiB, "
      "textures %.2f MiB\n",
      double(st.geometry_bytes) / mib, double(st.geometry_bytes) / double(prims), double(attributes) / mib,
      double(st.texture_bytes) / mib);
}

// Camera samples per pixel, and the shadow rays traced toward each light (with its samples per shaded point).
void print_sampling_stats(const RenderStats& s, const std::vector<Light>& lights) {
  std::printf("samples per pixel: mean %g max %d\n", s.samples_per_pixel_mean, s.samples_per_pixel_max);
  for (size_t j = 0; j < lights.size() && j < size_t(MAX_COUNTED_LIGHTS); ++j) {
    bool rest = j + 1 == size_t(MAX_COUNTED_LIGHTS) && lights.size() > j + 1;
    unsigned long long n = j < s.shadow_rays_per_light.size() ? s.shadow_rays_per_light[j] : 0;
    std::printf("shadow rays toward light %zu%s (%s, %u samples): %llu\n", j, rest ? " and beyond" : "",
                light_type_name(lights[j].type), lights[j].samples, n);
  }
}

void print_stats(const RenderStats& s, int w, int h) {
  std::printf("backend: %s\ndevice: %s\n", s.backend.c_str(), s.device.c_str());
  if (!s.profile.empty()) std::printf("device profile: %s\n", s.profile.c_str());
  std::printf("image: %dx%d, %d batch(es)\n", w, h, s.batches);
  if (s.backend == "opencl")
    std::printf("kernels: %s (%s), built or loaded in %.1f ms\n", feature_build_option(s.features).c_str(),
                join(feature_bit_names(s.features)).c_str(), s.kernel_build_ms);
  if (!s.program_build_ms.empty()) {
    std::printf("kernel programs (built concurrently):");
    for (const auto& [program, ms] : s.program_build_ms) std::printf(" %s %.1f ms", program.c_str(), ms);
    std::printf("\n");
  }
  std::printf("bvh: %zu nodes, depth %d, build %.2f ms, flatten %.2f ms; upload %.2f ms\n", s.bvh_nodes, s.bvh_depth,
              s.bvh_build_ms, s.bvh_flatten_ms, s.upload_ms);
  std::printf("camera rays: %llu\nreflection rays: %llu\nrefraction rays: %llu\nshadow rays: %llu\ntotal rays: %llu\n",
              s.primary_rays, s.reflection_rays, s.refraction_rays, s.shadow_rays, s.total_rays());
  for (size_t d = 0; d < s.rays_per_depth.size(); ++d) std::printf("rays at depth %zu: %llu\n", d, s.rays_per_depth[d]);
  std::printf(
      "ray tree: depth limit %d, weight cutoff %g; cut by depth %llu, cut by weight %llu, total internal reflections "
      "%llu\n",
      s.max_depth, double(s.min_weight), s.cut_by_depth, s.cut_by_weight, s.total_internal);
  if (s.sdf_marches > 0)
    std::printf("sdf marching: mean %.1f steps, max %llu, capped %llu rays\n",
                double(s.sdf_steps) / double(s.sdf_marches), s.sdf_max_steps, s.sdf_capped);
  for (const auto& [stage, ms] : s.stage_ms) std::printf("stage %s: %.3f ms\n", stage.c_str(), ms);
  std::printf("render: %.3f ms (%.2f Mrays/s)\n", s.render_ms,
              s.render_ms > 0 ? double(s.total_rays()) / (s.render_ms * 1e3) : 0.0);
}

// --device all (or a list): each worker's share of the tiles and pixels, and its start and render times.
void print_shares(const std::vector<WorkerShare>& shares) {
  size_t pixels = 0;
  for (const WorkerShare& w : shares) pixels += w.pixels;
  for (const WorkerShare& w : shares)
    std::printf("worker %s (%s): %zu tiles, %.1f%% of the pixels, start %.1f ms, rendering %.1f ms\n", w.worker.c_str(),
                w.device.c_str(), w.tiles, pixels ? 100.0 * double(w.pixels) / double(pixels) : 0.0, w.start_ms,
                w.render_ms);
}

struct RenderArgs {
  std::string scene, out, backend = "opencl", device, quality = "medium", max_size;
  int width = 0, height = 0, depth = -1;
  float min_weight = -1.0f;
  std::string kernel = "specialized", aa, aov, aa_contrast = "linear", filter, precision = "float",
              intersect = "robust";
  std::string traversal = "profile", texture_filter = "cone";
  size_t work_group = 0;
  std::string region, tile;    // render only: --region X0,Y0,X1,Y1 or --tile I/N (an EXR part)
  bool skip_existing = false;  // render only: keep OUT if it already is this part
  int spp = 0, light_samples = 0, aa_depth = 2, glossy_samples = 0;
  float aa_threshold = 0.1f, filter_radius = 0.0f;
  bool stats = false, quiet = false, no_kernel_cache = false, aa_centre = false, aa_neighbours = false;
  bool preview = false;         // render: draw the image in the terminal too (-o - : only there)
  std::string colors = "auto";  // render --preview, view --terminal: auto, 24bit, 256 or ascii
};

// "WxH" with both positive, as --max-size takes it.
bool parse_size(const std::string& text, int& w, int& h) {
  char x = 0, rest = 0;
  return std::sscanf(text.c_str(), "%d%c%d%c", &w, &x, &h, &rest) == 3 && (x == 'x' || x == 'X') && w > 0 && h > 0;
}

// The render size, scaled down (aspect ratio kept, at least 1x1) to fit --max-size if it is larger.
void fit_max_size(const Scene& scene, const std::string& max_size, RenderOptions& o) {
  int max_w = 0, max_h = 0;
  if (max_size.empty() || !parse_size(max_size, max_w, max_h)) return;
  auto [w, h] = render_size(scene, o);
  double scale = std::min({1.0, double(max_w) / double(w), double(max_h) / double(h)});
  o.width = std::max(1, int(std::lround(w * scale)));
  o.height = std::max(1, int(std::lround(h * scale)));
}

// The render options of the command line (render and view).
RenderOptions render_options(const RenderArgs& a, const Scene& scene) {
  RenderOptions o;
  o.width = a.width;
  o.height = a.height;
  fit_max_size(scene, a.max_size, o);
  o.max_depth = a.depth;
  o.min_weight = a.min_weight;
  o.device = a.device;
  o.kernel_cache = !a.no_kernel_cache;
  o.generic_kernels = a.kernel == "generic";
  o.choices.traversal = a.traversal == "packets"  ? Traversal::packets
                        : a.traversal == "single" ? Traversal::single
                                                  : Traversal::profile;
  o.choices.work_group = a.work_group;
  o.progress = !a.quiet;
  o.spp = a.spp;
  if (!a.aa.empty() && a.aa != "adaptive")
    o.sampling = a.aa == "jittered" ? int(SAMPLING_JITTERED) : int(SAMPLING_REGULAR);
  if (a.aa == "adaptive") {
    o.adaptive.on = true;
    o.adaptive.threshold = a.aa_threshold;
    o.adaptive.depth = a.aa_depth;
    o.adaptive.centre = a.aa_centre;
    o.adaptive.neighbours = a.aa_neighbours;
    o.adaptive.perceptual = a.aa_contrast == "display";
    o.adaptive.max_samples = a.spp;  // --spp is the cap
    o.spp = 0;
  }
  if (!a.filter.empty())
    o.filter = a.filter == "tent" ? int(FILTER_TENT) : a.filter == "gaussian" ? int(FILTER_GAUSSIAN) : int(FILTER_BOX);
  o.filter_radius = a.filter_radius;
  o.ray_cones = a.texture_filter == "cone";
  o.double_precision = a.precision == "double";
  o.naive_intersection = a.intersect == "naive";
  o.light_samples = a.light_samples;
  o.glossy_samples = a.glossy_samples;
  o.bvh_quality = parse_build_quality(a.quality);
  return o;
}

// The image drawn on stdout in the terminal's colours, scaled down to fit it (less a line for the prompt).
void print_preview(const Image& img, const std::string& colors) {
  TermColors mode = parse_term_colors(colors);
  TermSize ts = terminal_size(STDOUT_FILENO);
  auto [w, h] = fit_to_terminal(img.width, img.height, ts.cols, std::max(1, ts.rows - 1));
  std::vector<unsigned char> rgb = resize_rgb8(image_rgb8(img), img.width, img.height, w, h);
  std::string text = terminal_image(rgb.data(), w, h, mode);
  std::fwrite(text.data(), 1, text.size(), stdout);
  std::fflush(stdout);
}

int cmd_render(const RenderArgs& a) {
  bool to_terminal = a.out == "-";  // -o -: the preview only
  if (!to_terminal) check_output_path(a.out);
  uint aovs = a.aov.empty() ? 0u : parse_aovs(a.aov);
  if (to_terminal && aovs) throw InputError("--aov needs -o FILE (the AOVs go to files beside it)");
  if (a.preview || to_terminal) parse_term_colors(a.colors);  // a bad --colors fails before the render
  auto t0 = std::chrono::steady_clock::now();
  Scene scene = load_scene(a.scene);
  drop_invalid_primitives(scene, std::cerr);
  double load_ms = ms_since(t0);
  RenderOptions o = render_options(a, scene);
  TileIndex tile;
  if (!a.region.empty() && !a.tile.empty()) throw InputError("--region and --tile: give one of them");
  if (!a.region.empty()) o.region = parse_region(a.region);
  if (!a.tile.empty()) {
    tile = parse_tile(a.tile);
    o.region = tile_plan(scene, o, tile.count)[size_t(tile.index)];
  }
  bool part = !o.region.empty();
  PixelRect region = render_region(scene, o);
  ImageAttributes attributes;
  if (part) {
    attributes = part_attributes(scene, o, tile, a.backend, "");
    std::string why;
    if (a.skip_existing && !to_terminal && part_matches(a.out, attributes, &why)) {
      if (!a.quiet)
        std::fprintf(stderr, "kept %s (already region %s of this render)\n", a.out.c_str(),
                     format_rect(region).c_str());
      return 0;
    }
  }
  GBuffer gbuffer;
  gbuffer.origin = scene.origin;
  if (aovs) o.gbuffer = &gbuffer;
  o.count_rays = a.stats;
  RenderStats stats;
  std::vector<WorkerShare> shares;
  std::string selector = a.device;
  if (selector.empty() && std::getenv("RAYTREE_DEVICE") && a.backend != "embree")
    selector = std::getenv("RAYTREE_DEVICE");
  bool several = names_several_devices(selector);
  if (several && a.backend == "embree")
    throw InputError("--device '" + selector +
                     "' names several workers, which render with OpenCL (add embree to the list for the Embree path)");
  Image img = several                 ? render_on_devices(scene, o, device_workers(selector), &stats, &shares)
              : a.backend == "embree" ? render_embree(scene, o, &stats)
                                      : render_opencl(scene, o, &stats);
  if (part) {
    auto [w, h] = render_size(scene, o);
    img.x0 = region.x0, img.y0 = region.y0, img.full_width = w, img.full_height = h;
    for (auto& [name, value] : attributes)
      if (name == "raytree:device")
        value = stats.device;
      else if (name == "raytree:backend")
        value = stats.backend;
  }
  if (!to_terminal) write_image_and_aovs(a.out, img, gbuffer, aovs, attributes);
  if (a.preview || to_terminal) print_preview(img, a.colors);
  if (a.stats) {
    print_scene_stats(scene, load_ms);
    print_stats(stats, img.width, img.height);
    print_sampling_stats(stats, render_lights(scene, o));
    print_device_memory(stats, scene);
    print_shares(shares);
  }
  if (!a.quiet && !to_terminal)
    std::fprintf(stderr, "wrote %s (%dx%d%s, %s, %.1f ms)\n", a.out.c_str(), img.width, img.height,
                 part ? (" at " + std::to_string(region.x0) + "," + std::to_string(region.y0) + " of " +
                         std::to_string(img.full_width) + "x" + std::to_string(img.full_height))
                            .c_str()
                      : "",
                 a.backend.c_str(), stats.render_ms);
  return 0;
}

int cmd_merge(const std::vector<std::string>& parts, const std::string& out, bool quiet) {
  std::ostringstream log;
  merge_parts(parts, out, log);
  if (!quiet) std::cerr << log.str();
  return 0;
}

struct ViewCliArgs {
  RenderArgs render;  // its out: where S saves
  bool terminal = false, timings = false, benchmark = false;
  int moves = 20;
};

int cmd_view(const ViewCliArgs& v, std::chrono::steady_clock::time_point start) {
  const RenderArgs& a = v.render;
  if (!a.out.empty()) check_output_path(a.out);
  uint aovs = a.aov.empty() ? 0u : parse_aovs(a.aov);
  if (v.terminal) parse_term_colors(a.colors);
  Scene scene = load_scene(a.scene);
  drop_invalid_primitives(scene, std::cerr);
  ViewArgs va;
  va.scene_name = a.scene;
  va.render = render_options(a, scene);
  va.backend = a.backend;
  va.aovs = aovs;
  if (!a.out.empty()) va.save_path = a.out;
  va.terminal = v.terminal;
  va.colors = a.colors;
  va.timings = v.timings;
  va.benchmark = v.benchmark;
  va.benchmark_moves = v.moves;
  va.start = start;
  return run_view(std::move(scene), va);
}

int cmd_info(const std::string& path, int depth) {
  Scene s = load_scene(path);
  drop_invalid_primitives(s, std::cerr);
  RenderOptions o;
  o.max_depth = depth;
  SceneConstants sc = render_constants(s, o);
  size_t smooth = 0;
  for (const Triangle& t : s.triangles) smooth += t.attributes != NO_INDEX && t.shading != SHADING_FLAT;
  std::printf("scene: %s\n", path.c_str());
  std::printf("triangles: %zu (%zu with vertex normals)\nspheres: %zu\nplanes: %zu\n", s.triangles.size(), smooth,
              s.spheres.size(), s.planes.size());
  if (!s.sdf_objects.empty()) std::printf("sdf objects: %zu (%zu nodes)\n", s.sdf_objects.size(), s.sdf_nodes.size());
  std::printf("objects: %zu\nmaterials: %zu\ntextures: %zu\nlights: %zu\n", s.object_names.size(), s.materials.size(),
              s.textures.size(), s.lights.size());
  std::printf("camera: %dx%d, fov %g\nray tree: depth limit %u, weight cutoff %g, %s shadows\n", s.camera.width,
              s.camera.height, double(s.camera.fov_deg), sc.max_depth, double(sc.min_weight),
              sc.transmissive_shadows ? "transmissive" : "opaque");
  std::fputs(describe_frame(s).c_str(), stdout);
  std::printf("features: %s\n", join(scene_feature_names(s, sc)).c_str());
  uint mask = scene_features(s, sc);
  std::printf("kernel variant: %s (%s)\n", feature_build_option(mask).c_str(), join(feature_bit_names(mask)).c_str());
  return 0;
}

struct CastArgs {
  std::string scene, rays, out, backend = "opencl", device, precision = "float";
  std::string embree_triangles = "embree", intersect = "robust";
  bool any = false, quiet = false, no_kernel_cache = false, packets = false;
};

int cmd_cast(const CastArgs& a) {
  Scene scene = load_scene(a.scene);
  drop_invalid_primitives(scene, std::cerr);
  std::vector<Ray> rays = read_rays(a.rays, scene.origin);
  CastOptions o;
  o.backend = a.backend;
  o.device = a.device;
  o.any_hit = a.any;
  o.double_precision = a.precision == "double";
  o.kernel_cache = !a.no_kernel_cache;
  o.embree_watertight = a.embree_triangles == "raytree";
  o.naive_intersection = a.intersect == "naive";
  o.packets = a.packets;
  CastStats st;
  std::vector<Hit> hits = cast_rays(scene, rays, o, &st);
  write_hits(a.out, scene, hits, a.any);
  if (!a.quiet)
    std::fprintf(stderr, "cast %zu rays on %s: %.3f ms (%.3f ms in the kernel)\n", rays.size(), st.device.c_str(),
                 st.total_ms, st.kernel_ms);
  return 0;
}

struct PickArgs {
  std::string scene, pixels_file, backend = "opencl", device;
  std::vector<std::string> coords;
  int width = 0, height = 0;
  bool json = false, no_kernel_cache = false;
};

// The X Y pairs of the command line, then those of --pixels.
std::vector<PixelCoord> pick_coords(const PickArgs& a) {
  if (a.coords.size() % 2 != 0)
    throw InputError("pick: pixel coordinates come in pairs X Y; got an odd count (" + std::to_string(a.coords.size()) +
                     ")");
  std::vector<PixelCoord> pixels;
  for (size_t i = 0; i < a.coords.size(); i += 2) {
    PixelCoord p;
    char rest = 0;
    if (std::sscanf(a.coords[i].c_str(), "%lld%c", &p.x, &rest) != 1 ||
        std::sscanf(a.coords[i + 1].c_str(), "%lld%c", &p.y, &rest) != 1)
      throw InputError("pick: pixel '" + a.coords[i] + " " + a.coords[i + 1] + "' is not two integers X Y");
    pixels.push_back(p);
  }
  if (!a.pixels_file.empty())
    for (const PixelCoord& p : read_pixels(a.pixels_file)) pixels.push_back(p);
  if (pixels.empty()) throw InputError("pick: no pixels given (X Y ... or --pixels FILE)");
  return pixels;
}

int cmd_pick(const PickArgs& a) {
  std::vector<PixelCoord> pixels = pick_coords(a);
  Scene scene = load_scene(a.scene);
  drop_invalid_primitives(scene, std::cerr);
  PickOptions o;
  o.backend = a.backend;
  o.device = a.device;
  o.width = a.width;
  o.height = a.height;
  o.kernel_cache = !a.no_kernel_cache;
  std::fputs(format_picks(scene, pick_pixels(scene, pixels, o), a.json).c_str(), stdout);
  return 0;
}

int cmd_bench(const BenchOptions& o) {
  run_bench(o, std::cout, std::cerr);
  if (!o.json_path.empty()) std::fprintf(stderr, "wrote %s\n", o.json_path.c_str());
  return 0;
}

}  // namespace

// The options of render, which view takes too.
static void add_render_options(CLI::App* render, RenderArgs& ra) {
  render->add_option("scene", ra.scene, "scene file (.json, .nff, .gltf, .glb, .obj, .obj.gz, .ply or .ply.gz)")
      ->required();
  render->add_option("--backend", ra.backend, "opencl (default) or embree")->check(CLI::IsMember({"opencl", "embree"}));
  render->add_option(
      "--device", ra.device,
      "OpenCL device: P:D or a name substring (default $RAYTREE_DEVICE, else first GPU, else first CPU)");
  render->add_option("--width", ra.width, "image width (default: the scene's)")->check(CLI::Range(1, 65536));
  render->add_option("--height", ra.height, "image height (default: the scene's)")->check(CLI::Range(1, 65536));
  render->add_option("--max-size", ra.max_size, "WxH: scale the image size down to fit, keeping its aspect ratio")
      ->check([](const std::string& v) {
        int w, h;
        return parse_size(v, w, h) ? std::string() : std::string("expected WxH with W, H > 0, e.g. 640x480");
      });
  render->add_option("--depth", ra.depth, "ray-tree depth limit (default: the scene's, else 5)")
      ->check(CLI::Range(0, MAX_TREE_DEPTH));
  render
      ->add_option(
          "--min-weight", ra.min_weight,
          "ray-tree weight cutoff: child rays of a smaller weight are not traced (default: the scene's, else 0.001)")
      ->check(CLI::Range(0.0f, 1.0f));
  render->add_option("--bvh-quality", ra.quality, "low, medium (default) or high")
      ->check(CLI::IsMember(build_quality_names()));
  render->add_option("--kernel", ra.kernel, "specialized (default: compiled with only the scene's features) or generic")
      ->check(CLI::IsMember({"specialized", "generic"}));
  render
      ->add_option("--spp", ra.spp,
                   "camera samples per pixel, a square: 1, 4, 9, 16, ... 256 (default: the scene's, else 1)")
      ->check([](const std::string& v) {
        int n = 0;
        char rest = 0;
        if (std::sscanf(v.c_str(), "%d%c", &n, &rest) != 1 || n < 1 || n > kMaxSpp)
          return std::string("expected a square from 1 to 256");
        return spp_is_square(n) ? std::string() : std::string("expected a square (1, 4, 9, 16, ...)");
      });
  render
      ->add_option("--aa", ra.aa,
                   "sample placement: regular, jittered, or adaptive (Whitted's; --spp caps it) (default: the scene's, "
                   "else regular)")
      ->check(CLI::IsMember({"regular", "jittered", "adaptive"}));
  render
      ->add_option("--aa-threshold", ra.aa_threshold,
                   "adaptive: split where corner samples differ by more (default 0.1)")
      ->check(CLI::Range(0.0f, 1e30f));
  render->add_option("--aa-depth", ra.aa_depth, "adaptive: the most splits per pixel, 0 to 8 (default 2)")
      ->check(CLI::Range(0, 8));
  render->add_flag("--aa-centre", ra.aa_centre,
                   "adaptive: also trace each pixel's centre before the first split (depth >= 1)");
  render
      ->add_option(
          "--aa-contrast", ra.aa_contrast,
          "adaptive: what the threshold compares: linear (radiance, default) or display (clamped, sRGB-encoded)")
      ->check(CLI::IsMember({"linear", "display"}));
  render->add_flag("--aa-neighbours", ra.aa_neighbours,
                   "adaptive: split a pixel also where one of its 8 neighbours exceeds the threshold");
  render
      ->add_option(
          "--texture-filter", ra.texture_filter,
          "checker antialiasing: cone (box-filtered over each sample's ray cone, default) or none (point-sampled)")
      ->check(CLI::IsMember({"cone", "none"}));
  render
      ->add_option("--filter", ra.filter,
                   "reconstruction filter: box, tent or gaussian (default: the scene's, else box)")
      ->check(CLI::IsMember({"box", "tent", "gaussian"}));
  render
      ->add_option("--filter-radius", ra.filter_radius,
                   "filter radius in pixels, 0.5 to 8 (default: the scene's, else box 0.5, tent 1, gaussian 1.5)")
      ->check(CLI::Range(0.5f, 8.0f));
  render
      ->add_option("--precision", ra.precision,
                   "float (default) or double (OpenCL: intersection in double, needs cl_khr_fp64)")
      ->check(CLI::IsMember({"float", "double"}));
  render
      ->add_option("--intersect", ra.intersect,
                   "OpenCL: robust (default) or naive (Moeller-Trumbore, plain slabs: for comparisons only)")
      ->check(CLI::IsMember({"robust", "naive"}));
  render
      ->add_option(
          "--light-samples", ra.light_samples,
          "shadow rays per area or line light, rounded to a square for area lights (default: each light's own)")
      ->check(CLI::Range(1, 4096));
  render
      ->add_option("--glossy-samples", ra.glossy_samples,
                   "glossy rays per lobe at the first rough Cook-Torrance hit of a path, 1 to 256 (default: each "
                   "material's, else the scene's ray_tree.glossy_samples, else 16)")
      ->check(CLI::Range(1, kMaxGlossySamples));
  render
      ->add_option("--traversal", ra.traversal,
                   "OpenCL: profile (default: the device profile's choice), packets (camera rays and their shadow rays "
                   "in packets of 16) or single")
      ->check(CLI::IsMember({"profile", "packets", "single"}));
  render
      ->add_option("--work-group", ra.work_group,
                   "OpenCL: work-items per work-group of the one-ray-per-item kernels (default: the device profile's)")
      ->check(CLI::Range(size_t(1), size_t(1024)));
  render->add_option("--aov", ra.aov,
                     "primary-hit AOVs, comma-separated: depth, position, normal, albedo, object, material "
                     "(EXR channels of OUT, else OUT-stem.NAME.exr files)");
  render->add_flag("--stats", ra.stats, "print rays traced by kind and the time of each stage");
  render->add_flag("--quiet", ra.quiet, "no progress or summary on stderr");
  render->add_flag("--no-kernel-cache", ra.no_kernel_cache, "do not read or write the program-binary cache");
  render->add_option("--colors", ra.colors, "terminal colours: auto (default), 24bit, 256 or ascii")
      ->check(CLI::IsMember({"auto", "24bit", "truecolor", "256", "ascii"}));
}

int main(int argc, char** argv) {
  auto start = std::chrono::steady_clock::now();
  CLI::App app{"raytree: an OpenCL data-parallel Whitted ray tracer"};
  app.require_subcommand(1);
  app.fallthrough();  // the limits below may also follow the subcommand
  uint64_t max_pixels = limits().max_pixels;
  double max_input_mib = double(limits().max_input_bytes) / 1048576.0;
  app.add_option("--max-pixels", max_pixels, "the most pixels an image may have (default 8192 x 8192)")
      ->check(CLI::Range(uint64_t(1), uint64_t(1) << 40));
  uint64_t max_texture_pixels = limits().max_texture_pixels, max_triangles = limits().max_triangles;
  app.add_option("--max-texture-pixels", max_texture_pixels,
                 "the most pixels a glTF image may claim (default 8192 x 8192)")
      ->check(CLI::Range(uint64_t(1), uint64_t(1) << 40));
  app.add_option("--max-triangles", max_triangles,
                 "the most triangles a glTF scene may place, instances counted (default 2^27)")
      ->check(CLI::Range(uint64_t(1), uint64_t(1) << 40));
  app.add_option("--max-input-mib", max_input_mib,
                 "the largest input file, and gunzipped contents, in MiB (default 4096)")
      ->check(CLI::Range(1e-6, 1e9));
  CLI::App* devices = app.add_subcommand("devices", "list every OpenCL device and its profile; --check, --profile");
  DevicesOptions dvo;
  devices->add_option("scenes", dvo.scenes,
                      "--check: scenes to render (default: a built-in one); --profile: one scene");
  devices->add_flag("--check", dvo.check,
                    "per device: build the kernels, render, compare with Embree; exit 1 if a device fails");
  devices->add_flag("--profile", dvo.profile,
                    "per device: Mrays/s of every traversal and work-group size on the scene's camera rays");
  devices->add_option("--device", dvo.device, "only this device: P:D or a name substring");
  devices->add_option("--max-size", dvo.max_size, "--check: WxH each render is scaled down to fit (default 32x24)");
  devices->add_option("--precision", dvo.precision, "--check: float, double or both (default; double needs fp64)")
      ->check(CLI::IsMember({"float", "double", "both"}));
  devices->add_option("--width", dvo.width, "--profile: camera rays across (default 512)")->check(CLI::Range(4, 16384));
  devices->add_option("--height", dvo.height, "--profile: camera rays down (default 512)")->check(CLI::Range(4, 16384));
  devices->add_option("--runs", dvo.runs, "--profile: timed runs per choice, the median reported (default 5)")
      ->check(CLI::Range(1, 1000));
  devices->add_option("--json", dvo.json_path, "--profile: also write the figures to this JSON file");
  CLI::App* render = app.add_subcommand("render", "render a scene to an image");
  RenderArgs ra;
  add_render_options(render, ra);
  render->add_option("-o,--output", ra.out, "output image (.png, .exr or .hdr); - draws it in the terminal only")
      ->required();
  render->add_flag("--preview", ra.preview, "also draw the image in the terminal (half blocks, fitted to it)");
  render->get_option("--device")
      ->description(
          "OpenCL device: P:D or a name substring (default $RAYTREE_DEVICE, else first GPU, else first CPU); all, or a "
          "comma-separated list (with embree for the Embree path), renders on several devices at once");
  render->add_option("--region", ra.region,
                     "X0,Y0,X1,Y1: render only these pixels of the image, [X0, X1) x [Y0, Y1), each as in the whole "
                     "render (an EXR part for raytree merge)");
  render->add_option("--tile", ra.tile,
                     "I/N: render tile I of N, the image cut into N tiles of about the same estimated cost (an EXR "
                     "part for raytree merge)");
  render->add_flag("--skip-existing", ra.skip_existing,
                   "with --region or --tile: keep OUT and render nothing if it already is this part");
  CLI::App* merge = app.add_subcommand("merge", "merge the parts of a render (--region or --tile EXRs) into one image");
  std::vector<std::string> merge_parts_in;
  std::string merge_out;
  bool merge_quiet = false;
  merge->add_option("parts", merge_parts_in, "the parts (EXR files)")->required();
  merge->add_option("-o,--output", merge_out, "output image (.png, .exr or .hdr)")->required();
  merge->add_flag("--quiet", merge_quiet, "no summary on stderr");
  CLI::App* view = app.add_subcommand("view", "look at a scene live: a window (or --terminal), refined progressively");
  ViewCliArgs va;
  add_render_options(view, va.render);
  view->add_option("-o,--output", va.render.out, "where S saves the image (default raytree-view.png)");
  view->add_flag("--terminal", va.terminal, "draw in the terminal instead of a window");
  view->add_flag("--timings", va.timings, "print each frame's times on stderr (also $RAYTREE_VIEW_TIMINGS=1)");
  view->add_flag("--benchmark", va.benchmark,
                 "measure the first frame, the passes and mouse-move latency, print them and quit");
  view->add_option("--benchmark-moves", va.moves, "mouse moves --benchmark times (default 20)")
      ->check(CLI::Range(1, 1000));
  CLI::App* info = app.add_subcommand("info", "print a scene's counts, the features it uses and its kernel variant");
  std::string info_scene;
  int info_depth = -1;
  info->add_option("scene", info_scene, "scene file")->required();
  info->add_option("--depth", info_depth, "ray-tree depth limit (as for render)")->check(CLI::Range(0, MAX_TREE_DEPTH));
  CLI::App* cast = app.add_subcommand("cast", "cast rays at a scene's geometry and write their hits");
  CastArgs ca;
  cast->add_option("scene", ca.scene, "scene file")->required();
  cast->add_option("--rays", ca.rays, "rays: text (ox oy oz dx dy dz [tmin tmax] per line) or .bin (8 float32 per ray)")
      ->required();
  cast->add_option("-o,--output", ca.out, "hits file: one line per ray")->required();
  cast->add_flag("--any", ca.any, "any hit within [tmin, tmax]: 1 or 0 per ray");
  cast->add_option("--backend", ca.backend, "opencl (default) or embree")->check(CLI::IsMember({"opencl", "embree"}));
  cast->add_option("--device", ca.device, "OpenCL device: P:D or a name substring");
  cast->add_option("--precision", ca.precision, "float (default) or double (OpenCL, needs cl_khr_fp64)")
      ->check(CLI::IsMember({"float", "double"}));
  cast->add_option(
          "--embree-triangles", ca.embree_triangles,
          "Embree path: embree (its own test, default) or raytree (the kernels' watertight test in Embree's BVH)")
      ->check(CLI::IsMember({"embree", "raytree"}));
  cast->add_option("--intersect", ca.intersect,
                   "OpenCL: robust (default) or naive (Moeller-Trumbore, plain slabs: for comparisons only)")
      ->check(CLI::IsMember({"robust", "naive"}));
  cast->add_flag("--packets", ca.packets,
                 "OpenCL, float, robust: trace each 16 consecutive rays as one packet (coherent rays)");
  cast->add_flag("--quiet", ca.quiet, "no summary on stderr");
  cast->add_flag("--no-kernel-cache", ca.no_kernel_cache, "do not read or write the program-binary cache");
  CLI::App* pick = app.add_subcommand("pick", "print what the camera ray through each pixel's centre hits");
  PickArgs pa;
  pick->add_option("scene", pa.scene, "scene file")->required();
  pick->add_option("coords", pa.coords, "pixel coordinates X Y [X Y ...], (0, 0) the top-left");
  pick->add_option("--pixels", pa.pixels_file, "a file of pixels, one 'X Y' per line");
  pick->add_flag("--json", pa.json, "print one JSON array");
  pick->add_option("--backend", pa.backend, "opencl (default) or embree")->check(CLI::IsMember({"opencl", "embree"}));
  pick->add_option("--device", pa.device, "OpenCL device: P:D or a name substring");
  pick->add_option("--width", pa.width, "image width (default: the scene's)")->check(CLI::Range(1, 65536));
  pick->add_option("--height", pa.height, "image height (default: the scene's)")->check(CLI::Range(1, 65536));
  pick->add_flag("--no-kernel-cache", pa.no_kernel_cache, "do not read or write the program-binary cache");
  CLI::App* bench = app.add_subcommand("bench", "replay a render's rays on OpenCL and Embree; time builds and renders");
  BenchOptions bo;
  bool bench_no_cache = false;
  bench->add_option("scenes", bo.scenes, "scene files (default: the benchmark scenes, README.md \"Benchmarks\")");
  bench->add_option("--json", bo.json_path, "also write the figures to this JSON file");
  bench->add_option("--width", bo.width, "image width (default 512)")->check(CLI::Range(1, 65536));
  bench->add_option("--height", bo.height, "image height (default 512)")->check(CLI::Range(1, 65536));
  bench->add_option("--device", bo.device, "OpenCL device: P:D or a name substring");
  bench->add_option("--runs", bo.runs, "timed runs after the warm-up (default 5); the median is reported")
      ->check(CLI::Range(1, 1000));
  bench->add_flag("--no-kernel-cache", bench_no_cache, "do not read or write the program-binary cache");
  std::string bench_quality = "medium";
  bench
      ->add_option("--bvh-quality", bench_quality,
                   "the OpenCL BVH's build quality: low, medium (default: what Embree's robust commit builds) or high")
      ->check(CLI::IsMember(build_quality_names()));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  limits().max_pixels = max_pixels;
  limits().max_input_bytes = uint64_t(max_input_mib * 1048576.0);
  limits().max_texture_pixels = max_texture_pixels;
  limits().max_triangles = max_triangles;
  try {
    if (*devices) return cmd_devices(dvo, argc, argv);
    if (*render) return cmd_render(ra);
    if (*view) return cmd_view(va, start);
    if (*merge) return cmd_merge(merge_parts_in, merge_out, merge_quiet);
    if (*cast) return cmd_cast(ca);
    if (*pick) return cmd_pick(pa);
    if (*info) return cmd_info(info_scene, info_depth);
    if (*bench) {
      bo.kernel_cache = !bench_no_cache;
      bo.bvh_quality = parse_build_quality(bench_quality);
      return cmd_bench(bo);
    }
  } catch (const InputError& e) {
    std::cerr << "raytree: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "raytree: " << e.what() << "\n";
    return 1;
  }
  return 2;
}
