// cast.cpp: see cast.h.
#include "query/cast.h"

#include <chrono>

#include "embree/cast_embree.h"
#include "opencl/ray_caster.h"

namespace raytree {
namespace {

std::vector<Hit> cast_opencl(const Scene& scene, const std::vector<Ray>& rays, const CastOptions& o, CastStats& st) {
  RayCaster caster(scene, o);
  st.device = caster.describe();
  return caster.cast(rays, o.any_hit, &st, o.packets);
}

}  // namespace

std::vector<Hit> cast_rays(const Scene& scene, const std::vector<Ray>& rays, const CastOptions& options,
                           CastStats* stats) {
  CastStats local;
  CastStats& st = stats ? *stats : local;
  auto t0 = std::chrono::steady_clock::now();
  std::vector<Hit> hits =
      options.backend == "embree" ? cast_rays_embree(scene, rays, options, st) : cast_opencl(scene, rays, options, st);
  st.total_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return hits;
}

}  // namespace raytree
