// far_from_origin_test.cpp: the floating origin end to end (issue 18; README.md, "Numerical robustness"). The scenes of
// tests/offset_scenes.h (a contact shadow, a mirror sphere, a glass sphere, a thin wall, a checkered plane, a mesh
// and an SDF object) translated by 1e3 ... 1e9 along each axis and a diagonal must give:
// - renders within the parity tolerance of the same backend's render at the origin (at most 0.1% of pixels more
//   than 2/255 apart) on OpenCL float32, OpenCL float64 and Embree;
// - `cast` rays (a text ray file, origins at the offset) with the same hit decisions as at the origin and hit
//   points o + t d within 16 float steps of the scene's largest coordinate, plus the input's own rounding (half an ulp
//   of double at the offset), of the origin's hit points moved by the offset;
// - `pick` the same objects and primitives, and world points within the same bound.
// 1e9 is the limit README.md derives for coordinates given as text (double): beyond about 2^29 times the scene's
// largest coordinate, the input's own rounding exceeds the float step the scene keeps at the origin.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "embree/render_embree.h"
#include "offset_scenes.h"
#include "opencl/opencl.h"
#include "opencl/render_opencl.h"
#include "query/cast.h"
#include "query/pick.h"
#include "render/gbuffer.h"
#include "scene/floating_origin.h"
#include "scene/ray_file.h"
#include "scene/scene_loaders.h"
#include "test_util.h"

namespace raytree {
namespace {

const int kSize = 48;

struct Mode {
  const char* name;
  const char* backend;
  bool double_precision;
};
const Mode kModes[] = {
    {"opencl-float32", "opencl", false}, {"opencl-float64", "opencl", true}, {"embree", "embree", false}};

bool skip_double() {
  static const bool missing = !select_device("").fp64;
  return missing;
}

// The generic kernels (every feature; the same images as the specialized ones,
// tests/host/scene/scene_features_test.cpp): the suite compiles them anyway, where each scene's own specialized variant
// would be one more kernel build per scene and precision.
RenderOptions render_options(const Mode& m) {
  RenderOptions o;
  o.width = o.height = kSize;
  o.double_precision = m.double_precision;
  o.generic_kernels = true;
  o.progress = false;
  return o;
}

Image render_scene(const Scene& s, const Mode& m) {
  RenderOptions o = render_options(m);
  return std::string(m.backend) == "embree" ? render_embree(s, o) : render_opencl(s, o);
}

Image render_file(const std::string& path, const Mode& m) { return render_scene(test::load_render_ready(path), m); }

// Every offset of one direction: the magnitudes of offset_scenes.h along `unit`.
std::vector<glm::dvec3> offsets_along(const glm::dvec3& unit) {
  std::vector<glm::dvec3> v;
  for (double m : offset_scenes::magnitudes()) v.push_back(m * unit);
  return v;
}

std::string describe(const glm::dvec3& d) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "offset (%g, %g, %g)", d.x, d.y, d.z);
  return buf;
}

struct Case {
  std::string kind;
  offset_scenes::Direction direction;
};

void PrintTo(const Case& c, std::ostream* os) { *os << c.kind << " along " << c.direction.name; }

std::vector<Case> cases() {
  std::vector<Case> c;
  for (const std::string& k : offset_scenes::kinds())
    for (const offset_scenes::Direction& d : offset_scenes::directions()) c.push_back({k, d});
  return c;
}

class FarFromOrigin : public ::testing::TestWithParam<Case> {
 protected:
  test::TempDir dir_{"far"};
  std::string scene_at(const glm::dvec3& offset) {
    return offset_scenes::write_scene(dir_.path(""), GetParam().kind, offset, kSize, kSize);
  }
};

TEST_P(FarFromOrigin, RendersAsAtTheOrigin) {
  std::string origin_file = scene_at(glm::dvec3(0.0));
  for (const Mode& m : kModes) {
    if (m.double_precision && skip_double()) {
      std::cout << "skipped: cl_khr_fp64 missing (" << m.name << ")\n";
      continue;
    }
    Image reference = render_file(origin_file, m);
    for (const glm::dvec3& offset : offsets_along(GetParam().direction.unit)) {
      Image img = render_file(scene_at(offset), m);
      double share = test::share_of_pixels_differing(reference, img);
      EXPECT_LE(share, 0.001) << GetParam().kind << " at " << describe(offset) << " on " << m.name;
    }
  }
  if (skip_double()) GTEST_SKIP() << "skipped: cl_khr_fp64 missing (float64 renders not compared)";
}

// The hit of one query ray, in world coordinates.
struct WorldHit {
  uint prim = PRIM_NONE;
  glm::dvec3 point{0.0};
};

std::vector<WorldHit> cast_world(const std::string& kind, const std::string& scene_file, const glm::dvec3& offset,
                                 const Mode& m, const std::string& rays_file, double* largest) {
  Scene s = test::load_render_ready(scene_file);
  *largest = frame_precision(s).largest;
  std::string text;
  for (const offset_scenes::QueryRay& q : offset_scenes::query_rays(kind)) {
    glm::dvec3 o = q.origin + offset, d = q.target - q.origin;
    char buf[256];
    std::snprintf(buf, sizeof buf, "%.17g %.17g %.17g %.17g %.17g %.17g\n", o.x, o.y, o.z, d.x, d.y, d.z);
    text += buf;
  }
  std::ofstream(rays_file) << text;
  std::vector<Ray> rays = read_rays(rays_file, s.origin);  // as `raytree cast` reads them
  CastOptions co;
  co.backend = m.backend;
  co.double_precision = m.double_precision;
  std::vector<Hit> hits = cast_rays(s, rays, co);
  std::vector<WorldHit> out;
  size_t i = 0;
  for (const offset_scenes::QueryRay& q : offset_scenes::query_rays(kind)) {
    WorldHit w;
    w.prim = hits[i].prim;
    if (w.prim != PRIM_NONE) w.point = q.origin + offset + double(hits[i].t) * (q.target - q.origin);
    out.push_back(w);
    ++i;
  }
  return out;
}

// 16 float steps of the scene's largest coordinate, and the input's own rounding: half an ulp of double at |offset|.
double point_tolerance(double largest, const glm::dvec3& offset) {
  double at = std::max({std::fabs(offset.x), std::fabs(offset.y), std::fabs(offset.z)});
  double input = at > 0.0 ? 0.5 * (std::nextafter(at, INFINITY) - at) : 0.0;
  float e = float(largest);
  return 16.0 * double(std::nextafter(e, INFINITY) - e) + input;
}

TEST_P(FarFromOrigin, CastGivesTheSameHitsAsAtTheOrigin) {
  for (const Mode& m : kModes) {
    if (m.double_precision && skip_double()) continue;
    double largest = 0.0;
    std::vector<WorldHit> ref =
        cast_world(GetParam().kind, scene_at(glm::dvec3(0.0)), glm::dvec3(0.0), m, dir_.path("r0.txt"), &largest);
    size_t hits = 0;
    for (const WorldHit& h : ref) hits += h.prim != PRIM_NONE;
    EXPECT_GT(hits, ref.size() / 2) << "most query rays hit something";
    for (const glm::dvec3& offset : offsets_along(GetParam().direction.unit)) {
      double far_largest = 0.0;
      std::vector<WorldHit> far =
          cast_world(GetParam().kind, scene_at(offset), offset, m, dir_.path("r.txt"), &far_largest);
      double tol = point_tolerance(std::max(largest, far_largest), offset);
      for (size_t i = 0; i < ref.size(); ++i) {
        EXPECT_EQ(far[i].prim, ref[i].prim) << "ray " << i << " at " << describe(offset) << " on " << m.name;
        if (far[i].prim != ref[i].prim || ref[i].prim == PRIM_NONE) continue;
        double err = glm::length(far[i].point - (ref[i].point + offset));
        EXPECT_LE(err, tol) << "ray " << i << " at " << describe(offset) << " on " << m.name;
      }
    }
  }
}

TEST_P(FarFromOrigin, PickSeesTheSameAsAtTheOrigin) {
  std::vector<PixelCoord> pixels;
  for (int y = 2; y < kSize; y += 6)
    for (int x = 3; x < kSize; x += 6) pixels.push_back({x, y});
  for (const char* backend : {"opencl", "embree"}) {
    PickOptions o;
    o.backend = backend;
    o.width = o.height = kSize;
    Scene s0 = test::load_render_ready(scene_at(glm::dvec3(0.0)));
    std::vector<Pick> ref = pick_pixels(s0, pixels, o);
    for (const glm::dvec3& offset : offsets_along(GetParam().direction.unit)) {
      Scene s = test::load_render_ready(scene_at(offset));
      EXPECT_NE(s.origin, glm::dvec3(0.0)) << "moved to a working origin";
      std::vector<Pick> far = pick_pixels(s, pixels, o);
      double tol = point_tolerance(std::max(frame_precision(s0).largest, frame_precision(s).largest), offset);
      size_t same = 0;
      for (size_t i = 0; i < pixels.size(); ++i) {
        same += far[i].hit.object == ref[i].hit.object && far[i].hit.prim == ref[i].hit.prim;
        if (far[i].hit.prim != ref[i].hit.prim || ref[i].hit.prim == PRIM_NONE) continue;
        glm::dvec3 p0 = to_world(s0.origin, to_vec3(ref[i].hit.position));
        glm::dvec3 p = to_world(s.origin, to_vec3(far[i].hit.position));
        EXPECT_LE(glm::length(p - (p0 + offset)), tol) << describe(offset) << " pixel " << i << " on " << backend;
        // What `raytree pick` prints is that world point, in as many digits as a double has.
        std::string line = format_picks(s, {far[i]}, false);
        glm::dvec3 printed;
        ASSERT_EQ(std::sscanf(line.substr(line.find("point ")).c_str(), "point %lf %lf %lf", &printed.x, &printed.y,
                              &printed.z),
                  3)
            << line;
        EXPECT_EQ(printed, p) << line;
      }
      EXPECT_EQ(same, pixels.size()) << describe(offset) << " on " << backend;
    }
  }
}

// Any working origin gives the image of the scene read at origin 0: the frame is invisible. The checker cells follow
// the world through the materials' phases; without them the same frame shifts the floor's pattern (which shows that
// this test sees the phases).
TEST(WorkingFrame, AnyOriginGivesTheSameImage) {
  test::TempDir dir("frame-any");
  std::string path = offset_scenes::write_scene(dir.path(""), "spheres", glm::dvec3(0.0), kSize, kSize);
  for (const Mode& m : kModes) {
    if (m.double_precision) continue;
    Image reference = render_file(path, m);
    Scene moved = load_scene_in_frame(path, glm::dvec3(0.37, -0.21, 0.73));
    std::ostringstream warnings;
    drop_invalid_primitives(moved, warnings);
    Image unphased = render_scene(moved, m);
    EXPECT_GT(test::share_of_pixels_differing(reference, unphased), 0.01) << m.name;
    set_checker_phases(moved);
    EXPECT_LE(test::share_of_pixels_differing(reference, render_scene(moved, m)), 0.001) << m.name;
  }
}

// AOV P is in world coordinates: the working-frame hit plus the origin, in double, then the float of the EXR channel.
TEST(WorkingFrame, AovPositionsAreWorldCoordinates) {
  test::TempDir dir("frame-aov");
  glm::dvec3 offset(1e5, -1e5, 1e5);
  auto positions = [&](const glm::dvec3& at, Scene* scene) {
    *scene = test::load_render_ready(offset_scenes::write_scene(dir.path(""), "spheres", at, kSize, kSize));
    GBuffer g;
    g.origin = scene->origin;
    RenderOptions o;
    o.width = o.height = kSize;
    o.gbuffer = &g;
    render_embree(*scene, o);
    return aov_channels(g, AOV_POSITION).data;
  };
  Scene s0, s;
  std::vector<float> p0 = positions(glm::dvec3(0.0), &s0), p = positions(offset, &s);
  ASSERT_NE(s.origin, glm::dvec3(0.0));
  ASSERT_EQ(p.size(), p0.size());
  size_t hits = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    if (p0[i] == 0.0f && p[i] == 0.0f) continue;  // a miss in both (and 0 in the channel)
    double world = double(p0[i]) + offset[i % 3];
    double channel_step = double(std::nextafter(float(std::fabs(world)), INFINITY)) - double(float(std::fabs(world)));
    EXPECT_NEAR(p[i], world, channel_step + 1e-4) << "value " << i;
    ++hits;
  }
  EXPECT_GT(hits, p.size() / 2);
}

INSTANTIATE_TEST_SUITE_P(Scenes, FarFromOrigin, ::testing::ValuesIn(cases()),
                         [](const ::testing::TestParamInfo<Case>& i) {
                           return i.param.kind + "_" + i.param.direction.name;
                         });

}  // namespace
}  // namespace raytree
