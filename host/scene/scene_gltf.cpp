// scene_gltf.cpp: glTF 2.0 scenes (.gltf with its .bin and image files, or .glb) through Debian's tinygltf
// (libtinygltf-dev), which parses the JSON or GLB container and reads the buffers. This file checks every index
// and byte range itself (tinygltf leaves most of them unchecked) and maps the model onto the Scene:
// - The node hierarchy of the default scene (else scene 0; without scenes, every root node), with TRS or matrix
//   transforms. Each mesh primitive of mode TRIANGLES becomes triangles (other modes are skipped with a
//   warning), indexed with any index component type or not indexed. Attributes of any component type
//   (KHR_mesh_quantization included) are read as floats, normalised ones mapped to [0, 1] or [-1, 1].
//   NORMAL makes Phong-shaded triangles (normals by the inverse transpose); TEXCOORD_0 is stored as (u, 1 - v),
//   since the Scene's v = 0 is the bottom row (the OBJ convention).
// - Instancing is flattened: a mesh used by k nodes is copied k times, transformed. Each copied triangle costs
//   sizeof(Triangle) = 64 bytes, plus sizeof(TriangleAttributes) = 80 when the primitive has normals or
//   texture coordinates: 144 bytes per triangle per instance. Each node with a mesh is one scene object.
// - Materials: metallic-roughness onto raytree's Cook-Torrance model (kernels/microfacet.h, the glTF specification's
//   BRDF), with KHR_materials_transmission, _volume, _ior, _specular (its factor) and _emissive_strength; malformed
//   factors (outside the ranges glTF defines) are errors naming the element. baseColorTexture and
//   metallicRoughnessTexture (and normalTexture: tangent space, per-triangle tangents) images are decoded (by
//   tinygltf's stb_image loader, only when a material the scene uses refers to them) into scene.textures as linear RGB,
//   with alpha in w.
// - load_gltf_scene also reads the first perspective camera node and the KHR_lights_punctual lights, whose
//   intensities are divided by pi (README.md, "glTF 2.0": light units).
#include <stb_image.h>
#include <tiny_gltf.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <glm/gtc/matrix_inverse.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <iostream>
#include <limits>
#include <optional>
#include <set>

#include "scene/floating_origin.h"
#include "scene/scene_loaders.h"
#include "util/errors.h"
#include "util/run_limits.h"
#include "util/srgb.h"

namespace raytree {
namespace {

namespace fs = std::filesystem;

// raytree's diffuse term kd Od Ip (n.l) has no 1/pi, so a glTF light of I cd (point, spot) or I lx
// (directional) becomes Ip = I / pi: a Lambertian surface then has the radiance glTF's reference BRDF gives it.
constexpr double kLightScale = 1.0 / M_PI;
constexpr int kDefaultWidth = 640;
// Extensions a file may require: those this loader reads. Other required material extensions (KHR_materials_*)
// only change how surfaces look, so they are warned about and ignored; any other required extension is an error.
const char* const kSupportedExtensions[] = {
    "KHR_lights_punctual",  "KHR_materials_transmission", "KHR_materials_ior",    "KHR_materials_emissive_strength",
    "KHR_materials_volume", "KHR_materials_specular",     "KHR_mesh_quantization"};

std::string idx(const char* array, size_t i) { return std::string(array) + "[" + std::to_string(i) + "]"; }

void warn(const std::string& file, const std::string& where, const std::string& what) {
  loader_warnings() << "warning: " << file << ": " << where << ": " << what << "\n";
}

// The parsed file and what every step needs to report a problem in it.
struct Gltf {
  std::string file;
  tinygltf::Model model;

  [[noreturn]] void fail(const std::string& where, const std::string& what) const {
    throw InputError(file + ": " + where + ": " + what);
  }
  // Checks that `index` (read at `where`) names one of the `count` elements of the array `array`.
  size_t check_index(int index, size_t count, const char* array, const std::string& where) const {
    if (index < 0 || size_t(index) >= count)
      fail(where, std::string("refers to ") + array + "[" + std::to_string(index) + "], but the file has " +
                      std::to_string(count) + " " + array);
    return size_t(index);
  }
  template <class T>
  const T& at(const std::vector<T>& items, int index, const char* array, const std::string& where) const {
    return items[check_index(index, items.size(), array, where)];
  }
};

// ---------------------------------------------------------------------------------------------------------
// Reading the file

// tinygltf's image callback: keeps the encoded bytes of an image file or data URI instead of decoding them, and
// leaves images in buffer views alone (tinygltf 2.7 hands those over without checking their byte range).
// Images are decoded later, and only when a material needs them, from bytes whose range has been checked.
bool keep_encoded_image(tinygltf::Image* image, const int, std::string*, std::string*, int, int,
                        const unsigned char* bytes, int size, void*) {
  if (image->bufferView < 0 && bytes != nullptr && size > 0) image->image.assign(bytes, bytes + size);
  image->as_is = true;
  return true;
}

std::string one_line(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  std::replace(s.begin(), s.end(), '\n', ';');
  return s.empty() ? "unknown error" : s;
}

// Whether the file is binary glTF: GLB files start with the magic "glTF", whatever their extension.
bool is_glb(const std::string& path) {
  char magic[4] = {};
  std::ifstream(path, std::ios::binary).read(magic, 4);
  return std::memcmp(magic, "glTF", 4) == 0;
}

Gltf read_gltf(const std::string& path) {
  if (!fs::is_regular_file(path)) throw InputError(path + ": glTF file does not exist or is not a file");
  Gltf g{path, {}};
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(&keep_encoded_image, nullptr);
  std::string err, warnings;  // tinygltf only warns about image files, which are checked when they are used
  check_input_file(path);
  bool ok = is_glb(path) ? loader.LoadBinaryFromFile(&g.model, &err, &warnings, path)
                         : loader.LoadASCIIFromFile(&g.model, &err, &warnings, path);
  if (!ok) {
    // tinygltf's messages about buffer files ("File not found : x.bin") do not say which buffer; it reads the
    // buffers in order and keeps those it has read, so the failing one is the next.
    if (err.rfind("File ", 0) == 0)
      g.fail(idx("buffers", g.model.buffers.size()), "cannot read the buffer: " + one_line(err));
    throw InputError(path + ": cannot read the glTF file: " + one_line(err));
  }
  for (size_t i = 0; i < g.model.extensionsRequired.size(); ++i) {
    const std::string& ext = g.model.extensionsRequired[i];
    if (std::find(std::begin(kSupportedExtensions), std::end(kSupportedExtensions), ext) !=
        std::end(kSupportedExtensions))
      continue;
    if (ext.rfind("KHR_materials_", 0) != 0)
      g.fail(idx("extensionsRequired", i), "extension \"" + ext + "\" is not supported");
    warn(path, idx("extensionsRequired", i), "material extension \"" + ext + "\" is not supported; ignored");
  }
  return g;
}

// ---------------------------------------------------------------------------------------------------------
// Accessors

// `length` bytes at `offset` in buffer view `view`, checked to lie inside the view and the view inside its buffer.
const unsigned char* view_bytes(const Gltf& g, int view, size_t offset, size_t length, const std::string& where) {
  const tinygltf::BufferView& bv = g.at(g.model.bufferViews, view, "bufferViews", where);
  std::string bv_where = idx("bufferViews", size_t(view));
  const tinygltf::Buffer& buf = g.at(g.model.buffers, bv.buffer, "buffers", bv_where + ".buffer");
  if (bv.byteOffset > buf.data.size() || bv.byteLength > buf.data.size() - bv.byteOffset)
    g.fail(bv_where, "bytes " + std::to_string(bv.byteOffset) + " + " + std::to_string(bv.byteLength) +
                         " extend past the end of buffers[" + std::to_string(bv.buffer) + "] (" +
                         std::to_string(buf.data.size()) + " bytes)");
  if (offset > bv.byteLength || length > bv.byteLength - offset)
    g.fail(where, "bytes " + std::to_string(offset) + " + " + std::to_string(length) + " extend past the end of " +
                      bv_where + " (" + std::to_string(bv.byteLength) + " bytes)");
  return buf.data.data() + bv.byteOffset + offset;
}

// One component as a double: integers as they are, or mapped to [0, 1] or [-1, 1] if normalised (glTF 2.0, 3.11).
double decode_component(const unsigned char* p, int type, bool normalized) {
  auto get = [p](auto v) {
    std::memcpy(&v, p, sizeof v);
    return v;
  };
  switch (type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
      return normalized ? std::max(get(int8_t()) / 127.0, -1.0) : get(int8_t());
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return normalized ? get(uint8_t()) / 255.0 : get(uint8_t());
    case TINYGLTF_COMPONENT_TYPE_SHORT:
      return normalized ? std::max(get(int16_t()) / 32767.0, -1.0) : get(int16_t());
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
      return normalized ? get(uint16_t()) / 65535.0 : get(uint16_t());
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
      return normalized ? get(uint32_t()) / 4294967295.0 : get(uint32_t());
    default:
      return get(float());  // TINYGLTF_COMPONENT_TYPE_FLOAT; other types are rejected before
  }
}

const int kAttributeComponents[] = {TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_COMPONENT_TYPE_BYTE,
                                    TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_COMPONENT_TYPE_SHORT,
                                    TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT};
const int kIndexComponents[] = {TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT,
                                TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT};

template <size_t N>
bool one_of(int v, const int (&allowed)[N]) {
  return std::find(std::begin(allowed), std::end(allowed), v) != std::end(allowed);
}

// Replaces the elements a sparse accessor lists (glTF 2.0, 3.6.2.3).
template <class T>
void apply_sparse(const Gltf& g, const tinygltf::Accessor& a, const std::string& where, size_t components,
                  std::vector<T>& out) {
  const auto& sp = a.sparse;
  if (sp.count < 0 || size_t(sp.count) > a.count)
    g.fail(where + ".sparse.count", "must be from 0 to the accessor's count");
  if (!one_of(sp.indices.componentType, kIndexComponents))
    g.fail(where + ".sparse.indices.componentType", "must be an unsigned integer type");
  if (sp.indices.byteOffset < 0 || sp.values.byteOffset < 0) g.fail(where + ".sparse", "byteOffset must be >= 0");
  size_t n = size_t(sp.count), isize = size_t(tinygltf::GetComponentSizeInBytes(uint32_t(sp.indices.componentType)));
  size_t vsize = size_t(tinygltf::GetComponentSizeInBytes(uint32_t(a.componentType)));
  const unsigned char* ip =
      view_bytes(g, sp.indices.bufferView, size_t(sp.indices.byteOffset), n * isize, where + ".sparse.indices");
  const unsigned char* vp = view_bytes(g, sp.values.bufferView, size_t(sp.values.byteOffset), n * components * vsize,
                                       where + ".sparse.values");
  for (size_t i = 0; i < n; ++i) {
    double target = decode_component(ip + i * isize, sp.indices.componentType, false);
    if (target >= double(a.count))
      g.fail(where + ".sparse.indices", "index " + std::to_string(size_t(target)) + " is out of range");
    for (size_t k = 0; k < components; ++k)
      out[size_t(target) * components + k] =
          T(decode_component(vp + (i * components + k) * vsize, a.componentType, a.normalized));
  }
}

// The elements of accessor `index` (referred to at `where`) as count * components values of type T, after
// checking its type, component type and byte range. An accessor without a buffer view is all zeros.
template <class T, size_t N>
std::vector<T> read_accessor(const Gltf& g, int index, const std::string& where, int type, const int (&allowed)[N]) {
  const tinygltf::Accessor& a = g.at(g.model.accessors, index, "accessors", where);
  std::string aw = idx("accessors", size_t(index)) + " (" + where + ")";
  if (a.type != type)
    g.fail(aw, "has " + std::to_string(tinygltf::GetNumComponentsInType(uint32_t(a.type))) +
                   " components per element; expected " +
                   std::to_string(tinygltf::GetNumComponentsInType(uint32_t(type))));
  if (!one_of(a.componentType, allowed))
    g.fail(aw, "has a component type (" + std::to_string(a.componentType) + ") not allowed here");
  size_t components = size_t(tinygltf::GetNumComponentsInType(uint32_t(a.type)));
  size_t csize = size_t(tinygltf::GetComponentSizeInBytes(uint32_t(a.componentType))), esize = components * csize;
  // With a buffer view, the count is bounded by the file's data (checked before anything is allocated).
  const size_t kMaxZeroElements = size_t(1) << 24;
  if (a.bufferView < 0 && a.count > kMaxZeroElements)
    g.fail(aw, "count " + std::to_string(a.count) + " is too large for an accessor without a bufferView");
  const unsigned char* p = nullptr;
  size_t stride = esize;
  if (a.bufferView >= 0 && a.count > 0) {
    const tinygltf::BufferView& bv = g.at(g.model.bufferViews, a.bufferView, "bufferViews", aw + ".bufferView");
    stride = bv.byteStride ? bv.byteStride : esize;
    if (stride < esize)
      g.fail(idx("bufferViews", size_t(a.bufferView)), "byteStride is smaller than an element of " + aw);
    if (a.count - 1 > bv.byteLength / stride)
      g.fail(aw, "extends past the end of " + idx("bufferViews", size_t(a.bufferView)));
    p = view_bytes(g, a.bufferView, a.byteOffset, (a.count - 1) * stride + esize, aw);
  }
  std::vector<T> out(a.count * components, T(0));
  for (size_t i = 0; p && i < a.count; ++i)
    for (size_t k = 0; k < components; ++k)
      out[i * components + k] = T(decode_component(p + i * stride + k * csize, a.componentType, a.normalized));
  if (a.sparse.isSparse) apply_sparse(g, a, aw, components, out);
  return out;
}

// ---------------------------------------------------------------------------------------------------------
// Meshes

// A triangle primitive's vertices, read once per mesh and copied into the scene per node that uses it.
struct PrimitiveData {
  std::string where;                          // "meshes[m].primitives[p]"
  std::vector<glm::vec3> positions, normals;  // normals: empty if it has none
  std::vector<glm::vec2> uvs;                 // (u, 1 - v); empty if it has none
  std::vector<uint32_t> indices;              // three per triangle
  int material = -1;                          // glTF material index, -1 for none
};

template <class V>
std::vector<V> group(const std::vector<float>& flat) {
  std::vector<V> out(flat.size() / size_t(V::length()));
  for (size_t i = 0; i < out.size(); ++i)
    for (int k = 0; k < V::length(); ++k) out[i][k] = flat[i * size_t(V::length()) + size_t(k)];
  return out;
}

// Reads attribute `name` of a primitive if it has it; it must have one value per vertex.
template <class V>
std::vector<V> read_attribute(const Gltf& g, const tinygltf::Primitive& p, const std::string& where, const char* name,
                              int type, size_t vertices) {
  auto it = p.attributes.find(name);
  if (it == p.attributes.end()) return {};
  std::string aw = where + ".attributes." + name;
  std::vector<V> values = group<V>(read_accessor<float>(g, it->second, aw, type, kAttributeComponents));
  if (values.size() != vertices)
    g.fail(aw, "has " + std::to_string(values.size()) + " values for " + std::to_string(vertices) + " vertices");
  return values;
}

std::vector<uint32_t> read_indices(const Gltf& g, const tinygltf::Primitive& p, const std::string& where,
                                   size_t vertices) {
  std::vector<uint32_t> indices;
  if (p.indices < 0) {
    indices.resize(vertices);
    for (size_t i = 0; i < vertices; ++i) indices[i] = uint32_t(i);
  } else {
    indices = read_accessor<uint32_t>(g, p.indices, where + ".indices", TINYGLTF_TYPE_SCALAR, kIndexComponents);
  }
  std::string iw = where + (p.indices < 0 ? "" : ".indices");
  if (indices.size() % 3 != 0) g.fail(iw, std::to_string(indices.size()) + " vertices do not make whole triangles");
  for (size_t i = 0; i < indices.size(); ++i)
    if (indices[i] >= vertices)
      g.fail(iw, "index " + std::to_string(indices[i]) + " (element " + std::to_string(i) +
                     ") is out of range: POSITION has " + std::to_string(vertices) + " vertices");
  return indices;
}

// A primitive of mode TRIANGLES, or nothing (with a warning) for points, lines, strips and fans.
std::optional<PrimitiveData> read_primitive(const Gltf& g, size_t mesh, size_t prim) {
  const tinygltf::Primitive& p = g.model.meshes[mesh].primitives[prim];
  PrimitiveData out;
  out.where = idx("meshes", mesh) + "." + idx("primitives", prim);
  if (p.mode != TINYGLTF_MODE_TRIANGLES) {
    warn(g.file, out.where, "mode " + std::to_string(p.mode) + " is not TRIANGLES (4); skipped");
    return std::nullopt;
  }
  auto pos = p.attributes.find("POSITION");
  if (pos == p.attributes.end()) g.fail(out.where + ".attributes", "has no POSITION");
  std::string pw = out.where + ".attributes.POSITION";
  out.positions = group<glm::vec3>(read_accessor<float>(g, pos->second, pw, TINYGLTF_TYPE_VEC3, kAttributeComponents));
  size_t n = out.positions.size();
  out.normals = read_attribute<glm::vec3>(g, p, out.where, "NORMAL", TINYGLTF_TYPE_VEC3, n);
  out.uvs = read_attribute<glm::vec2>(g, p, out.where, "TEXCOORD_0", TINYGLTF_TYPE_VEC2, n);
  for (glm::vec2& uv : out.uvs) uv.y = 1.0f - uv.y;
  out.indices = read_indices(g, p, out.where, n);
  if (p.material >= 0) g.check_index(p.material, g.model.materials.size(), "materials", out.where + ".material");
  out.material = p.material;
  return out;
}

// ---------------------------------------------------------------------------------------------------------
// Nodes

// A node's world transform is kept in double (node translations are doubles in the file), so a scene far from the
// origin reaches the working frame (floating_origin.h) as precisely as the file places it.
struct PlacedNode {
  size_t node;
  glm::dmat4 world;
};

std::vector<double> checked_vector(const Gltf& g, const std::vector<double>& v, size_t size, const std::string& where) {
  if (v.size() != size) g.fail(where, "expected " + std::to_string(size) + " numbers");
  for (double x : v)
    if (!std::isfinite(x)) g.fail(where, "must be finite numbers");
  return v;
}

glm::vec3 vec3_of(const std::vector<double>& v) { return glm::vec3(float(v[0]), float(v[1]), float(v[2])); }

glm::dvec3 dvec3_of(const std::vector<double>& v) { return glm::dvec3(v[0], v[1], v[2]); }

glm::dmat4 local_transform(const Gltf& g, size_t index) {
  const tinygltf::Node& n = g.model.nodes[index];
  std::string where = idx("nodes", index);
  if (!n.matrix.empty())
    return glm::make_mat4(checked_vector(g, n.matrix, 16, where + ".matrix").data());  // column-major
  glm::dmat4 m(1.0);
  if (!n.translation.empty())
    m = glm::translate(m, dvec3_of(checked_vector(g, n.translation, 3, where + ".translation")));
  if (!n.rotation.empty()) {
    std::vector<double> q = checked_vector(g, n.rotation, 4, where + ".rotation");  // x y z w
    glm::dquat r{q[3], q[0], q[1], q[2]};                                           // glm takes w first
    if (!(float(glm::length(r)) > 0.0f)) g.fail(where + ".rotation", "must not be the zero quaternion");
    m = m * glm::mat4_cast(glm::normalize(r));
  }
  if (!n.scale.empty()) m = glm::scale(m, dvec3_of(checked_vector(g, n.scale, 3, where + ".scale")));
  return m;
}

// The root nodes: those of the default scene, else of scene 0; without scenes, every node that is nobody's child.
std::vector<std::pair<int, std::string>> root_nodes(const Gltf& g) {
  const tinygltf::Model& m = g.model;
  std::vector<std::pair<int, std::string>> roots;
  if (!m.scenes.empty()) {
    size_t s = m.defaultScene >= 0 ? g.check_index(m.defaultScene, m.scenes.size(), "scenes", "scene") : 0;
    for (size_t i = 0; i < m.scenes[s].nodes.size(); ++i)
      roots.emplace_back(m.scenes[s].nodes[i], idx("scenes", s) + "." + idx("nodes", i));
    return roots;
  }
  std::vector<bool> is_child(m.nodes.size(), false);
  for (const tinygltf::Node& n : m.nodes)
    for (int c : n.children)
      if (c >= 0 && size_t(c) < m.nodes.size()) is_child[size_t(c)] = true;
  for (size_t i = 0; i < m.nodes.size(); ++i)
    if (!is_child[i]) roots.emplace_back(int(i), idx("nodes", i));
  return roots;
}

// Every node of the scene with its world transform, depth first in file order. A node reached twice (a cycle or
// a second parent, which glTF forbids) is an error; the walk keeps its own stack, so deep trees are safe.
std::vector<PlacedNode> place_nodes(const Gltf& g) {
  struct Pending {
    int node;
    std::string where;
    glm::dmat4 parent;
  };
  std::vector<Pending> stack;
  std::vector<std::pair<int, std::string>> roots = root_nodes(g);
  for (auto it = roots.rbegin(); it != roots.rend(); ++it) stack.push_back({it->first, it->second, glm::dmat4(1.0)});
  std::vector<bool> seen(g.model.nodes.size(), false);
  std::vector<PlacedNode> placed;
  while (!stack.empty()) {
    Pending p = std::move(stack.back());
    stack.pop_back();
    size_t n = g.check_index(p.node, g.model.nodes.size(), "nodes", p.where);
    if (seen[n]) g.fail(p.where, idx("nodes", n) + " is reached twice (a node has one parent at most and no cycles)");
    seen[n] = true;
    glm::dmat4 world = p.parent * local_transform(g, n);
    placed.push_back({n, world});
    const std::vector<int>& children = g.model.nodes[n].children;
    for (size_t c = children.size(); c-- > 0;)
      stack.push_back({children[c], idx("nodes", n) + "." + idx("children", c), world});
  }
  return placed;
}

// ---------------------------------------------------------------------------------------------------------
// Images

// An image decoded (by tinygltf's stb_image loader) to linear RGB, with alpha (linear; 1 without) in w. Colour textures
// (base colour, emissive) are sRGB-encoded whatever their bit depth (glTF 2.0, 3.9); metallic-roughness textures are
// linear.
TextureImage decode_image(const Gltf& g, size_t index, bool srgb) {
  const tinygltf::Image& img = g.model.images[index];
  std::string where = idx("images", index);
  const unsigned char* bytes = img.image.data();
  size_t size = img.image.size();
  if (img.bufferView >= 0) {
    size = g.at(g.model.bufferViews, img.bufferView, "bufferViews", where + ".bufferView").byteLength;
    bytes = view_bytes(g, img.bufferView, 0, size, where + ".bufferView");
  }
  if (size == 0)
    g.fail(where, img.uri.empty() ? "has no image data" : "cannot read the image file \"" + img.uri + "\"");
  if (size > size_t(std::numeric_limits<int>::max())) g.fail(where, "is too large");
  // The size the header claims, before stb_image allocates for it: a small file may claim a huge image.
  int claimed_w = 0, claimed_h = 0, claimed_c = 0;
  if (stbi_info_from_memory(bytes, int(size), &claimed_w, &claimed_h, &claimed_c) &&
      uint64_t(claimed_w) * uint64_t(claimed_h) > limits().max_texture_pixels)
    g.fail(where, "claims " + std::to_string(claimed_w) + "x" + std::to_string(claimed_h) +
                      " pixels, past the texture limit of " + std::to_string(limits().max_texture_pixels) +
                      " pixels (--max-texture-pixels raises it)");
  tinygltf::Image decoded;
  std::string err, warnings;
  if (!tinygltf::LoadImageData(&decoded, int(index), &err, &warnings, 0, 0, bytes, int(size), nullptr))
    g.fail(where, "cannot decode the image: " + one_line(err));
  TextureImage t;
  t.path = img.uri.empty() ? g.file + ":" + where : (fs::path(g.file).parent_path() / img.uri).string();
  t.width = decoded.width;
  t.height = decoded.height;
  size_t texels = size_t(t.width) * size_t(t.height), comps = size_t(decoded.component),
         bytes_per = decoded.bits == 16 ? 2 : 1;
  t.texels.resize(texels);
  bool has_alpha = comps == 2 || comps == 4;  // grey + alpha, or RGBA
  for (size_t i = 0; i < texels; ++i) {
    float c[4];
    for (size_t k = 0; k < 4; ++k) {
      size_t ch = k < 3 ? std::min(k, has_alpha ? comps - 2 : comps - 1) : comps - 1;
      const unsigned char* p = &decoded.image[(i * comps + ch) * bytes_per];
      uint16_t wide = 0;  // stb_image's 16-bit texels are native uint16_t
      if (bytes_per == 2) std::memcpy(&wide, p, 2);
      float v = bytes_per == 2 ? float(wide) / 65535.0f : float(p[0]) / 255.0f;
      c[k] = k == 3 ? (has_alpha ? v : 1.0f) : srgb ? srgb_decode(v) : v;
    }
    t.texels[i] = make_float4(c[0], c[1], c[2], c[3]);
  }
  return t;
}

// The image a material's texture refers to, or -1 if it has none.
int texture_image(const Gltf& g, const tinygltf::TextureInfo& info, const std::string& where) {
  if (info.index < 0) return -1;
  if (info.texCoord != 0)
    warn(g.file, where, "uses TEXCOORD_" + std::to_string(info.texCoord) + "; raytree reads TEXCOORD_0 only");
  const tinygltf::Texture& tex = g.at(g.model.textures, info.index, "textures", where + ".index");
  return int(
      g.check_index(tex.source, g.model.images.size(), "images", idx("textures", size_t(info.index)) + ".source"));
}

// The mean texel: how textures that raytree does not sample (metallic-roughness, emissive) enter its materials.
glm::vec3 mean_texel(const TextureImage& t) {
  glm::dvec3 sum(0.0);
  for (const float4& c : t.texels) sum += glm::dvec3(c.x, c.y, c.z);
  return glm::vec3(sum / double(std::max<size_t>(t.texels.size(), 1)));
}

// ---------------------------------------------------------------------------------------------------------
// Materials

// The glTF parameters of a material, checked: factors outside the ranges glTF defines are errors naming the element
// (never clamped; README.md, "glTF 2.0"), as the JSON scene format rejects them.
struct PbrParams {
  glm::vec3 base{1.0f}, emission{0.0f}, absorption{0.0f};
  float alpha = 1.0f, metallic = 1.0f, roughness = 1.0f, transmission = 0.0f, ior = 1.5f, specular = 1.0f;
  bool thin = true;  // without KHR_materials_volume (or with thickness 0) transmission is thin-walled
  int emissive_image = -1;
};

// A number of a material extension, or `fallback` if the extension or the key is absent.
double extension_number(const Gltf& g, const tinygltf::Material& m, const std::string& where, const char* ext,
                        const char* key, double fallback) {
  auto it = m.extensions.find(ext);
  if (it == m.extensions.end() || !it->second.IsObject() || !it->second.Has(key)) return fallback;
  const tinygltf::Value& v = it->second.Get(key);
  if (!v.IsNumber() || !std::isfinite(v.GetNumberAsDouble()))
    g.fail(where + ".extensions." + ext + "." + key, "expected a finite number");
  return v.GetNumberAsDouble();
}

// A factor that glTF defines on [lo, hi] (hi may be infinite).
float checked_factor(const Gltf& g, double v, const std::string& where, double lo = 0.0,
                     double hi = std::numeric_limits<double>::infinity()) {
  if (!(v >= lo && v <= hi))
    g.fail(where, std::to_string(v) + " is out of range: must be from " + std::to_string(lo) +
                      (std::isinf(hi) ? " up" : " to " + std::to_string(hi)));
  return float(v);
}

// The extension's colour (3 numbers from 0 to 1), or `fallback`.
glm::vec3 extension_colour(const Gltf& g, const tinygltf::Material& m, const std::string& where, const char* ext,
                           const char* key, glm::vec3 fallback) {
  auto it = m.extensions.find(ext);
  if (it == m.extensions.end() || !it->second.IsObject() || !it->second.Has(key)) return fallback;
  const tinygltf::Value& v = it->second.Get(key);
  std::string w = where + ".extensions." + ext + "." + key;
  if (!v.IsArray() || v.ArrayLen() != 3) g.fail(w, "expected 3 numbers");
  glm::vec3 c;
  for (int k = 0; k < 3; ++k) {
    if (!v.Get(k).IsNumber()) g.fail(w, "expected 3 numbers");
    c[k] = checked_factor(g, v.Get(k).GetNumberAsDouble(), w, 0.0, 1.0);
  }
  return c;
}

PbrParams read_pbr(const Gltf& g, size_t index) {
  const tinygltf::Material& m = g.model.materials[index];
  std::string where = idx("materials", index);
  std::string pw = where + ".pbrMetallicRoughness";
  const tinygltf::PbrMetallicRoughness& pbr = m.pbrMetallicRoughness;
  PbrParams p;
  std::vector<double> base = checked_vector(g, pbr.baseColorFactor, 4, pw + ".baseColorFactor");
  for (double c : base) checked_factor(g, c, pw + ".baseColorFactor", 0.0, 1.0);
  p.base = vec3_of(base);
  p.alpha = float(base[3]);
  p.metallic = checked_factor(g, pbr.metallicFactor, pw + ".metallicFactor", 0.0, 1.0);
  if (m.alphaMode != "OPAQUE" && m.alphaMode != "MASK" && m.alphaMode != "BLEND")
    g.fail(where + ".alphaMode", "must be \"OPAQUE\", \"MASK\" or \"BLEND\", not \"" + m.alphaMode + "\"");
  checked_factor(g, m.alphaCutoff, where + ".alphaCutoff");
  p.roughness = checked_factor(g, pbr.roughnessFactor, pw + ".roughnessFactor", 0.0, 1.0);
  if (!m.emissiveFactor.empty()) {
    std::vector<double> e = checked_vector(g, m.emissiveFactor, 3, where + ".emissiveFactor");
    for (double c : e) checked_factor(g, c, where + ".emissiveFactor", 0.0, 1.0);
    double strength =
        checked_factor(g, extension_number(g, m, where, "KHR_materials_emissive_strength", "emissiveStrength", 1.0),
                       where + ".extensions.KHR_materials_emissive_strength.emissiveStrength");
    p.emission = vec3_of(e) * float(strength);
    p.emissive_image = texture_image(g, m.emissiveTexture, where + ".emissiveTexture");
  }
  std::string tw = where + ".extensions.KHR_materials_transmission.transmissionFactor";
  p.transmission = checked_factor(
      g, extension_number(g, m, where, "KHR_materials_transmission", "transmissionFactor", 0.0), tw, 0, 1);
  double ior = extension_number(g, m, where, "KHR_materials_ior", "ior", 1.5);
  if (ior < 1.0 || ior > 10.0) {  // glTF allows any ior >= 1 (and 0); raytree's media hold 1 to 10
    warn(g.file, where + ".extensions.KHR_materials_ior.ior", std::to_string(ior) + " clamped to [1, 10]");
    ior = std::min(std::max(ior, 1.0), 10.0);
  }
  p.ior = float(ior);
  p.specular = checked_factor(g, extension_number(g, m, where, "KHR_materials_specular", "specularFactor", 1.0),
                              where + ".extensions.KHR_materials_specular.specularFactor", 0, 1);
  std::string vw = where + ".extensions.KHR_materials_volume";
  double thickness = checked_factor(g, extension_number(g, m, where, "KHR_materials_volume", "thicknessFactor", 0.0),
                                    vw + ".thicknessFactor");
  p.thin = !(thickness > 0.0);
  double distance = extension_number(g, m, where, "KHR_materials_volume", "attenuationDistance",
                                     std::numeric_limits<double>::infinity());
  if (!(distance > 0.0)) g.fail(vw + ".attenuationDistance", "must be > 0");
  glm::vec3 colour = extension_colour(g, m, where, "KHR_materials_volume", "attenuationColor", glm::vec3(1.0f));
  if (!p.thin && std::isfinite(distance))  // Beer-Lambert: colour c remains after the distance: sigma = -ln(c) / d
    for (int k = 0; k < 3; ++k) p.absorption[k] = float(-std::log(std::max(double(colour[k]), 1e-6)) / distance);
  return p;
}

// The Cook-Torrance material of glTF's metallic-roughness parameters (README.md, "glTF 2.0"): the same base colour,
// metallic, roughness, ior and specular factor; transmission as a rough dielectric (kt set so that transmissive shadows
// and media see it), thin-walled unless KHR_materials_volume gives it a thickness, then with its absorption; ka =
// 1 - transmission (the scene's ambient stands for the environment a metal would reflect).
Material cook_torrance_from_pbr(const PbrParams& p) {
  Material m = default_material();
  m.model = MODEL_COOK_TORRANCE;
  m.color = to_float4(p.base);
  m.kd = m.ks = 0.0f;
  m.ka = 1.0f - p.transmission;
  m.metallic = p.metallic;
  m.roughness = p.roughness;
  m.ior = p.ior;
  m.specular = p.specular;
  m.transmission = p.transmission;
  m.emission = to_float4(p.emission);
  float kt = p.transmission * (1.0f - p.metallic);
  if (kt > 0.0f) {
    m.kt = make_float4(kt, kt, kt, 0.0f);
    m.fresnel = FRESNEL_DIELECTRIC;
    m.thin = p.thin ? 1u : 0u;
    m.absorption = to_float4(p.absorption);
  }
  m.alpha = p.alpha;
  return m;
}

// ---------------------------------------------------------------------------------------------------------
// Cameras and lights

// The camera of a perspective camera node, looking down the node's -Z with +Y up; nothing for orthographic ones.
std::optional<CameraSpec> read_camera(const Gltf& g, size_t node, const glm::dmat4& world) {
  std::string where = idx("nodes", node) + ".camera";
  size_t c = g.check_index(g.model.nodes[node].camera, g.model.cameras.size(), "cameras", where);
  const tinygltf::Camera& cam = g.model.cameras[c];
  std::string cw = idx("cameras", c);
  if (cam.type != "perspective") {
    warn(g.file, cw, "camera type \"" + cam.type + "\" is not supported (raytree has pinhole cameras); ignored");
    return std::nullopt;
  }
  CameraSpec spec;
  double yfov = cam.perspective.yfov;
  if (!(yfov > 0.0 && yfov < M_PI)) g.fail(cw + ".perspective.yfov", "must be between 0 and pi radians");
  spec.fov_deg = float(yfov * 180.0 / M_PI);
  double aspect = cam.perspective.aspectRatio;
  if (std::isfinite(aspect) && aspect > 0.0) {
    spec.width = kDefaultWidth;
    spec.height = int(std::min(std::max(std::lround(kDefaultWidth / aspect), 1L), 65536L));
  }
  glm::mat3 axes(world);
  glm::vec3 forward = axes * glm::vec3(0.0f, 0.0f, -1.0f), up = axes * glm::vec3(0.0f, 1.0f, 0.0f);
  if (!(glm::length(glm::cross(forward, up)) > 0.0f) || !std::isfinite(glm::length(forward) + glm::length(up)))
    g.fail(where, "the node's transform is singular: no view direction");
  spec.position = glm::vec3(world[3]);  // world: already in the working frame
  spec.look_at = spec.position + glm::normalize(forward);
  spec.up = glm::normalize(up);
  return spec;
}

// The index of the KHR_lights_punctual light a node refers to, or -1.
int node_light(const Gltf& g, size_t node) {
  const tinygltf::ExtensionMap& ext = g.model.nodes[node].extensions;
  auto it = ext.find("KHR_lights_punctual");
  if (it == ext.end()) return -1;
  std::string where = idx("nodes", node) + ".extensions.KHR_lights_punctual.light";
  if (!it->second.IsObject() || !it->second.Get("light").IsInt()) g.fail(where, "expected a light index");
  int light = it->second.Get("light").GetNumberAsInt();
  g.check_index(light, g.model.lights.size(), "lights", where);
  return light;
}

Light read_light(const Gltf& g, size_t index, const glm::dmat4& world) {
  const tinygltf::Light& gl = g.model.lights[index];
  std::string where = "extensions.KHR_lights_punctual." + idx("lights", index);
  std::vector<double> color =
      gl.color.empty() ? std::vector<double>{1.0, 1.0, 1.0} : checked_vector(g, gl.color, 3, where + ".color");
  if (!(gl.intensity >= 0.0) || !std::isfinite(gl.intensity))
    g.fail(where + ".intensity", "must be a finite number >= 0");
  Light l{};
  glm::vec3 c = glm::max(vec3_of(color), glm::vec3(0.0f));
  l.intensity = to_float4(c * float(gl.intensity * kLightScale));
  l.position = to_float4(glm::vec3(world[3]));
  glm::vec3 dir = glm::mat3(world) * glm::vec3(0.0f, 0.0f, -1.0f);
  if (gl.type != "point" && !(glm::length(dir) > 0.0f))
    g.fail(where, "the light node's transform is singular: no direction");
  l.direction = to_float4(gl.type == "point" ? glm::vec3(0.0f, 0.0f, -1.0f) : glm::normalize(dir));
  l.kq = 1.0f;  // inverse-square falloff for point and spot lights (KHR_lights_punctual); `range` is not used
  l.falloff = 1.0f;
  if (gl.type == "point") {
    l.type = LIGHT_POINT;
  } else if (gl.type == "directional") {
    l.type = LIGHT_DIRECTIONAL;
    l.kc = 1.0f;
    l.kq = 0.0f;
  } else if (gl.type == "spot") {
    double inner = gl.spot.innerConeAngle, outer = gl.spot.outerConeAngle;  // half angles, radians
    if (!(outer > 0.0 && outer <= M_PI / 2)) g.fail(where + ".spot.outerConeAngle", "must be in (0, pi/2]");
    if (!(inner >= 0.0 && inner < outer)) g.fail(where + ".spot.innerConeAngle", "must be in [0, outerConeAngle)");
    l.type = LIGHT_SPOT;
    l.cos_inner = float(std::cos(inner));
    l.cos_outer = float(std::cos(outer));
    l.falloff = 2.0f;  // the smooth (squared) blend of the extension's reference implementation
  } else {
    g.fail(where + ".type", "unknown light type \"" + gl.type + "\" (expected point, spot or directional)");
  }
  return l;
}

// ---------------------------------------------------------------------------------------------------------
// The scene

class GltfReader {
 public:
  GltfReader(Scene& scene, const std::string& path, const MeshMaterials& mm)
      : scene_(scene),
        g_(read_gltf(path)),
        mm_(mm),
        nodes_(place_nodes(g_)),
        meshes_(g_.model.meshes.size()),
        materials_(g_.model.materials.size(), -1),
        cut_(g_.model.materials.size(), false),
        textures_srgb_(g_.model.images.size(), -1),
        textures_linear_(g_.model.images.size(), -1) {}

  // Appends the triangles of every node with a mesh; returns the object index of the first.
  uint append_meshes(const glm::dmat4& xf) {
    std::optional<uint> first;
    for (const PlacedNode& p : nodes_) {
      int mesh = g_.model.nodes[p.node].mesh;
      if (mesh < 0) continue;
      const std::vector<PrimitiveData>& prims =
          mesh_primitives(g_.check_index(mesh, g_.model.meshes.size(), "meshes", idx("nodes", p.node) + ".mesh"));
      if (prims.empty()) continue;
      // Instancing multiplies a mesh by the nodes that share it: the total is capped before anything is copied.
      uint64_t count = 0;
      for (const PrimitiveData& prim : prims) count += prim.indices.size() / 3;
      if (uint64_t(scene_.triangles.size()) + count > limits().max_triangles)
        g_.fail(idx("nodes", p.node), "its mesh " + std::to_string(mesh) + " (" + std::to_string(count) +
                                          " triangles) brings the scene past the limit of " +
                                          std::to_string(limits().max_triangles) +
                                          " triangles (--max-triangles raises it)");
      uint object = new_object(p.node);
      if (!first) first = object;
      for (const PrimitiveData& prim : prims)
        if (!cut_out(prim.material)) append_primitive(prim, xf * p.world, object);
    }
    if (!first) throw InputError(g_.file + ": the scene has no triangle primitives to render");
    return *first;
  }

  // The first perspective camera node in the scene's depth-first order, if any, in the frame of xf.
  bool read_first_camera(const glm::dmat4& xf) {
    for (const PlacedNode& p : nodes_) {
      if (g_.model.nodes[p.node].camera < 0) continue;
      if (std::optional<CameraSpec> c = read_camera(g_, p.node, xf * p.world)) {
        scene_.camera = *c;
        return true;
      }
    }
    return false;
  }

  void read_lights(const glm::dmat4& xf) {
    for (const PlacedNode& p : nodes_)
      if (int light = node_light(g_, p.node); light >= 0)
        scene_.lights.push_back(read_light(g_, size_t(light), xf * p.world));
  }

 private:
  const std::vector<PrimitiveData>& mesh_primitives(size_t mesh) {
    if (!meshes_[mesh]) {
      std::vector<PrimitiveData> prims;
      for (size_t i = 0; i < g_.model.meshes[mesh].primitives.size(); ++i)
        if (std::optional<PrimitiveData> p = read_primitive(g_, mesh, i)) prims.push_back(std::move(*p));
      meshes_[mesh] = std::move(prims);
    }
    return *meshes_[mesh];
  }

  uint new_object(size_t node) {
    const tinygltf::Node& n = g_.model.nodes[node];
    const std::string& mesh_name = g_.model.meshes[size_t(n.mesh)].name;
    std::string name = !n.name.empty() ? n.name : !mesh_name.empty() ? mesh_name : idx("nodes", node);
    scene_.object_names.push_back(fs::path(g_.file).filename().string() + ":" + name);
    return uint(scene_.object_names.size() - 1);
  }

  void append_primitive(const PrimitiveData& prim, const glm::dmat4& world, uint object) {
    uint material = scene_material(prim.material);
    glm::mat3 normal_xf = glm::inverseTranspose(glm::mat3(world));
    std::vector<glm::vec3> p(prim.positions.size()), n(prim.normals.size());
    for (size_t i = 0; i < p.size(); ++i) p[i] = glm::vec3(world * glm::dvec4(prim.positions[i], 1.0));
    for (size_t i = 0; i < n.size(); ++i) n[i] = normal_xf * prim.normals[i];
    bool has_attributes = !n.empty() || !prim.uvs.empty();
    for (size_t t = 0; t < prim.indices.size(); t += 3) {
      const uint32_t* v = &prim.indices[t];
      Triangle tri = make_triangle(to_float4(p[v[0]]), to_float4(p[v[1]]), to_float4(p[v[2]]), material, object);
      if (has_attributes) {
        attach_attributes(scene_, tri, attributes(prim, n, p, v), n.empty() ? SHADING_FLAT : SHADING_PHONG);
      }
      scene_.triangles.push_back(tri);
    }
  }

  // Unit vertex normals (the face normal where a vertex has none or a zero one) and texture coordinates.
  static TriangleAttributes attributes(const PrimitiveData& prim, const std::vector<glm::vec3>& n,
                                       const std::vector<glm::vec3>& p, const uint32_t* v) {
    glm::vec3 face = glm::cross(p[v[1]] - p[v[0]], p[v[2]] - p[v[0]]);
    face = glm::length(face) > 0.0f ? glm::normalize(face) : glm::vec3(0.0f);
    glm::vec3 normal[3];
    glm::vec2 uv[3] = {};
    for (int k = 0; k < 3; ++k) {
      float len = n.empty() ? 0.0f : glm::length(n[v[k]]);
      normal[k] = len > 0.0f && std::isfinite(len) ? n[v[k]] / len : face;
      if (!prim.uvs.empty()) uv[k] = prim.uvs[v[k]];
    }
    TriangleAttributes a{};
    a.n0 = to_float4(normal[0]), a.n1 = to_float4(normal[1]), a.n2 = to_float4(normal[2]);
    a.uv01 = make_float4(uv[0].x, uv[0].y, uv[1].x, uv[1].y);
    a.uv2 = make_float4(uv[2].x, uv[2].y, 0.0f, 0.0f);
    return a;
  }

  // The scene material for a glTF material index: the override, a replacement by name, or a new material.
  uint scene_material(int gltf) {
    if (mm_.override_material >= 0) return uint(mm_.override_material);
    if (gltf < 0) return default_material_index(scene_);
    size_t i = size_t(gltf);
    if (materials_[i] >= 0) return uint(materials_[i]);
    const std::string& name = g_.model.materials[i].name;
    auto mapped = mm_.by_mtl_name.find(name);
    if (!name.empty() && mapped != mm_.by_mtl_name.end()) {
      materials_[i] = mapped->second;
    } else {
      PbrParams pbr = read_pbr(g_, i);
      Material m = cook_torrance_from_pbr(pbr);
      const tinygltf::Material& gm = g_.model.materials[i];
      std::string where = idx("materials", i);
      m.texture = scene_texture(gm.pbrMetallicRoughness.baseColorTexture,
                                where + ".pbrMetallicRoughness.baseColorTexture", true);
      m.pbr_texture = scene_texture(gm.pbrMetallicRoughness.metallicRoughnessTexture,
                                    where + ".pbrMetallicRoughness.metallicRoughnessTexture", false);
      if (gm.normalTexture.index >= 0) {  // tangent space, linear (kernels/surface.h normal_mapped)
        tinygltf::TextureInfo info;
        info.index = gm.normalTexture.index, info.texCoord = gm.normalTexture.texCoord;
        info.extensions = gm.normalTexture.extensions;
        m.normal_texture = scene_texture(info, where + ".normalTexture", false);
        m.normal_scale = float(gm.normalTexture.scale);
      }
      if (pbr.emissive_image >= 0)  // not sampled: the emission takes its mean texel (README.md, "glTF 2.0")
        m.emission = to_float4(to_vec3(m.emission) * mean_texel(decode_image(g_, size_t(pbr.emissive_image), true)));
      warn_unrendered(gm, where, m.texture);
      cut_[i] = gm.alphaMode == "MASK" && !texture_has_alpha(m.texture) && !(pbr.alpha >= float(gm.alphaCutoff));
      scene_.materials.push_back(m);
      scene_.material_names.push_back(fs::path(g_.file).filename().string() + ":" +
                                      (name.empty() ? idx("materials", i) : name));
      materials_[i] = int(scene_.materials.size() - 1);
    }
    return uint(materials_[i]);
  }

  // Whether material `gltf` is wholly cut out: alphaMode MASK with a constant coverage below alphaCutoff. Its
  // primitives are left out, which is exactly what the alpha test would do at every point.
  bool cut_out(int gltf) {
    if (gltf < 0 || mm_.override_material >= 0) return false;
    scene_material(gltf);
    return cut_[size_t(gltf)];
  }

  // Whether scene texture t has texels that are not wholly opaque (its alpha, in w, below 1).
  bool texture_has_alpha(uint t) const {
    if (t == NO_INDEX) return false;
    for (const float4& c : scene_.textures[t].texels)
      if (c.w < 1.0f) return true;
    return false;
  }

  // Warns, naming them, about the parts of material `gm` that raytree does not render, so that an image that lacks
  // them is never silently wrong (README.md, "glTF 2.0"): textured cut-outs and blending, texture
  // transforms and material extensions other than those kSupportedExtensions lists. Each once per file.
  void warn_unrendered(const tinygltf::Material& gm, const std::string& where, uint base_texture) {
    auto once = [&](const std::string& key, const std::string& at, const std::string& what) {
      if (warned_.insert(key).second) warn(g_.file, at, what + " (further such materials not named)");
    };
    bool textured_alpha = texture_has_alpha(base_texture);
    if (gm.alphaMode == "MASK" && textured_alpha)
      once("mask", where + ".alphaMode",
           "MASK with a base colour texture's alpha: raytree has no alpha test in traversal; rendered opaque");
    if (gm.alphaMode == "BLEND" && (textured_alpha || gm.pbrMetallicRoughness.baseColorFactor[3] < 1.0))
      once("blend", where + ".alphaMode", "BLEND is not rendered (no see-through surfaces); rendered opaque");
    for (const auto& [ext, value] : gm.extensions)
      if (std::find(std::begin(kSupportedExtensions), std::end(kSupportedExtensions), ext) ==
          std::end(kSupportedExtensions))
        once("ext:" + ext, where + ".extensions." + ext,
             "material extension \"" + ext + "\" is not supported; ignored");
    const tinygltf::TextureInfo* infos[] = {&gm.pbrMetallicRoughness.baseColorTexture,
                                            &gm.pbrMetallicRoughness.metallicRoughnessTexture, &gm.emissiveTexture};
    if (gm.normalTexture.index >= 0 && gm.normalTexture.extensions.count("KHR_texture_transform"))
      once("transform", where, "KHR_texture_transform is not supported; textures are read untransformed");
    for (const tinygltf::TextureInfo* info : infos)
      if (info->index >= 0 && info->extensions.count("KHR_texture_transform"))
        once("transform", where, "KHR_texture_transform is not supported; textures are read untransformed");
  }

  // The scene texture of a material's texture reference (decoded once per image and encoding), or NO_INDEX.
  uint scene_texture(const tinygltf::TextureInfo& info, const std::string& where, bool srgb) {
    int image = texture_image(g_, info, where);
    if (image < 0) return NO_INDEX;
    int& t = (srgb ? textures_srgb_ : textures_linear_)[size_t(image)];
    if (t < 0) {
      scene_.textures.push_back(decode_image(g_, size_t(image), srgb));
      t = int(scene_.textures.size() - 1);
    }
    return uint(t);
  }

  Scene& scene_;
  Gltf g_;
  MeshMaterials mm_;
  std::vector<PlacedNode> nodes_;
  std::vector<std::optional<std::vector<PrimitiveData>>> meshes_;  // read on first use
  std::vector<int> materials_;                                     // glTF material -> scene material, -1: not yet
  std::vector<bool> cut_;                                          // glTF material -> cut_out
  std::set<std::string> warned_;                                   // what warn_unrendered has said
  std::vector<int> textures_srgb_, textures_linear_;  // glTF image -> scene texture (colour, data), -1: not yet
};

}  // namespace

Scene load_gltf_scene(const std::string& path, const glm::dvec3& origin) {
  Scene scene;
  scene.path = path;
  scene.origin = origin;
  GltfReader reader(scene, path, MeshMaterials{});
  glm::dmat4 frame = world_to_frame(origin);
  reader.append_meshes(frame);
  bool has_camera = reader.read_first_camera(frame);
  reader.read_lights(frame);
  if (!has_camera) add_default_camera(scene);  // add only what is missing
  if (scene.lights.empty()) {
    add_headlight(scene);  // for the file's camera, if it has one
    scene.ambient = glm::vec3(0.1f);
  }
  return scene;
}

uint append_gltf_meshes(Scene& scene, const std::string& path, const glm::dmat4& xf, const MeshMaterials& mm) {
  return GltfReader(scene, path, mm).append_meshes(xf);
}

}  // namespace raytree
