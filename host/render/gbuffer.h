// gbuffer.h: the primary-hit G-buffer of a render (`raytree render --aov`): which AOVs are asked for, the
// per-pixel samples both backends fill (kernels/gbuffer.h), and how they are written: as extra channels of an
// EXR output, or beside a PNG or HDR output as one EXR per AOV (README.md, "AOVs").
#pragma once

#include <glm/glm.hpp>
#include <string>
#include <vector>

#include "kernels/types.h"
#include "render/image_io.h"

namespace raytree {

enum AovBits : uint {
  AOV_DEPTH = 1u << 0,
  AOV_POSITION = 1u << 1,
  AOV_NORMAL = 1u << 2,
  AOV_ALBEDO = 1u << 3,
  AOV_OBJECT = 1u << 4,
  AOV_MATERIAL = 1u << 5,
};

// "depth,position,normal" -> AOV_DEPTH | AOV_POSITION | AOV_NORMAL. Throws InputError naming an unknown or
// empty name and listing the valid ones.
uint parse_aovs(const std::string& list);

// One GBufferSample per pixel, (x, y) at y * width + x, (0, 0) top-left; the misses of gbuffer_miss(). The samples'
// positions are in the scene's working frame (floating_origin.h); `origin` (the scene's, Scene::origin, set by whoever
// asks for the G-buffer; reset() keeps it) takes them back to world coordinates, in double, when they are written.
struct GBuffer {
  int width = 0, height = 0;
  glm::dvec3 origin{0.0};
  std::vector<GBufferSample> samples;
  void reset(int w, int h);
  const GBufferSample& at(int x, int y) const { return samples[size_t(y) * size_t(width) + size_t(x)]; }
};

// The channels of the AOVs in `aovs`, in the order depth, position, normal, albedo, object, material:
// Z; P.X P.Y P.Z; N.X N.Y N.Z; albedo.R albedo.G albedo.B; objectId; materialId. Ids are floats holding the
// integer, -1 for misses. P is in world coordinates (the sample's position plus g.origin, in double, rounded to the
// float of the EXR channel); misses keep 0.
Channels aov_channels(const GBuffer& g, uint aovs);

// The AOV whose channels include `channel` ("Z" -> "depth", "P.X" -> "position", ...), or "" for none.
std::string aov_name_of_channel(const std::string& channel);

// The file each AOV goes to beside a non-EXR output: OUT without its extension, then ".NAME.exr"
// (out.png -> out.depth.exr).
std::string aov_path(const std::string& out, const std::string& aov_name);

// Writes the image and its AOVs: into the one EXR when `out` is .exr, else `out` as usual plus one EXR per AOV
// (aov_path), each EXR with img's data window and the attributes. Each file is written whole or not at all. g holds
// img's pixels.
void write_image_and_aovs(const std::string& out, const Image& img, const GBuffer& g, uint aovs,
                          const ImageAttributes& attributes = {});

}  // namespace raytree
