// srgb.h: the sRGB transfer functions (IEC 61966-2-1), shared by image files (image_io.h) and the loaders'
// texture decoding, which must not need OpenImageIO.
#pragma once

#include <cmath>

namespace raytree {

// Linear [0, 1] (clamped) to sRGB-encoded [0, 1].
inline float srgb_encode(float x) {
  x = std::fmin(std::fmax(x, 0.0f), 1.0f);
  return x <= 0.0031308f ? 12.92f * x : 1.055f * std::pow(x, 1.0f / 2.4f) - 0.055f;
}

// Linear to the 8-bit sRGB value a PNG holds (and raytree view shows).
inline unsigned char srgb_byte(float x) { return (unsigned char)std::lround(255.0f * srgb_encode(x)); }

// sRGB-encoded [0, 1] to linear.
inline float srgb_decode(float x) { return x <= 0.04045f ? x / 12.92f : std::pow((x + 0.055f) / 1.055f, 2.4f); }

}  // namespace raytree
