// ray_file.h: the ray files of `raytree cast` (README.md, "Ray queries"), kept apart from the casting itself so
// that the loaders library (and its fuzz target) can read them without OpenCL or Embree.
#pragma once

#include <glm/glm.hpp>
#include <string>
#include <vector>

#include "kernels/types.h"

namespace raytree {

// Rays from a text file (one per line: ox oy oz dx dy dz [tmin tmax]; '#' comments; nan, inf, -inf and
// denormals allowed) or a .bin file (little-endian float32, 8 per ray). InputError names file and line (or ray).
// Origins are world coordinates, moved to the working frame of `origin` (Scene::origin, floating_origin.h) in double
// before they are rounded to float: text origins are parsed in double; .bin origins are float32 already, so they
// carry float's rounding at their world position (ulp(|o|) / 2: 0.004 at 1e5) before they move. Directions and
// tmin, tmax do not change, so neither do the t of the hits.
std::vector<Ray> read_rays(const std::string& path, const glm::dvec3& origin = glm::dvec3(0.0));

// A ray's interval starts at tmin >= 0 on every backend (Embree's rule; a NaN tmin is a miss, as NaN components are):
// InputError "<where>: tmin ... is negative" otherwise. read_rays checks every ray; the API checks what it is given.
void check_ray_tmin(double tmin, const std::string& where);

}  // namespace raytree
