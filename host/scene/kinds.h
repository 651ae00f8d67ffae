// kinds.h: the host's view of the kind tables of kernels/types.h (RT_PRIM_KINDS, RT_LIGHT_KINDS, RT_FEATURE_LIST):
// each kind's facts as a plain struct, a visitor over a scene's primitive vectors in kind order, and each primitive
// kind's bounds. Code that goes by kind without knowing the geometry (the BVH's and Embree's primitive lists, a hit's
// owner, `raytree cast`'s numbering, a scene's features, light names and sample counts) loops over these, so a new
// kind is a row of the table, not a case in each of them.
#pragma once

#include <glm/glm.hpp>

#include "kernels/types.h"

namespace raytree {

// One row of RT_PRIM_KINDS.
struct PrimKind {
  uint kind;         // PRIM_*: its number, the index of its row
  const char* name;  // "triangle", ...
  uint feature;      // the FEATURE_* bit of scenes that have one
  bool bounded;      // in the BVH (false: tested beside it, as planes are)
  const char* what;  // "triangles", ...: how messages name a list of them
};

#define RT_PRIM_KIND_ROW(KIND, name, Type, field, feature, bounded, what) \
  PrimKind{PRIM_##KIND, #name, feature, (bounded) != 0, what},
constexpr PrimKind kPrimKinds[] = {RT_PRIM_KINDS(RT_PRIM_KIND_ROW)};
#undef RT_PRIM_KIND_ROW

// Calls f(kind, scene.FIELD) with each kind's row and its vector of the scene (S: Scene or const Scene), in kind order.
template <class S, class F>
void for_each_prim_kind(S& scene, F&& f) {
#define RT_VISIT_PRIM_KIND(KIND, name, Type, field, feature, bounded, what) f(kPrimKinds[PRIM_##KIND], scene.field);
  RT_PRIM_KINDS(RT_VISIT_PRIM_KIND)
#undef RT_VISIT_PRIM_KIND
}

// The axis-aligned box of one primitive (the BVH's and the Embree user geometries' bounds: one definition).
struct PrimBounds {
  glm::vec3 lo, hi;
};
inline glm::vec3 bounds_point(float4 v) { return glm::vec3(v.x, v.y, v.z); }
inline PrimBounds prim_bounds(const Triangle& t) {
  glm::vec3 a = bounds_point(t.v0), b = bounds_point(t.v1), c = bounds_point(t.v2);
  return {glm::min(a, glm::min(b, c)), glm::max(a, glm::max(b, c))};
}
inline PrimBounds prim_bounds(const Sphere& s) {
  glm::vec3 c = bounds_point(s.center_radius);
  float r = s.center_radius.w;
  return {c - glm::vec3(r), c + glm::vec3(r)};
}
inline PrimBounds prim_bounds(const Plane&) { return {glm::vec3(-INFINITY), glm::vec3(INFINITY)}; }  // unbounded
inline PrimBounds prim_bounds(const SdfObject& o) { return {bounds_point(o.lo), bounds_point(o.hi)}; }

// The bounds of the primitive a reference names, whatever its kind.
template <class S>
PrimBounds prim_bounds_of(const S& scene, uint ref) {
  PrimBounds b{glm::vec3(INFINITY), glm::vec3(-INFINITY)};
  for_each_prim_kind(scene, [&](const PrimKind& k, const auto& prims) {
    if (k.kind == prim_kind(ref)) b = prim_bounds(prims[prim_index(ref)]);
  });
  return b;
}

// One row of RT_LIGHT_KINDS.
struct LightKind {
  uint type;                 // LIGHT_*: its number, the index of its row
  const char* name;          // "point", ...
  uint sampling;             // LIGHT_SAMPLES_ONE, _GRID or _SEGMENT
  int samples;               // the shadow rays it casts unless asked for others (light_sample_count)
  const char* feature_name;  // what `raytree info` calls scenes with one
  uint feature;              // the FEATURE_* bit its shading needs, 0 for none
};

#define RT_LIGHT_KIND_ROW(KIND, name, sampling, samples, feature_name, feature) \
  LightKind{LIGHT_##KIND, #name, LIGHT_SAMPLES_##sampling, samples, feature_name, feature},
constexpr LightKind kLightKinds[] = {RT_LIGHT_KINDS(RT_LIGHT_KIND_ROW)};
#undef RT_LIGHT_KIND_ROW

// The row of light kind `type`, or nullptr for a number no kind has.
inline const LightKind* light_kind(uint type) { return type < NUM_LIGHT_KINDS ? &kLightKinds[type] : nullptr; }

// The name of each bit of RT_FEATURE_LIST, in bit order.
#define RT_FEATURE_NAME(NAME, name) name,
constexpr const char* kFeatureNames[] = {RT_FEATURE_LIST(RT_FEATURE_NAME)};
#undef RT_FEATURE_NAME

// The name of the lowest bit set in `feature` ("triangles" for FEATURE_TRIANGLES), or "" for none.
inline const char* feature_name(uint feature) {
  for (uint b = 0; b < NUM_FEATURES; ++b)
    if (feature & (1u << b)) return kFeatureNames[b];
  return "";
}

}  // namespace raytree
