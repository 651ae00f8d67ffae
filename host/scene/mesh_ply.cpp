// mesh_ply.cpp: PLY meshes (Greg Turk's polygon file format) in ascii, binary_little_endian and
// binary_big_endian, with every scalar type under its old (char ... double) or sized (int8 ... float64) name;
// a file whose name ends in .gz is read through zlib. raytree uses the vertex element's x y z and, if present,
// nx ny nz (vertex normals, shaded with SHADING_PHONG), and the face element's vertex_indices (or vertex_index)
// list; every other element and property is read past. Faces of more than 3 vertices become a fan from their
// first vertex: PLY faces are convex by convention. Errors name the file and the line (ascii) or the element and
// its 0-based index (binary), and what is wrong. Positions are read and transformed in double (a float64 property
// keeps its precision until the working frame, floating_origin.h, rounds it once).
#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <glm/glm.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "scene/scene_loaders.h"
#include "util/errors.h"
#include "util/file_bytes.h"
#include "util/memory_files.h"

namespace raytree {
namespace {

enum class PlyType { i8, u8, i16, u16, i32, u32, f32, f64 };
enum class PlyFormat { ascii, binary_little_endian, binary_big_endian };

struct PlyProperty {
  std::string name;
  PlyType type = PlyType::f32;  // the value's type, or a list's item type
  bool list = false;
  PlyType count_type = PlyType::u8;  // a list's length type
};

struct PlyElement {
  std::string name;
  size_t count = 0;
  std::vector<PlyProperty> properties;
  int line = 0;  // where the header declares it
};

struct PlyHeader {
  PlyFormat format = PlyFormat::ascii;
  std::vector<PlyElement> elements;
  size_t body_offset = 0;  // the first byte after end_header's line
  int body_line = 0;       // the line the body starts on (ascii)
};

// What raytree keeps of a PLY file.
struct PlyMesh {
  std::vector<glm::dvec3> positions;
  std::vector<glm::vec3> normals;   // one per position, or none
  std::vector<uint32_t> triangles;  // 3 vertex indices per triangle
};

bool is_integer(PlyType t) { return t != PlyType::f32 && t != PlyType::f64; }

bool parse_type(std::string_view s, PlyType& t) {
  static const std::pair<const char*, PlyType> names[] = {
      {"char", PlyType::i8},   {"int8", PlyType::i8},     {"uchar", PlyType::u8},   {"uint8", PlyType::u8},
      {"short", PlyType::i16}, {"int16", PlyType::i16},   {"ushort", PlyType::u16}, {"uint16", PlyType::u16},
      {"int", PlyType::i32},   {"int32", PlyType::i32},   {"uint", PlyType::u32},   {"uint32", PlyType::u32},
      {"float", PlyType::f32}, {"float32", PlyType::f32}, {"double", PlyType::f64}, {"float64", PlyType::f64}};
  for (const auto& [name, type] : names)
    if (s == name) return t = type, true;
  return false;
}

std::vector<std::string_view> split_words(std::string_view line) {
  std::vector<std::string_view> words;
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && std::isspace((unsigned char)line[i])) ++i;
    size_t start = i;
    while (i < line.size() && !std::isspace((unsigned char)line[i])) ++i;
    if (i > start) words.push_back(line.substr(start, i - start));
  }
  return words;
}

const PlyElement* find_element(const PlyHeader& h, const char* name) {
  for (const PlyElement& e : h.elements)
    if (e.name == name) return &e;
  return nullptr;
}

int find_property(const PlyElement& e, std::string_view name) {
  for (size_t i = 0; i < e.properties.size(); ++i)
    if (e.properties[i].name == name) return int(i);
  return -1;
}

// The index of the face element's vertex index list.
int face_index_property(const PlyElement& face) {
  int p = find_property(face, "vertex_indices");
  return p >= 0 ? p : find_property(face, "vertex_index");
}

// Reads the header, line by line, and checks that it describes a mesh raytree can use.
class PlyHeaderParser {
 public:
  PlyHeaderParser(const std::string& data, const std::string& path) : data_(data), path_(path) {}

  PlyHeader parse() {
    std::string_view line;
    if (!next_line(line) || line != "ply") fail("not a PLY file (the first line must be 'ply')");
    bool has_format = false;
    for (;;) {
      if (!next_line(line)) fail("the header has no end_header line");
      std::vector<std::string_view> w = split_words(line);
      if (w.empty() || w[0] == "comment" || w[0] == "obj_info") continue;
      if (w[0] == "end_header" && w.size() == 1) break;
      if (w[0] == "format" && !has_format)
        format(w), has_format = true;
      else if (w[0] == "format")
        fail("a second format line");
      else if (!has_format)
        fail("the format line must come first, after 'ply'");
      else if (w[0] == "element")
        element(w);
      else if (w[0] == "property")
        property(w);
      else
        fail("unknown header line '" + std::string(line) + "'");
    }
    if (!has_format) fail("the header has no format line");
    header_.body_offset = pos_;
    header_.body_line = line_ + 1;
    check_mesh();
    return header_;
  }

 private:
  [[noreturn]] void fail(const std::string& what, int line = 0) const {
    throw InputError(path_ + ":" + std::to_string(line ? line : line_) + ": " + what);
  }

  bool next_line(std::string_view& line) {
    if (pos_ >= data_.size()) return false;
    size_t end = data_.find('\n', pos_);
    if (end == std::string::npos) end = data_.size();
    line = std::string_view(data_).substr(pos_, end - pos_);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    pos_ = std::min(end + 1, data_.size());
    ++line_;
    return true;
  }

  void format(const std::vector<std::string_view>& w) {
    if (w.size() != 3) fail("expected 'format ascii|binary_little_endian|binary_big_endian 1.0'");
    if (w[1] == "ascii")
      header_.format = PlyFormat::ascii;
    else if (w[1] == "binary_little_endian")
      header_.format = PlyFormat::binary_little_endian;
    else if (w[1] == "binary_big_endian")
      header_.format = PlyFormat::binary_big_endian;
    else
      fail("unknown format '" + std::string(w[1]) + "'");
    if (w[2] != "1.0") fail("unsupported PLY version '" + std::string(w[2]) + "' (expected 1.0)");
  }

  void element(const std::vector<std::string_view>& w) {
    if (w.size() != 3) fail("expected 'element NAME COUNT'");
    PlyElement e;
    e.name = std::string(w[1]);
    if (find_element(header_, e.name.c_str())) fail("a second element named '" + e.name + "'");
    e.line = line_;
    unsigned long long count = 0;
    auto [end, ec] = std::from_chars(w[2].data(), w[2].data() + w[2].size(), count);
    if (ec != std::errc() || end != w[2].data() + w[2].size())
      fail("the element count '" + std::string(w[2]) + "' is not a non-negative integer");
    e.count = size_t(count);
    header_.elements.push_back(e);
  }

  void property(const std::vector<std::string_view>& w) {
    if (header_.elements.empty()) fail("a property before any element");
    PlyProperty p;
    bool ok = w.size() == 3
                  ? parse_type(w[1], p.type)
                  : (w.size() == 5 && w[1] == "list" && parse_type(w[2], p.count_type) && parse_type(w[3], p.type));
    if (!ok) fail("expected 'property TYPE NAME' or 'property list COUNT_TYPE ITEM_TYPE NAME' with known types");
    p.list = w.size() == 5;
    p.name = std::string(w.back());
    if (p.list && !is_integer(p.count_type)) fail("a list's length type must be an integer type");
    PlyElement& e = header_.elements.back();
    if (find_property(e, p.name) >= 0) fail("element '" + e.name + "' has two properties named '" + p.name + "'");
    e.properties.push_back(p);
  }

  // A vertex element with scalar x y z (and nx ny nz together or not at all) and a face element with an integer
  // list of vertex indices; no element with more items than the body can hold.
  void check_mesh() const {
    const PlyElement* v = find_element(header_, "vertex");
    const PlyElement* f = find_element(header_, "face");
    if (!v) fail("the header declares no vertex element");
    if (!f) fail("the header declares no face element (a point cloud is not a mesh)");
    for (const char* name : {"x", "y", "z"}) {
      int p = find_property(*v, name);
      if (p < 0 || v->properties[size_t(p)].list)
        fail(std::string("the vertex element has no scalar property '") + name + "'", v->line);
    }
    int normals = 0;
    for (const char* name : {"nx", "ny", "nz"}) {
      int p = find_property(*v, name);
      if (p >= 0 && v->properties[size_t(p)].list)
        fail(std::string("the vertex property '") + name + "' must not be a list", v->line);
      normals += p >= 0;
    }
    if (normals != 0 && normals != 3) fail("the vertex element must have all of nx, ny, nz or none", v->line);
    int idx = face_index_property(*f);
    if (idx < 0 || !f->properties[size_t(idx)].list || !is_integer(f->properties[size_t(idx)].type))
      fail("the face element has no integer list property 'vertex_indices' (or 'vertex_index')", f->line);
    size_t body = data_.size() - header_.body_offset;
    for (const PlyElement& e : header_.elements)
      if (size_t least = min_bytes(e); least > 0 && e.count > body / least)
        fail("the header promises " + std::to_string(e.count) + " " + e.name + " elements, more than the file can hold",
             e.line);
  }

  // The fewest bytes an element can take in the body: its values' sizes (binary), or a character and a blank
  // or newline per value (ascii). Elements without properties take none.
  size_t min_bytes(const PlyElement& e) const {
    static const size_t sizes[] = {1, 1, 2, 2, 4, 4, 4, 8};
    size_t n = 0;
    for (const PlyProperty& p : e.properties)
      n += header_.format == PlyFormat::ascii ? 2 : sizes[int(p.list ? p.count_type : p.type)];
    return header_.format == PlyFormat::ascii && n > 0 ? n - 1 : n;
  }

  const std::string& data_;
  const std::string& path_;
  size_t pos_ = 0;
  int line_ = 0;
  PlyHeader header_;
};

// Where an element is, for error messages.
struct ElementPlace {
  const PlyElement* element = nullptr;
  size_t index = 0;
  std::string str() const { return element ? element->name + " " + std::to_string(index) + ": " : ""; }
};

// The ascii body: one element per line, values separated by blanks.
class AsciiSource {
 public:
  AsciiSource(const std::string& data, const PlyHeader& h, const std::string& path)
      : p_(data.data() + h.body_offset), end_(data.data() + data.size()), line_(h.body_line), path_(path) {}

  void begin(const PlyElement& e, size_t index) {
    place_ = {&e, index};
    skip_blank_lines();
    if (p_ == end_)
      fail("the file ends early (the header promises " + std::to_string(e.count) + " " + e.name + " elements)");
  }
  double real(PlyType) {
    std::string_view t = token();
    double v = 0.0;
    const char* first = t.data() + (t[0] == '+');
    auto [end, ec] = std::from_chars(first, t.data() + t.size(), v);
    if (ec == std::errc::invalid_argument || end != t.data() + t.size())
      fail("'" + std::string(t) + "' is not a number");
    if (ec == std::errc::result_out_of_range)
      return std::strtod(std::string(t).c_str(), nullptr);  // 0, denormal or inf
    return v;
  }
  int64_t integer(PlyType) {
    std::string_view t = token();
    int64_t v = 0;
    const char* first = t.data() + (t[0] == '+');
    auto [end, ec] = std::from_chars(first, t.data() + t.size(), v);
    if (ec != std::errc() || end != t.data() + t.size()) fail("'" + std::string(t) + "' is not an integer");
    return v;
  }
  void skip(PlyType) { token(); }
  void end() {
    while (p_ != end_ && (*p_ == ' ' || *p_ == '\t' || *p_ == '\r')) ++p_;
    if (p_ != end_ && *p_ != '\n')
      fail("more values on the line than the header's properties ('" + std::string(token()) + "' ...)");
  }
  void finish() {
    place_ = {};
    skip_blank_lines();
    if (p_ != end_) fail("data after the last element (do the header's element counts match the data?)");
  }
  [[noreturn]] void fail(const std::string& what) const {
    throw InputError(path_ + ":" + std::to_string(line_) + ": " + place_.str() + what);
  }

 private:
  void skip_blank_lines() {
    for (; p_ != end_ && std::isspace((unsigned char)*p_); ++p_) line_ += *p_ == '\n';
  }
  std::string_view token() {
    while (p_ != end_ && (*p_ == ' ' || *p_ == '\t' || *p_ == '\r')) ++p_;
    if (p_ == end_ || *p_ == '\n') fail("the line ends before the header's properties do");
    const char* start = p_;
    while (p_ != end_ && !std::isspace((unsigned char)*p_)) ++p_;
    return std::string_view(start, size_t(p_ - start));
  }

  const char* p_;
  const char* end_;
  int line_;
  const std::string& path_;
  ElementPlace place_;
};

// The binary bodies: values packed back to back in the file's byte order.
class BinarySource {
 public:
  BinarySource(const std::string& data, const PlyHeader& h, const std::string& path)
      : p_(data.data() + h.body_offset),
        end_(data.data() + data.size()),
        path_(path),
        swap_((h.format == PlyFormat::binary_big_endian) != (__BYTE_ORDER__ == __ORDER_BIG_ENDIAN__)) {}

  void begin(const PlyElement& e, size_t index) { place_ = {&e, index}; }
  double real(PlyType t) { return value<double>(t); }
  int64_t integer(PlyType t) { return value<int64_t>(t); }
  void skip(PlyType t) {
    static const size_t sizes[] = {1, 1, 2, 2, 4, 4, 4, 8};
    size_t n = sizes[int(t)];
    if (size_t(end_ - p_) < n) ends_early();
    p_ += n;
  }
  void end() {}
  void finish() {
    place_ = {};
    if (p_ != end_)
      fail(std::to_string(end_ - p_) +
           " bytes after the last element (do the header's element counts match the data?)");
  }
  [[noreturn]] void fail(const std::string& what) const { throw InputError(path_ + ": " + place_.str() + what); }

 private:
  [[noreturn]] void ends_early() const {
    fail("the data ends early (the header promises " + std::to_string(place_.element->count) + " " +
         place_.element->name + " elements)");
  }
  template <class T>
  T get() {
    if (size_t(end_ - p_) < sizeof(T)) ends_early();
    unsigned char b[sizeof(T)];
    std::memcpy(b, p_, sizeof(T));
    p_ += sizeof(T);
    if (swap_) std::reverse(b, b + sizeof(T));
    T v;
    std::memcpy(&v, b, sizeof(T));
    return v;
  }
  template <class R>
  R value(PlyType t) {
    switch (t) {
      case PlyType::i8:
        return R(get<int8_t>());
      case PlyType::u8:
        return R(get<uint8_t>());
      case PlyType::i16:
        return R(get<int16_t>());
      case PlyType::u16:
        return R(get<uint16_t>());
      case PlyType::i32:
        return R(get<int32_t>());
      case PlyType::u32:
        return R(get<uint32_t>());
      case PlyType::f32:
        return R(get<float>());
      case PlyType::f64:
        return R(get<double>());
    }
    return R(0);
  }

  const char* p_;
  const char* end_;
  const std::string& path_;
  bool swap_;
  ElementPlace place_;
};

template <class Source>
void skip_property(Source& src, const PlyProperty& p) {
  if (!p.list) return src.skip(p.type);
  int64_t n = src.integer(p.count_type);
  if (n < 0) src.fail("negative list length " + std::to_string(n));
  for (int64_t i = 0; i < n; ++i) src.skip(p.type);
}

template <class Source>
void read_vertices(Source& src, const PlyElement& e, PlyMesh& mesh) {
  std::vector<int> role(e.properties.size(), -1);  // 0..5: x y z nx ny nz
  const char* names[] = {"x", "y", "z", "nx", "ny", "nz"};
  for (int r = 0; r < 6; ++r) {
    int p = find_property(e, names[r]);
    if (p >= 0) role[size_t(p)] = r;
  }
  bool normals = find_property(e, "nx") >= 0;
  mesh.positions.resize(e.count);
  if (normals) mesh.normals.resize(e.count);
  for (size_t i = 0; i < e.count; ++i) {
    src.begin(e, i);
    double v[6] = {};
    for (size_t k = 0; k < e.properties.size(); ++k) {
      if (role[k] >= 0)
        v[role[k]] = src.real(e.properties[k].type);
      else
        skip_property(src, e.properties[k]);
    }
    src.end();
    mesh.positions[i] = glm::dvec3(v[0], v[1], v[2]);
    if (normals) mesh.normals[i] = glm::vec3(float(v[3]), float(v[4]), float(v[5]));
  }
}

// One face's vertex indices, checked against the vertex count, as a fan of triangles.
template <class Source>
void read_face_indices(Source& src, const PlyProperty& p, size_t num_vertices, std::vector<uint32_t>& face,
                       PlyMesh& mesh) {
  int64_t n = src.integer(p.count_type);
  if (n < 3) src.fail("a face of " + std::to_string(n) + " vertices (at least 3 are needed)");
  face.clear();
  for (int64_t k = 0; k < n; ++k) {
    int64_t idx = src.integer(p.type);
    if (idx < 0 || uint64_t(idx) >= num_vertices)
      src.fail("vertex index " + std::to_string(idx) + " is out of range (there are " + std::to_string(num_vertices) +
               " vertices)");
    face.push_back(uint32_t(idx));
  }
  for (size_t k = 1; k + 1 < face.size(); ++k)
    mesh.triangles.insert(mesh.triangles.end(), {face[0], face[k], face[k + 1]});
}

template <class Source>
void read_faces(Source& src, const PlyElement& e, size_t num_vertices, PlyMesh& mesh) {
  size_t indices = size_t(face_index_property(e));
  std::vector<uint32_t> face;
  mesh.triangles.reserve(3 * e.count);
  for (size_t i = 0; i < e.count; ++i) {
    src.begin(e, i);
    for (size_t k = 0; k < e.properties.size(); ++k) {
      if (k == indices)
        read_face_indices(src, e.properties[k], num_vertices, face, mesh);
      else
        skip_property(src, e.properties[k]);
    }
    src.end();
  }
}

template <class Source>
PlyMesh read_body(Source src, const PlyHeader& h) {
  PlyMesh mesh;
  size_t num_vertices = find_element(h, "vertex")->count;
  for (const PlyElement& e : h.elements) {
    if (e.name == "vertex") {
      read_vertices(src, e, mesh);
    } else if (e.name == "face") {
      read_faces(src, e, num_vertices, mesh);
    } else if (!e.properties.empty()) {  // an element without properties has nothing to read, whatever its count
      for (size_t i = 0; i < e.count; ++i) {
        src.begin(e, i);
        for (const PlyProperty& p : e.properties) skip_property(src, p);
        src.end();
      }
    }
  }
  src.finish();
  return mesh;
}

// The triangles of a mesh, transformed by xf; with vertex normals (by the inverse transpose of xf, normalised; a
// vertex normal that is zero or not finite is replaced by the face normal) and Phong shading if it has them.
void append_triangles(Scene& scene, const PlyMesh& mesh, const glm::dmat4& xf, uint material, uint object) {
  std::vector<float4> p(mesh.positions.size());
  for (size_t i = 0; i < p.size(); ++i) p[i] = to_float4(glm::vec3(xf * glm::dvec4(mesh.positions[i], 1.0)));
  glm::mat3 nxf = glm::inverse(glm::transpose(glm::mat3(xf)));
  scene.triangles.reserve(scene.triangles.size() + mesh.triangles.size() / 3);
  for (size_t t = 0; t < mesh.triangles.size(); t += 3) {
    const uint32_t* v = &mesh.triangles[t];
    Triangle tri = make_triangle(p[v[0]], p[v[1]], p[v[2]], material, object);
    if (!mesh.normals.empty()) {
      glm::vec3 face = glm::cross(to_vec3(tri.v1) - to_vec3(tri.v0), to_vec3(tri.v2) - to_vec3(tri.v0));
      float4 n[3];
      for (int k = 0; k < 3; ++k) {
        glm::vec3 nk = nxf * mesh.normals[v[k]];
        float len = glm::length(nk);
        n[k] = to_float4(len > 0.0f && std::isfinite(len) ? nk / len : glm::normalize(face));
      }
      TriangleAttributes a{};
      a.n0 = n[0], a.n1 = n[1], a.n2 = n[2];
      attach_attributes(scene, tri, a, SHADING_PHONG);
    }
    scene.triangles.push_back(tri);
  }
}

}  // namespace

uint append_ply_mesh(Scene& scene, const std::string& path, const glm::dmat4& xf, const MeshMaterials& mm) {
  if (!is_input_file(path)) throw InputError(path + ": mesh file does not exist or is not a file");
  std::string data = read_file_bytes(path);
  PlyHeader header = PlyHeaderParser(data, path).parse();
  PlyMesh mesh = header.format == PlyFormat::ascii ? read_body(AsciiSource(data, header, path), header)
                                                   : read_body(BinarySource(data, header, path), header);
  uint material = mm.override_material >= 0 ? uint(mm.override_material) : default_material_index(scene);
  scene.object_names.push_back(std::filesystem::path(path).filename().string());
  uint object = uint(scene.object_names.size() - 1);
  append_triangles(scene, mesh, xf, material, object);
  return object;
}

}  // namespace raytree
