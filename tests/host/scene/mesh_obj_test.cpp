// mesh_obj_test.cpp: the OBJ loader (host/scene/mesh_obj.cpp) reading gzipped files (.obj.gz) through zlib: the same
// triangles and MTL materials as the plain file, bare or from a JSON scene; a missing MTL is a warning, and so are
// cut-outs (d, map_d) it does not render; a truncated or corrupt .gz is an InputError naming the file; so is a file
// that is no OBJ text (random bytes: exit 2 from the CLI, naming the file and the first bad line) or that yields no
// face.
#include <gtest/gtest.h>
#include <zlib.h>
#include <random>

#include <fstream>
#include <iterator>

#include "scene/scene_loaders.h"
#include "test_util.h"
#include "util/memory_files.h"

namespace raytree {
namespace {

// A quad (two triangles once triangulated) in a red MTL material and a triangle without a material.
const char* kObj =
    "mtllib quad.mtl\n"
    "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\n"
    "usemtl red\nf 1 2 3 4\n"
    "usemtl none\nf 1 2 5\n";
const char* kMtl = "newmtl red\nKd 1 0 0\n";

void gzip_to(const std::string& path, const std::string& bytes) {
  gzFile f = gzopen(path.c_str(), "wb");
  ASSERT_NE(f, nullptr);
  ASSERT_EQ(gzwrite(f, bytes.data(), unsigned(bytes.size())), int(bytes.size()));
  ASSERT_EQ(gzclose(f), Z_OK);
}

std::string file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// A triangle's corners and material name.
struct TriangleRecord {
  glm::vec3 v0, v1, v2;
  std::string material;
};

std::vector<TriangleRecord> records(const Scene& s) {
  std::vector<TriangleRecord> out;
  for (const Triangle& t : s.triangles)
    out.push_back({to_vec3(t.v0), to_vec3(t.v1), to_vec3(t.v2), s.material_names[t.material]});
  return out;
}

Scene load_mesh(const std::string& path) {
  Scene s;
  s.path = path;
  append_mesh_file(s, path, glm::mat4(1.0f), MeshMaterials{});
  return s;
}

class MeshObjGz : public ::testing::Test {
 protected:
  test::TempDir dir_{"mesh-obj"};
};

TEST_F(MeshObjGz, LoadsTheSameTrianglesAsThePlainFile) {
  dir_.write("quad.mtl", kMtl);
  std::string plain = dir_.write("quad.obj", kObj);
  gzip_to(dir_.path("quad.obj.gz"), kObj);
  gzip_to(dir_.path("upper.OBJ.GZ"), kObj);
  std::vector<TriangleRecord> expected = records(load_mesh(plain));
  ASSERT_EQ(expected.size(), 3u);
  EXPECT_EQ(expected[0].material, "quad.obj:red");  // the MTL was found beside the file
  EXPECT_EQ(expected[2].material, "default");
  std::vector<TriangleRecord> gz = records(load_mesh(dir_.path("quad.obj.gz")));
  ASSERT_EQ(gz.size(), expected.size());
  for (size_t i = 0; i < gz.size(); ++i) {
    EXPECT_EQ(gz[i].v0, expected[i].v0) << i;
    EXPECT_EQ(gz[i].v1, expected[i].v1) << i;
    EXPECT_EQ(gz[i].v2, expected[i].v2) << i;
  }
  EXPECT_EQ(gz[0].material, "quad.obj.gz:red");
  EXPECT_EQ(gz[2].material, "default");
  EXPECT_EQ(records(load_mesh(dir_.path("upper.OBJ.GZ"))).size(), 3u);
}

TEST_F(MeshObjGz, LoadsAsABareSceneAndFromJson) {
  dir_.write("quad.mtl", kMtl);
  gzip_to(dir_.path("quad.obj.gz"), kObj);
  Scene bare = load_scene(dir_.path("quad.obj.gz"));
  EXPECT_EQ(bare.triangles.size(), 3u);
  EXPECT_EQ(bare.lights.size(), 1u);  // the default headlight
  std::string json = dir_.write("s.json", R"({"version": 1, "camera": {"position": [0, 0, 5], "look_at": [0, 0, 0]},
      "objects": [{"type": "mesh", "file": "quad.obj.gz",
      "transform": {"translate": [0, 0, 1]}}]})");
  Scene s = load_scene(json);
  ASSERT_EQ(s.triangles.size(), 3u);
  EXPECT_EQ(s.triangles[2].v2.z, 2.0f);
}

TEST_F(MeshObjGz, AMissingMtlIsAWarningAndTheFacesGetTheDefaultMaterial) {
  gzip_to(dir_.path("quad.obj.gz"), kObj);  // no quad.mtl beside it
  testing::internal::CaptureStderr();
  Scene s = load_mesh(dir_.path("quad.obj.gz"));
  std::string err = testing::internal::GetCapturedStderr();
  ASSERT_EQ(s.triangles.size(), 3u);
  for (const Triangle& t : s.triangles) EXPECT_EQ(s.material_names[t.material], "default");
  EXPECT_NE(err.find("warning: " + dir_.path("quad.obj.gz")), std::string::npos) << err;
  EXPECT_NE(err.find("quad.mtl"), std::string::npos) << err;
}

// MTL dissolve (d < 1) and map_d are cut-outs raytree does not render: a warning naming the material, never a silently
// opaque image; an opaque d 1 is no warning.
TEST_F(MeshObjGz, DissolveAndMapDAreWarnedAboutNotSilentlyOpaque) {
  dir_.write("quad.mtl", "newmtl red\nKd 1 0 0\nd 0.5\nnewmtl leaf\nKd 0 1 0\nmap_d leaf.png\nnewmtl solid\nd 1\n");
  dir_.write("quad.obj", kObj);
  testing::internal::CaptureStderr();
  Scene s = load_mesh(dir_.path("quad.obj"));
  std::string err = testing::internal::GetCapturedStderr();
  ASSERT_EQ(s.triangles.size(), 3u);
  EXPECT_NE(err.find("material \"red\": d / map_d"), std::string::npos) << err;
  EXPECT_NE(err.find("material \"leaf\": d / map_d"), std::string::npos) << err;
  EXPECT_EQ(err.find("\"solid\""), std::string::npos) << err;
}

TEST_F(MeshObjGz, ATruncatedOrCorruptGzipIsAnInputErrorNamingTheFile) {
  std::string whole = dir_.path("whole.obj.gz");
  gzip_to(whole, kObj);
  std::string bytes = file_bytes(whole);
  std::string truncated = dir_.write("truncated.obj.gz", bytes.substr(0, bytes.size() / 2));
  test::expect_input_error([&] { load_mesh(truncated); }, {truncated, "gzip"}, "truncated");
  std::string corrupt_bytes = bytes;
  for (size_t i = 10; i < corrupt_bytes.size(); ++i) corrupt_bytes[i] = char(~corrupt_bytes[i]);
  std::string corrupt = dir_.write("corrupt.obj.gz", corrupt_bytes);
  test::expect_input_error([&] { load_mesh(corrupt); }, {corrupt, "gzip"}, "corrupt");
  test::expect_input_error([&] { load_scene(dir_.path("missing.obj.gz")); }, {"missing.obj.gz", "does not exist"},
                           "missing");
}

TEST_F(MeshObjGz, RandomBytesAreAnInputErrorNamingTheFileAndTheFirstBadLine) {
  std::mt19937 rng(20);
  std::string bytes(4096, '\0');
  for (char& c : bytes) c = char(rng() & 0xff);
  std::string x = dir_.write("x.obj", bytes);
  test::expect_input_error([&] { load_scene(x); }, {x, "line 1:"}, "random bytes");
  test::CliResult r = test::run_raytree("render " + x + " -o " + dir_.path("x.png") + " --width 8 --height 8");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find(x + ": line 1:"), std::string::npos) << r.out;
  EXPECT_FALSE(std::filesystem::exists(dir_.path("x.png")));
  // A valid OBJ (the quad) still loads and renders.
  std::string quad = dir_.write("quad.obj", kObj);
  test::CliResult ok = test::run_raytree("render " + quad + " -o " + dir_.path("quad.png") +
                                         " --width 8 --height 8 --backend embree --quiet");
  EXPECT_EQ(ok.code, 0) << ok.out;
}

TEST_F(MeshObjGz, LinesThatAreNoPartOfObjAndFilesWithoutFacesAreInputErrors) {
  struct Case {
    const char* text;
    std::vector<std::string> needles;
  };
  const Case cases[] = {
      {"v 0 0 0\nv 1 0 0\nv 0 1 0\nhello world\nf 1 2 3\n", {"line 4:", "'hello'"}},
      {"v 0 0 0\nv 1 zero 0\nv 0 1 0\nf 1 2 3\n", {"line 2:", "'zero' is not a number"}},
      {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 x\n", {"line 4:", "'x' is not a vertex reference"}},
      {"v 0 0 0\nv 1 0 0\nf 1 2\n", {"line 3:", "at least 3 corners"}},
      {"# only vertices\nv 0 0 0\nv 1 0 0\nv 0 1 0\n", {"no faces"}},
      {"", {"no faces"}},
  };
  int i = 0;
  for (const Case& c : cases) {
    std::string path = dir_.write("bad" + std::to_string(i++) + ".obj", c.text);
    try {
      load_mesh(path);
      ADD_FAILURE() << "accepted: " << c.text;
    } catch (const InputError& e) {
      std::string msg = e.what();
      EXPECT_NE(msg.find(path), std::string::npos) << msg;
      for (const std::string& n : c.needles)
        EXPECT_NE(msg.find(n), std::string::npos) << "'" << n << "' not in: " << msg;
    }
  }
  // Comments, blank lines, CRLF, groups, smoothing groups and every corner form still load.
  std::string fine = dir_.write("fine.obj",
                                "# c\r\n\r\nv 0 0 0 # end\r\nv 1 0 0 1\r\nv 0 1 0\r\nvt 0 0\r\nvn 0 0 1\r\n"
                                "g a b\r\ns off\r\no thing\r\nf 1 2 3\r\nf 1/1 2/1 3/1\r\nf 1//1 2//1 3//1\r\n"
                                "f -3/-1/-1 -2/-1/-1 -1/-1/-1\r\n");
  EXPECT_EQ(load_mesh(fine).triangles.size(), 4u);
}

TEST(MeshFiles, FilesInMemoryLoadLikeFilesOnDisk) {
  // An OBJ and its MTL, plain and gzipped, from memory only: nothing on the disk under these names.
  std::string dir = "/nonexistent-raytree-memory";
  MemoryFiles files({{dir + "/quad.obj", kObj}, {dir + "/quad.mtl", kMtl}});
  std::vector<TriangleRecord> r = records(load_mesh(dir + "/quad.obj"));
  ASSERT_EQ(r.size(), 3u);
  EXPECT_EQ(r[0].material, "quad.obj:red");
  EXPECT_EQ(r[2].material, "default");
  Scene bare = load_scene(dir + "/./quad.obj");  // paths compare after normalisation
  EXPECT_EQ(bare.triangles.size(), 3u);
  test::expect_input_error([&] { load_scene(dir + "/other.obj"); }, {"other.obj", "does not exist"}, "not in memory");
  // Gzipped bytes in memory are gunzipped there; truncated ones are the same InputError as on disk.
  test::TempDir disk("mesh-memory");
  gzip_to(disk.path("q.obj.gz"), kObj);
  std::string gz = file_bytes(disk.path("q.obj.gz"));
  MemoryFiles gz_files({{dir + "/q.obj.gz", gz}, {dir + "/t.obj.gz", gz.substr(0, gz.size() / 2)}});
  EXPECT_EQ(load_mesh(dir + "/q.obj.gz").triangles.size(), 3u);
  test::expect_input_error([&] { load_mesh(dir + "/t.obj.gz"); }, {"t.obj.gz", "gzip"}, "truncated in memory");
}

TEST(MeshFiles, APlyWithoutFacesIsAnInputError) {
  test::TempDir dir("mesh-empty");
  std::string ply = dir.write("empty.ply",
                              "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                              "property float z\nelement face 0\nproperty list uchar int vertex_indices\nend_header\n"
                              "0 0 0\n1 0 0\n0 1 0\n");
  test::expect_input_error([&] { load_scene(ply); }, {ply, "no triangles"}, "empty ply");
}

}  // namespace
}  // namespace raytree
