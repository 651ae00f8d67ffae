// many_spheres_test.cpp: a scene of 100,000 analytic spheres (generated here, not stored): the BVH holds each
// sphere once within the kernels' traversal stack, and OpenCL matches Embree at 64x48 with the metric of
// render_test.cpp's Parity tests (bench/many_spheres.sh renders 300,000 at full size).
#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>

#include "embree/render_embree.h"
#include "kernels/bvh.h"
#include "opencl/render_opencl.h"
#include "test_util.h"

namespace raytree {
namespace {

// A jittered 50 x 40 x 50 lattice of spheres in [-1, 1]^3, in four materials (one a mirror), seen from the front
// and above, lit by a point light and a directional one. Deterministic (a fixed linear congruential generator).
Scene many_spheres_scene() {
  Scene s;
  s.path = "many spheres";
  s.camera.position = {1.0f, 1.2f, 2.2f};
  s.camera.look_at = {0.0f, -0.1f, 0.0f};
  s.camera.fov_deg = 45.0f;
  s.camera.width = 64, s.camera.height = 48;
  s.ambient = glm::vec3(0.1f);
  s.background = glm::vec3(0.2f, 0.3f, 0.4f);
  const glm::vec3 colours[] = {{0.9f, 0.3f, 0.2f}, {0.2f, 0.8f, 0.3f}, {0.3f, 0.4f, 0.9f}, {0.9f, 0.9f, 0.9f}};
  uint first_material = uint(s.materials.size());
  for (const glm::vec3& c : colours) test::add_material(s, test::matte(c, 0.2f, 0.8f), "m");
  s.materials.back().kr = make_float4(0.6f, 0.6f, 0.6f, 0.0f);  // mirrors: secondary rays through the BVH too
  s.lights.push_back(test::point_light({3, 4, 5}, glm::vec3(0.8f), 1, 0, 0));
  Light sun{};
  sun.type = LIGHT_DIRECTIONAL;
  sun.direction = to_float4(glm::normalize(glm::vec3(-0.3f, -1.0f, -0.2f)));
  sun.intensity = make_float4(0.4f, 0.4f, 0.4f, 0.0f);
  s.lights.push_back(sun);

  const int nx = 50, ny = 40, nz = 50;
  const float spacing = 2.0f / float(nx);
  unsigned state = 12345u;
  auto random01 = [&state] { return float((state = state * 1664525u + 1013904223u) >> 8) / float(1u << 24); };
  s.object_names.push_back("spheres");
  s.spheres.reserve(size_t(nx) * ny * nz);
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j)
      for (int k = 0; k < nz; ++k) {
        glm::vec3 c = glm::vec3(-1.0f) + spacing * (glm::vec3(float(i), float(j), float(k)) + 0.5f);
        c += spacing * 0.3f * (glm::vec3(random01(), random01(), random01()) - 0.5f);
        Sphere sp{};
        sp.center_radius = to_float4(c, spacing * (0.2f + 0.15f * random01()));
        sp.material = first_material + uint(random01() * 4.0f) % 4u;
        sp.object = 0;
        s.spheres.push_back(sp);
      }
  return s;
}

TEST(ManySpheres, TheBvhHoldsEverySphereOnceWithinTheTraversalStack) {
  Scene s = many_spheres_scene();
  ASSERT_EQ(s.spheres.size(), 100000u);
  EmbreeDevice device;
  Bvh bvh = build_bvh(device, s);
  ASSERT_EQ(bvh.prim_refs.size(), s.spheres.size());  // medium quality: no spatial splits, so no duplicates
  std::vector<uint> refs = bvh.prim_refs;
  std::sort(refs.begin(), refs.end());
  std::vector<uint> expected(s.spheres.size());
  std::iota(expected.begin(), expected.end(), prim_ref(PRIM_SPHERE, 0u));
  EXPECT_EQ(refs, expected);
  EXPECT_LE(bvh.depth, BVH_MAX_DEPTH);
  std::cout << "100000 spheres: " << bvh.nodes.size() << " BVH nodes, depth " << bvh.depth << "\n";
}

// At most 0.1% of pixels may differ by more than 2/255 in any channel, as in render_test.cpp's Parity tests.
TEST(ManySpheres, OpenClMatchesEmbree) {
  Scene s = many_spheres_scene();
  RenderOptions o;
  o.count_rays = true;  // the test reads the ray counters
  RenderStats sc, se;
  Image cl = render_opencl(s, o, &sc), em = render_embree(s, o, &se);
  double share = test::share_of_pixels_differing(cl, em);
  std::cout << "parity 100000 spheres 64x48: " << 100.0 * share << "% of pixels differ by more than 2/255\n";
  EXPECT_LE(share, 0.001);
  EXPECT_GT(sc.reflection_rays, 0u);
  EXPECT_NEAR(double(sc.reflection_rays), double(se.reflection_rays), 0.001 * double(se.reflection_rays));
  // The lattice fills most of the image: most pixels are not the background.
  size_t background = 0;
  for (int y = 0; y < cl.height; ++y)
    for (int x = 0; x < cl.width; ++x) background += cl.at(x, y)[2] == 0.4f && cl.at(x, y)[0] == 0.2f;
  EXPECT_LT(background, size_t(cl.width * cl.height) / 2);
}

}  // namespace
}  // namespace raytree
