// offset_scenes.cpp: see offset_scenes.h.
#include "offset_scenes.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace raytree::offset_scenes {
namespace {

// Formats a scene's text with every point moved by the offset.
class Writer {
 public:
  explicit Writer(const glm::dvec3& offset) : offset_(offset) {}

  // The point (x, y, z) of the scene moved by the offset, as "X Y Z" (NFF) or "[X, Y, Z]" (JSON).
  std::string nff(double x, double y, double z) const { return format(moved(x, y, z), " ", "", ""); }
  std::string json(double x, double y, double z) const { return format(moved(x, y, z), ", ", "[", "]"); }
  std::string json_vector(const glm::dvec3& v) const { return format(v, ", ", "[", "]"); }
  glm::dvec3 moved(double x, double y, double z) const { return glm::dvec3(x, y, z) + offset_; }
  static std::string format(const glm::dvec3& p, const char* sep, const char* open, const char* close) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "%s%.17g%s%.17g%s%.17g%s", open, p.x, sep, p.y, sep, p.z, close);
    return buf;
  }

 private:
  glm::dvec3 offset_;
};

std::string tag(const glm::dvec3& offset) {
  char buf[128];
  std::snprintf(buf, sizeof buf, "%.0f_%.0f_%.0f", offset.x, offset.y, offset.z);
  return buf;
}

void write_file(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  if (!out) throw std::runtime_error("cannot write " + path);
}

// A triangular prism lying on the floor, its vertices moved by half the offset (the JSON transform adds the rest).
std::string prism_obj(const glm::dvec3& half) {
  Writer w(half);
  const double xs[3] = {-0.75, -0.15, -0.45}, ys[3] = {0.0, 0.0, 0.35};
  std::string s = "# a prism on the floor\n";
  for (double z : {1.0, 1.6})
    for (int i = 0; i < 3; ++i) s += "v " + w.nff(xs[i], ys[i], z) + "\n";
  s += "f 1 2 3\nf 4 6 5\nf 1 4 5\nf 1 5 2\nf 2 5 6\nf 2 6 3\nf 3 6 4\nf 3 4 1\n";
  return s;
}

std::string spheres_json(const std::string& dir, const glm::dvec3& offset, int width, int height) {
  Writer w(offset);
  std::string obj = "prism_" + tag(offset) + ".obj";
  write_file(dir + "/" + obj, prism_obj(0.5 * offset));
  char size[64];
  std::snprintf(size, sizeof size, "\"width\": %d, \"height\": %d", width, height);
  return std::string(R"({"format": "raytree-scene", "version": 1,
  "camera": {"position": )") +
         w.json(0, 2.4, 5.5) + R"(, "look_at": )" + w.json(0, 0.4, 0.2) + R"(, "fov": 40, )" + size + R"(},
  "background": [0.1, 0.12, 0.15], "ambient": [0.15, 0.15, 0.15],
  "materials": {
    "floor": {"color": [0.9, 0.9, 0.85], "kd": 0.8, "checker": {"color2": [0.15, 0.2, 0.5], "size": 0.5}},
    "matte": {"color": [0.8, 0.3, 0.2], "kd": 0.9},
    "mirror": {"color": [0.1, 0.1, 0.1], "kd": 0.1, "ks": 0.5, "shininess": 60, "kr": [0.85, 0.85, 0.85]},
    "glass": {"color": [0, 0, 0], "kd": 0, "ks": 0.4, "shininess": 120, "kt": [0.9, 0.9, 0.9], "ior": 1.5},
    "prism": {"color": [0.3, 0.75, 0.3], "kd": 0.9},
    "box": {"color": [0.85, 0.75, 0.3], "kd": 0.9}},
  "lights": [{"type": "point", "position": )" +
         w.json(2.5, 5, 3.5) + R"(, "intensity": [0.9, 0.9, 0.9]},
    {"type": "point", "position": )" +
         w.json(-3, 3, 1) + R"(, "intensity": [0.35, 0.35, 0.35]}],
  "objects": [
    {"type": "plane", "name": "floor", "point": )" +
         w.json(0, 0, 0) + R"(, "normal": [0, 1, 0], "material": "floor"},
    {"type": "sphere", "name": "matte", "center": )" +
         w.json(-1.3, 0.5, 0.3) + R"(, "radius": 0.5, "material": "matte"},
    {"type": "sphere", "name": "mirror", "center": )" +
         w.json(0.1, 0.65, -0.8) + R"(, "radius": 0.65, "material": "mirror"},
    {"type": "sphere", "name": "glass", "center": )" +
         w.json(1.35, 0.45, 0.5) + R"(, "radius": 0.45, "material": "glass"},
    {"type": "mesh", "name": "prism", "file": ")" +
         obj + R"(", "material": "prism", "shading": "flat", "transform": {"translate": )" +
         w.json_vector(0.5 * offset) + R"(}},
    {"type": "sdf", "name": "box", "material": "box",
     "sdf": {"rounded_box": {"size": [0.5, 0.3, 0.4], "radius": 0.05}, "transform": {"translate": )" +
         w.json(0.75, 0.15, 1.55) + R"(}}}]}
)";
}

std::string wall_nff(const glm::dvec3& offset, int width, int height) {
  Writer w(offset);
  auto quad = [&](std::initializer_list<glm::dvec3> pts) {
    std::string s = "p 4\n";
    for (const glm::dvec3& p : pts) s += w.nff(p.x, p.y, p.z) + "\n";
    return s;
  };
  const double t = 0.02, x0 = -1.5, x1 = 1.5, top = 1.2;  // the wall: z from -t to 0
  std::string s = "# a thin wall standing on a floor, lit from behind\n";
  s += "v\nfrom " + w.nff(0.4, 1.5, 4.5) + "\nat " + w.nff(0, 0.45, 0) +
       "\nup 0 1 0\nangle 45\nhither 0.01\nresolution " + std::to_string(width) + " " + std::to_string(height) + "\n";
  s += "b 0.1 0.1 0.15\n";
  s += "l " + w.nff(0.8, 3.0, -3.5) + "\n";
  s += "l " + w.nff(-2.5, 2.5, 4.0) + " 0.5 0.5 0.5\n";
  s += "f 0.85 0.85 0.8 0.9 0 1 0 1\n";
  s += quad({{-4, 0, 4}, {4, 0, 4}, {4, 0, -4}, {-4, 0, -4}});
  s += "f 0.75 0.35 0.2 0.9 0 1 0 1\n";
  s += quad({{x0, 0, 0}, {x1, 0, 0}, {x1, top, 0}, {x0, top, 0}});      // front
  s += quad({{x1, 0, -t}, {x0, 0, -t}, {x0, top, -t}, {x1, top, -t}});  // back
  s += quad({{x0, top, 0}, {x1, top, 0}, {x1, top, -t}, {x0, top, -t}});
  s += quad({{x0, 0, -t}, {x0, 0, 0}, {x0, top, 0}, {x0, top, -t}});
  s += quad({{x1, 0, 0}, {x1, 0, -t}, {x1, top, -t}, {x1, top, 0}});
  s += "f 0.3 0.5 0.8 0.9 0 1 0 1\n";
  s += "s " + w.nff(1.1, 0.25, 1.3) + " 0.25\n";
  return s;
}

}  // namespace

const std::vector<std::string>& kinds() {
  static const std::vector<std::string> k = {"spheres", "wall"};
  return k;
}

std::string write_scene(const std::string& dir, const std::string& kind, const glm::dvec3& offset, int width,
                        int height) {
  std::filesystem::create_directories(dir);
  std::string path = dir + "/" + kind + "_" + tag(offset) + (kind == "wall" ? ".nff" : ".json");
  if (kind == "spheres")
    write_file(path, spheres_json(dir, offset, width, height));
  else if (kind == "wall")
    write_file(path, wall_nff(offset, width, height));
  else
    throw std::invalid_argument("unknown offset scene '" + kind + "'");
  return path;
}

const std::vector<Direction>& directions() {
  static const std::vector<Direction> d = {
      {"x", {1, 0, 0}}, {"y", {0, 1, 0}}, {"z", {0, 0, 1}}, {"diagonal", {1, 1, 1}}};
  return d;
}

const std::vector<double>& magnitudes() {
  static const std::vector<double> m = {1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9};
  return m;
}

std::vector<QueryRay> query_rays(const std::string& kind) {
  std::vector<QueryRay> r;
  if (kind == "spheres") {
    // Floor points 0.002 to 0.05 from the matte sphere's contact point (-1.3, 0, 0.3), from above and aside.
    for (double d : {0.002, 0.01, 0.05})
      for (glm::dvec3 dir : {glm::dvec3(1, 0, 0), glm::dvec3(0, 0, 1), glm::dvec3(-0.6, 0, -0.8)})
        r.push_back({glm::dvec3(-1.3, 0.5, 0.3) + 3.0 * dir + glm::dvec3(0, 2, 0), glm::dvec3(-1.3, 0, 0.3) + d * dir});
    // The mirror sphere's silhouette, 1e-3 inside and outside, seen from the camera side.
    for (double d : {-1e-3, 1e-3}) r.push_back({{0.1, 0.65, 5}, {0.1 + 0.65 + d, 0.65, -0.8}});
    // Grazing the glass sphere's top by 1e-3, and the prism's ridge and the box's top edge by 1e-3.
    for (double d : {-1e-3, 1e-3}) r.push_back({{1.35, 0.9 + d, 4}, {1.35, 0.9 + d, 0.5}});
    for (double d : {-1e-3, 1e-3}) r.push_back({{-0.45, 0.35 + d, 5}, {-0.45, 0.35 + d, 1.3}});
    for (double d : {-1e-3, 1e-3}) r.push_back({{0.75, 0.3 + d, 5}, {0.75, 0.3 + d, 1.55}});
  } else {
    // 1e-3 over and under the wall's top edge; through its thickness edge-on; onto the floor 0.002 in front of its
    // foot and 0.002 behind it (in its shadow), from the light's side.
    for (double d : {-1e-3, 1e-3}) r.push_back({{0.3, 1.2 + d, 4}, {0.3, 1.2 + d, -3}});
    r.push_back({{-4, 0.45, -0.01}, {4, 0.45, -0.01}});  // off the side faces' diagonals
    r.push_back({{1.5 + 1e-3, 0.6, 3}, {1.5 + 1e-3, 0.6, -3}});
    r.push_back({{1.5 - 1e-3, 0.6, 3}, {1.5 - 1e-3, 0.6, -3}});
    for (double z : {0.002, -0.022}) r.push_back({{0.8, 3.0, -3.5}, {0.2, 0.0, z}});
    r.push_back({{0.4, 1.5, 4.5}, {1.1 + 0.25 + 1e-3, 0.25, 1.3}});  // beside the sphere's silhouette
  }
  return r;
}

}  // namespace raytree::offset_scenes
