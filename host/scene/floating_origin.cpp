// floating_origin.cpp: see floating_origin.h. load_scene lives here too: it is where the origin is chosen.
#include "scene/floating_origin.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>
#include <vector>

#include "scene/scene_loaders.h"
#include "util/errors.h"

namespace raytree {
namespace {

// The bounds of the finite bounded primitives, in the scene's frame; empty (lo > hi) without any.
struct Bounds {
  glm::dvec3 lo{INFINITY}, hi{-INFINITY};
  bool empty() const { return !(lo.x <= hi.x); }
  void grow(glm::dvec3 p) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) return;
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  }
};

glm::dvec3 dvec(float4 v) { return glm::dvec3(v.x, v.y, v.z); }

Bounds primitive_bounds(const Scene& s) {
  Bounds b;
  for (const Triangle& t : s.triangles) b.grow(dvec(t.v0)), b.grow(dvec(t.v1)), b.grow(dvec(t.v2));
  for (const Sphere& sp : s.spheres) {
    double r = std::fabs(double(sp.center_radius.w));
    if (!std::isfinite(r)) continue;
    b.grow(dvec(sp.center_radius) - r), b.grow(dvec(sp.center_radius) + r);
  }
  for (const SdfObject& o : s.sdf_objects) b.grow(dvec(o.lo)), b.grow(dvec(o.hi));
  return b;
}

double largest_half_extent(const Bounds& b) {
  glm::dvec3 h = 0.5 * (b.hi - b.lo);
  return std::max({h.x, h.y, h.z});
}

// The spacing of floats at |x| (the ulp of float at x), for x >= 0.
double float_step(double x) {
  float f = float(x);
  return double(std::nextafter(f, INFINITY)) - double(f);
}

// The size of each bounded primitive (see FramePrecision::median_size).
std::vector<float> primitive_sizes(const Scene& s) {
  std::vector<float> sizes;
  sizes.reserve(s.triangles.size() + s.spheres.size() + s.sdf_objects.size());
  auto dist = [](float4 a, float4 b) { return glm::length(dvec(a) - dvec(b)); };
  for (const Triangle& t : s.triangles)
    sizes.push_back(float(std::max({dist(t.v0, t.v1), dist(t.v1, t.v2), dist(t.v2, t.v0)})));
  for (const Sphere& sp : s.spheres) sizes.push_back(2.0f * std::fabs(sp.center_radius.w));
  for (const SdfObject& o : s.sdf_objects) {
    glm::dvec3 e = dvec(o.hi) - dvec(o.lo);
    sizes.push_back(float(std::max({e.x, e.y, e.z})));
  }
  sizes.erase(std::remove_if(sizes.begin(), sizes.end(), [](float v) { return !std::isfinite(v); }), sizes.end());
  return sizes;
}

// Loader warnings are printed by the first reading only (a second reading, in the working frame, reads the same
// files and would repeat them).
thread_local bool g_loader_warnings_muted = false;

}  // namespace

std::ostream& loader_warnings() {
  static std::ostream discard(nullptr);
  return g_loader_warnings_muted ? discard : std::cerr;
}

MutedLoaderWarnings::MutedLoaderWarnings() : was_(g_loader_warnings_muted) { g_loader_warnings_muted = true; }
MutedLoaderWarnings::~MutedLoaderWarnings() { g_loader_warnings_muted = was_; }

glm::dmat4 world_to_frame(const glm::dvec3& origin) {
  glm::dmat4 m(1.0);
  m[3] = glm::dvec4(-origin, 1.0);
  return m;
}

// A scene whose bounds lie within this many half extents of 0 stays where it is: it loses at most 4 of float's 24
// bits to its offset, and scenes authored around the origin keep origin 0 (their images do not move).
constexpr double kAroundOrigin = 16.0;

glm::dvec3 choose_working_origin(const Scene& s) {
  Bounds b = primitive_bounds(s);
  if (b.empty()) {
    b.grow(glm::dvec3(s.camera.position));
    b.grow(glm::dvec3(s.camera.look_at));
  }
  if (b.empty()) return glm::dvec3(0.0);
  double h = largest_half_extent(b);
  glm::dvec3 centre = 0.5 * (b.lo + b.hi), origin(0.0);
  double grid = h > 0.0 ? std::exp2(std::floor(std::log2(h))) : 0.0;
  for (int i = 0; i < 3; ++i) {
    if (std::max(std::fabs(b.lo[i]), std::fabs(b.hi[i])) <= kAroundOrigin * h) continue;
    origin[i] = grid > 0.0 ? std::round(centre[i] / grid) * grid : centre[i];
  }
  return origin;
}

void set_checker_phases(Scene& scene) {
  for (Material& m : scene.materials) {
    if (m.pattern != PATTERN_CHECKER) continue;
    double cells = 2.0 * double(m.pattern_scale);
    float phase[3];
    for (int i = 0; i < 3; ++i) {
      double p = std::fmod(scene.origin[i], cells) / double(m.pattern_scale);  // in [-2, 2]
      phase[i] = float(p < 0.0 ? p + 2.0 : p);
    }
    m.color.w = phase[0], m.color2.w = phase[1], m.emission.w = phase[2];
  }
}

// The loaders check the camera in double; what must also hold is that its float position and look_at, in the frame
// they are stored in, still differ (they are a view direction).
void check_camera_in_frame(const Scene& scene) {
  if (scene.camera.position == scene.camera.look_at)
    throw InputError(scene.path + ": the camera's look_at is too close to its position to give a view direction in " +
                     "float (move look_at further away)");
}

// The first reading, in world coordinates, places the origin to within float's step at the scene's position; a scene
// smaller than that step (a small object very far out) is placed again from the second reading, whose coordinates are
// exact to float near the new origin, so a third reading finds it centred.
constexpr int kMaxReadings = 3;

Scene load_scene(const std::string& path) {
  Scene scene = load_scene_in_frame(path, glm::dvec3(0.0));
  MutedLoaderWarnings muted;  // the first reading printed them
  for (int reading = 1; reading < kMaxReadings; ++reading) {
    glm::dvec3 move = choose_working_origin(scene);  // in the frame the scene was just read in
    if (move == glm::dvec3(0.0)) break;
    scene = load_scene_in_frame(path, scene.origin + move);
  }
  set_checker_phases(scene);
  check_camera_in_frame(scene);
  return scene;
}

void check_float_extent(const Scene& scene) {
  Bounds b = primitive_bounds(scene);
  if (b.empty()) return;
  for (int a = 0; a < 3; ++a)
    if (!std::isfinite(float(b.hi[a]) - float(b.lo[a]))) {
      char msg[160];
      std::snprintf(msg, sizeof msg, ": the scene spans more than float's range on the %c axis (from %g to %g)",
                    "xyz"[a], b.lo[a], b.hi[a]);
      throw InputError(scene.path + msg);
    }
}

FramePrecision frame_precision(const Scene& s) {
  FramePrecision f;
  f.origin = s.origin;
  Bounds b = primitive_bounds(s);
  if (b.empty()) return f;
  glm::dvec3 e = b.hi - b.lo;
  f.extent = std::max({e.x, e.y, e.z});
  f.largest = std::max({std::fabs(b.lo.x), std::fabs(b.lo.y), std::fabs(b.lo.z), std::fabs(b.hi.x), std::fabs(b.hi.y),
                        std::fabs(b.hi.z)});
  f.step = float_step(f.largest);
  std::vector<float> sizes = primitive_sizes(s);
  if (!sizes.empty()) {
    std::nth_element(sizes.begin(), sizes.begin() + long(sizes.size() / 2), sizes.end());
    f.median_size = double(sizes[sizes.size() / 2]);
  }
  f.steps = f.step > 0.0 ? f.median_size / f.step : std::numeric_limits<double>::infinity();
  return f;
}

std::string describe_frame(const Scene& scene) {
  FramePrecision f = frame_precision(scene);
  char buf[1024];
  int n = std::snprintf(buf, sizeof buf, "working origin: %.17g %.17g %.17g", f.origin.x, f.origin.y, f.origin.z);
  std::string out(buf, size_t(n));
  if (f.extent > 0.0 || f.largest > 0.0) {
    n = std::snprintf(buf, sizeof buf,
                      "; extent %.6g, largest coordinate %.6g: positions kept to %.3g (half a float step, 2^%.1f of "
                      "the extent); median primitive %.6g = %.4g steps",
                      f.extent, f.largest, 0.5 * f.step, f.extent > 0.0 ? std::log2(0.5 * f.step / f.extent) : 0.0,
                      f.median_size, f.steps);
    out.append(buf, size_t(n));
  }
  out += "\n";
  if (f.median_size > 0.0 && f.steps < kFrameDetailSteps) {
    n = std::snprintf(buf, sizeof buf,
                      "warning: %s: the scene needs more precision than float holds in one frame: its median "
                      "primitive (%.3g) spans %.3g float steps of its largest coordinate (%.3g), fewer than %.0f; "
                      "secondary rays start up to 256 steps (%.3g) off their surface, so finer detail (contact "
                      "shadows, thin walls) is lost\n",
                      scene.path.c_str(), f.median_size, f.steps, f.largest, kFrameDetailSteps, 256.0 * f.step);
    out.append(buf, size_t(n));
  }
  return out;
}

}  // namespace raytree
