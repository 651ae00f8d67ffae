// image_io.h: image files through OpenImageIO. Chosen by extension: .png is 8-bit (linear values clamped to
// [0, 1], then sRGB-encoded); .exr and .hdr are linear float. A file is written whole or not at all: it is
// written beside the target under a temporary name and renamed into place. An EXR of a region of a larger image
// (Image::is_region) has its data window inside the full display window, as OpenEXR intends, and may carry string
// attributes (a part's settings: render/part.h); a PNG or HDR of a region holds its pixels only.
#pragma once

#include <string>
#include <vector>

#include "render/render.h"
#include "util/srgb.h"

namespace raytree {

// Throws InputError if PATH's extension is not one raytree writes (checked before a render starts).
void check_output_path(const std::string& path);

// String attributes of an EXR header, name and value (written as OpenEXR string attributes; other formats drop them).
using ImageAttributes = std::vector<std::pair<std::string, std::string>>;

// Throws RuntimeError if the image cannot be written; then nothing is left at PATH or beside it.
void write_image(const std::string& path, const Image& image, const ImageAttributes& attributes = {});

// Named float channels of one image, pixel-interleaved: data[i * names.size() + c] is channel c of pixel i.
struct Channels {
  std::vector<std::string> names;
  std::vector<float> data;
};

// Writes a float EXR of frame's size and place (its data window) holding frame's R G B (if rgb) followed by `extra`'s
// channels, under their names. Throws as write_image.
void write_exr_channels(const std::string& path, const Image& frame, bool rgb, const Channels& extra,
                        const ImageAttributes& attributes = {});

// Every channel of an image file as float, where its pixels lie (Image's x0, y0, full_width, full_height: the data
// window of an EXR; a whole image otherwise) and its string attributes.
struct ImageFile {
  Channels channels;
  Image frame;  // the size and place; frame.rgb stays empty
  ImageAttributes attributes;
  bool eight_bit = false;  // PNG: the channels are sRGB-encoded
  const std::string* attribute(const std::string& name) const;
};
ImageFile read_image_file(const std::string& path);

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
