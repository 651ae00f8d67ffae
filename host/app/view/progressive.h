// progressive.h: progressive refinement for raytree view. A render of spp samples per pixel is split into spp
// passes, pass s tracing sample s of every pixel's grid (RenderOptions::sample_index); their sum is the
// box-filtered spp render, the same image as `raytree render --spp N` up to the order of the float sums (the
// one-shot render adds a pixel's samples depth by depth, the passes sample by sample), and bit for bit on the
// Embree path when the passes are added in sample order (tests/host/app/progressive_test.cpp).
#pragma once

#include <vector>

#include "render/render.h"

namespace raytree {

// The order of the passes over the samples 0 .. spp - 1: the G-buffer's sample first (camera_gbuffer_sample: the
// pixel's centre for odd grids, so the first frame is the plain one-sample image), then each next sample the one
// farthest, on the pixel wrapped into a torus, from those already taken (ties to the lower index), so that every
// partial sum covers the pixel evenly.
std::vector<int> progressive_order(int spp);

// The sum of the passes so far. image(): the sum times spp / passes (each pass's samples weigh 1 / spp); after the
// last pass, the sum itself.
class Accumulation {
 public:
  void reset(int width, int height, int spp);
  void add(const Image& pass);  // the next pass; the same size
  int passes() const { return passes_; }
  int spp() const { return spp_; }
  bool done() const { return passes_ >= spp_; }
  Image image() const;

 private:
  Image sum_;
  int passes_ = 0, spp_ = 1;
};

}  // namespace raytree
