// accumulate_test.cpp: the accumulate stage's functions (kernels/accumulate.h), which the kernels and the Embree path
// share: the frame slot of a camera sample (in the whole image and in a region's frame window), and an item's
// radiance, which adds only live shadow rays, in slot order.
#include <gtest/gtest.h>

#include "kernels/accumulate.h"
#include "kernels/ray_tree.h"

namespace raytree {
namespace {

TEST(Accumulate, FrameSlotIsThePixelOrOnePerSample) {
  EXPECT_EQ(frame_slot(7, 3, 1), 7u);   // the box filter: every sample of pixel 7 sums into slot 7
  EXPECT_EQ(frame_slot(7, 3, 4), 31u);  // one slot per sample: 7 * 4 + 3
  EXPECT_EQ(frame_slot(0, 15, 16), 15u);
}

TEST(Accumulate, APathsSlotIsCountedInTheFrameWindow) {
  // A window of 4 x 3 pixels at (5, 2) of a 10-pixel-wide image: pixel (6, 3) is the window's pixel 1 * 4 + 1 = 5.
  FrameWindow w{5, 2, 4, 3, 10, 0, 0, 0};
  PathState p{};
  p.pixel = 3 * 10 + 6, p.sample = 2;
  EXPECT_EQ(path_frame_slot(p, w, 1), 5u);
  EXPECT_EQ(path_frame_slot(p, w, 4), 5u * 4u + 2u);
  FrameWindow whole{0, 0, 10, 8, 10, 0, 0, 0};  // the whole image: the pixel's own index, as frame_slot
  EXPECT_EQ(path_frame_slot(p, whole, 4), frame_slot(36, 2, 4));
  p.pixel = 12345u, p.sample = POINT_SAMPLE | 17u;  // an adaptive point: its slot in the pass, whatever the window
  EXPECT_EQ(path_frame_slot(p, w, 1), 17u);
}

TEST(Accumulate, AddsOnlyLiveShadowRaysInSlotOrder) {
  ShadowRay s[3];
  for (int j = 0; j < 3; ++j) {
    s[j].ray = Ray{make_float4(0, 0, 0, 0), make_float4(0, 0, 1, 10)};
    s[j].radiance = make_float4(float(j + 1), 0.5f, 0.25f, 0);
  }
  kill_ray(&s[1].ray);  // a dead slot: its radiance must not count
  float4 c = add_shadow_radiance(make_float4(0.125f, 0, 0, 0), s, 3);
  EXPECT_EQ(c.x, 0.125f + 1.0f + 3.0f);
  EXPECT_EQ(c.y, 1.0f);
  EXPECT_EQ(c.z, 0.5f);
  EXPECT_EQ(c.w, 0.0f);
  // Slot order: (1e8 + 1) - 1e8 in float is not 1e8 - 1e8 + 1, so the order is observable.
  s[0].radiance = make_float4(1.0f, 0, 0, 0);
  s[1].ray = s[0].ray;
  s[1].radiance = make_float4(-1e8f, 0, 0, 0);
  s[2].radiance = make_float4(0, 0, 0, 0);
  EXPECT_EQ(add_shadow_radiance(make_float4(1e8f, 0, 0, 0), s, 3).x, (1e8f + 1.0f) - 1e8f);
}

}  // namespace
}  // namespace raytree
