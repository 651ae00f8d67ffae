// device_scene.h: what every OpenCL user of a scene needs: the selected device with its context and
// profiling queue, buffers uploaded from host vectors, and the scene's geometry on the device (the BVH
// built by build_bvh and the primitives), ready to bind as the kernels' SCENE_GEOMETRY_PARAMS.
#pragma once

#include <string>
#include <vector>

#include "bvh/bvh_build.h"
#include "kernels/bvh.h"
#include "kernels/surface.h"
#include "opencl/opencl.h"

namespace raytree {

struct OpenClSession {
  DeviceInfo device;
  cl::Context context;
  cl::CommandQueue queue;  // in order, with profiling
  std::string doing;       // what is being done, for error messages
  explicit OpenClSession(const std::string& selector);
  // Rethrows an OpenCL error as a RuntimeError naming the error, what was being done and the device.
  [[noreturn]] void fail(const cl::Error& e) const;
  std::string describe() const { return device.name + " (" + device.platform_name + ", " + device.driver + ")"; }
};

// Throws RuntimeError naming the buffer, its size and the device's limit if one allocation cannot hold it
// (such buffers are not split across allocations yet).
void check_allocation(const OpenClSession& cl, size_t bytes, const char* what);

// A read-only buffer holding v (at least one element: OpenCL has no empty buffers).
template <class T>
cl::Buffer upload_buffer(OpenClSession& cl, const std::vector<T>& v, const char* what) {
  cl.doing = std::string("uploading ") + what;
  check_allocation(cl, v.size() * sizeof(T), what);
  cl::Buffer b(cl.context, CL_MEM_READ_ONLY, std::max<size_t>(1, v.size()) * sizeof(T));
  if (!v.empty()) cl.queue.enqueueWriteBuffer(b, CL_FALSE, 0, v.size() * sizeof(T), v.data());
  return b;
}

// The members of SceneGeometry (kernels/bvh.h: SCENE_GEOMETRY_LIST) on the device: a cl::Buffer for each buffer,
// one per primitive kind among them; sdf_counters is a zeroed counter_buffer (kernels/types.h: COUNTER_SDF_*).
#define DEVICE_GEOMETRY_BUFFER(type, name) cl::Buffer name;
#define DEVICE_GEOMETRY_VALUE(type, name) type name = 0;
#define DEVICE_GEOMETRY_KIND(KIND, name, Type, field, feature, bounded, what) cl::Buffer field;
struct DeviceGeometry {
  SCENE_GEOMETRY_LIST(DEVICE_GEOMETRY_VALUE, DEVICE_GEOMETRY_BUFFER, DEVICE_GEOMETRY_KIND)
  int bvh_depth = 0;
  double build_ms = 0.0, flatten_ms = 0.0, upload_ms = 0.0;
  size_t bytes = 0;  // device memory of the geometry
  // Sets the SCENE_GEOMETRY_PARAMS arguments (kernels/bvh.h) of k from argument index `first` on; returns the
  // index of the argument after them.
  cl_uint set_args(cl::Kernel& k, cl_uint first) const;
};

// The SHADING_DATA parameter group (kernels/surface.h) on the device: materials, lights, triangle attributes,
// texture descriptors and texels.
struct DeviceShadingData {
#define RT_SHADING_BUFFER_(T, n) cl::Buffer n;
  SHADING_DATA_LIST(RT_SHADING_BUFFER_, RT_SHADING_BUFFER_)
#undef RT_SHADING_BUFFER_
  size_t texel_bytes = 0;
  // Sets the SHADING_DATA_PARAMS arguments of k from argument index `first` on; returns the index after them.
  cl_uint set_args(cl::Kernel& k, cl_uint first) const;
};

// Uploads the scene's materials, triangle attributes and textures (texture_buffers), and `lights` (the render's
// lights, render_lights), which must stay alive until the queue has finished the upload.
DeviceShadingData upload_shading_data(OpenClSession& cl, const Scene& scene, const std::vector<Light>& lights);

// Builds the BVH (unless `built` gives one already built for the scene: several devices of one render share it) and
// uploads it with the primitives. Throws RuntimeError naming the device and each buffer's size if they exceed the
// device's global memory or one of them its largest allocation.
DeviceGeometry upload_geometry(OpenClSession& cl, const Scene& scene, BuildQuality quality, const Bvh* built = nullptr);

// A counter set on the device, COUNTER_COPIES copies of it (kernels/types.h), zeroed; `what` names it in errors.
cl::Buffer counter_buffer(OpenClSession& cl, const char* what);

// Reads the first n counters of a counter_buffer into c, each the sum of its copies (the largest of them for
// counter max_index, a COUNT_MAX counter), and zeroes the buffer if `reset`.
void read_counter_copies(OpenClSession& cl, const cl::Buffer& b, const char* what, uint n, uint* c, bool reset,
                         int max_index = -1);

// Reads the geometry's sphere-tracing counters into c[NUM_SDF_COUNTERS] and zeroes them on the device.
void read_and_reset_sdf_counters(OpenClSession& cl, const DeviceGeometry& g, uint* c);

}  // namespace raytree
