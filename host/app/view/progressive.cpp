// progressive.cpp: see progressive.h.
#include "app/view/progressive.h"

#include <algorithm>
#include <cmath>

#include "kernels/camera.h"
#include "util/errors.h"

namespace raytree {

std::vector<int> progressive_order(int spp) {
  Camera cam{};
  cam.spp = uint(spp);
  uint n = sample_grid_side(uint(spp));
  std::vector<int> order = {int(camera_gbuffer_sample(cam))};
  std::vector<bool> taken(static_cast<size_t>(spp), false);
  taken[size_t(order[0])] = true;
  // The squared distance, wrapped around the pixel, between the centres of grid cells a and b.
  auto dist2 = [n](int a, int b) {
    auto axis = [n](int d) {
      d = std::abs(d) % int(n);
      d = std::min(d, int(n) - d);
      return d * d;
    };
    return axis(a % int(n) - b % int(n)) + axis(a / int(n) - b / int(n));
  };
  std::vector<int> nearest(static_cast<size_t>(spp));  // each sample's squared distance to the nearest one taken
  for (int s = 0; s < spp; ++s) nearest[size_t(s)] = dist2(s, order[0]);
  while (int(order.size()) < spp) {
    int best = -1;
    for (int s = 0; s < spp; ++s)
      if (!taken[size_t(s)] && (best < 0 || nearest[size_t(s)] > nearest[size_t(best)])) best = s;
    order.push_back(best);
    taken[size_t(best)] = true;
    for (int s = 0; s < spp; ++s) nearest[size_t(s)] = std::min(nearest[size_t(s)], dist2(s, best));
  }
  return order;
}

void Accumulation::reset(int width, int height, int spp) {
  sum_.width = width;
  sum_.height = height;
  sum_.rgb.assign(3 * size_t(width) * size_t(height), 0.0f);
  passes_ = 0;
  spp_ = spp;
}

void Accumulation::add(const Image& pass) {
  if (pass.width != sum_.width || pass.height != sum_.height)
    throw RuntimeError("a progressive pass of another size than the accumulation");
  for (size_t i = 0; i < sum_.rgb.size(); ++i) sum_.rgb[i] += pass.rgb[i];
  ++passes_;
}

Image Accumulation::image() const {
  if (done() || passes_ == 0) return sum_;
  Image img = sum_;
  float scale = float(spp_) / float(passes_);
  for (float& v : img.rgb) v *= scale;
  return img;
}

}  // namespace raytree
