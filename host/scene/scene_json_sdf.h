// scene_json_sdf.h: reads an object of type "sdf" of the JSON scene format (README.md, "SDF objects").
#pragma once

#include "scene/json_node.h"
#include "scene/scene.h"

namespace raytree {

// Appends the SDF object n (with its material and object index already resolved) to the scene. Throws
// InputError naming the file and the JSON path of the node at fault.
void read_sdf_object(const Node& n, Scene& scene, uint material, uint object);

}  // namespace raytree
