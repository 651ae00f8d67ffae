// cast.h: ray queries on a scene's geometry (`raytree cast`): closest or any hit of arbitrary rays, on an
// OpenCL device in float32 or float64 (opencl/ray_caster.h), or on the Embree path (embree/cast_embree.h).
// Camera and lights are ignored.
#pragma once

#include <vector>

#include "render/ray_query.h"

namespace raytree {

// One Hit per ray (prim == PRIM_NONE for a miss). Rays with NaN/inf components, zero directions or
// tmin > tmax are misses.
std::vector<Hit> cast_rays(const Scene& scene, const std::vector<Ray>& rays, const CastOptions& options,
                           CastStats* stats = nullptr);

}  // namespace raytree
