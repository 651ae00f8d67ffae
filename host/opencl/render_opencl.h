// render_opencl.h: the OpenCL backend's render: the wavefront of kernels/<stage>.cl on one OpenCL device
// (render_opencl.cpp says how the waves run).
#pragma once

#include "render/render.h"

namespace raytree {

Image render_opencl(const Scene& scene, const RenderOptions& options, RenderStats* stats = nullptr);

}  // namespace raytree
