// image_io.h: image files through OpenImageIO. Chosen by extension: .png is 8-bit (linear values clamped to
// [0, 1], then sRGB-encoded); .exr and .hdr are linear float. A file is written whole or not at all: it is
// written beside the target under a temporary name and renamed into place.
#pragma once

#include <string>
#include <vector>

#include "render/render.h"
#include "util/srgb.h"

namespace raytree {

// Throws InputError if PATH's extension is not one raytree writes (checked before a render starts).
void check_output_path(const std::string& path);

// Throws RuntimeError if the image cannot be written; then nothing is left at PATH or beside it.
void write_image(const std::string& path, const Image& image);

// Named float channels of one image, pixel-interleaved: data[i * names.size() + c] is channel c of pixel i.
struct Channels {
  std::vector<std::string> names;
  std::vector<float> data;
};

// Writes a float EXR holding `image`'s R G B (if given) followed by `extra`'s channels, under their names.
// Throws as write_image.
void write_exr_channels(const std::string& path, int width, int height, const Image* image, const Channels& extra);

// Reads every channel of an image file as float, under the names the file gives them.
Channels read_channels(const std::string& path, int* width, int* height);

// Reads an image as linear RGB (PNG is sRGB-decoded). Throws InputError if it cannot.
Image read_image(const std::string& path);

// The root-mean-square difference of two images of the same size, over every channel of every pixel (linear values).
double image_rmse(const Image& a, const Image& b);

// The parity metric of the tests (README.md, "Tests"): the share of pixels of two images of the same size that differ
// by more than `tol` (in 8-bit sRGB steps / 255, as a PNG would store them) in any channel.
double share_of_pixels_differing(const Image& a, const Image& b, float tol = 2.0f / 255.0f);

// The largest difference of any channel of any pixel, in linear values (and infinity for NaN against a number).
double max_abs_difference(const Image& a, const Image& b);

}  // namespace raytree
