// display.cpp: see display.h.
#include "app/view/display.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "kernels/random.h"
#include "util/errors.h"
#include "util/srgb.h"

namespace raytree {
namespace {

unsigned char unit_byte(float v) { return (unsigned char)std::lround(255.0f * std::clamp(v, 0.0f, 1.0f)); }

// The index of each of the AOV's channels in c (its names as aov_channels gives them).
std::vector<size_t> channel_indices(uint aov, const Channels& c) {
  GBuffer one;
  one.reset(1, 1);
  std::vector<size_t> idx;
  for (const std::string& name : aov_channels(one, aov).names) {
    auto it = std::find(c.names.begin(), c.names.end(), name);
    if (it == c.names.end()) throw InputError("the " + name + " channel is missing");
    idx.push_back(size_t(it - c.names.begin()));
  }
  return idx;
}

}  // namespace

const char* display_mode_name(int mode) {
  static const char* names[NUM_DISPLAY_MODES] = {"image",  "depth",  "position", "normal",
                                                 "albedo", "object", "material"};
  return mode >= 0 && mode < NUM_DISPLAY_MODES ? names[mode] : "unknown";
}

uint display_mode_aov(int mode) {
  static const uint bits[NUM_DISPLAY_MODES] = {0,          AOV_DEPTH,  AOV_POSITION, AOV_NORMAL,
                                               AOV_ALBEDO, AOV_OBJECT, AOV_MATERIAL};
  return mode >= 0 && mode < NUM_DISPLAY_MODES ? bits[mode] : 0u;
}

std::vector<unsigned char> image_rgb8(const Image& img) {
  std::vector<unsigned char> out(img.rgb.size());
  for (size_t i = 0; i < out.size(); ++i) out[i] = srgb_byte(img.rgb[i]);
  return out;
}

void object_colour(uint id, unsigned char* rgb) {
  uint h = pcg_hash(id + 1u);
  for (int k = 0; k < 3; ++k) rgb[k] = (unsigned char)(64u + ((h >> (8 * k)) & 0xffu) * 191u / 255u);
}

std::vector<unsigned char> aov_rgb8(int mode, const Channels& c, size_t pixels) {
  if (display_mode_aov(mode) == 0)
    throw InputError(std::string("display mode ") + display_mode_name(mode) + " is no AOV");
  std::vector<size_t> ch = channel_indices(display_mode_aov(mode), c);
  size_t stride = c.names.size();
  auto value = [&](size_t p, size_t k) { return c.data[p * stride + ch[k]]; };
  std::vector<unsigned char> out(3 * pixels, 0);
  // Depth: the nearest finite depth of the frame. Position: each axis from its 1st to its 99th percentile over the
  // frame (an infinite plane reaches far beyond what is worth a grey level).
  float nearest = std::numeric_limits<float>::infinity();
  std::vector<float> lo(ch.size(), 0.0f), hi(ch.size(), 0.0f);
  if (mode == DISPLAY_DEPTH)
    for (size_t p = 0; p < pixels; ++p)
      if (std::isfinite(value(p, 0)) && value(p, 0) > 0.0f) nearest = std::min(nearest, value(p, 0));
  if (mode == DISPLAY_POSITION)
    for (size_t k = 0; k < ch.size(); ++k) {
      std::vector<float> v;
      for (size_t p = 0; p < pixels; ++p)
        if (std::isfinite(value(p, k))) v.push_back(value(p, k));
      if (v.empty()) continue;
      std::sort(v.begin(), v.end());
      lo[k] = v[(v.size() - 1) / 100], hi[k] = v[(v.size() - 1) - (v.size() - 1) / 100];
    }
  auto scaled = [&](size_t p, size_t k) { return hi[k] > lo[k] ? (value(p, k) - lo[k]) / (hi[k] - lo[k]) : 1.0f; };
  for (size_t p = 0; p < pixels; ++p) {
    unsigned char* o = &out[3 * p];
    switch (mode) {
      case DISPLAY_DEPTH:
        if (std::isfinite(value(p, 0)) && value(p, 0) > 0.0f) o[0] = o[1] = o[2] = unit_byte(nearest / value(p, 0));
        break;
      case DISPLAY_POSITION:
        for (size_t k = 0; k < 3; ++k) o[k] = unit_byte(scaled(p, k));
        break;
      case DISPLAY_NORMAL:
        for (size_t k = 0; k < 3; ++k) o[k] = unit_byte(0.5f * value(p, k) + 0.5f);
        break;
      case DISPLAY_ALBEDO:
        for (size_t k = 0; k < 3; ++k) o[k] = srgb_byte(value(p, k));
        break;
      case DISPLAY_OBJECT:
      case DISPLAY_MATERIAL:
        if (value(p, 0) >= 0.0f) object_colour(uint(value(p, 0)), o);
        break;
    }
  }
  return out;
}

void outline_object(std::vector<unsigned char>& rgb, const GBuffer& g, uint object, const unsigned char colour[3]) {
  auto is = [&](int x, int y) {
    return x >= 0 && y >= 0 && x < g.width && y < g.height && g.at(x, y).object == object;
  };
  for (int y = 0; y < g.height; ++y)
    for (int x = 0; x < g.width; ++x)
      if (is(x, y) && !(is(x - 1, y) && is(x + 1, y) && is(x, y - 1) && is(x, y + 1)))
        std::copy(colour, colour + 3, &rgb[3 * (size_t(y) * size_t(g.width) + size_t(x))]);
}

}  // namespace raytree
