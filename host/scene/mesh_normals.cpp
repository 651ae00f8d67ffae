// mesh_normals.cpp: smooth vertex normals for meshes that come without them, and the JSON scene's per-mesh
// shading choice (README.md, "Scene format": "shading", "crease_angle").
//
// Loaders give positions per triangle, so a vertex is identified by its exact position (a hash on the bits of
// its three coordinates, with -0 folded into +0). The normal of a triangle's corner is the average of the unit
// normals of the faces around that vertex, each weighted by the face's angle at the vertex (Thuermer & Wuethrich
// 1998: independent of how the surface around the vertex is cut into triangles), taken only over the faces whose
// normal is within the crease angle of the triangle being shaded, so hard edges stay hard.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <unordered_map>

#include "scene/scene_loaders.h"

namespace raytree {
namespace {

struct PositionKey {
  uint32_t bits[3];
  bool operator==(const PositionKey& o) const { return std::memcmp(bits, o.bits, sizeof bits) == 0; }
};

struct PositionHash {
  size_t operator()(const PositionKey& k) const {
    uint64_t h = 1469598103934665603ull;  // FNV-1a over the three words
    for (uint32_t b : k.bits) h = (h ^ b) * 1099511628211ull;
    return size_t(h ^ (h >> 29));
  }
};

PositionKey key_of(float4 p) {
  PositionKey k;
  float c[3] = {p.x + 0.0f, p.y + 0.0f, p.z + 0.0f};  // -0 + 0 is +0
  std::memcpy(k.bits, c, sizeof k.bits);
  return k;
}

// A triangle without vertex normals: the ones compute_vertex_normals fills in.
bool lacks_normals(const Triangle& t) { return t.attributes == NO_INDEX || t.shading == SHADING_FLAT; }

// The angle of triangle (a, b, c) at a.
float corner_angle(glm::vec3 a, glm::vec3 b, glm::vec3 c) {
  glm::vec3 e1 = b - a, e2 = c - a;
  return std::atan2(glm::length(glm::cross(e1, e2)), glm::dot(e1, e2));
}

// One face around a vertex: the face (an index into the working set) and its angle there.
struct Incidence {
  uint32_t face;
  float angle;
};

// The working set: the triangles to shade, their unit face normals, each corner's vertex id and, per vertex, the
// faces around it (compressed rows: faces of vertex v at incidence[first[v] .. first[v + 1])).
struct VertexFaces {
  std::vector<size_t> triangles;
  std::vector<glm::vec3> normals;
  std::vector<uint32_t> corner_vertex;  // 3 per triangle
  std::vector<uint32_t> first;
  std::vector<Incidence> incidence;
};

VertexFaces gather(const Scene& scene, size_t first_triangle, size_t count) {
  VertexFaces vf;
  std::unordered_map<PositionKey, uint32_t, PositionHash> ids;
  std::vector<uint32_t> valence;
  for (size_t i = first_triangle; i < first_triangle + count; ++i) {
    const Triangle& t = scene.triangles[i];
    if (!lacks_normals(t)) continue;
    glm::vec3 n = glm::cross(to_vec3(t.v1) - to_vec3(t.v0), to_vec3(t.v2) - to_vec3(t.v0));
    float len = glm::length(n);
    if (!(len > 0.0f) || !std::isfinite(len)) continue;  // degenerate: left flat (dropped before the BVH build)
    vf.triangles.push_back(i);
    vf.normals.push_back(n / len);
    for (float4 p : {t.v0, t.v1, t.v2}) {
      auto [it, added] = ids.emplace(key_of(p), uint32_t(valence.size()));
      if (added) valence.push_back(0);
      ++valence[it->second];
      vf.corner_vertex.push_back(it->second);
    }
  }
  vf.first.assign(valence.size() + 1, 0);
  for (size_t v = 0; v < valence.size(); ++v) vf.first[v + 1] = vf.first[v] + valence[v];
  vf.incidence.resize(vf.corner_vertex.size());
  std::vector<uint32_t> fill(vf.first.begin(), vf.first.end() - 1);
  for (size_t f = 0; f < vf.triangles.size(); ++f) {
    const Triangle& t = scene.triangles[vf.triangles[f]];
    glm::vec3 p[3] = {to_vec3(t.v0), to_vec3(t.v1), to_vec3(t.v2)};
    for (int c = 0; c < 3; ++c) {
      float angle = corner_angle(p[c], p[(c + 1) % 3], p[(c + 2) % 3]);
      vf.incidence[fill[vf.corner_vertex[3 * f + c]]++] = Incidence{uint32_t(f), angle};
    }
  }
  return vf;
}

// The normal of face f's corner at vertex v: the angle-weighted mean over the faces within the crease angle.
glm::vec3 corner_normal(const VertexFaces& vf, size_t f, uint32_t v, float cos_crease) {
  glm::vec3 sum(0.0f);
  for (uint32_t k = vf.first[v]; k < vf.first[v + 1]; ++k) {
    const Incidence& in = vf.incidence[k];
    if (in.face == f || glm::dot(vf.normals[in.face], vf.normals[f]) >= cos_crease)
      sum += in.angle * vf.normals[in.face];
  }
  float len = glm::length(sum);
  return len > 0.0f && std::isfinite(len) ? sum / len : vf.normals[f];
}

}  // namespace

void compute_vertex_normals(Scene& scene, size_t first_triangle, size_t count, float crease_angle_deg) {
  VertexFaces vf = gather(scene, first_triangle, count);
  float cos_crease = std::cos(glm::radians(glm::clamp(crease_angle_deg, 0.0f, 180.0f)));
  for (size_t f = 0; f < vf.triangles.size(); ++f) {
    Triangle& t = scene.triangles[vf.triangles[f]];
    TriangleAttributes a{};
    if (t.attributes != NO_INDEX) a = scene.triangle_attributes[t.attributes];  // keeps its texture coordinates
    a.n0 = to_float4(corner_normal(vf, f, vf.corner_vertex[3 * f + 0], cos_crease));
    a.n1 = to_float4(corner_normal(vf, f, vf.corner_vertex[3 * f + 1], cos_crease));
    a.n2 = to_float4(corner_normal(vf, f, vf.corner_vertex[3 * f + 2], cos_crease));
    if (t.attributes == NO_INDEX) {
      t.attributes = uint(scene.triangle_attributes.size());
      scene.triangle_attributes.push_back(a);
    } else {
      scene.triangle_attributes[t.attributes] = a;
    }
    t.shading = SHADING_PHONG;
  }
}

void apply_mesh_shading(Scene& scene, size_t first_triangle, size_t count, const MeshShading& shading) {
  if (shading.mode != SHADING_FLAT) compute_vertex_normals(scene, first_triangle, count, shading.crease_angle_deg);
  for (size_t i = first_triangle; i < first_triangle + count; ++i) {
    Triangle& t = scene.triangles[i];
    if (shading.mode == SHADING_FLAT)
      t.shading = SHADING_FLAT;
    else if (t.attributes != NO_INDEX && t.shading != SHADING_FLAT)
      t.shading = shading.mode;
  }
}

}  // namespace raytree
