// pick.h: `raytree pick`: what the camera sees through the centres of given pixels. Each pixel's camera ray (the
// render's camera and pixel convention: render_camera, kernels/camera.h) is cast by the ray-query path
// (host/query/cast.h: RayCaster on OpenCL, or Embree), and its hit described by the kernels' own surface code
// (kernels/gbuffer.h): object, primitive, material, hit point, distance and shading normal.
#pragma once

#include <string>
#include <vector>

#include "scene/scene.h"

namespace raytree {

struct PickOptions {
  std::string backend = "opencl";  // or "embree"
  std::string device;
  int width = 0, height = 0;  // 0: the scene's camera resolution
  bool kernel_cache = true;
};

struct PixelCoord {
  long long x = 0, y = 0;
};

struct Pick {
  PixelCoord pixel;
  GBufferSample hit;  // hit.prim == PRIM_NONE for a miss; hit.position in the scene's working frame (Scene::origin)
};

// Pixels from a text file, one "X Y" per line ('#' comments, blank lines skipped). InputError names file and line.
std::vector<PixelCoord> read_pixels(const std::string& path);

// One Pick per pixel, in order. A pixel outside the image is an InputError naming it and the image size.
std::vector<Pick> pick_pixels(const Scene& scene, const std::vector<PixelCoord>& pixels, const PickOptions& o);

// Text: one line per pick, "X Y: miss" or
//   "X Y: object I NAME, sphere J, material K NAME, point PX PY PZ, distance T, normal NX NY NZ"
// (names JSON-quoted). The point is in world coordinates (the working-frame hit plus Scene::origin, in double),
// printed to 7 significant digits, or 17 for a scene that was moved to a working origin. JSON: one array of objects
// {"x", "y", "hit": false} or with "object": {"index", "name"}, "primitive": {"kind", "index"}, "material": {"index",
// "name"}, "point", "distance", "normal".
std::string format_picks(const Scene& scene, const std::vector<Pick>& picks, bool json);

}  // namespace raytree
