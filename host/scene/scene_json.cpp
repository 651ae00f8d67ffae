// scene_json.cpp: the raytree JSON scene format, version 1 (README.md, "Scene format"). Every value is checked:
// unknown keys, wrong types, non-finite numbers, non-positive sizes and zero-length directions are errors
// that name the file and the JSON path (e.g. "whitted.json: /objects/2/radius: must be > 0"). Positions and
// transforms are read in double and moved to the working frame (floating_origin.h) before they become float; the
// checks on positions are made in double, so they do not depend on the frame.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <glm/gtc/matrix_transform.hpp>
#include <initializer_list>
#include <nlohmann/json.hpp>

#include "scene/floating_origin.h"
#include "scene/json_node.h"
#include "scene/scene_json_sdf.h"
#include "scene/scene_loaders.h"
#include "util/errors.h"
#include "util/memory_files.h"
#include "util/run_limits.h"

namespace raytree {
namespace {

using nlohmann::json;

void read_camera(const Node& n, CameraSpec& cam, const glm::dvec3& origin) {
  n.object({"position", "look_at", "up", "fov", "width", "height"});
  glm::dvec3 position = n["position"].point(), look_at = n["look_at"].point();
  cam.position = to_frame(origin, position);
  cam.look_at = to_frame(origin, look_at);
  if (n.has("up")) cam.up = n["up"].direction();
  if (n.has("fov")) {
    cam.fov_deg = n["fov"].number();
    if (!(cam.fov_deg > 0.0f && cam.fov_deg < 180.0f)) n["fov"].fail("must be between 0 and 180 degrees");
  }
  if (n.has("width")) cam.width = n["width"].positive_int();
  if (n.has("height")) cam.height = n["height"].positive_int();
  glm::dvec3 w = look_at - position;
  if (!(glm::length(w) > 0.0)) n["look_at"].fail("must differ from position");
  if (!(glm::length(glm::cross(glm::normalize(w), glm::dvec3(cam.up))) > 1e-6))
    n["up"].fail("must not be parallel to the view direction");
}

// An integer key from lo to hi.
int int_in(const Node& n, long long lo, long long hi) {
  if (!n.raw().is_number_integer() || n.raw().get<long long>() < lo || n.raw().get<long long>() > hi)
    n.fail("must be an integer from " + std::to_string(lo) + " to " + std::to_string(hi));
  return int(n.raw().get<long long>());
}

// A number from 0 to 1 (malformed values are rejected with their JSON path, never clamped: README.md, "Scene format").
float unit_number(const Node& n) {
  float v = n.number();
  if (!(v >= 0.0f && v <= 1.0f)) n.fail("must be from 0 to 1");
  return v;
}

// The keys both models read, the keys only one of them has.
void read_common_material(const Node& n, Material& m) {
  if (n.has("color")) m.color = to_float4(n["color"].colour());
  if (n.has("ka")) m.ka = n["ka"].non_negative();
  if (n.has("emission")) m.emission = to_float4(n["emission"].colour());
  if (n.has("absorption")) m.absorption = to_float4(n["absorption"].colour());
  if (n.has("ior")) {
    m.ior = n["ior"].number();
    if (!(m.ior >= 1.0f && m.ior <= 10.0f)) n["ior"].fail("must be between 1 and 10");
  }
  if (n.has("priority")) m.priority = uint(int_in(n["priority"], 0, 1000));
  if (n.has("checker")) {
    Node c = n["checker"];
    c.object({"color2", "size"});
    m.pattern = PATTERN_CHECKER;
    m.color2 = to_float4(c["color2"].colour());
    m.pattern_scale = c.has("size") ? c["size"].positive() : 1.0f;
  }
}

// "model": "cook-torrance" (kernels/microfacet.h): color is the base colour.
Material read_cook_torrance(const Node& n) {
  n.object({"model", "color", "ka", "emission", "absorption", "ior", "priority", "checker", "metallic", "roughness",
            "specular", "transmission", "thin", "glossy_samples"});
  Material m = default_material();
  m.model = MODEL_COOK_TORRANCE;
  m.kd = m.ks = 0.0f;
  m.roughness = 0.5f;
  read_common_material(n, m);
  if (n.has("metallic")) m.metallic = unit_number(n["metallic"]);
  if (n.has("roughness")) m.roughness = unit_number(n["roughness"]);
  if (n.has("specular")) m.specular = unit_number(n["specular"]);
  if (n.has("transmission")) m.transmission = unit_number(n["transmission"]);
  if (n.has("glossy_samples")) m.glossy_samples = uint(int_in(n["glossy_samples"], 1, kMaxGlossySamples));
  if (n.has("thin")) {
    if (!n["thin"].raw().is_boolean()) n["thin"].fail("expected true or false");
    m.thin = n["thin"].raw().get<bool>() ? 1u : 0u;
  }
  float kt = m.transmission * (1.0f - m.metallic);  // what transmissive shadows pass, and what makes it a dielectric
  if (kt > 0.0f) {
    m.kt = make_float4(kt, kt, kt, 0.0f);
    m.fresnel = FRESNEL_DIELECTRIC;
  }
  return m;
}

Material read_material(const Node& n) {
  if (n.raw().is_object() && n.has("model")) {
    std::string model = n["model"].str();
    if (model == "cook-torrance") return read_cook_torrance(n);
    if (model != "whitted") n["model"].fail("must be \"whitted\" or \"cook-torrance\", not \"" + model + "\"");
  }
  n.object({"model", "color", "ka", "kd", "ks", "shininess", "specular", "highlight", "emission", "checker", "kr", "kt",
            "ior", "absorption", "fresnel", "priority"});
  Material m = default_material();
  read_common_material(n, m);
  if (n.has("kd")) m.kd = n["kd"].non_negative();
  if (n.has("ks")) m.ks = n["ks"].non_negative();
  if (n.has("shininess")) m.shininess = n["shininess"].non_negative();
  if (n.has("specular")) {
    std::string s = n["specular"].str();
    if (s == "phong")
      m.specular_model = SPECULAR_PHONG;
    else if (s == "blinn")
      m.specular_model = SPECULAR_BLINN;
    else
      n["specular"].fail("must be \"phong\" or \"blinn\", not \"" + s + "\"");
  }
  if (n.has("highlight")) {
    std::string s = n["highlight"].str();
    if (s == "plastic")
      m.highlight = HIGHLIGHT_PLASTIC;
    else if (s == "metal")
      m.highlight = HIGHLIGHT_METAL;
    else
      n["highlight"].fail("must be \"plastic\" or \"metal\", not \"" + s + "\"");
  }
  if (n.has("kr")) m.kr = to_float4(n["kr"].colour());
  if (n.has("kt")) m.kt = to_float4(n["kt"].colour());
  bool transparent = m.kt.x > 0.0f || m.kt.y > 0.0f || m.kt.z > 0.0f;
  m.fresnel = transparent ? FRESNEL_DIELECTRIC : FRESNEL_NONE;
  if (n.has("fresnel")) {
    std::string s = n["fresnel"].str();
    if (s == "none")
      m.fresnel = FRESNEL_NONE;
    else if (s == "schlick")
      m.fresnel = FRESNEL_SCHLICK;
    else if (s == "dielectric")
      m.fresnel = FRESNEL_DIELECTRIC;
    else
      n["fresnel"].fail("must be \"none\", \"schlick\" or \"dielectric\", not \"" + s + "\"");
  }
  return m;
}

void read_attenuation(const Node& n, Light& l) {
  l.kc = 1.0f;
  if (!n.has("attenuation")) return;
  Node a = n["attenuation"];
  if (a.array_size() != 3) a.fail("expected [kc, kl, kq]");
  l.kc = a.at(0).non_negative();
  l.kl = a.at(1).non_negative();
  l.kq = a.at(2).non_negative();
  if (l.kc + l.kl + l.kq <= 0.0f) a.fail("kc, kl and kq must not all be 0");
}

Light read_light(const Node& n, const glm::dvec3& origin) {
  if (!n.raw().is_object()) n.fail("expected an object");
  std::string type = n["type"].str();
  Light l{};
  if (type == "point") {
    n.object({"type", "position", "intensity", "attenuation"});
    l.type = LIGHT_POINT;
    l.position = to_float4(to_frame(origin, n["position"].point()));
    read_attenuation(n, l);
  } else if (type == "directional") {
    n.object({"type", "direction", "intensity"});
    l.type = LIGHT_DIRECTIONAL;
    l.direction = to_float4(n["direction"].direction());
    l.kc = 1.0f;
  } else if (type == "spot") {
    n.object({"type", "position", "direction", "intensity", "attenuation", "inner_angle", "outer_angle", "falloff"});
    l.type = LIGHT_SPOT;
    l.position = to_float4(to_frame(origin, n["position"].point()));
    l.direction = to_float4(n["direction"].direction());
    read_attenuation(n, l);
    float outer = n["outer_angle"].positive();
    float inner = n.has("inner_angle") ? n["inner_angle"].non_negative() : 0.0f;
    if (outer >= 180.0f) n["outer_angle"].fail("must be < 180 degrees");
    if (inner > outer) n["inner_angle"].fail("must not exceed outer_angle");
    l.cos_inner = std::cos(glm::radians(inner) * 0.5f);
    l.cos_outer = std::cos(glm::radians(outer) * 0.5f);
    l.falloff = n.has("falloff") ? n["falloff"].non_negative() : 1.0f;
  } else if (type == "quad" || type == "triangle") {
    n.object({"type", "corner", "edge1", "edge2", "vertices", "intensity", "samples"});
    glm::dvec3 o;
    glm::vec3 e1, e2;  // edges: differences, taken in double
    if (type == "quad") {
      o = n["corner"].point();
      e1 = n["edge1"].vec3();
      e2 = n["edge2"].vec3();
    } else {
      Node v = n["vertices"];
      if (v.array_size() != 3) v.fail("expected 3 vertices");
      o = v.at(0).point();
      e1 = glm::vec3(v.at(1).point() - o);
      e2 = glm::vec3(v.at(2).point() - o);
    }
    if (!(glm::length(glm::cross(e1, e2)) > 0.0f)) n.fail("the light has no area (parallel or zero-length edges)");
    l.type = type == "quad" ? LIGHT_QUAD : LIGHT_TRIANGLE;
    l.position = to_float4(to_frame(origin, o));
    l.edge1 = to_float4(e1);
    l.edge2 = to_float4(e2);
    l.direction = to_float4(glm::normalize(glm::cross(e1, e2)));
  } else if (type == "disc") {
    n.object({"type", "center", "normal", "radius", "intensity", "samples"});
    glm::vec3 normal = n["normal"].direction();
    float radius = n["radius"].positive();
    glm::vec3 helper = std::fabs(normal.x) < 0.9f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0);
    glm::vec3 t1 = glm::normalize(glm::cross(normal, helper)), t2 = glm::cross(normal, t1);
    l.type = LIGHT_DISC;
    l.position = to_float4(to_frame(origin, n["center"].point()));
    l.direction = to_float4(normal);
    l.edge1 = to_float4(radius * t1);
    l.edge2 = to_float4(radius * t2);
  } else if (type == "line") {
    n.object({"type", "from", "to", "intensity", "attenuation", "samples"});
    glm::dvec3 a = n["from"].point(), b = n["to"].point();
    glm::vec3 edge(b - a);
    if (!(glm::length(edge) > 0.0f)) n["to"].fail("must differ from \"from\"");
    l.type = LIGHT_LINE;
    l.position = to_float4(to_frame(origin, a));
    l.edge1 = to_float4(edge);
    read_attenuation(n, l);
  } else {
    n["type"].fail("unknown light type \"" + type +
                   "\" (expected point, directional, spot, quad, triangle, disc or line)");
  }
  int requested = light_kind(l.type)->samples;
  if (n.has("samples")) requested = n["samples"].positive_int();
  if (requested > 4096) n["samples"].fail("must be at most 4096");
  l.samples = light_sample_count(l.type, requested);
  l.intensity = to_float4(n["intensity"].colour());
  return l;
}

// "filter": "box" | "tent" | "gaussian", or {"type": ..., "radius": pixels, "sigma": pixels (gaussian)}.
void read_filter_type(const Node& type, SamplingSettings& s) {
  std::string t = type.str();
  if (t == "box")
    s.filter = FILTER_BOX;
  else if (t == "tent")
    s.filter = FILTER_TENT;
  else if (t == "gaussian")
    s.filter = FILTER_GAUSSIAN;
  else
    type.fail("must be \"box\", \"tent\" or \"gaussian\", not \"" + t + "\"");
}

void read_filter(const Node& n, SamplingSettings& s) {
  if (!n.raw().is_object()) return read_filter_type(n, s);
  n.object({"type", "radius", "sigma"});
  read_filter_type(n["type"], s);
  if (n.has("radius")) {
    s.filter_radius = n["radius"].positive();
    if (s.filter_radius < 0.5f || s.filter_radius > 8.0f) n["radius"].fail("must be from 0.5 to 8 (pixels)");
  }
  if (n.has("sigma")) s.filter_sigma = n["sigma"].positive();
}

void read_sampling(const Node& n, SamplingSettings& s) {
  n.object({"spp", "aa", "filter"});
  if (n.has("filter")) read_filter(n["filter"], s);
  if (n.has("spp")) {
    int spp = n["spp"].positive_int();
    if (!spp_is_square(spp)) n["spp"].fail("must be a square from 1 to 256 (1, 4, 9, 16, ...)");
    s.spp = spp;
  }
  if (n.has("aa")) {
    std::string a = n["aa"].str();
    if (a == "regular")
      s.mode = SAMPLING_REGULAR;
    else if (a == "jittered")
      s.mode = SAMPLING_JITTERED;
    else
      n["aa"].fail("must be \"regular\" or \"jittered\", not \"" + a + "\"");
  }
}

void read_ray_tree(const Node& n, RayTreeSettings& rt) {
  n.object({"max_depth", "min_weight", "shadows", "glossy_samples"});
  if (n.has("max_depth")) rt.max_depth = int_in(n["max_depth"], 0, 64);
  if (n.has("glossy_samples")) rt.glossy_samples = int_in(n["glossy_samples"], 1, kMaxGlossySamples);
  if (n.has("min_weight")) rt.min_weight = n["min_weight"].non_negative();
  if (n.has("shadows")) {
    std::string s = n["shadows"].str();
    if (s == "opaque")
      rt.transmissive_shadows = false;
    else if (s == "transmissive")
      rt.transmissive_shadows = true;
    else
      n["shadows"].fail("must be \"opaque\" or \"transmissive\", not \"" + s + "\"");
  }
}

class JsonSceneReader {
 public:
  JsonSceneReader(Scene& scene, const std::string& file) : scene_(scene), file_(file) {}

  void read(const json& doc) {
    Node root(doc, "", file_);
    root.object({"format", "version", "camera", "background", "ambient", "ray_tree", "sampling", "materials", "lights",
                 "objects"});
    if (root.has("format") && root["format"].str() != "raytree-scene") root["format"].fail("must be \"raytree-scene\"");
    Node version = root["version"];
    if (!version.raw().is_number_integer() || version.raw().get<long long>() != 1)
      version.fail("unsupported scene version (this raytree reads version 1)");
    read_camera(root["camera"], scene_.camera, scene_.origin);
    if (root.has("background")) scene_.background = root["background"].colour();
    if (root.has("ambient")) scene_.ambient = root["ambient"].colour();
    if (root.has("ray_tree")) read_ray_tree(root["ray_tree"], scene_.ray_tree);
    if (root.has("sampling")) read_sampling(root["sampling"], scene_.sampling);
    if (root.has("materials")) read_materials(root["materials"]);
    if (root.has("lights")) {
      Node lights = root["lights"];
      for (size_t i = 0; i < lights.array_size(); ++i) scene_.lights.push_back(read_light(lights.at(i), scene_.origin));
    }
    Node objects = root["objects"];
    for (size_t i = 0; i < objects.array_size(); ++i) read_object(objects.at(i));
  }

 private:
  void read_materials(const Node& n) {
    if (!n.raw().is_object()) n.fail("expected an object of named materials");
    for (auto it = n.raw().begin(); it != n.raw().end(); ++it) {
      scene_.materials.push_back(read_material(Node(it.value(), n.path() + "/" + it.key(), file_)));
      scene_.material_names.push_back(it.key());
    }
  }

  uint material(const Node& n) {
    std::string name = n.str();
    for (size_t i = 0; i < scene_.material_names.size(); ++i)
      if (scene_.material_names[i] == name) return uint(i);
    n.fail("no material named \"" + name + "\"");
  }

  uint object_material(const Node& n) {
    return n.has("material") ? material(n["material"]) : default_material_index(scene_);
  }

  uint new_object(const Node& n, const std::string& fallback) {
    scene_.object_names.push_back(n.has("name") ? n["name"].str() : fallback);
    return uint(scene_.object_names.size() - 1);
  }

  void read_object(const Node& n) {
    if (!n.raw().is_object()) n.fail("expected an object");
    std::string type = n["type"].str();
    if (type == "sphere") {
      n.object({"type", "name", "center", "radius", "material"});
      Sphere s{};
      s.center_radius = to_float4(to_frame(scene_.origin, n["center"].point()), n["radius"].positive());
      s.material = object_material(n);
      s.object = new_object(n, n.path());
      scene_.spheres.push_back(s);
    } else if (type == "plane") {
      n.object({"type", "name", "point", "normal", "material"});
      glm::vec3 normal = n["normal"].direction();
      Plane p{};
      p.normal_d = to_float4(normal, float(glm::dot(glm::dvec3(normal), n["point"].point() - scene_.origin)));
      p.material = object_material(n);
      p.object = new_object(n, n.path());
      scene_.planes.push_back(p);
    } else if (type == "mesh") {
      read_mesh(n);
    } else if (type == "sdf") {
      read_sdf_object(n, scene_, object_material(n), new_object(n, n.path()));
    } else {
      n["type"].fail("unknown object type \"" + type + "\" (expected sphere, plane, mesh or sdf)");
    }
  }

  void read_mesh(const Node& n) {
    n.object({"type", "name", "file", "material", "materials", "transform", "shading", "crease_angle"});
    MeshMaterials mm;
    if (n.has("material")) mm.override_material = int(material(n["material"]));
    if (n.has("materials")) {
      Node map = n["materials"];
      if (!map.raw().is_object()) map.fail("expected an object mapping MTL material names to scene materials");
      for (auto it = map.raw().begin(); it != map.raw().end(); ++it)
        mm.by_mtl_name[it.key()] = int(material(Node(it.value(), map.path() + "/" + it.key(), file_)));
    }
    glm::dmat4 xf =
        world_to_frame(scene_.origin) * (n.has("transform") ? read_transform(n["transform"]) : glm::dmat4(1.0));
    MeshShading shading;
    if (n.has("shading")) {
      std::string s = n["shading"].str();
      if (s == "flat")
        shading.mode = SHADING_FLAT;
      else if (s == "gouraud")
        shading.mode = SHADING_GOURAUD;
      else if (s == "phong")
        shading.mode = SHADING_PHONG;
      else
        n["shading"].fail("must be \"flat\", \"gouraud\" or \"phong\", not \"" + s + "\"");
    }
    if (n.has("crease_angle")) {
      shading.crease_angle_deg = n["crease_angle"].non_negative();
      if (shading.crease_angle_deg > 180.0f) n["crease_angle"].fail("must be between 0 and 180 degrees");
    }
    std::string rel = n["file"].str();
    std::filesystem::path mesh = std::filesystem::path(file_).parent_path() / rel;
    uint object = 0;
    size_t first = scene_.triangles.size();
    try {
      object = append_mesh_file(scene_, mesh.string(), xf, mm);
    } catch (const InputError& e) {
      n["file"].fail(e.what());
    }
    apply_mesh_shading(scene_, first, scene_.triangles.size() - first, shading);
    if (n.has("name")) scene_.object_names[object] = n["name"].str();
  }

  Scene& scene_;
  const std::string& file_;
};

}  // namespace

glm::dmat4 read_transform(const Node& n) {
  n.object({"translate", "rotate", "scale"});
  glm::dmat4 m(1.0);
  if (n.has("translate")) m = glm::translate(m, n["translate"].point());
  if (n.has("rotate")) {
    Node r = n["rotate"];
    r.object({"axis", "degrees"});
    m = glm::rotate(m, glm::radians(r["degrees"].real()), glm::dvec3(r["axis"].direction()));
  }
  if (n.has("scale")) {
    Node s = n["scale"];
    glm::dvec3 v = s.raw().is_array() ? s.point() : glm::dvec3(s.real());
    if (!(float(v.x) != 0.0f && float(v.y) != 0.0f && float(v.z) != 0.0f)) s.fail("scale factors must be non-zero");
    m = glm::scale(m, v);
  }
  return m;
}

Scene load_json_scene(const std::string& path, const glm::dvec3& origin) {
  check_input_file(path);
  std::unique_ptr<std::istream> in = open_input_file(path);
  if (!*in) throw InputError(path + ": cannot open the scene file");
  json doc;
  try {
    doc = json::parse(*in);
  } catch (const json::exception& e) {  // syntax errors (with line and column) and number overflows
    throw InputError(path + ": not valid JSON: " + e.what());
  }
  Scene scene;
  scene.path = path;
  scene.origin = origin;
  JsonSceneReader(scene, path).read(doc);
  return scene;
}

}  // namespace raytree
