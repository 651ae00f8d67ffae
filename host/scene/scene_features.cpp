// scene_features.cpp: see scene_features.h.
#include "scene/scene_features.h"

#include <cstdio>

namespace raytree {
namespace {

bool any3(float4 v) { return v.x > 0.0f || v.y > 0.0f || v.z > 0.0f; }

struct Uses {
  bool reflection = false, refraction = false, fresnel = false, textures = false, checker = false, emission = false;
  bool point = false, directional = false, spot = false, flat = false, gouraud = false, phong = false;
  bool area = false, line = false;
};

Uses scan(const Scene& s, const SceneConstants& sc) {
  Uses u;
  bool secondary = sc.max_depth > 0;
  for (const Material& m : s.materials) {
    u.reflection |= secondary && any3(m.kr);
    u.refraction |= secondary && any3(m.kt);
    u.fresnel |= secondary && m.fresnel != FRESNEL_NONE && (any3(m.kr) || any3(m.kt));
    u.textures |= m.texture != NO_INDEX;
    u.checker |= m.pattern == PATTERN_CHECKER;
    u.emission |= any3(m.emission);
  }
  for (const Light& l : s.lights) {
    u.point |= l.type == LIGHT_POINT;
    u.directional |= l.type == LIGHT_DIRECTIONAL;
    u.spot |= l.type == LIGHT_SPOT;
    u.area |= l.type == LIGHT_QUAD || l.type == LIGHT_TRIANGLE || l.type == LIGHT_DISC;
    u.line |= l.type == LIGHT_LINE;
  }
  for (const Triangle& t : s.triangles) {
    bool smooth = t.attributes != NO_INDEX && t.shading != SHADING_FLAT;
    u.flat |= !smooth;
    u.gouraud |= smooth && t.shading == SHADING_GOURAUD;
    u.phong |= smooth && t.shading == SHADING_PHONG;
  }
  if (!s.spheres.empty() || !s.planes.empty() || !s.sdf_objects.empty()) u.flat = true;
  return u;
}

const char* const kBitNames[] = {
    "triangles",           "spheres",     "planes", "reflection", "refraction", "surface-detail", "spot-lights",
    "transparent-shadows", "area-lights", "sdf"};

}  // namespace

uint scene_features(const Scene& s, const SceneConstants& sc) {
  Uses u = scan(s, sc);
  uint f = 0;
  if (!s.triangles.empty()) f |= FEATURE_TRIANGLES;
  if (!s.spheres.empty()) f |= FEATURE_SPHERES;
  if (!s.planes.empty()) f |= FEATURE_PLANES;
  if (!s.sdf_objects.empty()) f |= FEATURE_SDF;
  if (u.reflection || u.refraction) f |= FEATURE_REFLECTION;  // total internal reflection needs it too
  if (u.refraction) f |= FEATURE_REFRACTION;
  if (u.textures || u.checker || u.gouraud || u.phong) f |= FEATURE_SURFACE_DETAIL;
  if (u.spot) f |= FEATURE_SPOT_LIGHTS;
  if (u.refraction && sc.transmissive_shadows) f |= FEATURE_TRANSMISSIVE_SHADOWS;
  if (u.area || u.line) f |= FEATURE_AREA_LIGHTS;  // every sampled light
  return f;
}

std::string feature_build_option(uint mask) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "-DRT_FEATURES=0x%xu", mask);
  return buf;
}

std::vector<std::string> feature_bit_names(uint mask) {
  std::vector<std::string> names;
  for (int b = 0; b < int(sizeof kBitNames / sizeof kBitNames[0]); ++b)
    if (mask & (1u << b)) names.push_back(kBitNames[b]);
  return names;
}

std::vector<std::string> scene_feature_names(const Scene& s, const SceneConstants& sc) {
  Uses u = scan(s, sc);
  std::vector<std::string> n;
  auto add = [&](bool on, const char* name) {
    if (on) n.push_back(name);
  };
  add(!s.triangles.empty(), "triangles");
  add(!s.spheres.empty(), "spheres");
  add(!s.planes.empty(), "planes");
  add(!s.sdf_objects.empty(), "sdf");
  add(u.reflection, "reflection");
  add(u.refraction, "refraction");
  add(u.fresnel, "fresnel");
  add(u.refraction && sc.transmissive_shadows, "transparent-shadows");
  add(u.textures, "textures");
  add(u.checker, "checker");
  add(u.emission, "emission");
  add(u.point, "point-lights");
  add(u.directional, "directional-lights");
  add(u.spot, "spot-lights");
  add(u.area, "area-lights");
  add(u.line, "line-lights");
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
