// scene.h: the host scene, data-oriented in the style of Yocto/GL: plain vectors of the shared kernel types
// (kernels/types.h), referring to each other by index. Loaders fill it; the BVH builder, the renderers and
// the device upload read it. Nothing else keeps a second representation of the scene.
#pragma once

#include <glm/glm.hpp>
#include <iosfwd>
#include <string>
#include <vector>

#include "kernels/types.h"
#include "scene/kinds.h"

namespace raytree {

struct CameraSpec {
  glm::vec3 position{0.0f, 0.0f, 5.0f};
  glm::vec3 look_at{0.0f, 0.0f, 0.0f};
  glm::vec3 up{0.0f, 1.0f, 0.0f};
  float fov_deg = 45.0f;  // vertical field of view
  int width = 640, height = 480;
  // Non-zero for the default camera (add_default_camera): the half extents of the box around look_at that it
  // frames. make_camera then moves the camera along its view direction to the framing distance for the image's
  // own aspect ratio (README.md, "Default camera and light"); position gives the direction only.
  glm::vec3 frame_half_extent{0.0f};
};

// A texture image: linear RGB texels, row 0 at the top of the image. Texture coordinate v = 0 is the bottom
// row (the OBJ convention); loaders of formats with v pointing down (glTF) store 1 - v.
struct TextureImage {
  std::string path;
  int width = 0, height = 0;
  std::vector<float4> texels;  // rgb linear, w unused
};

// How the Whitted ray tree is walked (README.md, "Scene format": "ray_tree").
struct RayTreeSettings {
  int max_depth = 5;                  // the primary ray is depth 0; 0 means no secondary rays
  float min_weight = 1e-3f;           // a child ray whose largest weight component is below this is not traced
  bool transmissive_shadows = false;  // shadow rays pass transparent objects, attenuated by kt
  int glossy_samples = 0;             // glossy rays per lobe at a rough Cook-Torrance hit; 0: kDefaultGlossySamples
};

// Glossy rays per lobe (kernels/ray_tree.h) where neither the material, the scene nor --glossy-samples gives one:
// chosen from the speed-against-error curve (README.md, "Cook-Torrance materials"), and the most any may ask for.
constexpr int kDefaultGlossySamples = 16;
constexpr int kMaxGlossySamples = 256;

// Camera samples per pixel (README.md, "Scene format": "sampling"): spp = n * n on an n x n grid, regular or
// jittered, box-filtered (every sample weighs 1 / spp).
struct SamplingSettings {
  int spp = 1;
  uint mode = SAMPLING_REGULAR;  // SAMPLING_REGULAR or SAMPLING_JITTERED
  uint filter = FILTER_BOX;      // the reconstruction filter (kernels/filter.h)
  float filter_radius = 0.0f;    // pixels; 0: the filter's default (box 0.5, tent 1, Gaussian 1.5)
  float filter_sigma = 0.5f;     // Gaussian only
};

constexpr int kMaxSpp = 256;
// Whether n camera samples per pixel are an n x n grid the renderers take: a square from 1 to kMaxSpp.
inline bool spp_is_square(int n) {
  if (n < 1 || n > kMaxSpp) return false;
  int k = 1;
  while (k * k < n) ++k;
  return k * k == n;
}

// The shadow rays a light of `type` casts when `requested` are asked for: 1 for point, spot and directional lights;
// the requested number (at least 1) for line lights; the nearest square n * n (at least 1) for area lights, for a
// stratified n x n grid.
uint light_sample_count(uint type, int requested);

struct Scene {
  std::string path;  // the file it was loaded from
  // The working origin (host/scene/floating_origin.h): every position below is world - origin, rounded once to float
  // from double; 0 for a scene around the world origin.
  glm::dvec3 origin{0.0};
  CameraSpec camera;
  glm::vec3 background{0.0f};
  glm::vec3 ambient{0.0f};  // Ia
  RayTreeSettings ray_tree;
  SamplingSettings sampling;
  std::vector<Material> materials;
  std::vector<std::string> material_names;  // parallel to materials
  std::vector<Light> lights;
  // One vector per primitive kind, named by the field of its row of RT_PRIM_KINDS (kernels/types.h).
  std::vector<Triangle> triangles;
  std::vector<TriangleAttributes> triangle_attributes;  // referenced by Triangle::attributes
  std::vector<Sphere> spheres;
  std::vector<Plane> planes;
  std::vector<SdfObject> sdf_objects;     // ray-marched CSG objects (host/scene/sdf_build.h)
  std::vector<SdfNode> sdf_nodes;         // referenced by SdfObject::first, count
  std::vector<std::string> object_names;  // indexed by the primitives' object field
  std::vector<TextureImage> textures;     // referenced by Material::texture
};

// The object and material a primitive reference (Hit::prim: kind and index) belongs to, for every kind of
// RT_PRIM_KINDS (for_each_prim_kind). Objects are what the scene file lists (object_names); NO_INDEX for a reference
// to nothing.
struct PrimOwner {
  uint object = NO_INDEX, material = NO_INDEX;
};
PrimOwner prim_owner(const Scene& scene, uint prim_ref);

// "triangle", "sphere", "plane", "sdf" for PRIM_TRIANGLE, ... (RT_PRIM_KINDS); "unknown" otherwise.
const char* prim_kind_name(uint kind);

// "point", "directional", ... for LIGHT_POINT, ... (RT_LIGHT_KINDS); "unknown" otherwise.
const char* light_type_name(uint type);

// The name of object or material `index`, or "" if it has none.
std::string object_name(const Scene& scene, uint index);
std::string material_name(const Scene& scene, uint index);

// Loads a scene by file extension: .json (raytree's own format, README.md, "Scene format"), .nff (Haines' NFF),
// .gltf/.glb (glTF 2.0, README.md, "glTF 2.0"), or .obj, .obj.gz, .ply, .ply.gz (a bare mesh, which gets a default
// camera framing it and a headlight). Throws InputError naming the file and place. Positions are read in double and
// stored relative to the working origin (Scene::origin, chosen by choose_working_origin in floating_origin.h): a
// scene away from the world origin is read again in its working frame (twice in all; three times for a scene smaller
// than float's step at its position); a scene around the origin is read once.
Scene load_scene(const std::string& path);

// Drops triangles that are degenerate (zero area) or non-finite and spheres that are non-finite or have no
// radius, with one warning line per kind on warn. Returns the number dropped.
size_t drop_invalid_primitives(Scene& scene, std::ostream& warn);

// The device camera for an image of width x height pixels. A framing camera (frame_half_extent non-zero) is placed
// at its framing distance for that aspect ratio.
Camera make_camera(const CameraSpec& spec, int width, int height);

SceneConstants scene_constants(const Scene& scene);

// The child slots each ray of the tree needs (SceneConstants.child_slots): 2 (reflection, refraction), or twice the
// most glossy rays a rough Cook-Torrance material of the scene takes (each of its two lobes gets N), with N the
// material's own unless `override`, else glossy_samples.
uint glossy_child_slots(const Scene& scene, uint glossy_samples, bool override);

// A flat-shaded triangle without vertex attributes.
Triangle make_triangle(float4 v0, float4 v1, float4 v2, uint material, uint object);

// Gives t the vertex attributes a (appended to scene.triangle_attributes) and the shading mode.
void attach_attributes(Scene& scene, Triangle& t, const TriangleAttributes& a, uint shading);

// The index of the material named "default", added (as default_material()) if the scene has none.
uint default_material_index(Scene& scene);

// The default camera (README.md, "Default camera and light"): looking down -z at the centre of the bounding box of
// the triangles and spheres, fov 40 degrees, at the smallest distance that keeps every corner of the box in the
// image, with a 5% margin, whatever the image's aspect ratio and the scene's scale.
void add_default_camera(Scene& scene);

// Adds the default light, a white directional headlight for the scene's camera: it shines along the view direction,
// tilted to come from above and to the right of the camera (direction w - 0.3 u - 0.4 v, normalised, for the
// camera's forward w, right u and up v), so the faces the camera sees are lit and cast short shadows.
void add_headlight(Scene& scene);

// add_default_camera, ambient 0.1, and add_headlight if the scene has no light.
void add_default_camera_and_light(Scene& scene);

inline float4 to_float4(glm::vec3 v, float w = 0.0f) { return make_float4(v.x, v.y, v.z, w); }
inline glm::vec3 to_vec3(float4 v) { return glm::vec3(v.x, v.y, v.z); }

}  // namespace raytree
