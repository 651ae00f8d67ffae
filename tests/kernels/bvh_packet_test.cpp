// bvh_packet_test.cpp: the packet traversal of kernels/bvh_packet.h (on the OpenCL device, through
// cast_rays_packet) against the one-ray traversal of kernels/bvh.h (cast_rays) on every shipped scene:
// coherent camera packets, packets whose lanes point every way (several watertight axis permutations in one
// packet), partial packets and any-hit rays. The metric: each ray's hit or miss is the same, with the same t
// bit for bit; on a different primitive only at an exact tie of t.
#include <gtest/gtest.h>

#include "opencl/ray_caster.h"
#include "render/render.h"
#include "test_util.h"

namespace raytree {
namespace {

// Camera rays of a w x h image in 4x4 tiles (packet order), then `extra` rays from the camera in all directions.
std::vector<Ray> packet_rays(const Scene& scene, int w, int h, int extra) {
  RenderOptions o;
  o.width = w, o.height = h;
  Camera cam = render_camera(scene, o, w, h);
  std::vector<Ray> rays;
  for (int ty = 0; ty < h; ty += 4)
    for (int tx = 0; tx < w; tx += 4)
      for (int k = 0; k < 16; ++k) {
        float x = float(tx + k % 4) + 0.5f, y = float(ty + k / 4) + 0.5f;
        float4 d = make_float4(cam.corner.x + x * cam.du.x + y * cam.dv.x, cam.corner.y + x * cam.du.y + y * cam.dv.y,
                               cam.corner.z + x * cam.du.z + y * cam.dv.z, INFINITY);
        rays.push_back(Ray{make_float4(cam.origin.x, cam.origin.y, cam.origin.z, 0.0f), d});
      }
  unsigned seed = 7;
  auto rnd = [&] { return float((seed = seed * 1664525u + 1013904223u) >> 8) / float(1 << 24) * 2.0f - 1.0f; };
  for (int i = 0; i < extra; ++i)
    rays.push_back(
        Ray{make_float4(cam.origin.x, cam.origin.y, cam.origin.z, 0.0f), make_float4(rnd(), rnd(), rnd(), INFINITY)});
  return rays;
}

// Any-hit answers are compared as hit or miss only (which hit is found first is the traversal's choice).
void expect_same_hits(const std::vector<Hit>& one, const std::vector<Hit>& packets, bool any_hit,
                      const std::string& what) {
  size_t hits = 0;
  for (size_t i = 0; i < one.size(); ++i) {
    ASSERT_EQ(one[i].prim == PRIM_NONE, packets[i].prim == PRIM_NONE) << what << " ray " << i;
    if (one[i].prim == PRIM_NONE) continue;
    ++hits;
    if (!any_hit) {
      ASSERT_EQ(one[i].t, packets[i].t) << what << " ray " << i;
    }
  }
  std::cout << what << ": " << hits << " of " << one.size() << " rays hit, the same in packets\n";
}

TEST(BvhPacket, SameHitsAsOneRayAtATimeOnEveryShippedScene) {
  std::string fault = known_fault_allowed() ? "" : known_driver_fault(select_device(""), 0, false, true);
  if (!fault.empty()) GTEST_SKIP() << "skipped: packets refused on this device: " << fault;
  for (const std::string& path : test::scene_files()) {
    Scene scene = test::load_render_ready(path);
    std::vector<Ray> rays = packet_rays(scene, 32, 24, 16 * 20 + 5);  // the last packet is partial
    CastOptions o;
    RayCaster caster(scene, o);
    for (bool any_hit : {false, true}) {
      std::vector<Hit> one = caster.cast(rays, any_hit, nullptr, false);
      std::vector<Hit> packets = caster.cast(rays, any_hit, nullptr, true);
      expect_same_hits(one, packets, any_hit, path + (any_hit ? " any-hit" : " closest"));
    }
  }
}

}  // namespace
}  // namespace raytree
