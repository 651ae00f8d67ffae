// display.h: what raytree view shows, as 8-bit RGB (row by row, 3 bytes a pixel, (0, 0) top-left): the image as
// its PNG holds it, or one AOV of the G-buffer (the lecture's deferred-shading buffers) in a display mode, and
// the outline of a picked object. An AOV's display is a function of its channels alone, as aov_channels gives
// them and as its EXR holds them (render --aov), so the window shows exactly what the file holds.
#pragma once

#include <vector>

#include "render/gbuffer.h"
#include "render/render.h"

namespace raytree {

// The display modes: the image, then one per AOV (gbuffer.h's AOV_* bits, in that order).
enum DisplayMode {
  DISPLAY_IMAGE,
  DISPLAY_DEPTH,  // grey: the frame's nearest depth over the depth (white there, falling off as 1 / distance); misses
                  // black
  DISPLAY_POSITION,  // each axis scaled from its 1st to its 99th percentile over the frame
  DISPLAY_NORMAL,    // 0.5 n + 0.5 per axis
  DISPLAY_ALBEDO,    // sRGB-encoded, as a PNG of it
  DISPLAY_OBJECT,    // a false colour per object index (object_colour); misses black
  DISPLAY_MATERIAL,  // a false colour per material index; misses black
  NUM_DISPLAY_MODES
};

const char* display_mode_name(int mode);  // "image", "depth", "position", ...
uint display_mode_aov(int mode);          // its AOV_* bit; 0 for the image

// The image as write_image's PNG holds it (srgb_byte of each linear value).
std::vector<unsigned char> image_rgb8(const Image& img);

// AOV mode `mode` of `pixels` pixels whose channels are c (found by name: aov_channels' names). Throws
// InputError if a channel is missing.
std::vector<unsigned char> aov_rgb8(int mode, const Channels& c, size_t pixels);

// The false colour of an object or material index: bright, and far apart for neighbouring indices.
void object_colour(uint id, unsigned char* rgb);

// Paints `rgb` (w x h) where object `object`'s pixels of g border another object's or the image's edge.
void outline_object(std::vector<unsigned char>& rgb, const GBuffer& g, uint object, const unsigned char colour[3]);

}  // namespace raytree
