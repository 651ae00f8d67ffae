// render_embree.h: the Embree reference path's render: Embree's rtcIntersect1/rtcOccluded1 over all cores,
// shaded by the same functions as the kernels (render_embree.cpp).
#pragma once

#include <memory>

#include "render/render.h"

namespace raytree {

// The Embree path ready to render regions of one scene (render/region.h): the Embree scene is built once, by the
// constructor. Each render gives the pixels of a region inside the image, each a pure function of its own samples
// (and those of the margin its filter reads), and their G-buffer into options.gbuffer when that is set; stats gets
// each render's rays and times added. scene and options must outlive it.
class EmbreeRenderer {
 public:
  EmbreeRenderer(const Scene& scene, const RenderOptions& options, RenderStats& stats);
  ~EmbreeRenderer();
  Image render(const PixelRect& region);

 private:
  struct Setup;
  const Scene& scene_;
  const RenderOptions& options_;
  RenderStats& stats_;
  std::unique_ptr<Setup> setup_;
  unsigned long long sdf_seen_[NUM_SDF_COUNTERS] = {};
};

// The options' region (render/region.h: render_region).
Image render_embree(const Scene& scene, const RenderOptions& options, RenderStats* stats = nullptr);

}  // namespace raytree
