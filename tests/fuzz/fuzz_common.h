// fuzz_common.h: what every libFuzzer target of tests/fuzz/ shares. A target hands the fuzzer's bytes to the loaders
// as files in memory (util/memory_files.h: no file written per input) under a private directory's name (the loaders
// find the files a scene refers to beside it; glTF, which tinygltf reads itself, is still written there), loads it the
// way `raytree render` does (load_scene, then drop_invalid_primitives and the scene's constants, feature mask and
// camera), and checks what the renderers rely on: every index in range, every primitive left finite. An InputError is
// the expected answer to bad input; anything else escaping, an invariant broken, a sanitizer report, a leak or a hang
// is a finding.
#pragma once

#include <unistd.h>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <string>

#include "scene/scene.h"
#include "scene/scene_features.h"
#include "util/errors.h"
#include "util/memory_files.h"

namespace raytree::fuzz {

// The private directory, made once per process (in /dev/shm where there is one, to spare the disk) and removed
// at exit.
inline const std::filesystem::path& dir() {
  static const std::filesystem::path d = [] {
    std::string base =
        std::filesystem::is_directory("/dev/shm") ? "/dev/shm" : std::filesystem::temp_directory_path().string();
    std::string tmpl = base + "/raytree-fuzz-XXXXXX";
    if (!::mkdtemp(tmpl.data())) std::abort();
    std::atexit([] { std::filesystem::remove_all(dir()); });
    return std::filesystem::path(tmpl);
  }();
  return d;
}

// The files of the current input, in memory: path -> bytes.
inline std::map<std::string, std::string>& files() {
  static std::map<std::string, std::string> f;
  return f;
}

// Holds bytes as NAME in the private directory, in memory; returns its path.
inline std::string write(const std::string& name, const uint8_t* data, size_t size) {
  std::string path = (dir() / name).string();
  files()[path] = std::string(reinterpret_cast<const char*>(data), size);
  return path;
}

// Writes bytes to NAME in the private directory on the disk (glTF); returns its path.
inline std::string write_to_disk(const std::string& name, const uint8_t* data, size_t size) {
  std::string path = (dir() / name).string();
  FILE* f = std::fopen(path.c_str(), "wb");
  if (!f || (size && std::fwrite(data, 1, size, f) != size) || std::fclose(f) != 0) std::abort();
  return path;
}

inline void remove(const std::string& name) { files().erase((dir() / name).string()); }

inline bool starts_with(const uint8_t* data, size_t size, const char* magic, size_t n) {
  return size >= n && std::memcmp(data, magic, n) == 0;
}

// The loaders' warnings go nowhere: printing them would cost more than the parsing.
inline void silence_warnings() {
  struct Discard : std::streambuf {
    int overflow(int c) override { return c; }
    std::streamsize xsputn(const char*, std::streamsize n) override { return n; }
  };
  static Discard discard;
  std::cerr.rdbuf(&discard);
}

[[noreturn]] inline void broken(const char* what, size_t i) {
  std::fprintf(stderr, "fuzz: broken scene invariant: %s (element %zu)\n", what, i);
  std::abort();
}

inline bool finite(float4 v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z) && std::isfinite(v.w);
}

// What the BVH builders, the device upload and the kernels take for granted of a render-ready scene.
inline void check_render_ready(const Scene& s) {
  size_t materials = s.materials.size(), objects = s.object_names.size();
  if (s.material_names.size() != materials) broken("material_names parallel to materials", 0);
  for (size_t i = 0; i < s.triangles.size(); ++i) {
    const Triangle& t = s.triangles[i];
    if (t.material >= materials) broken("triangle material index", i);
    if (t.object >= objects) broken("triangle object index", i);
    if (t.attributes != NO_INDEX && t.attributes >= s.triangle_attributes.size())
      broken("triangle attributes index", i);
    if (!finite(t.v0) || !finite(t.v1) || !finite(t.v2))
      broken("triangle vertex not finite after drop_invalid_primitives", i);
  }
  for (size_t i = 0; i < s.spheres.size(); ++i) {
    const Sphere& sp = s.spheres[i];
    if (sp.material >= materials || sp.object >= objects) broken("sphere material or object index", i);
    if (!finite(sp.center_radius) || !(sp.center_radius.w > 0.0f)) broken("sphere not finite or radius <= 0", i);
  }
  for (size_t i = 0; i < s.planes.size(); ++i)
    if (s.planes[i].material >= materials || s.planes[i].object >= objects) broken("plane material or object index", i);
  for (size_t i = 0; i < s.materials.size(); ++i) {
    uint tex = s.materials[i].texture;
    if (tex != NO_INDEX && tex >= s.textures.size()) broken("material texture index", i);
  }
  for (size_t i = 0; i < s.textures.size(); ++i) {
    const TextureImage& t = s.textures[i];
    if (t.width <= 0 || t.height <= 0 || t.texels.size() != size_t(t.width) * size_t(t.height))
      broken("texture size", i);
  }
  if (s.camera.width <= 0 || s.camera.height <= 0) broken("camera size", 0);
}

// Loads PATH as `raytree render` does and checks the result; bad input must end in an InputError.
inline void load_render_ready(const std::string& path) {
  MemoryFiles in_memory(files());
  try {
    Scene s = load_scene(path);
    std::ostringstream warnings;
    drop_invalid_primitives(s, warnings);
    SceneConstants sc = scene_constants(s);
    (void)scene_features(s, sc);
    (void)make_camera(s.camera, s.camera.width, s.camera.height);
    check_render_ready(s);
  } catch (const InputError&) {
  }
}

}  // namespace raytree::fuzz
