// kinds_test.cpp: the kind tables of kernels/types.h and the host's view of them (host/scene/kinds.h). The numbers
// the tables generate are the ones raytree had before them (kernel-cache keys, printed feature masks, hit files and
// `raytree cast`'s numbering depend on them); every primitive kind has its owner, name, number and bounds through
// the generic code; every light kind its name, and the sampled-light rule of kernels/shade.h agrees with the table.
#include <gtest/gtest.h>

#include "kernels/shade.h"
#include "render/ray_query.h"
#include "test_util.h"

namespace raytree {
namespace {

TEST(Kinds, NumbersAreThoseBeforeTheTables) {
  EXPECT_EQ(uint(PRIM_TRIANGLE), 0u);
  EXPECT_EQ(uint(PRIM_SPHERE), 1u);
  EXPECT_EQ(uint(PRIM_PLANE), 2u);
  EXPECT_EQ(uint(PRIM_SDF), 3u);
  EXPECT_EQ(uint(NUM_PRIM_KINDS), 4u);
  const uint lights[] = {LIGHT_POINT,    LIGHT_DIRECTIONAL, LIGHT_SPOT, LIGHT_QUAD,
                         LIGHT_TRIANGLE, LIGHT_DISC,        LIGHT_LINE};
  for (uint t = 0; t < 7; ++t) EXPECT_EQ(lights[t], t);
  const uint features[] = {FEATURE_TRIANGLES,   FEATURE_SPHERES,
                           FEATURE_PLANES,      FEATURE_REFLECTION,
                           FEATURE_REFRACTION,  FEATURE_SURFACE_DETAIL,
                           FEATURE_SPOT_LIGHTS, FEATURE_TRANSMISSIVE_SHADOWS,
                           FEATURE_AREA_LIGHTS, FEATURE_SDF,
                           FEATURE_MICROFACET};  // added after the tables, as the last bit: the others keep theirs
  for (uint b = 0; b < 11; ++b) EXPECT_EQ(features[b], 1u << b) << b;
  EXPECT_EQ(uint(FEATURE_ALL), 0x7ffu);
  EXPECT_STREQ(feature_name(FEATURE_TRANSMISSIVE_SHADOWS), "transparent-shadows");
  EXPECT_STREQ(feature_name(FEATURE_SDF), "sdf");
}

// Two triangles, a sphere, two planes and an SDF object, each with an object and a material of its own.
Scene one_of_each() {
  Scene s;
  for (int i = 0; i < 6; ++i) test::add_material(s, default_material(), "m" + std::to_string(i));
  for (int i = 0; i < 6; ++i) s.object_names.push_back("o" + std::to_string(i));
  s.triangles.push_back(make_triangle(make_float4(0, 0, 0, 0), make_float4(1, 0, 0, 0), make_float4(0, 1, 0, 0), 0, 0));
  s.triangles.push_back(
      make_triangle(make_float4(-1, 2, 3, 0), make_float4(4, -5, 6, 0), make_float4(7, 8, -9, 0), 1, 1));
  test::add_sphere(s, {1, 2, 3}, 0.5f, 2);  // add_sphere and add_plane name objects of their own: set below
  s.spheres[0].object = 2;
  test::add_plane(s, {0, 1, 0}, 0.0f, 3);
  test::add_plane(s, {1, 0, 0}, 2.0f, 4);
  s.planes[0].object = 3;
  s.planes[1].object = 4;
  SdfObject o{};
  o.lo = make_float4(-1, -2, -3, 0.001f);
  o.hi = make_float4(1, 2, 3, 1.0f);
  o.material = 5;
  o.object = 5;
  s.sdf_objects.push_back(o);
  return s;
}

TEST(Kinds, EveryPrimitiveKindHasItsOwnerNameNumberAndBounds) {
  Scene s = one_of_each();
  struct Case {
    uint ref, owner, id;
    const char* name;
  };
  // cast's numbering: the kinds in table order, each in scene order.
  const Case cases[] = {{prim_ref(PRIM_TRIANGLE, 0), 0, 0, "triangle"}, {prim_ref(PRIM_TRIANGLE, 1), 1, 1, "triangle"},
                        {prim_ref(PRIM_SPHERE, 0), 2, 2, "sphere"},     {prim_ref(PRIM_PLANE, 0), 3, 3, "plane"},
                        {prim_ref(PRIM_PLANE, 1), 4, 4, "plane"},       {prim_ref(PRIM_SDF, 0), 5, 5, "sdf"}};
  for (const Case& c : cases) {
    PrimOwner o = prim_owner(s, c.ref);
    EXPECT_EQ(o.object, c.owner) << c.name;
    EXPECT_EQ(o.material, c.owner) << c.name;
    EXPECT_EQ(prim_id(s, c.ref), c.id) << c.name;
    EXPECT_STREQ(prim_kind_name(prim_kind(c.ref)), c.name);
  }
  EXPECT_EQ(prim_owner(s, PRIM_NONE).object, NO_INDEX);
  EXPECT_EQ(prim_owner(s, prim_ref(PRIM_SPHERE, 1)).object, NO_INDEX);  // past the end
  EXPECT_STREQ(prim_kind_name(NUM_PRIM_KINDS), "unknown");

  PrimBounds t = prim_bounds_of(s, prim_ref(PRIM_TRIANGLE, 1));
  EXPECT_EQ(t.lo, glm::vec3(-1, -5, -9));
  EXPECT_EQ(t.hi, glm::vec3(7, 8, 6));
  PrimBounds sp = prim_bounds_of(s, prim_ref(PRIM_SPHERE, 0));
  EXPECT_EQ(sp.lo, glm::vec3(0.5f, 1.5f, 2.5f));
  EXPECT_EQ(sp.hi, glm::vec3(1.5f, 2.5f, 3.5f));
  PrimBounds sd = prim_bounds_of(s, prim_ref(PRIM_SDF, 0));
  EXPECT_EQ(sd.lo, glm::vec3(-1, -2, -3));
  EXPECT_EQ(sd.hi, glm::vec3(1, 2, 3));
  PrimBounds pl = prim_bounds_of(s, prim_ref(PRIM_PLANE, 0));
  EXPECT_TRUE(std::isinf(pl.lo.x) && pl.lo.x < 0 && std::isinf(pl.hi.z) && pl.hi.z > 0);
  EXPECT_FALSE(kPrimKinds[PRIM_PLANE].bounded);  // planes are tested beside the BVH
  EXPECT_TRUE(kPrimKinds[PRIM_SDF].bounded);

  size_t visited = 0;
  for_each_prim_kind(s, [&](const PrimKind& k, const auto& prims) {
    EXPECT_EQ(k.kind, uint(visited)) << "kinds in table order";
    visited++;
    (void)prims;
  });
  EXPECT_EQ(visited, size_t(NUM_PRIM_KINDS));
}

TEST(Kinds, LightTableGivesNamesAndTheSampledRule) {
  const char* names[] = {"point", "directional", "spot", "quad", "triangle", "disc", "line"};
  for (uint t = 0; t < NUM_LIGHT_KINDS; ++t) {
    EXPECT_STREQ(light_type_name(t), names[t]);
    Light l{};
    l.type = t;
    uint sampling = kLightKinds[t].sampling;
    EXPECT_EQ(is_sampled_light(&l) != 0, sampling != LIGHT_SAMPLES_ONE) << names[t];
    EXPECT_EQ(is_area_light(&l) != 0, sampling == LIGHT_SAMPLES_GRID) << names[t];
    EXPECT_EQ(light_sample_count(t, kLightKinds[t].samples), uint(kLightKinds[t].samples)) << names[t];
  }
  EXPECT_STREQ(light_type_name(NUM_LIGHT_KINDS), "unknown");
  EXPECT_EQ(light_kind(NUM_LIGHT_KINDS), nullptr);
  // Area lights on a grid, line lights along the segment, the others one ray.
  EXPECT_EQ(kLightKinds[LIGHT_DISC].sampling, LIGHT_SAMPLES_GRID);
  EXPECT_EQ(kLightKinds[LIGHT_LINE].sampling, LIGHT_SAMPLES_SEGMENT);
  EXPECT_EQ(kLightKinds[LIGHT_SPOT].sampling, LIGHT_SAMPLES_ONE);
}

}  // namespace
}  // namespace raytree
