// render_opencl.h: the OpenCL backend's render: the wavefront of kernels/<stage>.cl on one OpenCL device
// (render_opencl.cpp says how the waves run).
#pragma once

#include <memory>
#include <string>

#include "render/render.h"

namespace raytree {

// Renders on one OpenCL device, keeping across renders what does not depend on the camera: the device's context
// and queue, the kernel programs and the scene uploaded with its BVH (raytree view renders frame after frame
// through one). Each render takes its own options and reads scene.camera anew; the scene's geometry, materials
// and lights must not change while the renderer lives, and the scene must outlive it. The BVH is built at the
// first render (its bvh_quality); the kernels (built through the device profile, with only the programs the
// renders launch) are rebuilt only when a render needs another variant (say, a depth limit of 0 or not) or a
// program they lack (reconstruct, for a gathering filter), the shading data only when the light samples change.
// Not thread-safe: one render at a time.
class OpenClRenderer {
 public:
  OpenClRenderer(const Scene& scene, const std::string& device);  // device: select_device's selector
  ~OpenClRenderer();
  OpenClRenderer(const OpenClRenderer&) = delete;
  OpenClRenderer& operator=(const OpenClRenderer&) = delete;
  Image render(const RenderOptions& options, RenderStats* stats = nullptr);
  std::string device() const;  // as RenderStats::device names it, without the precision
  struct Session;              // render_opencl.cpp

 private:
  const Scene& scene_;
  std::unique_ptr<Session> session_;
};

// One render on a fresh OpenClRenderer.
Image render_opencl(const Scene& scene, const RenderOptions& options, RenderStats* stats = nullptr);

}  // namespace raytree
