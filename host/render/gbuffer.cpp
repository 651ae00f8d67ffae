// gbuffer.cpp: see gbuffer.h.
#include "render/gbuffer.h"

#include <filesystem>

#include "kernels/gbuffer.h"
#include "render/render.h"
#include "util/errors.h"

namespace raytree {
namespace {

struct AovInfo {
  const char* name;
  uint bit;
  std::vector<std::string> channels;
};

const std::vector<AovInfo>& aov_table() {
  static const std::vector<AovInfo> table = {
      {"depth", AOV_DEPTH, {"Z"}},
      {"position", AOV_POSITION, {"P.X", "P.Y", "P.Z"}},
      {"normal", AOV_NORMAL, {"N.X", "N.Y", "N.Z"}},
      {"albedo", AOV_ALBEDO, {"albedo.R", "albedo.G", "albedo.B"}},
      {"object", AOV_OBJECT, {"objectId"}},
      {"material", AOV_MATERIAL, {"materialId"}},
  };
  return table;
}

float id_value(uint id) { return id == NO_INDEX ? -1.0f : float(id); }

// A hit's position in world coordinates: its working-frame position plus the origin, in double.
void append_world_position(const GBufferSample& s, const glm::dvec3& origin, std::vector<float>& out) {
  glm::dvec3 world =
      glm::dvec3(s.position.x, s.position.y, s.position.z) + (s.prim == PRIM_NONE ? glm::dvec3(0.0) : origin);
  out.insert(out.end(), {float(world.x), float(world.y), float(world.z)});
}

// Appends AOV `bit`'s channel values of sample s.
void append_values(uint bit, const GBufferSample& s, const glm::dvec3& origin, std::vector<float>& out) {
  switch (bit) {
    case AOV_DEPTH:
      out.push_back(s.position.w);
      break;
    case AOV_POSITION:
      append_world_position(s, origin, out);
      break;
    case AOV_NORMAL:
      out.insert(out.end(), {s.normal.x, s.normal.y, s.normal.z});
      break;
    case AOV_ALBEDO:
      out.insert(out.end(), {s.albedo.x, s.albedo.y, s.albedo.z});
      break;
    case AOV_OBJECT:
      out.push_back(id_value(s.object));
      break;
    case AOV_MATERIAL:
      out.push_back(id_value(s.material));
      break;
  }
}

std::string lower_ext(const std::string& path) {
  std::string e = std::filesystem::path(path).extension().string();
  for (char& c : e) c = char(std::tolower((unsigned char)c));
  return e;
}

}  // namespace

uint parse_aovs(const std::string& list) {
  std::string valid;
  for (const AovInfo& a : aov_table()) valid += std::string(valid.empty() ? "" : ", ") + a.name;
  uint bits = 0;
  size_t start = 0;
  while (true) {
    size_t comma = list.find(',', start);
    std::string name = list.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    uint bit = 0;
    for (const AovInfo& a : aov_table())
      if (name == a.name) bit = a.bit;
    if (!bit) throw InputError("--aov: unknown AOV '" + name + "' (expected a comma-separated list of " + valid + ")");
    bits |= bit;
    if (comma == std::string::npos) return bits;
    start = comma + 1;
  }
}

void GBuffer::reset(int w, int h) {
  width = w;
  height = h;
  samples.assign(size_t(w) * size_t(h), gbuffer_miss());
}

Channels aov_channels(const GBuffer& g, uint aovs) {
  Channels ch;
  for (const AovInfo& a : aov_table())
    if (aovs & a.bit) ch.names.insert(ch.names.end(), a.channels.begin(), a.channels.end());
  ch.data.reserve(g.samples.size() * ch.names.size());
  for (const GBufferSample& s : g.samples)
    for (const AovInfo& a : aov_table())
      if (aovs & a.bit) append_values(a.bit, s, g.origin, ch.data);
  return ch;
}

std::string aov_name_of_channel(const std::string& channel) {
  for (const AovInfo& a : aov_table())
    for (const std::string& c : a.channels)
      if (c == channel) return a.name;
  return "";
}

std::string aov_path(const std::string& out, const std::string& aov_name) {
  std::filesystem::path p(out);
  return (p.parent_path() / (p.stem().string() + "." + aov_name + ".exr")).string();
}

void write_image_and_aovs(const std::string& out, const Image& img, const GBuffer& g, uint aovs,
                          const ImageAttributes& attributes) {
  if (!aovs) return write_image(out, img, attributes);
  if (lower_ext(out) == ".exr") return write_exr_channels(out, img, true, aov_channels(g, aovs), attributes);
  write_image(out, img);
  for (const AovInfo& a : aov_table())
    if (aovs & a.bit) write_exr_channels(aov_path(out, a.name), img, false, aov_channels(g, a.bit), attributes);
}

}  // namespace raytree
