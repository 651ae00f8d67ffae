// cast_embree.h: the Embree side of ray queries: closest or any hit of arbitrary rays through EmbreeScene's
// rtcIntersect1 / rtcOccluded1, over all cores with TBB.
#pragma once

#include <vector>

#include "render/ray_query.h"

namespace raytree {

// One Hit per ray, as RayCaster::cast; st.kernel_ms is the parallel loop's wall time.
std::vector<Hit> cast_rays_embree(const Scene& scene, const std::vector<Ray>& rays, const CastOptions& o,
                                  CastStats& st);

}  // namespace raytree
