// camera_test.cpp: the tile order of camera rays (kernels/camera.h), on the host.
#include <gtest/gtest.h>

#include <vector>

#include "kernels/camera.h"

namespace raytree {
namespace {

// Every pixel exactly once, whole tiles first in each band, and each full tile's 16 pixels consecutive.
TEST(Camera, TileOrderVisitsEveryPixelOnceTileByTile) {
  for (uint w : {1u, 3u, 4u, 7u, 16u, 33u})
    for (uint h : {1u, 2u, 4u, 5u, 13u}) {
      std::vector<int> seen(w * h, 0);
      for (uint i = 0; i < w * h; ++i) {
        uint p = tile_order_pixel(i, w, h);
        ASSERT_LT(p, w * h) << w << "x" << h << " item " << i;
        seen[p]++;
      }
      for (uint p = 0; p < w * h; ++p) ASSERT_EQ(seen[p], 1) << w << "x" << h << " pixel " << p;
    }
  // 8x8: the second tile of the first band holds x 4..7, y 0..3, row by row.
  for (uint k = 0; k < 16; ++k) EXPECT_EQ(tile_order_pixel(16 + k, 8, 8), (k / 4) * 8 + 4 + k % 4);
}

}  // namespace
}  // namespace raytree
