// scene_gltf_test.cpp: the glTF 2.0 loader on the samples in scenes/gltf/ and on small files written here by
// hand (node transforms and instancing, accessor types, camera, lights, materials, textures), its errors on
// malformed files, and OpenCL-vs-Embree parity on a glTF scene.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <glm/gtc/type_ptr.hpp>
#include <nlohmann/json.hpp>
#include <sstream>

#include "embree/render_embree.h"
#include "opencl/render_opencl.h"
#include "scene/scene_loaders.h"
#include "test_util.h"
#include "util/errors.h"
#include "util/run_limits.h"

namespace raytree {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr float kPi = 3.14159265358979f;

std::string sample(const std::string& rel) { return std::string(RAYTREE_SCENES) + "/gltf/" + rel; }

glm::vec3 v3(float4 v) { return glm::vec3(v.x, v.y, v.z); }

void expect_vec3(glm::vec3 got, glm::vec3 want, const std::string& what, float tol = 1e-5f) {
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(got[k], want[k], tol) << what << " component " << k;
}

// A glTF file built by hand: the JSON by nlohmann::json, the buffer data in one .bin file beside it.
class GltfWriter {
 public:
  json doc = {{"asset", {{"version", "2.0"}}}};
  std::vector<unsigned char> bin;

  // Appends bytes (4-byte aligned) as a new buffer view; returns its index.
  int view(const void* data, size_t size) {
    while (bin.size() % 4) bin.push_back(0);
    json v = {{"buffer", 0}, {"byteOffset", bin.size()}, {"byteLength", size}};
    bin.insert(bin.end(), (const unsigned char*)data, (const unsigned char*)data + size);
    doc["bufferViews"].push_back(v);
    return int(doc["bufferViews"].size() - 1);
  }

  // An accessor over `values` (components of `type`, e.g. "VEC3"), stored with component type `ctype`.
  template <class T>
  int accessor(const std::vector<T>& values, int ctype, const std::string& type, bool normalized = false) {
    size_t comps = type == "SCALAR" ? 1 : type == "VEC2" ? 2 : 3;
    json a = {{"bufferView", view(values.data(), values.size() * sizeof(T))},
              {"componentType", ctype},
              {"count", values.size() / comps},
              {"type", type}};
    if (normalized) a["normalized"] = true;
    doc["accessors"].push_back(a);
    return int(doc["accessors"].size() - 1);
  }
  int floats(const std::vector<float>& v, const std::string& type) { return accessor(v, 5126, type); }

  // Writes NAME.gltf and NAME.bin into dir; returns the .gltf path.
  std::string write(const fs::path& dir, const std::string& name) {
    doc["buffers"] = json::array({{{"uri", name + ".bin"}, {"byteLength", bin.size()}}});
    std::ofstream(dir / (name + ".bin"), std::ios::binary).write((const char*)bin.data(), std::streamsize(bin.size()));
    std::ofstream(dir / (name + ".gltf")) << doc.dump(1);
    return (dir / (name + ".gltf")).string();
  }
};

// One triangle (0,0,0) (1,0,0) (0,1,0), with vertex normals that differ from the face normal and uvs.
void add_triangle_mesh(GltfWriter& w, int material = -1) {
  int pos = w.floats({0, 0, 0, 1, 0, 0, 0, 1, 0}, "VEC3");
  float s = std::sqrt(0.5f);
  int nrm = w.floats({0, 0, 1, s, s, 0, 0, 1, 0}, "VEC3");
  int uv = w.floats({0, 0, 1, 0, 0, 1}, "VEC2");
  json prim = {{"attributes", {{"POSITION", pos}, {"NORMAL", nrm}, {"TEXCOORD_0", uv}}}};
  if (material >= 0) prim["material"] = material;
  w.doc["meshes"].push_back({{"primitives", json::array({prim})}});
}

class SceneGltf : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("raytree-gltf-test-" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string write_text(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
    return (dir_ / name).string();
  }

  // A one-triangle file (mesh 0, accessors 0-2) with the top-level keys of the JSON text `extra` merged in.
  std::string triangle_file(const std::string& name, const std::string& extra) {
    GltfWriter w;
    add_triangle_mesh(w);
    w.doc.update(json::parse(extra));
    return w.write(dir_, name);
  }

  void expect_error(const std::string& path, const std::string& where, const std::string& what) {
    try {
      load_scene(path);
      FAIL() << "accepted " << path;
    } catch (const InputError& e) {
      std::string msg = e.what();
      EXPECT_NE(msg.find(fs::path(path).filename().string()), std::string::npos) << msg;
      EXPECT_NE(msg.find(where), std::string::npos) << msg;
      EXPECT_NE(msg.find(what), std::string::npos) << msg;
    }
  }

  fs::path dir_;
};

TEST_F(SceneGltf, ReadsTheBoxSample) {
  Scene s = load_scene(sample("Box/Box.glb"));
  ASSERT_EQ(s.triangles.size(), 12u);
  ASSERT_EQ(s.object_names.size(), 1u);
  glm::vec3 lo(1e9f), hi(-1e9f);
  for (const Triangle& t : s.triangles) {
    for (float4 v : {t.v0, t.v1, t.v2}) {
      lo = glm::min(lo, v3(v));
      hi = glm::max(hi, v3(v));
    }
    EXPECT_EQ(t.shading, SHADING_PHONG);
    ASSERT_LT(t.attributes, s.triangle_attributes.size());
    EXPECT_NEAR(glm::length(v3(s.triangle_attributes[t.attributes].n0)), 1.0f, 1e-5f);
  }
  expect_vec3(lo, glm::vec3(-0.5f), "box min");  // the unit cube, turned by the node's matrix
  expect_vec3(hi, glm::vec3(0.5f), "box max");
  EXPECT_EQ(s.material_names[s.triangles[0].material], "Box.glb:Red");
  expect_vec3(v3(s.materials[s.triangles[0].material].color), {0.8f, 0.0f, 0.0f}, "Red");
  EXPECT_EQ(s.lights.size(), 1u);  // no camera or light in the file: the defaults
  EXPECT_FLOAT_EQ(s.ambient.x, 0.1f);
  fs::copy_file(sample("Box/Box.glb"), dir_ / "box.gltf");  // binary by its magic, whatever its extension
  EXPECT_EQ(load_scene((dir_ / "box.gltf").string()).triangles.size(), 12u);
}

TEST_F(SceneGltf, ReadsSuzanneWithNormalsUvsAndItsBaseColourTexture) {
  Scene s = load_scene(sample("Suzanne/Suzanne.gltf"));
  ASSERT_EQ(s.triangles.size(), 11808u / 3);
  ASSERT_EQ(s.textures.size(), 2u);  // base colour (sRGB) and metallic-roughness (linear)
  EXPECT_EQ(s.materials[s.triangles[0].material].pbr_texture, 1u);
  EXPECT_EQ(s.textures[0].width, 1024);
  EXPECT_EQ(s.textures[0].height, 1024);
  EXPECT_EQ(s.textures[0].texels.size(), 1024u * 1024u);
  EXPECT_EQ(s.materials[s.triangles[0].material].texture, 0u);
  for (const TriangleAttributes& a : s.triangle_attributes)
    for (float uv : {a.uv01.x, a.uv01.y, a.uv01.z, a.uv01.w, a.uv2.x, a.uv2.y}) ASSERT_TRUE(uv >= 0.0f && uv <= 1.0f);
}

// Two nodes instance one mesh: one by translation, one as the rotated child of a scaled parent; a third node
// gives it a non-uniform scale by matrix, so its normals must go by the inverse transpose.
TEST_F(SceneGltf, NodeTransformsPlaceEachInstanceOfAMesh) {
  float h = std::sqrt(0.5f);
  std::string path = triangle_file("nodes", R"({
      "scene": 0,
      "scenes": [{"nodes": [0, 1, 3]}],
      "nodes": [{"mesh": 0, "translation": [10, 0, 0], "name": "moved"},
                {"children": [2], "scale": [2, 2, 2]},
                {"mesh": 0, "rotation": [0, 0, 0.70710678, 0.70710678], "translation": [0, 0, -1]},
                {"mesh": 0, "matrix": [1, 0, 0, 0, 0, 3, 0, 0, 0, 0, 1, 0, 0, 0, 5, 1]}]})");
  Scene s = load_scene(path);
  ASSERT_EQ(s.triangles.size(), 3u);  // the mesh copied for each node, in depth-first order
  ASSERT_EQ(s.object_names.size(), 3u);
  EXPECT_EQ(s.object_names[0], "nodes.gltf:moved");
  EXPECT_EQ(s.object_names[1], "nodes.gltf:nodes[2]");
  const Triangle &a = s.triangles[0], &b = s.triangles[1], &c = s.triangles[2];
  expect_vec3(v3(a.v0), {10, 0, 0}, "translated v0");
  expect_vec3(v3(a.v2), {10, 1, 0}, "translated v2");
  // scale 2 * (translate (0, 0, -1) * rotate): (1, 0, 0) -> (0, 1, 0) -> (0, 1, -1) -> (0, 2, -2).
  expect_vec3(v3(b.v0), {0, 0, -2}, "child v0");
  expect_vec3(v3(b.v1), {0, 2, -2}, "child v1");
  expect_vec3(v3(b.v2), {-2, 0, -2}, "child v2");
  expect_vec3(v3(c.v1), {1, 0, 5}, "matrix v1");
  expect_vec3(v3(c.v2), {0, 3, 5}, "matrix v2");
  EXPECT_NE(b.object, c.object);
  // Normals: rotated with the child; by the inverse transpose of diag(1, 3, 1) under the matrix.
  expect_vec3(v3(s.triangle_attributes[b.attributes].n1), {-h, h, 0}, "child n1");
  expect_vec3(v3(s.triangle_attributes[c.attributes].n1), glm::normalize(glm::vec3(1, 1.0f / 3.0f, 0)), "matrix n1");
  expect_vec3(v3(s.triangle_attributes[c.attributes].n0), {0, 0, 1}, "matrix n0");
  // Texture coordinates as (u, 1 - v).
  const TriangleAttributes& at = s.triangle_attributes[a.attributes];
  EXPECT_FLOAT_EQ(at.uv01.y, 1.0f);
  EXPECT_FLOAT_EQ(at.uv01.z, 1.0f);
  EXPECT_FLOAT_EQ(at.uv2.y, 0.0f);
}

// Indices of each component type, a non-indexed primitive, normalised byte texture coordinates, a sparse
// accessor, and a points primitive that is skipped with a warning.
TEST_F(SceneGltf, ReadsEveryIndexTypeSparseAccessorsAndSkipsNonTriangles) {
  GltfWriter w;
  int pos = w.floats({0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0}, "VEC3");
  int uv = w.accessor(std::vector<uint8_t>{0, 0, 255, 0, 0, 255, 255, 255}, 5121, "VEC2", true);
  json prims = json::array();
  auto add = [&](int indices, int mode = 4) {
    json p = {{"attributes", {{"POSITION", pos}, {"TEXCOORD_0", uv}}}, {"mode", mode}};
    if (indices >= 0) p["indices"] = indices;
    prims.push_back(p);
  };
  add(w.accessor(std::vector<uint8_t>{1, 3, 2}, 5121, "SCALAR"));
  add(w.accessor(std::vector<uint16_t>{1, 3, 2, 0, 1, 2}, 5123, "SCALAR"));
  add(w.accessor(std::vector<uint32_t>{3, 2, 1}, 5125, "SCALAR"));
  add(-1);     // vertices 0 1 2 (the fourth is left over: an error, so use three)
  add(-1, 0);  // POINTS
  // Non-indexed primitives use every vertex; give them a three-vertex POSITION with vertex 1 moved by sparse.
  int sparse_idx = w.view(std::vector<uint16_t>{1, 0}.data(), 2);
  int sparse_val = w.view(std::vector<float>{5, 0, 0}.data(), 12);
  int three = w.floats({0, 0, 0, 1, 0, 0, 0, 1, 0}, "VEC3");
  w.doc["accessors"][three]["sparse"] = {{"count", 1},
                                         {"indices", {{"bufferView", sparse_idx}, {"componentType", 5123}}},
                                         {"values", {{"bufferView", sparse_val}}}};
  prims[3]["attributes"] = {{"POSITION", three}};
  prims[4]["attributes"] = {{"POSITION", three}};
  w.doc["meshes"] = {{{"primitives", prims}}};
  w.doc["nodes"] = {{{"mesh", 0}}};
  std::string path = w.write(dir_, "types");
  testing::internal::CaptureStderr();
  Scene s = load_scene(path);
  std::string warnings = testing::internal::GetCapturedStderr();
  EXPECT_NE(warnings.find("meshes[0].primitives[4]: mode 0 is not TRIANGLES"), std::string::npos) << warnings;
  ASSERT_EQ(s.triangles.size(), 5u);
  expect_vec3(v3(s.triangles[0].v1), {1, 1, 0}, "ubyte index 3");
  expect_vec3(v3(s.triangles[3].v0), {1, 1, 0}, "uint index 3");
  expect_vec3(v3(s.triangles[4].v1), {5, 0, 0}, "sparse vertex 1");
  EXPECT_EQ(s.triangles[4].attributes, NO_INDEX);  // no normals or uvs: flat, without attributes
  const TriangleAttributes& a = s.triangle_attributes[s.triangles[0].attributes];
  EXPECT_FLOAT_EQ(a.uv01.x, 1.0f);  // vertex 1: (255, 0) normalised, v flipped
  EXPECT_FLOAT_EQ(a.uv01.y, 1.0f);
  EXPECT_EQ(s.triangles[0].shading, SHADING_FLAT);  // uvs but no normals
  expect_vec3(v3(a.n0), {0, 0, 1}, "face normal of (1,0,0) (1,1,0) (0,1,0)");
}

TEST_F(SceneGltf, ReadsTheFirstPerspectiveCameraAndThePunctualLights) {
  // Node 1: a camera turned 90 degrees about y; node 5: a spot light turned -90 degrees about x.
  std::string path = triangle_file("camlights", R"({
      "extensionsUsed": ["KHR_lights_punctual"],
      "extensions": {"KHR_lights_punctual": {"lights": [
          {"type": "point", "color": [1, 0.5, 0.25], "intensity": 10},
          {"type": "spot", "intensity": 2, "spot": {"innerConeAngle": 0.2, "outerConeAngle": 0.4}},
          {"type": "directional", "intensity": 3}]}},
      "cameras": [{"type": "orthographic", "orthographic": {"xmag": 1, "ymag": 1, "zfar": 10, "znear": 0.1}},
                  {"type": "perspective", "perspective": {"yfov": 0.5, "aspectRatio": 2.0, "znear": 0.1}},
                  {"type": "perspective", "perspective": {"yfov": 1.0, "znear": 0.1}}],
      "scenes": [{"nodes": [0, 1, 2, 3, 4, 5, 6]}],
      "nodes": [{"camera": 0},
                {"camera": 1, "translation": [1, 2, 3], "rotation": [0, 0.70710678, 0, 0.70710678]},
                {"camera": 2},
                {"mesh": 0},
                {"extensions": {"KHR_lights_punctual": {"light": 0}}, "translation": [0, 4, 0]},
                {"extensions": {"KHR_lights_punctual": {"light": 1}}, "translation": [0, 5, 0],
                 "rotation": [-0.70710678, 0, 0, 0.70710678]},
                {"extensions": {"KHR_lights_punctual": {"light": 2}}}]})");
  testing::internal::CaptureStderr();
  Scene s = load_scene(path);
  std::string warnings = testing::internal::GetCapturedStderr();
  EXPECT_NE(warnings.find("cameras[0]"), std::string::npos) << warnings;
  expect_vec3(s.camera.position, {1, 2, 3}, "camera position");
  expect_vec3(s.camera.look_at, {0, 2, 3}, "camera looks down its -z, turned to -x");
  expect_vec3(s.camera.up, {0, 1, 0}, "camera up");
  EXPECT_NEAR(s.camera.fov_deg, 0.5f * 180.0f / kPi, 1e-4f);
  EXPECT_EQ(s.camera.width, 640);
  EXPECT_EQ(s.camera.height, 320);
  ASSERT_EQ(s.lights.size(), 3u);
  const Light &p = s.lights[0], &sp = s.lights[1], &d = s.lights[2];
  EXPECT_EQ(p.type, LIGHT_POINT);
  expect_vec3(v3(p.position), {0, 4, 0}, "point position");
  expect_vec3(v3(p.intensity), glm::vec3(10, 5, 2.5) / kPi, "point intensity: candela / pi");
  EXPECT_EQ(p.kc, 0.0f);
  EXPECT_EQ(p.kl, 0.0f);
  EXPECT_EQ(p.kq, 1.0f);
  EXPECT_EQ(sp.type, LIGHT_SPOT);
  expect_vec3(v3(sp.direction), {0, -1, 0}, "spot direction");
  EXPECT_NEAR(sp.cos_inner, std::cos(0.2f), 1e-6f);  // glTF's cone angles are already half angles
  EXPECT_NEAR(sp.cos_outer, std::cos(0.4f), 1e-6f);
  EXPECT_EQ(sp.kq, 1.0f);
  EXPECT_EQ(d.type, LIGHT_DIRECTIONAL);
  expect_vec3(v3(d.direction), {0, 0, -1}, "directional direction");
  expect_vec3(v3(d.intensity), glm::vec3(3.0f / kPi), "directional intensity: lux / pi");
  EXPECT_EQ(s.ambient, glm::vec3(0.0f));  // the file has lights: no default ambient
}

TEST_F(SceneGltf, DefaultsFillOnlyWhatIsMissing) {
  Scene cam = load_scene(
      triangle_file("cam", R"({"cameras": [{"type": "perspective", "perspective": {"yfov": 0.7, "znear": 0.1}}],
      "nodes": [{"mesh": 0}, {"camera": 0, "translation": [0, 0, 7]}]})"));
  expect_vec3(cam.camera.position, {0, 0, 7}, "the file's camera is kept");
  EXPECT_EQ(cam.camera.width, 640);
  EXPECT_EQ(cam.camera.height, 480);
  EXPECT_EQ(cam.lights.size(), 1u);  // the default headlight
  Scene lit =
      load_scene(triangle_file("lit", R"({"extensions": {"KHR_lights_punctual": {"lights": [{"type": "point"}]}},
      "nodes": [{"mesh": 0}, {"extensions": {"KHR_lights_punctual": {"light": 0}}}]})"));
  ASSERT_EQ(lit.lights.size(), 1u);
  EXPECT_EQ(lit.lights[0].type, LIGHT_POINT);
  EXPECT_EQ(lit.ambient, glm::vec3(0.0f));
  EXPECT_FLOAT_EQ(lit.camera.fov_deg, 40.0f);  // the default camera framing the geometry
}

TEST_F(SceneGltf, MapsMetallicRoughnessOntoCookTorrance) {
  GltfWriter w;
  w.doc["materials"] = {
      {{"name", "plastic"},
       {"pbrMetallicRoughness",
        {{"baseColorFactor", {0.5, 0.25, 1, 1}}, {"metallicFactor", 0}, {"roughnessFactor", 0.5}}},
       {"extensions", {{"KHR_materials_specular", {{"specularFactor", 0.5}}}}}},
      {{"name", "mirror"},
       {"pbrMetallicRoughness",
        {{"baseColorFactor", {1, 0.5, 0.25, 1}}, {"metallicFactor", 1}, {"roughnessFactor", 0}}}},
      {{"name", "glass"},
       {"pbrMetallicRoughness", {{"baseColorFactor", {1, 1, 0.5, 1}}, {"metallicFactor", 0}, {"roughnessFactor", 0}}},
       {"emissiveFactor", {1, 0.5, 0}},
       {"extensions",
        {{"KHR_materials_transmission", {{"transmissionFactor", 1}}},
         {"KHR_materials_ior", {{"ior", 1.33}}},
         {"KHR_materials_emissive_strength", {{"emissiveStrength", 4}}}}}},
      {{"pbrMetallicRoughness", {{"metallicFactor", 0}}}},
      {{"name", "tinted"},
       {"pbrMetallicRoughness", {{"metallicFactor", 0}, {"roughnessFactor", 0.3}}},
       {"extensions",
        {{"KHR_materials_transmission", {{"transmissionFactor", 0.8}}},
         {"KHR_materials_volume",
          {{"thicknessFactor", 0.1}, {"attenuationDistance", 2}, {"attenuationColor", {0.5, 1, 0.25}}}}}}}};
  for (int m = -1; m < 5; ++m) add_triangle_mesh(w, m);
  for (int m = 0; m < 6; ++m) w.doc["nodes"].push_back({{"mesh", m}});
  Scene s = load_scene(w.write(dir_, "mats"));
  ASSERT_EQ(s.triangles.size(), 6u);
  auto mat = [&](int i) { return s.materials[s.triangles[size_t(i)].material]; };
  EXPECT_EQ(s.material_names[s.triangles[0].material], "default");  // a primitive without a material
  EXPECT_EQ(s.material_names[s.triangles[4].material], "mats.gltf:materials[3]");
  Material plastic = mat(1), mirror = mat(2), glass = mat(3), fallback = mat(4), tinted = mat(5);
  for (const Material& m : {plastic, mirror, glass, fallback, tinted}) EXPECT_EQ(m.model, MODEL_COOK_TORRANCE);
  expect_vec3(v3(plastic.color), {0.5, 0.25, 1}, "baseColorFactor");
  EXPECT_FLOAT_EQ(plastic.metallic, 0.0f);
  EXPECT_FLOAT_EQ(plastic.roughness, 0.5f);
  EXPECT_FLOAT_EQ(plastic.ior, 1.5f);
  EXPECT_FLOAT_EQ(plastic.specular, 0.5f);
  EXPECT_FLOAT_EQ(plastic.transmission, 0.0f);
  EXPECT_FLOAT_EQ(plastic.ka, 1.0f);
  EXPECT_EQ(plastic.pbr_texture, NO_INDEX);
  EXPECT_FLOAT_EQ(mirror.metallic, 1.0f);
  EXPECT_FLOAT_EQ(mirror.roughness, 0.0f);
  EXPECT_FLOAT_EQ(fallback.roughness, 1.0f);  // glTF's defaults
  EXPECT_FLOAT_EQ(fallback.specular, 1.0f);
  EXPECT_FLOAT_EQ(glass.transmission, 1.0f);
  expect_vec3(v3(glass.kt), glm::vec3(1.0f), "transmission (1 - metallic): a dielectric");
  EXPECT_EQ(glass.fresnel, FRESNEL_DIELECTRIC);
  EXPECT_EQ(glass.thin, 1u);  // no KHR_materials_volume: thin-walled
  EXPECT_FLOAT_EQ(glass.ior, 1.33f);
  EXPECT_FLOAT_EQ(glass.ka, 0.0f);
  expect_vec3(v3(glass.emission), {4, 2, 0}, "emissiveFactor * emissiveStrength");
  EXPECT_EQ(glass.texture, NO_INDEX);
  EXPECT_EQ(tinted.thin, 0u);  // a volume: refracting, with Beer-Lambert absorption -ln(colour) / distance
  expect_vec3(v3(tinted.absorption), {std::log(2.0f) / 2, 0, std::log(4.0f) / 2}, "attenuation", 1e-5f);
  EXPECT_FLOAT_EQ(tinted.kt.x, 0.8f);
}

// Factors outside the ranges glTF defines are rejected, naming the element, as the JSON format rejects them.
TEST_F(SceneGltf, RejectsMalformedMaterialFactors) {
  const char* cases[][2] = {
      {R"({"pbrMetallicRoughness": {"metallicFactor": 1.5}})", "materials[0].pbrMetallicRoughness.metallicFactor"},
      {R"({"pbrMetallicRoughness": {"roughnessFactor": -0.1}})", "materials[0].pbrMetallicRoughness.roughnessFactor"},
      {R"({"pbrMetallicRoughness": {"baseColorFactor": [1, 2, 1, 1]}})",
       "materials[0].pbrMetallicRoughness.baseColorFactor"},
      {R"({"extensions": {"KHR_materials_transmission": {"transmissionFactor": 3}}})", "transmissionFactor"},
      {R"({"extensions": {"KHR_materials_volume": {"thicknessFactor": 1, "attenuationDistance": 0}}})",
       "attenuationDistance"},
      {R"({"alphaMode": "CLIP"})", "materials[0].alphaMode"},
      {R"({"alphaMode": "MASK", "alphaCutoff": -1})", "materials[0].alphaCutoff"},
      {R"({"extensions": {"KHR_materials_volume": {"attenuationColor": [1, 1]}}})", "attenuationColor"}};
  int k = 0;
  for (const auto& c : cases) {
    GltfWriter w;
    add_triangle_mesh(w, 0);
    w.doc["materials"] = json::array({json::parse(c[0])});
    w.doc["nodes"] = {{{"mesh", 0}}};
    std::string path = w.write(dir_, "bad" + std::to_string(k++));
    test::expect_input_error([&] { load_scene(path); }, {c[1]}, c[0]);
  }
}

TEST_F(SceneGltf, LoadsBaseColourTexturesFromFilesAndBufferViews) {
  Image img;  // 3 x 2, row 0 at the top; written as 8-bit sRGB
  img.width = 3, img.height = 2;
  img.rgb = {1, 0, 0, 0, 1, 0, 0, 0, 1, 0.5f, 0.5f, 0.5f, 0.2f, 0.2f, 0.2f, 0, 0, 0};
  write_image((dir_ / "tex.png").string(), img);
  std::ifstream png(dir_ / "tex.png", std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(png)), std::istreambuf_iterator<char>());
  GltfWriter w;
  int embedded = w.view(bytes.data(), bytes.size());
  w.doc["images"] = {
      {{"uri", "tex.png"}}, {{"bufferView", embedded}, {"mimeType", "image/png"}}, {{"uri", "unused-missing.png"}}};
  w.doc["textures"] = {{{"source", 0}}, {{"source", 1}}, {{"source", 0}}};
  for (int t : {0, 1, 2})
    w.doc["materials"].push_back({{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", t}}}}}});
  for (int m : {0, 1, 2}) add_triangle_mesh(w, m);
  for (int m : {0, 1, 2}) w.doc["nodes"].push_back({{"mesh", m}});
  Scene s = load_scene(w.write(dir_, "textured"));
  ASSERT_EQ(s.textures.size(), 2u);  // textures 0 and 2 share image 0; image 2 is never used
  for (const TextureImage& t : s.textures) {
    EXPECT_EQ(t.width, 3);
    EXPECT_EQ(t.height, 2);
    ASSERT_EQ(t.texels.size(), 6u);
    for (size_t i = 0; i < 6; ++i)
      expect_vec3(v3(t.texels[i]), glm::make_vec3(&img.rgb[3 * i]), "texel " + std::to_string(i), 0.005f);  // linear
  }
  EXPECT_EQ(s.materials[s.triangles[0].material].texture, 0u);
  EXPECT_EQ(s.materials[s.triangles[1].material].texture, 1u);
  EXPECT_EQ(s.materials[s.triangles[2].material].texture, 0u);
}

// The metallic-roughness texture is sampled (a linear texture of the scene, kernels/surface.h material_microfacet); the
// emissive texture, which raytree does not sample, scales the emission by its mean texel.
TEST_F(SceneGltf, MetallicRoughnessTexturesAreSampledEmissiveOnesAveraged) {
  Image img;  // 0 and 1 are the same in sRGB and linear: mean G 0.5, mean B 1
  img.width = 2, img.height = 1;
  img.rgb = {0, 1, 1, 0, 0, 1};
  write_image((dir_ / "mr.png").string(), img);
  GltfWriter w;
  add_triangle_mesh(w, 0);
  w.doc["images"] = {{{"uri", "mr.png"}}};
  w.doc["textures"] = {{{"source", 0}}};
  w.doc["materials"] = json::parse(R"([{"pbrMetallicRoughness": {"metallicRoughnessTexture": {"index": 0}},
      "emissiveFactor": [1, 1, 1], "emissiveTexture": {"index": 0}}])");
  w.doc["nodes"] = {{{"mesh", 0}}};
  Scene s = load_scene(w.write(dir_, "mr"));
  const Material& m = s.materials[s.triangles[0].material];
  EXPECT_FLOAT_EQ(m.metallic, 1.0f);
  EXPECT_FLOAT_EQ(m.roughness, 1.0f);
  ASSERT_EQ(m.pbr_texture, 0u);
  ASSERT_EQ(s.textures.size(), 1u);
  expect_vec3(v3(s.textures[0].texels[0]), {0, 1, 1}, "linear, not sRGB-decoded");
  EXPECT_EQ(s.textures[0].texels[0].w, 1.0f);  // no alpha channel: opaque
  expect_vec3(v3(m.emission), {0, 0.5, 1}, "emission");
}

// alphaMode MASK with a constant coverage is exact: below alphaCutoff the primitive is left out, at or above it kept;
// what raytree does not render (a textured cut-out, BLEND, normal maps, other material extensions) is a warning that
// names it, never a silently different image. OPAQUE ignores alpha, as glTF says.
TEST_F(SceneGltf, AlphaMasksCutOutWhatTheyCanAndTheRestIsWarnedAbout) {
  // A 2 x 1 RGBA PNG: one opaque white texel, one transparent one.
  static const char kRgba[] =
      "\x89\x50\x4e\x47\x0d\x0a\x1a\x0a\x00\x00\x00\x0d\x49\x48\x44\x52\x00\x00\x00\x02\x00\x00\x00\x01\x08\x06\x00"
      "\x00\x00\xf4\x22\x7f\x8a\x00\x00\x00\x0c\x49\x44\x41\x54\x78\x9c\x63\xf8\x0f\x01\x0c\x00\x22\xe6\x06\xfa\x08"
      "\xfa\x02\x27\x00\x00\x00\x00\x49\x45\x4e\x44\xae\x42\x60\x82";
  GltfWriter w;
  int png = w.view(kRgba, sizeof kRgba - 1);
  w.doc["images"] = {{{"bufferView", png}, {"mimeType", "image/png"}}};
  w.doc["textures"] = {{{"source", 0}}};
  w.doc["materials"] = json::parse(R"([
      {"name": "cut", "alphaMode": "MASK", "pbrMetallicRoughness": {"baseColorFactor": [1, 1, 1, 0.2]}},
      {"name": "kept", "alphaMode": "MASK", "alphaCutoff": 0.6, "pbrMetallicRoughness": {"baseColorFactor": [1, 1, 1, 0.6]}},
      {"name": "textured", "alphaMode": "MASK", "pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}},
      {"name": "blend", "alphaMode": "BLEND", "pbrMetallicRoughness": {"baseColorFactor": [1, 1, 1, 0.5]}},
      {"name": "opaque", "pbrMetallicRoughness": {"baseColorFactor": [1, 1, 1, 0.1]}},
      {"name": "bumpy", "normalTexture": {"index": 0}},
      {"name": "coated", "extensions": {"KHR_materials_clearcoat": {"clearcoatFactor": 1}}}])");
  for (int m = 0; m < 7; ++m) add_triangle_mesh(w, m);
  for (int m = 0; m < 7; ++m) w.doc["nodes"].push_back({{"mesh", m}});
  std::string path = w.write(dir_, "alpha");
  testing::internal::CaptureStderr();
  Scene s = load_scene(path);
  std::string warnings = testing::internal::GetCapturedStderr();
  ASSERT_EQ(s.triangles.size(), 6u);  // "cut" is gone
  std::vector<std::string> names;
  for (const Triangle& t : s.triangles) names.push_back(s.material_names[t.material]);
  EXPECT_EQ(names, (std::vector<std::string>{"alpha.gltf:kept", "alpha.gltf:textured", "alpha.gltf:blend",
                                             "alpha.gltf:opaque", "alpha.gltf:bumpy", "alpha.gltf:coated"}));
  EXPECT_EQ(s.textures[0].texels[0].w, 1.0f);  // the texture keeps its alpha
  EXPECT_EQ(s.textures[0].texels[1].w, 0.0f);
  for (const char* expected : {"materials[2].alphaMode: MASK with a base colour texture's alpha",
                               "materials[3].alphaMode: BLEND is not rendered",
                               "materials[6].extensions.KHR_materials_clearcoat: material extension"})
    EXPECT_NE(warnings.find(expected), std::string::npos) << expected << "\n" << warnings;
  EXPECT_EQ(warnings.find("materials[0]"), std::string::npos) << warnings;  // cut exactly: nothing to warn about
  EXPECT_EQ(warnings.find("materials[1]"), std::string::npos) << warnings;
  EXPECT_EQ(warnings.find("materials[4]"), std::string::npos) << warnings;
  EXPECT_EQ(warnings.find("materials[5]"), std::string::npos) << warnings;  // normal maps are applied
  const Material& bumpy = s.materials[s.triangles[4].material];
  EXPECT_EQ(bumpy.normal_texture, 1u);  // the same image, decoded linear
  EXPECT_FLOAT_EQ(bumpy.normal_scale, 1.0f);
}

// The caps of run_limits.h: an image whose header claims a huge size fails before it is decoded; nodes that share a
// mesh count each instance toward the triangle limit; each error names the element and the option that raises it.
TEST_F(SceneGltf, ClaimedImageSizeAndInstancingAreCapped) {
  Image img;
  img.width = 3, img.height = 2;
  img.rgb.assign(18, 0.5f);
  write_image((dir_ / "small.png").string(), img);
  std::ifstream png(dir_ / "small.png", std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(png)), std::istreambuf_iterator<char>());
  ASSERT_GT(bytes.size(), 24u);
  for (int k = 0; k < 2;
       ++k) {  // IHDR width and height (big-endian, bytes 16 to 23): 16000 each, under stb_image own limit
    uint32_t v = 16000;
    for (int b = 0; b < 4; ++b) bytes[16 + 4 * size_t(k) + size_t(b)] = char((v >> (24 - 8 * b)) & 0xff);
  }
  GltfWriter w;
  int view = w.view(bytes.data(), bytes.size());
  w.doc["images"] = {{{"bufferView", view}, {"mimeType", "image/png"}}};
  w.doc["textures"] = {{{"source", 0}}};
  w.doc["materials"].push_back({{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}}});
  add_triangle_mesh(w, 0);
  w.doc["nodes"].push_back({{"mesh", 0}});
  expect_error(w.write(dir_, "huge"), "images[0]", "claims 16000x16000 pixels, past the texture limit");
  expect_error((dir_ / "huge.gltf").string(), "images[0]", "--max-texture-pixels raises it");

  struct RestoreLimits {
    Limits saved = limits();
    ~RestoreLimits() { limits() = saved; }
  } restore;
  std::string path = triangle_file("instances", R"({"nodes": [{"mesh": 0}, {"mesh": 0}, {"mesh": 0}]})");
  limits().max_triangles = 2;
  expect_error(path, "nodes[2]", "past the limit of 2 triangles (--max-triangles raises it)");
  limits().max_triangles = 3;
  EXPECT_EQ(load_scene(path).triangles.size(), 3u);
  test::CliResult r = test::run_raytree("info " + path + " --max-triangles 2");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("nodes[2]"), std::string::npos) << r.out;
}

TEST_F(SceneGltf, JsonScenesIncludeGltfMeshes) {
  std::string box = sample("Box/Box.glb");
  std::string path = write_text(
      "inc.json", R"({"version": 1,
      "camera": {"position": [0, 0, 5], "look_at": [0, 0, 0]},
      "materials": {"blue": {"color": [0, 0, 1]}, "green": {"color": [0, 1, 0]}},
      "objects": [
        {"type": "mesh", "file": ")" +
                      box + R"(", "name": "box", "materials": {"Red": "blue"}, "transform": {"translate": [3, 0, 0]}},
        {"type": "mesh", "file": ")" +
                      box + R"(", "material": "green"}]})");
  Scene s = load_scene(path);
  ASSERT_EQ(s.triangles.size(), 24u);
  EXPECT_EQ(s.object_names[s.triangles[0].object], "box");
  EXPECT_EQ(s.material_names[s.triangles[0].material], "blue");
  EXPECT_EQ(s.material_names[s.triangles[12].material], "green");
  for (size_t i = 0; i < 12; ++i) EXPECT_NEAR(s.triangles[i].v0.x, s.triangles[i + 12].v0.x + 3.0f, 1e-5f);
  EXPECT_TRUE(s.lights.empty());  // a mesh file adds no lights or camera
  for (const std::string& n : s.material_names) EXPECT_EQ(n.find("Red"), std::string::npos) << n;
}

TEST_F(SceneGltf, RejectsMalformedFilesWithFileElementAndProblem) {
  expect_error(write_text("bad.gltf", "{not json"), "bad.gltf", "cannot read the glTF file");
  expect_error((dir_ / "none.glb").string(), "none.glb", "does not exist");

  std::string nobin = triangle_file("nobin", R"({"nodes": [{"mesh": 0}]})");
  fs::remove(dir_ / "nobin.bin");
  expect_error(nobin, "buffers[0]", "cannot read the buffer: File not found : nobin.bin");

  GltfWriter w;
  add_triangle_mesh(w);
  w.doc["meshes"][0]["primitives"][0]["indices"] = w.accessor(std::vector<uint16_t>{0, 1, 7}, 5123, "SCALAR");
  w.doc["nodes"] = {{{"mesh", 0}}};
  expect_error(w.write(dir_, "index"), "meshes[0].primitives[0].indices", "index 7 (element 2) is out of range");

  GltfWriter v;
  add_triangle_mesh(v);
  v.doc["accessors"][0]["count"] = 4;  // 48 bytes from a 36-byte view
  v.doc["nodes"] = {{{"mesh", 0}}};
  expect_error(v.write(dir_, "range"), "accessors[0] (meshes[0].primitives[0].attributes.POSITION)",
               "extend past the end of bufferViews[0]");

  expect_error(
      triangle_file("accidx",
                    R"({"meshes": [{"primitives": [{"attributes": {"POSITION": 9}}]}], "nodes": [{"mesh": 0}]})"),
      "meshes[0].primitives[0].attributes.POSITION", "refers to accessors[9], but the file has 3 accessors");
  expect_error(
      triangle_file("cycle",
                    R"({"nodes": [{"children": [1]}, {"children": [0], "mesh": 0}], "scenes": [{"nodes": [0]}]})"),
      "nodes[1].children[0]", "reached twice");
  expect_error(triangle_file("node", R"({"scenes": [{"nodes": [5]}], "nodes": [{"mesh": 0}]})"), "scenes[0].nodes[0]",
               "refers to nodes[5]");
  expect_error(triangle_file("lines", R"({"meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "mode": 1}]}],
                                          "nodes": [{"mesh": 0}]})"),
               "lines.gltf", "no triangle primitives");
  expect_error(
      triangle_file("draco", R"({"extensionsRequired": ["KHR_draco_mesh_compression"], "nodes": [{"mesh": 0}]})"),
      "extensionsRequired[0]", "\"KHR_draco_mesh_compression\" is not supported");

  GltfWriter t;
  add_triangle_mesh(t, 0);
  t.doc["images"] = {{{"uri", "missing.png"}}};
  t.doc["textures"] = {{{"source", 0}}};
  t.doc["materials"] = {{{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}}}};
  t.doc["nodes"] = {{{"mesh", 0}}};
  expect_error(t.write(dir_, "noimage"), "images[0]", "cannot read the image file \"missing.png\"");
}

TEST_F(SceneGltf, IncludedFileErrorsNameTheJsonPathToo) {
  std::string path = write_text("inc.json", R"({"version": 1, "camera": {"position": [0, 0, 5], "look_at": [0, 0, 0]},
      "objects": [{"type": "mesh", "file": "missing.glb"}]})");
  expect_error(path, "/objects/0/file", "missing.glb");
}

// At most 0.1% of pixels may differ by more than 2/255, as for the scenes in scenes/ (render_test.cpp): Suzanne
// as a glTF scene (its own materials, default camera and light), and a JSON scene of glTF meshes (Suzanne in clay
// on a flattened Box, lit by a point light that casts shadows).
TEST_F(SceneGltf, OpenClMatchesEmbreeOnGltfScenes) {
  std::string composed = write_text("composed.json", R"({"version": 1,
      "camera": {"position": [0, 1, 4], "look_at": [0, -0.3, 0], "width": 96, "height": 96},
      "ambient": [0.1, 0.1, 0.1],
      "materials": {"clay": {"color": [0.8, 0.7, 0.6], "ks": 0.3, "shininess": 40}},
      "lights": [{"type": "point", "position": [2, 4, 3], "intensity": [25, 25, 25], "attenuation": [0, 0, 1]}],
      "objects": [{"type": "mesh", "file": ")" + sample("Suzanne/Suzanne.gltf") +
                                                         R"(", "material": "clay"},
                  {"type": "mesh", "file": ")" + sample("Box/Box.glb") +
                                                         R"(",
                   "transform": {"translate": [0, -1.2, 0], "scale": [6, 0.2, 6]}}]})");
  for (const std::string& f : {sample("Suzanne/Suzanne.gltf"), composed}) {
    Scene s = load_scene(f);
    std::ostringstream warnings;
    drop_invalid_primitives(s, warnings);
    RenderOptions o;
    o.width = o.height = 96;
    Image cl = render_opencl(s, o), em = render_embree(s, o);
    double share = test::share_of_pixels_differing(cl, em);
    std::cout << "parity " << fs::path(f).filename().string() << " 96x96: " << 100.0 * share
              << "% of pixels differ by more than 2/255\n";
    EXPECT_LE(share, 0.001) << f;
    size_t lit = 0;
    for (size_t i = 0; i < em.rgb.size(); i += 3) lit += em.rgb[i] + em.rgb[i + 1] + em.rgb[i + 2] > 0.03f;
    EXPECT_GT(lit, em.rgb.size() / 3 / 10) << f << ": the model is in view and lit";
  }
}

// KHR_materials_transmission renders as a Whitted refraction through the Cook-Torrance interface, on both backends:
// a smooth thin-walled glass quad facing the camera before an emitting plane passes (1 - F) of it, F = 0.04 at normal
// incidence (ior 1.5), with nothing else in the pixel (no lights, no ambient, a black background); a rough one
// (roughness 0.3, 16 glossy rays) passes a little less (above 0.9 of it), never more. OpenCL and Embree agree on both.
TEST_F(SceneGltf, TransmissionIsARefractionThroughTheInterfaceOnBothBackends) {
  GltfWriter w;
  int pos = w.floats({-2, -2, 0, 2, -2, 0, 2, 2, 0, -2, -2, 0, 2, 2, 0, -2, 2, 0}, "VEC3");
  w.doc["materials"] = json::parse(R"([
      {"name": "smooth", "pbrMetallicRoughness": {"metallicFactor": 0, "roughnessFactor": 0},
       "extensions": {"KHR_materials_transmission": {"transmissionFactor": 1}}},
      {"name": "rough", "pbrMetallicRoughness": {"metallicFactor": 0, "roughnessFactor": 0.3},
       "extensions": {"KHR_materials_transmission": {"transmissionFactor": 1}}}])");
  w.doc["extensionsUsed"] = {"KHR_materials_transmission"};
  for (int m : {0, 1}) {
    w.doc["meshes"] =
        json::array({{{"primitives", json::array({{{"attributes", {{"POSITION", pos}}}, {"material", m}}})}}});
    w.doc["nodes"] = {{{"mesh", 0}}};
    std::string glass = w.write(dir_, m == 0 ? "smooth" : "rough");
    Scene s = load_scene(write_text("glass.json", R"({"version": 1,
        "camera": {"position": [0, 0, 3], "look_at": [0, 0, 0], "fov": 20, "width": 16, "height": 16},
        "ray_tree": {"glossy_samples": 16},
        "materials": {"emitter": {"color": [0, 0, 0], "ka": 0, "kd": 0, "emission": [1, 0.5, 0.25]}},
        "objects": [{"type": "mesh", "file": ")" + glass +
                                                      R"("},
                    {"type": "plane", "point": [0, 0, -1], "normal": [0, 0, 1], "material": "emitter"}]})"));
    ASSERT_EQ(s.lights.size(), 0u);
    RenderOptions o;
    Image cl = render_opencl(s, o), em = render_embree(s, o);
    EXPECT_LE(test::share_of_pixels_differing(cl, em), 0.001) << m;
    for (int c = 0; c < 3; ++c) {
      float e = c == 0 ? 1.0f : c == 1 ? 0.5f : 0.25f;
      float centre = em.rgb[size_t(8 * 16 + 8) * 3 + size_t(c)];
      std::cout << (m == 0 ? "smooth" : "rough") << " glass, channel " << c << ": " << centre / e
                << " of the emitter\n";
      if (m == 0) {
        EXPECT_NEAR(centre, 0.96f * e, 1e-3f) << "smooth, channel " << c;
      } else {
        EXPECT_LE(centre, 0.96f * e + 1e-4f) << "rough, channel " << c;
        EXPECT_GE(centre, 0.9f * e) << "rough, channel " << c;
      }
    }
  }
}

// normalTexture tilts the shading normal in the frame of the triangle's tangent (dP/du) and bitangent (dP/dv): a
// Lambertian quad (specularFactor 0: no specular lobe) facing the camera, with a one-texel normal map (204, 128, 230)
// = a normal tilted toward +u, lit by a directional light from +x, has radiance n'.l, n' the texel's normal; with the
// u coordinates mirrored the tilt goes to -x (the frame follows the coordinates). Both backends, in parity.
TEST_F(SceneGltf, NormalMapsTiltTheShadingNormalInTheTangentFrame) {
  static const char kNormalPng[] =
      "\x89\x50\x4e\x47\x0d\x0a\x1a\x0a\x00\x00\x00\x0d\x49\x48\x44\x52\x00\x00\x00\x01\x00\x00\x00\x01\x08\x02\x00"
      "\x00\x00\x90\x77\x53\xde\x00\x00\x00\x0c\x49\x44\x41\x54\x78\x9c\x63\x38\xd3\xf0\x0c\x00\x04\x4e\x02\x33\xf7"
      "\x60\x10\x7b\x00\x00\x00\x00\x49\x45\x4e\x44\xae\x42\x60\x82";
  glm::vec3 texel_normal = glm::normalize(glm::vec3(204, 128, 230) / 255.0f * 2.0f - 1.0f);
  glm::vec3 l = glm::normalize(glm::vec3(1, 0, 1));  // toward the light
  for (bool mirrored : {false, true}) {
    GltfWriter w;
    int png = w.view(kNormalPng, sizeof kNormalPng - 1);
    int pos = w.floats({-2, -2, 0, 2, -2, 0, 2, 2, 0, -2, -2, 0, 2, 2, 0, -2, 2, 0}, "VEC3");
    float u0 = mirrored ? 1.0f : 0.0f, u1 = 1.0f - u0;  // glTF's v runs down the image
    int uv = w.floats({u0, 1, u1, 1, u1, 0, u0, 1, u1, 0, u0, 0}, "VEC2");
    w.doc["images"] = {{{"bufferView", png}, {"mimeType", "image/png"}}};
    w.doc["textures"] = {{{"source", 0}}};
    w.doc["materials"] = json::parse(R"([{"normalTexture": {"index": 0},
        "pbrMetallicRoughness": {"metallicFactor": 0, "roughnessFactor": 1},
        "extensions": {"KHR_materials_specular": {"specularFactor": 0}}}])");
    w.doc["meshes"] = json::array(
        {{{"primitives", json::array({{{"attributes", {{"POSITION", pos}, {"TEXCOORD_0", uv}}}, {"material", 0}}})}}});
    w.doc["nodes"] = {{{"mesh", 0}}};
    std::string quad = w.write(dir_, mirrored ? "mirrored" : "bumpy");
    Scene s = load_scene(write_text("bumpy.json", R"({"version": 1,
        "camera": {"position": [0, 0, 3], "look_at": [0, 0, 0], "fov": 20, "width": 16, "height": 16},
        "lights": [{"type": "directional", "direction": [-1, 0, -1], "intensity": [1, 1, 1]}],
        "objects": [{"type": "mesh", "file": ")" + quad +
                                                      R"("}]})"));
    RenderOptions o;
    Image cl = render_opencl(s, o), em = render_embree(s, o);
    EXPECT_LE(test::share_of_pixels_differing(cl, em), 0.001) << mirrored;
    glm::vec3 n = mirrored ? glm::vec3(-texel_normal.x, texel_normal.y, texel_normal.z) : texel_normal;
    float expected = glm::dot(n, l), centre = em.rgb[size_t(8 * 16 + 8) * 3];
    std::cout << (mirrored ? "mirrored" : "plain") << " uvs: radiance " << centre << ", n'.l " << expected
              << " (unmapped " << glm::dot(glm::vec3(0, 0, 1), l) << ")\n";
    EXPECT_NEAR(centre, expected, 2e-3f) << mirrored;
  }
}

}  // namespace
}  // namespace raytree
