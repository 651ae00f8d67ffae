// device_scene.cpp: see device_scene.h.
#include "opencl/device_scene.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <vector>

#include "render/render.h"
#include "util/errors.h"

namespace raytree {

OpenClSession::OpenClSession(const std::string& selector) {
  doing = "selecting the OpenCL device";
  device = select_device(selector);
  try {
    doing = "creating the OpenCL context";
    context = cl::Context(device.device);
    queue = cl::CommandQueue(context, device.device, CL_QUEUE_PROFILING_ENABLE);
  } catch (const cl::Error& e) {
    fail(e);
  }
}

void OpenClSession::fail(const cl::Error& e) const { throw_cl_error(e, doing + " on '" + device.name + "'"); }

void check_allocation(const OpenClSession& cl, size_t bytes, const char* what) {
  if (bytes <= cl.device.max_alloc) return;
  char msg[320];
  std::snprintf(msg, sizeof msg,
                "the scene does not fit '%s': its %s need %.1f MiB in one buffer, and the device's largest allocation "
                "(CL_DEVICE_MAX_MEM_ALLOC_SIZE) is %.1f MiB",
                cl.device.name.c_str(), what, double(bytes) / 1048576.0, double(cl.device.max_alloc) / 1048576.0);
  throw RuntimeError(msg);
}

// The bytes of the table beside the leaves: the triangle owners.
static size_t owner_bytes(const Bvh& bvh) { return bvh.triangle_owners.size() * sizeof(TriangleOwner); }

// The geometry must fit in the device's memory beside the wavefront's buffers: at most half of it.
static void check_fits(const OpenClSession& cl, size_t bytes, const Bvh& bvh) {
  if (bytes <= cl.device.global_mem / 2) return;
  const double mib = 1048576.0;
  char msg[512];
  std::snprintf(
      msg, sizeof msg,
      "the scene does not fit '%s': its geometry needs %.3g MiB (BVH nodes %.3g, leaf primitives (the "
      "triangles and spheres) %.3g, the triangles' owners %.3g MiB), more than half of the device's %.3g MiB of "
      "global memory",
      cl.device.name.c_str(), double(bytes) / mib, double(bvh.nodes.size() * sizeof(BvhNode)) / mib,
      double(bvh.leaf_prims.size() * sizeof(LeafPrim)) / mib, double(owner_bytes(bvh)) / mib,
      double(cl.device.global_mem) / mib);
  throw RuntimeError(msg);
}

cl_uint DeviceGeometry::set_args(cl::Kernel& k, cl_uint i) const {
#define SET_GEOMETRY_ARG(type, name) k.setArg(i++, name);
#define SET_GEOMETRY_ARG_KIND(KIND, name, Type, field, feature, bounded, what) k.setArg(i++, field);
  SCENE_GEOMETRY_LIST(SET_GEOMETRY_ARG, SET_GEOMETRY_ARG, SET_GEOMETRY_ARG_KIND)
#undef SET_GEOMETRY_ARG
#undef SET_GEOMETRY_ARG_KIND
  return i;
}

cl_uint DeviceShadingData::set_args(cl::Kernel& k, cl_uint i) const {
#define RT_SHADING_ARG_(T, n) k.setArg(i++, n);
  SHADING_DATA_LIST(RT_SHADING_ARG_, RT_SHADING_ARG_)
#undef RT_SHADING_ARG_
  return i;
}

DeviceShadingData upload_shading_data(OpenClSession& cl, const Scene& scene, const std::vector<Light>& lights) {
  DeviceShadingData d;
  d.materials = upload_buffer(cl, scene.materials, "materials");
  d.lights = upload_buffer(cl, lights, "lights");
  d.attributes = upload_buffer(cl, scene.triangle_attributes, "triangle attributes");
  TextureBuffers tex = texture_buffers(scene);
  d.textures = upload_buffer(cl, tex.info, "texture descriptors");
  d.texels = upload_buffer(cl, tex.texels, "texels");
  d.texel_bytes = tex.texels.size() * sizeof(float4);
  cl.queue.finish();  // the texture buffers are written from `tex`, which goes now
  return d;
}

static_assert(NUM_COUNTERS <= COUNTER_STRIDE && NUM_SDF_COUNTERS <= COUNTER_STRIDE && COUNTER_STRIDE % 16 == 0,
              "a counter set fits its stride, a whole number of 64-byte lines");

cl::Buffer counter_buffer(OpenClSession& cl, const char* what) {
  cl.doing = std::string("allocating the ") + what;
  size_t bytes = COUNTER_COPIES * COUNTER_STRIDE * sizeof(uint);
  cl::Buffer b(cl.context, CL_MEM_READ_WRITE, bytes);
  cl.queue.enqueueFillBuffer(b, uint(0), 0, bytes);
  return b;
}

void read_counter_copies(OpenClSession& cl, const cl::Buffer& b, const char* what, uint n, uint* c, bool reset,
                         int max_index) {
  cl.doing = std::string("reading the ") + what;
  std::vector<uint> copies(COUNTER_COPIES * COUNTER_STRIDE);
  cl.queue.enqueueReadBuffer(b, CL_TRUE, 0, copies.size() * sizeof(uint), copies.data());
  for (uint k = 0; k < n; ++k) {
    c[k] = 0;
    for (uint i = 0; i < COUNTER_COPIES; ++i) {
      uint v = copies[i * COUNTER_STRIDE + k];
      c[k] = int(k) == max_index ? std::max(c[k], v) : c[k] + v;
    }
  }
  if (reset) cl.queue.enqueueFillBuffer(b, uint(0), 0, copies.size() * sizeof(uint));
}

void read_and_reset_sdf_counters(OpenClSession& cl, const DeviceGeometry& g, uint* c) {
  read_counter_copies(cl, g.sdf_counters, "sphere-tracing counters", NUM_SDF_COUNTERS, c, true, COUNTER_SDF_MAX_STEPS);
}

DeviceGeometry upload_geometry(OpenClSession& cl, const Scene& scene, BuildQuality quality, const Bvh* built) {
  Bvh own;
  if (!built) {
    EmbreeDevice embree;
    own = build_bvh(embree, scene, quality);
  }
  const Bvh& bvh = built ? *built : own;
  DeviceGeometry g;
  g.build_ms = built ? 0.0 : bvh.build_ms;
  g.flatten_ms = built ? 0.0 : bvh.flatten_ms;
  g.bvh_depth = bvh.depth;
  g.num_nodes = uint(bvh.nodes.size());
  g.num_planes = uint(scene.planes.size());
  g.bytes = bvh.nodes.size() * sizeof(BvhNode) + bvh.leaf_prims.size() * sizeof(LeafPrim) + owner_bytes(bvh) +
            scene.sdf_nodes.size() * sizeof(SdfNode);
  for_each_prim_kind(scene, [&](const PrimKind& k, const auto& prims) {
    if (!leaf_holds_kind(k.kind)) g.bytes += prims.size() * sizeof(prims[0]);
  });
  check_fits(cl, g.bytes, bvh);
  auto t0 = std::chrono::steady_clock::now();
  g.nodes = upload_buffer(cl, bvh.nodes, "BVH nodes");
  g.leaf_prims = upload_buffer(cl, bvh.leaf_prims, "BVH leaf primitives");
  g.triangle_owners = upload_buffer(cl, bvh.triangle_owners, "triangle owners");
  // Every kind's buffer but those the leaves hold (leaf_holds_kind): the kernels read their leaf copies
  // (kernels/bvh.h: triangle_at, sphere_at).
#define UPLOAD_KIND(KIND, name, Type, field, feature, bounded, what) \
  if (!leaf_holds_kind(PRIM_##KIND)) g.field = upload_buffer(cl, scene.field, what);
  RT_PRIM_KINDS(UPLOAD_KIND)
#undef UPLOAD_KIND
  g.sdf_nodes = upload_buffer(cl, scene.sdf_nodes, "SDF nodes");
  g.sdf_counters = counter_buffer(cl, "sphere-tracing counters");
  cl.doing = "uploading the geometry";
  cl.queue.finish();
  g.upload_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return g;
}

}  // namespace raytree
