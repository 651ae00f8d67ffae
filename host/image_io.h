// image_io.h: image files through OpenImageIO. Chosen by extension: .png is 8-bit (linear values clamped to
// [0, 1], then sRGB-encoded); .exr and .hdr are linear float. A file is written whole or not at all: it is
// written beside the target under a temporary name and renamed into place.
#pragma once

#include <string>

#include "render.h"
#include "srgb.h"

namespace raytree {

// Throws InputError if PATH's extension is not one raytree writes (checked before a render starts).
void check_output_path(const std::string& path);

// Throws RuntimeError if the image cannot be written; then nothing is left at PATH or beside it.
void write_image(const std::string& path, const Image& image);

// Reads an image as linear RGB (PNG is sRGB-decoded). Throws InputError if it cannot.
Image read_image(const std::string& path);

}  // namespace raytree
