// api_test.cpp: the public API (include/raytree/raytree.h) as a program uses it: scenes from arrays, files and memory;
// casts against analytic hits and against `raytree cast` on the same rays, on both backends, from float and double
// arrays; NaN/inf rays as misses; renders and the G-buffer against analytic depths and the Embree path; picks against
// `raytree pick`; errors as the public exception types with the CLI's messages.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <random>
#include <sstream>

#include "raytree/raytree.h"
#include "test_util.h"

namespace rt = raytree::api;

namespace {

// A unit square (two triangles) in the plane z = 0 and a sphere of radius 1 at (3, 0, 0), seen from +z.
rt::SceneArrays square_and_sphere(double shift = 0.0) {
  rt::SceneArrays a;
  a.vertices = {-1 + shift, -1, 0, 1 + shift, -1, 0, 1 + shift, 1, 0, -1 + shift, 1, 0};
  a.triangles = {0, 1, 2, 0, 2, 3};
  a.spheres = {3 + shift, 0, 0, 1};
  a.has_camera = true;
  a.camera.position[0] = 1 + shift, a.camera.position[2] = 10;
  a.camera.look_at[0] = 1 + shift;
  a.camera.width = 64, a.camera.height = 32;
  a.camera.fov_deg = 30;
  return a;
}

const char* kBackends[] = {"embree", "opencl"};

TEST(Api, CastFromArraysGivesTheAnalyticHitsOnBothBackendsInFloatAndDouble) {
  rt::Scene scene = rt::Scene::from_arrays(square_and_sphere());
  EXPECT_EQ(scene.info().triangles, 2u);
  EXPECT_EQ(scene.info().spheres, 1u);
  const double inf = INFINITY, nan = NAN;
  // Down -z onto the square at (0.5, 0.25); onto the sphere's top at (3, 0); a miss; a NaN and an inf ray; a zero
  // direction.
  std::vector<double> o = {0.5, 0.25, 5, 3, 0, 5, 10, 10, 5, nan, 0, 5, 0, 0, inf, 0, 0, 5};
  std::vector<double> d = {0, 0, -1, 0, 0, -1, 0, 0, -1, 0, 0, -1, 0, 0, -1, 0, 0, 0};
  for (const char* backend : kBackends) {
    rt::CastSettings cs;
    cs.backend = backend;
    rt::Hits h = scene.cast(o, d, cs);
    ASSERT_EQ(h.size(), 6u);
    EXPECT_NEAR(h.t[0], 5.0f, 1e-5f) << backend;
    EXPECT_TRUE(h.primitive[0] == 0 || h.primitive[0] == 1) << backend;
    EXPECT_EQ(h.object[0], 0) << backend;
    EXPECT_NEAR(h.t[1], 4.0f, 1e-5f) << backend;  // the sphere's top is at z = 1
    EXPECT_EQ(h.primitive[1], 2) << backend;      // triangles first, then spheres
    EXPECT_EQ(h.object[1], 1) << backend;
    for (size_t i = 2; i < 6; ++i) {
      EXPECT_EQ(h.primitive[i], -1) << backend << " ray " << i;
      EXPECT_EQ(h.object[i], -1) << backend << " ray " << i;
      EXPECT_TRUE(std::isinf(h.t[i])) << backend << " ray " << i;
    }
    // float arrays, and tmax short of the square: a miss; any hit within reach
    std::vector<float> of(o.begin(), o.end()), df(d.begin(), d.end());
    cs.tmax = 4.5;
    rt::Hits hf = scene.cast(of, df, cs);
    EXPECT_EQ(hf.primitive[0], -1) << backend;
    EXPECT_NEAR(hf.t[1], 4.0f, 1e-5f) << backend;
    cs.tmax = INFINITY;
    cs.any_hit = true;
    rt::Hits ha = scene.cast(of, df, cs);
    EXPECT_GE(ha.primitive[0], 0) << backend;
    EXPECT_EQ(ha.primitive[2], -1) << backend;
    // A negative tmin, for every ray or for one: an InputError naming it, on both backends.
    cs.any_hit = false;
    cs.tmin = -1.0;
    EXPECT_THROW(scene.cast(of, df, cs), raytree::InputError) << backend;
    cs.tmin = 0.0;
    std::vector<float> tmin(6, 0.0f), tmax(6, INFINITY), t(6);
    tmin[3] = -0.25f;
    rt::HitArrays out{};
    out.t = t.data();
    try {
      scene.cast(of.data(), df.data(), 6, out, cs, tmin.data(), tmax.data());
      ADD_FAILURE() << backend << ": a negative tmin was accepted";
    } catch (const raytree::InputError& e) {
      EXPECT_NE(std::string(e.what()).find("tmin of ray 3: tmin -0.250000 is negative"), std::string::npos) << e.what();
    }
  }
}

TEST(Api, DoubleRaysFarFromTheOriginKeepTheirPrecision) {
  const double shift = 1e7;  // float's step there is 1: the square's corners would move by up to 0.5
  rt::Scene scene = rt::Scene::from_arrays(square_and_sphere(shift));
  EXPECT_NE(scene.info().origin[0], 0.0);
  std::vector<double> o = {0.999 + shift, 0.999, 5, 1.001 + shift, 0, 5};
  std::vector<double> d = {0, 0, -1, 0, 0, -1};
  for (const char* backend : kBackends) {
    rt::CastSettings cs;
    cs.backend = backend;
    rt::Hits h = scene.cast(o, d, cs);
    EXPECT_GE(h.primitive[0], 0) << backend << ": just inside the square's corner";
    EXPECT_EQ(h.primitive[1], -1) << backend << ": just outside its edge";
  }
}

TEST(Api, CastAgreesWithTheCliOnTheSameRays) {
  raytree::test::TempDir dir("api-cast");
  std::string scene_path = std::string(RAYTREE_SCENES) + "/teapot.json";
  rt::Scene scene = rt::Scene::load(scene_path);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> o, d;
  std::ostringstream rays;
  rays.precision(17);
  for (int i = 0; i < 500; ++i) {
    double ro[3] = {u(rng) * 0.5, 1.0 + u(rng) * 0.5, 6.0}, rd[3] = {u(rng) * 0.3, u(rng) * 0.3, -1.0};
    for (int k = 0; k < 3; ++k) o.push_back(ro[k]), d.push_back(rd[k]);
    rays << ro[0] << " " << ro[1] << " " << ro[2] << " " << rd[0] << " " << rd[1] << " " << rd[2] << "\n";
  }
  std::string ray_file = dir.write("rays.txt", rays.str());
  for (const char* backend : kBackends) {
    std::string out = dir.path(std::string("hits-") + backend + ".txt");
    raytree::test::CliResult r = raytree::test::run_raytree("cast " + scene_path + " --rays " + ray_file + " -o " +
                                                            out + " --quiet --backend " + backend);
    ASSERT_EQ(r.code, 0) << r.out;
    rt::CastSettings cs;
    cs.backend = backend;
    rt::Hits h = scene.cast(o, d, cs);
    std::ifstream in(out);
    std::string line;
    size_t i = 0, hits = 0;
    for (; std::getline(in, line); ++i) {
      ASSERT_LT(i, h.size());
      if (line == "miss") {
        EXPECT_EQ(h.primitive[i], -1) << backend << " ray " << i;
        continue;
      }
      std::istringstream w(line);
      float t, uu, vv;
      long prim, object;
      w >> t >> prim >> object >> uu >> vv;
      ++hits;
      EXPECT_EQ(h.t[i], t) << backend << " ray " << i;  // the same path, the same float
      EXPECT_EQ(h.primitive[i], prim) << backend << " ray " << i;
      EXPECT_EQ(h.object[i], object) << backend << " ray " << i;
    }
    EXPECT_EQ(i, h.size());
    EXPECT_GT(hits, 50u) << "the rays must hit the teapot";
  }
}

TEST(Api, RenderAndGBufferMatchTheAnalyticDepthAndTheEmbreePath) {
  rt::Scene scene = rt::Scene::from_arrays(square_and_sphere());
  rt::RenderSettings s;
  s.gbuffer = true;
  s.backend = "embree";
  rt::RenderResult e = scene.render(s);
  s.backend = "opencl";
  rt::RenderResult c = scene.render(s);
  ASSERT_EQ(e.image.width, 64);
  ASSERT_EQ(c.image.rgb.size(), size_t(64 * 32 * 3));
  double diff = 0.0, sum = 0.0;
  for (size_t i = 0; i < c.image.rgb.size(); ++i)
    diff += std::abs(c.image.rgb[i] - e.image.rgb[i]), sum += e.image.rgb[i];
  EXPECT_GT(sum, 1.0) << "the headlight lights the scene";
  EXPECT_LT(diff / double(c.image.rgb.size()), 1e-3) << "mean absolute difference against Embree";
  EXPECT_EQ(c.stats.backend, "opencl");
  EXPECT_EQ(c.stats.camera_rays, 64u * 32u);
  EXPECT_EQ(c.stats.shadow_rays, 0u) << "not counted unless asked";
  s.count_rays = true;
  rt::RenderResult counted = scene.render(s);
  EXPECT_EQ(counted.image.rgb, c.image.rgb);
  EXPECT_GT(counted.stats.shadow_rays, 100u);  // a shadow ray per hit of the square (254 of the 2048 pixels)
  EXPECT_NEAR(double(counted.stats.shadow_rays), double(e.stats.shadow_rays), 0.001 * double(e.stats.shadow_rays))
      << "counted as the Embree path counts";
  // The camera looks down -z at x = 1 from z = 10 (pixels 0.167 wide there): pixel (26, 16) sees the square near
  // x = 0.08, y = -0.08, at a distance of sqrt(10^2 + 0.92^2 + 0.08^2).
  for (const rt::GBuffer* g : {&e.gbuffer, &c.gbuffer}) {
    ASSERT_EQ(g->depth.size(), size_t(64 * 32));
    size_t centre = 16 * 64 + 26;
    double x = g->position[3 * centre], y = g->position[3 * centre + 1];
    EXPECT_NEAR(g->depth[centre], std::sqrt(100.0 + (1 - x) * (1 - x) + y * y), 1e-4);
    EXPECT_NEAR(x, 0.08, 0.02);
    EXPECT_EQ(g->object[centre], 0);
    EXPECT_NEAR(g->position[3 * centre + 2], 0.0, 1e-4);
    EXPECT_EQ(g->object[0], -1) << "the corner pixel misses";
  }
}

TEST(Api, PickAgreesWithTheCli) {
  std::string scene_path = std::string(RAYTREE_SCENES) + "/whitted.json";
  rt::Scene scene = rt::Scene::load(scene_path);
  rt::PickSettings ps;
  ps.backend = "embree";
  ps.width = 64, ps.height = 48;
  std::vector<rt::Pick> picks = scene.pick({{32, 24}, {5, 5}, {40, 30}}, ps);
  raytree::test::CliResult r =
      raytree::test::run_raytree("pick " + scene_path + " 32 24 5 5 40 30 --backend embree --width 64 --height 48");
  ASSERT_EQ(r.code, 0) << r.out;
  std::istringstream lines(r.out);
  std::string line;
  for (const rt::Pick& p : picks) {
    ASSERT_TRUE(std::getline(lines, line));
    if (!p.hit) {
      EXPECT_NE(line.find("miss"), std::string::npos) << line;
      continue;
    }
    EXPECT_NE(line.find("object " + std::to_string(p.object) + " "), std::string::npos) << line;
    EXPECT_NE(line.find(p.kind + " " + std::to_string(p.kind_index)), std::string::npos) << line;
  }
  EXPECT_TRUE(picks[0].hit);
}

TEST(Api, LoadFromMemoryReadsTheBytesAndNamesThemInErrors) {
  const std::string obj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  rt::Scene s = rt::Scene::load_from_memory(obj, "obj", "tri.obj");
  EXPECT_EQ(s.info().triangles, 1u);
  try {
    rt::Scene::load_from_memory("v 0 0 0\nnonsense\n", "obj", "bad.obj");
    ADD_FAILURE() << "accepted";
  } catch (const raytree::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.obj: line 2:"), std::string::npos) << e.what();
  }
  EXPECT_THROW(rt::Scene::load_from_memory(obj, "stl"), raytree::InputError);
}

TEST(Api, ErrorsAreThePublicTypesWithTheCliMessages) {
  raytree::test::TempDir dir("api-errors");
  std::string missing = dir.path("missing.json");
  raytree::test::CliResult r = raytree::test::run_raytree("info " + missing);
  EXPECT_EQ(r.code, 2);
  try {
    rt::Scene::load(missing);
    ADD_FAILURE() << "accepted";
  } catch (const raytree::InputError& e) {
    EXPECT_EQ(rt::exit_code(e), 2);
    EXPECT_EQ("raytree: " + std::string(e.what()) + "\n", r.out);
  }
  rt::SceneArrays bad = square_and_sphere();
  bad.triangles.push_back(7);
  EXPECT_THROW(rt::Scene::from_arrays(bad), raytree::InputError);
  bad = square_and_sphere();
  bad.triangles[1] = 9;
  EXPECT_THROW(rt::Scene::from_arrays(bad), raytree::InputError);
  rt::Scene scene = rt::Scene::from_arrays(square_and_sphere());
  rt::RenderSettings s;
  s.spp = 3;
  EXPECT_THROW(scene.render(s), raytree::InputError);
  s.spp = 1;
  s.device = "no-such-device-anywhere";
  try {
    scene.render(s);
    ADD_FAILURE() << "rendered on a device that does not exist";
  } catch (const raytree::RuntimeError& e) {
    EXPECT_EQ(rt::exit_code(e), 1);
    EXPECT_NE(std::string(e.what()).find("no-such-device-anywhere"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(rt::devices().empty()) << "the tests run on PoCL at least";
  // A limit set through the API is the one the loaders apply.
  rt::Limits saved = rt::limits();
  rt::Limits tiny = saved;
  tiny.max_input_bytes = 10;
  rt::set_limits(tiny);
  try {
    rt::Scene::load_from_memory("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "obj", "big.obj");
    ADD_FAILURE() << "over the input limit";
  } catch (const raytree::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--max-input-mib"), std::string::npos) << e.what();
  }
  rt::set_limits(saved);
  EXPECT_THROW(rt::set_limits(rt::Limits{}), raytree::InputError);
}

}  // namespace
