// adaptive_report.cpp: adaptive supersampling against uniform sampling (README.md, "Antialiasing and area lights").
// For each scene and size it renders, on the Embree path, a converged reference (256 regular samples per pixel,
// ray cones on), 16 uniform samples (regular and jittered) and adaptive supersampling at a cap of 16 for several
// thresholds and options, each with ray cones on and off (kernels/cone.h), and prints the mean samples per pixel
// and the RMSE (linear radiance, every channel of every pixel) against the reference, as a ratio to the RMSE of 16
// regular samples with the same cone setting. A report, not a test. Usage:
//   raytree_adaptive_report [--scene FILE.json ...] [WxH ...]   (default: whitted.json and teapot.json at 320x240)
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "embree/render_embree.h"
#include "render/image_io.h"
#include "render/render.h"
#include "scene/scene.h"

using namespace raytree;

namespace {

struct Setting {
  const char* name;
  float threshold;
  int depth;
  bool centre, neighbours, display;
};

const Setting kSettings[] = {
    {"corners T 0.1", 0.1f, 2, false, false, false},    {"n T 0.1", 0.1f, 2, false, true, false},
    {"n T 0.06", 0.06f, 2, false, true, false},         {"n T 0.03", 0.03f, 2, false, true, false},
    {"n T 0.06 depth 3", 0.06f, 3, false, true, false}, {"c+n T 0.1", 0.1f, 2, true, true, false},
    {"c+n T 0.05", 0.05f, 2, true, true, false},        {"c+n T 0.1 display", 0.1f, 2, true, true, true},
    {"c+n T 0.05 display", 0.05f, 2, true, true, true}};

void report(const std::string& path, int w, int h) {
  Scene s = load_scene(path);
  std::ostringstream warnings;
  drop_invalid_primitives(s, warnings);
  RenderOptions o;
  o.width = w;
  o.height = h;
  o.spp = 256;
  Image reference = render_embree(s, o);
  o.ray_cones = false;
  Image point_reference = render_embree(s, o);
  std::printf("%s %dx%d: reference 256 regular spp with cones (without cones it differs by RMSE %.5f)\n", path.c_str(),
              w, h, image_rmse(reference, point_reference));
  for (bool cones : {true, false}) {
    o = RenderOptions{};
    o.width = w, o.height = h, o.ray_cones = cones;
    o.spp = 16;
    Image uniform = render_embree(s, o);
    double base = image_rmse(uniform, reference);
    o.sampling = SAMPLING_JITTERED;
    double jittered = image_rmse(render_embree(s, o), reference);
    std::printf("  cones %-3s  regular 16: RMSE %.5f | jittered 16: RMSE %.5f (%.2fx)\n", cones ? "on" : "off", base,
                jittered, jittered / base);
    for (const Setting& st : kSettings) {
      RenderOptions a = o;
      a.sampling = -1;
      a.spp = 0;
      a.adaptive.on = true;
      a.adaptive.threshold = st.threshold;
      a.adaptive.depth = st.depth;
      a.adaptive.centre = st.centre;
      a.adaptive.neighbours = st.neighbours;
      a.adaptive.perceptual = st.display;
      a.adaptive.max_samples = 16;
      RenderStats stats;
      double e = image_rmse(render_embree(s, a, &stats), reference);
      std::printf("  cones %-3s  adaptive %-19s: mean spp %5.2f max %2d  RMSE %.5f  ratio %.3f\n", cones ? "on" : "off",
                  st.name, stats.samples_per_pixel_mean, stats.samples_per_pixel_max, e, e / base);
    }
    std::fflush(stdout);
  }
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::pair<int, int>> sizes;
  std::vector<std::string> scenes;
  for (int i = 1; i < argc; ++i) {
    int w = 0, h = 0;
    if (std::string(argv[i]) == "--scene" && i + 1 < argc) {
      scenes.push_back(argv[++i]);
    } else if (std::sscanf(argv[i], "%dx%d", &w, &h) == 2 && w > 0 && h > 0) {
      sizes.push_back({w, h});
    } else {
      std::fprintf(stderr, "usage: raytree_adaptive_report [--scene FILE.json ...] [WxH ...]\n");
      return 2;
    }
  }
  if (sizes.empty()) sizes.push_back({320, 240});
  if (scenes.empty())
    scenes = {std::string(RAYTREE_SCENES) + "/whitted.json", std::string(RAYTREE_SCENES) + "/teapot.json"};
  try {
    for (auto [w, h] : sizes)
      for (const std::string& scene : scenes) report(scene, w, h);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "raytree_adaptive_report: %s\n", e.what());
    return 1;
  }
  return 0;
}
