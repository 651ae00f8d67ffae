// scene_json_test.cpp: the JSON scene format reads what it documents and rejects bad input with the file,
// the JSON path and what is wrong.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "scene/scene.h"
#include "util/errors.h"

namespace raytree {
namespace {

namespace fs = std::filesystem;

class SceneJson : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("raytree-json-test-" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
    return (dir_ / name).string();
  }

  // A valid scene with `objects` spliced in.
  std::string scene(const std::string& objects, const std::string& extra = "") {
    return R"({"format": "raytree-scene", "version": 1,
      "camera": {"position": [0, 0, 5], "look_at": [0, 0, 0], "width": 32, "height": 24},
      "materials": {"red": {"color": [1, 0, 0]}},)" +
           extra + R"("objects": [)" + objects + "]}";
  }

  void expect_error(const std::string& text, const std::string& where, const std::string& what) {
    std::string path = write("bad.json", text);
    try {
      load_scene(path);
      FAIL() << "accepted: " << text;
    } catch (const InputError& e) {
      std::string msg = e.what();
      EXPECT_NE(msg.find("bad.json"), std::string::npos) << msg;
      EXPECT_NE(msg.find(where), std::string::npos) << msg;
      EXPECT_NE(msg.find(what), std::string::npos) << msg;
    }
  }

  fs::path dir_;
};

TEST_F(SceneJson, ReadsSpheresPlanesLightsAndMaterials) {
  std::string path =
      write("ok.json", scene(R"({"type": "sphere", "center": [1, 2, 3], "radius": 0.5, "material": "red"},
      {"type": "plane", "point": [0, -1, 0], "normal": [0, 2, 0]})",
                             R"("lights": [{"type": "spot", "position": [0, 5, 0], "direction": [0, -1, 0],
      "intensity": [1, 1, 1], "inner_angle": 20, "outer_angle": 40, "attenuation": [1, 0.1, 0.01]}],)"));
  Scene s = load_scene(path);
  ASSERT_EQ(s.spheres.size(), 1u);
  EXPECT_EQ(s.spheres[0].center_radius.w, 0.5f);
  EXPECT_EQ(s.material_names[s.spheres[0].material], "red");
  ASSERT_EQ(s.planes.size(), 1u);
  EXPECT_FLOAT_EQ(s.planes[0].normal_d.y, 1.0f);  // normalised
  EXPECT_FLOAT_EQ(s.planes[0].normal_d.w, -1.0f);
  ASSERT_EQ(s.lights.size(), 1u);
  EXPECT_NEAR(s.lights[0].cos_outer, std::cos(20.0 * M_PI / 180.0), 1e-6);  // half of the 40-degree cone
  EXPECT_FLOAT_EQ(s.lights[0].kl, 0.1f);
  EXPECT_EQ(s.camera.width, 32);
}

TEST_F(SceneJson, RejectsBadInputWithFileAndPath) {
  expect_error("{not json", "bad.json", "not valid JSON");
  expect_error(scene(R"({"type": "sphere", "center": [0, 0, 0], "radius": -1})"), "/objects/0/radius", "must be > 0");
  expect_error(scene(R"({"type": "sphere", "center": [0, 0, 0], "radius": 0})"), "/objects/0/radius", "must be > 0");
  expect_error(scene(R"({"type": "sphere", "centre": [0, 0, 0], "radius": 1})"), "/objects/0", "unknown key 'centre'");
  expect_error(scene(R"({"type": "sphere", "center": [0, "a", 0], "radius": 1})"), "/objects/0/center/1",
               "expected a number");
  expect_error(scene(R"({"type": "sphere", "center": [0, 1e999, 0], "radius": 1})"), "not valid JSON",
               "number overflow");
  expect_error(scene(R"({"type": "plane", "point": [0, 0, 0], "normal": [0, 0, 0]})"), "/objects/0/normal", "non-zero");
  expect_error(scene(R"({"type": "cube"})"), "/objects/0/type", "unknown object type");
  expect_error(scene(R"({"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "blue"})"),
               "/objects/0/material", "no material named \"blue\"");
  expect_error(scene(R"({"type": "mesh", "file": "missing.obj"})"), "missing.obj", "does not exist");
  expect_error(scene("", R"("lights": [{"type": "directional", "direction": [0, 0, 0], "intensity": [1, 1, 1]}],)"),
               "/lights/0/direction", "non-zero");
  expect_error(scene("", R"("lights": [{"type": "point", "position": [0, 0, 0], "intensity": [1, -1, 1]}],)"),
               "/lights/0/intensity", ">= 0");
  expect_error(R"({"version": 1, "camera": {"position": [0, 0, 5], "look_at": [0, 0, 0], "width": 0}, "objects": []})",
               "/camera/width", "integer from 1");
  expect_error(R"({"version": 1, "camera": {"position": [0, 0, 5], "look_at": [0, 0, 5]}, "objects": []})",
               "/camera/look_at", "must differ");
  expect_error(R"({"version": 2, "camera": {}, "objects": []})", "/version", "unsupported scene version");
  expect_error(R"({"camera": {}, "objects": []})", "/", "missing required key 'version'");
}

TEST_F(SceneJson, ReadsSamplingAndAreaAndLineLights) {
  std::string path = write("area.json", scene("", R"("sampling": {"spp": 9, "aa": "jittered"}, "lights": [
      {"type": "quad", "corner": [0, 2, 0], "edge1": [1, 0, 0], "edge2": [0, 0, 2], "intensity": [1, 1, 1], "samples": 10},
      {"type": "triangle", "vertices": [[0, 2, 0], [1, 2, 0], [0, 2, 1]], "intensity": [1, 1, 1]},
      {"type": "disc", "center": [0, 3, 0], "normal": [0, -2, 0], "radius": 0.5, "intensity": [2, 2, 2], "samples": 4},
      {"type": "line", "from": [0, 1, 0], "to": [2, 1, 0], "intensity": [1, 1, 1], "samples": 5}],)"));
  Scene s = load_scene(path);
  EXPECT_EQ(s.sampling.spp, 9);
  EXPECT_EQ(s.sampling.mode, SAMPLING_JITTERED);
  EXPECT_EQ(s.sampling.filter, FILTER_BOX);
  EXPECT_EQ(load_scene(write("tent.json", scene("", R"("sampling": {"filter": "tent"},)"))).sampling.filter,
            FILTER_TENT);
  Scene g = load_scene(
      write("gauss.json", scene("", R"("sampling": {"filter": {"type": "gaussian", "radius": 2, "sigma": 0.6}},)")));
  EXPECT_EQ(g.sampling.filter, FILTER_GAUSSIAN);
  EXPECT_EQ(g.sampling.filter_radius, 2.0f);
  EXPECT_FLOAT_EQ(g.sampling.filter_sigma, 0.6f);
  ASSERT_EQ(s.lights.size(), 4u);
  EXPECT_EQ(s.lights[0].type, LIGHT_QUAD);
  EXPECT_EQ(s.lights[0].samples, 9u);  // the nearest square
  EXPECT_FLOAT_EQ(s.lights[0].edge2.z, 2.0f);
  EXPECT_EQ(s.lights[1].type, LIGHT_TRIANGLE);
  EXPECT_EQ(s.lights[1].samples, 16u);  // the default
  EXPECT_FLOAT_EQ(s.lights[1].edge2.z, 1.0f);
  EXPECT_EQ(s.lights[2].type, LIGHT_DISC);
  EXPECT_FLOAT_EQ(s.lights[2].direction.y, -1.0f);
  EXPECT_NEAR(std::hypot(s.lights[2].edge1.x, s.lights[2].edge1.y, s.lights[2].edge1.z), 0.5, 1e-6);
  EXPECT_EQ(s.lights[3].type, LIGHT_LINE);
  EXPECT_EQ(s.lights[3].samples, 5u);
  EXPECT_FLOAT_EQ(s.lights[3].edge1.x, 2.0f);
  EXPECT_EQ(scene_constants(s).shadow_slots, 9u + 16u + 4u + 5u);
}

TEST_F(SceneJson, RejectsBadSamplingAndAreaLights) {
  expect_error(scene("", R"("sampling": {"spp": 8},)"), "/sampling/spp", "must be a square");
  expect_error(scene("", R"("sampling": {"aa": "random"},)"), "/sampling/aa", "\"regular\" or \"jittered\"");
  expect_error(scene("", R"("sampling": {"filter": "mitchell"},)"), "/sampling/filter",
               "\"box\", \"tent\" or \"gaussian\"");
  expect_error(scene("", R"("sampling": {"filter": {"type": "tent", "radius": 20}},)"), "/sampling/filter/radius",
               "0.5 to 8");
  expect_error(scene("", R"("sampling": {"filter": {"radius": 1}},)"), "/sampling/filter",
               "missing required key 'type'");
  expect_error(scene("", R"("lights": [{"type": "quad", "corner": [0, 0, 0], "edge1": [1, 0, 0], "edge2": [2, 0, 0],
      "intensity": [1, 1, 1]}],)"),
               "/lights/0", "no area");
  expect_error(
      scene("", R"("lights": [{"type": "line", "from": [0, 0, 0], "to": [0, 0, 0], "intensity": [1, 1, 1]}],)"),
      "/lights/0/to", "must differ");
  expect_error(scene("", R"("lights": [{"type": "disc", "center": [0, 0, 0], "normal": [0, 1, 0], "radius": 1,
      "intensity": [1, 1, 1], "samples": 0}],)"),
               "/lights/0/samples", "integer from 1");
}

TEST_F(SceneJson, MissingSceneFileIsAnInputError) {
  EXPECT_THROW(load_scene((dir_ / "nope.json").string()), InputError);
  EXPECT_THROW(load_scene((dir_ / "scene.txt").string()), InputError);
}

TEST_F(SceneJson, MeshWithTransformAndMaterialOverride) {
  write("tri.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3\nf 2 4 3\n");
  std::string path = write("mesh.json", scene(R"({"type": "mesh", "file": "tri.obj", "material": "red",
      "transform": {"translate": [10, 0, 0], "scale": 2}})"));
  Scene s = load_scene(path);
  ASSERT_EQ(s.triangles.size(), 2u);
  EXPECT_FLOAT_EQ(s.triangles[0].v1.x, 12.0f);  // scaled, then translated
  EXPECT_EQ(s.material_names[s.triangles[1].material], "red");
}

TEST_F(SceneJson, DegenerateAndNonFiniteTrianglesAreDroppedWithAWarning) {
  write("bad.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 2 0 0\nv nan 0 0\nf 1 2 3\nf 1 2 4\nf 1 5 3\n");
  Scene s = load_scene(write("m.json", scene(R"({"type": "mesh", "file": "bad.obj"})")));
  ASSERT_EQ(s.triangles.size(), 3u);
  std::ostringstream warn;
  EXPECT_EQ(drop_invalid_primitives(s, warn), 2u);
  EXPECT_EQ(s.triangles.size(), 1u);
  EXPECT_NE(warn.str().find("dropped 2"), std::string::npos) << warn.str();
}

}  // namespace
}  // namespace raytree
