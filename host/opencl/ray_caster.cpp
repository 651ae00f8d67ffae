// ray_caster.cpp: see ray_caster.h.
#include "opencl/ray_caster.h"

#include <chrono>

#include "util/errors.h"

namespace raytree {

RayCaster::RayCaster(const Scene& scene, const CastOptions& o) : cl_(o.device) {
  try {
    KernelVariant v;  // generic: ray queries do not depend on a scene's features
    v.double_precision = o.double_precision;
    v.naive_intersection = o.naive_intersection;
    profile_ = device_profile(cl_, o.choices);
    v.packets = o.packets || profile_.packets;
    v.no_auto_vectorize = profile_.no_auto_vectorize;  // coherent replays follow the profile; --packets asks for them
    kernels_.emplace(cl_, v, o.kernel_cache, std::vector<Stage>{Stage::cast_rays});
    kernels_->set_work_groups(profile_.item_group, profile_.packet_group, profile_.gpu_shape);
    geometry_ = upload_geometry(cl_, scene, o.bvh_quality);
  } catch (const cl::Error& e) {
    cl_.fail(e);
  }
}

std::string RayCaster::describe() const {
  const KernelVariant& v = kernels_->variant();
  return cl_.describe() + (v.double_precision ? ", float64" : ", float32") +
         (v.naive_intersection ? ", naive intersection" : "");
}

std::vector<Hit> RayCaster::cast(const std::vector<Ray>& rays, bool any_hit, CastStats* stats, bool packets) {
  CastStats local;
  CastStats& st = stats ? *stats : local;
  st.device = describe();
  auto t0 = std::chrono::steady_clock::now();
  packets = packets && kernels_->variant().has_packets();
  std::string fault = packets ? known_driver_fault(cl_.device, 0, false, true) : "";
  if (!fault.empty() && !known_fault_allowed()) throw RuntimeError(fault);
  try {
    std::vector<Hit> hits = cast_all(rays, any_hit, st, packets);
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
  if (packets) {
    KernelArgs<Kernel::cast_rays_packet> a;
    a.count = uint(rays.size()), a.any_hit = uint(any_hit), a.rays = ray_buf, a.hits = hit_buf, a.geometry = &geometry_;
    kernels_->launch(a, (rays.size() + PACKET_SIZE - 1) / PACKET_SIZE);
  } else {
    KernelArgs<Kernel::cast_rays> a;
    a.count = uint(rays.size()), a.any_hit = uint(any_hit), a.rays = ray_buf, a.hits = hit_buf, a.geometry = &geometry_;
    kernels_->launch(a, rays.size());
  }
  cl_.doing = "reading back the hits";
  cl_.queue.enqueueReadBuffer(hit_buf, CL_TRUE, 0, hits.size() * sizeof(Hit), hits.data());
  for (auto& [stage, ms] : kernels_->collect_times()) st.kernel_ms += ms;
  return hits;
}

}  // namespace raytree
