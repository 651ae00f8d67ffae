// api.cpp: the public API (host/include/raytree/raytree.h) on raytree's own parts: the loaders (scene/), the
// renderer sessions of both backends (opencl/render_opencl.h, embree/render_embree.h), the ray caster
// (opencl/ray_caster.h, embree/cast_embree.h) and picking (query/pick.h). It converts between the public value
// types and the internal ones, checks what a caller passes (InputError naming the argument), and turns every
// other failure into raytree::RuntimeError, so only the two public exception types leave the library.
#include "raytree/raytree.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <mutex>
#include <optional>

#include "embree/cast_embree.h"
#include "embree/render_embree.h"
#include "opencl/opencl.h"
#include "opencl/ray_caster.h"
#include "opencl/render_opencl.h"
#include "query/pick.h"
#include "render/gbuffer.h"
#include "render/ray_query.h"
#include "render/render.h"
#include "scene/floating_origin.h"
#include "scene/ray_file.h"
#include "scene/scene.h"
#include "util/errors.h"
#include "util/memory_files.h"
#include "util/run_limits.h"

namespace raytree::api {

// The internal scene and the device sessions kept between calls (one of each kind, rebuilt when the device or the
// precision asked for changes). The scene never changes after construction, as the sessions require.
struct Scene::Impl {
  raytree::Scene scene;
  std::mutex mutex;
  std::unique_ptr<OpenClRenderer> opencl;
  std::string opencl_device;
  std::unique_ptr<EmbreeRenderer> embree;
  std::unique_ptr<RayCaster> caster;
  std::string caster_key;
  std::unique_ptr<EmbreeCaster> embree_caster;  // the committed Embree scene of backend "embree" casts
};

namespace {

// Runs f, letting the public exceptions through and turning any other into a RuntimeError with its message.
template <typename F>
auto guarded(F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const InputError&) {
    throw;
  } catch (const RuntimeError&) {
    throw;
  } catch (const cl::Error& e) {
    throw RuntimeError(std::string("OpenCL error ") + cl_error_name(e.err()) + " in " + e.what());
  } catch (const std::exception& e) {
    throw RuntimeError(e.what());
  }
}

void check_choice(const std::string& what, const std::string& value, std::initializer_list<const char*> choices) {
  std::string list;
  for (const char* c : choices) {
    if (value == c) return;
    list += std::string(list.empty() ? "" : ", ") + (*c ? c : "\"\"");
  }
  throw InputError(what + ": '" + value + "' is not one of " + list);
}

glm::dvec3 dvec(const double* v) { return glm::dvec3(v[0], v[1], v[2]); }
float4 f4(const float* v) { return make_float4(v[0], v[1], v[2], 0.0f); }

::Material to_material(const Material& m) {
  ::Material r = default_material();
  r.color = f4(m.color);
  r.ka = m.ka, r.kd = m.kd, r.ks = m.ks, r.shininess = m.shininess;
  r.kr = f4(m.kr);
  r.kt = f4(m.kt);
  r.ior = m.ior;
  r.emission = f4(m.emission);
  return r;
}

// The scene of `a` with positions stored relative to origin (world - origin, in double, rounded once).
raytree::Scene scene_in_frame(const SceneArrays& a, const glm::dvec3& origin) {
  raytree::Scene s;
  s.path = "<arrays>";
  s.origin = origin;
  s.background = glm::vec3(a.background[0], a.background[1], a.background[2]);
  s.ambient = glm::vec3(a.ambient[0], a.ambient[1], a.ambient[2]);
  if (a.materials.empty()) {
    s.materials.push_back(default_material());
    s.material_names.push_back("default");
  }
  for (size_t i = 0; i < a.materials.size(); ++i) {
    s.materials.push_back(to_material(a.materials[i]));
    s.material_names.push_back(a.materials[i].name.empty() ? "material " + std::to_string(i) : a.materials[i].name);
  }
  auto vertex = [&](uint32_t i) { return to_float4(glm::vec3(dvec(&a.vertices[3 * size_t(i)]) - origin)); };
  size_t nt = a.triangles.size() / 3;
  if (nt) s.object_names.push_back("mesh");
  s.triangles.reserve(nt);
  for (size_t i = 0; i < nt; ++i) {
    uint material = a.triangle_materials.empty() ? 0u : a.triangle_materials[i];
    s.triangles.push_back(make_triangle(vertex(a.triangles[3 * i]), vertex(a.triangles[3 * i + 1]),
                                        vertex(a.triangles[3 * i + 2]), material, 0));
  }
  for (size_t j = 0; j < a.spheres.size() / 4; ++j) {
    Sphere sp{};
    sp.center_radius = to_float4(glm::vec3(dvec(&a.spheres[4 * j]) - origin), float(a.spheres[4 * j + 3]));
    sp.material = a.sphere_materials.empty() ? 0u : a.sphere_materials[j];
    sp.object = uint(s.object_names.size());
    s.object_names.push_back("sphere " + std::to_string(j));
    s.spheres.push_back(sp);
  }
  for (const Light& l : a.lights) {
    ::Light r{};
    r.type = l.type == "directional" ? LIGHT_DIRECTIONAL : LIGHT_POINT;
    r.position = to_float4(glm::vec3(dvec(l.position) - origin));
    glm::dvec3 d = dvec(l.direction);
    r.direction = to_float4(glm::vec3(glm::length(d) > 0.0 ? glm::normalize(d) : glm::dvec3(0, 0, -1)));
    r.intensity = f4(l.intensity);
    r.kc = 1.0f;
    r.samples = 1;
    s.lights.push_back(r);
  }
  if (a.has_camera) {
    s.camera.position = glm::vec3(dvec(a.camera.position) - origin);
    s.camera.look_at = glm::vec3(dvec(a.camera.look_at) - origin);
    s.camera.up = glm::vec3(dvec(a.camera.up));
    s.camera.fov_deg = a.camera.fov_deg;
    s.camera.width = a.camera.width;
    s.camera.height = a.camera.height;
    if (s.lights.empty()) add_headlight(s);
  } else {
    glm::vec3 ambient = s.ambient;
    add_default_camera(s);
    if (s.lights.empty()) add_headlight(s);
    s.ambient = ambient;
  }
  return s;
}

void check_arrays(const SceneArrays& a) {
  auto whole = [](const char* name, size_t n, size_t k, const char* what) {
    if (n % k != 0)
      throw InputError(std::string(name) + ": " + std::to_string(n) + " numbers is not a whole number of " + what);
  };
  whole("vertices", a.vertices.size(), 3, "x y z triples");
  whole("triangles", a.triangles.size(), 3, "vertex index triples");
  whole("spheres", a.spheres.size(), 4, "cx cy cz r rows");
  size_t nv = a.vertices.size() / 3, nt = a.triangles.size() / 3, ns = a.spheres.size() / 4;
  size_t nm = std::max<size_t>(1, a.materials.size());
  if (nt == 0 && ns == 0) throw InputError("scene arrays: no triangles and no spheres: nothing to render");
  for (double v : a.vertices)
    if (!std::isfinite(v)) throw InputError("vertices: a coordinate is not finite");
  for (size_t i = 0; i < a.triangles.size(); ++i)
    if (a.triangles[i] >= nv)
      throw InputError("triangles: triangle " + std::to_string(i / 3) + " refers to vertex " +
                       std::to_string(a.triangles[i]) + ", but there are " + std::to_string(nv) + " vertices");
  auto materials = [&](const char* name, const std::vector<uint32_t>& m, size_t n) {
    if (!m.empty() && m.size() != n)
      throw InputError(std::string(name) + ": " + std::to_string(m.size()) + " entries for " + std::to_string(n) +
                       " primitives");
    for (size_t i = 0; i < m.size(); ++i)
      if (m[i] >= nm)
        throw InputError(std::string(name) + ": entry " + std::to_string(i) + " is material " + std::to_string(m[i]) +
                         ", but there are " + std::to_string(nm));
  };
  materials("triangle_materials", a.triangle_materials, nt);
  materials("sphere_materials", a.sphere_materials, ns);
  for (const Light& l : a.lights) check_choice("light type", l.type, {"point", "directional"});
  if (a.has_camera && (a.camera.width < 1 || a.camera.height < 1))
    throw InputError("camera: width and height must be at least 1");
}

RenderOptions render_options(const RenderSettings& s) {
  check_choice("backend", s.backend, {"opencl", "embree"});
  check_choice("precision", s.precision, {"float", "double"});
  check_choice("aa", s.aa, {"", "regular", "jittered", "adaptive"});
  check_choice("filter", s.filter, {"", "box", "tent", "gaussian"});
  if (s.width < 0 || s.height < 0 || s.width > 65536 || s.height > 65536)
    throw InputError("width and height: expected 1 to 65536 (or 0: the scene's)");
  if (s.spp != 0 && !spp_is_square(s.spp))
    throw InputError("spp: " + std::to_string(s.spp) + " is not a square from 1 to 256 (1, 4, 9, 16, ...)");
  if (s.max_depth < -1 || s.max_depth > MAX_TREE_DEPTH)
    throw InputError("max_depth: expected 0 to " + std::to_string(MAX_TREE_DEPTH) + " (or -1: the scene's)");
  RenderOptions o;
  o.width = s.width;
  o.height = s.height;
  o.max_depth = s.max_depth;
  o.min_weight = s.min_weight;
  o.device = s.device;
  o.kernel_cache = s.kernel_cache;
  o.count_rays = s.count_rays;
  o.spp = s.spp;
  if (!s.aa.empty() && s.aa != "adaptive")
    o.sampling = s.aa == "jittered" ? int(SAMPLING_JITTERED) : int(SAMPLING_REGULAR);
  if (s.aa == "adaptive") {
    o.adaptive.on = true;
    o.adaptive.threshold = s.aa_threshold;
    o.adaptive.depth = s.aa_depth;
    o.adaptive.max_samples = s.spp;
    o.spp = 0;
  }
  if (!s.filter.empty())
    o.filter = s.filter == "tent" ? int(FILTER_TENT) : s.filter == "gaussian" ? int(FILTER_GAUSSIAN) : int(FILTER_BOX);
  o.double_precision = s.precision == "double";
  o.light_samples = s.light_samples;
  return o;
}

RenderStats public_stats(const raytree::RenderStats& s) {
  RenderStats r;
  r.backend = s.backend, r.device = s.device, r.profile = s.profile;
  r.camera_rays = s.primary_rays, r.shadow_rays = s.shadow_rays, r.reflection_rays = s.reflection_rays;
  r.refraction_rays = s.refraction_rays, r.total_rays = s.total_rays();
  r.samples_per_pixel_mean = s.samples_per_pixel_mean, r.samples_per_pixel_max = s.samples_per_pixel_max;
  r.batches = s.batches;
  r.render_ms = s.render_ms, r.bvh_build_ms = s.bvh_build_ms, r.kernel_build_ms = s.kernel_build_ms;
  r.upload_ms = s.upload_ms;
  r.stage_ms = s.stage_ms;
  return r;
}

GBuffer public_gbuffer(const raytree::Scene& scene, const raytree::GBuffer& g) {
  GBuffer r;
  r.width = g.width, r.height = g.height;
  size_t n = g.samples.size();
  r.depth.resize(n), r.position.resize(3 * n), r.normal.resize(3 * n), r.albedo.resize(3 * n);
  r.object.resize(n), r.material.resize(n), r.primitive.resize(n);
  for (size_t i = 0; i < n; ++i) {
    const GBufferSample& s = g.samples[i];
    bool hit = s.prim != PRIM_NONE;
    r.depth[i] = hit ? s.position.w : INFINITY;
    glm::dvec3 p = hit ? to_world(g.origin, to_vec3(s.position)) : glm::dvec3(0.0);
    const float nn[3] = {s.normal.x, s.normal.y, s.normal.z}, al[3] = {s.albedo.x, s.albedo.y, s.albedo.z};
    for (int k = 0; k < 3; ++k) r.position[3 * i + k] = p[k], r.normal[3 * i + k] = nn[k], r.albedo[3 * i + k] = al[k];
    r.object[i] = hit ? int32_t(s.object) : -1;
    r.material[i] = hit ? int32_t(s.material) : -1;
    r.primitive[i] = hit ? int32_t(prim_id(scene, s.prim)) : -1;
  }
  return r;
}

// Rays in the scene's working frame: origins moved in double, then rounded once (as read_rays does).
template <typename T>
std::vector<Ray> frame_rays(const raytree::Scene& scene, const T* o, const T* d, size_t n, const CastSettings& cs,
                            const T* tmin, const T* tmax) {
  std::vector<Ray> rays(n);
  const glm::dvec3 origin = scene.origin;
  const bool moved = origin != glm::dvec3(0.0);
  if (!tmin) check_ray_tmin(cs.tmin, "CastSettings");
  for (size_t i = 0; i < n; ++i) {
    if (tmin) check_ray_tmin(double(tmin[i]), "tmin of ray " + std::to_string(i));
    float t0 = float(tmin ? double(tmin[i]) : cs.tmin), t1 = float(tmax ? double(tmax[i]) : cs.tmax);
    const T* p = o + 3 * i;
    glm::vec3 q = moved ? glm::vec3(glm::dvec3(double(p[0]), double(p[1]), double(p[2])) - origin)
                        : glm::vec3(float(p[0]), float(p[1]), float(p[2]));
    rays[i] =
        Ray{make_float4(q.x, q.y, q.z, t0), make_float4(float(d[3 * i]), float(d[3 * i + 1]), float(d[3 * i + 2]), t1)};
  }
  return rays;
}

}  // namespace

std::vector<Device> devices() {
  return guarded([] {
    std::vector<Device> out;
    for (const DeviceInfo& d : list_devices())
      out.push_back(Device{std::to_string(d.platform_index) + ":" + std::to_string(d.device_index), d.name,
                           d.platform_name, d.type_name(), d.fp64});
    return out;
  });
}

Limits limits() {
  const raytree::Limits& l = raytree::limits();
  return Limits{l.max_pixels, l.max_input_bytes, l.max_texture_pixels, l.max_triangles};
}

void set_limits(const Limits& l) {
  if (!l.max_pixels || !l.max_input_bytes || !l.max_texture_pixels || !l.max_triangles)
    throw InputError("limits: every limit must be at least 1");
  raytree::limits() = raytree::Limits{l.max_pixels, l.max_input_bytes, l.max_texture_pixels, l.max_triangles};
}

int exit_code(const std::exception& e) { return dynamic_cast<const InputError*>(&e) ? 2 : 1; }

Scene::Scene(std::shared_ptr<Impl> impl) : impl_(std::move(impl)) {}

Scene Scene::load(const std::string& path) {
  return guarded([&] {
    auto impl = std::make_shared<Impl>();
    impl->scene = load_scene(path);
    drop_invalid_primitives(impl->scene, std::cerr);
    return Scene(impl);
  });
}

Scene Scene::load_from_memory(const std::string& bytes, const std::string& format, const std::string& name) {
  check_choice("format", format, {"json", "nff", "gltf", "glb", "obj", "obj.gz", "ply", "ply.gz"});
  if (format != "gltf" && format != "glb")
    return guarded([&] {
      // The loaders read the bytes as a file in memory (util/memory_files.h) named `name` (with the format's
      // extension, which picks the loader, added if it lacks it).
      std::string path = name;
      std::string ext = "." + format;
      bool has_ext =
          path.size() > ext.size() && std::equal(ext.rbegin(), ext.rend(), path.rbegin(),
                                                 [](char a, char b) { return a == std::tolower((unsigned char)b); });
      if (!has_ext) path += ext;
      MemoryFiles in_memory(std::map<std::string, std::string>{{path, bytes}});
      auto impl = std::make_shared<Impl>();
      impl->scene = load_scene(path);
      impl->scene.path = name;
      drop_invalid_primitives(impl->scene, std::cerr);
      return Scene(impl);
    });
  return guarded([&] {
    // tinygltf reads its own files: glTF bytes go to a private temporary folder, and messages name `name` instead.
    namespace fs = std::filesystem;
    static std::atomic<unsigned> counter{0};
    fs::path dir =
        fs::temp_directory_path() / ("raytree-memory-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
    fs::create_directories(dir);
    struct Remove {
      fs::path p;
      ~Remove() {
        std::error_code ec;
        fs::remove_all(p, ec);
      }
    } remove{dir};
    std::string file = (dir / ("scene." + format)).string();
    {
      std::ofstream out(file, std::ios::binary);
      out.write(bytes.data(), std::streamsize(bytes.size()));
      if (!out) throw RuntimeError("cannot write the scene to " + file);
    }
    auto rename = [&](std::string msg) {
      for (size_t at; (at = msg.find(file)) != std::string::npos;) msg.replace(at, file.size(), name);
      return msg;
    };
    auto impl = std::make_shared<Impl>();
    try {
      impl->scene = load_scene(file);
    } catch (const InputError& e) {
      throw InputError(rename(e.what()));
    }
    impl->scene.path = name;
    drop_invalid_primitives(impl->scene, std::cerr);
    return Scene(impl);
  });
}

Scene Scene::from_arrays(const SceneArrays& a) {
  check_arrays(a);
  return guarded([&] {
    auto impl = std::make_shared<Impl>();
    raytree::Scene world = scene_in_frame(a, glm::dvec3(0.0));
    glm::dvec3 origin = choose_working_origin(world);
    impl->scene = origin == glm::dvec3(0.0) ? std::move(world) : scene_in_frame(a, origin);
    drop_invalid_primitives(impl->scene, std::cerr);
    return Scene(impl);
  });
}

SceneInfo Scene::info() const {
  const raytree::Scene& s = impl_->scene;
  SceneInfo i;
  i.triangles = s.triangles.size(), i.spheres = s.spheres.size(), i.planes = s.planes.size();
  i.sdf_objects = s.sdf_objects.size(), i.lights = s.lights.size(), i.materials = s.materials.size();
  i.objects = s.object_names.size();
  i.width = s.camera.width, i.height = s.camera.height;
  for (int k = 0; k < 3; ++k) i.origin[k] = s.origin[k];
  return i;
}

RenderResult Scene::render(const RenderSettings& settings) const {
  RenderOptions o = render_options(settings);
  return guarded([&] {
    Impl& m = *impl_;
    std::lock_guard<std::mutex> lock(m.mutex);
    raytree::GBuffer g;
    g.origin = m.scene.origin;
    if (settings.gbuffer) o.gbuffer = &g;
    check_gbuffer_options(o);
    raytree::RenderStats st;
    RenderResult r;
    raytree::Image img;
    if (settings.backend == "embree") {
      if (!m.embree) m.embree = std::make_unique<EmbreeRenderer>(m.scene);
      img = m.embree->render(o, &st);
    } else {
      if (!m.opencl || m.opencl_device != settings.device) {
        m.opencl.reset();
        m.opencl = std::make_unique<OpenClRenderer>(m.scene, settings.device);
        m.opencl_device = settings.device;
      }
      img = m.opencl->render(o, &st);
    }
    r.image.width = img.width, r.image.height = img.height;
    r.image.rgb = std::move(img.rgb);
    if (settings.gbuffer) r.gbuffer = public_gbuffer(m.scene, g);
    r.stats = public_stats(st);
    return r;
  });
}

namespace {

template <typename T>
void cast_impl(Scene::Impl& m, const T* o, const T* d, size_t n, const HitArrays& out, const CastSettings& s,
               const T* tmin, const T* tmax) {
  check_choice("backend", s.backend, {"opencl", "embree"});
  check_choice("precision", s.precision, {"float", "double"});
  if (n > 0 && (!o || !d)) throw InputError("cast: origins and directions must not be null");
  guarded([&] {
    std::lock_guard<std::mutex> lock(m.mutex);
    std::vector<Ray> rays = frame_rays(m.scene, o, d, n, s, tmin, tmax);
    CastOptions co;
    co.backend = s.backend;
    co.device = s.device;
    co.any_hit = s.any_hit;
    co.double_precision = s.precision == "double";
    co.kernel_cache = s.kernel_cache;
    std::vector<Hit> hits;
    CastStats st;
    if (s.backend == "embree") {
      if (!m.embree_caster) m.embree_caster = std::make_unique<EmbreeCaster>(m.scene, co.embree_watertight);
      hits = m.embree_caster->cast(rays, s.any_hit, st);
    } else {
      std::string key = s.device + "|" + s.precision + "|" + (s.kernel_cache ? "1" : "0");
      if (!m.caster || m.caster_key != key) {
        m.caster.reset();
        m.caster = std::make_unique<RayCaster>(m.scene, co);
        m.caster_key = key;
      }
      hits = m.caster->cast(rays, s.any_hit, &st);
    }
    for (size_t i = 0; i < n; ++i) {
      const Hit& h = hits[i];
      bool hit = h.prim != PRIM_NONE;
      if (out.t) out.t[i] = hit ? h.t : INFINITY;
      if (out.primitive) out.primitive[i] = hit ? int32_t(prim_id(m.scene, h.prim)) : -1;
      if (out.object) out.object[i] = hit ? int32_t(prim_owner(m.scene, h.prim).object) : -1;
      if (out.u) out.u[i] = hit ? h.u : 0.0f;
      if (out.v) out.v[i] = hit ? h.v : 0.0f;
    }
  });
}

template <typename T>
Hits cast_vectors(Scene::Impl& m, const std::vector<T>& o, const std::vector<T>& d, const CastSettings& s) {
  if (o.size() % 3 != 0 || o.size() != d.size())
    throw InputError("cast: origins and directions must both hold 3 numbers per ray (" + std::to_string(o.size()) +
                     " and " + std::to_string(d.size()) + " numbers)");
  size_t n = o.size() / 3;
  Hits h;
  h.t.resize(n), h.u.resize(n), h.v.resize(n), h.primitive.resize(n), h.object.resize(n);
  cast_impl<T>(m, o.data(), d.data(), n,
               HitArrays{h.t.data(), h.primitive.data(), h.object.data(), h.u.data(), h.v.data()}, s, nullptr, nullptr);
  return h;
}

}  // namespace

void Scene::cast(const float* o, const float* d, size_t n, const HitArrays& out, const CastSettings& s,
                 const float* tmin, const float* tmax) const {
  cast_impl<float>(*impl_, o, d, n, out, s, tmin, tmax);
}
void Scene::cast(const double* o, const double* d, size_t n, const HitArrays& out, const CastSettings& s,
                 const double* tmin, const double* tmax) const {
  cast_impl<double>(*impl_, o, d, n, out, s, tmin, tmax);
}
Hits Scene::cast(const std::vector<float>& o, const std::vector<float>& d, const CastSettings& s) const {
  return cast_vectors(*impl_, o, d, s);
}
Hits Scene::cast(const std::vector<double>& o, const std::vector<double>& d, const CastSettings& s) const {
  return cast_vectors(*impl_, o, d, s);
}

std::vector<Pick> Scene::pick(const std::vector<std::pair<long long, long long>>& pixels, const PickSettings& s) const {
  check_choice("backend", s.backend, {"opencl", "embree"});
  return guarded([&] {
    Impl& m = *impl_;
    std::lock_guard<std::mutex> lock(m.mutex);
    PickOptions po;
    po.backend = s.backend;
    po.device = s.device;
    po.width = s.width;
    po.height = s.height;
    po.kernel_cache = s.kernel_cache;
    std::vector<PixelCoord> coords;
    for (const auto& [x, y] : pixels) coords.push_back(PixelCoord{x, y});
    std::vector<Pick> out;
    for (const raytree::Pick& p : pick_pixels(m.scene, coords, po)) {
      Pick r;
      r.x = p.pixel.x, r.y = p.pixel.y;
      const GBufferSample& g = p.hit;
      r.hit = g.prim != PRIM_NONE;
      if (r.hit) {
        r.object = int32_t(g.object), r.material = int32_t(g.material);
        r.primitive = int32_t(prim_id(m.scene, g.prim));
        r.object_name = object_name(m.scene, g.object);
        r.material_name = material_name(m.scene, g.material);
        r.kind = prim_kind_name(prim_kind(g.prim));
        r.kind_index = int32_t(prim_index(g.prim));
        glm::dvec3 w = to_world(m.scene.origin, to_vec3(g.position));
        for (int k = 0; k < 3; ++k) r.point[k] = w[k];
        r.distance = g.position.w;
        r.normal[0] = g.normal.x, r.normal[1] = g.normal.y, r.normal[2] = g.normal.z;
      }
      out.push_back(r);
    }
    return out;
  });
}

Pick Scene::pick(long long x, long long y, const PickSettings& s) const { return pick({{x, y}}, s).front(); }

}  // namespace raytree::api
