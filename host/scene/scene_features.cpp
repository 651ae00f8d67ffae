// scene_features.cpp: see scene_features.h.
#include "scene/scene_features.h"

#include "kernels/microfacet.h"

#include <algorithm>
#include <cstdio>

namespace raytree {
namespace {

bool any3(float4 v) { return v.x > 0.0f || v.y > 0.0f || v.z > 0.0f; }

struct Uses {
  bool reflection = false, refraction = false, fresnel = false, textures = false, checker = false, emission = false;
  bool microfacet = false, glossy = false;
  bool flat = false, gouraud = false, phong = false;
  uint light_kinds = 0;  // bit t: the scene has a light of kind t
};

Uses scan(const Scene& s, const SceneConstants& sc) {
  Uses u;
  bool secondary = sc.max_depth > 0;
  for (const Material& m : s.materials) {
    u.reflection |= secondary && any3(m.kr);
    u.refraction |= secondary && any3(m.kt);
    u.fresnel |= secondary && m.fresnel != FRESNEL_NONE && (any3(m.kr) || any3(m.kt));
    bool ct = m.model == MODEL_COOK_TORRANCE;
    u.microfacet |= ct;
    u.reflection |= secondary && ct;  // every Cook-Torrance surface reflects (F > 0)
    u.glossy |= secondary && ct && m.roughness >= MICROFACET_MIRROR_ROUGHNESS;
    u.textures |= m.texture != NO_INDEX || m.pbr_texture != NO_INDEX || m.normal_texture != NO_INDEX;
    u.checker |= m.pattern == PATTERN_CHECKER;
    u.emission |= any3(m.emission);
  }
  for (const Light& l : s.lights)
    if (light_kind(l.type)) u.light_kinds |= 1u << l.type;
  for (const Triangle& t : s.triangles) {
    bool smooth = t.attributes != NO_INDEX && t.shading != SHADING_FLAT;
    u.flat |= !smooth;
    u.gouraud |= smooth && t.shading == SHADING_GOURAUD;
    u.phong |= smooth && t.shading == SHADING_PHONG;
  }
  for_each_prim_kind(s, [&](const PrimKind& k, const auto& prims) {
    if (k.kind != PRIM_TRIANGLE && !prims.empty()) u.flat = true;  // only triangles have other shading modes
  });
  return u;
}

}  // namespace

uint scene_features(const Scene& s, const SceneConstants& sc) {
  Uses u = scan(s, sc);
  uint f = 0;
  for_each_prim_kind(s, [&](const PrimKind& k, const auto& prims) {
    if (!prims.empty()) f |= k.feature;
  });
  if (u.reflection || u.refraction) f |= FEATURE_REFLECTION;  // total internal reflection needs it too
  if (u.refraction) f |= FEATURE_REFRACTION;
  if (u.microfacet) f |= FEATURE_MICROFACET;
  if (u.textures || u.checker || u.gouraud || u.phong) f |= FEATURE_SURFACE_DETAIL;
  if (u.refraction && sc.transmissive_shadows) f |= FEATURE_TRANSMISSIVE_SHADOWS;
  for (const LightKind& k : kLightKinds)
    if (u.light_kinds & (1u << k.type)) f |= k.feature;  // spot lights, and every sampled light
  return f;
}

std::string feature_build_option(uint mask) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "-DRT_FEATURES=0x%xu", mask);
  return buf;
}

std::vector<std::string> feature_bit_names(uint mask) {
  std::vector<std::string> names;
  for (uint b = 0; b < NUM_FEATURES; ++b)
    if (mask & (1u << b)) names.push_back(kFeatureNames[b]);
  return names;
}

std::vector<std::string> scene_feature_names(const Scene& s, const SceneConstants& sc) {
  Uses u = scan(s, sc);
  std::vector<std::string> n;
  auto add = [&](bool on, const char* name) {
    if (on) n.push_back(name);
  };
  for_each_prim_kind(s, [&](const PrimKind& k, const auto& prims) { add(!prims.empty(), feature_name(k.feature)); });
  add(u.reflection, "reflection");
  add(u.refraction, "refraction");
  add(u.fresnel, "fresnel");
  add(u.microfacet, "cook-torrance");
  add(u.glossy, "glossy");
  add(u.refraction && sc.transmissive_shadows, "transparent-shadows");
  add(u.textures, "textures");
  add(u.checker, "checker");
  add(u.emission, "emission");
  for (const LightKind& k : kLightKinds)  // kinds that share a name (the area lights) add it once
    add((u.light_kinds & (1u << k.type)) && std::find(n.begin(), n.end(), k.feature_name) == n.end(), k.feature_name);
  add(u.flat, "flat");
  add(u.gouraud, "gouraud");
  add(u.phong, "phong");
  if (s.sampling.spp <= 1)
    n.push_back("antialiasing-none");
  else
    n.push_back(std::string("antialiasing-") + (s.sampling.mode == SAMPLING_JITTERED ? "jittered-" : "regular-") +
                std::to_string(s.sampling.spp) + "spp");
  return n;
}

}  // namespace raytree
