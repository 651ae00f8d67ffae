// adaptive.cpp: see adaptive.h.
#include "render/adaptive.h"

#include <algorithm>
#include <cstdint>
#include <unordered_map>
#include <unordered_set>

#include "kernels/random.h"
#include "render/image_io.h"
#include "util/errors.h"

namespace raytree {
namespace {

// A square of the subdivision: top-left corner and side in lattice steps, and the pixel it lies in.
struct Square {
  uint64_t x, y, size;
  uint32_t pixel;
};

// The traced lattice points (step 1 / 2^depth pixel): each is asked for once and traced in the next pass.
class Lattice {
 public:
  // footprint: the side, in pixels, of the square every point's ray cone stands for (kernels/cone.h).
  // (x0, y0): where the lattice's pixel (0, 0) lies in the whole image.
  Lattice(int width, int x0, int y0, int depth, float footprint, const TracePoints& trace, RenderStats& stats)
      : step(uint64_t(1) << depth),
        columns_(uint64_t(width) * step + 1),
        x0_(uint64_t(x0) * step),
        y0_(uint64_t(y0) * step),
        footprint_(footprint),
        trace_(trace),
        stats_(stats) {}

  bool known(uint64_t x, uint64_t y) const { return value_.count(key(x, y)) != 0; }
  float3 at(uint64_t x, uint64_t y) const { return value_.at(key(x, y)); }

  // Asks for point (x, y) (nothing if it is known or asked for); true if it is new.
  bool want(uint64_t x, uint64_t y) {
    if (!value_.emplace(key(x, y), make_float3(0, 0, 0)).second) return false;
    keys_.push_back(key(x, y));
    points_.push_back(make_float4(float(x + x0_) / float(step), float(y + y0_) / float(step), footprint_, 0));
    return true;
  }

  void trace_pending() {
    if (points_.empty()) return;
    std::vector<float3> c = trace_(points_);
    for (size_t i = 0; i < keys_.size(); ++i) value_[keys_[i]] = c[i];
    stats_.primary_rays += points_.size();
    keys_.clear();
    points_.clear();
  }

  const uint64_t step;

 private:
  uint64_t key(uint64_t x, uint64_t y) const { return y * columns_ + x; }
  uint64_t columns_, x0_, y0_;
  float footprint_;
  const TracePoints& trace_;
  RenderStats& stats_;
  std::unordered_map<uint64_t, float3> value_;
  std::vector<uint64_t> keys_;
  std::vector<float4> points_;
};

// The samples of a square: its four corners, then its centre if traced; returns how many (4 or 5).
int square_samples(const Lattice& lat, const Square& s, float3 c[5]) {
  uint64_t h = s.size / 2;
  c[0] = lat.at(s.x, s.y), c[1] = lat.at(s.x + s.size, s.y);
  c[2] = lat.at(s.x, s.y + s.size), c[3] = lat.at(s.x + s.size, s.y + s.size);
  if (s.size < 2 || !lat.known(s.x + h, s.y + h)) return 4;
  c[4] = lat.at(s.x + h, s.y + h);
  return 5;
}

// What the threshold compares: linear radiance, or its display value (clamped to [0, 1], sRGB-encoded).
float3 contrast_value(float3 c, bool perceptual) {
  if (!perceptual) return c;
  return make_float3(srgb_encode(c.x), srgb_encode(c.y), srgb_encode(c.z));
}

// The largest per-channel spread of n samples.
float spread(const float3* in, int n, bool perceptual) {
  float3 c[5] = {};
  for (int i = 0; i < n; ++i) c[i] = contrast_value(in[i], perceptual);
  float3 lo = c[0], hi = c[0];
  for (int i = 1; i < n; ++i) lo = fmin(lo, c[i]), hi = fmax(hi, c[i]);
  return std::max({hi.x - lo.x, hi.y - lo.y, hi.z - lo.z});
}

// The five new points of a split (edge midpoints and centre).
void split_points(const Square& s, uint64_t p[5][2]) {
  uint64_t h = s.size / 2;
  uint64_t q[5][2] = {
      {s.x + h, s.y}, {s.x, s.y + h}, {s.x + h, s.y + h}, {s.x + s.size, s.y + h}, {s.x + h, s.y + s.size}};
  std::copy(&q[0][0], &q[0][0] + 10, &p[0][0]);
}

uint64_t split_key(const Square& s, uint64_t columns) {
  int lg = 0;
  while ((uint64_t(1) << lg) < s.size) ++lg;
  return (s.y * columns + s.x) * 16 + uint64_t(lg);
}

// What each pixel has been charged for the points traced, in quarters of a sample: a point is shared equally by
// the pixels it lies in (1, 2 on a pixel edge, 4 at a pixel corner; fewer on the image border).
class Charges {
 public:
  Charges(int width, int height, uint64_t step)
      : w_(width), h_(height), step_(step), quarters_(size_t(width) * size_t(height), 0) {}

  // The pixels point (x, y) lies in, with their shares (quarters); returns how many.
  int shares(uint64_t x, uint64_t y, uint32_t pixel[4]) const {
    int xs[2], ys[2], nx = axis(x, w_, xs), ny = axis(y, h_, ys), n = 0;
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) pixel[n++] = uint32_t(ys[j] * w_ + xs[i]);
    return n;
  }
  // Whether charging the new ones of these points keeps every pixel within `cap` samples.
  bool fits(const Lattice& lat, const uint64_t (*p)[2], int count, int cap) {
    std::unordered_map<uint32_t, int> extra;
    for (int k = 0; k < count; ++k) {
      if (lat.known(p[k][0], p[k][1])) continue;
      uint32_t px[4];
      int n = shares(p[k][0], p[k][1], px);
      for (int i = 0; i < n; ++i) extra[px[i]] += 4 / n;
    }
    for (auto& [px, q] : extra)
      if (quarters_[px] + q > 4 * cap) return false;
    return true;
  }
  void charge(uint64_t x, uint64_t y) {
    uint32_t px[4];
    int n = shares(x, y, px);
    for (int i = 0; i < n; ++i) quarters_[px[i]] += 4 / n;
  }
  int max_samples() const { return (*std::max_element(quarters_.begin(), quarters_.end()) + 3) / 4; }

 private:
  // The pixel columns (or rows) coordinate v of the lattice lies in: one inside a pixel, two on a boundary.
  int axis(uint64_t v, int size, int out[2]) const {
    int n = 0, cell = int(v / step_);
    if (v % step_ == 0 && cell > 0) out[n++] = cell - 1;
    if (cell < size) out[n++] = cell;
    return n;
  }
  int w_, h_;
  uint64_t step_;
  std::vector<int> quarters_;
};

}  // namespace

float adaptive_footprint(const AdaptiveSampling& a) {
  if (a.max_samples > 0) return 1.0f / float(sample_grid_side(uint(a.max_samples)));
  return 1.0f / float(1 << std::clamp(a.depth, 0, 8));
}

Image adaptive_supersample(const PixelRect& window, const AdaptiveSampling& a, const TracePoints& trace,
                           RenderStats& stats) {
  if (a.depth < 0 || a.depth > 8) throw InputError("the adaptive depth must be from 0 to 8");
  const int width = window.width(), height = window.height();
  Lattice lat(width, window.x0, window.y0, a.depth, adaptive_footprint(a), trace, stats);
  const uint64_t step = lat.step, columns = uint64_t(width) * step + 1;
  const int cap = a.max_samples > 0 ? a.max_samples : 1 << 28;
  Charges charges(width, height, step);
  auto want = [&](uint64_t x, uint64_t y) {
    if (lat.want(x, y)) charges.charge(x, y);
  };
  std::vector<Square> active;
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x)
      active.push_back({uint64_t(x) * step, uint64_t(y) * step, step, uint32_t(y * width + x)});
  for (int y = 0; y <= height; ++y)
    for (int x = 0; x <= width; ++x) want(uint64_t(x) * step, uint64_t(y) * step);
  if (a.centre && step >= 2)
    for (const Square& s : active) want(s.x + step / 2, s.y + step / 2);
  lat.trace_pending();

  std::vector<char> contrast;  // level 0: whether each pixel's samples exceed the threshold
  for (const Square& s : active) {
    float3 c[5];
    contrast.push_back(spread(c, square_samples(lat, s, c), a.perceptual) > a.threshold);
  }
  auto first_split = [&](uint32_t p) {
    int x = int(p) % width, y = int(p) / width;
    if (!a.neighbours) return contrast[p] != 0;
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        int nx = x + dx, ny = y + dy;
        if (nx >= 0 && ny >= 0 && nx < width && ny < height && contrast[size_t(ny) * size_t(width) + size_t(nx)])
          return true;
      }
    return false;
  };

  std::unordered_set<uint64_t> split;
  for (int level = 0; level < a.depth && !active.empty(); ++level) {
    std::vector<Square> next;
    for (const Square& s : active) {
      float3 c[5];
      bool wanted =
          level == 0 ? first_split(s.pixel) : spread(c, square_samples(lat, s, c), a.perceptual) > a.threshold;
      if (!wanted) continue;
      uint64_t p[5][2];
      split_points(s, p);
      if (!charges.fits(lat, p, 5, cap)) continue;
      for (auto& q : p) want(q[0], q[1]);
      split.insert(split_key(s, columns));
      uint64_t h = s.size / 2;
      for (uint64_t dy = 0; dy < 2; ++dy)
        for (uint64_t dx = 0; dx < 2; ++dx) next.push_back({s.x + dx * h, s.y + dy * h, h, s.pixel});
    }
    lat.trace_pending();
    active.swap(next);
  }

  Image img;
  img.width = width;
  img.height = height;
  img.rgb.assign(3 * size_t(width) * size_t(height), 0.0f);
  std::vector<Square> stack;
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      float3 sum = make_float3(0, 0, 0);  // each leaf's value weighted by its share of the pixel's area
      stack.assign(1, {uint64_t(x) * step, uint64_t(y) * step, step, 0});
      while (!stack.empty()) {
        Square s = stack.back();
        stack.pop_back();
        if (split.count(split_key(s, columns))) {
          uint64_t h = s.size / 2;
          for (uint64_t dy = 0; dy < 2; ++dy)
            for (uint64_t dx = 0; dx < 2; ++dx) stack.push_back({s.x + dx * h, s.y + dy * h, h, 0});
          continue;
        }
        float3 c[5];
        int n = square_samples(lat, s, c);
        float area = float(s.size * s.size) / float(step * step);
        float3 corners = (c[0] + c[1] + c[2] + c[3]) * 0.25f;
        sum += (n == 5 ? corners * 0.5f + c[4] * 0.5f : corners) * area;
      }
      float* px = img.at(x, y);
      px[0] = sum.x, px[1] = sum.y, px[2] = sum.z;
    }
  stats.samples_per_pixel_mean = double(stats.primary_rays) / double(std::max(1, width * height));
  stats.samples_per_pixel_max = charges.max_samples();
  return img;
}

}  // namespace raytree
