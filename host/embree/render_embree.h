// render_embree.h: the Embree reference path's render: Embree's rtcIntersect1/rtcOccluded1 over all cores,
// shaded by the same functions as the kernels (render_embree.cpp).
#pragma once

#include <memory>

#include "render/render.h"

namespace raytree {

// Renders on the Embree path, keeping across renders what does not depend on the camera: the Embree device and
// scene (its BVH, built here) and the host shading data (rebuilt when the light samples change). Each render
// takes its own options and reads scene.camera anew; the scene's geometry, materials and lights must not change
// while the renderer lives, and the scene must outlive it. One render at a time.
class EmbreeRenderer {
 public:
  explicit EmbreeRenderer(const Scene& scene);
  ~EmbreeRenderer();
  EmbreeRenderer(const EmbreeRenderer&) = delete;
  EmbreeRenderer& operator=(const EmbreeRenderer&) = delete;
  Image render(const RenderOptions& options, RenderStats* stats = nullptr);

 private:
  struct Session;
  const Scene& scene_;
  std::unique_ptr<Session> session_;
};

// One render on a fresh EmbreeRenderer.
Image render_embree(const Scene& scene, const RenderOptions& options, RenderStats* stats = nullptr);

}  // namespace raytree
