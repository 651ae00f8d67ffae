// scene_features.h: what a scene needs, derived from the scene itself: the feature mask its kernels are
// compiled with (kernels/types.h, FEATURE_*), and the plain names `raytree info` prints.
#pragma once

#include <string>
#include <vector>

#include "scene/scene.h"

namespace raytree {

// The FEATURE_* bits a render of the scene with constants sc can use (sc.max_depth 0: no secondary rays).
uint scene_features(const Scene& scene, const SceneConstants& sc);

// The OpenCL build option selecting that variant, e.g. "-DRT_FEATURES=0x15".
std::string feature_build_option(uint mask);

// Names of the variant's bits ("triangles", "reflection", ...).
std::vector<std::string> feature_bit_names(uint mask);

// Everything the scene uses, by plain name: primitive kinds, material components (reflection, refraction,
// fresnel, transparent-shadows, textures, checker, emission), light kinds, shading modes, antialiasing.
std::vector<std::string> scene_feature_names(const Scene& scene, const SceneConstants& sc);

}  // namespace raytree
