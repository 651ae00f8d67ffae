// sdf_build.cpp: see sdf_build.h. Transforms and bounds are computed in double (world coordinates may be far from
// the origin); only the device nodes and the object's bounds, in the working frame, are float.
#include "scene/sdf_build.h"

#include <algorithm>

#include "scene/floating_origin.h"

namespace raytree {
namespace {

// The uniform scale of a frame: the length of its first axis.
float frame_scale(const glm::dmat4& m) { return float(glm::length(glm::dvec3(m[0]))); }

// SdfBounds in double.
struct Box {
  glm::dvec3 lo{INFINITY}, hi{-INFINITY};
  bool unbounded = false;
};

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

Box transformed_box(const glm::dmat4& world, glm::vec3 h) {
  Box b;
  for (int c = 0; c < 8; ++c) {
    glm::dvec3 corner((c & 1) ? h.x : -h.x, (c & 2) ? h.y : -h.y, (c & 4) ? h.z : -h.z);
    glm::dvec3 p = glm::dvec3(world * glm::dvec4(corner, 1.0));
    b.lo = glm::min(b.lo, p);
    b.hi = glm::max(b.hi, p);
  }
  return b;
}

Box combine(const SdfExpr& e, const Box& a, const Box& b, double k_world) {
  if (e.op == SDF_DIFFERENCE) return a;
  if (e.op == SDF_INTERSECTION) {
    if (a.unbounded) return b;
    if (b.unbounded) return a;
    Box r;
    r.lo = glm::max(a.lo, b.lo);
    r.hi = glm::min(a.hi, b.hi);
    if (r.lo.x > r.hi.x || r.lo.y > r.hi.y || r.lo.z > r.hi.z)
      throw SdfError(e.path, "the intersection is empty: the bounds of \"a\" and \"b\" do not overlap");
    return r;
  }
  Box r;  // union, smooth union
  r.unbounded = a.unbounded || b.unbounded;
  r.lo = glm::min(a.lo, b.lo) - glm::dvec3(k_world);
  r.hi = glm::max(a.hi, b.hi) + glm::dvec3(k_world);
  return r;
}

SdfNode primitive_node(const SdfExpr& e, const glm::dmat4& world_from_local, float scale) {
  glm::dmat4 inv = glm::inverse(world_from_local);
  SdfNode n{};
  float4* rows[3] = {&n.row0, &n.row1, &n.row2};
  for (int r = 0; r < 3; ++r)
    *rows[r] = make_float4(float(inv[0][r]), float(inv[1][r]), float(inv[2][r]), float(inv[3][r]));
  n.params = e.params;
  n.op = e.op;
  n.scale = scale;
  return n;
}

// Emits the postfix nodes of e; returns the operand-stack depth it needs.
struct Flattener {
  std::vector<SdfNode>& out;
  size_t first;

  int emit(const SdfExpr& e, const glm::dmat4& world_from_parent, float parent_scale, int depth) {
    if (depth > SDF_STACK_SIZE)
      throw SdfError(e.path, "the tree is too deep (more than " + std::to_string(SDF_STACK_SIZE) + " levels)");
    glm::dmat4 world = world_from_parent * e.transform;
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

Box box_of(const SdfExpr& e, const glm::dmat4& world_from_parent) {
  glm::dmat4 world = world_from_parent * e.transform;
  if (e.op < SDF_UNION) {
    glm::vec3 h;
    if (local_half_extents(e, &h)) return transformed_box(world, h);
    Box inf;
    inf.unbounded = true;
    return inf;
  }
  if (e.children.size() != 2) throw SdfError(e.path, "an operation needs two operands, \"a\" and \"b\"");
  double k_world = e.op == SDF_SMOOTH_UNION ? double(e.k) * double(frame_scale(world)) : 0.0;
  return combine(e, box_of(e.children[0], world), box_of(e.children[1], world), k_world);
}

}  // namespace

SdfBounds sdf_bounds(const SdfExpr& e, const glm::dmat4& world_from_parent) {
  Box b = box_of(e, world_from_parent);
  SdfBounds r;
  r.lo = glm::vec3(b.lo);
  r.hi = glm::vec3(b.hi);
  r.unbounded = b.unbounded;
  return r;
}

void append_sdf_object(Scene& scene, const SdfExpr& root, uint material, uint object, const SdfSettings& settings) {
  size_t first = scene.sdf_nodes.size();
  Flattener f{scene.sdf_nodes, first};
  size_t nodes = node_count(root);
  if (nodes > SDF_MAX_NODES)
    throw SdfError(root.path, "the tree has too many nodes (" + std::to_string(nodes) + ", at most " +
                                  std::to_string(SDF_MAX_NODES) + ")");
  try {
    glm::dmat4 frame = world_to_frame(scene.origin);
    int need = f.emit(root, frame, 1.0f, 1);
    if (need > SDF_STACK_SIZE) throw SdfError(root.path, "the tree needs too deep an operand stack");
    SdfBounds b = sdf_bounds(root, frame);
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
