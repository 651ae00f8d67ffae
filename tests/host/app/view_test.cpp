// view_test.cpp: the parts of raytree view that need no window: camera moves (orbit keeps the distance to the
// pivot, pan and flight move eye and pivot together, dolly and zoom scale, the JSON block reads back as the same
// camera), the pass order and the accumulation of progressive refinement, the AOV display modes and the outline,
// and the terminal's half-block drawing.
#include <gtest/gtest.h>

#include <set>

#include "app/view/display.h"
#include "app/view/progressive.h"
#include "app/view/terminal_image.h"
#include "app/view/view_camera.h"
#include "kernels/camera.h"
#include "test_util.h"

namespace raytree {
namespace {

CameraSpec test_camera() {
  CameraSpec c;
  c.position = {0.0f, 1.6f, 6.5f};
  c.look_at = {0.3f, 1.0f, 0.0f};
  c.fov_deg = 40.0f;
  return c;
}

float distance(const CameraSpec& c) { return glm::length(c.position - c.look_at); }

TEST(ViewCamera, OrbitTurnsAroundThePivot) {
  CameraSpec c = test_camera();
  CameraSpec o = orbit(c, 0.7f, 0.3f);
  EXPECT_EQ(o.look_at, c.look_at);
  EXPECT_NEAR(distance(o), distance(c), 1e-5f * distance(c));
  EXPECT_GT(glm::length(o.position - c.position), 0.5f);
  // Yaw alone keeps the height above the pivot; a positive pitch raises the eye.
  CameraSpec y = orbit(c, 1.0f, 0.0f);
  EXPECT_NEAR(y.position.y, c.position.y, 1e-5f);
  EXPECT_GT(orbit(c, 0.0f, 0.2f).position.y, c.position.y);
  // A full turn comes back.
  CameraSpec back = c;
  for (int i = 0; i < 8; ++i) back = orbit(back, 3.14159265f / 4.0f, 0.0f);
  EXPECT_NEAR(glm::length(back.position - c.position), 0.0f, 1e-4f);
  // The pitch stops short of the up axis, so the camera stays valid.
  CameraSpec top = orbit(c, 0.0f, 10.0f);
  glm::vec3 dir = glm::normalize(top.position - top.look_at);
  EXPECT_NEAR(std::acos(glm::dot(dir, glm::vec3(0, 1, 0))), glm::radians(1.0f), 1e-4f);
}

TEST(ViewCamera, PanAndFlyMoveEyeAndPivotTogether) {
  CameraSpec c = test_camera();
  for (const CameraSpec& m : {pan(c, 0.4f, -0.3f), fly(c, 0.5f, 0.2f, 0.1f)}) {
    glm::vec3 d = m.position - c.position;
    EXPECT_NEAR(glm::length(d - (m.look_at - c.look_at)), 0.0f, 1e-5f);
    EXPECT_NEAR(distance(m), distance(c), 1e-5f);
  }
  // Pan moves across the view; flying forward moves along it.
  glm::vec3 w = glm::normalize(c.look_at - c.position);
  EXPECT_NEAR(glm::dot(pan(c, 0.4f, -0.3f).position - c.position, w), 0.0f, 1e-5f);
  EXPECT_NEAR(glm::dot(fly(c, 0.5f, 0, 0).position - c.position, w), 0.5f, 1e-5f);
  EXPECT_NEAR(fly(c, 0, 0, 0.25f).position.y - c.position.y, 0.25f, 1e-6f);
}

TEST(ViewCamera, DollyAndZoomScale) {
  CameraSpec c = test_camera();
  EXPECT_NEAR(distance(dolly(c, 0.5f)), 0.5f * distance(c), 1e-5f);
  EXPECT_EQ(dolly(c, 0.5f).look_at, c.look_at);
  EXPECT_GT(distance(dolly(c, 0.0f)), 0.0f);  // never onto the pivot
  float t = std::tan(glm::radians(c.fov_deg) * 0.5f);
  EXPECT_NEAR(std::tan(glm::radians(zoom(c, 0.5f).fov_deg) * 0.5f), 0.5f * t, 1e-5f);
  EXPECT_EQ(zoom(c, 1e6f).fov_deg, 170.0f);
  // One pixel at the pivot: the image's height spans 2 d tan(fov / 2).
  EXPECT_NEAR(pixel_size_at_pivot(c, 100) * 100.0f, 2.0f * distance(c) * t, 1e-5f);
}

TEST(ViewCamera, TheDefaultCameraBecomesExplicit) {
  Scene s = test::load_render_ready(std::string(RAYTREE_SCENES) + "/teapot.obj");
  ASSERT_NE(s.camera.frame_half_extent, glm::vec3(0.0f));
  CameraSpec e = explicit_camera(s.camera, 64, 48);
  EXPECT_EQ(e.frame_half_extent, glm::vec3(0.0f));
  Camera a = make_camera(s.camera, 64, 48), b = make_camera(e, 64, 48);
  EXPECT_EQ(a.origin.x, b.origin.x);
  EXPECT_EQ(a.origin.y, b.origin.y);
  EXPECT_EQ(a.origin.z, b.origin.z);
  EXPECT_NEAR(glm::length(glm::vec3(a.corner.x - b.corner.x, a.corner.y - b.corner.y, a.corner.z - b.corner.z)), 0.0f,
              1e-6f);
}

TEST(ViewCamera, TheJsonBlockReadsBackAsTheSameCamera) {
  CameraSpec c = orbit(dolly(test_camera(), 0.77f), 0.4f, -0.2f);
  c.fov_deg = 33.3f;
  std::string block = camera_json(c, 160, 120);
  EXPECT_EQ(block.rfind("\"camera\": {", 0), 0u) << block;
  test::TempDir dir("view-camera");
  std::string path = dir.write("scene.json", "{\"format\": \"raytree-scene\", \"version\": 1, " + block +
                                                 ", \"objects\": [{\"type\": \"sphere\", \"center\": [0, 0, 0], "
                                                 "\"radius\": 1}]}");
  Scene s = load_scene(path);
  EXPECT_EQ(s.camera.position, c.position);
  EXPECT_EQ(s.camera.look_at, c.look_at);
  EXPECT_EQ(s.camera.up, c.up);
  EXPECT_EQ(s.camera.fov_deg, c.fov_deg);
  EXPECT_EQ(s.camera.width, 160);
  EXPECT_EQ(s.camera.height, 120);
}

// A scene far from the world origin is stored in a working frame (Scene::origin): its block is printed in world
// coordinates, and reads back into the same scene as the same camera.
TEST(ViewCamera, AMovedScenesBlockIsInWorldCoordinates) {
  test::TempDir dir("view-camera-far");
  auto scene_with = [&](const std::string& name, const std::string& camera) {
    return dir.write(name, "{\"format\": \"raytree-scene\", \"version\": 1, " + camera +
                               ", \"objects\": [{\"type\": \"sphere\", \"center\": [1000000.25, -3000000, 7], "
                               "\"radius\": 1}]}");
  };
  Scene far = load_scene(scene_with("far.json",
                                    "\"camera\": {\"position\": [1000000.5, -3000000.125, 12], "
                                    "\"look_at\": [1000000.25, -3000000, 7], \"up\": [0, 1, 0], "
                                    "\"fov\": 40, \"width\": 64, \"height\": 48}"));
  ASSERT_NE(far.origin, glm::dvec3(0.0));
  CameraSpec c = orbit(far.camera, 0.3f, 0.1f);
  std::string block = camera_json(c, 64, 48, far.origin);
  EXPECT_NE(block.find("[1000000"), std::string::npos) << block;
  Scene back = load_scene(scene_with("back.json", block));
  EXPECT_EQ(back.origin, far.origin);
  EXPECT_EQ(back.camera.position, c.position);
  EXPECT_EQ(back.camera.look_at, c.look_at);
  EXPECT_EQ(back.camera.up, c.up);
}

TEST(Progressive, OrderStartsAtTheGBufferSampleAndTakesEachOnce) {
  for (int spp : {1, 4, 9, 16, 25, 256}) {
    std::vector<int> order = progressive_order(spp);
    ASSERT_EQ(int(order.size()), spp);
    Camera cam{};
    cam.spp = uint(spp);
    EXPECT_EQ(order[0], int(camera_gbuffer_sample(cam)));
    EXPECT_EQ(int(std::set<int>(order.begin(), order.end()).size()), spp);
    EXPECT_GE(*std::min_element(order.begin(), order.end()), 0);
    EXPECT_LT(*std::max_element(order.begin(), order.end()), spp);
  }
  // 16 samples: the first four spread one to each quarter of the pixel.
  std::vector<int> o = progressive_order(16);
  std::set<int> quarters;
  for (int i = 0; i < 4; ++i) quarters.insert((o[size_t(i)] % 4) / 2 + 2 * ((o[size_t(i)] / 4) / 2));
  EXPECT_EQ(quarters.size(), 4u);
}

TEST(Progressive, TheAccumulationScalesThePartialSum) {
  Accumulation acc;
  acc.reset(2, 1, 4);
  Image pass;
  pass.width = 2, pass.height = 1, pass.rgb = {0.25f, 0.5f, 0.0f, 0.125f, 0.0f, 1.0f};
  acc.add(pass);
  EXPECT_EQ(acc.passes(), 1);
  EXPECT_FALSE(acc.done());
  EXPECT_EQ(acc.image().rgb, (std::vector<float>{1.0f, 2.0f, 0.0f, 0.5f, 0.0f, 4.0f}));
  for (int i = 0; i < 3; ++i) acc.add(pass);
  EXPECT_TRUE(acc.done());
  EXPECT_EQ(acc.image().rgb, (std::vector<float>{1.0f, 2.0f, 0.0f, 0.5f, 0.0f, 4.0f}));
  Image wrong;
  wrong.width = 1, wrong.height = 1, wrong.rgb = {0, 0, 0};
  EXPECT_THROW(acc.add(wrong), RuntimeError);
}

// A 3 x 1 G-buffer: a near hit, a far hit and a miss.
GBuffer three_samples() {
  GBuffer g;
  g.reset(3, 1);
  GBufferSample& a = g.samples[0];
  a.position = make_float4(1, 2, 3, 2.0f);
  a.normal = make_float4(0, 0, 1, 0);
  a.albedo = make_float4(0.5f, 0.0f, 1.0f, 0);
  a.object = 0, a.material = 2, a.prim = 0;
  GBufferSample& b = g.samples[1];
  b = a;
  b.position = make_float4(-1, 4, 0, 6.0f);
  b.normal = make_float4(-1, 0, 0, 0);
  b.object = 1;
  return g;
}

TEST(ViewDisplay, AovModes) {
  GBuffer g = three_samples();
  auto mode = [&](int m) { return aov_rgb8(m, aov_channels(g, display_mode_aov(m)), 3); };
  // Depth: the nearest white, three times as far a third as bright, the miss black.
  EXPECT_EQ(mode(DISPLAY_DEPTH), (std::vector<unsigned char>{255, 255, 255, 85, 85, 85, 0, 0, 0}));
  // Normals: 0.5 n + 0.5 (a miss has the zero normal: grey).
  EXPECT_EQ(mode(DISPLAY_NORMAL), (std::vector<unsigned char>{128, 128, 255, 0, 128, 128, 128, 128, 128}));
  // Position: each axis over its range in the frame (the miss is at 0).
  EXPECT_EQ(mode(DISPLAY_POSITION), (std::vector<unsigned char>{255, 128, 255, 0, 255, 0, 128, 0, 0}));
  // Albedo: sRGB-encoded, as a PNG of it.
  std::vector<unsigned char> al = mode(DISPLAY_ALBEDO);
  EXPECT_EQ(al[0], srgb_byte(0.5f));
  EXPECT_EQ(al[2], 255);
  // Ids: a false colour each, the same for the same id, black for misses.
  std::vector<unsigned char> ob = mode(DISPLAY_OBJECT), ma = mode(DISPLAY_MATERIAL);
  EXPECT_NE(std::vector<unsigned char>(ob.begin(), ob.begin() + 3),
            std::vector<unsigned char>(ob.begin() + 3, ob.begin() + 6));
  EXPECT_EQ(std::vector<unsigned char>(ma.begin(), ma.begin() + 3),
            std::vector<unsigned char>(ma.begin() + 3, ma.begin() + 6));
  EXPECT_EQ(std::vector<unsigned char>(ob.begin() + 6, ob.end()), (std::vector<unsigned char>{0, 0, 0}));
  for (uint id = 0; id < 64; ++id) {
    unsigned char c[3];
    object_colour(id, c);
    EXPECT_GE(std::max({c[0], c[1], c[2]}), 64) << id;
  }
  // The mapping reads channels by name, in whatever order a file lists them.
  Channels shuffled = aov_channels(g, AOV_NORMAL);
  std::swap(shuffled.names[0], shuffled.names[2]);
  for (size_t p = 0; p < 3; ++p) std::swap(shuffled.data[3 * p], shuffled.data[3 * p + 2]);
  EXPECT_EQ(aov_rgb8(DISPLAY_NORMAL, shuffled, 3), mode(DISPLAY_NORMAL));
  Channels missing;
  missing.names = {"R"};
  missing.data = {0, 0, 0};
  test::expect_input_error([&] { aov_rgb8(DISPLAY_DEPTH, missing, 3); }, {"Z", "missing"});
}

TEST(ViewDisplay, TheOutlineIsTheObjectsBorder) {
  GBuffer g;
  g.reset(5, 5);
  for (int y = 1; y <= 3; ++y)
    for (int x = 1; x <= 3; ++x) g.samples[size_t(y * 5 + x)].object = 7;
  std::vector<unsigned char> rgb(75, 0);
  const unsigned char c[3] = {255, 230, 0};
  outline_object(rgb, g, 7, c);
  int painted = 0;
  for (int i = 0; i < 25; ++i) painted += rgb[3 * size_t(i)] == 255;
  EXPECT_EQ(painted, 8);           // the ring of the 3 x 3 square
  EXPECT_EQ(rgb[3 * 12], 0);       // not its centre
  EXPECT_EQ(rgb[3 * 6 + 1], 230);  // its corner
}

TEST(TerminalImage, HalfBlocksInEachColourMode) {
  // 2 x 3: the last row has no lower pixel.
  std::vector<unsigned char> rgb = {255, 0, 0, 0, 255, 0, 0, 0, 255, 10, 20, 30, 200, 200, 200, 0, 0, 0};
  std::string t = terminal_image(rgb.data(), 2, 3, TermColors::truecolor);
  EXPECT_EQ(t,
            "\x1b[38;2;255;0;0m\x1b[48;2;0;0;255m\xe2\x96\x80\x1b[38;2;0;255;0m\x1b[48;2;10;20;30m\xe2\x96\x80"
            "\x1b[0m\n\x1b[38;2;200;200;200m\x1b[49m\xe2\x96\x80\x1b[38;2;0;0;0m\xe2\x96\x80\x1b[0m\n");
  std::string x = terminal_image(rgb.data(), 2, 3, TermColors::xterm256);
  EXPECT_NE(x.find("\x1b[38;5;196m\x1b[48;5;21m"), std::string::npos) << x;  // pure red over pure blue
  std::string a = terminal_image(rgb.data(), 2, 3, TermColors::ascii);
  EXPECT_EQ(a.find('\x1b'), std::string::npos);
  EXPECT_EQ(a.size(), 6u);  // two cells and a newline per row
  unsigned char white[3] = {255, 255, 255}, black[3] = {0, 0, 0}, grey[3] = {128, 128, 128};
  EXPECT_EQ(xterm256_index(white), 231);
  EXPECT_EQ(xterm256_index(black), 16);
  EXPECT_EQ(xterm256_index(grey), 244);
  EXPECT_EQ(terminal_image(white, 1, 1, TermColors::ascii), "@\n");
  EXPECT_EQ(terminal_image(black, 1, 1, TermColors::ascii), " \n");
}

TEST(TerminalImage, ColoursFromTheEnvironment) {
  std::string ct = std::getenv("COLORTERM") ? std::getenv("COLORTERM") : "";
  std::string term = std::getenv("TERM") ? std::getenv("TERM") : "";
  setenv("COLORTERM", "truecolor", 1);
  EXPECT_EQ(detect_term_colors(), TermColors::truecolor);
  setenv("COLORTERM", "", 1);
  setenv("TERM", "xterm-256color", 1);
  EXPECT_EQ(detect_term_colors(), TermColors::xterm256);
  setenv("TERM", "dumb", 1);
  EXPECT_EQ(detect_term_colors(), TermColors::ascii);
  setenv("COLORTERM", ct.c_str(), 1);
  setenv("TERM", term.c_str(), 1);
}

TEST(TerminalImage, FitsWithoutScalingUp) {
  EXPECT_EQ(fit_to_terminal(640, 480, 80, 23), (std::pair<int, int>{61, 46}));
  EXPECT_EQ(fit_to_terminal(40, 30, 80, 23), (std::pair<int, int>{40, 30}));
  EXPECT_EQ(fit_to_terminal(1000, 10, 80, 23), (std::pair<int, int>{80, 1}));
  std::vector<unsigned char> four = {0, 0, 0, 100, 100, 100, 200, 200, 200, 255, 255, 255};
  EXPECT_EQ(resize_rgb8(four, 2, 2, 1, 1), (std::vector<unsigned char>{139, 139, 139}));
  EXPECT_EQ(resize_rgb8(four, 2, 2, 2, 2), four);
  EXPECT_EQ(parse_term_colors("256"), TermColors::xterm256);
  test::expect_input_error([] { parse_term_colors("16"); }, {"--colors", "16"});
}

}  // namespace
}  // namespace raytree
