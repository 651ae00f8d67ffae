// sdf_build.h: SDF (CSG) objects from an expression tree to the device form (kernels/types.h: SdfNode, SdfObject):
// the postfix node list with every transform composed into its primitives, the conservative bounds and the
// marching constants. Loaders (scene_json_sdf.cpp) build the tree; this checks what the kernels rely on.
#pragma once

#include <glm/glm.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "scene/scene.h"

namespace raytree {

// One node of an SDF expression: a primitive (op < SDF_UNION, with params as kernels/types.h's SDF_* say, in
// its own frame) or an operation on children a and b (op >= SDF_UNION).
struct SdfExpr {
  uint op = SDF_SPHERE;
  float4 params{};
  float k = 0.0f;             // SDF_SMOOTH_UNION: the blend radius, in this node's frame
  glm::dmat4 transform{1.0};  // this node's frame in its parent's: rotation, uniform scale, translation (double)
  std::vector<SdfExpr> children;
  std::string path;  // where it was read (the JSON path), for errors
};

// What is wrong with a tree, and the path of the node at fault.
struct SdfError : std::runtime_error {
  std::string path;
  SdfError(std::string where, const std::string& what) : std::runtime_error(what), path(std::move(where)) {}
};

// Marching settings of an object (README.md, "SDF objects").
struct SdfSettings {
  float lipschitz = 1.0f;  // a bound on the gradient's length: steps are distance / lipschitz
  float epsilon = 0.0f;    // eps0, the hit epsilon near the ray origin; 0: 1e-4 of the object's largest extent
};

// Conservative world bounds of a tree: union of the children, intersection of both boxes, the minuend of a
// difference, a smooth union's union padded by k. Unbounded (a plane not cut away) is infinite.
struct SdfBounds {
  glm::vec3 lo{INFINITY}, hi{-INFINITY};
  bool unbounded = false;
};
SdfBounds sdf_bounds(const SdfExpr& e, const glm::dmat4& world_from_parent = glm::dmat4(1.0));

// Appends the object to scene.sdf_objects and its nodes to scene.sdf_nodes, in the scene's working frame (the tree's
// transforms are world transforms: they are composed with world_to_frame(scene.origin) in double, and each
// primitive's inverse is taken in double, before the rows become float). Throws SdfError for a tree that is
// unbounded, empty (an intersection of disjoint bounds), too deep for SDF_STACK_SIZE or larger than SDF_MAX_NODES.
void append_sdf_object(Scene& scene, const SdfExpr& root, uint material, uint object, const SdfSettings& settings);

}  // namespace raytree
