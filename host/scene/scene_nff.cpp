// scene_nff.cpp: Eric Haines' Neutral File Format, the format of his Standard Procedural Databases (the spec is
// NFF.TXT in the SPD; README.md, "NFF and PLY"). What maps to what:
//   v (from, at, up, angle, hither, resolution): the camera. NFF's angle spans the centres of the top and bottom
//     pixel rows, raytree's fov the image's edges, so tan(fov / 2) = tan(angle / 2) * yres / (yres - 1) (NFF's
//     pixels are square, so the horizontal angle follows). hither is read and ignored: raytree has no near plane.
//     A file without v gets raytree's default camera and headlight.
//   b r g b: the background.
//   l x y z [r g b]: a point light without falloff (kc = 1). NFF leaves the intensity to the program; Haines' SPD
//     Readme suggests sqrt(n) / (2 n) for each of n lights and as much again for the ambient term. NFF materials
//     have no ambient term here (ka = 0), so each light gets twice that, 1 / sqrt(n), times its colour (white if
//     none given): a single light has intensity 1.
//   f r g b Kd Ks Shine T ior: a material: Od = rgb, kd = Kd, ks = Ks, shininess = Shine, kr = Ks (Haines uses Ks
//     both for the highlight and as the mirror weight), kt = T, ior, Whitted's constant weights (FRESNEL_NONE) and
//     ka = 0. Primitives before the first f get the "default" material. raytree shades every surface two-sided,
//     which NFF asks for transparent objects and which one-sided ones do not notice.
//   s x y z r: an analytic sphere of radius |r| (a negative radius only says that the inside is the visible side).
//   c, base x y z r, apex x y z r: an open cone or cylinder (NFF: "the surface exists without endcaps", radii taken
//     as |r|), cut into 32 segments around the axis (two triangles each, one where a radius is 0), with the
//     cone's own vertex normals and SHADING_PHONG.
//   p n, then n vertices: a planar polygon, possibly concave, triangulated by ear clipping in the coordinate plane
//     it faces most (not a fan).
//   pp n, then n vertices each with its normal: a polygonal patch, triangulated likewise, with the normals
//     (normalised) as vertex normals and SHADING_PHONG.
// Each primitive is an object of its own, named FILE:LINE. "#" starts a comment that runs to the end of the line.
// Tokens are read across lines, so a count that does not match the data shows up as a misplaced token; every
// error names the file and line and what is wrong. Positions are parsed in double and moved to the working frame
// (floating_origin.h) before they become float; the checks on them (coincident points, polygons without area) are
// made in double, so they do not depend on the frame.
#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string_view>

#include "scene/floating_origin.h"
#include "scene/scene_loaders.h"
#include "util/errors.h"
#include "util/memory_files.h"
#include "util/run_limits.h"

namespace raytree {
namespace {

constexpr int kConeSegments = 32;

struct Token {
  std::string_view text;
  int line;
};

std::vector<Token> tokenize(const std::string& text) {
  std::vector<Token> tokens;
  int line = 1;
  size_t i = 0, n = text.size();
  while (i < n) {
    char c = text[i];
    if (c == '\n') {
      ++line, ++i;
    } else if (c == '#') {
      while (i < n && text[i] != '\n') ++i;
    } else if (std::isspace((unsigned char)c)) {
      ++i;
    } else {
      size_t start = i;
      while (i < n && text[i] != '#' && !std::isspace((unsigned char)text[i])) ++i;
      tokens.push_back(Token{std::string_view(text).substr(start, i - start), line});
    }
  }
  return tokens;
}

template <class T>
bool parse_number(std::string_view s, T& v) {
  if (!s.empty() && s[0] == '+') s.remove_prefix(1);
  auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  return ec == std::errc() && end == s.data() + s.size() && !s.empty();
}

// A point of a polygon projected onto a coordinate plane.
struct Point2 {
  double x, y;
};

double cross2(Point2 o, Point2 a, Point2 b) { return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x); }

// The polygon projected onto the coordinate plane its (Newell) normal is closest to, and its orientation there;
// both relative to its first vertex, so a polygon far from the origin keeps its shape.
std::vector<Point2> project_polygon(const std::vector<glm::dvec3>& pts, double& orientation) {
  glm::dvec3 n(0.0);
  for (size_t i = 0; i < pts.size(); ++i) n += glm::cross(pts[i] - pts[0], pts[(i + 1) % pts.size()] - pts[0]);
  glm::dvec3 a = glm::abs(n);
  int k = a.x >= a.y && a.x >= a.z ? 0 : (a.y >= a.z ? 1 : 2);
  std::vector<Point2> p;
  for (const glm::dvec3& v : pts) {
    glm::dvec3 q = v - pts[0];
    p.push_back(Point2{q[(k + 1) % 3], q[(k + 2) % 3]});
  }
  orientation = n[k] > 0.0 ? 1.0 : (n[k] < 0.0 ? -1.0 : 0.0);
  return p;
}

// Whether a vertex of the ring other than a, b, c lies inside or on the (positively oriented) triangle a b c.
// Adds the vertices it looked at to work.
bool any_vertex_inside(const std::vector<Point2>& p, const std::vector<uint32_t>& ring, uint32_t a, uint32_t b,
                       uint32_t c, double orientation, size_t& work) {
  auto same = [&](uint32_t i, uint32_t j) { return p[i].x == p[j].x && p[i].y == p[j].y; };
  work += ring.size();
  for (uint32_t r : ring) {
    if (same(r, a) || same(r, b) || same(r, c)) continue;
    if (orientation * cross2(p[a], p[b], p[r]) >= 0.0 && orientation * cross2(p[b], p[c], p[r]) >= 0.0 &&
        orientation * cross2(p[c], p[a], p[r]) >= 0.0)
      return true;
  }
  return false;
}

// How many vertex visits ear clipping may spend on one polygon (about a tenth of a second): ear clipping is
// quadratic in the vertex count, cubic for polygons that are not simple, so a large polygon could otherwise
// keep the loader busy for hours. What is left of the polygon when the budget is spent becomes a fan.
constexpr size_t kEarClippingWork = size_t(1) << 25;

// Ear clipping of a planar polygon: index triples in the polygon's own winding. Collinear vertices are dropped
// (they bound no area); where no ear is found (a polygon that is not simple) the most convex vertex is clipped,
// so the loop always ends; past kEarClippingWork the rest of the ring is a fan from its first vertex.
std::vector<std::array<uint32_t, 3>> triangulate_polygon(const std::vector<glm::dvec3>& pts) {
  double orientation = 0.0;
  std::vector<Point2> p = project_polygon(pts, orientation);
  std::vector<std::array<uint32_t, 3>> tris;
  if (orientation == 0.0) return tris;
  double lo_x = INFINITY, hi_x = -INFINITY, lo_y = INFINITY, hi_y = -INFINITY;
  for (const Point2& q : p)
    lo_x = std::fmin(lo_x, q.x), hi_x = std::fmax(hi_x, q.x), lo_y = std::fmin(lo_y, q.y), hi_y = std::fmax(hi_y, q.y);
  double extent = std::fmax(hi_x - lo_x, hi_y - lo_y), eps = 1e-12 * extent * extent;
  std::vector<uint32_t> ring(pts.size());
  for (size_t i = 0; i < ring.size(); ++i) ring[i] = uint32_t(i);
  size_t start = 0, work = 0;
  while (ring.size() >= 3 && work < kEarClippingWork) {
    size_t n = ring.size(), best = 0, clip = n;
    double best_turn = -INFINITY;
    bool collinear = false;
    for (size_t j = 0; j < n && clip == n; ++j, ++work) {
      size_t i = (start + j) % n;
      uint32_t a = ring[(i + n - 1) % n], b = ring[i], c = ring[(i + 1) % n];
      double turn = orientation * cross2(p[a], p[b], p[c]);
      if (std::fabs(turn) <= eps)
        clip = i, collinear = true;
      else if (turn > 0.0 && !any_vertex_inside(p, ring, a, b, c, orientation, work))
        clip = i;
      if (turn > best_turn) best_turn = turn, best = i;
    }
    if (clip == n) clip = best;
    if (!collinear) tris.push_back({ring[(clip + n - 1) % n], ring[clip], ring[(clip + 1) % n]});
    ring.erase(ring.begin() + long(clip));
    work += n;  // the erase
    start = clip == 0 ? 0 : clip - 1;
  }
  for (size_t k = 1; k + 1 < ring.size(); ++k) tris.push_back({ring[0], ring[k], ring[k + 1]});
  return tris;
}

// An orthonormal pair perpendicular to the unit vector w, with u x v = w.
void perpendicular_basis(glm::vec3 w, glm::vec3& u, glm::vec3& v) {
  glm::vec3 t = std::fabs(w.x) < 0.9f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0);
  u = glm::normalize(glm::cross(t, w));
  v = glm::cross(w, u);
}

class NffReader {
 public:
  NffReader(Scene& scene, const std::string& path, const std::string& text)
      : scene_(scene),
        path_(path),
        stem_(std::filesystem::path(path).filename().string()),
        tokens_(tokenize(text)),
        last_line_(int(std::count(text.begin(), text.end(), '\n')) + 1) {}

  void read() {
    while (pos_ < tokens_.size()) {
      Token t = tokens_[pos_++];
      if (t.text == "v")
        read_view(t.line);
      else if (t.text == "b")
        scene_.background = colour("the background colour");
      else if (t.text == "l")
        read_light();
      else if (t.text == "f")
        read_fill(t.line);
      else if (t.text == "s")
        read_sphere(t.line);
      else if (t.text == "c")
        read_cone(t.line);
      else if (t.text == "p")
        read_polygon(t.line, false);
      else if (t.text == "pp")
        read_polygon(t.line, true);
      else
        fail(t.line, "unknown entity '" + std::string(t.text) + "' (expected v, b, l, f, c, s, p or pp)");
    }
    finish();
  }

 private:
  [[noreturn]] void fail(int line, const std::string& what) const {
    throw InputError(path_ + ":" + std::to_string(line) + ": " + what);
  }

  const Token& next(const std::string& what) {
    if (pos_ == tokens_.size()) fail(last_line_, "the file ends early: expected " + what);
    return tokens_[pos_++];
  }

  float number(const std::string& what) {
    const Token& t = next(what);
    float v = 0.0f;
    if (!parse_number(t.text, v)) fail(t.line, "expected " + what + ", found '" + std::string(t.text) + "'");
    if (!std::isfinite(v)) fail(t.line, what + " must be a finite number");
    return v;
  }

  // A coordinate of a position, in double (within float's range, as number()).
  double coordinate(const std::string& what) {
    const Token& t = next(what);
    double v = 0.0;
    if (!parse_number(t.text, v)) fail(t.line, "expected " + what + ", found '" + std::string(t.text) + "'");
    if (!std::isfinite(v) || std::fabs(v) > double(std::numeric_limits<float>::max()))
      fail(t.line, what + " must be a finite number");
    return v;
  }

  int integer(const std::string& what, int lo, int hi) {
    const Token& t = next(what);
    int v = 0;
    auto [end, ec] = std::from_chars(t.text.data(), t.text.data() + t.text.size(), v);
    if (ec != std::errc() || end != t.text.data() + t.text.size())
      fail(t.line, "expected " + what + " (an integer), found '" + std::string(t.text) + "'");
    if (v < lo || v > hi) fail(t.line, what + " must be from " + std::to_string(lo) + " to " + std::to_string(hi));
    return v;
  }

  glm::vec3 vec3(const std::string& what) {
    float x = number(what + " (x)"), y = number(what + " (y)"), z = number(what + " (z)");
    return glm::vec3(x, y, z);
  }

  // A position in world coordinates, in double.
  glm::dvec3 point(const std::string& what) {
    double x = coordinate(what + " (x)"), y = coordinate(what + " (y)"), z = coordinate(what + " (z)");
    return glm::dvec3(x, y, z);
  }

  glm::vec3 local(const glm::dvec3& world) const { return to_frame(scene_.origin, world); }

  glm::vec3 colour(const std::string& what) {
    int line = pos_ < tokens_.size() ? tokens_[pos_].line : last_line_;
    float r = number(what + " (red)"), g = number(what + " (green)"), b = number(what + " (blue)");
    if (r < 0.0f || g < 0.0f || b < 0.0f) fail(line, what + " must not be negative");
    return glm::vec3(r, g, b);
  }

  void keyword(const char* word) {
    const Token& t = next(std::string("'") + word + "' in the viewpoint");
    if (t.text != word)
      fail(t.line, std::string("expected '") + word + "' in the viewpoint, found '" + std::string(t.text) + "'");
  }

  uint new_object(int line) {
    scene_.object_names.push_back(stem_ + ":" + std::to_string(line));
    return uint(scene_.object_names.size() - 1);
  }

  uint material() { return material_ >= 0 ? uint(material_) : default_material_index(scene_); }

  void read_view(int line) {
    if (has_view_) fail(line, "a second viewpoint ('v')");
    has_view_ = true;
    CameraSpec& cam = scene_.camera;
    keyword("from");
    glm::dvec3 from = point("the eye position");
    keyword("at");
    glm::dvec3 at = point("the point looked at");
    cam.position = local(from);
    cam.look_at = local(at);
    keyword("up");
    cam.up = vec3("the up vector");
    keyword("angle");
    float angle = number("the view angle");
    keyword("hither");
    number("the hither distance");
    keyword("resolution");
    cam.width = integer("the x resolution", 1, 65536);
    cam.height = integer("the y resolution", 1, 65536);
    if (!(angle > 0.0f && angle < 180.0f)) fail(line, "the view angle must be between 0 and 180 degrees");
    glm::dvec3 w = at - from;
    if (!(glm::length(w) > 0.0)) fail(line, "the viewpoint's 'at' must differ from 'from'");
    if (!(glm::length(glm::cross(glm::normalize(w), glm::dvec3(cam.up))) > 1e-6 * glm::length(glm::dvec3(cam.up))))
      fail(line, "the viewpoint's 'up' must be non-zero and not parallel to the view direction");
    cam.up = glm::normalize(cam.up);
    float half = glm::radians(angle) * 0.5f;
    float edge_scale = cam.height > 1 ? float(cam.height) / float(cam.height - 1) : 1.0f;
    cam.fov_deg = glm::degrees(2.0f * std::atan(std::tan(half) * edge_scale));
  }

  void read_light() {
    Light l{};
    l.type = LIGHT_POINT;
    l.position = to_float4(local(point("the light's position")));
    l.kc = 1.0f;
    glm::vec3 rgb(1.0f);
    if (pos_ < tokens_.size() && tokens_[pos_].line == tokens_[pos_ - 1].line) rgb = colour("the light's colour");
    l.intensity = to_float4(rgb);
    scene_.lights.push_back(l);
  }

  void read_fill(int line) {
    Material m = default_material();
    m.color = to_float4(colour("the fill colour"));
    m.kd = number("Kd");
    m.ks = number("Ks");
    m.shininess = number("Shine");
    float t = number("T (the transmittance)");
    float ior = number("the index of refraction");
    if (m.kd < 0.0f || m.ks < 0.0f || m.shininess < 0.0f || t < 0.0f)
      fail(line, "Kd, Ks, Shine and T must not be negative");
    if (t > 0.0f && !(ior > 0.0f)) fail(line, "a transparent material (T > 0) needs an index of refraction > 0");
    m.ka = 0.0f;
    m.kr = make_float4(m.ks, m.ks, m.ks, 0.0f);
    m.kt = make_float4(t, t, t, 0.0f);
    if (ior > 0.0f) m.ior = ior;  // opaque SPD materials give 0, which no ray uses
    m.fresnel = FRESNEL_NONE;
    scene_.materials.push_back(m);
    scene_.material_names.push_back(stem_ + ":" + std::to_string(line));
    material_ = int(scene_.materials.size() - 1);
  }

  void read_sphere(int line) {
    Sphere s{};
    glm::vec3 c = local(point("the sphere's centre"));
    float r = number("the sphere's radius");
    if (r == 0.0f) fail(line, "the sphere's radius must not be 0");
    s.center_radius = to_float4(c, std::fabs(r));
    s.material = material();
    s.object = new_object(line);
    scene_.spheres.push_back(s);
  }

  void read_cone(int line) {
    glm::dvec3 base = point("the cone's base centre");
    float r0 = std::fabs(number("the cone's base radius"));
    glm::dvec3 apex = point("the cone's apex centre");
    float r1 = std::fabs(number("the cone's apex radius"));
    if (!(glm::length(apex - base) > 0.0)) fail(line, "the cone's base and apex coincide");
    if (r0 == 0.0f && r1 == 0.0f) fail(line, "the cone's radii are both 0");
    tessellate_cone(local(base), r0, local(apex), r1, material(), new_object(line));
  }

  // The open lateral surface, outward-facing, with the exact surface normals of the cone at the vertices (at a
  // point apex, the normal of the segment's middle).
  void tessellate_cone(glm::vec3 base, float r0, glm::vec3 apex, float r1, uint mat, uint object) {
    float len = glm::length(apex - base);
    glm::vec3 w = (apex - base) / len, u, v;
    perpendicular_basis(w, u, v);
    auto radial = [&](float a) { return std::cos(a) * u + std::sin(a) * v; };
    auto normal = [&](float a) { return to_float4(glm::normalize(len * radial(a) + (r0 - r1) * w)); };
    for (int i = 0; i < kConeSegments; ++i) {
      float a0 = 2.0f * float(M_PI) * float(i) / kConeSegments, a1 = 2.0f * float(M_PI) * float(i + 1) / kConeSegments;
      float mid = 0.5f * (a0 + a1);
      float4 b0 = to_float4(base + r0 * radial(a0)), b1 = to_float4(base + r0 * radial(a1));
      float4 t0 = to_float4(apex + r1 * radial(a0)), t1 = to_float4(apex + r1 * radial(a1));
      float4 nb0 = normal(r0 > 0.0f ? a0 : mid), nb1 = normal(r0 > 0.0f ? a1 : mid);
      float4 nt0 = normal(r1 > 0.0f ? a0 : mid), nt1 = normal(r1 > 0.0f ? a1 : mid);
      if (r0 > 0.0f) add_triangle({b0, b1, t1}, {nb0, nb1, nt1}, mat, object);
      if (r1 > 0.0f) add_triangle({b0, t1, t0}, {nb0, nt1, nt0}, mat, object);
    }
  }

  // A triangle with vertex normals, shaded with SHADING_PHONG.
  void add_triangle(std::array<float4, 3> p, std::array<float4, 3> n, uint mat, uint object) {
    Triangle t = make_triangle(p[0], p[1], p[2], mat, object);
    TriangleAttributes a{};
    a.n0 = n[0], a.n1 = n[1], a.n2 = n[2];
    attach_attributes(scene_, t, a, SHADING_PHONG);
    scene_.triangles.push_back(t);
  }

  void read_polygon(int line, bool patch) {
    const char* kind = patch ? "patch" : "polygon";
    int n = integer(std::string("the ") + kind + "'s vertex count", 3, 1 << 20);
    std::vector<glm::dvec3> pts;
    std::vector<glm::vec3> normals;
    for (int i = 0; i < n; ++i) {
      std::string vertex =
          std::string("vertex ") + std::to_string(i + 1) + " of the " + kind + " on line " + std::to_string(line);
      pts.push_back(point(vertex));
      if (!patch) continue;
      glm::vec3 nv = vec3("the normal of " + vertex);
      if (!(glm::length(nv) > 0.0f)) fail(tokens_[pos_ - 1].line, "the normal of " + vertex + " is zero");
      normals.push_back(glm::normalize(nv));
    }
    std::vector<std::array<uint32_t, 3>> tris = triangulate_polygon(pts);
    if (tris.empty()) fail(line, std::string("the ") + kind + " has no area (its vertices are collinear or coincide)");
    uint mat = material(), object = new_object(line);
    for (const auto& t : tris) {
      std::array<float4, 3> p = {to_float4(local(pts[t[0]])), to_float4(local(pts[t[1]])), to_float4(local(pts[t[2]]))};
      if (patch)
        add_triangle(p, {to_float4(normals[t[0]]), to_float4(normals[t[1]]), to_float4(normals[t[2]])}, mat, object);
      else
        scene_.triangles.push_back(make_triangle(p[0], p[1], p[2], mat, object));
    }
  }

  void finish() {
    float scale = scene_.lights.empty() ? 1.0f : 1.0f / std::sqrt(float(scene_.lights.size()));
    for (Light& l : scene_.lights) l.intensity = to_float4(scale * to_vec3(l.intensity));
    if (!has_view_) add_default_camera_and_light(scene_);
    scene_.ray_tree.max_depth = 5;
  }

  Scene& scene_;
  const std::string& path_;
  std::string stem_;
  std::vector<Token> tokens_;
  int last_line_;
  size_t pos_ = 0;
  int material_ = -1;
  bool has_view_ = false;
};

}  // namespace

Scene load_nff_scene(const std::string& path, const glm::dvec3& origin) {
  check_input_file(path);
  std::unique_ptr<std::istream> in = open_input_file(path);
  if (!*in) throw InputError(path + ": cannot open the scene file");
  std::ostringstream text;
  text << in->rdbuf();
  if (in->bad()) throw InputError(path + ": cannot read the scene file");
  Scene scene;
  scene.path = path;
  scene.origin = origin;
  std::string contents = text.str();
  NffReader(scene, path, contents).read();
  return scene;
}

}  // namespace raytree
