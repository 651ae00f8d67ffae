// ray_file.h: the ray files of `raytree cast` (README.md, "Ray queries"), kept apart from the casting itself so
// that the loaders library (and its fuzz target) can read them without OpenCL or Embree.
#pragma once

#include <string>
#include <vector>

#include "kernels/types.h"

namespace raytree {

// Rays from a text file (one per line: ox oy oz dx dy dz [tmin tmax]; '#' comments; nan, inf, -inf and
// denormals allowed) or a .bin file (little-endian float32, 8 per ray). InputError names file and line.
std::vector<Ray> read_rays(const std::string& path);

}  // namespace raytree
