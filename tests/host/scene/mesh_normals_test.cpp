// mesh_normals_test.cpp: smooth vertex normals (host/scene/mesh_normals.cpp): hard edges kept by the crease angle,
// angle weighting, near-radial normals on a sphere; OBJ vn/vt; the JSON mesh keys "shading" and "crease_angle".
#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include "scene/scene_loaders.h"
#include "test_util.h"

namespace raytree {
namespace {

void add_triangle(Scene& s, glm::vec3 a, glm::vec3 b, glm::vec3 c) {
  s.triangles.push_back(make_triangle(to_float4(a), to_float4(b), to_float4(c), 0, 0));
}

// The unit cube [0, 1]^3 as 12 outward-facing triangles.
void add_cube(Scene& s) {
  for (int axis = 0; axis < 3; ++axis) {
    for (int side = 0; side < 2; ++side) {
      glm::vec3 n(0.0f), u(0.0f), v(0.0f), o(0.0f);
      n[axis] = side ? 1.0f : -1.0f;
      u[(axis + 1) % 3] = 1.0f;
      v[(axis + 2) % 3] = 1.0f;
      o[axis] = side ? 1.0f : 0.0f;
      if (!side) std::swap(u, v);  // keep the winding outward
      add_triangle(s, o, o + u, o + u + v);
      add_triangle(s, o, o + u + v, o + v);
    }
  }
}

// A UV sphere of radius 2 around c, with `rings` bands of latitude and `segments` of longitude.
void add_sphere(Scene& s, glm::vec3 c, int rings, int segments) {
  auto point = [&](int i, int j) {
    float theta = float(M_PI) * float(i) / float(rings),
          phi = 2.0f * float(M_PI) * float(j % segments) / float(segments);
    if (i == 0 || i == rings) phi = 0.0f;  // one pole vertex, bit for bit
    return c + 2.0f * glm::vec3(std::sin(theta) * std::cos(phi), std::cos(theta), std::sin(theta) * std::sin(phi));
  };
  for (int i = 0; i < rings; ++i) {
    for (int j = 0; j < segments; ++j) {
      if (i > 0) add_triangle(s, point(i, j), point(i, j + 1), point(i + 1, j));
      if (i + 1 < rings) add_triangle(s, point(i, j + 1), point(i + 1, j + 1), point(i + 1, j));
    }
  }
}

glm::vec3 face_normal(const Triangle& t) {
  return glm::normalize(glm::cross(to_vec3(t.v1) - to_vec3(t.v0), to_vec3(t.v2) - to_vec3(t.v0)));
}

std::array<glm::vec3, 3> vertex_normals(const Scene& s, const Triangle& t) {
  const TriangleAttributes& a = s.triangle_attributes.at(t.attributes);
  return {to_vec3(a.n0), to_vec3(a.n1), to_vec3(a.n2)};
}

TEST(VertexNormals, ACubeWithCrease60KeepsItsFaceNormals) {
  Scene s;
  add_cube(s);
  compute_vertex_normals(s, 0, s.triangles.size(), 60.0f);
  ASSERT_EQ(s.triangle_attributes.size(), 12u);
  for (const Triangle& t : s.triangles) {
    EXPECT_EQ(t.shading, SHADING_PHONG);
    for (glm::vec3 n : vertex_normals(s, t)) EXPECT_NEAR(glm::distance(n, face_normal(t)), 0.0f, 1e-6f);
    EXPECT_EQ(s.triangle_attributes[t.attributes].uv01.x, 0.0f);
  }
}

TEST(VertexNormals, ACubeWithCrease180AveragesByAngleToTheDiagonals) {
  // Each corner sees three faces at 90 degrees each, whether a face meets it with one triangle or two; so the
  // angle-weighted normals point along the diagonals (a plain average would not).
  Scene s;
  add_cube(s);
  compute_vertex_normals(s, 0, s.triangles.size(), 180.0f);
  for (const Triangle& t : s.triangles) {
    std::array<glm::vec3, 3> n = vertex_normals(s, t);
    glm::vec3 p[3] = {to_vec3(t.v0), to_vec3(t.v1), to_vec3(t.v2)};
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(glm::distance(n[k], glm::normalize(p[k] - glm::vec3(0.5f))), 0.0f, 1e-6f);
  }
}

TEST(VertexNormals, AFineSphereGetsNearlyRadialNormals) {
  Scene s;
  glm::vec3 c(1, 2, 3);
  add_sphere(s, c, 48, 96);
  compute_vertex_normals(s, 0, s.triangles.size(), 60.0f);
  float worst = 1.0f;
  for (const Triangle& t : s.triangles) {
    std::array<glm::vec3, 3> n = vertex_normals(s, t);
    glm::vec3 p[3] = {to_vec3(t.v0), to_vec3(t.v1), to_vec3(t.v2)};
    for (int k = 0; k < 3; ++k) worst = std::fmin(worst, glm::dot(n[k], glm::normalize(p[k] - c)));
  }
  EXPECT_GT(worst, std::cos(glm::radians(0.5f))) << "worst error " << glm::degrees(std::acos(worst)) << " degrees";
}

TEST(VertexNormals, OnlyTheRangeAndOnlyTrianglesWithoutNormals) {
  Scene s;
  add_triangle(s, {0, 0, 0}, {1, 0, 0}, {0, 1, 0});  // outside the range
  add_triangle(s, {0, 0, 0}, {1, 0, 0}, {0, -1, 1});
  add_triangle(s, {0, 0, 0}, {0, -1, 1}, {-1, -1, 0});
  s.triangle_attributes.push_back(TriangleAttributes{});  // triangle 2 has normals already
  s.triangles[2].attributes = 0;
  s.triangles[2].shading = SHADING_PHONG;
  compute_vertex_normals(s, 1, 2, 60.0f);
  EXPECT_EQ(s.triangles[0].attributes, NO_INDEX);
  EXPECT_EQ(s.triangles[2].attributes, 0u);
  EXPECT_EQ(s.triangle_attributes[0].n0.x, 0.0f);
  ASSERT_EQ(s.triangles[1].attributes, 1u);
  EXPECT_EQ(s.triangles[1].shading, SHADING_PHONG);
}

TEST(VertexNormals, PositionsAreMatchedExactlyWithMinusZeroAsZero) {
  // Two faces 30 degrees apart along the edge (0, 0, 0)-(1, 0, 0); the second names one end -0.
  Scene s;
  float c = std::cos(glm::radians(30.0f)), sn = std::sin(glm::radians(30.0f));
  add_triangle(s, {0, 0, 0}, {1, 0, 0}, {0, 1, 0});
  add_triangle(s, {1, 0, 0}, {-0.0f, -0.0f, 0}, {0, -c, sn});
  compute_vertex_normals(s, 0, 2, 60.0f);
  glm::vec3 shared = vertex_normals(s, s.triangles[0])[0];
  glm::vec3 expected = glm::normalize(face_normal(s.triangles[0]) + face_normal(s.triangles[1]));  // equal angles there
  EXPECT_NEAR(glm::distance(shared, expected), 0.0f, 1e-6f);
  EXPECT_NEAR(glm::distance(vertex_normals(s, s.triangles[1])[1], expected), 0.0f, 1e-6f);
  // The corners that are not shared keep their face's normal.
  EXPECT_NEAR(glm::distance(vertex_normals(s, s.triangles[0])[2], face_normal(s.triangles[0])), 0.0f, 1e-6f);
}

class MeshShadingKeys : public ::testing::Test {
 protected:
  test::TempDir dir_{"normals-test"};

  Scene load(const std::string& mesh_keys) {
    return load_scene(dir_.write("s.json", R"({"version": 1, "camera": {"position": [0, 0, 5], "look_at": [0, 0, 0]},
        "objects": [{"type": "mesh", "file": "m.obj")" +
                                               mesh_keys + "}]}"));
  }
};

const char* kCubeObj =
    "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
    "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 3 4 8 7\nf 2 3 7 6\nf 1 5 8 4\n";

TEST_F(MeshShadingKeys, ObjVertexNormalsAndTextureCoordinatesAreUsed) {
  dir_.write("m.obj",
             "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 1 0 1\nvn 0 0 1\nvn 0 0 1\nvt 0.25 0.5\nvt 1 0\nvt 0 1\n"
             "f 1/1/1 2/2/2 3/3/3\nf 1/1 3/3 2/2\n");
  Scene s = load(R"(, "transform": {"scale": [2, 1, 1]})");
  ASSERT_EQ(s.triangles.size(), 2u);
  const Triangle& t = s.triangles[0];
  EXPECT_EQ(t.shading, SHADING_PHONG);
  const TriangleAttributes& a = s.triangle_attributes[t.attributes];
  EXPECT_NEAR(glm::distance(to_vec3(a.n0), glm::normalize(glm::vec3(0.5f, 0, 1))), 0.0f, 1e-6f);  // inverse transpose
  EXPECT_EQ(a.uv01.x, 0.25f);
  EXPECT_EQ(a.uv01.y, 0.5f);
  EXPECT_EQ(a.uv01.z, 1.0f);
  EXPECT_EQ(a.uv2.y, 1.0f);
  // The second face has texture coordinates but no normals: they are computed (crease 60), uvs kept.
  const Triangle& u = s.triangles[1];
  EXPECT_EQ(u.shading, SHADING_PHONG);
  EXPECT_EQ(s.triangle_attributes[u.attributes].uv2.x, 1.0f);
  EXPECT_NEAR(std::fabs(s.triangle_attributes[u.attributes].n1.z), 1.0f, 1e-6f);
}

TEST_F(MeshShadingKeys, DefaultIsPhongWithNormalsComputedAtCrease60) {
  dir_.write("m.obj", kCubeObj);
  Scene s = load("");
  ASSERT_EQ(s.triangles.size(), 12u);
  for (const Triangle& t : s.triangles) {
    EXPECT_EQ(t.shading, SHADING_PHONG);
    for (glm::vec3 n : vertex_normals(s, t)) EXPECT_NEAR(glm::distance(n, face_normal(t)), 0.0f, 1e-6f);
  }
  Scene round = load(R"(, "crease_angle": 180, "shading": "gouraud")");
  for (const Triangle& t : round.triangles) {
    EXPECT_EQ(t.shading, SHADING_GOURAUD);
    EXPECT_GT(glm::distance(vertex_normals(round, t)[0], face_normal(t)), 0.1f);
  }
}

TEST_F(MeshShadingKeys, FlatKeepsEveryTriangleFlat) {
  dir_.write("m.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//1\n");
  Scene s = load(R"(, "shading": "flat")");
  EXPECT_EQ(s.triangles[0].shading, SHADING_FLAT);
}

TEST_F(MeshShadingKeys, RejectsBadValuesWithTheJsonPath) {
  dir_.write("m.obj", kCubeObj);
  test::expect_input_error([&] { load(R"(, "shading": "smooth")"); },
                           {"s.json", "/objects/0/shading", "must be \"flat\""});
  test::expect_input_error([&] { load(R"(, "crease_angle": 200)"); },
                           {"s.json", "/objects/0/crease_angle", "between 0 and 180"});
  test::expect_input_error([&] { load(R"(, "crease_angle": -1)"); }, {"/objects/0/crease_angle", ">= 0"});
  dir_.write("m.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//5\n");
  test::expect_input_error([&] { load(""); }, {"m.obj", "face 1 refers to a normal (vn) that does not exist"});
}

}  // namespace
}  // namespace raytree
