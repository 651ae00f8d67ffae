// default_camera_test.cpp: the default camera and headlight (host/scene/scene.cpp, README.md "Default camera and
// light"): the whole bounding box in view, tightly, for any aspect ratio and any scale; the headlight shining
// along the camera's view from above and to the right.
#include <gtest/gtest.h>

#include "embree/render_embree.h"
#include "kernels/camera.h"
#include "test_util.h"

namespace raytree {
namespace {

// A box of 12 triangles between lo and hi.
Scene box_scene(glm::vec3 lo, glm::vec3 hi) {
  Scene s;
  s.path = "box";
  uint m = default_material_index(s);
  s.object_names.push_back("box");
  auto corner = [&](int i) {
    return to_float4(glm::vec3(i & 1 ? hi.x : lo.x, i & 2 ? hi.y : lo.y, i & 4 ? hi.z : lo.z));
  };
  const int quads[6][4] = {{0, 1, 3, 2}, {4, 6, 7, 5}, {0, 4, 5, 1}, {2, 3, 7, 6}, {0, 2, 6, 4}, {1, 5, 7, 3}};
  for (const auto& q : quads) {
    s.triangles.push_back(make_triangle(corner(q[0]), corner(q[1]), corner(q[2]), m, 0));
    s.triangles.push_back(make_triangle(corner(q[0]), corner(q[2]), corner(q[3]), m, 0));
  }
  return s;
}

// Where p lands in the image of cam, in pixels (x right, y down, from the top-left corner).
glm::vec2 project(const Camera& cam, glm::vec3 p) {
  glm::vec3 du = to_vec3(cam.du), dv = to_vec3(cam.dv), corner = to_vec3(cam.corner);
  glm::vec3 w = glm::normalize(glm::cross(du, dv));  // du is along u, dv along -v, and u x (-v) = w
  glm::vec3 d = p - to_vec3(cam.origin);
  EXPECT_GT(glm::dot(d, w), 0.0f) << "behind the camera";
  glm::vec3 q = d / glm::dot(d, w) - corner;  // on the image plane at distance 1 (corner . w = 1)
  return {glm::dot(q, du) / glm::dot(du, du), glm::dot(q, dv) / glm::dot(dv, dv)};
}

// The largest distance of a box corner from the image centre, as a share of the half width or height.
float widest_corner(const Camera& cam, glm::vec3 lo, glm::vec3 hi) {
  float widest = 0.0f;
  for (int i = 0; i < 8; ++i) {
    glm::vec3 c(i & 1 ? hi.x : lo.x, i & 2 ? hi.y : lo.y, i & 4 ? hi.z : lo.z);
    glm::vec2 px = project(cam, c);
    widest = std::max({widest, std::fabs(px.x - 0.5f * cam.width) / (0.5f * cam.width),
                       std::fabs(px.y - 0.5f * cam.height) / (0.5f * cam.height)});
  }
  return widest;
}

struct Box {
  glm::vec3 lo, hi;
};

// The dragon's size (0.2 units), Sponza's (tens of units), a flat plate and a long rod.
const Box kBoxes[] = {{{-0.1f, 0.05f, -0.04f}, {0.1f, 0.19f, 0.05f}},
                      {{-19.0f, -1.0f, -12.0f}, {18.0f, 16.0f, 11.0f}},
                      {{1000.0f, 1000.0f, 0.0f}, {1003.0f, 1001.0f, 0.0f}},
                      {{-0.5f, -0.5f, -30.0f}, {0.5f, 0.5f, 30.0f}}};
const std::pair<int, int> kSizes[] = {{640, 480}, {48, 128}, {128, 16}, {100, 100}};

TEST(DefaultCamera, FramesTheWholeBoxTightlyForAnyAspectAndScale) {
  for (const Box& b : kBoxes) {
    Scene s = box_scene(b.lo, b.hi);
    add_default_camera_and_light(s);
    EXPECT_EQ(s.camera.look_at, 0.5f * (b.lo + b.hi));
    for (auto [w, h] : kSizes) {
      Camera cam = make_camera(s.camera, w, h);
      float widest = widest_corner(cam, b.lo, b.hi);
      EXPECT_LT(widest, 1.0f) << "a corner outside the " << w << "x" << h << " image of box " << b.hi.x - b.lo.x;
      EXPECT_GT(widest, 0.9f) << "the " << w << "x" << h << " image of box " << b.hi.x - b.lo.x << " is loose";
    }
  }
}

TEST(DefaultCamera, PositionIsTheFramingPositionForTheScenesOwnSize) {
  Scene s = box_scene({0, 0, 0}, {2, 1, 1});
  add_default_camera(s);
  Camera cam = make_camera(s.camera, s.camera.width, s.camera.height);
  EXPECT_EQ(to_vec3(cam.origin), s.camera.position);
  EXPECT_EQ(s.camera.position.x, 1.0f);
  EXPECT_EQ(s.camera.position.y, 0.5f);
  EXPECT_GT(s.camera.position.z, 1.0f);
}

TEST(DefaultCamera, AFixedCameraIsNotMoved) {
  CameraSpec spec;  // frame_half_extent zero: a scene's own camera
  EXPECT_EQ(to_vec3(make_camera(spec, 64, 48).origin), spec.position);
  EXPECT_EQ(to_vec3(make_camera(spec, 16, 128).origin), spec.position);
}

TEST(DefaultCamera, TheHeadlightShinesAlongTheViewFromAboveRight) {
  Scene s = box_scene({0, 0, 0}, {1, 1, 1});
  s.camera.position = {-5, 0.5f, 0.5f};  // a file's camera looking down +x
  s.camera.look_at = {0.5f, 0.5f, 0.5f};
  add_headlight(s);
  ASSERT_EQ(s.lights.size(), 1u);
  const Light& l = s.lights[0];
  EXPECT_EQ(l.type, LIGHT_DIRECTIONAL);
  glm::vec3 d = to_vec3(l.direction), forward(1, 0, 0), right(0, 0, 1), up(0, 1, 0);
  EXPECT_NEAR(glm::length(d), 1.0f, 1e-6f);
  EXPECT_NEAR(glm::dot(d, forward), 1.0f / std::sqrt(1.25f), 1e-6f);  // about 27 degrees off the view
  EXPECT_LT(glm::dot(d, right), 0.0f);                                // travelling left: it comes from the right
  EXPECT_LT(glm::dot(d, up), 0.0f);                                   // travelling down: it comes from above
}

// Rendered at two aspect ratios, the box fills the middle and leaves the border rows and columns empty.
TEST(DefaultCamera, RendersTheBoxInsideTheImage) {
  for (const Box& b : {kBoxes[0], kBoxes[1]}) {
    Scene s = box_scene(b.lo, b.hi);
    add_default_camera_and_light(s);
    for (auto [w, h] : {std::pair{96, 32}, std::pair{24, 72}}) {
      RenderOptions o;
      o.width = w, o.height = h;
      Image img = render_embree(s, o);
      float border = 0.0f;
      for (int x = 0; x < w; ++x) border = std::max({border, img.at(x, 0)[0], img.at(x, h - 1)[0]});
      for (int y = 0; y < h; ++y) border = std::max({border, img.at(0, y)[0], img.at(w - 1, y)[0]});
      EXPECT_EQ(border, 0.0f) << w << "x" << h;
      EXPECT_GT(img.at(w / 2, h / 2)[0], 0.1f) << w << "x" << h;
    }
  }
}

}  // namespace
}  // namespace raytree
