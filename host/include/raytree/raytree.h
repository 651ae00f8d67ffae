// raytree/raytree.h: raytree as a library (installed as include/raytree/raytree.h; find_package(raytree) gives
// raytree::raytree, pkg-config raytree). A Scene is loaded from a file, from bytes in memory or from arrays; it renders
// to a float RGB image, casts rays (closest or any hit, float or double arrays) and picks pixels, on any OpenCL
// device (the same selectors as the CLI's --device) or on the Embree backend. Only plain value types and one handle
// (Scene, shared and copyable) cross this interface; nothing of raytree's own headers does, so the library can
// change inside without breaking programs built against it. Errors are raytree::InputError (bad input: the CLI's
// exit 2) and raytree::RuntimeError (no device, a device error: exit 1) with the messages the CLI prints.
// A Scene keeps its device sessions (context, kernels, uploaded BVH) between calls; calls on one Scene are
// serialised, calls on different Scenes may run in parallel.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "raytree/errors.h"

#if defined(_WIN32)
#define RAYTREE_API
#else
#define RAYTREE_API __attribute__((visibility("default")))
#endif

namespace raytree::api {

using raytree::InputError;
using raytree::RuntimeError;

// One OpenCL device, as `raytree devices` lists it. `selector` ("P:D") picks it as a device string does.
struct Device {
  std::string selector, name, platform, type;  // type: "GPU", "CPU", "accelerator" or "other"
  bool fp64 = false;
};
// Every OpenCL device of every platform (empty when there is none).
RAYTREE_API std::vector<Device> devices();

// A Phong/Whitted material of a scene built from arrays (README.md, "Scene format" says what each term does).
struct Material {
  std::string name;
  float color[3] = {1.0f, 1.0f, 1.0f};  // Od
  float ka = 0.1f, kd = 0.9f, ks = 0.0f, shininess = 32.0f;
  float kr[3] = {0.0f, 0.0f, 0.0f};  // mirror reflection
  float kt[3] = {0.0f, 0.0f, 0.0f};  // transmission
  float ior = 1.5f;
  float emission[3] = {0.0f, 0.0f, 0.0f};
};

// A point light (at position) or a directional one (travelling along direction).
struct Light {
  std::string type = "point";  // "point" or "directional"
  double position[3] = {0.0, 0.0, 0.0};
  double direction[3] = {0.0, 0.0, -1.0};
  float intensity[3] = {1.0f, 1.0f, 1.0f};
};

struct Camera {
  double position[3] = {0.0, 0.0, 5.0};
  double look_at[3] = {0.0, 0.0, 0.0};
  double up[3] = {0.0, 1.0, 0.0};
  float fov_deg = 45.0f;  // vertical
  int width = 640, height = 480;
};

// A scene from arrays. Triangle i has corners vertices[3 * triangles[3i + k] ...] and material
// triangle_materials[i] (all 0 when empty); sphere j is centre spheres[4j .. 4j + 2], radius spheres[4j + 3].
// Without materials, one default material; without lights, a headlight; without a camera, the default camera
// framing the geometry (README.md, "Default camera and light"). The triangles are object 0 ("mesh") and each sphere
// one object after them ("sphere J"). Positions far from the origin keep their precision (the working origin).
struct SceneArrays {
  std::vector<double> vertices;     // x y z per vertex
  std::vector<uint32_t> triangles;  // 3 vertex indices per triangle
  std::vector<uint32_t> triangle_materials;
  std::vector<double> spheres;  // cx cy cz r per sphere
  std::vector<uint32_t> sphere_materials;
  std::vector<Material> materials;
  std::vector<Light> lights;
  bool has_camera = false;
  Camera camera;
  float background[3] = {0.0f, 0.0f, 0.0f};
  float ambient[3] = {0.1f, 0.1f, 0.1f};
};

// What a scene holds once loaded.
struct SceneInfo {
  size_t triangles = 0, spheres = 0, planes = 0, sdf_objects = 0, lights = 0, materials = 0, objects = 0;
  int width = 0, height = 0;           // the camera's resolution
  double origin[3] = {0.0, 0.0, 0.0};  // the working origin (README.md, "Far from the origin")
};

// The options of `raytree render` that a program most often sets; 0 / empty / -1 mean the scene's or the CLI's
// default, as there.
struct RenderSettings {
  int width = 0, height = 0;
  int spp = 0;                     // a square 1 .. 256; with aa "adaptive", the cap on samples per pixel
  std::string aa;                  // "", "regular", "jittered" or "adaptive"
  float aa_threshold = 0.1f;       // adaptive
  int aa_depth = 2;                // adaptive
  std::string backend = "opencl";  // or "embree"
  std::string device;  // OpenCL device selector: "P:D" or a name substring; "" = $RAYTREE_DEVICE or the first GPU/CPU
  std::string precision = "float";  // or "double" (OpenCL, needs cl_khr_fp64)
  int max_depth = -1;
  float min_weight = -1.0f;
  std::string filter;  // "", "box", "tent" or "gaussian"
  int light_samples = 0;
  bool kernel_cache = true;
  bool gbuffer = false;  // also fill RenderResult::gbuffer (not with adaptive sampling)
  // Count shadow, reflection and refraction rays into RenderStats (as --stats does). On OpenCL the counting is a
  // kernel variant of its own that runs slower; without it those counts are 0 there (camera rays are always given).
  bool count_rays = false;
};

// Linear RGB, pixel (x, y) at rgb[3 * (y * width + x)], (0, 0) top-left.
struct Image {
  int width = 0, height = 0;
  std::vector<float> rgb;
};

// The primary-hit AOVs, one entry per pixel (three for vectors) in Image's order; misses: depth inf, object,
// material and primitive -1. Positions are in world coordinates (double). README.md, "AOVs".
struct GBuffer {
  int width = 0, height = 0;
  std::vector<float> depth;
  std::vector<double> position;
  std::vector<float> normal, albedo;
  std::vector<int32_t> object, material, primitive;
};

// What `raytree render --stats` prints, in part.
struct RenderStats {
  std::string backend, device, profile;
  unsigned long long camera_rays = 0, shadow_rays = 0, reflection_rays = 0, refraction_rays = 0, total_rays = 0;
  double samples_per_pixel_mean = 0.0;
  int samples_per_pixel_max = 0, batches = 0;
  double render_ms = 0.0, bvh_build_ms = 0.0, kernel_build_ms = 0.0, upload_ms = 0.0;
  std::vector<std::pair<std::string, double>> stage_ms;
};

struct RenderResult {
  Image image;
  GBuffer gbuffer;  // empty unless RenderSettings::gbuffer
  RenderStats stats;
};

// What `raytree cast` takes: every ray of a call gets [tmin, tmax] unless per-ray arrays are given.
struct CastSettings {
  std::string backend = "opencl";  // or "embree"
  std::string device;
  std::string precision = "float";  // or "double": OpenCL intersection and traversal in double
  bool any_hit = false;
  double tmin = 0.0, tmax = std::numeric_limits<double>::infinity();
  bool kernel_cache = true;
};

// Where a cast writes, n entries each (any pointer may be null). A miss: t = inf, primitive = object = -1,
// u = v = 0. primitive is the user-facing id of `raytree cast` (triangles, then spheres, planes, SDF objects, each in
// scene order); with any_hit, which of the hits within [tmin, tmax] a hit reports is unspecified. Rays with NaN or inf
// components, a zero direction or tmin > tmax are misses; a negative tmin is an InputError.
struct HitArrays {
  float* t = nullptr;
  int32_t* primitive = nullptr;
  int32_t* object = nullptr;
  float* u = nullptr;
  float* v = nullptr;
};

// The same, owning its arrays.
struct Hits {
  std::vector<float> t, u, v;
  std::vector<int32_t> primitive, object;
  size_t size() const { return t.size(); }
};

// What the camera ray through pixel (x, y)'s centre hits (`raytree pick`).
struct Pick {
  long long x = 0, y = 0;
  bool hit = false;
  int32_t object = -1, primitive = -1, material = -1;  // primitive: as Hits::primitive
  std::string object_name, material_name, kind;        // kind: "triangle", "sphere", "plane" or "sdf"
  int32_t kind_index = -1;                             // the primitive's index among those of its kind
  double point[3] = {0.0, 0.0, 0.0};                   // world coordinates
  float distance = 0.0f;
  float normal[3] = {0.0f, 0.0f, 0.0f};
};

struct PickSettings {
  std::string backend = "opencl";
  std::string device;
  int width = 0, height = 0;  // 0: the scene's camera resolution
  bool kernel_cache = true;
};

class RAYTREE_API Scene {
 public:
  // By extension: .json, .nff, .gltf, .glb, .obj, .obj.gz, .ply, .ply.gz (README.md, "Using it").
  static Scene load(const std::string& path);
  // The same from bytes: format is one of those extensions without the dot ("obj", "ply.gz", "json"...); `name` is
  // what error messages call it, and the folder relative paths inside the bytes (mesh files, MTL, textures) start from
  // is the current one.
  static Scene load_from_memory(const std::string& bytes, const std::string& format,
                                const std::string& name = "<memory>");
  static Scene from_arrays(const SceneArrays& arrays);

  SceneInfo info() const;
  RenderResult render(const RenderSettings& settings = {}) const;

  // Closest (or any) hits of n rays: origins and directions are n x 3, row-major; tmin / tmax optional per-ray
  // arrays of n (else the settings'). Double origins keep their precision into the scene's working frame.
  void cast(const float* origins, const float* directions, size_t n, const HitArrays& out,
            const CastSettings& settings = {}, const float* tmin = nullptr, const float* tmax = nullptr) const;
  void cast(const double* origins, const double* directions, size_t n, const HitArrays& out,
            const CastSettings& settings = {}, const double* tmin = nullptr, const double* tmax = nullptr) const;
  Hits cast(const std::vector<float>& origins, const std::vector<float>& directions,
            const CastSettings& settings = {}) const;
  Hits cast(const std::vector<double>& origins, const std::vector<double>& directions,
            const CastSettings& settings = {}) const;

  std::vector<Pick> pick(const std::vector<std::pair<long long, long long>>& pixels,
                         const PickSettings& settings = {}) const;
  Pick pick(long long x, long long y, const PickSettings& settings = {}) const;

  struct Impl;

 private:
  explicit Scene(std::shared_ptr<Impl> impl);
  std::shared_ptr<Impl> impl_;
};

// The process-wide caps on input (the CLI's --max-pixels, --max-input-mib, --max-texture-pixels, --max-triangles):
// past one, a load or render is an InputError naming the option that raises it. Set them before loading.
struct Limits {
  uint64_t max_pixels = 0;          // of one rendered image
  uint64_t max_input_bytes = 0;     // of one input file, and of what it gunzips to
  uint64_t max_texture_pixels = 0;  // that a glTF image may claim
  uint64_t max_triangles = 0;       // that a glTF scene may place, instances counted
};
RAYTREE_API Limits limits();
RAYTREE_API void set_limits(const Limits& limits);

// The exit code the CLI gives an exception: 2 for InputError, 1 for anything else.
RAYTREE_API int exit_code(const std::exception& e);

}  // namespace raytree::api
