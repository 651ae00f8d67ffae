// scene_json_sdf.cpp: the "sdf" objects of the JSON scene format (README.md, "SDF objects"): an expression
// tree of primitives and CSG operations, each node with an optional transform. Errors name the JSON path
// of the node at fault (e.g. "scene.json: /objects/3/sdf/b/sphere/radius: must be > 0").
#include "scene/scene_json_sdf.h"

#include <algorithm>

#include "scene/sdf_build.h"

namespace raytree {
namespace {

struct PrimitiveKind {
  const char* name;
  uint op;
};
const PrimitiveKind kPrimitives[] = {
    {"sphere", SDF_SPHERE}, {"box", SDF_BOX},           {"rounded_box", SDF_ROUNDED_BOX},
    {"torus", SDF_TORUS},   {"cylinder", SDF_CYLINDER}, {"capsule", SDF_CAPSULE},
    {"plane", SDF_PLANE}};
const PrimitiveKind kOperations[] = {{"union", SDF_UNION},
                                     {"intersection", SDF_INTERSECTION},
                                     {"difference", SDF_DIFFERENCE},
                                     {"smooth_union", SDF_SMOOTH_UNION}};

// A transform with one scale factor: distances scale back exactly only under uniform scale.
glm::dmat4 read_uniform_transform(const Node& n) {
  glm::dmat4 m = read_transform(n);
  if (!n.has("scale")) return m;
  Node s = n["scale"];
  glm::vec3 v = s.raw().is_array() ? s.vec3() : glm::vec3(s.number());
  if (!(v.x == v.y && v.y == v.z)) s.fail("an SDF node's scale must be uniform (one number)");
  if (!(v.x > 0.0f)) s.fail("must be > 0");
  return m;
}

float4 read_primitive(const Node& n, uint op) {
  switch (op) {
    case SDF_SPHERE:
      n.object({"radius"});
      return make_float4(n["radius"].positive(), 0, 0, 0);
    case SDF_BOX: {
      n.object({"size"});
      glm::vec3 s = n["size"].vec3();
      if (!(s.x > 0.0f && s.y > 0.0f && s.z > 0.0f)) n["size"].fail("sizes must be > 0");
      return to_float4(0.5f * s);
    }
    case SDF_ROUNDED_BOX: {
      n.object({"size", "radius"});
      glm::vec3 s = n["size"].vec3();
      if (!(s.x > 0.0f && s.y > 0.0f && s.z > 0.0f)) n["size"].fail("sizes must be > 0");
      float r = n["radius"].positive();
      if (2.0f * r > std::min(s.x, std::min(s.y, s.z))) n["radius"].fail("must be at most half the smallest size");
      return to_float4(0.5f * s, r);
    }
    case SDF_TORUS: {
      n.object({"major_radius", "minor_radius"});
      return make_float4(n["major_radius"].positive(), n["minor_radius"].positive(), 0, 0);
    }
    case SDF_CYLINDER:
      n.object({"radius", "height"});
      return make_float4(n["radius"].positive(), 0.5f * n["height"].positive(), 0, 0);
    case SDF_CAPSULE:
      n.object({"radius", "height"});
      return make_float4(n["radius"].positive(), 0.5f * n["height"].non_negative(), 0, 0);
  }
  n.object({"normal", "offset"});  // SDF_PLANE
  return to_float4(n["normal"].direction(), n.has("offset") ? n["offset"].number() : 0.0f);
}

// The single key of a node that names its primitive, or nullptr for an operation node.
const PrimitiveKind* node_primitive(const Node& n) {
  const PrimitiveKind* found = nullptr;
  for (const PrimitiveKind& p : kPrimitives) {
    if (!n.has(p.name)) continue;
    if (found) n.fail(std::string("a node has one primitive, not both \"") + found->name + "\" and \"" + p.name + "\"");
    found = &p;
  }
  return found;
}

uint read_operation(const Node& n) {
  std::string name = n["op"].str();
  for (const PrimitiveKind& o : kOperations)
    if (name == o.name) return o.op;
  n["op"].fail("unknown op \"" + name + "\" (expected union, intersection, difference or smooth_union)");
}

SdfExpr read_node(const Node& n, int depth) {
  if (!n.raw().is_object())
    n.fail(
        "expected an SDF node: a primitive (sphere, box, rounded_box, torus, cylinder, capsule, plane) or an \"op\"");
  if (depth > SDF_STACK_SIZE)
    n.fail("the SDF tree is too deep (more than " + std::to_string(SDF_STACK_SIZE) + " levels)");
  SdfExpr e;
  e.path = n.path();
  if (const PrimitiveKind* p = node_primitive(n)) {
    n.object({p->name, "transform"});
    e.op = p->op;
    e.params = read_primitive(n[p->name], p->op);
  } else if (n.has("op")) {
    e.op = read_operation(n);
    if (e.op == SDF_SMOOTH_UNION) {
      n.object({"op", "a", "b", "k", "transform"});
      e.k = n["k"].positive();
    } else {
      n.object({"op", "a", "b", "transform"});
    }
    e.children.push_back(read_node(n["a"], depth + 1));
    e.children.push_back(read_node(n["b"], depth + 1));
  } else {
    n.fail("expected a primitive key (sphere, box, rounded_box, torus, cylinder, capsule, plane) or \"op\"");
  }
  if (n.has("transform")) e.transform = read_uniform_transform(n["transform"]);
  return e;
}

}  // namespace

void read_sdf_object(const Node& n, Scene& scene, uint material, uint object) {
  n.object({"type", "name", "sdf", "material", "lipschitz", "epsilon"});
  SdfExpr root = read_node(n["sdf"], 1);
  SdfSettings settings;
  if (n.has("lipschitz")) settings.lipschitz = n["lipschitz"].positive();
  if (n.has("epsilon")) settings.epsilon = n["epsilon"].positive();
  try {
    append_sdf_object(scene, root, material, object, settings);
  } catch (const SdfError& e) {
    throw InputError(n.file() + ": " + e.path + ": " + e.what());
  }
}

}  // namespace raytree
