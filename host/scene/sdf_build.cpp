// sdf_build.cpp: see sdf_build.h.
#include "scene/sdf_build.h"

#include <algorithm>

namespace raytree {
namespace {

// The uniform scale of a frame: the length of its first axis.
float frame_scale(const glm::mat4& m) { return glm::length(glm::vec3(m[0])); }

// The half extents of a primitive's box around its frame's origin; unbounded for a plane.
bool local_half_extents(const SdfExpr& e, glm::vec3* h) {
  const float4& a = e.params;
  switch (e.op) {
    case SDF_SPHERE:
      *h = glm::vec3(a.x);
      return true;
    case SDF_BOX:
    case SDF_ROUNDED_BOX:
      *h = glm::vec3(a.x, a.y, a.z);
      return true;
    case SDF_TORUS:
      *h = glm::vec3(a.x + a.y, a.y, a.x + a.y);
      return true;
    case SDF_CYLINDER:
      *h = glm::vec3(a.x, a.y, a.x);
      return true;
    case SDF_CAPSULE:
      *h = glm::vec3(a.x, a.y + a.x, a.x);
      return true;
  }
  return false;
}

SdfBounds transformed_box(const glm::mat4& world, glm::vec3 h) {
  SdfBounds b;
  for (int c = 0; c < 8; ++c) {
    glm::vec3 corner((c & 1) ? h.x : -h.x, (c & 2) ? h.y : -h.y, (c & 4) ? h.z : -h.z);
    glm::vec3 p = glm::vec3(world * glm::vec4(corner, 1.0f));
    b.lo = glm::min(b.lo, p);
    b.hi = glm::max(b.hi, p);
  }
  return b;
}

SdfBounds combine(const SdfExpr& e, const SdfBounds& a, const SdfBounds& b, float k_world) {
  if (e.op == SDF_DIFFERENCE) return a;
  if (e.op == SDF_INTERSECTION) {
    if (a.unbounded) return b;
    if (b.unbounded) return a;
    SdfBounds r;
    r.lo = glm::max(a.lo, b.lo);
    r.hi = glm::min(a.hi, b.hi);
    if (r.lo.x > r.hi.x || r.lo.y > r.hi.y || r.lo.z > r.hi.z)
      throw SdfError(e.path, "the intersection is empty: the bounds of \"a\" and \"b\" do not overlap");
    return r;
  }
  SdfBounds r;  // union, smooth union
  r.unbounded = a.unbounded || b.unbounded;
  r.lo = glm::min(a.lo, b.lo) - glm::vec3(k_world);
  r.hi = glm::max(a.hi, b.hi) + glm::vec3(k_world);
  return r;
}

SdfNode primitive_node(const SdfExpr& e, const glm::mat4& world_from_local, float scale) {
  glm::mat4 inv = glm::inverse(world_from_local);
  SdfNode n{};
  float4* rows[3] = {&n.row0, &n.row1, &n.row2};
  for (int r = 0; r < 3; ++r) *rows[r] = make_float4(inv[0][r], inv[1][r], inv[2][r], inv[3][r]);
  n.params = e.params;
  n.op = e.op;
  n.scale = scale;
  return n;
}

// Emits the postfix nodes of e; returns the operand-stack depth it needs.
struct Flattener {
  std::vector<SdfNode>& out;
  size_t first;

  int emit(const SdfExpr& e, const glm::mat4& world_from_parent, float parent_scale, int depth) {
    if (depth > SDF_STACK_SIZE)
      throw SdfError(e.path, "the tree is too deep (more than " + std::to_string(SDF_STACK_SIZE) + " levels)");
    glm::mat4 world = world_from_parent * e.transform;
    float scale = parent_scale * frame_scale(e.transform);
    if (e.op < SDF_UNION) {
      out.push_back(primitive_node(e, world, scale));
      return 1;
    }
    if (e.children.size() != 2) throw SdfError(e.path, "an operation needs two operands, \"a\" and \"b\"");
    int a = emit(e.children[0], world, scale, depth + 1);
    int b = emit(e.children[1], world, scale, depth + 1);
    SdfNode n{};
    n.op = e.op;
    n.k = e.k * scale;
    out.push_back(n);
    return std::max(a, b + 1);
  }
};

size_t node_count(const SdfExpr& e) {
  size_t n = 1;
  for (const SdfExpr& c : e.children) n += node_count(c);
  return n;
}

}  // namespace

SdfBounds sdf_bounds(const SdfExpr& e, const glm::mat4& world_from_parent) {
  glm::mat4 world = world_from_parent * e.transform;
  if (e.op < SDF_UNION) {
    glm::vec3 h;
    if (local_half_extents(e, &h)) return transformed_box(world, h);
    SdfBounds inf;
    inf.unbounded = true;
    return inf;
  }
  if (e.children.size() != 2) throw SdfError(e.path, "an operation needs two operands, \"a\" and \"b\"");
  float k_world = e.op == SDF_SMOOTH_UNION ? e.k * frame_scale(world) : 0.0f;
  return combine(e, sdf_bounds(e.children[0], world), sdf_bounds(e.children[1], world), k_world);
}

void append_sdf_object(Scene& scene, const SdfExpr& root, uint material, uint object, const SdfSettings& settings) {
  size_t first = scene.sdf_nodes.size();
  Flattener f{scene.sdf_nodes, first};
  size_t nodes = node_count(root);
  if (nodes > SDF_MAX_NODES)
    throw SdfError(root.path, "the tree has too many nodes (" + std::to_string(nodes) + ", at most " +
                                  std::to_string(SDF_MAX_NODES) + ")");
  try {
    int need = f.emit(root, glm::mat4(1.0f), 1.0f, 1);
    if (need > SDF_STACK_SIZE) throw SdfError(root.path, "the tree needs too deep an operand stack");
    SdfBounds b = sdf_bounds(root);
    if (b.unbounded)
      throw SdfError(root.path,
                     "the object is unbounded: a plane must be intersected with or subtracted from a bounded shape");
    glm::vec3 extent = b.hi - b.lo;
    float largest = std::max({extent.x, extent.y, extent.z});
    float eps0 = settings.epsilon > 0.0f ? settings.epsilon : 1e-4f * largest;
    glm::vec3 pad(std::max(4.0f * eps0, 1e-5f * largest));  // entries into the bounds lie off the surface
    SdfObject o{};
    o.lo = to_float4(b.lo - pad, eps0);
    o.hi = to_float4(b.hi + pad, 1.0f / settings.lipschitz);
    o.first = uint(first);
    o.count = uint(scene.sdf_nodes.size() - first);
    o.material = material;
    o.object = object;
    scene.sdf_objects.push_back(o);
  } catch (...) {
    scene.sdf_nodes.resize(first);
    throw;
  }
}

}  // namespace raytree
