// render_embree.h: the Embree reference path's render: Embree's rtcIntersect1/rtcOccluded1 over all cores,
// shaded by the same functions as the kernels (render_embree.cpp).
#pragma once

#include "render/render.h"

namespace raytree {

Image render_embree(const Scene& scene, const RenderOptions& options, RenderStats* stats = nullptr);

}  // namespace raytree
