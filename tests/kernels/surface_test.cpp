// surface_test.cpp: shading normals (flat, Phong, Gouraud), texture lookups and the rule that a shading
// normal never lights the back of a surface (kernels/surface.h, kernels/shade.h), on the host.
#include <gtest/gtest.h>

#include "kernels/shade.h"
#include "render/host_shading.h"
#include "test_util.h"

namespace raytree {
namespace {

// One triangle in the plane z = 0 facing +z, with vertex normals tilted outward, lit from above.
struct TriangleScene {
  Scene s;
  Hit hit{};
  Ray ray{};
  TriangleScene(uint shading) {
    uint m = test::add_material(s, test::matte({1, 1, 1}, 0.0f, 1.0f), "m");
    Triangle t = make_triangle(make_float4(0, 0, 0, 0), make_float4(1, 0, 0, 0), make_float4(0, 1, 0, 0), m, 0);
    t.shading = shading;
    t.attributes = 0;
    TriangleAttributes a{};
    a.n0 = to_float4(glm::normalize(glm::vec3(-1, -1, 2)));
    a.n1 = to_float4(glm::normalize(glm::vec3(1, 0, 2)));
    a.n2 = to_float4(glm::normalize(glm::vec3(0, 1, 2)));
    a.uv01 = make_float4(0, 0, 1, 0);
    a.uv2 = make_float4(0, 1, 0, 0);
    s.triangles.push_back(t);
    s.triangle_attributes.push_back(a);
    s.lights.push_back(test::point_light({0.2f, 0.3f, 3.0f}, {1, 1, 1}, 1, 0, 0));
    ray = Ray{make_float4(0.25f, 0.25f, 2, 0), make_float4(0, 0, -1, INFINITY)};
    hit = Hit{2.0f, 0, 0.25f, 0.25f};  // barycentrics (0.5, 0.25, 0.25)
  }
  SceneGeometry g() const { return host_geometry(s); }
  ShadingData sd() const {
    return ShadingData{s.materials.data(), s.lights.data(), s.triangle_attributes.data(), nullptr, nullptr};
  }
  float shade_red() {
    ShadowRay shadow[1];
    Ray cr[2];
    PathState cp[2];
    MediumStack cm[2];
    uint counters[NUM_COUNTERS] = {};
    shade_surface_point(g(), sd(), scene_constants(s), ray, hit, test::camera_path_state(), air_medium(), shadow, cr,
                        cp, cm, counters);
    return ray_is_dead(shadow[0].ray) ? 0.0f : shadow[0].radiance.x;
  }
};

TEST(Surface, FlatUsesTheFaceNormal) {
  TriangleScene t(SHADING_FLAT);
  SurfacePoint sp = surface_point(t.g(), t.sd(), t.ray, t.hit);
  EXPECT_FLOAT_EQ(sp.n.z, 1.0f);
  EXPECT_FLOAT_EQ(sp.u, 0.25f);  // texture coordinates are interpolated whatever the shading
  EXPECT_FLOAT_EQ(sp.v, 0.25f);
}

TEST(Surface, PhongInterpolatesVertexNormals) {
  TriangleScene t(SHADING_PHONG);
  SurfacePoint sp = surface_point(t.g(), t.sd(), t.ray, t.hit);
  glm::vec3 expected =
      glm::normalize(0.5f * glm::normalize(glm::vec3(-1, -1, 2)) + 0.25f * glm::normalize(glm::vec3(1, 0, 2)) +
                     0.25f * glm::normalize(glm::vec3(0, 1, 2)));
  EXPECT_NEAR(sp.n.x, expected.x, 1e-6f);
  EXPECT_NEAR(sp.n.z, expected.z, 1e-6f);
  EXPECT_FLOAT_EQ(sp.ng.z, 1.0f);
  // Seen from below, both normals turn to face the ray.
  t.ray = Ray{make_float4(0.25f, 0.25f, -2, 0), make_float4(0, 0, 1, INFINITY)};
  sp = surface_point(t.g(), t.sd(), t.ray, t.hit);
  EXPECT_LT(sp.n.z, 0.0f);
  EXPECT_FLOAT_EQ(sp.ng.z, -1.0f);
}

TEST(Surface, PhongShadingUsesTheInterpolatedNormal) {
  TriangleScene t(SHADING_PHONG);
  SurfacePoint sp = surface_point(t.g(), t.sd(), t.ray, t.hit);
  glm::vec3 l = glm::normalize(glm::vec3(0.2f, 0.3f, 3.0f) - glm::vec3(sp.p.x, sp.p.y, sp.p.z));
  EXPECT_NEAR(t.shade_red(), glm::dot(l, glm::vec3(sp.n.x, sp.n.y, sp.n.z)), 1e-5f);
}

TEST(Surface, GouraudInterpolatesTheVertexIntensities) {
  TriangleScene t(SHADING_GOURAUD);
  glm::vec3 light(0.2f, 0.3f, 3.0f), verts[3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  glm::vec3 normals[3] = {glm::normalize(glm::vec3(-1, -1, 2)), glm::normalize(glm::vec3(1, 0, 2)),
                          glm::normalize(glm::vec3(0, 1, 2))};
  float w[3] = {0.5f, 0.25f, 0.25f}, expected = 0.0f;
  for (int k = 0; k < 3; ++k) expected += w[k] * glm::dot(normals[k], glm::normalize(light - verts[k]));
  EXPECT_NEAR(t.shade_red(), expected, 1e-5f);
}

TEST(Surface, ShadingNormalsNeverLightTheBack) {
  TriangleScene t(SHADING_PHONG);
  // A light below the plane but on the side the tilted shading normal leans to.
  t.s.lights[0] = test::point_light({-5.0f, -5.0f, -0.05f}, {1, 1, 1}, 1, 0, 0);
  SurfacePoint sp = surface_point(t.g(), t.sd(), t.ray, t.hit);
  glm::vec3 l = glm::normalize(glm::vec3(-5.0f, -5.0f, -0.05f) - glm::vec3(sp.p.x, sp.p.y, sp.p.z));
  ASSERT_GT(glm::dot(l, glm::vec3(sp.n.x, sp.n.y, sp.n.z)), 0.0f);  // the shading normal alone would light it
  EXPECT_EQ(t.shade_red(), 0.0f);
}

TEST(Texture, BilinearAndRepeating) {
  std::vector<TextureInfo> info{{0, 2, 2, 1}};  // no mip levels
  // Row 0 is the top: (0,0) red, (1,0) green; row 1: (0,1) blue, (1,1) white.
  std::vector<float4> texels{make_float4(1, 0, 0, 0), make_float4(0, 1, 0, 0), make_float4(0, 0, 1, 0),
                             make_float4(1, 1, 1, 0)};
  ShadingData sd{nullptr, nullptr, nullptr, info.data(), texels.data()};
  float3 top_left = sample_texture(sd, 0, 0.25f, 0.75f, 0.0f);  // v = 1 is the top row
  EXPECT_FLOAT_EQ(top_left.x, 1.0f);
  EXPECT_FLOAT_EQ(top_left.y, 0.0f);
  float3 bottom_right = sample_texture(sd, 0, 0.25f + 0.5f, 0.25f, 0.0f);
  EXPECT_FLOAT_EQ(bottom_right.z, 1.0f);
  EXPECT_FLOAT_EQ(bottom_right.x, 1.0f);
  float3 centre = sample_texture(sd, 0, 0.5f, 0.5f, 0.0f);
  EXPECT_FLOAT_EQ(centre.x, 0.5f);  // (1 + 0 + 0 + 1) / 4
  EXPECT_FLOAT_EQ(centre.y, 0.5f);
  EXPECT_FLOAT_EQ(centre.z, 0.5f);
  float3 wrapped = sample_texture(sd, 0, 3.25f, -1.25f, 0.0f);  // repeat in both directions
  EXPECT_FLOAT_EQ(wrapped.x, top_left.x);
  EXPECT_FLOAT_EQ(wrapped.y, top_left.y);
  float3 seam = sample_texture(sd, 0, 0.0f, 0.75f, 0.0f);  // halfway between the left and (wrapped) right texel
  EXPECT_FLOAT_EQ(seam.x, 0.5f);
  EXPECT_FLOAT_EQ(seam.y, 0.5f);
}

// A 4 x 4 texture of one-texel red and blue checks: its mip chain is 2 x 2, then 1 x 1, each texel the mean of what
// it covers (purple); a footprint of a texel or less samples the image, 2 texels the first level, 1.41 halfway.
TEST(Texture, MipChainAndTrilinearLookup) {
  Scene s;
  TextureImage t;
  t.width = t.height = 4;
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 4; ++x) t.texels.push_back((x + y) % 2 ? make_float4(0, 0, 1, 0) : make_float4(1, 0, 0, 0));
  s.textures.push_back(t);
  TextureImage odd;  // 3 x 1: every texel counts once in the 1 x 1 level
  odd.width = 3;
  odd.height = 1;
  odd.texels = {make_float4(0, 0, 0, 0), make_float4(0.3f, 0, 0, 0), make_float4(0.9f, 0, 0, 0)};
  s.textures.push_back(odd);
  TextureBuffers b = texture_buffers(s);
  ASSERT_EQ(b.info.size(), 2u);
  EXPECT_EQ(b.info[0].levels, 3u);
  EXPECT_EQ(b.info[1].levels, 2u);
  EXPECT_EQ(b.info[1].offset, 16u + 4u + 1u);
  EXPECT_EQ(b.texels.size(), 16u + 4u + 1u + 3u + 1u);
  for (size_t i = 16; i < 21; ++i) {
    EXPECT_FLOAT_EQ(b.texels[i].x, 0.5f) << i;
    EXPECT_FLOAT_EQ(b.texels[i].z, 0.5f) << i;
  }
  EXPECT_NEAR(b.texels.back().x, 0.4f, 1e-6f);
  ShadingData sd{nullptr, nullptr, nullptr, b.info.data(), b.texels.data()};
  float u = 0.125f, v = 0.875f;  // the centre of the top-left texel (red)
  EXPECT_FLOAT_EQ(sample_texture(sd, 0, u, v, 0.0f).x, 1.0f);
  EXPECT_FLOAT_EQ(sample_texture(sd, 0, u, v, 1.0f).x, 1.0f);
  EXPECT_FLOAT_EQ(sample_texture(sd, 0, u, v, 2.0f).x, 0.5f);
  EXPECT_NEAR(sample_texture(sd, 0, u, v, std::sqrt(2.0f)).x, 0.75f, 1e-6f);
  EXPECT_FLOAT_EQ(sample_texture(sd, 0, u, v, 1e6f).z, 0.5f);  // beyond the chain: the 1 x 1 level
  TextureInfo level1 = texture_level(b.info[0], 1);
  EXPECT_EQ(level1.offset, 16u);
  EXPECT_EQ(level1.width, 2u);
}

// The footprint in texels: a cone of width 0.1 head-on on a triangle whose uv square of 1 covers 2 x 2 world units
// (0.5 uv per unit), on a 64 x 64 texture, is 0.1 * 0.5 * 64 = 3.2 texels; twice that at 60 degrees.
TEST(Texture, FootprintFromTheConeAndTheUvDensity) {
  std::vector<TextureInfo> info{{0, 64, 64, 7}};
  ShadingData sd{nullptr, nullptr, nullptr, info.data(), nullptr};
  SurfacePoint sp{};
  sp.ng = make_float3(0, 0, 1);
  sp.dir = make_float3(0, 0, -1);
  sp.cone = 0.1f;
  sp.uv_density = 0.5f;
  EXPECT_NEAR(texture_footprint(sd, 0, sp), 3.2f, 1e-5f);
  sp.dir = make_float3(std::sin(1.0471976f), 0, -std::cos(1.0471976f));
  EXPECT_NEAR(texture_footprint(sd, 0, sp), 6.4f, 1e-4f);
  sp.cone = 0.0f;
  EXPECT_EQ(texture_footprint(sd, 0, sp), 0.0f);
}

}  // namespace
}  // namespace raytree
