// cast_embree.h: the Embree side of ray queries: closest or any hit of arbitrary rays through EmbreeScene's
// rtcIntersect1 / rtcOccluded1, over all cores with TBB. An EmbreeCaster keeps its device and committed scene, so
// repeated casts (the library's Scene::cast) pay for the BVH once, as RayCaster does on OpenCL.
#pragma once

#include <vector>

#include "bvh/embree_device.h"
#include "embree/embree_scene.h"
#include "render/ray_query.h"

namespace raytree {

class EmbreeCaster {
 public:
  EmbreeCaster(const Scene& scene, bool watertight_triangles);
  // One Hit per ray, as RayCaster::cast; st.kernel_ms is the parallel loop's wall time.
  std::vector<Hit> cast(const std::vector<Ray>& rays, bool any_hit, CastStats& st) const;

 private:
  EmbreeDevice device_;
  EmbreeScene scene_;
  bool watertight_;
};

// One cast through a fresh EmbreeCaster (raytree cast, the tests).
std::vector<Hit> cast_rays_embree(const Scene& scene, const std::vector<Ray>& rays, const CastOptions& o,
                                  CastStats& st);

}  // namespace raytree
