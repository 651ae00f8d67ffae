// microfacet_test.cpp: the Cook-Torrance model of kernels/microfacet.h and its sampling, on the host: D normalises
// over the hemisphere, the BRDF is reciprocal, no lobe returns more energy than it receives (white furnace, and every
// sample's weight), and the estimators of distribution ray tracing converge to the numerically integrated BRDF.
// Also the stratified pattern of kernels/random.h.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "kernels/ray_tree.h"
#include "kernels/shade.h"

namespace raytree {
namespace {

constexpr double kPi = 3.14159265358979323846;

float3 direction(double theta, double phi) {
  return make_float3(float(std::sin(theta) * std::cos(phi)), float(std::sin(theta) * std::sin(phi)),
                     float(std::cos(theta)));
}

Microfacet params(float3 base, float metallic, float roughness, float transmission = 0.0f) {
  Microfacet p = microfacet_none();
  p.base = base;
  p.metallic = metallic;
  p.roughness = roughness;
  p.alpha = roughness * roughness;
  p.f0 = microfacet_f0(1.5f, 1.0f);
  p.f90 = 1.0f;
  p.transmission = transmission;
  p.ior = 1.5f;
  p.exact_fresnel = transmission > 0.0f;
  return p;
}

// The integral over the hemisphere around +z of g(direction), by the midpoint rule in (cos theta, phi): exact for
// the smooth integrands here to far better than the tolerances below at this resolution.
template <class G>
double hemisphere_integral(G g, int n_theta = 1024, int n_phi = 256) {
  double sum = 0.0;
  for (int i = 0; i < n_theta; ++i) {
    double mu = (i + 0.5) / n_theta;  // cos theta: dw = d(mu) d(phi)
    double theta = std::acos(mu);
    for (int j = 0; j < n_phi; ++j) sum += g(direction(theta, (j + 0.5) * 2.0 * kPi / n_phi));
  }
  return sum * (1.0 / n_theta) * (2.0 * kPi / n_phi);
}

const float kRoughness[] = {0.05f, 0.1f, 0.25f, 0.5f, 0.75f, 1.0f};

TEST(Microfacet, DistributionNormalisesOverTheHemisphere) {
  for (float r : kRoughness) {
    double a2 = double(r) * r * r * r;
    // int D(h) (n.h) dw_h = 2 pi int D(mu) mu dmu (D is isotropic), with mu = 1 - x on a geometric grid of x from
    // 1e-12 to 1 (trapezoids), fine enough for the sharp peak of small alphas.
    double sum = 0.0;
    const int n = 200000;
    double ratio = std::pow(1e12, 1.0 / n), x0 = 1e-12, f0 = ggx_d(float(1.0 - x0), float(a2)) * (1.0 - x0);
    sum += f0 * x0;  // [0, x0]
    for (int i = 0; i < n; ++i) {
      double x1 = x0 * ratio, f1 = ggx_d(float(1.0 - x1), float(a2)) * (1.0 - x1);
      sum += 0.5 * (f0 + f1) * (x1 - x0);
      x0 = x1, f0 = f1;
    }
    EXPECT_NEAR(sum * 2.0 * kPi, 1.0, 2e-3) << "roughness " << r;
  }
}

TEST(Microfacet, MaskingMatchesSmithLambda) {
  // G1 = 1 / (1 + Lambda), Lambda = (-1 + sqrt(1 + a2 tan^2)) / 2; G2 = 1 / (1 + Lambda_v + Lambda_l).
  for (float r : kRoughness) {
    float a2 = r * r * r * r;
    for (float c : {0.1f, 0.5f, 0.9f}) {
      double t2 = (1.0 - double(c) * c) / (double(c) * c);
      double lambda = 0.5 * (-1.0 + std::sqrt(1.0 + a2 * t2));
      EXPECT_NEAR(ggx_g1(c, a2), 1.0 / (1.0 + lambda), 1e-5);
      double lambda_l = 0.5 * (-1.0 + std::sqrt(1.0 + a2 * (1.0 - 0.49) / 0.49));
      EXPECT_NEAR(ggx_g2(c, 0.7f, a2), 1.0 / (1.0 + lambda + lambda_l), 1e-5);
      EXPECT_NEAR(ggx_vis(c, 0.7f, a2), ggx_g2(c, 0.7f, a2) / (4.0 * c * 0.7), 1e-5);
    }
  }
}

TEST(Microfacet, BrdfIsReciprocal) {
  float3 n = make_float3(0, 0, 1);
  for (float r : kRoughness)
    for (float metallic : {0.0f, 1.0f})
      for (double ta : {0.1, 0.7, 1.3})
        for (double tb : {0.2, 0.9, 1.45}) {
          Microfacet p = params(make_float3(0.9f, 0.5f, 0.2f), metallic, r);
          float3 v = direction(ta, 0.3), l = direction(tb, 2.1);
          float3 a = microfacet_reflect(p, n, v, l) / dot(n, l), b = microfacet_reflect(p, n, l, v) / dot(n, v);
          EXPECT_NEAR(a.x, b.x, 1e-4f * std::fmax(1.0f, a.x)) << r << " " << ta << " " << tb;
          EXPECT_NEAR(a.z, b.z, 1e-4f * std::fmax(1.0f, a.z));
        }
}

// The albedo of the specular lobes seen from v, int F D V (n.l) dl, estimated from 2^16 stratified visible normals:
// each sample weighs F G2 / G1 (the estimator is exact in expectation, and resolves the sharp lobes of small
// roughness that a grid over the hemisphere cannot).
double specular_albedo(Microfacet p, float3 v) {
  float3 n = make_float3(0, 0, 1);
  const uint count = 1 << 16;
  double sum = 0.0;
  for (uint k = 0; k < count; ++k) {
    float u1, u2;
    stratified_2d(k, count, 4321u, &u1, &u2);
    float3 h = ggx_sample_visible_normal(n, v, p.alpha, u1, u2);
    float vh = dot(v, h);
    float3 l = (2.0f * vh) * h - v;
    if (!(vh > 0.0f) || !(dot(n, l) > 0.0f)) continue;
    float fd = fresnel_schlick_f0(p.f0, p.f90, vh);
    sum += microfacet_specular_fresnel(p, fd, vh).x * ggx_sample_weight(dot(n, v), dot(n, l), p.alpha * p.alpha);
  }
  return sum / count;
}

// The white furnace: under unit radiance from everywhere a lobe returns its albedo, which must not exceed 1 for any
// view or roughness: the specular lobes (a white metal's loses only what single scattering does), and the diffuse base
// weighted by 1 - F_d. The dielectric's sum of both is the glTF model's, which is not energy-conserving at grazing
// views (its diffuse weight 1 - F(v.h) ignores the energy the specular lobe took): measured here, and bounded so that
// a change shows (README.md, "Cook-Torrance materials").
TEST(Microfacet, WhiteFurnaceNoLobeReturnsMoreThanItReceives) {
  float3 n = make_float3(0, 0, 1), white = make_float3(1, 1, 1);
  double worst_sum = 0.0;
  for (float r : kRoughness)
    for (double theta : {0.0, 0.5, 1.0, 1.3, 1.5}) {
      float3 v = direction(theta, 0.0);
      double metal = specular_albedo(params(white, 1, r), v), dielectric = specular_albedo(params(white, 0, r), v);
      Microfacet base_only = params(white, 0, r);
      base_only.roughness = 0.0f;  // a mirror's BRDF is the diffuse base alone
      double diffuse = hemisphere_integral([&](float3 l) { return microfacet_reflect(base_only, n, v, l).x; });
      EXPECT_LE(metal, 1.0 + 1e-3) << "metal, roughness " << r << ", view " << theta;
      EXPECT_LE(dielectric, 1.0 + 1e-3) << "dielectric specular, roughness " << r << ", view " << theta;
      EXPECT_LE(diffuse, 1.0 + 1e-3) << "diffuse base, view " << theta;
      if (r <= 0.25f && theta <= 1.0) {
        EXPECT_GE(metal, 0.97) << "a smooth white metal reflects nearly all";
      }
      if (r >= 0.5f && theta <= 1.3) {  // the grid resolves these lobes: it agrees with the sampled albedo
        double grid = hemisphere_integral([&](float3 l) { return microfacet_reflect(params(white, 1, r), n, v, l).x; });
        EXPECT_NEAR(grid, metal, 5e-3) << "roughness " << r << ", view " << theta;
      }
      worst_sum = std::fmax(worst_sum, dielectric + diffuse);
      if (theta <= 0.5) {
        EXPECT_LE(dielectric + diffuse, 1.0 + 1e-3) << "near normal incidence the sum conserves";
      }
    }
  EXPECT_LE(worst_sum, 1.7);
  EXPECT_GT(worst_sum, 1.0);  // the model's known gain at grazing views: if this fails, README.md's figure is stale
  std::printf("glTF dielectric, largest albedo (specular + diffuse): %.3f\n", worst_sum);
}

// Directions from the visible normals: the mean of each sample's weight (F G2 / G1) times g(l) estimates
// int f_specular (n.l) g(l) dl; with g not constant, it tests the sampled density's shape as well as its total.
TEST(Microfacet, VisibleNormalSamplesConvergeToTheIntegratedBrdf) {
  float3 n = make_float3(0, 0, 1), white = make_float3(1, 1, 1);
  auto g = [](float3 l) { return 0.5 + l.x * l.x + 0.5 * l.y; };
  for (float r : {0.3f, 0.6f, 1.0f})  // lobes the grid resolves
    for (double theta : {0.2, 0.8, 1.3}) {
      Microfacet p = params(white, 1, r);
      float3 v = direction(theta, 0.0);
      double expected = hemisphere_integral([&](float3 l) { return microfacet_reflect(p, n, v, l).x * g(l); }, 2048);
      const uint count = 1 << 16;
      double sum = 0.0;
      float a2 = p.alpha * p.alpha;
      for (uint k = 0; k < count; ++k) {
        float u1, u2;
        stratified_2d(k, count, 1234u, &u1, &u2);
        float3 h = ggx_sample_visible_normal(n, v, p.alpha, u1, u2);
        float vh = dot(v, h);
        float3 l = (2.0f * vh) * h - v;
        float nl = dot(n, l);
        if (!(vh > 0.0f) || !(nl > 0.0f)) continue;
        float w = microfacet_specular_fresnel(p, 0.0f, vh).x * ggx_sample_weight(dot(n, v), nl, a2);
        EXPECT_LE(w, 1.0f + 1e-5f);  // never more than the lobe receives
        sum += w * g(l);
      }
      EXPECT_NEAR(sum / count, expected, 0.01 * expected + 1e-4) << "roughness " << r << ", view " << theta;
    }
}

// A rough dielectric interface: reflected plus refracted share, from both sides, never above 1, and the refracted
// weight (1 - F) G2 / G1 of every sample at most 1.
TEST(Microfacet, RoughDielectricSplitsWithoutGainingEnergy) {
  float3 n = make_float3(0, 0, 1);
  for (float r : {0.1f, 0.5f, 1.0f})
    for (float eta : {1.5f, 1.0f / 1.5f})  // entering, leaving
      for (double theta : {0.1, 0.9, 1.4}) {
        float3 v = direction(theta, 0.0), d = -v;
        float a2 = r * r * r * r, nv = dot(n, v);
        const uint count = 1 << 14;
        double total = 0.0;
        for (uint k = 0; k < count; ++k) {
          float u1, u2;
          stratified_2d(k, count, 99u, &u1, &u2);
          float3 h = ggx_sample_visible_normal(n, v, r * r, u1, u2);
          float vh = dot(v, h);
          if (!(vh > 0.0f)) continue;
          float cos_t = refracted_cos(vh, 1.0f, eta), F = fresnel_dielectric(vh, cos_t, 1.0f, eta);
          float3 l = (2.0f * vh) * h - v;
          if (dot(n, l) > 0.0f) total += F * ggx_sample_weight(nv, dot(n, l), a2);
          if (cos_t < 0.0f) continue;
          float3 t = refract_dir(d, h, 1.0f, eta, cos_t);
          float nt = -dot(n, t);
          if (!(nt > 0.0f)) continue;
          float wt = (1.0f - F) * ggx_sample_weight(nv, nt, a2);
          EXPECT_LE(wt, 1.0f + 1e-5f);
          total += wt;
        }
        EXPECT_LE(total / count, 1.0 + 1e-3) << "roughness " << r << ", eta " << eta << ", view " << theta;
        EXPECT_GE(total / count, 0.3) << "masking loses some, not most";
      }
}

TEST(Microfacet, MirrorsHaveNoHighlightAndKeepTheDiffuseBase) {
  float3 n = make_float3(0, 0, 1), v = direction(0.5, 0.0), l = direction(0.5, kPi);  // l is v's mirror
  Microfacet metal = params(make_float3(1, 1, 1), 1, 0.0f);
  EXPECT_TRUE(microfacet_is_mirror(metal));
  EXPECT_EQ(microfacet_reflect(metal, n, v, l).x, 0.0f);
  Microfacet plastic = params(make_float3(1, 1, 1), 0, 0.0f);
  float fd = fresnel_schlick_f0(plastic.f0, 1.0f, dot(v, normalize(v + l)));
  EXPECT_NEAR(microfacet_reflect(plastic, n, v, l).x, (1.0f - fd) / kPi * dot(n, l), 1e-6f);
  EXPECT_FALSE(microfacet_is_mirror(params(make_float3(1, 1, 1), 1, MICROFACET_MIRROR_ROUGHNESS)));
}

// A mirror Cook-Torrance metal reflects exactly as Whitted's Schlick metal does: same direction, same weight, bit for
// bit (the image test is tests/host/render/microfacet_render_test.cpp).
TEST(Microfacet, MirrorMetalChildIsWhittedsSchlickMetal) {
  SceneConstants sc{};
  sc.max_depth = 5;
  sc.min_weight = 0.0f;
  sc.child_slots = 2;
  sc.glossy_samples = 4;
  Material whitted = default_material(), ct = default_material();
  whitted.kr = make_float4(1, 1, 1, 0), whitted.highlight = HIGHLIGHT_METAL, whitted.fresnel = FRESNEL_SCHLICK;
  ct.model = MODEL_COOK_TORRANCE, ct.metallic = 1.0f, ct.roughness = 0.0f;
  float3 od = make_float3(0.9f, 0.6f, 0.3f);
  SurfacePoint sp{};
  sp.p = make_float3(0, 0, 0), sp.ng = sp.n = make_float3(0, 0, 1), sp.dir = normalize(make_float3(0.3f, 0.1f, -1));
  sp.front = 1;
  PathState path{};
  path.weight = make_float4(0.5f, 0.5f, 0.5f, 0.0f);
  Ray rays[2][2];
  PathState paths[2][2];
  MediumStack media[2][2];
  uint counters[NUM_COUNTERS] = {};
  for (int k = 0; k < 2; ++k) kill_ray(&rays[0][k]), kill_ray(&rays[1][k]);
  float3 w = make_float3(0.5f, 0.5f, 0.5f);
  spawn_children(&whitted, sc, &whitted, od, sp, path, air_medium(), w, rays[0], paths[0], media[0], counters);
  spawn_microfacet_children(&ct, sc, &ct, material_microfacet(ShadingData{}, &ct, sp, od), sp, path, air_medium(), w,
                            rays[1], paths[1], media[1], counters);
  ASSERT_FALSE(ray_is_dead(rays[0][0]));
  EXPECT_EQ(std::memcmp(&rays[0][0], &rays[1][0], sizeof(Ray)), 0);
  EXPECT_EQ(std::memcmp(&paths[0][0], &paths[1][0], sizeof(PathState)), 0);
  EXPECT_TRUE(ray_is_dead(rays[1][1]));
}

// Rough hits: N glossy rays in slots [0, N), each a branch of its own (PATH_BRANCHED and a key of its own), and one
// ray per lobe once a path has branched.
TEST(Microfacet, RoughHitsBranchOnceIntoNRays) {
  SceneConstants sc{};
  sc.max_depth = 5;
  sc.child_slots = 16;
  sc.glossy_samples = 8;
  Material ct = default_material();
  ct.model = MODEL_COOK_TORRANCE, ct.metallic = 1.0f, ct.roughness = 0.4f;
  SurfacePoint sp{};
  sp.ng = sp.n = make_float3(0, 0, 1), sp.dir = normalize(make_float3(0.3f, 0.1f, -1)), sp.front = 1;
  Microfacet mf = material_microfacet(ShadingData{}, &ct, sp, make_float3(1, 1, 1));
  PathState path{};
  path.weight = make_float4(1, 1, 1, 0);
  path.sample = 3;
  std::vector<Ray> rays(16);
  std::vector<PathState> paths(16);
  std::vector<MediumStack> media(16);
  uint counters[NUM_COUNTERS] = {};
  for (Ray& r : rays) kill_ray(&r);
  spawn_microfacet_children(&ct, sc, &ct, mf, sp, path, air_medium(), make_float3(1, 1, 1), rays.data(), paths.data(),
                            media.data(), counters);
  int live = 0;
  for (int k = 0; k < 16; ++k) {
    if (ray_is_dead(rays[size_t(k)])) continue;
    EXPECT_LT(k, 8);
    ++live;
    EXPECT_EQ(paths[size_t(k)].sample & PATH_CAMERA_SAMPLE, 3u);
    EXPECT_NE(paths[size_t(k)].sample & PATH_BRANCHED, 0u);
    EXPECT_EQ(glossy_ray_count(sc, &ct, paths[size_t(k)]), 1u);
    EXPECT_GT(dot(to_float3(rays[size_t(k)].dir), sp.ng), 0.0f);
  }
  EXPECT_GE(live, 7);  // a sample may leave below the surface: masked
  EXPECT_EQ(glossy_ray_count(sc, &ct, path), 8u);
  EXPECT_NE(paths[0].sample, paths[1].sample);
}

TEST(Random, StratifiedPatternHasOnePointPerStratumOfEachAxis) {
  for (uint n : {1u, 2u, 3u, 5u, 8u, 16u, 17u, 64u}) {
    std::vector<int> sx(n, 0), sy(n, 0);
    for (uint k = 0; k < n; ++k) {
      float u0, u1;
      stratified_2d(k, n, 77u + n, &u0, &u1);
      ASSERT_GE(u0, 0.0f);
      ASSERT_LT(u0, 1.0f);
      ASSERT_GE(u1, 0.0f);
      ASSERT_LT(u1, 1.0f);
      sx[size_t(u0 * float(n))]++;
      sy[size_t(u1 * float(n))]++;
    }
    for (uint k = 0; k < n; ++k) EXPECT_EQ(sy[k], 1) << "n " << n << ", y stratum " << k;
    if (n == 16 || n == 64) {  // m x m grids: every x stratum of n too
      for (uint k = 0; k < n; ++k) EXPECT_EQ(sx[k], 1) << "n " << n << ", x stratum " << k;
    }
  }
}

}  // namespace
}  // namespace raytree
