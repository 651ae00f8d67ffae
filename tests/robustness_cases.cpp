// robustness_cases.cpp: see robustness_cases.h. Every expected answer is computed here, on the host, from
// the construction of the case (in double where it matters), never from a backend.
#include "robustness_cases.h"

#include <cmath>
#include <map>
#include <sstream>

#include "kernels/intersect.h"

namespace raytree::robustness {
namespace {

constexpr float kMiss = NAN;         // expected: no hit
constexpr float kAnyHit = INFINITY;  // expected: a hit, at any distance

unsigned next(unsigned& seed) { return seed = seed * 1664525u + 1013904223u; }
float uniform(unsigned& seed) { return float(next(seed) >> 8) / float(1 << 24); }

Ray ray(glm::vec3 o, glm::vec3 d, float tmin = 0.0f, float tmax = INFINITY) {
  return Ray{make_float4(o.x, o.y, o.z, tmin), make_float4(d.x, d.y, d.z, tmax)};
}

// Wrong answers against expected distances (kMiss, kAnyHit, or t within rel_tol).
auto expect_distances(std::vector<float> expected, float rel_tol) {
  return [expected, rel_tol](const Scene&, const std::vector<Ray>&, const std::vector<Hit>& hits) {
    size_t wrong = 0;
    for (size_t i = 0; i < hits.size(); ++i) {
      bool hit = hits[i].prim != PRIM_NONE;
      float e = expected[i];
      if (std::isnan(e))
        wrong += hit;
      else if (std::isinf(e))
        wrong += !hit;
      else
        wrong += !hit || !(std::fabs(hits[i].t - e) <= rel_tol * std::fmax(1.0f, std::fabs(e)));
    }
    return wrong;
  };
}

Scene empty_scene(const std::string& name) {
  Scene s;
  s.path = name;
  default_material_index(s);
  s.object_names.push_back(name);
  return s;
}

void add_quad(Scene& s, glm::vec3 a, glm::vec3 b, glm::vec3 c, glm::vec3 d) {
  s.triangles.push_back(make_triangle(to_float4(a), to_float4(b), to_float4(c), 0, 0));
  s.triangles.push_back(make_triangle(to_float4(a), to_float4(c), to_float4(d), 0, 0));
}

// A UV sphere whose triangles share their vertices bit for bit.
std::vector<glm::vec3> sphere_mesh(Scene& s, glm::vec3 c, float r, int rings, int segs,
                                   std::vector<std::pair<int, int>>& edges) {
  std::vector<glm::vec3> v;
  v.push_back(c + glm::vec3(0, r, 0));
  for (int i = 1; i < rings; ++i)
    for (int j = 0; j < segs; ++j) {
      double th = M_PI * i / rings, ph = 2 * M_PI * j / segs;
      v.push_back(c + glm::vec3(float(r * std::sin(th) * std::cos(ph)), float(r * std::cos(th)),
                                float(r * std::sin(th) * std::sin(ph))));
    }
  v.push_back(c + glm::vec3(0, -r, 0));
  int south = int(v.size()) - 1;
  auto at = [&](int i, int j) { return 1 + (i - 1) * segs + (j % segs); };
  std::map<std::pair<int, int>, int> edge_set;
  auto tri = [&](int a, int b, int d) {
    s.triangles.push_back(
        make_triangle(to_float4(v[size_t(a)]), to_float4(v[size_t(b)]), to_float4(v[size_t(d)]), 0, 0));
    for (auto [p, q] : {std::pair{a, b}, std::pair{b, d}, std::pair{d, a}})
      edge_set[{std::min(p, q), std::max(p, q)}] = 1;
  };
  for (int j = 0; j < segs; ++j) {
    tri(0, at(1, j + 1), at(1, j));
    tri(south, at(rings - 1, j), at(rings - 1, j + 1));
    for (int i = 1; i + 1 < rings; ++i) {
      tri(at(i, j), at(i, j + 1), at(i + 1, j + 1));
      tri(at(i, j), at(i + 1, j + 1), at(i + 1, j));
    }
  }
  for (const auto& e : edge_set) edges.push_back(e.first);
  return v;
}

}  // namespace

Case watertight_sphere(glm::vec3 center, float radius, int origins) {
  Case c;
  std::ostringstream name;
  name << "watertight sphere at (" << center.x << ", " << center.y << ", " << center.z << ")";
  c.name = name.str();
  c.scene = empty_scene(c.name);
  std::vector<std::pair<int, int>> edges;
  std::vector<glm::vec3> v = sphere_mesh(c.scene, center, radius, 48, 96, edges);
  std::vector<glm::vec3> targets = v;
  for (auto [a, b] : edges) targets.push_back((v[size_t(a)] + v[size_t(b)]) * 0.5f);
  unsigned seed = 7;
  for (int k = 0; k < origins; ++k) {
    glm::vec3 o = center;
    if (k > 0) {
      glm::vec3 dir(uniform(seed) - 0.5f, uniform(seed) - 0.5f, uniform(seed) - 0.5f);
      o = center + (0.6f * radius * uniform(seed)) * glm::normalize(dir);
    }
    for (size_t i = 0; i < targets.size(); ++i) {
      c.rays.push_back(ray(o, targets[i] - o));
      c.at_vertex.push_back(i < v.size());
    }
  }
  c.failures = expect_distances(std::vector<float>(c.rays.size(), kAnyHit), 0.0f);
  return c;
}

Case slab_axis_parallel() {
  Case c;
  c.name = "axis-parallel rays along BVH node faces";
  c.scene = empty_scene(c.name);
  const int n = 8;
  for (int axis = 0; axis < 3; ++axis)
    for (int side = 0; side < 2; ++side)
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
          auto p = [&](int a, int b) {
            glm::vec3 q;
            q[axis] = float(side);
            q[(axis + 1) % 3] = float(a) / n;
            q[(axis + 2) % 3] = float(b) / n;
            return q;
          };
          add_quad(c.scene, p(i, j), p(i + 1, j), p(i + 1, j + 1), p(i, j + 1));
        }
  std::vector<float> expected;
  auto add = [&](glm::vec3 o, glm::vec3 d, float e) {
    c.rays.push_back(ray(o, d));
    expected.push_back(e);
  };
  const float others[] = {0.0f, -0.0f, 1e-40f, -1e-40f};
  for (int axis = 0; axis < 3; ++axis)
    for (float sign : {1.0f, -1.0f})
      for (float e1 : others)
        for (float e2 : others)
          for (int k = 1; k < n; ++k)          // on the internal grid planes, where node faces lie
            for (int m = 1; m < 2 * n; ++m) {  // on grid lines (even m) and between them (odd m)
              glm::vec3 d, o;
              d[axis] = sign;
              d[(axis + 1) % 3] = e1;
              d[(axis + 2) % 3] = e2;
              o[(axis + 1) % 3] = float(k) / n;
              o[(axis + 2) % 3] = float(m) / (2 * n);
              o[axis] = 0.5f;  // from inside the cube (and inside every box on the way)
              add(o, d, 0.5f);
              o[axis] = sign > 0 ? 0.0f : 1.0f;  // from exactly on a face, into the cube: that face, at t = 0
              add(o, d, 0.0f);
              o[(axis + 1) % 3] = -0.25f;  // beside the cube, along it, from outside: a miss
              o[axis] = 0.5f - 2.5f * sign;
              add(o, d, kMiss);
            }
  c.failures = expect_distances(expected, 1e-6f);
  return c;
}

Case self_intersection(float offset) {
  Case c;
  std::ostringstream name;
  name << "shadow acne and contact shadows at " << offset;
  c.name = name.str();
  c.scene = empty_scene(c.name);
  c.any_hit = true;
  float s = std::fmax(1.0f, offset * 1e-4f);  // keeps every feature many ulps wide
  glm::vec3 C(offset, 0.5f * offset, -0.25f * offset);
  // The plane: a 4x4 grid of quads, 40 s wide.
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      auto p = [&](int a, int b) { return C + s * glm::vec3(-20.0f + 10.0f * a, 0.0f, -20.0f + 10.0f * b); };
      add_quad(c.scene, p(i, j), p(i, j + 1), p(i + 1, j + 1), p(i + 1, j));
    }
  // A thin wall standing on it: 10 s long (x), 2 s high, 0.02 s thick (z).
  glm::vec3 lo = C + s * glm::vec3(-5.0f, 0.0f, -0.01f), hi = C + s * glm::vec3(5.0f, 2.0f, 0.01f);
  auto corner = [&](int x, int y, int z) { return glm::vec3(x ? hi.x : lo.x, y ? hi.y : lo.y, z ? hi.z : lo.z); };
  int faces[6][4][3] = {{{0, 0, 0}, {0, 1, 0}, {1, 1, 0}, {1, 0, 0}}, {{0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}},
                        {{0, 0, 0}, {0, 0, 1}, {0, 1, 1}, {0, 1, 0}}, {{1, 0, 0}, {1, 1, 0}, {1, 1, 1}, {1, 0, 1}},
                        {{0, 1, 0}, {0, 1, 1}, {1, 1, 1}, {1, 1, 0}}, {{0, 0, 0}, {1, 0, 0}, {1, 0, 1}, {0, 0, 1}}};
  for (auto& f : faces)
    add_quad(c.scene, corner(f[0][0], f[0][1], f[0][2]), corner(f[1][0], f[1][1], f[1][2]),
             corner(f[2][0], f[2][1], f[2][2]), corner(f[3][0], f[3][1], f[3][2]));
  glm::vec3 light = glm::normalize(glm::vec3(0.0f, 1.0f, 1.0f));  // shadows fall toward -z, 2 s long
  std::vector<float> expected;
  unsigned seed = 11;
  auto shadow_ray = [&](float x, float z, bool shadowed) {
    // The point as shading computes it: barycentric interpolation on the plane triangle under it.
    glm::vec3 target = C + s * glm::vec3(x, 0.0f, z);
    glm::vec3 a = C + s * glm::vec3(-20.0f + 10.0f * std::floor((x + 20.0f) / 10.0f), 0.0f,
                                    -20.0f + 10.0f * std::floor((z + 20.0f) / 10.0f));
    glm::vec3 b = a + glm::vec3(0.0f, 0.0f, 10.0f * s), d = a + glm::vec3(10.0f * s, 0.0f, 0.0f);
    float u = (target.z - a.z) / (10.0f * s), v = (target.x - a.x) / (10.0f * s);
    glm::vec3 p = (1.0f - u - v) * a + u * b + v * d;
    float3 o = offset_ray(make_float3(p.x, p.y, p.z), make_float3(0.0f, 1.0f, 0.0f));
    c.rays.push_back(ray(glm::vec3(o.x, o.y, o.z), light));
    expected.push_back(shadowed ? kAnyHit : kMiss);
  };
  for (int k = 0; k < 20000; ++k) {  // open ground, away from the wall and its shadow
    float x = -19.0f + 38.0f * uniform(seed), z = -19.0f + 38.0f * uniform(seed);
    if (std::fabs(x) < 6.0f && z < 0.5f && z > -3.0f) continue;
    shadow_ray(x, z, false);
  }
  for (float delta : {1e-3f, 1e-2f, 0.1f, 0.5f, 1.0f})  // beside the wall's foot, in the near half of its shadow
    for (int k = 0; k < 200; ++k) shadow_ray(-4.5f + 9.0f * uniform(seed), -0.01f - delta, true);
  c.failures = expect_distances(expected, 0.0f);
  return c;
}

namespace {

// The t where the line o + t d crosses the plane of (p0, p1, p2), in double from the float inputs, and whether its sign
// is certain there (Shewchuk's orient3d bound in double, doubled).
double plane_t(glm::vec3 o, glm::vec3 d, glm::vec3 p0, glm::vec3 p1, glm::vec3 p2, bool& certain) {
  auto triple = [](glm::dvec3 a, glm::dvec3 b, glm::dvec3 c, double& bound) {
    glm::dvec3 p = glm::abs(a), q = glm::abs(b), r = glm::abs(c);
    bound =
        16.0 * 0x1p-53 * glm::dot(p, glm::dvec3(q.y * r.z + q.z * r.y, q.z * r.x + q.x * r.z, q.x * r.y + q.y * r.x));
    return glm::dot(a, glm::cross(b, c));
  };
  glm::dvec3 O(o), D(d), P0(p0), P1(p1), P2(p2);
  double side_bound, facing_bound;
  double side = triple(P0 - O, P1 - O, P2 - O, side_bound), facing = triple(D, P1 - P0, P2 - P0, facing_bound);
  certain = std::fabs(side) > side_bound && std::fabs(facing) > facing_bound;
  return side / facing;
}

}  // namespace

Case sliver_crossings() {
  Case c;
  c.name = "rays leaving and reaching a sliver triangle";
  c.scene = empty_scene(c.name);
  // Triangle 9888 of Sponza (../shared/scenes/sponza_dabrovic), 10.9 long and 0.013 wide.
  const glm::vec3 p0(-10.88875961303711f, 5.745312213897705f, 2.497488021850586f),
      p1(-10.885309219360352f, 5.758312225341797f, 2.494036912918091f),
      p2(0.007240000180900097f, 5.758312225341797f, 2.4940381050109863f);
  c.scene.triangles.push_back(make_triangle(to_float4(p0), to_float4(p1), to_float4(p2), 0, 0));
  glm::dvec3 n = glm::normalize(glm::cross(glm::dvec3(p1) - glm::dvec3(p0), glm::dvec3(p2) - glm::dvec3(p0)));
  std::vector<float> expected;
  auto add = [&](glm::vec3 o, glm::vec3 d) {
    bool certain = false;
    double t = plane_t(o, d, p0, p1, p2, certain);
    if (!certain) return;
    if (t < 0.0) {  // behind the origin: a miss
      c.rays.push_back(ray(o, d));
      expected.push_back(kMiss);
      return;
    }
    // In front: a hit where the crossing is inside the triangle by a margin, a miss where it is outside by one.
    glm::dvec3 x = glm::dvec3(o) + t * glm::dvec3(d), e1 = glm::dvec3(p1) - glm::dvec3(p0),
               e2 = glm::dvec3(p2) - glm::dvec3(p0), w = x - glm::dvec3(p0);
    double d11 = glm::dot(e1, e1), d12 = glm::dot(e1, e2), d22 = glm::dot(e2, e2), det = d11 * d22 - d12 * d12;
    double b1 = (d22 * glm::dot(w, e1) - d12 * glm::dot(w, e2)) / det,
           b2 = (d11 * glm::dot(w, e2) - d12 * glm::dot(w, e1)) / det, b0 = 1.0 - b1 - b2;
    double inside = std::fmin(b0, std::fmin(b1, b2));
    if (std::fabs(inside) < 1e-3) return;
    c.rays.push_back(ray(o, d));
    expected.push_back(inside > 0.0 ? kAnyHit : kMiss);
  };
  // The recorded shadow ray that float32's watertight t put on the triangle (t +2.1e-6; exactly, -9.6e-5), and back.
  const glm::vec3 o(-5.0914526f, 5.75698233f, 2.49432349f), d(-0.689999044f, -0.416818887f, -0.591746032f);
  add(o, d);
  add(o, -d);
  unsigned seed = 17;
  for (int k = 0; k < 3000; ++k) {
    double u = 0.02 + 0.96 * uniform(seed), v = (0.02 + 0.96 * uniform(seed)) * (1.0 - u);
    glm::dvec3 q = (1.0 - u - v) * glm::dvec3(p0) + u * glm::dvec3(p1) + v * glm::dvec3(p2);
    double h = std::pow(10.0, -6.0 + 3.0 * uniform(seed));  // 1e-6 to 1e-3 off the plane
    glm::dvec3 dir(uniform(seed) - 0.5, uniform(seed) - 0.5, uniform(seed) - 0.5);
    if (glm::length(dir) < 0.05) continue;
    dir = glm::normalize(dir);
    glm::vec3 from(q + (glm::dot(dir, n) > 0.0 ? h : -h) * n), away(dir);
    add(from, away);   // leaving: the plane is behind
    add(from, -away);  // reaching it 1e-6 to 1e-3 away (further at grazing angles)
  }
  c.failures = expect_distances(expected, 0.0f);
  return c;
}

// The exact (double) nearest positive root of |o + t d - center| = r, or NaN.
double exact_sphere_t(glm::dvec3 o, glm::dvec3 d, glm::dvec3 center, double r) {
  glm::dvec3 f = o - center;
  double a = glm::dot(d, d), b = -glm::dot(f, d);
  glm::dvec3 l = f + (b / a) * d;
  double disc = a * (r * r - glm::dot(l, l));
  if (disc < 0) return NAN;
  double q = b + std::copysign(std::sqrt(disc), b), t0 = (glm::dot(f, f) - r * r) / q, t1 = q / a;
  double lo = std::fmin(t0, t1), hi = std::fmax(t0, t1);
  return lo > 0 ? lo : (hi > 0 ? hi : NAN);
}

Case sphere_case(const std::string& name, glm::vec3 center, float r, glm::vec3 origin, std::vector<glm::vec3> dirs,
                 float rel_tol) {
  Case c;
  c.name = name;
  c.scene = empty_scene(name);
  Sphere sp{};
  sp.center_radius = to_float4(center, r);
  c.scene.spheres.push_back(sp);
  std::vector<float> expected;
  for (const glm::vec3& d : dirs) {
    double t = exact_sphere_t(glm::dvec3(origin), glm::dvec3(d), glm::dvec3(center), double(r));
    glm::dvec3 rel = glm::dvec3(center) - glm::dvec3(origin);
    double dist = glm::length(glm::cross(rel, glm::dvec3(d))) / glm::length(glm::dvec3(d));
    if (std::fabs(dist - r) < 1e-4 * r) continue;  // too close to the silhouette to call
    c.rays.push_back(ray(origin, d));
    expected.push_back(std::isnan(t) ? kMiss : float(t));
  }
  c.failures = expect_distances(expected, rel_tol);
  return c;
}

Case small_far_sphere() {
  std::vector<glm::vec3> dirs;
  for (int i = 0; i < 200; ++i)
    for (int j = 0; j < 200; ++j) dirs.push_back(glm::vec3(-1.5f + 3.0f * i / 199.0f, -1.5f + 3.0f * j / 199.0f, 1e4f));
  // t is about 1e4 in units of these directions' length ~1e4: 1 part in 1e6 is 100 float ulps.
  return sphere_case("unit sphere 1e4 away", glm::vec3(0.0f, 0.0f, 1e4f), 1.0f, glm::vec3(0.0f), dirs, 1e-6f);
}

Case huge_near_sphere() {
  std::vector<glm::vec3> dirs;
  for (int i = 0; i < 200; ++i)
    for (int j = 0; j < 200; ++j)
      dirs.push_back(glm::vec3(-30.0f + 60.0f * i / 199.0f, -1.0f, -30.0f + 60.0f * j / 199.0f));
  // Hits 1 to ~30 units away on a sphere of radius 1e4: the coordinates' ulp (1e-3) bounds the accuracy.
  return sphere_case("radius-1e4 sphere seen from 1 unit above", glm::vec3(0.0f, -1e4f, 0.0f), 1e4f,
                     glm::vec3(0.0f, 1.0f, 0.0f), dirs, 1e-3f);
}

Case invalid_geometry_and_rays() {
  Case c;
  c.name = "identical, non-finite and degenerate triangles; NaN/inf rays";
  c.scene = empty_scene(c.name);
  for (int i = 0; i < 5000; ++i) add_quad(c.scene, {0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0});
  float nan = std::nanf(""), inf = INFINITY;
  for (int i = 0; i < 10; ++i) {
    add_quad(c.scene, {nan, 0, 0}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1});
    add_quad(c.scene, {inf, 0, 0}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1});
    c.scene.triangles.push_back(
        make_triangle(make_float4(0, 0, 2, 0), make_float4(1, 1, 2, 0), make_float4(2, 2, 2, 0), 0, 0));
  }
  std::vector<float> expected;
  unsigned seed = 3;
  for (int i = 0; i < 200; ++i) {
    glm::vec3 o(uniform(seed), uniform(seed), 5.0f);
    c.rays.push_back(ray(o, {0, 0, -1}));
    expected.push_back(5.0f);
    c.rays.push_back(ray(o + glm::vec3(2.0f, 0, 0), {0, 0, -1}));
    expected.push_back(kMiss);
  }
  glm::vec3 o(0.5f, 0.5f, 5.0f), d(0, 0, -1);
  for (Ray r : {ray({nan, 0.5f, 5}, d), ray(o, {0, nan, -1}), ray({inf, 0.5f, 5}, d), ray(o, {0, 0, -inf}),
                ray(o, {0, 0, 0}), ray(o, d, 3.0f, 2.0f), ray(o, d, nan, inf), ray(o, d, 0.0f, nan)}) {
    c.rays.push_back(r);
    expected.push_back(kMiss);
  }
  c.failures = expect_distances(expected, 1e-6f);
  return c;
}

std::vector<Case> all_cases() {
  std::vector<Case> cases;
  cases.push_back(watertight_sphere({0.0f, 0.0f, 0.0f}, 1.0f, 56));
  cases.push_back(watertight_sphere({148376.0f, 1234.0f, -223423.0f}, 10.0f, 56));
  cases.push_back(slab_axis_parallel());
  for (float offset : {0.0f, 1e2f, 1e4f, 1e5f, 1e6f}) cases.push_back(self_intersection(offset));
  cases.push_back(sliver_crossings());
  cases.push_back(small_far_sphere());
  cases.push_back(huge_near_sphere());
  cases.push_back(invalid_geometry_and_rays());
  return cases;
}

}  // namespace raytree::robustness
