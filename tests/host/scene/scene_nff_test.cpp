// scene_nff_test.cpp: the NFF loader (host/scene/scene_nff.cpp): the viewpoint, lights and materials as documented,
// spheres, cones, ear-clipped polygons and patches, and errors that name the file and line.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>

#include "scene/scene_loaders.h"
#include "test_util.h"

namespace raytree {
namespace {

glm::vec3 vec(float4 v) { return to_vec3(v); }

float area(const Triangle& t) { return 0.5f * glm::length(glm::cross(vec(t.v1) - vec(t.v0), vec(t.v2) - vec(t.v0))); }

float total_area(const Scene& s) {
  float a = 0.0f;
  for (const Triangle& t : s.triangles) a += area(t);
  return a;
}

// Even-odd point-in-polygon test in the xy plane.
bool inside_xy(glm::vec2 p, const std::vector<glm::vec2>& poly) {
  bool in = false;
  for (size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    glm::vec2 a = poly[i], b = poly[j];
    if ((a.y > p.y) != (b.y > p.y) && p.x < a.x + (p.y - a.y) * (b.x - a.x) / (b.y - a.y)) in = !in;
  }
  return in;
}

std::string polygon_text(const char* kind, const std::vector<glm::vec2>& poly, const std::string& normal = "") {
  std::string s = std::string(kind) + " " + std::to_string(poly.size()) + "\n";
  for (glm::vec2 p : poly) s += std::to_string(p.x) + " " + std::to_string(p.y) + " 0" + normal + "\n";
  return s;
}

class SceneNff : public ::testing::Test {
 protected:
  test::TempDir dir_{"nff-test"};

  Scene load(const std::string& text) { return load_scene(dir_.write("scene.nff", text)); }

  void expect_error(const std::string& text, const std::string& where, const std::string& what) {
    std::string path = dir_.write("bad.nff", text);
    test::expect_input_error([&] { load_scene(path); }, {"bad.nff:" + where + ":", what}, text);
  }
};

const char* kView = "v\nfrom 0 0 5\nat 0 0 0\nup 0 2 0\nangle 40\nhither 1\nresolution 64 48\n";

TEST_F(SceneNff, ReadsTheViewpointBackgroundLightsAndMaterials) {
  Scene s = load(std::string("# a comment\n") + kView +
                 "b 0.1 0.2 0.3\n"
                 "l 1 2 3\n"
                 "l 4 5 6 0.5 0.25 1  # a coloured light\n"
                 "f 1 0.5 0.25 0.7 0.3 20 0.4 1.33\n"
                 "s 1 2 3 0.5\n"
                 "s 0 0 0 -2\n");
  EXPECT_EQ(s.camera.position, glm::vec3(0, 0, 5));
  EXPECT_EQ(s.camera.look_at, glm::vec3(0, 0, 0));
  EXPECT_FLOAT_EQ(s.camera.up.y, 1.0f);
  EXPECT_EQ(s.camera.width, 64);
  EXPECT_EQ(s.camera.height, 48);
  // The NFF angle spans the centres of the top and bottom rows; raytree's fov spans the image's edges.
  float expected_fov = glm::degrees(2.0f * std::atan(std::tan(glm::radians(20.0f)) * 48.0f / 47.0f));
  EXPECT_NEAR(s.camera.fov_deg, expected_fov, 1e-4f);
  EXPECT_EQ(s.background, glm::vec3(0.1f, 0.2f, 0.3f));
  EXPECT_EQ(s.ray_tree.max_depth, 5);

  ASSERT_EQ(s.lights.size(), 2u);
  float k = 1.0f / std::sqrt(2.0f);
  for (const Light& l : s.lights) {
    EXPECT_EQ(l.type, LIGHT_POINT);
    EXPECT_EQ(l.kc, 1.0f);
    EXPECT_EQ(l.kl + l.kq, 0.0f);
  }
  EXPECT_FLOAT_EQ(s.lights[0].intensity.x, k);
  EXPECT_FLOAT_EQ(s.lights[1].position.z, 6.0f);
  EXPECT_FLOAT_EQ(s.lights[1].intensity.y, 0.25f * k);

  ASSERT_EQ(s.spheres.size(), 2u);
  EXPECT_EQ(s.spheres[0].center_radius.w, 0.5f);
  EXPECT_EQ(s.spheres[1].center_radius.w, 2.0f);  // a negative radius only marks the inside as visible
  EXPECT_NE(s.spheres[0].object, s.spheres[1].object);
  const Material& m = s.materials[s.spheres[0].material];
  EXPECT_EQ(vec(m.color), glm::vec3(1.0f, 0.5f, 0.25f));
  EXPECT_FLOAT_EQ(m.kd, 0.7f);
  EXPECT_FLOAT_EQ(m.ks, 0.3f);
  EXPECT_FLOAT_EQ(m.shininess, 20.0f);
  EXPECT_EQ(vec(m.kr), glm::vec3(0.3f));
  EXPECT_EQ(vec(m.kt), glm::vec3(0.4f));
  EXPECT_FLOAT_EQ(m.ior, 1.33f);
  EXPECT_EQ(m.fresnel, FRESNEL_NONE);
  EXPECT_EQ(m.ka, 0.0f);
}

TEST_F(SceneNff, WithoutAViewpointGetsTheDefaultCameraAndLight) {
  Scene s = load("s 0 0 0 1\n");
  ASSERT_EQ(s.lights.size(), 1u);
  EXPECT_EQ(s.lights[0].type, LIGHT_DIRECTIONAL);
  EXPECT_EQ(s.camera.look_at, glm::vec3(0.0f));
  EXPECT_GT(s.camera.position.z, 1.0f);
  EXPECT_EQ(s.material_names[s.spheres[0].material], "default");
}

TEST_F(SceneNff, ConcavePolygonsAreEarClippedNotFanned) {
  // A U whose notch a fan from the first vertex would cover; clockwise as well as counter-clockwise.
  std::vector<glm::vec2> u = {{0, 0}, {3, 0}, {3, 2}, {2, 2}, {2, 1}, {1, 1}, {1, 2}, {0, 2}};
  for (bool reversed : {false, true}) {
    std::vector<glm::vec2> poly = u;
    if (reversed) std::reverse(poly.begin(), poly.end());
    Scene s = load(polygon_text("p", poly));
    ASSERT_EQ(s.triangles.size(), 6u);
    EXPECT_NEAR(total_area(s), 5.0f, 1e-5f);
    for (const Triangle& t : s.triangles) {
      glm::vec3 n = glm::cross(vec(t.v1) - vec(t.v0), vec(t.v2) - vec(t.v0));
      EXPECT_GT(reversed ? -n.z : n.z, 0.0f) << "the triangles keep the polygon's winding";
      for (glm::vec3 w : {glm::vec3(1, 1, 1) / 3.0f, glm::vec3(0.8f, 0.1f, 0.1f), glm::vec3(0.1f, 0.8f, 0.1f),
                          glm::vec3(0.1f, 0.1f, 0.8f)}) {
        glm::vec3 p = w.x * vec(t.v0) + w.y * vec(t.v1) + w.z * vec(t.v2);
        EXPECT_TRUE(inside_xy(glm::vec2(p), poly)) << "a triangle leaves the polygon at " << p.x << ", " << p.y;
      }
    }
  }
}

TEST_F(SceneNff, PolygonsInAnyPlaneWithCollinearVertices) {
  // An arrow in the plane x = 1 (its dominant axis is x), with a collinear vertex on its back edge.
  Scene s = load("p 8\n1 0 0\n1 2 1\n1 0 2\n1 0 1.5\n1 -2 1.5\n1 -2 1\n1 -2 0.5\n1 0 0.5\n");
  EXPECT_NEAR(total_area(s), 2.0f + 2.0f, 1e-5f);  // the head (2) and the shaft (2 x 1)
  EXPECT_GE(s.triangles.size(), 3u);
  EXPECT_LE(s.triangles.size(), 6u);
  for (const Triangle& t : s.triangles) {
    EXPECT_GT(area(t), 1e-6f) << "no sliver from the collinear vertex";
    EXPECT_EQ(t.v0.x, 1.0f);
  }
}

TEST_F(SceneNff, PatchesGetNormalisedVertexNormalsAndPhongShading) {
  Scene s = load("pp 4\n0 0 0 0 0 2\n1 0 0 0 0 3\n1 1 0 0 1 1\n0 1 0 0 0 1\n");
  ASSERT_EQ(s.triangles.size(), 2u);
  ASSERT_EQ(s.triangle_attributes.size(), 2u);
  for (const Triangle& t : s.triangles) {
    EXPECT_EQ(t.shading, SHADING_PHONG);
    ASSERT_NE(t.attributes, NO_INDEX);
    const TriangleAttributes& a = s.triangle_attributes[t.attributes];
    for (float4 n : {a.n0, a.n1, a.n2}) EXPECT_NEAR(glm::length(vec(n)), 1.0f, 1e-6f);
    for (int k = 0; k < 3; ++k) {  // each corner keeps its own vertex's normal
      float4 p = k == 0 ? t.v0 : (k == 1 ? t.v1 : t.v2);
      float4 n = k == 0 ? a.n0 : (k == 1 ? a.n1 : a.n2);
      if (p.x == 1 && p.y == 1)
        EXPECT_NEAR(n.y, std::sqrt(0.5f), 1e-6f);
      else
        EXPECT_FLOAT_EQ(n.z, 1.0f);
    }
  }
}

TEST_F(SceneNff, ConesAreOpenSmoothAndCloseToTheirAnalyticArea) {
  Scene s = load("c\n0 0 0 1\n0 0 2 0.5\nc\n5 0 0 1\n5 3 0 0\n");
  ASSERT_EQ(s.triangles.size(), 64u + 32u);  // a frustum: 2 triangles per segment; a pointed cone: 1
  float frustum = 0.0f, cone = 0.0f;
  for (const Triangle& t : s.triangles) (t.v0.x < 2.5f ? frustum : cone) += area(t);
  float pi = float(M_PI);
  EXPECT_NEAR(frustum, pi * 1.5f * std::sqrt(4.0f + 0.25f), 0.01f * frustum);
  EXPECT_NEAR(cone, pi * 1.0f * std::sqrt(9.0f + 1.0f), 0.01f * cone);
  for (const Triangle& t : s.triangles) {
    EXPECT_EQ(t.shading, SHADING_PHONG);
    const TriangleAttributes& a = s.triangle_attributes[t.attributes];
    glm::vec3 face = glm::cross(vec(t.v1) - vec(t.v0), vec(t.v2) - vec(t.v0));
    for (float4 n : {a.n0, a.n1, a.n2}) {
      EXPECT_NEAR(glm::length(vec(n)), 1.0f, 1e-5f);
      EXPECT_GT(glm::dot(vec(n), glm::normalize(face)), 0.95f) << "vertex normals agree with the outward faces";
    }
  }
  // The frustum's normals lean toward the narrow end by the slope's angle.
  const TriangleAttributes& a = s.triangle_attributes[s.triangles[0].attributes];
  EXPECT_NEAR(a.n0.z, 0.5f / std::sqrt(4.25f), 1e-5f);
}

TEST_F(SceneNff, ThePrimitivesTakeTheCurrentFill) {
  Scene s = load("f 1 0 0 1 0 1 0 1\ns 0 0 0 1\nf 0 1 0 1 0 1 0 1\np 3\n0 0 0\n1 0 0\n0 1 0\n");
  ASSERT_EQ(s.materials.size(), 2u);
  EXPECT_EQ(s.spheres[0].material, 0u);
  EXPECT_EQ(s.triangles[0].material, 1u);
  EXPECT_EQ(s.material_names[1], "scene.nff:3");
}

TEST_F(SceneNff, RejectsMalformedInputWithFileAndLine) {
  expect_error("s 0 0 0 1\nx 1 2 3\n", "2", "unknown entity 'x'");
  expect_error("s 0 0 0", "1", "the file ends early: expected the sphere's radius");
  expect_error("s 1 2 three 4\n", "1", "expected the sphere's centre (z), found 'three'");
  expect_error("s 1 2 3 nan\n", "1", "must be a finite number");
  expect_error("p 4\n0 0 0\n1 0 0\n1 1 0\ns 0 0 0 1\n", "5",
               "expected vertex 4 of the polygon on line 1 (x), found 's'");
  expect_error("p 2\n0 0 0\n1 0 0\n", "1", "vertex count must be from 3");
  expect_error("p 3.5\n", "1", "expected the polygon's vertex count (an integer), found '3.5'");
  expect_error("p 3\n0 0 0\n1 1 1\n2 2 2\n", "1", "the polygon has no area");
  expect_error("pp 3\n0 0 0 0 0 1\n1 0 0 0 0 0\n0 1 0 0 0 1\n", "3",
               "the normal of vertex 2 of the patch on line 1 is zero");
  expect_error("c\n0 0 0 1\n0 0 0 1\n", "1", "base and apex coincide");
  expect_error("s 0 0 0 0\n", "1", "radius must not be 0");
  expect_error("f 1 1 1 0.5 0.5 10 0.5 0\n", "1", "needs an index of refraction");
  expect_error("f 1 -1 1 0.5 0.5 10 0 0\n", "1", "must not be negative");
  expect_error("v\nfrom 0 0 5\nlook 0 0 0\n", "3", "expected 'at' in the viewpoint, found 'look'");
  expect_error("v\nfrom 0 0 5\nat 0 0 0\nup 0 1 0\nangle 200\nhither 1\nresolution 8 8\n", "1",
               "view angle must be between");
  expect_error("v\nfrom 0 0 5\nat 0 0 0\nup 0 0 1\nangle 45\nhither 1\nresolution 8 8\n", "1", "not parallel");
  expect_error("v\nfrom 0 0 5\nat 0 0 0\nup 0 1 0\nangle 45\nhither 1\nresolution 8 0\n", "7",
               "y resolution must be from 1");
  expect_error(std::string(kView) + kView, "8", "a second viewpoint");
  test::expect_input_error([&] { load_scene(dir_.path("missing.nff")); }, {"missing.nff", "cannot open"});
}

TEST_F(SceneNff, TheShippedSpdTeapot) {
  Scene s = load_scene(std::string(RAYTREE_SCENES) + "/spd_teapot.nff");
  EXPECT_EQ(s.triangles.size(), 2328u);  // 2256 patches and 36 checkerboard squares
  EXPECT_EQ(s.triangle_attributes.size(), 2256u);
  EXPECT_EQ(s.lights.size(), 2u);
  EXPECT_EQ(s.materials.size(), 3u);
  EXPECT_EQ(s.camera.width, 512);
  std::ostringstream warnings;
  EXPECT_EQ(drop_invalid_primitives(s, warnings), 0u) << warnings.str();
}

// Found by fuzzing (tests/fuzz/fuzz_nff): ear clipping is cubic in the vertex count of a self-intersecting polygon,
// so a 40 KB file of one 3000-vertex polygon of random points took minutes. Past a fixed budget the rest of the
// ring is now a fan: the polygon still gives n - 2 triangles, at once.
TEST_F(SceneNff, LargeSelfIntersectingPolygonsLoadQuickly) {
  const int n = 3000;
  std::string text = "p " + std::to_string(n) + "\n";
  uint32_t state = 1;
  auto next = [&] { return float((state = state * 1664525u + 1013904223u) >> 8) / float(1 << 24); };
  for (int i = 0; i < n; ++i) text += std::to_string(next()) + " " + std::to_string(next()) + " 0\n";
  auto t0 = std::chrono::steady_clock::now();
  Scene s = load(text);
  double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_LT(seconds, 20.0);  // under a second unloaded, also under a sanitizer; minutes before the budget
  EXPECT_GT(s.triangles.size(), 0u);
  EXPECT_LE(s.triangles.size(), size_t(n - 2));
}

}  // namespace
}  // namespace raytree
