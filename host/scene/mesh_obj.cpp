// mesh_obj.cpp: Wavefront OBJ/MTL meshes through tinyobjloader (Debian's libtinyobjloader-dev), which
// parses the files and triangulates polygons; this file maps them onto raytree's triangles and materials.
// MTL mapping: Od = Kd (kd = 1, or 0 when Kd is black), ka = mean(Ka), ks = mean(Ks), shininess = Ns,
// emission = Ke; d < 1 and map_d (dissolve, cut-outs) are warned about and rendered opaque. A JSON scene may
// replace any MTL material by name, or all of them (MeshMaterials).
// A face whose three corners have vn normals gets them as vertex normals (transformed by the inverse transpose of
// the mesh transform, normalised) and SHADING_PHONG; one whose corners have vt coordinates gets those as its
// texture coordinates. A face with texture coordinates but no normals keeps flat shading (its attributes hold the
// face normal).
// The file is read into memory first, through zlib when its name ends in .gz (sponza.obj.gz), and parsed from
// there; its mtllib files are looked up in the OBJ file's directory, and one that is missing is a warning (its
// faces get the "default" material), as are tinyobjloader's other complaints.
// tinyobjloader skips what it cannot read, so the text is checked first (check_obj_text): every line must be an OBJ
// statement with well-formed numbers and face corners, and a file must yield at least one face. Random bytes named
// x.obj are an InputError naming the file and the first bad line, not an empty (black) render.
// Positions are read in double (Debian's tinyobjloader_double, real_t = double) and transformed in double, so a
// mesh far from the origin reaches the working frame (floating_origin.h) with the precision its file gives it.
#include <tiny_obj_loader.h>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <glm/glm.hpp>
#include <iostream>
#include <sstream>
#include <string_view>

#include "scene/scene_loaders.h"
#include "util/errors.h"
#include "util/file_bytes.h"
#include "util/memory_files.h"

namespace raytree {

static float mean3(const tinyobj::real_t* v) { return (float(v[0]) + float(v[1]) + float(v[2])) / 3.0f; }

static Material from_mtl(const tinyobj::material_t& mtl) {
  Material m = default_material();
  m.color = make_float4(float(mtl.diffuse[0]), float(mtl.diffuse[1]), float(mtl.diffuse[2]), 0.0f);
  m.kd = mean3(mtl.diffuse) > 0.0f ? 1.0f : 0.0f;
  m.ka = mean3(mtl.ambient);
  m.ks = mean3(mtl.specular);
  m.shininess = mtl.shininess > 0.0 ? float(mtl.shininess) : 1.0f;
  m.emission = make_float4(float(mtl.emission[0]), float(mtl.emission[1]), float(mtl.emission[2]), 0.0f);
  return m;
}

namespace {

// The vertex normals and texture coordinates of a face, where all three corners have them (vn and vt).
class FaceAttributes {
 public:
  FaceAttributes(const tinyobj::attrib_t& attrib, const glm::dmat4& xf, const std::string& path)
      : attrib_(attrib), normal_xf_(glm::inverse(glm::transpose(glm::mat3(xf)))), path_(path) {}

  // Gives t (whose corners are corners[0..2]) its attributes, if its corners have any.
  void apply(Scene& scene, Triangle& t, const tinyobj::index_t* corners, size_t face) const {
    bool normals = true, uvs = true;
    for (int k = 0; k < 3; ++k)
      normals = normals && corners[k].normal_index >= 0, uvs = uvs && corners[k].texcoord_index >= 0;
    if (!normals && !uvs) return;
    glm::vec3 ng = glm::normalize(glm::cross(to_vec3(t.v1) - to_vec3(t.v0), to_vec3(t.v2) - to_vec3(t.v0)));
    float4 n[3], uv[3];
    for (int k = 0; k < 3; ++k) {
      n[k] = to_float4(normals ? normal(corners[k].normal_index, face, ng) : ng);
      uv[k] = uvs ? texcoord(corners[k].texcoord_index, face) : make_float4(0, 0, 0, 0);
    }
    TriangleAttributes a{};
    a.n0 = n[0], a.n1 = n[1], a.n2 = n[2];
    a.uv01 = make_float4(uv[0].x, uv[0].y, uv[1].x, uv[1].y);
    a.uv2 = make_float4(uv[2].x, uv[2].y, 0.0f, 0.0f);
    attach_attributes(scene, t, a, normals ? SHADING_PHONG : SHADING_FLAT);
  }

 private:
  [[noreturn]] void missing(const char* what, size_t face) const {
    throw InputError(path_ + ": face " + std::to_string(face + 1) + " refers to a " + what + " that does not exist");
  }
  // A unit normal; one that is zero or not finite is replaced by the face normal ng.
  glm::vec3 normal(int i, size_t face, glm::vec3 ng) const {
    if (size_t(i) >= attrib_.normals.size() / 3) missing("normal (vn)", face);
    const tinyobj::real_t* v = &attrib_.normals[3 * size_t(i)];
    glm::vec3 n = normal_xf_ * glm::vec3(float(v[0]), float(v[1]), float(v[2]));
    float len = glm::length(n);
    return len > 0.0f && std::isfinite(len) ? n / len : ng;
  }
  float4 texcoord(int i, size_t face) const {
    if (size_t(i) >= attrib_.texcoords.size() / 2) missing("texture coordinate (vt)", face);
    return make_float4(float(attrib_.texcoords[2 * size_t(i)]), float(attrib_.texcoords[2 * size_t(i) + 1]), 0.0f,
                       0.0f);
  }

  const tinyobj::attrib_t& attrib_;
  glm::mat3 normal_xf_;
  const std::string& path_;
};

}  // namespace

namespace {

// What tinyobjloader makes of an OBJ file.
struct ObjFile {
  tinyobj::attrib_t attrib;
  std::vector<tinyobj::shape_t> shapes;
  std::vector<tinyobj::material_t> materials;
};

// tinyobjloader's warnings (a missing MTL file, an unknown usemtl name...) on stderr: the first few lines, then
// how many more there were.
void print_obj_warnings(const std::string& path, const std::string& warnings) {
  const int shown = 3;
  std::istringstream lines(warnings);
  std::string line;
  int count = 0;
  while (std::getline(lines, line))
    if (!line.empty() && count++ < shown) loader_warnings() << "warning: " << path << ": " << line << "\n";
  if (count > shown)
    loader_warnings() << "warning: " << path << ": " << (count - shown) << " more OBJ/MTL warning(s)\n";
}

bool is_number(std::string_view w) {
  std::string s(w);
  char* end = nullptr;
  std::strtod(s.c_str(), &end);
  return !s.empty() && end == s.c_str() + s.size();
}

// One face, line or point corner: v, v/vt, v//vn or v/vt/vn, each a non-zero integer (negative: relative).
bool is_corner(std::string_view w) {
  int parts = 0;
  size_t start = 0;
  for (;;) {
    size_t slash = w.find('/', start);
    std::string_view part = w.substr(start, slash == std::string_view::npos ? w.size() - start : slash - start);
    bool empty_ok = parts == 1 && slash != std::string_view::npos;  // v//vn
    if (part.empty() ? !empty_ok : false) return false;
    if (!part.empty()) {
      size_t i = part[0] == '-' ? 1 : 0;
      if (i == part.size()) return false;
      for (; i < part.size(); ++i)
        if (part[i] < '0' || part[i] > '9') return false;
    }
    ++parts;
    if (slash == std::string_view::npos) break;
    start = slash + 1;
  }
  return parts <= 3;
}

// The statements of OBJ and its free-form extensions that tinyobjloader reads or may meet (and ignores).
bool is_obj_keyword(std::string_view k) {
  static const char* const known[] = {"v",     "vt",     "vn",         "vp",        "f",      "l",        "p",
                                      "o",     "g",      "s",          "usemtl",    "mtllib", "mg",       "cstype",
                                      "deg",   "bmat",   "step",       "curv",      "curv2",  "surf",     "parm",
                                      "trim",  "hole",   "scrv",       "sp",        "end",    "con",      "call",
                                      "csh",   "maplib", "usemap",     "lod",       "bevel",  "c_interp", "d_interp",
                                      "ctech", "stech",  "shadow_obj", "trace_obj", "t",      "vw"};
  for (const char* n : known)
    if (k == n) return true;
  return false;
}

}  // namespace

void check_obj_text(const std::string& text, const std::string& path) {
  size_t line_no = 0, faces = 0;
  size_t pos = 0;
  auto fail = [&](const std::string& why) {
    throw InputError(path + ": line " + std::to_string(line_no) + ": " + why + " (not an OBJ mesh?)");
  };
  while (pos < text.size()) {
    size_t eol = text.find('\n', pos);
    if (eol == std::string::npos) eol = text.size();
    std::string_view line(text.data() + pos, eol - pos);
    pos = eol + 1;
    ++line_no;
    for (char c : line)
      if ((unsigned char)c < 0x20 && c != '\t' && c != '\r' && c != '\f' && c != '\v')
        fail("a control byte " + std::to_string(int((unsigned char)c)) + " in the text");
    std::vector<std::string_view> words;
    for (size_t i = 0; i < line.size();) {
      while (i < line.size() && std::isspace((unsigned char)line[i])) ++i;
      size_t j = i;
      while (j < line.size() && !std::isspace((unsigned char)line[j])) ++j;
      if (j > i) words.push_back(line.substr(i, j - i));
      i = j;
    }
    if (words.empty() || words[0][0] == '#') continue;
    std::string_view k = words[0];
    std::string shown(k.substr(0, 20));
    for (char& c : shown)
      if ((unsigned char)c >= 0x7f) c = '?';
    if (!is_obj_keyword(k)) fail("'" + shown + "' is not an OBJ statement");
    size_t numbers = k == "v" || k == "vn" ? 3 : k == "vt" ? 1 : k == "vp" ? 1 : 0;
    if (numbers) {
      if (words.size() < numbers + 1) fail("'" + shown + "' needs " + std::to_string(numbers) + " numbers");
      for (size_t i = 1; i < words.size(); ++i)
        if (words[i][0] == '#')
          break;
        else if (!is_number(words[i]))
          fail("'" + shown + "': '" + std::string(words[i].substr(0, 20)) + "' is not a number");
    }
    if (k == "f" || k == "l" || k == "p") {
      size_t corners = 0;
      for (size_t i = 1; i < words.size() && words[i][0] != '#'; ++i, ++corners)
        if (!is_corner(words[i]))
          fail("'" + shown + "': '" + std::string(words[i].substr(0, 20)) + "' is not a vertex reference");
      if (k == "f" && corners < 3) fail("a face needs at least 3 corners");
      faces += k == "f";
    }
  }
  if (faces == 0) throw InputError(path + ": no faces ('f' lines): nothing to render");
}

namespace {

// The MTL files an OBJ names, from memory (util/memory_files.h) where they are there, else from the OBJ's folder.
class MtlReader : public tinyobj::MaterialReader {
 public:
  explicit MtlReader(std::string dir) : dir_(std::move(dir)), files_(dir_) {}
  bool operator()(const std::string& name, std::vector<tinyobj::material_t>* materials,
                  std::map<std::string, int>* by_name, std::string* warn, std::string* err) override {
    if (const std::string* bytes = memory_file((std::filesystem::path(dir_) / name).string())) {
      std::istringstream in(*bytes);
      tinyobj::MaterialStreamReader stream(in);
      return stream(name, materials, by_name, warn, err);
    }
    return files_(name, materials, by_name, warn, err);
  }

 private:
  std::string dir_;
  tinyobj::MaterialFileReader files_;
};

// Parses the OBJ text of the file (gunzipped if its name ends in .gz) with its polygons triangulated, and the
// MTL files it names from its directory.
ObjFile parse_obj_file(const std::string& path) {
  std::string bytes = read_file_bytes(path);
  check_obj_text(bytes, path);
  std::istringstream text(std::move(bytes));
  MtlReader mtl_reader(std::filesystem::path(path).parent_path().string());
  ObjFile obj;
  std::string warnings, errors;
  bool ok = tinyobj::LoadObj(&obj.attrib, &obj.shapes, &obj.materials, &warnings, &errors, &text, &mtl_reader,
                             /*triangulate=*/true, /*default_vcols_fallback=*/true);
  if (!ok) throw InputError(path + ": cannot read the OBJ mesh: " + errors);
  print_obj_warnings(path, warnings + errors);  // errors of a successful parse are MTL problems
  return obj;
}

}  // namespace

uint append_obj_mesh(Scene& scene, const std::string& path, const glm::dmat4& xf, const MeshMaterials& mm) {
  if (!is_input_file(path)) throw InputError(path + ": mesh file does not exist or is not a file");
  const ObjFile obj = parse_obj_file(path);
  const tinyobj::attrib_t& attrib = obj.attrib;

  // Scene materials for the file's MTL materials, unless replaced.
  std::string stem = std::filesystem::path(path).filename().string();
  std::vector<uint> material_of;
  for (const tinyobj::material_t& mtl : obj.materials) {
    auto mapped = mm.by_mtl_name.find(mtl.name);
    if (mapped != mm.by_mtl_name.end()) {
      material_of.push_back(uint(mapped->second));
      continue;
    }
    if (mtl.dissolve < 1.0 || !mtl.alpha_texname.empty())  // never a silently wrong image (README.md, "OBJ")
      loader_warnings() << "warning: " << path << ": material \"" << mtl.name
                        << "\": d / map_d (dissolve, cut-outs) are not rendered; opaque\n";
    scene.materials.push_back(from_mtl(mtl));
    scene.material_names.push_back(stem + ":" + mtl.name);
    material_of.push_back(uint(scene.materials.size() - 1));
  }
  bool needs_fallback = false;
  for (const tinyobj::shape_t& shape : obj.shapes)
    for (int id : shape.mesh.material_ids) needs_fallback = needs_fallback || id < 0;
  for (const tinyobj::shape_t& shape : obj.shapes)
    needs_fallback = needs_fallback || shape.mesh.material_ids.size() < shape.mesh.num_face_vertices.size();
  uint fallback = (mm.override_material < 0 && needs_fallback) ? default_material_index(scene) : 0;

  scene.object_names.push_back(stem);
  uint object = uint(scene.object_names.size() - 1);
  size_t num_vertices = attrib.vertices.size() / 3;
  auto vertex = [&](const tinyobj::index_t& idx, size_t face) {
    if (idx.vertex_index < 0 || size_t(idx.vertex_index) >= num_vertices)
      throw InputError(path + ": face " + std::to_string(face + 1) + " refers to a vertex that does not exist");
    const tinyobj::real_t* p = &attrib.vertices[3 * size_t(idx.vertex_index)];
    glm::dvec4 q = xf * glm::dvec4(p[0], p[1], p[2], 1.0);
    return make_float4(float(q.x), float(q.y), float(q.z), 0.0f);
  };
  FaceAttributes attributes(attrib, xf, path);
  size_t face_no = 0;
  for (const tinyobj::shape_t& shape : obj.shapes) {
    const tinyobj::mesh_t& mesh = shape.mesh;
    for (size_t f = 0; f < mesh.num_face_vertices.size(); ++f, ++face_no) {
      Triangle t = make_triangle(vertex(mesh.indices[3 * f + 0], face_no), vertex(mesh.indices[3 * f + 1], face_no),
                                 vertex(mesh.indices[3 * f + 2], face_no), 0, object);
      int mat = f < mesh.material_ids.size() ? mesh.material_ids[f] : -1;
      if (mm.override_material >= 0)
        t.material = uint(mm.override_material);
      else if (mat >= 0 && size_t(mat) < material_of.size())
        t.material = material_of[size_t(mat)];
      else
        t.material = fallback;
      attributes.apply(scene, t, &mesh.indices[3 * f], face_no);
      scene.triangles.push_back(t);
    }
  }
  return object;
}

}  // namespace raytree
