// ray_caster.cpp: see ray_caster.h.
#include "opencl/ray_caster.h"

#include <chrono>

#include "kernels/bvh4.h"
#include "opencl/program_loader.h"

namespace raytree {
namespace {

constexpr size_t kGroupSize = 64;
constexpr size_t kPacketGroupSize = 8;  // packets per work-group: fewer, smaller groups spread better over the cores

}  // namespace

RayCaster::RayCaster(const Scene& scene, const CastOptions& o)
    : cl_(o.device), double_precision_(o.double_precision), naive_(o.naive_intersection) {
  try {
    if (o.double_precision) require_fp64(cl_.device, "--precision double");
    std::string options =
        std::string(o.double_precision ? "-DRT_DOUBLE " : "") + (o.naive_intersection ? "-DRT_NAIVE_INTERSECT" : "");
    ProgramLoader loader(cl_.context, cl_.device, o.kernel_cache, options);
    cl_.doing = "building kernels/cast_rays.cl";
    cl::Program program = loader.load("cast_rays.cl");
    kernel_ = cl::Kernel(program, "cast_rays");
    if (!o.double_precision && !o.naive_intersection) packet_kernel_ = cl::Kernel(program, "cast_rays_packet");
    geometry_ = upload_geometry(cl_, scene, o.bvh_quality);
  } catch (const cl::Error& e) {
    cl_.fail(e);
  }
}

std::string RayCaster::describe() const {
  return cl_.describe() + (double_precision_ ? ", float64" : ", float32") + (naive_ ? ", naive intersection" : "");
}

std::vector<Hit> RayCaster::cast(const std::vector<Ray>& rays, bool any_hit, CastStats* stats, bool packets) {
  CastStats local;
  CastStats& st = stats ? *stats : local;
  st.device = describe();
  auto t0 = std::chrono::steady_clock::now();
  try {
    std::vector<Hit> hits = cast_all(rays, any_hit, st, packets && packet_kernel_());
    st.total_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    return hits;
  } catch (const cl::Error& e) {
    cl_.fail(e);
  }
}

std::vector<Hit> RayCaster::cast_all(const std::vector<Ray>& rays, bool any_hit, CastStats& st, bool packets) {
  std::vector<Hit> hits(rays.size());
  st.kernel_ms = 0.0;
  if (rays.empty()) return hits;
  cl::Buffer ray_buf = upload_buffer(cl_, rays, "rays");
  cl::Buffer hit_buf(cl_.context, CL_MEM_WRITE_ONLY, rays.size() * sizeof(Hit));
  cl::Kernel& k = packets ? packet_kernel_ : kernel_;
  k.setArg(0, uint(rays.size()));
  k.setArg(1, uint(any_hit ? 1 : 0));
  k.setArg(2, ray_buf);
  k.setArg(3, hit_buf);
  geometry_.set_args(k, 4);
  cl_.doing = packets ? "launching kernel cast_rays_packet" : "launching kernel cast_rays";
  size_t items = packets ? (rays.size() + PACKET_SIZE - 1) / PACKET_SIZE : rays.size();
  size_t group = packets ? kPacketGroupSize : kGroupSize;
  size_t global = (items + group - 1) / group * group;
  cl::Event ev;
  cl_.queue.enqueueNDRangeKernel(k, cl::NullRange, cl::NDRange(global), cl::NDRange(group), nullptr, &ev);
  cl_.doing = "reading back the hits";
  cl_.queue.enqueueReadBuffer(hit_buf, CL_TRUE, 0, hits.size() * sizeof(Hit), hits.data());
  st.kernel_ms =
      double(ev.getProfilingInfo<CL_PROFILING_COMMAND_END>() - ev.getProfilingInfo<CL_PROFILING_COMMAND_START>()) *
      1e-6;
  return hits;
}

}  // namespace raytree
