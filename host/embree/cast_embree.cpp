// cast_embree.cpp: see cast_embree.h.
#include "embree/cast_embree.h"

#include <tbb/parallel_for.h>
#include <chrono>

#include "embree/embree_scene.h"

namespace raytree {

std::vector<Hit> cast_rays_embree(const Scene& scene, const std::vector<Ray>& rays, const CastOptions& o,
                                  CastStats& st) {
  st.device = std::string("Embree " RTC_VERSION_STRING " on the host CPU (TBB, robust mode") +
              (o.embree_watertight ? ", raytree's watertight triangles)" : ")");
  EmbreeDevice device;
  EmbreeScene rtc(device, scene, o.embree_watertight);
  std::vector<Hit> hits(rays.size());
  auto t0 = std::chrono::steady_clock::now();
  tbb::parallel_for(size_t(0), rays.size(), [&](size_t i) { hits[i] = rtc.intersect(rays[i], o.any_hit); });
  st.kernel_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  device.check("casting rays");
  return hits;
}

}  // namespace raytree
