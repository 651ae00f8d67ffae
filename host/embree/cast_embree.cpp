// cast_embree.cpp: see cast_embree.h.
#include "embree/cast_embree.h"

#include <tbb/parallel_for.h>
#include <chrono>

#include "embree/embree_scene.h"

namespace raytree {

EmbreeCaster::EmbreeCaster(const Scene& scene, bool watertight_triangles)
    : scene_(device_, scene, watertight_triangles), watertight_(watertight_triangles) {}

std::vector<Hit> EmbreeCaster::cast(const std::vector<Ray>& rays, bool any_hit, CastStats& st) const {
  st.device = std::string("Embree " RTC_VERSION_STRING " on the host CPU (TBB, robust mode") +
              (watertight_ ? ", raytree's watertight triangles)" : ")");
  std::vector<Hit> hits(rays.size());
  auto t0 = std::chrono::steady_clock::now();
  tbb::parallel_for(size_t(0), rays.size(), [&](size_t i) { hits[i] = scene_.intersect(rays[i], any_hit); });
  st.kernel_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  device_.check("casting rays");
  return hits;
}

std::vector<Hit> cast_rays_embree(const Scene& scene, const std::vector<Ray>& rays, const CastOptions& o,
                                  CastStats& st) {
  return EmbreeCaster(scene, o.embree_watertight).cast(rays, o.any_hit, st);
}

}  // namespace raytree
