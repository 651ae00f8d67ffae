// scene.cpp: scene-wide helpers: loading by extension (one reading in a given frame; load_scene, which chooses the
// frame, is in floating_origin.cpp), the device camera, constants, and dropping invalid primitives before the BVH
// build.
#include "scene/scene.h"

#include "kernels/microfacet.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <ostream>
#include <utility>

#include "scene/floating_origin.h"
#include "scene/scene_loaders.h"
#include "util/errors.h"

namespace raytree {

// The lower-case extension that picks a loader; ".ply.gz" and ".obj.gz" are kept whole (std::filesystem's
// extension() of "x.ply.gz" is ".gz").
static std::string format_extension(const std::string& path) {
  std::string name = std::filesystem::path(path).filename().string();
  for (char& c : name) c = char(std::tolower((unsigned char)c));
  for (const std::string gz : {".ply.gz", ".obj.gz"})
    if (name.size() > gz.size() && name.compare(name.size() - gz.size(), gz.size(), gz) == 0) return gz;
  return std::filesystem::path(name).extension().string();
}

Scene load_scene_in_frame(const std::string& path, const glm::dvec3& origin) {
  std::string ext = format_extension(path);
  Scene scene;
  if (ext == ".json") {
    scene = load_json_scene(path, origin);
  } else if (ext == ".nff") {
    scene = load_nff_scene(path, origin);
  } else if (ext == ".obj" || ext == ".obj.gz" || ext == ".ply" || ext == ".ply.gz") {
    scene.path = path;
    scene.origin = origin;
    append_mesh_file(scene, path, world_to_frame(origin), MeshMaterials{});
    add_default_camera_and_light(scene);
  } else if (ext == ".gltf" || ext == ".glb") {
    scene = load_gltf_scene(path, origin);
  } else {
    throw InputError(path + ": unknown scene format '" + ext +
                     "' (expected .json, .nff, .gltf, .glb, .obj, .obj.gz, .ply or .ply.gz)");
  }
  return scene;
}

// A mesh file that yields no triangle is an error (nothing to render), whatever its format.
uint append_mesh_file(Scene& scene, const std::string& path, const glm::dmat4& xf, const MeshMaterials& mm) {
  std::string ext = format_extension(path);
  size_t before = scene.triangles.size();
  uint object = 0;
  if (ext == ".obj" || ext == ".obj.gz")
    object = append_obj_mesh(scene, path, xf, mm);
  else if (ext == ".ply" || ext == ".ply.gz")
    object = append_ply_mesh(scene, path, xf, mm);
  else if (ext == ".gltf" || ext == ".glb")
    object = append_gltf_meshes(scene, path, xf, mm);
  else
    throw InputError(path + ": unsupported mesh format '" + ext +
                     "' (expected .obj, .obj.gz, .ply, .ply.gz, .gltf or .glb)");
  if (scene.triangles.size() == before) throw InputError(path + ": the mesh has no triangles: nothing to render");
  return object;
}

static bool finite(float4 v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

size_t drop_invalid_primitives(Scene& scene, std::ostream& warn) {
  size_t before = scene.triangles.size();
  std::vector<Triangle> kept;
  kept.reserve(before);
  for (const Triangle& t : scene.triangles) {
    if (!finite(t.v0) || !finite(t.v1) || !finite(t.v2)) continue;
    float3 n = cross(to_float3(t.v1) - to_float3(t.v0), to_float3(t.v2) - to_float3(t.v0));
    if (!(dot(n, n) > 0.0f) || !std::isfinite(dot(n, n))) continue;
    kept.push_back(t);
  }
  size_t dropped_tris = before - kept.size();
  scene.triangles.swap(kept);
  size_t spheres_before = scene.spheres.size();
  std::vector<Sphere> spheres;
  for (const Sphere& s : scene.spheres)
    if (finite(s.center_radius) && std::isfinite(s.center_radius.w) && s.center_radius.w > 0.0f) spheres.push_back(s);
  size_t dropped_spheres = spheres_before - spheres.size();
  scene.spheres.swap(spheres);
  if (dropped_tris)
    warn << "warning: " << scene.path << ": dropped " << dropped_tris
         << " degenerate or non-finite triangle(s) before the BVH build\n";
  if (dropped_spheres)
    warn << "warning: " << scene.path << ": dropped " << dropped_spheres
         << " non-finite or zero-radius sphere(s) before the BVH build\n";
  return dropped_tris + dropped_spheres;
}

// The orthonormal frame of a camera: forward w, right u, up v.
struct CameraFrame {
  glm::vec3 w, u, v;
};

static CameraFrame camera_frame(const CameraSpec& spec) {
  glm::vec3 w = glm::normalize(spec.look_at - spec.position);
  glm::vec3 u = glm::normalize(glm::cross(w, spec.up));
  return {w, u, glm::cross(u, w)};
}

// How far from look_at a framing camera stands: the box's corners nearest the camera are the ones that bind; a
// corner e_w toward the camera and e_u, e_v off its axis is in view from distance d if
// d - e_w >= max(e_u / tan_h, e_v / tan_v), with tan_h, tan_v the tangents of the half fields of view.
static float framing_distance(glm::vec3 half_extent, const CameraFrame& f, float tan_h, float tan_v) {
  auto extent = [&](glm::vec3 axis) { return glm::dot(glm::abs(axis), half_extent); };
  const float margin = 1.05f;
  return extent(f.w) + margin * std::fmax(extent(f.u) / tan_h, extent(f.v) / tan_v);
}

static bool is_framing(const CameraSpec& spec) { return spec.frame_half_extent != glm::vec3(0.0f); }

Camera make_camera(const CameraSpec& spec, int width, int height) {
  CameraFrame f = camera_frame(spec);
  float h = std::tan(glm::radians(spec.fov_deg) * 0.5f);
  float a = h * float(width) / float(height);
  glm::vec3 origin = spec.position;
  if (is_framing(spec)) origin = spec.look_at - f.w * framing_distance(spec.frame_half_extent, f, a, h);
  Camera cam{};
  cam.origin = to_float4(origin);
  cam.corner = to_float4(f.w - a * f.u + h * f.v);
  cam.du = to_float4(f.u * (2.0f * a / float(width)));
  cam.dv = to_float4(-f.v * (2.0f * h / float(height)));
  cam.width = uint(width);
  cam.height = uint(height);
  return cam;
}

uint light_sample_count(uint type, int requested) {
  const LightKind* k = light_kind(type);
  uint sampling = k ? k->sampling : LIGHT_SAMPLES_ONE;
  if (sampling == LIGHT_SAMPLES_SEGMENT) return uint(std::max(1, requested));
  if (sampling != LIGHT_SAMPLES_GRID) return 1u;
  int n = std::max(1, int(std::lround(std::sqrt(double(std::max(1, requested))))));
  return uint(n * n);
}

SceneConstants scene_constants(const Scene& scene) {
  SceneConstants sc{};
  sc.background = to_float4(scene.background);
  sc.ambient = to_float4(scene.ambient);
  sc.num_lights = uint(scene.lights.size());
  for (const Light& l : scene.lights) sc.shadow_slots += std::max(1u, l.samples);
  sc.num_planes = uint(scene.planes.size());
  sc.num_triangles = uint(scene.triangles.size());
  sc.num_spheres = uint(scene.spheres.size());
  sc.max_depth = uint(scene.ray_tree.max_depth);
  sc.min_weight = scene.ray_tree.min_weight;
  sc.transmissive_shadows = scene.ray_tree.transmissive_shadows ? 1u : 0u;
  sc.glossy_samples = uint(scene.ray_tree.glossy_samples > 0 ? scene.ray_tree.glossy_samples : kDefaultGlossySamples);
  sc.child_slots = glossy_child_slots(scene, sc.glossy_samples, false);
  return sc;
}

uint glossy_child_slots(const Scene& scene, uint glossy_samples, bool override) {
  uint most = 1;
  for (const Material& m : scene.materials)
    if (m.model == MODEL_COOK_TORRANCE && m.roughness >= MICROFACET_MIRROR_ROUGHNESS)
      most = std::max(most, override || m.glossy_samples == 0 ? glossy_samples : m.glossy_samples);
  return 2 * std::min(most, uint(kMaxGlossySamples));
}

Triangle make_triangle(float4 v0, float4 v1, float4 v2, uint material, uint object) {
  Triangle t{};
  t.v0 = v0, t.v1 = v1, t.v2 = v2;
  t.material = material;
  t.object = object;
  t.shading = SHADING_FLAT;
  t.attributes = NO_INDEX;
  return t;
}

void attach_attributes(Scene& scene, Triangle& t, const TriangleAttributes& a, uint shading) {
  t.attributes = uint(scene.triangle_attributes.size());
  t.shading = shading;
  scene.triangle_attributes.push_back(a);
}

uint default_material_index(Scene& scene) {
  for (size_t i = 0; i < scene.material_names.size(); ++i)
    if (scene.material_names[i] == "default") return uint(i);
  scene.materials.push_back(default_material());
  scene.material_names.push_back("default");
  return uint(scene.materials.size() - 1);
}

// The bounding box of the triangles and spheres, as its centre and half extents; a unit box at the origin for a
// scene without bounded primitives.
static std::pair<glm::vec3, glm::vec3> bounded_box(const Scene& scene) {
  glm::vec3 lo(INFINITY), hi(-INFINITY);
  auto grow = [&](float4 p, float r) {
    lo = glm::min(lo, glm::vec3(p.x - r, p.y - r, p.z - r));
    hi = glm::max(hi, glm::vec3(p.x + r, p.y + r, p.z + r));
  };
  for (const Triangle& t : scene.triangles) {
    grow(t.v0, 0.0f);
    grow(t.v1, 0.0f);
    grow(t.v2, 0.0f);
  }
  for (const Sphere& s : scene.spheres) grow(s.center_radius, s.center_radius.w);
  if (!(lo.x <= hi.x)) return {glm::vec3(0.0f), glm::vec3(1.0f)};
  return {0.5f * (lo + hi), 0.5f * (hi - lo)};
}

void add_default_camera(Scene& scene) {
  auto [center, half] = bounded_box(scene);
  float largest = std::fmax(half.x, std::fmax(half.y, half.z));
  // A point, or a segment along the view axis, still gets a box to frame (1% of its size, or a unit one).
  half = largest > 0.0f ? glm::max(half, glm::vec3(0.01f * largest)) : glm::vec3(1.0f);
  CameraSpec& cam = scene.camera;
  cam.fov_deg = 40.0f;
  cam.look_at = center;
  cam.up = glm::vec3(0.0f, 1.0f, 0.0f);
  cam.position = center + glm::vec3(0.0f, 0.0f, 1.0f);  // the view direction, -z
  cam.frame_half_extent = half;
  cam.position = to_vec3(make_camera(cam, cam.width, cam.height).origin);  // for the scene's own image size
}

void add_headlight(Scene& scene) {
  CameraFrame f = camera_frame(scene.camera);
  Light l{};
  l.type = LIGHT_DIRECTIONAL;
  l.direction = to_float4(glm::normalize(f.w - 0.3f * f.u - 0.4f * f.v));
  l.intensity = make_float4(1.0f, 1.0f, 1.0f, 0.0f);
  l.kc = 1.0f;
  scene.lights.push_back(l);
}

void add_default_camera_and_light(Scene& scene) {
  add_default_camera(scene);
  scene.ambient = glm::vec3(0.1f);
  if (scene.lights.empty()) add_headlight(scene);
}

PrimOwner prim_owner(const Scene& scene, uint ref) {
  PrimOwner o;
  size_t index = prim_index(ref);
  if (ref == PRIM_NONE) return o;
  for_each_prim_kind(scene, [&](const PrimKind& k, const auto& prims) {
    if (k.kind == prim_kind(ref) && index < prims.size()) o = PrimOwner{prims[index].object, prims[index].material};
  });
  return o;
}

const char* prim_kind_name(uint kind) { return kind < NUM_PRIM_KINDS ? kPrimKinds[kind].name : "unknown"; }

const char* light_type_name(uint type) {
  const LightKind* k = light_kind(type);
  return k ? k->name : "unknown";
}

std::string object_name(const Scene& scene, uint index) {
  return index < scene.object_names.size() ? scene.object_names[index] : std::string();
}

std::string material_name(const Scene& scene, uint index) {
  return index < scene.material_names.size() ? scene.material_names[index] : std::string();
}

}  // namespace raytree
