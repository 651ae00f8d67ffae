// render_opencl.h: the OpenCL backend's render: the wavefront of kernels/<stage>.cl on one OpenCL device
// (render_opencl.cpp says how the waves run).
#pragma once

#include <memory>
#include <string>

#include "render/render.h"

namespace raytree {

class Wavefront;

// One OpenCL device ready to render regions of one scene (render/region.h): its context, queue, programs and scene
// buffers are made once, by the constructor (stats gets the build and upload times, and each render's rays and
// times added). Each render gives the pixels of a region inside the image, bit for bit those of a render of the whole
// image on this device, and their G-buffer into options.gbuffer when that is set. scene and options must outlive it.
class OpenClRenderer {
 public:
  OpenClRenderer(const Scene& scene, const RenderOptions& options, const std::string& device, RenderStats& stats);
  ~OpenClRenderer();
  Image render(const PixelRect& region);
  std::string device_name() const;

 private:
  std::unique_ptr<Wavefront> wavefront_;
};

// The options' region (render/region.h: render_region) on the options' device.
Image render_opencl(const Scene& scene, const RenderOptions& options, RenderStats* stats = nullptr);

}  // namespace raytree
