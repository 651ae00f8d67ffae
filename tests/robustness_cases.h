// robustness_cases.h: the numerical hard cases of ../shared/ROBUSTNESS.md as data: a scene, rays, and
// the rule that says which answers are wrong. The tests (tests/host/query/robustness_test.cpp) require zero
// failures on every backend; bench/robustness_report.cpp prints failures and errors against float64.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "query/cast.h"
#include "scene/scene.h"

namespace raytree::robustness {

struct Case {
  std::string name;
  Scene scene;
  std::vector<Ray> rays;
  bool any_hit = false;
  std::vector<unsigned char> at_vertex;  // watertight cases: 1 for rays aimed exactly at a mesh vertex
  // The number of wrong answers (leaks, false hits, missed hits, hits off the surface).
  std::function<size_t(const Scene&, const std::vector<Ray>&, const std::vector<Hit>&)> failures;
};

// 1. Rays from inside a closed tessellated sphere aimed exactly at its vertices and edge midpoints, from
//    `origins` points inside; the sphere centred at `center`. Every ray must hit.
Case watertight_sphere(glm::vec3 center, float radius, int origins);

// 2. Axis-parallel rays (other components +0, -0, +-1e-40) from origins on the internal grid planes of a
//    subdivided closed unit cube (where BVH node faces lie): each must hit the face it travels to, at the
//    right distance (a ray starting exactly on a face hits it at t = 0: tmin is inclusive); the same rays outside the
//    cube, passing along it, must miss.
Case slab_axis_parallel();

// 3. Shadow rays from points on a lit plane at `offset` from the origin, leaving by offset_ray: none may
//    hit the plane (acne); points beside a thin wall standing on the plane, in its shadow, must stay shadowed
//    (contact shadows, in the near half of the 2-unit-long shadow). Geometry scales with the offset so that it stays
//    representable.
Case self_intersection(float offset);

// 3b. Rays from points 1e-6 to 1e-3 off a sliver triangle (10.9 by 0.013, from Sponza), leaving it and coming back:
//    the sign of t at the plane, not the watertight test's rounded t, decides (a leaving ray misses; a returning ray
//    hits where its crossing is inside the triangle by a margin, and misses where it is outside by one).
Case sliver_crossings();

// 4. A unit sphere 1e4 away: rays across its disc must hit or miss as the exact (double) answer says, away
//    from the silhouette; hits must lie on the sphere. And a 1e4-radius sphere seen from 1 unit above.
Case small_far_sphere();
Case huge_near_sphere();

// 6. Thousands of identical triangles, NaN/inf and degenerate ones (dropped before the build), and rays
//    with NaN/inf components or zero directions, which must be misses.
Case invalid_geometry_and_rays();

std::vector<Case> all_cases();

}  // namespace raytree::robustness
