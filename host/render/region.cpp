// region.cpp: see region.h.
#include "render/region.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <glm/glm.hpp>

#include "util/errors.h"

namespace raytree {

PixelRect parse_region(const std::string& text) {
  PixelRect r;
  char rest = 0;
  if (std::sscanf(text.c_str(), "%d,%d,%d,%d%c", &r.x0, &r.y0, &r.x1, &r.y1, &rest) != 4 || r.x0 < 0 || r.y0 < 0 ||
      r.x1 <= r.x0 || r.y1 <= r.y0)
    throw InputError("--region '" + text + "': expected X0,Y0,X1,Y1 with 0 <= X0 < X1 and 0 <= Y0 < Y1 (pixels)");
  return r;
}

TileIndex parse_tile(const std::string& text) {
  TileIndex t;
  char slash = 0, rest = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c", &t.index, &slash, &t.count, &rest) != 3 || slash != '/' || t.count < 1 ||
      t.index < 0 || t.index >= t.count)
    throw InputError("--tile '" + text + "': expected I/N with 0 <= I < N");
  return t;
}

std::string format_rect(const PixelRect& r) {
  return std::to_string(r.x0) + "," + std::to_string(r.y0) + "," + std::to_string(r.x1) + "," + std::to_string(r.y1);
}

PixelRect whole_image(const Scene& scene, const RenderOptions& o) {
  auto [w, h] = render_size(scene, o);
  return {0, 0, w, h};
}

PixelRect render_region(const Scene& scene, const RenderOptions& o) {
  PixelRect all = whole_image(scene, o);
  if (o.region.empty()) return all;
  const PixelRect& r = o.region;
  if (r.x0 < 0 || r.y0 < 0 || r.x1 > all.x1 || r.y1 > all.y1)
    throw InputError("region " + format_rect(r) + " is not inside the " + std::to_string(all.x1) + "x" +
                     std::to_string(all.y1) + " image");
  const AdaptiveSampling& a = o.adaptive;
  if (a.on && a.max_samples > 0 && !(r == all)) {
    long long side = (1ll << std::clamp(a.depth, 0, 8)) + 1, full = side * side;
    if (a.max_samples < full)
      throw InputError(
          "a region render with --aa adaptive needs no cap (--spp) or one of at least (2^depth + 1)^2 "
          "samples (--spp " +
          std::to_string(full) + " at --aa-depth " + std::to_string(a.depth) +
          "): under a smaller cap a pixel's splits depend on its neighbours' charges, and theirs on "
          "their neighbours', without bound");
  }
  return r;
}

int render_margin(const Scene& scene, const RenderOptions& o) {
  if (o.adaptive.on) return o.adaptive.neighbours ? 1 : 0;
  Filter f = render_filter(scene, o);
  return filter_gathers(f) ? int(std::floor(f.radius + 0.5f)) : 0;
}

PixelRect render_window(const Scene& scene, const RenderOptions& o) {
  PixelRect all = whole_image(scene, o), r = render_region(scene, o);
  int m = render_margin(scene, o);
  return {std::max(all.x0, r.x0 - m), std::max(all.y0, r.y0 - m), std::min(all.x1, r.x1 + m),
          std::min(all.y1, r.y1 + m)};
}

namespace {

// Image points of world positions through the pinhole camera: p - origin = s (corner + x du + y dv), s > 0 in front.
struct Projector {
  glm::dvec3 origin;
  glm::dmat3 inverse;
  explicit Projector(const Camera& c)
      : origin(c.origin.x, c.origin.y, c.origin.z),
        inverse(glm::inverse(glm::dmat3(glm::dvec3(c.corner.x, c.corner.y, c.corner.z),
                                        glm::dvec3(c.du.x, c.du.y, c.du.z), glm::dvec3(c.dv.x, c.dv.y, c.dv.z)))) {}
  // false if p is at or behind the eye's plane.
  bool project(glm::dvec3 p, double& x, double& y) const {
    glm::dvec3 q = inverse * (p - origin);
    if (!(q.x > 1e-12)) return false;
    x = q.y / q.x, y = q.z / q.x;
    return true;
  }
};

// How much more than a miss a hit on a material costs: its shadow rays, and the children of mirrors and glass.
double hit_factor(const Material& m, double shadow_slots) {
  bool mirror = m.kr.x > 0 || m.kr.y > 0 || m.kr.z > 0, glass = m.kt.x > 0 || m.kt.y > 0 || m.kt.z > 0;
  return (2.0 + shadow_slots) * (1.0 + (mirror ? 1.0 : 0.0) + (glass ? 2.0 : 0.0));
}

class CoverageGrid {
 public:
  CoverageGrid(CostMap& map, int w, int h)
      : map_(map), w_(w), h_(h), hit_(map.cost.size(), 0.0), count_(map.cost.size(), 0.0) {}
  // Marks the cells the image-space box [x0, x1] x [y0, y1] (pixels) overlaps with the factor f; `weight` > 0 counts
  // it as that many primitives of the BVH there.
  void cover(double x0, double y0, double x1, double y1, double f, double weight = 0.0) {
    if (!(x1 >= 0 && y1 >= 0 && x0 <= w_ && y0 <= h_)) return;
    int cx0 = cell_of(x0, map_.cells_x), cx1 = cell_of(x1, map_.cells_x);
    int cy0 = cell_of(y0, map_.cells_y), cy1 = cell_of(y1, map_.cells_y);
    for (int cy = cy0; cy <= cy1; ++cy)
      for (int cx = cx0; cx <= cx1; ++cx) {
        size_t i = size_t(cy) * size_t(map_.cells_x) + size_t(cx);
        hit_[i] = std::max(hit_[i], f);
        count_[i] += weight;
      }
  }
  void cover_all(double f, double weight) { cover(0, 0, w_, h_, f, weight); }
  // A hit costs its factor, and more where many primitives' bounds overlap: the deeper and busier traversal there
  // (a quarter more per doubling of the primitives).
  void finish() {
    for (size_t i = 0; i < hit_.size(); ++i) map_.cost[i] = 1.0 + hit_[i] * (1.0 + 0.25 * std::log2(1.0 + count_[i]));
  }

 private:
  int cell_of(double v, int cells) const {
    return std::clamp(int(std::floor(std::clamp(v, 0.0, 1e9) / map_.cell)), 0, cells - 1);
  }
  CostMap& map_;
  int w_, h_;
  std::vector<double> hit_, count_;
};

// Covers the projected bounds of the points p[0, n) (the corners of a primitive's bounds): all of the image when
// some lie behind the eye and some in front, nothing when all are behind.
void cover_points(CoverageGrid& grid, const Projector& proj, const glm::dvec3* p, int n, double f, double weight) {
  double x0 = INFINITY, y0 = INFINITY, x1 = -INFINITY, y1 = -INFINITY;
  int behind = 0;
  for (int i = 0; i < n; ++i) {
    double x, y;
    if (!proj.project(p[i], x, y)) {
      ++behind;
      continue;
    }
    x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
  }
  if (behind == n) return;
  if (behind > 0) return grid.cover_all(f, weight);
  grid.cover(x0, y0, x1, y1, f, weight);
}

void cover_box(CoverageGrid& grid, const Projector& proj, float4 lo, float4 hi, double f) {
  glm::dvec3 c[8];
  for (int k = 0; k < 8; ++k) c[k] = glm::dvec3(k & 1 ? hi.x : lo.x, k & 2 ? hi.y : lo.y, k & 4 ? hi.z : lo.z);
  cover_points(grid, proj, c, 8, f, 1.0);
}

glm::dvec3 dvec(float4 v) { return glm::dvec3(v.x, v.y, v.z); }

// The cut points splitting cost[0, n) into one run per share, run k getting about shares[k] / sum(shares) of the
// cost's sum (each cut at the nearer whole element), each run at least one element long.
std::vector<int> cuts_by_shares(const std::vector<double>& cost, const std::vector<int>& shares) {
  int n = int(cost.size()), parts = int(shares.size()), total = 0, before = 0;
  for (int s : shares) total += s;
  std::vector<double> prefix(size_t(n) + 1, 0.0);
  for (int i = 0; i < n; ++i) prefix[size_t(i) + 1] = prefix[size_t(i)] + cost[size_t(i)];
  std::vector<int> cuts(size_t(parts) + 1, 0);
  cuts[size_t(parts)] = n;
  for (int k = 1; k < parts; ++k) {
    before += shares[size_t(k) - 1];
    double target = prefix[size_t(n)] * double(before) / double(total);
    int c = int(std::lower_bound(prefix.begin(), prefix.end(), target) - prefix.begin());
    if (c > 0 && target - prefix[size_t(c) - 1] < prefix[size_t(c)] - target) --c;
    cuts[size_t(k)] = std::clamp(c, cuts[size_t(k) - 1] + 1, n - (parts - k));
  }
  return cuts;
}

}  // namespace

CostMap estimate_cost(const Scene& scene, const RenderOptions& o) {
  auto [w, h] = render_size(scene, o);
  CostMap map;
  map.cell = std::max(1, (std::max(w, h) + 63) / 64);
  map.cells_x = (w + map.cell - 1) / map.cell, map.cells_y = (h + map.cell - 1) / map.cell;
  map.cost.assign(size_t(map.cells_x) * size_t(map.cells_y), 1.0);
  Camera cam = make_camera(scene.camera, w, h);
  Projector proj(cam);
  double slots = 0;
  for (const Light& l : render_lights(scene, o)) slots += l.samples;
  auto factor = [&](uint material) {
    return material < scene.materials.size() ? hit_factor(scene.materials[material], slots) : 2.0 + slots;
  };
  CoverageGrid grid(map, w, h);
  // Dense meshes cover the same cells many times over: a million evenly spread triangles tell as much.
  size_t stride = std::max<size_t>(1, scene.triangles.size() >> 20);
  for (size_t i = 0; i < scene.triangles.size(); i += stride) {
    const Triangle& t = scene.triangles[i];
    glm::dvec3 p[3] = {dvec(t.v0), dvec(t.v1), dvec(t.v2)};
    cover_points(grid, proj, p, 3, factor(t.material), double(stride));
  }
  for (const Sphere& s : scene.spheres) {
    float r = s.center_radius.w;
    float4 lo = make_float4(s.center_radius.x - r, s.center_radius.y - r, s.center_radius.z - r, 0);
    float4 hi = make_float4(s.center_radius.x + r, s.center_radius.y + r, s.center_radius.z + r, 0);
    cover_box(grid, proj, lo, hi, factor(s.material));
  }
  for (const SdfObject& s : scene.sdf_objects) cover_box(grid, proj, s.lo, s.hi, factor(s.material));
  // Planes: the cells whose centre ray meets one in front of the eye.
  for (const Plane& pl : scene.planes)
    for (int cy = 0; cy < map.cells_y; ++cy)
      for (int cx = 0; cx < map.cells_x; ++cx) {
        double x = std::min(double(w), (cx + 0.5) * map.cell), y = std::min(double(h), (cy + 0.5) * map.cell);
        glm::dvec3 d = dvec(cam.corner) + x * dvec(cam.du) + y * dvec(cam.dv), n = dvec(pl.normal_d);
        double t = (double(pl.normal_d.w) - glm::dot(n, dvec(cam.origin))) / glm::dot(n, d);
        if (t > 0 && std::isfinite(t)) grid.cover(x, y, x, y, factor(pl.material));
      }
  grid.finish();
  return map;
}

std::vector<PixelRect> tile_plan(const Scene& scene, const RenderOptions& o, int n) {
  auto [w, h] = render_size(scene, o);
  if (n < 1 || size_t(n) > size_t(w) * size_t(h))
    throw InputError(std::to_string(n) + " tiles do not fit a " + std::to_string(w) + "x" + std::to_string(h) +
                     " image (each tile needs a pixel)");
  int bands = std::clamp(int(std::lround(std::sqrt(double(n) * double(h) / double(w)))), 1, std::min(n, h));
  while (bands > 1 && (n + bands - 1) / bands > w) --bands;  // a band has at most w tiles
  while ((n + bands - 1) / bands > w) ++bands;
  CostMap map = estimate_cost(scene, o);
  auto pixel_cost = [&](int x, int y) {
    return map.cost[size_t(y / map.cell) * size_t(map.cells_x) + size_t(x / map.cell)];
  };
  // Band b holds shares[b] tiles and gets that share of the cost; then each of its tiles an equal share of the band's.
  std::vector<int> shares(static_cast<size_t>(bands));
  for (int b = 0; b < bands; ++b) shares[size_t(b)] = n / bands + (b < n % bands ? 1 : 0);
  std::vector<double> rows(size_t(h), 0.0);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) rows[size_t(y)] += pixel_cost(x, y);
  std::vector<int> ycut = cuts_by_shares(rows, shares);
  std::vector<PixelRect> tiles;
  for (int b = 0; b < bands; ++b) {
    std::vector<double> cols(size_t(w), 0.0);
    for (int y = ycut[size_t(b)]; y < ycut[size_t(b) + 1]; ++y)
      for (int x = 0; x < w; ++x) cols[size_t(x)] += pixel_cost(x, y);
    std::vector<int> xcut = cuts_by_shares(cols, std::vector<int>(size_t(shares[size_t(b)]), 1));
    for (size_t k = 0; k + 1 < xcut.size(); ++k)
      tiles.push_back({xcut[k], ycut[size_t(b)], xcut[k + 1], ycut[size_t(b) + 1]});
  }
  return tiles;
}

}  // namespace raytree
