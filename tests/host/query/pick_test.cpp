// pick_test.cpp: raytree pick on a small named scene (two spheres over a floor): the known object, primitive and
// material at known pixels, the hit point, distance and normal, misses on the background, on both backends; the
// text and JSON output; pixels outside the image and bad pixel files.
#include <gtest/gtest.h>

#include <glm/gtc/matrix_inverse.hpp>
#include <nlohmann/json.hpp>

#include "kernels/camera.h"
#include "query/pick.h"
#include "test_util.h"

namespace raytree {
namespace {

const char* kScene = R"({
  "version": 1,
  "camera": {"position": [0, 0, 5], "look_at": [0, 0, 0], "fov": 60, "width": 65, "height": 49},
  "materials": {"red": {"color": [1, 0, 0]}, "blue": {"color": [0, 0, 1]}, "grey": {"color": [0.5, 0.5, 0.5]}},
  "lights": [{"type": "point", "position": [0, 5, 5], "intensity": [1, 1, 1]}],
  "objects": [
    {"type": "sphere", "name": "left ball", "center": [-1.2, 0, 0], "radius": 1, "material": "red"},
    {"type": "sphere", "name": "right ball", "center": [1.2, 0, 0], "radius": 1, "material": "blue"},
    {"type": "plane", "name": "floor", "point": [0, -1, 0], "normal": [0, 1, 0], "material": "grey"}
  ]
})";

struct PickScene : ::testing::Test {
  test::TempDir dir{"pick"};
  Scene scene = load_scene(dir.write("picks.json", kScene));
  Camera cam = make_camera(scene.camera, 65, 49);

  // The pixel whose centre ray passes closest to world point p: solve corner + x du + y dv = s (p - origin).
  PixelCoord pixel_of(glm::vec3 p) const {
    glm::vec3 d = p - to_vec3(cam.origin);
    glm::mat3 m(to_vec3(cam.du), to_vec3(cam.dv), -d);
    glm::vec3 xys = glm::inverse(m) * -to_vec3(cam.corner);
    return PixelCoord{(long long)std::floor(xys.x), (long long)std::floor(xys.y)};
  }
  uint material(const std::string& name) const {
    auto it = std::find(scene.material_names.begin(), scene.material_names.end(), name);
    return uint(it - scene.material_names.begin());
  }
};

TEST_F(PickScene, KnownObjectsAtKnownPixels) {
  PixelCoord left = pixel_of({-1.2f, 0, 0}), right = pixel_of({1.2f, 0, 0}), floor = pixel_of({0, -1, -3});
  PixelCoord centre{32, 24}, sky{5, 0};  // the centre ray passes between the balls, parallel to the floor
  for (const char* backend : {"opencl", "embree"}) {
    PickOptions o;
    o.backend = backend;
    std::vector<Pick> p = pick_pixels(scene, {left, right, floor, centre, sky}, o);
    ASSERT_EQ(p.size(), 5u);
    EXPECT_EQ(p[0].hit.object, 0u) << backend;
    EXPECT_EQ(object_name(scene, p[0].hit.object), "left ball");
    EXPECT_EQ(p[0].hit.prim, prim_ref(PRIM_SPHERE, 0u));
    EXPECT_EQ(p[0].hit.material, material("red"));
    EXPECT_EQ(p[1].hit.object, 1u) << backend;
    EXPECT_EQ(p[1].hit.prim, prim_ref(PRIM_SPHERE, 1u));
    EXPECT_EQ(p[1].hit.material, material("blue"));
    EXPECT_EQ(p[2].hit.object, 2u) << backend;
    EXPECT_EQ(p[2].hit.prim, prim_ref(PRIM_PLANE, 0u));
    EXPECT_EQ(p[2].hit.material, material("grey"));
    EXPECT_EQ(p[3].hit.prim, PRIM_NONE) << backend;
    EXPECT_EQ(p[4].hit.prim, PRIM_NONE) << backend;
    for (int k = 0; k < 2; ++k) {  // on the ball: |p - c| = r, n = (p - c) / r facing the camera, distance |p - eye|
      glm::vec3 c(k == 0 ? -1.2f : 1.2f, 0, 0), pos = to_vec3(p[k].hit.position), n = to_vec3(p[k].hit.normal);
      EXPECT_NEAR(glm::length(pos - c), 1.0f, 1e-5f);
      EXPECT_NEAR(glm::length(n - (pos - c)), 0.0f, 1e-5f);
      EXPECT_GT(n.z, 0.9f);
      EXPECT_NEAR(p[k].hit.position.w, glm::length(pos - glm::vec3(0, 0, 5)), 1e-5f);
    }
    EXPECT_NEAR(p[2].hit.position.y, -1.0f, 1e-6f);
    EXPECT_EQ(to_vec3(p[2].hit.normal), glm::vec3(0, 1, 0));
  }
}

TEST_F(PickScene, TextAndJsonOutput) {
  PixelCoord left = pixel_of({-1.2f, 0, 0});
  std::vector<Pick> p = pick_pixels(scene, {left, {32, 24}}, PickOptions{});
  std::string text = format_picks(scene, p, false);
  std::string first = text.substr(0, text.find('\n'));
  EXPECT_EQ(first.rfind(std::to_string(left.x) + " " + std::to_string(left.y) +
                            ": object 0 \"left ball\", sphere 0, material " + std::to_string(material("red")) +
                            " \"red\", point ",
                        0),
            0u)
      << text;
  EXPECT_NE(first.find(", distance "), std::string::npos);
  EXPECT_NE(first.find(", normal "), std::string::npos);
  EXPECT_NE(text.find("\n32 24: miss\n"), std::string::npos) << text;

  nlohmann::json j = nlohmann::json::parse(format_picks(scene, p, true));
  ASSERT_TRUE(j.is_array());
  ASSERT_EQ(j.size(), 2u);
  EXPECT_EQ(j[0]["hit"], true);
  EXPECT_EQ(j[0]["x"], left.x);
  EXPECT_EQ(j[0]["object"]["name"], "left ball");
  EXPECT_EQ(j[0]["object"]["index"], 0);
  EXPECT_EQ(j[0]["primitive"]["kind"], "sphere");
  EXPECT_EQ(j[0]["primitive"]["index"], 0);
  EXPECT_EQ(j[0]["material"]["name"], "red");
  EXPECT_NEAR(j[0]["distance"].get<double>(), double(p[0].hit.position.w), 1e-6);
  EXPECT_EQ(j[0]["point"].size(), 3u);
  EXPECT_EQ(j[0]["normal"].size(), 3u);
  EXPECT_EQ(j[1], (nlohmann::json{{"x", 32}, {"y", 24}, {"hit", false}}));
}

TEST_F(PickScene, PixelsOutsideTheImageAndBadPixelFiles) {
  for (PixelCoord bad : {PixelCoord{65, 0}, PixelCoord{0, 49}, PixelCoord{-1, 3}})
    test::expect_input_error([&] { pick_pixels(scene, {bad}, PickOptions{}); }, {"outside the 65x49 image"});
  PickOptions big;
  big.width = 100, big.height = 80;
  EXPECT_EQ(pick_pixels(scene, {{99, 79}}, big).size(), 1u);  // --width/--height set the image

  EXPECT_EQ(read_pixels(dir.write("ok.txt", "# x y\n1 2\n\n  3 4  # the last\n")).size(), 2u);
  std::string bad = dir.write("bad.txt", "1 2\n3\n");
  test::expect_input_error([&] { read_pixels(bad); }, {"bad.txt:2", "expected 'X Y'"});
  std::string words = dir.write("words.txt", "1 2 3\n");
  test::expect_input_error([&] { read_pixels(words); }, {"words.txt:1"});
  test::expect_input_error([&] { read_pixels(dir.path("none.txt")); }, {"none.txt", "cannot open"});
}

// SDF objects are primitives like the others: kind "sdf", their object's name (scenes/sdf_csg.json at 64x48: the
// centre pixel sees the glass blob, sdf object 1).
TEST(Pick, SdfObjects) {
  Scene s = test::load_render_ready(std::string(RAYTREE_SCENES) + "/sdf_csg.json");
  PickOptions o;
  o.width = 64, o.height = 48;
  for (const char* backend : {"opencl", "embree"}) {
    o.backend = backend;
    std::vector<Pick> p = pick_pixels(s, {{32, 24}}, o);
    EXPECT_EQ(p[0].hit.prim, prim_ref(PRIM_SDF, 1u)) << backend;
    EXPECT_EQ(object_name(s, p[0].hit.object), "glass blob") << backend;
    EXPECT_NE(format_picks(s, p, false).find(", sdf 1, material "), std::string::npos) << backend;
  }
}

}  // namespace
}  // namespace raytree
