// offset_scenes.h: the scenes of the floating-origin tests (issue 18, README.md "Numerical robustness"), written as
// files translated by any offset: every coordinate is the offset plus the scene's own, summed in double and printed
// with 17 digits, so the file holds each coordinate as exactly as a double can. The tests
// (tests/host/query/far_from_origin_test.cpp) render them at the offsets below on every backend and require the image
// at the origin; bench/offset_table.cpp prints the same comparison for any raytree binary.
#pragma once

#include <glm/glm.hpp>
#include <string>
#include <vector>

namespace raytree::offset_scenes {

// "spheres" (JSON): a checkered floor plane (the textured plane), a matte sphere resting on it (contact shadow), a
// mirror sphere, a glass sphere, a prism mesh (an OBJ whose vertices carry half the offset, the JSON transform the
// other half) and an SDF rounded box standing on the floor. "wall" (NFF): a floor, a wall 0.02 thick standing on it
// with a light behind it (the thin wall: no light may leak under or through it) and a small sphere resting in front.
const std::vector<std::string>& kinds();

// Writes scene `kind` translated by `offset` into directory `dir` (with the files it refers to), at width x height
// pixels; returns the scene file's path. Different offsets use different file names.
std::string write_scene(const std::string& dir, const std::string& kind, const glm::dvec3& offset, int width,
                        int height);

// The directions of the offsets: the axes and a diagonal.
struct Direction {
  std::string name;
  glm::dvec3 unit;  // a component of 1 on each axis it moves along
};
const std::vector<Direction>& directions();

// The magnitudes of the issue: 1e3 to 1e7, then 1e8 and 1e9 (up to the limit README.md states for text input).
const std::vector<double>& magnitudes();

// Points of the scene `kind` to aim query rays at (world coordinates at offset 0): near contacts and silhouettes,
// off exact edges so the answer does not rest on a tie. Each is (origin, target); the ray runs from origin toward
// target.
struct QueryRay {
  glm::dvec3 origin, target;
};
std::vector<QueryRay> query_rays(const std::string& kind);

}  // namespace raytree::offset_scenes
