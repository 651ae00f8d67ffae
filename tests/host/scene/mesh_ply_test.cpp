// mesh_ply_test.cpp: the PLY loader (host/scene/mesh_ply.cpp): ascii, binary little- and big-endian and gzipped
// files give the same triangles; every scalar type; extra elements and properties skipped; fans; transforms of
// positions and normals; and errors that name the file and the line or element.
#include <gtest/gtest.h>
#include <zlib.h>

#include <algorithm>
#include <cstring>
#include <sstream>

#include "scene/scene_loaders.h"
#include "test_util.h"

namespace raytree {
namespace {

// A small mesh written as PLY in any format, with chosen types and optional extra elements and properties.
struct PlyWriter {
  std::string format = "ascii";  // or binary_little_endian, binary_big_endian
  std::string coord = "float", count = "uchar", index = "int";
  bool normals = true, extras = true;
  std::vector<glm::vec3> positions = {{0, 0, 0}, {2, 0, 0}, {2, 2, 0}, {0, 2, 0}, {1, 3, 1}};
  std::vector<glm::vec3> vertex_normals = {{0, 0, 1}, {0, 0, 2}, {0, 0, 1}, {0, 0, 1}, {0, 1, 1}};
  std::vector<std::vector<int>> faces = {{0, 1, 2, 3}, {3, 2, 4}};

  std::string header() const {
    std::ostringstream h;
    h << "ply\nformat " << format << " 1.0\ncomment written by mesh_ply_test\n";
    h << "element vertex " << positions.size() << "\n";
    if (extras) h << "property uchar red\n";
    h << "property " << coord << " x\nproperty " << coord << " y\nproperty " << coord << " z\n";
    if (extras) h << "property list uchar float junk\n";
    if (normals) h << "property float nx\nproperty float ny\nproperty float nz\n";
    if (extras) h << "element edge 2\nproperty int vertex1\nproperty short vertex2\n";
    h << "element face " << faces.size() << "\n";
    if (extras) h << "property int flags\n";
    h << "property list " << count << " " << index << " vertex_indices\n";
    if (extras) h << "property list uchar double texcoord\nelement material 1\nproperty list int uint8 stuff\n";
    h << "end_header\n";
    return h.str();
  }

  void value(std::string& out, const std::string& type, double v) const {
    if (format == "ascii") {
      std::ostringstream s;
      s.precision(9);
      s << v << " ";
      out += s.str();
      return;
    }
    unsigned char b[8];
    size_t n = encode(type, v, b);
    if (format == "binary_big_endian") std::reverse(b, b + n);
    out.append(reinterpret_cast<const char*>(b), n);
  }

  static size_t encode(const std::string& type, double v, unsigned char* b) {
    auto put = [&](auto x) { return std::memcpy(b, &x, sizeof x), sizeof x; };
    if (type == "char" || type == "int8") return put(int8_t(v));
    if (type == "uchar" || type == "uint8") return put(uint8_t(v));
    if (type == "short" || type == "int16") return put(int16_t(v));
    if (type == "ushort" || type == "uint16") return put(uint16_t(v));
    if (type == "int" || type == "int32") return put(int32_t(v));
    if (type == "uint" || type == "uint32") return put(uint32_t(v));
    if (type == "float" || type == "float32") return put(float(v));
    return put(double(v));
  }

  void end_line(std::string& out) const {
    if (format == "ascii") out += "\n";
  }

  std::string body() const {
    std::string out;
    for (size_t i = 0; i < positions.size(); ++i) {
      if (extras) value(out, "uchar", 200);
      for (int k = 0; k < 3; ++k) value(out, coord, positions[i][k]);
      if (extras) value(out, "uchar", 2), value(out, "float", 0.5), value(out, "float", -1.5);
      if (normals)
        for (int k = 0; k < 3; ++k) value(out, "float", vertex_normals[i][k]);
      end_line(out);
    }
    for (int e = 0; extras && e < 2; ++e) value(out, "int", e), value(out, "short", e + 1), end_line(out);
    for (const std::vector<int>& f : faces) {
      if (extras) value(out, "int", 7);
      value(out, count, double(f.size()));
      for (int i : f) value(out, index, i);
      if (extras) value(out, "uchar", 1), value(out, "double", 0.25);
      end_line(out);
    }
    if (extras)
      value(out, "int", 3), value(out, "uint8", 1), value(out, "uint8", 2), value(out, "uint8", 3), end_line(out);
    return out;
  }

  std::string file() const { return header() + body(); }
};

std::string gzip(const std::string& path, const std::string& bytes) {
  gzFile f = gzopen(path.c_str(), "wb");
  gzwrite(f, bytes.data(), unsigned(bytes.size()));
  gzclose(f);
  return path;
}

Scene load_mesh(const std::string& path, const glm::mat4& xf = glm::mat4(1.0f)) {
  Scene s;
  s.path = path;
  append_mesh_file(s, path, xf, MeshMaterials{});
  return s;
}

// The triangles' positions and vertex normals, for comparing loads.
std::vector<float> geometry(const Scene& s) {
  std::vector<float> g;
  for (const Triangle& t : s.triangles) {
    for (float4 p : {t.v0, t.v1, t.v2}) g.insert(g.end(), {p.x, p.y, p.z});
    if (t.attributes == NO_INDEX) continue;
    const TriangleAttributes& a = s.triangle_attributes[t.attributes];
    for (float4 n : {a.n0, a.n1, a.n2}) g.insert(g.end(), {n.x, n.y, n.z});
  }
  return g;
}

class MeshPly : public ::testing::Test {
 protected:
  test::TempDir dir_{"ply-test"};

  void expect_error(const std::string& bytes, std::initializer_list<std::string> parts) {
    std::string path = dir_.write("bad.ply", bytes);
    test::expect_input_error([&] { load_mesh(path); }, parts, bytes.substr(0, 400));
  }
};

TEST_F(MeshPly, AsciiBinaryAndGzipGiveIdenticalTriangles) {
  PlyWriter w;
  Scene ascii = load_mesh(dir_.write("a.ply", w.file()));
  ASSERT_EQ(ascii.triangles.size(), 3u);  // the quad as a fan of two, and a triangle
  EXPECT_EQ(to_vec3(ascii.triangles[0].v1), glm::vec3(2, 0, 0));
  EXPECT_EQ(to_vec3(ascii.triangles[2].v2), glm::vec3(1, 3, 1));
  ASSERT_EQ(ascii.triangle_attributes.size(), 3u);
  EXPECT_EQ(ascii.triangles[0].shading, SHADING_PHONG);
  EXPECT_FLOAT_EQ(ascii.triangle_attributes[0].n1.z, 1.0f);  // normalised
  EXPECT_EQ(ascii.material_names[ascii.triangles[0].material], "default");
  EXPECT_EQ(ascii.object_names[ascii.triangles[0].object], "a.ply");
  std::vector<float> expected = geometry(ascii);
  gzip(dir_.path("a.ply.gz"), w.file());
  EXPECT_EQ(geometry(load_mesh(dir_.path("a.ply.gz"))), expected) << "ascii, gzipped";
  for (const char* format : {"binary_little_endian", "binary_big_endian"}) {
    w.format = format;
    EXPECT_EQ(geometry(load_mesh(dir_.write("b.ply", w.file()))), expected) << format;
    gzip(dir_.path("b.PLY.GZ"), w.file());
    EXPECT_EQ(geometry(load_mesh(dir_.path("b.PLY.GZ"))), expected) << format << ", gzipped";
  }
}

TEST_F(MeshPly, ReadsEveryScalarType) {
  const char* types[] = {"char", "uchar", "short", "ushort", "int",   "uint",   "float",   "double",
                         "int8", "uint8", "int16", "uint16", "int32", "uint32", "float32", "float64"};
  std::vector<float> expected;
  for (const char* format : {"ascii", "binary_little_endian", "binary_big_endian"}) {
    for (const char* type : types) {
      PlyWriter w;
      w.format = format;
      w.coord = type;
      bool integer = std::string(type).find("float") == std::string::npos && std::string(type) != "double";
      if (integer) w.count = w.index = type;
      std::vector<float> g = geometry(load_mesh(dir_.write("t.ply", w.file())));
      if (expected.empty()) expected = g;
      EXPECT_EQ(g, expected) << format << " " << type;
    }
  }
}

TEST_F(MeshPly, ReadsMeshesWithoutNormalsOrExtrasAndVertexIndexLists) {
  PlyWriter w;
  w.normals = w.extras = false;
  w.faces = {{0, 1, 2, 3, 4}};
  std::string text = w.file();
  text.replace(text.find("vertex_indices"), 14, "vertex_index");
  Scene s = load_mesh(dir_.write("p.ply", text));
  ASSERT_EQ(s.triangles.size(), 3u);  // a pentagon as a fan
  for (const Triangle& t : s.triangles) {
    EXPECT_EQ(to_vec3(t.v0), glm::vec3(0, 0, 0));
    EXPECT_EQ(t.attributes, NO_INDEX);
    EXPECT_EQ(t.shading, SHADING_FLAT);
  }
  EXPECT_TRUE(s.triangle_attributes.empty());
}

TEST_F(MeshPly, TransformsPositionsAndNormals) {
  PlyWriter w;
  w.vertex_normals[0] = {1, 0, 1};
  glm::mat4 xf(1.0f);
  xf[0][0] = 2.0f;  // scale x by 2
  xf[3] = glm::vec4(10, 0, 0, 1);
  Scene s = load_mesh(dir_.write("n.ply", w.file()), xf);
  EXPECT_EQ(to_vec3(s.triangles[0].v1), glm::vec3(14, 0, 0));
  glm::vec3 n = to_vec3(s.triangle_attributes[s.triangles[0].attributes].n0);
  glm::vec3 expected = glm::normalize(glm::vec3(0.5f, 0, 1));  // by the inverse transpose
  EXPECT_NEAR(glm::distance(n, expected), 0.0f, 1e-6f);
}

TEST_F(MeshPly, LoadsAsABareSceneAndFromJson) {
  PlyWriter w;
  gzip(dir_.path("m.ply.gz"), w.file());
  Scene bare = load_scene(dir_.path("m.ply.gz"));
  EXPECT_EQ(bare.triangles.size(), 3u);
  EXPECT_EQ(bare.lights.size(), 1u);  // the default headlight
  EXPECT_EQ(bare.camera.look_at, glm::vec3(1.0f, 1.5f, 0.5f));
  std::string json = dir_.write("s.json", R"({"version": 1, "camera": {"position": [0, 0, 5], "look_at": [0, 0, 0]},
      "objects": [{"type": "mesh", "file": "m.ply.gz", "transform": {"translate": [0, 0, 1]}}]})");
  Scene s = load_scene(json);
  ASSERT_EQ(s.triangles.size(), 3u);
  EXPECT_EQ(s.triangles[2].v2.z, 2.0f);
}

// The ascii mesh of these tests: header lines 1-9, vertices on lines 10-12, the face on line 13.
const char* kHeader =
    "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
    "element face 1\nproperty list uchar int vertex_indices\nend_header\n";

TEST_F(MeshPly, RejectsMalformedAsciiWithFileAndLine) {
  std::string h = kHeader;
  expect_error(h + "0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n",
               {"bad.ply:13: face 0: vertex index 7 is out of range (there are 3 vertices)"});
  expect_error(h + "0 0 0\n1 0 0\n0 1 0\n3 0 1\n",
               {"bad.ply:13: face 0: the line ends before the header's properties do"});
  expect_error(h + "0 0 0\n1 0\n0 1 0\n3 0 1 2\n", {"bad.ply:11: vertex 1: the line ends before"});
  expect_error(h + "0 0 0\n1 0 0 5\n0 1 0\n3 0 1 2\n", {"bad.ply:11: vertex 1: more values on the line"});
  expect_error(h + "0 0 0\n1 x 0\n0 1 0\n3 0 1 2\n", {"bad.ply:11: vertex 1: 'x' is not a number"});
  expect_error(h + "0 0 0\n1 0 0\n0 1 0\n2 0 1\n",
               {"bad.ply:13: face 0: a face of 2 vertices (at least 3 are needed)"});
  expect_error(h + "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n0 0 0\n", {"bad.ply:14: data after the last element"});
  expect_error(h + "0 0 0\n1 0 0\n0 1 0\n",
               {"bad.ply:", "face 0: the file ends early (the header promises 1 face elements)"});
  std::string four = h;
  four.replace(four.find("vertex 3"), 8, "vertex 4");  // the face line is read as a fourth vertex
  expect_error(four + "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", {"bad.ply:13: vertex 3: more values on the line"});
}

TEST_F(MeshPly, RejectsBadHeadersWithFileAndLine) {
  std::string body = "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
  auto with = [&](const std::string& from, const std::string& to) {
    std::string h = kHeader;
    return h.replace(h.find(from), from.size(), to) + body;
  };
  expect_error(with("ply\n", "plx\n"), {"bad.ply:1: not a PLY file"});
  expect_error(with("ascii 1.0", "ascii 2.0"), {"bad.ply:2: unsupported PLY version '2.0'"});
  expect_error(with("ascii 1.0", "binary_middle_endian 1.0"), {"bad.ply:2: unknown format"});
  expect_error(with("float y", "flaot y"), {"bad.ply:5: expected 'property TYPE NAME'"});
  expect_error(with("property float z\n", ""), {"bad.ply:3: the vertex element has no scalar property 'z'"});
  expect_error(with("vertex 3", "vertex -3"), {"bad.ply:3: the element count '-3' is not a non-negative integer"});
  expect_error(with("vertex 3", "vertex 1000"),
               {"bad.ply:3: the header promises 1000 vertex elements, more than the file can hold"});
  expect_error(with("uchar int vertex_indices", "uchar float vertex_indices"),
               {"bad.ply:7: the face element has no integer list"});
  expect_error(with("element face 1\nproperty list uchar int vertex_indices\n", ""), {"bad.ply:", "no face element"});
  expect_error(with("end_header\n", "end_heder\n"), {"bad.ply:9: unknown header line 'end_heder'"});
  expect_error("ply\nformat ascii 1.0\nelement vertex 3\n", {"bad.ply:3: the header has no end_header line"});
  expect_error(with("format ascii 1.0\n", "element vertex 1\nformat ascii 1.0\n"),
               {"bad.ply:2: the format line must come first"});
}

TEST_F(MeshPly, RejectsMalformedBinaryWithFileAndElement) {
  PlyWriter w;
  w.format = "binary_little_endian";
  std::string good = w.file();
  expect_error(good.substr(0, good.size() - 2), {"bad.ply: material 0: the data ends early"});
  expect_error(good + "xyz", {"bad.ply: 3 bytes after the last element"});
  w.faces[1][2] = 9;
  expect_error(w.file(), {"bad.ply: face 1: vertex index 9 is out of range (there are 5 vertices)"});
  w.faces[1][2] = -1;
  expect_error(w.file(), {"bad.ply: face 1: vertex index -1 is out of range"});
  w.extras = false;
  w.faces[1] = {};
  std::string truncated = w.file();
  expect_error(truncated, {"bad.ply: face 1: a face of 0 vertices"});
  expect_error(truncated.substr(0, truncated.size() - 1),
               {"bad.ply: face 1: the data ends early (the header promises 2 face elements)"});
}

TEST_F(MeshPly, RejectsATruncatedGzipFile) {
  PlyWriter w;
  std::string full = dir_.path("full.ply.gz");
  gzip(full, w.file());
  std::ifstream in(full, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::string cut = dir_.write("cut.ply.gz", bytes.substr(0, bytes.size() / 2));
  test::expect_input_error([&] { load_mesh(cut); }, {"cut.ply.gz: cannot decompress the gzip data"});
  test::expect_input_error([&] { load_mesh(dir_.path("missing.ply")); }, {"missing.ply", "does not exist"});
}

// Found by fuzzing (tests/fuzz/fuzz_ply): an element without properties takes no bytes, so its count was never
// bounded by the file and a binary body looped over all 2^64 - 1 of them. Such elements are now read past at once;
// every other element's count is bounded by the fewest bytes one of its items can take.
TEST_F(MeshPly, HugeCountsOfEmptyOrLargeElementsAreReadPastOrRejectedAtOnce) {
  for (const char* format : {"binary_little_endian", "ascii"}) {
    PlyWriter w;
    w.format = format;
    w.extras = false;
    std::string good = w.file();
    std::string empty = good;
    empty.insert(empty.find("end_header"), "element pad 18446744073709551615\n");
    EXPECT_EQ(geometry(load_mesh(dir_.write("empty.ply", empty))), geometry(load_mesh(dir_.write("good.ply", good))))
        << format;
    std::string big = good;  // a vertex takes 6 floats (24 bytes, or 11 ascii characters): 5 + 1 do not fit
    big.replace(big.find("vertex 5"), 8, "vertex " + std::to_string(good.size() - good.find("end_header") + 1));
    expect_error(big, {"bad.ply:4: the header promises", "vertex elements, more than the file can hold"});
  }
}

}  // namespace
}  // namespace raytree
