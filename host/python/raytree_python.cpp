// raytree_python.cpp: the Python module `raytree` (pybind11) on the public C++ API (include/raytree/raytree.h):
// devices(), load(path), Scene(vertices=, triangles=, ...) from NumPy arrays, Scene.render -> float32 H x W x 3,
// Scene.cast -> a dict of arrays t, primitive, object, u, v, Scene.pick. Rays go from the caller's arrays to the
// library without a Python loop or a per-ray object: cast reads the (N, 3) float32 or float64 buffers in place and
// writes into arrays it allocates; a wrong shape, dtype or layout is a raytree.InputError (a ValueError) saying which.
// render and cast release the GIL. raytree.InputError subclasses ValueError, raytree.RuntimeError RuntimeError.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <string>

#include "raytree/raytree.h"

namespace py = pybind11;
namespace rt = raytree::api;

namespace {

std::string describe(const py::array& a) {
  std::string shape = "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) shape += (i ? ", " : "") + std::to_string(a.shape(i));
  shape += a.ndim() == 1 ? ",)" : ")";
  return "shape " + shape + ", dtype " + std::string(py::str(a.dtype()));
}

// An (N, 3) C-contiguous float32 or float64 array, unchanged (no copy).
void check_rays(const char* name, const py::array& a) {
  bool f32 = a.dtype().is(py::dtype::of<float>()), f64 = a.dtype().is(py::dtype::of<double>());
  if (a.ndim() != 2 || a.shape(1) != 3 || !(f32 || f64))
    throw raytree::InputError(std::string(name) + ": expected an (N, 3) float32 or float64 array, got " + describe(a));
  if (!(a.flags() & py::array::c_style))
    throw raytree::InputError(std::string(name) + ": the array is not C-contiguous (" + describe(a) +
                              "); pass numpy.ascontiguousarray(" + name + ")");
}

template <typename T>
py::array_t<T, py::array::c_style | py::array::forcecast> rows(const char* name, const py::object& o, int columns) {
  auto a = py::array_t<T, py::array::c_style | py::array::forcecast>::ensure(o);
  if (!a) throw raytree::InputError(std::string(name) + ": not an array of numbers");
  if (a.ndim() != 2 || a.shape(1) != columns)
    throw raytree::InputError(std::string(name) + ": expected an (N, " + std::to_string(columns) + ") array, got " +
                              describe(a));
  return a;
}

std::vector<uint32_t> indices(const char* name, const py::object& o, int columns) {
  auto a = rows<long long>(name, o, columns);
  std::vector<uint32_t> out(size_t(a.size()));
  const long long* p = a.data();
  for (size_t i = 0; i < out.size(); ++i) {
    if (p[i] < 0 || p[i] > 0xfffffffell)
      throw raytree::InputError(std::string(name) + ": entry " + std::to_string(i) + " is " + std::to_string(p[i]) +
                                ", not an index");
    out[i] = uint32_t(p[i]);
  }
  return out;
}

rt::Scene make_scene(const py::object& vertices, const py::object& triangles, const py::object& spheres,
                     const py::object& camera) {
  rt::SceneArrays a;
  if (!vertices.is_none()) {
    auto v = rows<double>("vertices", vertices, 3);
    a.vertices.assign(v.data(), v.data() + v.size());
  }
  if (!triangles.is_none()) a.triangles = indices("triangles", triangles, 3);
  if (!spheres.is_none()) {
    auto s = rows<double>("spheres", spheres, 4);
    a.spheres.assign(s.data(), s.data() + s.size());
  }
  if (!camera.is_none()) {
    py::dict c = camera.cast<py::dict>();
    a.has_camera = true;
    auto vec3 = [&](const char* key, double* out) {
      if (!c.contains(key)) return;
      auto v = c[key].cast<std::vector<double>>();
      if (v.size() != 3) throw raytree::InputError(std::string("camera.") + key + ": expected 3 numbers");
      for (int k = 0; k < 3; ++k) out[k] = v[size_t(k)];
    };
    vec3("position", a.camera.position);
    vec3("look_at", a.camera.look_at);
    vec3("up", a.camera.up);
    if (c.contains("fov")) a.camera.fov_deg = c["fov"].cast<float>();
    if (c.contains("width")) a.camera.width = c["width"].cast<int>();
    if (c.contains("height")) a.camera.height = c["height"].cast<int>();
  }
  return rt::Scene::from_arrays(a);
}

py::array_t<float> render(const rt::Scene& scene, int width, int height, int spp, const std::string& backend,
                          const std::string& device, const std::string& aa, const std::string& precision,
                          int max_depth) {
  rt::RenderSettings s;
  s.width = width, s.height = height, s.spp = spp, s.backend = backend, s.device = device, s.aa = aa;
  s.precision = precision, s.max_depth = max_depth;
  rt::RenderResult r;
  {
    py::gil_scoped_release unlocked;
    r = scene.render(s);
  }
  py::array_t<float> img({py::ssize_t(r.image.height), py::ssize_t(r.image.width), py::ssize_t(3)});
  std::copy(r.image.rgb.begin(), r.image.rgb.end(), img.mutable_data());
  return img;
}

py::dict cast(const rt::Scene& scene, const py::array& origins, const py::array& directions, double tmin, double tmax,
              bool any_hit, const std::string& backend, const std::string& device, const std::string& precision) {
  check_rays("origins", origins);
  check_rays("directions", directions);
  if (!origins.dtype().is(directions.dtype()) || origins.shape(0) != directions.shape(0))
    throw raytree::InputError("origins and directions: expected the same shape and dtype, got " + describe(origins) +
                              " and " + describe(directions));
  size_t n = size_t(origins.shape(0));
  const py::ssize_t count = py::ssize_t(n);
  py::array_t<float> t(count), u(count), v(count);
  py::array_t<int32_t> primitive(count), object(count);
  rt::HitArrays out{t.mutable_data(), primitive.mutable_data(), object.mutable_data(), u.mutable_data(),
                    v.mutable_data()};
  rt::CastSettings s;
  s.backend = backend, s.device = device, s.precision = precision, s.any_hit = any_hit, s.tmin = tmin, s.tmax = tmax;
  bool f32 = origins.dtype().is(py::dtype::of<float>());
  const void* o = origins.data();
  const void* d = directions.data();
  {
    py::gil_scoped_release unlocked;
    if (f32)
      scene.cast(static_cast<const float*>(o), static_cast<const float*>(d), n, out, s);
    else
      scene.cast(static_cast<const double*>(o), static_cast<const double*>(d), n, out, s);
  }
  py::dict hits;
  hits["t"] = t, hits["primitive"] = primitive, hits["object"] = object, hits["u"] = u, hits["v"] = v;
  return hits;
}

py::dict pick_dict(const rt::Pick& p) {
  py::dict d;
  d["x"] = p.x, d["y"] = p.y, d["hit"] = p.hit;
  if (p.hit) {
    d["object"] = p.object, d["object_name"] = p.object_name, d["primitive"] = p.primitive, d["kind"] = p.kind;
    d["kind_index"] = p.kind_index, d["material"] = p.material, d["material_name"] = p.material_name;
    d["point"] = py::make_tuple(p.point[0], p.point[1], p.point[2]);
    d["distance"] = p.distance;
    d["normal"] = py::make_tuple(p.normal[0], p.normal[1], p.normal[2]);
  }
  return d;
}

}  // namespace

PYBIND11_MODULE(raytree, m) {
  m.doc() = "raytree: an OpenCL data-parallel Whitted ray tracer with an Embree reference path";
  static py::exception<raytree::InputError> input_error(m, "InputError", PyExc_ValueError);
  static py::exception<raytree::RuntimeError> runtime_error(m, "RuntimeError", PyExc_RuntimeError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const raytree::InputError& e) {
      input_error(e.what());
    } catch (const raytree::RuntimeError& e) {
      runtime_error(e.what());
    }
  });
  m.def(
      "devices",
      [] {
        py::list out;
        for (const rt::Device& d : rt::devices()) {
          py::dict e;
          e["selector"] = d.selector, e["name"] = d.name, e["platform"] = d.platform, e["type"] = d.type;
          e["fp64"] = d.fp64;
          out.append(e);
        }
        return out;
      },
      "Every OpenCL device: dicts of selector ('P:D'), name, platform, type, fp64.");
  py::class_<rt::Scene>(m, "Scene")
      .def(py::init(&make_scene), py::kw_only(), py::arg("vertices") = py::none(), py::arg("triangles") = py::none(),
           py::arg("spheres") = py::none(), py::arg("camera") = py::none(),
           "A scene from arrays: vertices (N, 3), triangles (M, 3) vertex indices, spheres (K, 4) cx cy cz r; camera "
           "a dict of position, look_at, up, fov, width, height (default: one framing the geometry).")
      .def_property_readonly("triangle_count", [](const rt::Scene& s) { return s.info().triangles; })
      .def_property_readonly("sphere_count", [](const rt::Scene& s) { return s.info().spheres; })
      .def("render", &render, py::kw_only(), py::arg("width") = 0, py::arg("height") = 0, py::arg("spp") = 0,
           py::arg("backend") = "opencl", py::arg("device") = "", py::arg("aa") = "", py::arg("precision") = "float",
           py::arg("max_depth") = -1, "Renders to a float32 (height, width, 3) linear RGB array (the GIL released).")
      .def("cast", &cast, py::arg("origins"), py::arg("directions"), py::kw_only(), py::arg("tmin") = 0.0,
           py::arg("tmax") = INFINITY, py::arg("any_hit") = false, py::arg("backend") = "opencl",
           py::arg("device") = "", py::arg("precision") = "float",
           "Casts (N, 3) float32 or float64 rays: a dict of t (inf for misses), primitive and object (-1 for misses), "
           "u, v. NaN/inf rays are misses.")
      .def(
          "pick",
          [](const rt::Scene& s, long long x, long long y, const std::string& backend, const std::string& device,
             int width, int height) {
            rt::PickSettings ps;
            ps.backend = backend, ps.device = device, ps.width = width, ps.height = height;
            rt::Pick p;
            {
              py::gil_scoped_release unlocked;
              p = s.pick(x, y, ps);
            }
            return pick_dict(p);
          },
          py::arg("x"), py::arg("y"), py::kw_only(), py::arg("backend") = "opencl", py::arg("device") = "",
          py::arg("width") = 0, py::arg("height") = 0, "What the camera ray through pixel (x, y)'s centre hits.");
  m.def(
      "load", [](const std::string& path) { return rt::Scene::load(path); }, py::arg("path"),
      "Loads a scene file (.json, .nff, .gltf, .glb, .obj, .obj.gz, .ply, .ply.gz).");
  m.def(
      "load_from_memory",
      [](const py::bytes& data, const std::string& format, const std::string& name) {
        return rt::Scene::load_from_memory(std::string(data), format, name);
      },
      py::arg("data"), py::arg("format"), py::arg("name") = "<memory>");
}
