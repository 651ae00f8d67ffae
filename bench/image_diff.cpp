// image_diff.cpp: two images of the same size compared pixel by pixel, as the golden comparisons of a change that
// alters rendering are reported: the largest difference of any channel (linear values) and the share of pixels more
// than 2/255 apart (the tests' parity metric, render/image_io.h).
//   build/bench/raytree_image_diff A B      (any format read_image reads: EXR, HDR, PNG)
#include <cstdio>
#include <exception>

#include "render/image_io.h"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s A B\n", argv[0]);
    return 2;
  }
  try {
    raytree::Image a = raytree::read_image(argv[1]), b = raytree::read_image(argv[2]);
    if (a.width != b.width || a.height != b.height) {
      std::fprintf(stderr, "%s and %s differ in size\n", argv[1], argv[2]);
      return 1;
    }
    std::printf("max abs difference %.3g, pixels > 2/255: %.4f%%\n", raytree::max_abs_difference(a, b),
                100.0 * raytree::share_of_pixels_differing(a, b));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
  return 0;
}
