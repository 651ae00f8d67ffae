// test_util.h: helpers shared by the tests: small scenes built in code, and image comparison.
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <initializer_list>
#include <sstream>
#include <string>
#include <vector>

#include "util/errors.h"

#include "render/image_io.h"
#include "render/render.h"
#include "scene/scene.h"

namespace raytree::test {

// The raytree program run as a user runs it: its exit code and its stdout and stderr together. `env` is
// prepended to the command line (e.g. "OCL_ICD_VENDORS=/empty").
struct CliResult {
  int code;
  std::string out;
};

// Runs a shell command line, stderr with stdout: its exit code and output.
inline CliResult run_shell(const std::string& cmd) {
  FILE* p = popen((cmd + " 2>&1").c_str(), "r");
  std::string out;
  char buf[4096];
  size_t n;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, n);
  int status = pclose(p);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

inline CliResult run_raytree(const std::string& args, const std::string& env = "") {
  return run_shell(env + (env.empty() ? "" : " ") + std::string(RAYTREE_EXE) + " " + args);
}

inline Material matte(glm::vec3 color, float ka, float kd) {
  Material m = default_material();
  m.color = to_float4(color);
  m.ka = ka;
  m.kd = kd;
  m.ks = 0.0f;
  return m;
}

inline Light point_light(glm::vec3 p, glm::vec3 intensity, float kc, float kl, float kq) {
  Light l{};
  l.type = LIGHT_POINT;
  l.position = to_float4(p);
  l.intensity = to_float4(intensity);
  l.kc = kc, l.kl = kl, l.kq = kq;
  return l;
}

inline uint add_material(Scene& s, const Material& m, const std::string& name) {
  s.materials.push_back(m);
  s.material_names.push_back(name);
  return uint(s.materials.size() - 1);
}

inline void add_sphere(Scene& s, glm::vec3 c, float r, uint material) {
  Sphere sp{};
  sp.center_radius = to_float4(c, r);
  sp.material = material;
  sp.object = uint(s.object_names.size());
  s.object_names.push_back("sphere");
  s.spheres.push_back(sp);
}

inline void add_plane(Scene& s, glm::vec3 n, float d, uint material) {
  Plane p{};
  p.normal_d = to_float4(glm::normalize(n), d);
  p.material = material;
  p.object = uint(s.object_names.size());
  s.object_names.push_back("plane");
  s.planes.push_back(p);
}

// Every scene file shipped in scenes/ (.json and .nff), sorted.
inline std::vector<std::string> scene_files() {
  std::vector<std::string> files;
  for (const auto& e : std::filesystem::directory_iterator(RAYTREE_SCENES))
    if (e.path().extension() == ".json" || e.path().extension() == ".nff") files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  return files;
}

// A scene as `raytree render` prepares it: loaded, invalid primitives dropped (the warnings discarded).
inline Scene load_render_ready(const std::string& path) {
  Scene s = load_scene(path);
  std::ostringstream warnings;
  drop_invalid_primitives(s, warnings);
  return s;
}

// The state of a camera ray: unit weight, in air.
inline PathState camera_path_state() {
  PathState s{};
  s.weight = make_float4(1, 1, 1, 0);
  s.kind = RAY_CAMERA;
  return s;
}

// The parity metric (host/render/image_io.h), where the tests have always found it.
using raytree::share_of_pixels_differing;

// A temporary directory for the files a test writes, removed with everything in it at the end of the test.
class TempDir {
 public:
  explicit TempDir(const std::string& tag)
      : dir_(std::filesystem::temp_directory_path() / ("raytree-" + tag + "-" + std::to_string(::getpid()))) {
    std::filesystem::create_directories(dir_);
  }
  ~TempDir() { std::filesystem::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  std::string write(const std::string& name, const std::string& bytes) const {
    std::ofstream(dir_ / name, std::ios::binary) << bytes;
    return path(name);
  }

 private:
  std::filesystem::path dir_;
};

// Expects load() to throw an InputError whose message contains every one of `parts`.
inline void expect_input_error(const std::function<void()>& load, std::initializer_list<std::string> parts,
                               const std::string& context = "") {
  try {
    load();
    ADD_FAILURE() << "accepted: " << context;
  } catch (const InputError& e) {
    std::string msg = e.what();
    for (const std::string& part : parts)
      EXPECT_NE(msg.find(part), std::string::npos) << "'" << part << "' not in: " << msg;
  }
}

}  // namespace raytree::test
