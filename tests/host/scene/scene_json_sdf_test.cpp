// scene_json_sdf_test.cpp: "sdf" objects of the JSON scene format: what a tree reads into (postfix nodes,
// bounds), and bad trees rejected with the file, the JSON path of the node at fault and what is wrong, by the
// loader and by `raytree render` (exit 2).
#include <gtest/gtest.h>

#include "scene/sdf_build.h"
#include "test_util.h"

namespace raytree {
namespace {

std::string scene_with(const std::string& object) {
  return R"({"format": "raytree-scene", "version": 1,
    "camera": {"position": [0, 0, 5], "look_at": [0, 0, 0], "width": 32, "height": 24},
    "materials": {"red": {"color": [1, 0, 0]}},
    "objects": [)" +
         object + "]}";
}

std::string sdf_object(const std::string& tree, const std::string& extra = "") {
  return R"({"type": "sdf", "name": "thing", "material": "red", "sdf": )" + tree + extra + "}";
}

TEST(SceneJsonSdf, ReadsATreeIntoPostfixNodesWithBounds) {
  test::TempDir dir("json-sdf");
  std::string tree = R"({"op": "difference", "a": {"box": {"size": [2, 2, 2]}}, "b": {"sphere": {"radius": 1.2}},
      "transform": {"translate": [0, 1, 0], "scale": 2}})";
  Scene s = load_scene(dir.write("ok.json", scene_with(sdf_object(tree, R"(, "lipschitz": 1.25, "epsilon": 0.001)"))));
  ASSERT_EQ(s.sdf_objects.size(), 1u);
  ASSERT_EQ(s.sdf_nodes.size(), 3u);
  EXPECT_EQ(s.sdf_nodes[0].op, SDF_BOX);
  EXPECT_EQ(s.sdf_nodes[1].op, SDF_SPHERE);
  EXPECT_EQ(s.sdf_nodes[2].op, SDF_DIFFERENCE);
  EXPECT_EQ(s.sdf_nodes[0].scale, 2.0f);
  EXPECT_EQ(s.sdf_nodes[0].row1.w, -0.5f);  // frame y = (world y - 1) / 2
  const SdfObject& o = s.sdf_objects[0];
  EXPECT_EQ(o.count, 3u);
  EXPECT_EQ(s.material_names[o.material], "red");
  EXPECT_EQ(s.object_names[o.object], "thing");
  EXPECT_FLOAT_EQ(o.hi.w, 0.8f);    // 1 / lipschitz
  EXPECT_FLOAT_EQ(o.lo.w, 0.001f);  // eps0
  // The difference keeps the box's bounds: [-2, 2] around y = 1, padded by 4 eps0.
  EXPECT_NEAR(o.lo.x, -2.004f, 1e-5f);
  EXPECT_NEAR(o.hi.y, 3.004f, 1e-5f);
}

TEST(SceneJsonSdf, BoundsFollowTheOperations) {
  SdfExpr a, b;
  a.params = make_float4(1, 0, 0, 0);
  b.params = make_float4(1, 0, 0, 0);
  b.transform[3] = glm::vec4(1.5f, 0, 0, 1);  // b's centre at x = 1.5
  auto with = [&](uint op, float k) {
    SdfExpr e;
    e.op = op;
    e.k = k;
    e.children = {a, b};
    return sdf_bounds(e);
  };
  SdfBounds u = with(SDF_UNION, 0), i = with(SDF_INTERSECTION, 0), d = with(SDF_DIFFERENCE, 0),
            su = with(SDF_SMOOTH_UNION, 0.5f);
  EXPECT_EQ(u.lo, glm::vec3(-1, -1, -1));
  EXPECT_EQ(u.hi, glm::vec3(2.5f, 1, 1));
  EXPECT_EQ(i.lo, glm::vec3(0.5f, -1, -1));
  EXPECT_EQ(i.hi, glm::vec3(1, 1, 1));
  EXPECT_EQ(d.lo, glm::vec3(-1, -1, -1));
  EXPECT_EQ(d.hi, glm::vec3(1, 1, 1));
  EXPECT_EQ(su.lo, glm::vec3(-1.5f, -1.5f, -1.5f));
  EXPECT_EQ(su.hi, glm::vec3(3, 1.5f, 1.5f));
  SdfExpr plane;
  plane.op = SDF_PLANE;
  plane.params = make_float4(0, 1, 0, 0);
  SdfExpr cut;
  cut.op = SDF_INTERSECTION;
  cut.children = {a, plane};
  EXPECT_EQ(sdf_bounds(cut).hi, glm::vec3(1, 1, 1));  // a half-space cuts nothing off the box
}

// A chain of n nested unions: depth n + 1 levels, 2 n + 1 nodes.
std::string chain(int n) {
  std::string t = R"({"sphere": {"radius": 1}})";
  for (int i = 0; i < n; ++i) t = R"({"op": "union", "a": )" + t + R"(, "b": {"sphere": {"radius": 0.5}}})";
  return t;
}

// A balanced tree of unions over 2^levels spheres: 2^(levels + 1) - 1 nodes.
std::string balanced(int levels) {
  if (levels == 0) return R"({"sphere": {"radius": 1}})";
  return R"({"op": "union", "a": )" + balanced(levels - 1) + R"(, "b": )" + balanced(levels - 1) + "}";
}

// The path of the innermost sphere of chain(16), at depth 17.
std::string sixteen_levels_down() {
  std::string p = "/objects/0/sdf";
  for (int i = 0; i < 16; ++i) p += "/a";
  return p;
}

struct BadTree {
  std::string object, where, what;
};

std::vector<BadTree> bad_trees() {
  return {
      {sdf_object(R"({"op": "xor", "a": {"sphere": {"radius": 1}}, "b": {"sphere": {"radius": 1}}})"),
       "/objects/0/sdf/op", "unknown op \"xor\""},
      {sdf_object(R"({"op": "union", "a": {"sphere": {"radius": 1}}})"), "/objects/0/sdf", "missing required key 'b'"},
      {sdf_object(R"({"op": "union", "a": {"sphere": {"radius": -1}}, "b": {"box": {"size": [1, 1, 1]}}})"),
       "/objects/0/sdf/a/sphere/radius", "must be > 0"},
      {sdf_object(R"({"torus": {"major_radius": 1, "minor_radius": 0}})"), "/objects/0/sdf/torus/minor_radius",
       "must be > 0"},
      {sdf_object(R"({"op": "smooth_union", "a": {"sphere": {"radius": 1}}, "b": {"sphere": {"radius": 1}}})"),
       "/objects/0/sdf", "missing required key 'k'"},
      {sdf_object(R"({"rounded_box": {"size": [1, 1, 1], "radius": 0.6}})"), "/objects/0/sdf/rounded_box/radius",
       "at most half the smallest size"},
      {sdf_object(R"({"sphere": {"radius": 1}, "box": {"size": [1, 1, 1]}})"), "/objects/0/sdf", "one primitive"},
      {sdf_object(R"({"cone": {"radius": 1}})"), "/objects/0/sdf", "expected a primitive key"},
      {sdf_object(R"({"sphere": {"radius": 1}, "transform": {"scale": [1, 2, 1]}})"), "/objects/0/sdf/transform/scale",
       "must be uniform"},
      {sdf_object(R"({"plane": {"normal": [0, 1, 0]}})"), "/objects/0/sdf", "unbounded"},
      {sdf_object(
           R"({"op": "intersection", "a": {"sphere": {"radius": 1}}, "b": {"sphere": {"radius": 1}, "transform": {"translate": [5, 0, 0]}}})"),
       "/objects/0/sdf", "the intersection is empty"},
      {sdf_object(chain(16)), sixteen_levels_down(), "too deep"},
      {sdf_object(balanced(6)), "/objects/0/sdf", "too many nodes (127, at most 64)"},
      {sdf_object(R"({"sphere": {"radius": 1}})", R"(, "lipschitz": 0)"), "/objects/0/lipschitz", "must be > 0"},
  };
}

TEST(SceneJsonSdf, BadTreesNameTheFileAndTheJsonPath) {
  test::TempDir dir("json-sdf-bad");
  for (const BadTree& b : bad_trees()) {
    std::string path = dir.write("bad.json", scene_with(b.object));
    test::expect_input_error([&] { load_scene(path); }, {"bad.json: " + b.where + ": ", b.what}, b.object);
  }
  // Depth 16 and 63 nodes are fine.
  EXPECT_EQ(load_scene(dir.write("deep.json", scene_with(sdf_object(chain(15))))).sdf_nodes.size(), 31u);
  EXPECT_EQ(load_scene(dir.write("wide.json", scene_with(sdf_object(balanced(5))))).sdf_nodes.size(), 63u);
}

TEST(SceneJsonSdf, RenderExitsWith2AndThePath) {
  test::TempDir dir("cli-sdf-bad");
  std::string path = dir.write("bad.json", scene_with(bad_trees()[0].object));
  test::CliResult r = test::run_raytree("render " + path + " -o " + dir.path("x.png"));
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("bad.json: /objects/0/sdf/op: unknown op \"xor\""), std::string::npos) << r.out;
}

}  // namespace
}  // namespace raytree
