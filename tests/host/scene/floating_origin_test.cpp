// floating_origin_test.cpp: the working frame of host/scene/floating_origin.h. Every loader stores a scene far from the
// origin as it stores the same scene at the origin (JSON spheres, planes, lights, camera, mesh transforms, OBJ vertices
// and SDF rows; NFF polygons, spheres and lights; PLY float64 vertices; glTF node translations); the origin is chosen
// as stated (0 for every shipped scene, so their images do not move); checkers keep their world cells; ray files move
// in double; the --stats line warns where one float frame cannot hold a scene's detail; loader warnings print once.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "offset_scenes.h"
#include "scene/floating_origin.h"
#include "scene/ray_file.h"
#include "scene/scene_loaders.h"
#include "test_util.h"

namespace raytree {
namespace {

glm::dvec3 dv(float4 v) { return glm::dvec3(v.x, v.y, v.z); }

// One float step at |x|.
double step(double x) {
  float f = float(std::fabs(x));
  return double(std::nextafter(f, INFINITY)) - double(f);
}

// Half an ulp of double at |x|: how finely the scene file (17 digits) holds a coordinate there.
double input_rounding(double x) { return 0.5 * (std::nextafter(std::fabs(x), INFINITY) - std::fabs(x)); }

// Expects a stored position of the far scene to be the origin scene's, moved by `shift` (offset - working origin):
// within a float step of each, and the input's own rounding at the offset.
void expect_moved(glm::dvec3 far, glm::dvec3 near, glm::dvec3 shift, const glm::dvec3& offset,
                  const std::string& what) {
  for (int i = 0; i < 3; ++i)
    EXPECT_NEAR(far[i], near[i] + shift[i], step(far[i]) + step(near[i] + shift[i]) + input_rounding(offset[i]))
        << what << " axis " << i;
}

// Everything the loaders store in world coordinates, compared between a scene at the origin and the same at `offset`.
void expect_same_frame_geometry(const Scene& s0, const Scene& s, const glm::dvec3& offset) {
  ASSERT_EQ(s0.origin, glm::dvec3(0.0));
  ASSERT_NE(s.origin, glm::dvec3(0.0));
  glm::dvec3 shift = offset - s.origin;
  ASSERT_EQ(s.triangles.size(), s0.triangles.size());
  for (size_t i = 0; i < s.triangles.size(); ++i) {
    expect_moved(dv(s.triangles[i].v0), dv(s0.triangles[i].v0), shift, offset, "triangle v0 " + std::to_string(i));
    expect_moved(dv(s.triangles[i].v2), dv(s0.triangles[i].v2), shift, offset, "triangle v2 " + std::to_string(i));
  }
  ASSERT_EQ(s.spheres.size(), s0.spheres.size());
  for (size_t i = 0; i < s.spheres.size(); ++i) {
    expect_moved(dv(s.spheres[i].center_radius), dv(s0.spheres[i].center_radius), shift, offset, "sphere");
    EXPECT_EQ(s.spheres[i].center_radius.w, s0.spheres[i].center_radius.w);
  }
  ASSERT_EQ(s.planes.size(), s0.planes.size());
  for (size_t i = 0; i < s.planes.size(); ++i) {
    double d0 = double(s0.planes[i].normal_d.w) + glm::dot(dv(s0.planes[i].normal_d), shift);
    EXPECT_NEAR(s.planes[i].normal_d.w, d0, 2.0 * step(d0) + input_rounding(glm::length(offset))) << "plane d";
  }
  ASSERT_EQ(s.lights.size(), s0.lights.size());
  for (size_t i = 0; i < s.lights.size(); ++i)
    expect_moved(dv(s.lights[i].position), dv(s0.lights[i].position), shift, offset, "light");
  expect_moved(glm::dvec3(s.camera.position), glm::dvec3(s0.camera.position), shift, offset, "camera position");
  expect_moved(glm::dvec3(s.camera.look_at), glm::dvec3(s0.camera.look_at), shift, offset, "camera look_at");
  ASSERT_EQ(s.sdf_nodes.size(), s0.sdf_nodes.size());
  for (size_t i = 0; i < s.sdf_nodes.size(); ++i) {
    if (s.sdf_nodes[i].op >= SDF_UNION) continue;
    // The frame point of a primitive is row . p + w: moving p by shift moves w by -row . shift.
    const float4* r0[3] = {&s0.sdf_nodes[i].row0, &s0.sdf_nodes[i].row1, &s0.sdf_nodes[i].row2};
    const float4* r[3] = {&s.sdf_nodes[i].row0, &s.sdf_nodes[i].row1, &s.sdf_nodes[i].row2};
    for (int k = 0; k < 3; ++k) {
      double w0 = double(r0[k]->w) - glm::dot(dv(*r0[k]), shift);
      EXPECT_NEAR(r[k]->w, w0, 2.0 * step(w0) + 4.0 * input_rounding(glm::length(offset)))
          << "sdf node " << i << " row " << k;
    }
  }
  for (size_t i = 0; i < s.sdf_objects.size(); ++i)
    expect_moved(dv(s.sdf_objects[i].lo), dv(s0.sdf_objects[i].lo), shift, offset, "sdf bounds");
}

TEST(FloatingOrigin, EveryLoaderStoresAFarSceneAsTheSceneAtTheOrigin) {
  test::TempDir dir("frame");
  for (const std::string& kind : offset_scenes::kinds()) {
    Scene s0 = load_scene(offset_scenes::write_scene(dir.path(""), kind, glm::dvec3(0.0), 32, 32));
    for (glm::dvec3 offset : {glm::dvec3(1e5, 0, 0), glm::dvec3(-3e6, 1e7, 2.5e4), glm::dvec3(1e9, 1e9, 1e9)}) {
      SCOPED_TRACE(kind + " at " + std::to_string(offset.x) + ", " + std::to_string(offset.y));
      Scene s = load_scene(offset_scenes::write_scene(dir.path(""), kind, offset, 32, 32));
      expect_same_frame_geometry(s0, s, offset);
    }
  }
}

TEST(FloatingOrigin, PlyFloat64AndGltfNodeTranslationsKeepTheirPrecision) {
  test::TempDir dir("frame-formats");
  // A PLY with float64 vertices 1e7 away: 0.001 apart, which float32 at 1e7 (a step of 1) could not hold.
  dir.write("far.ply",
            "ply\nformat ascii 1.0\nelement vertex 3\nproperty double x\nproperty double y\nproperty double z\n"
            "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
            "10000000.25 0 0\n10000000.251 0 0\n10000000.25 0.001 0\n3 0 1 2\n");
  Scene ply = load_scene(dir.path("far.ply"));
  ASSERT_EQ(ply.triangles.size(), 1u);
  glm::dvec3 a = to_world(ply.origin, to_vec3(ply.triangles[0].v0)),
             b = to_world(ply.origin, to_vec3(ply.triangles[0].v1));
  EXPECT_NEAR(a.x, 10000000.25, 1e-9);
  EXPECT_NEAR(b.x - a.x, 0.001, 1e-9);
  // A glTF node translated by 1e7 + 0.3 (a double in the file) holding a unit triangle (float32 vertices).
  const float pos[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  std::string bytes(reinterpret_cast<const char*>(pos), sizeof pos);
  dir.write("tri.bin", bytes);
  dir.write("far.gltf", R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}],
    "nodes": [{"mesh": 0, "translation": [10000000.3, 0, -10000000.7]}],
    "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}],
    "buffers": [{"byteLength": 36, "uri": "tri.bin"}],
    "bufferViews": [{"buffer": 0, "byteLength": 36}],
    "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
                   "min": [0, 0, 0], "max": [1, 1, 0]}]})");
  Scene gltf = load_scene(dir.path("far.gltf"));
  ASSERT_EQ(gltf.triangles.size(), 1u);
  glm::dvec3 g = to_world(gltf.origin, to_vec3(gltf.triangles[0].v1));
  EXPECT_NEAR(g.x, 10000001.3, 1e-6);
  EXPECT_NEAR(g.z, -10000000.7, 1e-6);
  EXPECT_NEAR(glm::length(to_world(gltf.origin, gltf.camera.look_at) - glm::dvec3(10000000.8, 0.5, -10000000.7)), 0.0,
              1e-5);  // the default camera frames the triangle's centre
}

TEST(FloatingOrigin, ShippedScenesStayAtTheOrigin) {
  // Their images are those they always were: the working origin of a scene around the origin is 0.
  for (const std::string& f : test::scene_files()) EXPECT_EQ(load_scene(f).origin, glm::dvec3(0.0)) << f;
}

TEST(FloatingOrigin, TheOriginIsTheRoundedCentreOfAFarScene) {
  Scene s;
  s.path = "far";
  test::add_sphere(s, {0, 0, 0}, 1.0f, 0);
  s.spheres[0].center_radius = make_float4(100003.0f, 3.0f, -7.5f, 1.0f);  // h = 1: x far, y and z around 0
  glm::dvec3 o = choose_working_origin(s);
  EXPECT_EQ(o, glm::dvec3(100003.0, 0.0, 0.0));  // a multiple of 1, the largest power of two not above h
  s.spheres[0].center_radius = make_float4(100003.0f, 3.0f, -7.5f, 3.0f);  // h = 3: the grid is 2
  EXPECT_EQ(choose_working_origin(s), glm::dvec3(100004.0, 0.0, 0.0));
  s.spheres[0].center_radius = make_float4(40.0f, 0.0f, 0.0f, 3.0f);  // within 16 h: stays
  EXPECT_EQ(choose_working_origin(s), glm::dvec3(0.0));
  Scene planes;  // no bounded primitive: the camera and its look_at place it
  planes.camera.position = {0, 1e6f, 5};
  planes.camera.look_at = {0, 1e6f, 0};
  EXPECT_EQ(choose_working_origin(planes), glm::dvec3(0.0, 1e6, 0.0));
}

TEST(FloatingOrigin, CheckersKeepTheirWorldCells) {
  Scene s;
  Material m = default_material();
  m.pattern = PATTERN_CHECKER;
  m.pattern_scale = 0.3f;
  s.materials.push_back(m);
  s.origin = glm::dvec3(1000.0, -0.45, 0.0);
  set_checker_phases(s);
  const Material& c = s.materials[0];
  double cell = double(0.3f);                                          // the kernel's cell, in float
  EXPECT_NEAR(c.color.w, std::fmod(1000.0, 2.0 * cell) / cell, 1e-6);  // 1666 pairs of cells and 1.33 cells more
  EXPECT_NEAR(c.color2.w, 0.5, 1e-6);                                  // -0.45 is half a cell past -0.6
  EXPECT_EQ(c.emission.w, 0.0f);
}

TEST(FloatingOrigin, RayFilesMoveInDouble) {
  test::TempDir dir("frame-rays");
  glm::dvec3 origin(1e7, 0, -1e7);
  std::vector<Ray> text = read_rays(dir.write("r.txt", "10000000.1 2 -10000000.05 0 0 -1 0.5 9\n"), origin);
  ASSERT_EQ(text.size(), 1u);
  EXPECT_NEAR(text[0].org.x, 0.1f, 1e-8f);  // float32 at 1e7 would have kept 10000000
  EXPECT_NEAR(text[0].org.z, -0.05f, 1e-8f);
  EXPECT_EQ(text[0].org.w, 0.5f);
  EXPECT_EQ(text[0].dir.z, -1.0f);
  EXPECT_EQ(text[0].dir.w, 9.0f);
  // .bin rays are float32: they arrive rounded at their world position, then move exactly.
  float v[8] = {100000.0078125f, 0, 0, 1, 0, 0, 0, INFINITY};
  std::string bytes(reinterpret_cast<const char*>(v), sizeof v);
  std::vector<Ray> bin = read_rays(dir.write("r.bin", bytes), glm::dvec3(1e5, 0, 0));
  EXPECT_EQ(bin[0].org.x, 0.0078125f);
  std::vector<Ray> at_zero = read_rays(dir.path("r.bin"));
  EXPECT_EQ(at_zero[0].org.x, 100000.0078125f);
}

TEST(FloatingOrigin, StatsWarnWhereOneFloatFrameCannotHoldTheDetail) {
  Scene fine;  // 1e-3 spheres spread over 1e6: detail float cannot hold in one frame
  fine.path = "survey";
  for (int i = 0; i < 11; ++i) test::add_sphere(fine, {float(i) * 1e5f, 0, 0}, 5e-4f, 0);
  std::string lines = describe_frame(fine);
  EXPECT_NE(lines.find("working origin: 0 0 0"), std::string::npos) << lines;
  EXPECT_NE(lines.find("warning: survey"), std::string::npos) << lines;
  FramePrecision f = frame_precision(fine);
  EXPECT_NEAR(f.extent, 1e6 + 1e-3, 1e-6);
  EXPECT_DOUBLE_EQ(f.step, 0.0625);  // float's step at 1e6
  EXPECT_LT(f.steps, 1.0);
  for (const std::string& file : test::scene_files())
    EXPECT_EQ(describe_frame(load_scene(file)).find("warning"), std::string::npos) << file;
}

TEST(FloatingOrigin, LoaderWarningsPrintOnce) {
  test::TempDir dir("frame-warn");
  dir.write("far.obj", "mtllib missing.mtl\nv 100000 0 0\nv 100001 0 0\nv 100000 1 0\nf 1 2 3\n");
  testing::internal::CaptureStderr();
  Scene s = load_scene(dir.path("far.obj"));  // read twice: at 0 to place it, then in its frame
  std::string err = testing::internal::GetCapturedStderr();
  EXPECT_NE(s.origin, glm::dvec3(0.0));
  size_t first = err.find("missing.mtl");
  ASSERT_NE(first, std::string::npos) << err;
  EXPECT_EQ(err.find("missing.mtl", first + 1), std::string::npos) << err;
}

}  // namespace
}  // namespace raytree
