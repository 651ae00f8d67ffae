// sdf_test.cpp: kernels/sdf.h on the host: sphere tracing against analytic answers (an SDF sphere against
// ray_sphere, CSG membership along known rays, a plate thinner than the epsilon, grazing rays, rays that
// start on the surface) and gradient normals against analytic ones.
#include <gtest/gtest.h>

#include <glm/gtc/matrix_transform.hpp>
#include <random>

#include "kernels/sdf.h"
#include "scene/sdf_build.h"

namespace raytree {
namespace {

SdfExpr primitive(uint op, float4 params, glm::mat4 transform = glm::mat4(1.0f)) {
  SdfExpr e;
  e.op = op;
  e.params = params;
  e.transform = transform;
  return e;
}

SdfExpr operation(uint op, SdfExpr a, SdfExpr b, float k = 0.0f) {
  SdfExpr e;
  e.op = op;
  e.k = k;
  e.children = {std::move(a), std::move(b)};
  return e;
}

SdfExpr sphere(float r, glm::vec3 c = glm::vec3(0.0f)) {
  return primitive(SDF_SPHERE, make_float4(r, 0, 0, 0), glm::translate(glm::mat4(1.0f), c));
}
SdfExpr box(glm::vec3 half) { return primitive(SDF_BOX, make_float4(half.x, half.y, half.z, 0)); }

struct OneSdf {
  Scene s;
  explicit OneSdf(const SdfExpr& e, float epsilon = 0.0f) {
    SdfSettings settings;
    settings.epsilon = epsilon;
    append_sdf_object(s, e, 0, 0, settings);
  }
  const SdfObject& object() const { return s.sdf_objects[0]; }
  SdfMarch march(glm::vec3 o, glm::vec3 d, float tmin = 0.0f, float tmax = INFINITY) const {
    return sdf_march(s.sdf_nodes.data(), &s.sdf_objects[0], make_float3(o.x, o.y, o.z), make_float3(d.x, d.y, d.z),
                     tmin, tmax);
  }
  float eps(float dist) const { return sdf_epsilon(&s.sdf_objects[0], dist); }
  float distance(glm::vec3 p) const { return sdf_eval(s.sdf_nodes.data(), object().count, make_float3(p.x, p.y, p.z)); }
  glm::vec3 normal(glm::vec3 p) const {
    float3 n = sdf_normal(s.sdf_nodes.data(), object().count, make_float3(p.x, p.y, p.z), object().lo.w);
    return glm::vec3(n.x, n.y, n.z);
  }
};

// The march stops at a point 0 <= distance < eps(s) in front of the surface (never behind it: overshoots are
// stepped back). Along a ray at angle theta to the normal, that point lies at most about eps / cos(theta) before
// the exact hit; 1e-5 covers float rounding of positions of size ~5.
TEST(Sdf, SphereHitsMatchTheAnalyticSphere) {
  glm::vec3 c(0.3f, -0.2f, 0.1f);
  float r = 1.0f;
  OneSdf sdf(sphere(r, c));
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-1.3f, 1.3f);
  int hits = 0, checked_misses = 0;
  double worst = 0.0;
  for (int i = 0; i < 4000; ++i) {
    glm::vec3 o(0.5f, 0.3f, 6.0f), target = c + glm::vec3(u(rng), u(rng), 0.0f);
    glm::vec3 d = glm::normalize(target - o) * 1.7f;  // t in units of a non-unit direction
    float ta = 0.0f;
    bool analytic = ray_sphere(make_float3(o.x, o.y, o.z), make_float3(d.x, d.y, d.z), 0.0f, INFINITY,
                               make_float3(c.x, c.y, c.z), r, &ta);
    SdfMarch m = sdf.march(o, d);
    ASSERT_FALSE(std::isnan(m.t));
    ASSERT_LE(m.steps, uint(SDF_MAX_STEPS));
    float len = glm::length(d);
    if (!analytic) {
      // Rays that miss by more than the epsilon miss the SDF too.
      glm::vec3 closest = o + glm::dot(c - o, d) / glm::dot(d, d) * d;
      if (glm::length(closest - c) > r + 2.0f * sdf.eps(10.0f)) {
        EXPECT_FALSE(m.hit) << i;
        checked_misses++;
      }
      continue;
    }
    glm::vec3 p = o + ta * d, n = glm::normalize(p - c);
    float cos_theta = -glm::dot(n, d) / len;
    if (cos_theta < 0.2f) continue;  // grazing: either answer is right
    ASSERT_TRUE(m.hit) << i;
    hits++;
    float tol = sdf.eps(ta * len) / cos_theta + 1e-5f;
    double err = double(ta - m.t) * len;  // world distance the SDF hit lies before the analytic one
    EXPECT_GE(err, -1e-5) << i;
    EXPECT_LE(err, tol) << i;
    worst = std::max(worst, err);
  }
  EXPECT_GT(hits, 1500);
  EXPECT_GT(checked_misses, 500);
  std::cout << "sdf sphere: " << hits << " hits, worst " << worst << " before the analytic hit (eps0 "
            << sdf.object().lo.w << ")\n";
}

TEST(Sdf, ScaledAndRotatedFramesScaleDistancesBack) {
  // A sphere of radius 0.5 scaled by 2 is the sphere of radius 1; a rotated cube is hit on its rotated face.
  glm::mat4 scaled = glm::scale(glm::translate(glm::mat4(1.0f), glm::vec3(0, 1, 0)), glm::vec3(2.0f));
  OneSdf s(primitive(SDF_SPHERE, make_float4(0.5f, 0, 0, 0), scaled));
  SdfMarch m = s.march(glm::vec3(0, 1, 5), glm::vec3(0, 0, -1));
  ASSERT_TRUE(m.hit);
  EXPECT_NEAR(m.t, 4.0f, s.eps(5.0f) + 1e-5f);
  EXPECT_NEAR(s.distance(glm::vec3(0, 1, 3)), 2.0f, 1e-5f);
  glm::mat4 rot = glm::rotate(glm::mat4(1.0f), glm::radians(45.0f), glm::vec3(0, 1, 0));
  OneSdf cube(primitive(SDF_BOX, make_float4(1, 1, 1, 0), rot));
  SdfMarch mc = cube.march(glm::vec3(0, 0, 5), glm::vec3(0, 0, -1));
  ASSERT_TRUE(mc.hit);
  EXPECT_NEAR(mc.t, 5.0f - std::sqrt(2.0f), 2.0f * cube.eps(5.0f) + 1e-5f);  // the edge at z = sqrt(2)
}

// box(2) minus sphere(1.2), and box(2) intersected with sphere(1.2), along rays parallel to x from x = -5.
TEST(Sdf, DifferenceAndIntersectionHaveTheExpectedMembership) {
  OneSdf diff(operation(SDF_DIFFERENCE, box(glm::vec3(1.0f)), sphere(1.2f)));
  OneSdf inter(operation(SDF_INTERSECTION, box(glm::vec3(1.0f)), sphere(1.2f)));
  glm::vec3 x(1, 0, 0);
  float tol = 2.0f * diff.eps(6.0f) + 1e-5f;
  // Through the centre: the sphere removes everything of the box there; the intersection is the box face.
  EXPECT_FALSE(diff.march(glm::vec3(-5, 0, 0), x).hit);
  SdfMarch a = inter.march(glm::vec3(-5, 0, 0), x);
  ASSERT_TRUE(a.hit);
  EXPECT_NEAR(a.t, 4.0f, tol);
  // Near a corner (y = z = 0.9): outside the sphere, so the box face stays in the difference; no intersection.
  SdfMarch b = diff.march(glm::vec3(-5, 0.9f, 0.9f), x);
  ASSERT_TRUE(b.hit);
  EXPECT_NEAR(b.t, 4.0f, tol);
  EXPECT_FALSE(inter.march(glm::vec3(-5, 0.9f, 0.9f), x).hit);
  // At y = 0.8: the sphere spans |x| < sqrt(1.44 - 0.64); the difference keeps the box face, the intersection
  // starts at the sphere.
  float xs = std::sqrt(1.44f - 0.64f);
  SdfMarch c = diff.march(glm::vec3(-5, 0.8f, 0), x);
  ASSERT_TRUE(c.hit);
  EXPECT_NEAR(c.t, 4.0f, tol);
  SdfMarch d = inter.march(glm::vec3(-5, 0.8f, 0), x);
  ASSERT_TRUE(d.hit);
  EXPECT_NEAR(d.t, 5.0f - xs, 4.0f * inter.eps(6.0f) + 1e-5f);
  // The difference is hollow: a ray from inside the cavity finds the cavity wall (the sphere) from inside.
  SdfMarch e = diff.march(glm::vec3(0, 0.8f, 0), x);
  ASSERT_TRUE(e.hit);
  EXPECT_NEAR(e.t, xs, 4.0f * diff.eps(1.0f) + 1e-5f);
}

// A plate 1e-4 thick (ten times thinner than eps0 = 1e-3) is hit at every angle, over-relaxation included, within
// eps / sin(elevation) before its top face (half the thickness above its middle plane).
TEST(Sdf, APlateThinnerThanTheEpsilonIsHit) {
  OneSdf plate(box(glm::vec3(2.0f, 0.5e-4f, 2.0f)), 1e-3f);
  for (int i = 0; i <= 40; ++i) {
    float angle = glm::radians(5.0f + 2.0f * float(i));  // elevation above the plate, 5 to 85 degrees
    glm::vec3 d(std::cos(angle), -std::sin(angle), 0.0f), o = glm::vec3(-0.3f, 0, 0.2f) - 3.0f * d;
    SdfMarch m = plate.march(o, d);
    ASSERT_TRUE(m.hit) << "elevation " << glm::degrees(angle);
    EXPECT_NEAR(m.t, 3.0f, (plate.eps(3.0f) + 0.5e-4f) / std::sin(angle) + 1e-5f) << glm::degrees(angle);
  }
}

// Rays passing a sphere just outside the epsilon, and rays skimming a box face, end as misses: out of the
// bounds, or at the step cap (counted), never with a NaN.
TEST(Sdf, GrazingRaysEndAsDefinedMisses) {
  OneSdf s(sphere(1.0f));
  for (float gap : {2e-3f, 1e-2f, 1e-1f}) {
    float yz = (1.0f + gap) / std::sqrt(2.0f);  // the ray passes the centre at 1 + gap, inside the bounds
    SdfMarch m = s.march(glm::vec3(-5, yz, yz), glm::vec3(1, 0, 0));
    EXPECT_FALSE(m.hit) << gap;
    EXPECT_TRUE(m.marched);
    EXPECT_LE(m.steps, uint(SDF_MAX_STEPS));
    EXPECT_FALSE(std::isnan(m.t));
  }
  OneSdf b(box(glm::vec3(1.0f)), 1e-4f);
  SdfMarch skim = b.march(glm::vec3(-1.05f, 1.0002f, 0), glm::vec3(1, 0, 0));  // 2 eps0 above the top face
  EXPECT_FALSE(skim.hit);
  EXPECT_TRUE(skim.capped);
  EXPECT_EQ(skim.steps, uint(SDF_MAX_STEPS));
  uint counters[NUM_SDF_COUNTERS] = {};
  sdf_count(counters, skim);
  sdf_count(counters, b.march(glm::vec3(0, 5, 0), glm::vec3(0, -1, 0)));
  EXPECT_EQ(counters[COUNTER_SDF_MARCHES], 2u);
  EXPECT_EQ(counters[COUNTER_SDF_CAPPED], 1u);
  EXPECT_EQ(counters[COUNTER_SDF_MAX_STEPS], uint(SDF_MAX_STEPS));
  EXPECT_GT(counters[COUNTER_SDF_STEPS], uint(SDF_MAX_STEPS));
}

// Secondary rays start on the surface: leaving it they must not re-hit it; going in, they find the far side.
TEST(Sdf, RaysStartingOnTheSurfaceDoNotReHitIt) {
  OneSdf s(sphere(1.0f));
  glm::vec3 p(0, 0, 1.0f);  // on the surface
  for (glm::vec3 d : {glm::vec3(0, 0, 1), glm::normalize(glm::vec3(1, 0, 1)), glm::normalize(glm::vec3(0, 3, 1))})
    EXPECT_FALSE(s.march(p, d).hit) << d.x << " " << d.y << " " << d.z;
  SdfMarch in = s.march(p, glm::vec3(0, 0, -1));  // a refraction ray through the centre
  ASSERT_TRUE(in.hit);
  EXPECT_NEAR(in.t, 2.0f, s.eps(2.0f) + 1e-5f);
  glm::vec3 slant = glm::normalize(glm::vec3(0.6f, 0, -1));
  SdfMarch chord = s.march(p, slant);
  ASSERT_TRUE(chord.hit);
  EXPECT_NEAR(chord.t, 2.0f * glm::dot(-p, slant), 4.0f * s.eps(2.0f) + 1e-5f);
  // A concave surface: a ray leaving the cavity wall of box minus sphere crosses the cavity to its other side.
  OneSdf cavity(operation(SDF_DIFFERENCE, box(glm::vec3(2.0f)), sphere(1.0f)));
  SdfMarch across = cavity.march(glm::vec3(0, 0, 1.0f), glm::vec3(0, 0, -1));
  ASSERT_TRUE(across.hit);
  EXPECT_NEAR(across.t, 2.0f, cavity.eps(2.0f) + 1e-5f);
}

TEST(Sdf, GradientNormalsMatchAnalyticOnes) {
  OneSdf s(sphere(1.0f, glm::vec3(0.2f, 0.1f, -0.3f)));
  std::mt19937 rng(3);
  std::normal_distribution<float> g;
  for (int i = 0; i < 200; ++i) {
    glm::vec3 n = glm::normalize(glm::vec3(g(rng), g(rng), g(rng))), p = glm::vec3(0.2f, 0.1f, -0.3f) + n;
    EXPECT_GT(glm::dot(s.normal(p), n), 1.0f - 1e-5f) << i;
  }
  OneSdf b(box(glm::vec3(1.0f, 0.5f, 2.0f)));
  struct Face {
    glm::vec3 p, n;
  } faces[] = {{{1, 0.1f, 0.3f}, {1, 0, 0}},   {{-1, 0.2f, -1}, {-1, 0, 0}}, {{0.3f, 0.5f, 1}, {0, 1, 0}},
               {{0.5f, -0.5f, 0}, {0, -1, 0}}, {{0.1f, 0, 2}, {0, 0, 1}},    {{-0.4f, 0.2f, -2}, {0, 0, -1}}};
  for (const Face& f : faces) EXPECT_GT(glm::dot(b.normal(f.p), f.n), 1.0f - 1e-5f) << f.n.x << f.n.y << f.n.z;
}

TEST(Sdf, EveryPrimitiveMeasuresItsOwnDistance) {
  struct Case {
    uint op;
    float4 params;
    glm::vec3 p;
    float expected;
  } cases[] = {
      {SDF_ROUNDED_BOX, make_float4(1, 1, 1, 0.25f), {2, 0, 0}, 1.0f},
      {SDF_ROUNDED_BOX,
       make_float4(1, 1, 1, 0.25f),
       {2, 2, 0},
       std::sqrt(2.0f) * 1.25f - 0.25f},  // past the rounded edge
      {SDF_TORUS, make_float4(1, 0.25f, 0, 0), {0, 0, 0}, 0.75f},
      {SDF_TORUS, make_float4(1, 0.25f, 0, 0), {1, 1, 0}, 0.75f},
      {SDF_CYLINDER, make_float4(0.5f, 1, 0, 0), {2, 0, 0}, 1.5f},
      {SDF_CYLINDER, make_float4(0.5f, 1, 0, 0), {0, 3, 0}, 2.0f},
      {SDF_CYLINDER, make_float4(0.5f, 1, 0, 0), {0, 0, 0}, -0.5f},
      {SDF_CAPSULE, make_float4(0.5f, 1, 0, 0), {0, 3, 0}, 1.5f},
      {SDF_CAPSULE, make_float4(0.5f, 1, 0, 0), {2, 0.5f, 0}, 1.5f},
  };
  for (const Case& c : cases) {
    OneSdf s(primitive(c.op, c.params));
    EXPECT_NEAR(s.distance(c.p), c.expected, 1e-5f) << "op " << c.op;
  }
  // The smooth union dips below the plain union by at most k / 4, where the operands are equally near.
  OneSdf hard(operation(SDF_UNION, sphere(1, glm::vec3(-1.5f, 0, 0)), sphere(1, glm::vec3(1.5f, 0, 0))));
  OneSdf smooth(operation(SDF_SMOOTH_UNION, sphere(1, glm::vec3(-1.5f, 0, 0)), sphere(1, glm::vec3(1.5f, 0, 0)), 0.4f));
  EXPECT_NEAR(hard.distance(glm::vec3(0)) - smooth.distance(glm::vec3(0)), 0.1f, 1e-5f);
  EXPECT_NEAR(smooth.distance(glm::vec3(-3, 0, 0)), 0.5f, 1e-5f);  // far from the seam: the plain distance
}

}  // namespace
}  // namespace raytree
