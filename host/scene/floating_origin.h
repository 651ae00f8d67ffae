// floating_origin.h: the floating origin (README.md, "Numerical robustness"). Loaders read every position in double
// and store it in float relative to the scene's working origin (Scene::origin; world = stored + origin), rounding
// once, so a scene far from the world origin is stored as precisely as the same scene at the origin. The origin is
// the centre of the scene's bounds (rounded to a power of two near its size); a scene that already lies around the
// world origin keeps origin 0.
//
// Guarantee: every stored position of the bounded primitives is within 2^-21 of the scene's extent (the largest
// side of their bounding box) of its world value in double, wherever the scene sits (2^-24 for a scene that was moved;
// 2^-21 bounds what a scene left around the origin may lose). Positions that go out (AOV P, pick points) go back to
// world coordinates in double (to_world).
#pragma once

#include <glm/glm.hpp>
#include <string>

#include "scene/scene.h"

namespace raytree {

// A world position (double) in the working frame of `origin`, rounded once to float.
inline glm::vec3 to_frame(const glm::dvec3& origin, const glm::dvec3& world) { return glm::vec3(world - origin); }

// A working-frame position back in world coordinates, in double.
inline glm::dvec3 to_world(const glm::dvec3& origin, glm::vec3 local) { return glm::dvec3(local) + origin; }

// The affine map from world coordinates to the working frame (a translation by -origin), for loaders to compose
// with a mesh's or an SDF node's own transform, in double, before anything is rounded.
glm::dmat4 world_to_frame(const glm::dvec3& origin);

// The working origin for a scene loaded with origin 0 (every position in world coordinates, rounded to float: precise
// enough to place the origin). Per axis: 0 where the bounds of the bounded primitives (triangles, spheres, SDF
// objects; without any, the camera's position and look_at) lie within 16 times their largest half extent h of 0
// (at most 4 bits lost against centring; every scene authored around the origin stays as it was); otherwise the
// centre of the bounds, rounded to a multiple of the largest power of two not above h (so the scene's coordinates
// stay within 1.5 h, and moving float32 input, PLY and glTF vertices or .bin rays, is exact).
glm::dvec3 choose_working_origin(const Scene& world_scene);

// Anchors checkers to world coordinates: a checker material's phase (kernels/types.h, Material) becomes the working
// origin in cells of its pattern, modulo 2 (0 at origin 0).
void set_checker_phases(Scene& scene);

// Refuses (InputError) a scene whose bounded primitives span more than float's range on an axis in their working
// frame: rtcBuildBVH's binning (it asserted on one) and the quantized BVH boxes (kernels/types.h: BvhNode) take that
// extent in float. Both backends check it, so they take the same scenes.
void check_float_extent(const Scene& scene);

// What one float frame keeps of a scene (raytree info, render --stats).
struct FramePrecision {
  glm::dvec3 origin{0.0};
  double extent = 0.0;       // the largest side of the bounded primitives' bounding box
  double largest = 0.0;      // E: their largest |coordinate| in the working frame
  double step = 0.0;         // ulp(E) in float: positions are kept to half of it
  double median_size = 0.0;  // the median primitive's size: a triangle's longest edge, a sphere's diameter, an SDF
                             // object's largest side; 0 without bounded primitives
  double steps = 0.0;        // median_size / step: how many float steps the typical primitive spans
};
FramePrecision frame_precision(const Scene& scene);

// Below this many float steps across its median primitive, a scene's detail is lost to float in one frame: secondary
// rays leave their surface by up to 256 steps (Waechter & Binder's offset, kernels/intersect.h), so a primitive that
// spans fewer than 16 such offsets loses contact shadows, thin walls and the shape of its facets.
constexpr double kFrameDetailSteps = 4096.0;

// The --stats / info lines: "working origin: ..." and, when the scene needs more than float holds
// (steps < kFrameDetailSteps), a "warning: ..." line. Each line ends in '\n'.
std::string describe_frame(const Scene& scene);

}  // namespace raytree
