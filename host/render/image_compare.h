// image_compare.h: the one image metric raytree's parity checks use (the tests, `raytree devices --check`): the
// share of pixels whose 8-bit sRGB values differ by more than a tolerance in any channel.
#pragma once

#include <cmath>
#include <cstddef>

#include "render/render.h"
#include "util/srgb.h"

namespace raytree {

// Of the pixels of a and b (the same size), the share differing by more than tol (default 2/255) in a channel
// once clamped, sRGB-encoded and rounded to 8 bits.
inline double share_of_pixels_differing(const Image& a, const Image& b, float tol = 2.0f / 255.0f) {
  size_t n = size_t(a.width) * size_t(a.height), bad = 0;
  for (size_t i = 0; i < n; ++i) {
    bool differs = false;
    for (int c = 0; c < 3; ++c) {
      float ea = std::round(255.0f * srgb_encode(a.rgb[3 * i + c])) / 255.0f;
      float eb = std::round(255.0f * srgb_encode(b.rgb[3 * i + c])) / 255.0f;
      differs = differs || std::fabs(ea - eb) > tol + 1e-6f;
    }
    bad += differs;
  }
  return n ? double(bad) / double(n) : 0.0;
}

}  // namespace raytree
