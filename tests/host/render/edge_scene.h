// edge_scene.h: the test scene of a straight edge across the image, whose pixel coverage is known in closed form
// (sampling_test.cpp: antialiasing; filter_test.cpp: reconstruction filters).
#pragma once

#include <algorithm>

#include "test_util.h"

namespace raytree::test {

// A white emissive half-plane on z = -1 in front of a black background, seen by a camera at the origin looking
// down -z. The camera's image plane is z = -1 too, so image point (x, y) is world point corner + x du + y dv and the
// edge is the image line x = x0 + y / 4: it moves a quarter pixel per row, so the pixels along it see every
// sub-pixel position. White is the side x > x0 + y / 4.
struct EdgeScene {
  Scene scene;
  double x0 = 10.25;
  int w = 64, h = 128;

  explicit EdgeScene(double edge_x0 = 10.25) : x0(edge_x0) {
    scene.path = "edge";
    scene.camera.position = {0, 0, 0};
    scene.camera.look_at = {0, 0, -1};
    scene.camera.fov_deg = 60.0f;
    scene.camera.width = w;
    scene.camera.height = h;
    Material white = matte({0, 0, 0}, 0.0f, 0.0f);
    white.emission = make_float4(1, 1, 1, 0);
    uint m = add_material(scene, white, "white");
    Camera cam = make_camera(scene.camera, w, h);
    auto world = [&](double x, double y) {
      return make_float4(cam.corner.x + float(x) * cam.du.x + float(y) * cam.dv.x,
                         cam.corner.y + float(x) * cam.du.y + float(y) * cam.dv.y, -1.0f, 0.0f);
    };
    float4 a = world(edge_x(-10), -10), b = world(edge_x(h + 10), h + 10), c = world(w + 50, h + 10),
           d = world(w + 50, -10);
    scene.object_names.push_back("edge");
    scene.triangles.push_back(make_triangle(a, b, c, m, 0));
    scene.triangles.push_back(make_triangle(a, c, d, m, 0));
  }

  double edge_x(double y) const { return x0 + y / 4.0; }

  // The share of pixel (px, py) on the white side, integrated in double.
  double coverage(int px, int py) const {
    const int steps = 4096;
    double sum = 0.0;
    for (int k = 0; k < steps; ++k) {
      double y = py + (k + 0.5) / steps;
      sum += std::clamp(px + 1.0 - edge_x(y), 0.0, 1.0);
    }
    return sum / steps;
  }
};

}  // namespace raytree::test
