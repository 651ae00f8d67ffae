// devices.cpp: see devices.h. --check is the first command to run on a new machine: it says per device whether
// raytree works there (the kernels build, and small renders match the Embree path: at most 0.1% of pixels more
// than 2/255 apart, in float and, where the device has cl_khr_fp64, in double), each device in a process of its
// own so that a driver crash is reported as that device's failure.
#include "app/devices.h"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <nlohmann/json.hpp>

#include "embree/render_embree.h"
#include "kernels/camera.h"
#include "opencl/device_profile.h"
#include "opencl/render_opencl.h"
#include "render/image_io.h"
#include "scene/scene_features.h"
#include "util/atomic_file.h"
#include "util/errors.h"

extern char** environ;

namespace raytree {
namespace {

constexpr double kMaxDifferingShare = 0.001;  // README.md, "Devices": the acceptance of every scene on every device

double ms_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
}

std::string id(const DeviceInfo& d) { return std::to_string(d.platform_index) + ":" + std::to_string(d.device_index); }

void print_device(const DeviceInfo& d) {
  std::printf("  device %s: %s\n", id(d).c_str(), d.name.c_str());
  std::printf("    type: %s, vendor: %s\n", d.type_name().c_str(), d.vendor.c_str());
  std::printf("    version: %s, driver: %s\n", d.version.c_str(), d.driver.c_str());
  std::printf("    compute units: %u, global memory: %.1f MiB, max allocation: %.1f MiB, fp64: %s\n", d.compute_units,
              double(d.global_mem) / 1048576.0, double(d.max_alloc) / 1048576.0, d.fp64 ? "yes" : "no");
  std::printf("    local memory: %.1f KiB, max work-group: %zu, float vector width: preferred %u, native %u\n",
              double(d.local_mem) / 1024.0, d.max_work_group, d.preferred_float_width, d.native_float_width);
}

// The devices to work on: the one --device names, else every device.
std::vector<DeviceInfo> chosen(const DevicesOptions& o) {
  if (!o.device.empty()) return {select_device(o.device)};
  return list_devices();
}

int list(const DevicesOptions& o) {
  std::vector<DeviceInfo> devices = chosen(o);
  if (devices.empty()) {
    std::cerr << "raytree: no OpenCL platform or device found (install an OpenCL driver, e.g. pocl-opencl-icd)\n";
    return 1;
  }
  int last_platform = -1, status = 0;
  for (const DeviceInfo& d : devices) {
    if (d.platform_index != last_platform) {
      std::printf("platform %d: %s\n", d.platform_index, d.platform_name.c_str());
      last_platform = d.platform_index;
    }
    print_device(d);
    std::fflush(stdout);
    try {
      OpenClSession cl(id(d));
      for (const std::string& line : device_profile(cl).lines()) std::printf("    profile %s\n", line.c_str());
    } catch (const std::exception& e) {
      std::printf("    profile: none (%s)\n", e.what());
      status = 1;
    }
  }
  return status;
}

// ---- --check ----

// A small scene that reaches every kind of kernel work: triangles (an octahedron), spheres (a mirror and, with
// `glass`, a glass one: refraction and medium stacks), a checkered plane, a point and a directional light.
Scene check_scene(bool glass_sphere) {
  Scene s;
  s.path = glass_sphere ? "built-in scene, glass" : "built-in scene, opaque";
  s.ambient = glm::vec3(0.1f);
  auto material = [&](const char* name, glm::vec3 color) {
    Material m = default_material();
    m.color = make_float4(color.x, color.y, color.z, 0.0f);
    m.ka = 1.0f, m.kd = 0.8f, m.ks = 0.3f, m.shininess = 20.0f;
    s.materials.push_back(m);
    s.material_names.push_back(name);
    return uint(s.materials.size() - 1);
  };
  uint matte = material("matte", {0.8f, 0.5f, 0.3f});
  uint floor = material("floor", {0.9f, 0.9f, 0.9f});
  s.materials[floor].pattern = PATTERN_CHECKER;
  s.materials[floor].color2 = make_float4(0.2f, 0.2f, 0.6f, 0.0f);
  s.materials[floor].pattern_scale = 0.5f;
  uint mirror = material("mirror", {0.9f, 0.9f, 0.9f});
  s.materials[mirror].kr = make_float4(0.8f, 0.8f, 0.8f, 0.0f);
  s.materials[mirror].kd = 0.2f;
  uint glass = NO_INDEX;
  if (glass_sphere) {
    glass = material("glass", {1.0f, 1.0f, 1.0f});
    s.materials[glass].kd = 0.0f, s.materials[glass].ka = 0.0f;
    s.materials[glass].kr = s.materials[glass].kt = make_float4(1.0f, 1.0f, 1.0f, 0.0f);
    s.materials[glass].ior = 1.5f;
    s.materials[glass].fresnel = FRESNEL_DIELECTRIC;
  }
  auto object = [&](const char* name) {
    s.object_names.push_back(name);
    return uint(s.object_names.size() - 1);
  };
  uint octa = object("octahedron");
  glm::vec3 c(-1.2f, 0.0f, 0.0f);
  float4 v[6] = {make_float4(c.x + 0.7f, c.y, c.z, 0), make_float4(c.x - 0.7f, c.y, c.z, 0),
                 make_float4(c.x, c.y + 0.7f, c.z, 0), make_float4(c.x, c.y - 0.7f, c.z, 0),
                 make_float4(c.x, c.y, c.z + 0.7f, 0), make_float4(c.x, c.y, c.z - 0.7f, 0)};
  for (int a : {0, 1})
    for (int b : {2, 3})
      for (int f : {4, 5}) s.triangles.push_back(make_triangle(v[a], v[b], v[f], matte, octa));
  Sphere sphere{};
  sphere.center_radius = make_float4(0.3f, -0.2f, -0.8f, 0.8f);
  sphere.material = mirror, sphere.object = object("mirror sphere");
  s.spheres.push_back(sphere);
  if (glass_sphere) {
    sphere.center_radius = make_float4(1.0f, -0.4f, 0.9f, 0.6f);
    sphere.material = glass, sphere.object = object("glass sphere");
    s.spheres.push_back(sphere);
  }
  Plane plane{};
  plane.normal_d = make_float4(0.0f, 1.0f, 0.0f, -1.0f);
  plane.material = floor, plane.object = object("floor");
  s.planes.push_back(plane);
  Light point{};
  point.type = LIGHT_POINT;
  point.position = make_float4(2.0f, 4.0f, 4.0f, 0.0f);
  point.intensity = make_float4(0.8f, 0.8f, 0.8f, 0.0f);
  point.kc = 1.0f;
  point.samples = 1;
  s.lights.push_back(point);
  Light sun{};
  sun.type = LIGHT_DIRECTIONAL;
  sun.direction = make_float4(-0.3f, -1.0f, -0.5f, 0.0f);
  sun.intensity = make_float4(0.4f, 0.4f, 0.4f, 0.0f);
  sun.samples = 1;
  s.lights.push_back(sun);
  s.camera.position = {0.0f, 1.2f, 5.0f};
  s.camera.look_at = {0.0f, -0.2f, 0.0f};
  s.camera.fov_deg = 45.0f;
  s.camera.width = 640, s.camera.height = 480;
  return s;
}

bool parse_size(const std::string& text, int& w, int& h) {
  char x = 0, rest = 0;
  return std::sscanf(text.c_str(), "%d%c%d%c", &w, &x, &h, &rest) == 3 && (x == 'x' || x == 'X') && w > 0 && h > 0;
}

// The scene's render size scaled down to fit max_size, aspect ratio kept.
void fit(const Scene& s, const std::string& max_size, RenderOptions& o) {
  int mw = 0, mh = 0;
  if (!parse_size(max_size, mw, mh)) throw InputError("--max-size '" + max_size + "': expected WxH, e.g. 32x24");
  auto [w, h] = render_size(s, o);
  double scale = std::min({1.0, double(mw) / double(w), double(mh) / double(h)});
  o.width = std::max(1, int(std::lround(w * scale)));
  o.height = std::max(1, int(std::lround(h * scale)));
}

// Checks one device (in this process); prints a line per scene and precision, then "ok" or what failed.
int check_device(const DevicesOptions& o) {
  DeviceInfo d = select_device(o.device);
  std::printf("device %s: %s (%s, %s)\n", id(d).c_str(), d.name.c_str(), d.platform_name.c_str(), d.driver.c_str());
  std::fflush(stdout);
  std::vector<std::string> failures;
  try {
    OpenClSession cl(id(d));
    std::printf("  profile: %s\n", device_profile(cl).describe().c_str());
  } catch (const std::exception& e) {
    std::printf("  FAILED: %s\n", e.what());
    return 1;
  }
  std::vector<bool> precisions;
  if (o.precision != "double") precisions.push_back(false);
  if (o.precision != "float") {
    if (d.fp64)
      precisions.push_back(true);
    else
      std::printf("  double: skipped (the device has no cl_khr_fp64)\n");
  }
  std::vector<std::string> scenes = o.scenes.empty() ? std::vector<std::string>{"", "glass"} : o.scenes;
  int refused = 0;
  for (const std::string& file : scenes) {
    bool builtin = o.scenes.empty();
    Scene s = builtin ? check_scene(file == "glass") : load_scene(file);  // bad input throws InputError: exit 2
    std::string name = builtin ? s.path : file;
    drop_invalid_primitives(s, std::cerr);
    RenderOptions ro;
    ro.device = id(d);
    fit(s, o.max_size, ro);
    std::string fault = known_driver_fault(d, scene_features(s, render_constants(s, ro)), !s.textures.empty());
    if (!fault.empty() && !known_fault_allowed()) {
      // The render must be refused with that message: this checks the refusal itself.
      try {
        render_opencl(s, ro);
        failures.push_back(name + ": rendered although the driver has a known fault");
      } catch (const RuntimeError& e) {
        if (std::string(e.what()) != fault) failures.push_back(name + ": refused with another message: " + e.what());
      }
      std::printf("  %s: refused: %s\n", name.c_str(), fault.c_str());
      ++refused;
      continue;
    }
    Image reference;
    try {
      reference = render_embree(s, ro);
    } catch (const std::exception& e) {
      throw RuntimeError(name + ": the Embree reference failed: " + e.what());
    }
    for (bool dbl : precisions) {
      RenderOptions co = ro;
      co.double_precision = dbl;
      RenderStats st;
      const char* prec = dbl ? "double" : "float";
      auto t0 = std::chrono::steady_clock::now();
      try {
        Image img = render_opencl(s, co, &st);
        double share = share_of_pixels_differing(img, reference);
        bool ok = share <= kMaxDifferingShare;
        std::printf(
            "  %s %dx%d %s: %s, %.2f%% of pixels differ from Embree by more than 2/255 (kernels %.0f ms, "
            "render %.0f ms, all %.0f ms)\n",
            name.c_str(), co.width, co.height, prec, ok ? "ok" : "MISMATCH", 100.0 * share, st.kernel_build_ms,
            st.render_ms, ms_since(t0));
        if (!ok) failures.push_back(name + " " + prec + ": " + std::to_string(100.0 * share) + "% of pixels differ");
      } catch (const InputError&) {
        throw;
      } catch (const std::exception& e) {
        std::printf("  %s %s: FAILED: %s\n", name.c_str(), prec, e.what());
        failures.push_back(name + " " + prec + ": " + e.what());
      }
      std::fflush(stdout);
    }
  }
  if (failures.empty()) {
    if (refused)
      std::printf("  ok (%d scene(s) refused: a known driver fault)\n", refused);
    else
      std::printf("  ok\n");
    return 0;
  }
  std::printf("  FAILED: %zu check(s): %s\n", failures.size(), failures.front().c_str());
  return 1;
}

// Reruns this command line once per device with --device P:D appended, so that a crash fails one device only.
int check_each_device(int argc, char** argv) {
  std::vector<DeviceInfo> devices = list_devices();
  if (devices.empty()) {
    std::cerr << "raytree: no OpenCL platform or device found (install an OpenCL driver, e.g. pocl-opencl-icd)\n";
    return 1;
  }
  int failed = 0;
  for (const DeviceInfo& d : devices) {
    std::vector<std::string> args(argv, argv + argc);
    args.push_back("--device");
    args.push_back(id(d));
    std::vector<char*> cargs;
    for (std::string& a : args) cargs.push_back(a.data());
    cargs.push_back(nullptr);
    std::fflush(stdout);
    pid_t pid = 0;
    if (posix_spawn(&pid, "/proc/self/exe", nullptr, nullptr, cargs.data(), environ) != 0)
      throw RuntimeError(std::string("cannot rerun raytree for device ") + id(d) + ": " + std::strerror(errno));
    int status = 0;
    waitpid(pid, &status, 0);
    if (WIFSIGNALED(status)) {
      std::printf("device %s: %s (%s): FAILED: crashed (signal %d, %s)\n", id(d).c_str(), d.name.c_str(),
                  d.platform_name.c_str(), WTERMSIG(status), strsignal(WTERMSIG(status)));
      ++failed;
    } else if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
      if (WIFEXITED(status) && WEXITSTATUS(status) == 2) return 2;  // bad usage or input: the same for every device
      ++failed;
    }
  }
  std::printf("%zu device(s), %d failed\n", devices.size(), failed);
  return failed ? 1 : 0;
}

// ---- --profile ----

// The camera rays of `s` at w x h in 4x4 pixel tiles (how a render orders coherent camera rays).
std::vector<Ray> tiled_camera_rays(const Scene& s, int w, int h) {
  RenderOptions ro;
  ro.width = w, ro.height = h;
  Camera cam = render_camera(s, ro, w, h);
  std::vector<Ray> rays;
  for (int ty = 0; ty < h; ty += 4)
    for (int tx = 0; tx < w; tx += 4)
      for (int y = ty; y < std::min(h, ty + 4); ++y)
        for (int x = tx; x < std::min(w, tx + 4); ++x) rays.push_back(camera_ray(cam, x + 0.5f, y + 0.5f));
  return rays;
}

int profile(const DevicesOptions& o) {
  if (o.scenes.size() > 1) throw InputError("devices --profile takes one scene");
  std::string name = o.scenes.empty() ? "calibration mesh" : o.scenes[0];
  Scene s = o.scenes.empty() ? calibration_scene() : load_scene(o.scenes[0]);
  drop_invalid_primitives(s, std::cerr);
  std::vector<Ray> rays = tiled_camera_rays(s, o.width, o.height);
  nlohmann::json out = nlohmann::json::object();
  out["scene"] = name;
  out["rays"] = rays.size();
  out["runs"] = o.runs;
  out["devices"] = nlohmann::json::array();
  int status = 0;
  for (const DeviceInfo& d : chosen(o)) {
    std::printf("device %s: %s (%s, %s)\n", id(d).c_str(), d.name.c_str(), d.platform_name.c_str(), d.driver.c_str());
    std::printf("  %s, %dx%d camera rays in 4x4 tiles (%zu), closest hit, median of %d after a warm-up\n", name.c_str(),
                o.width, o.height, rays.size(), o.runs);
    std::fflush(stdout);
    try {
      OpenClSession cl(id(d));
      DeviceProfile p = device_profile(cl);
      std::vector<ProfileRun> runs = measure_profile_choices(cl, s, rays, o.runs);
      std::printf("  | traversal | work-group | Mrays/s | ms | profile |\n  |---|---|---|---|---|\n");
      nlohmann::json jd = {{"device", d.name + " (" + d.platform_name + ")"},
                           {"driver", d.driver},
                           {"type", d.type_name()},
                           {"profile", p.describe()},
                           {"choices", nlohmann::json::array()}};
      for (const ProfileRun& r : runs) {
        bool chosen_run = r.packets == p.packets && r.group == (r.packets ? p.packet_group : p.item_group);
        std::printf("  | %s | %zu %s | %.2f | %.2f | %s |\n", r.packets ? "packets" : "single", r.group,
                    r.packets ? "packets" : "items", r.mrays, r.ms, chosen_run ? "chosen" : "");
        jd["choices"].push_back({{"traversal", r.packets ? "packets" : "single"},
                                 {"work_group", r.group},
                                 {"mrays", r.mrays},
                                 {"ms", r.ms},
                                 {"chosen", chosen_run}});
      }
      out["devices"].push_back(jd);
    } catch (const InputError&) {
      throw;
    } catch (const std::exception& e) {
      std::printf("  FAILED: %s\n", e.what());
      status = 1;
    }
    std::fflush(stdout);
  }
  if (!o.json_path.empty()) write_file_atomically(o.json_path, out.dump(2) + "\n", "the profile figures");
  return status;
}

}  // namespace

int cmd_devices(const DevicesOptions& o, int argc, char** argv) {
  if (o.check && o.profile) throw InputError("devices: --check and --profile cannot be combined");
  if (o.profile) return profile(o);
  if (!o.check) {
    if (!o.scenes.empty()) throw InputError("devices: scenes are for --check and --profile");
    return list(o);
  }
  if (o.device.empty()) return check_each_device(argc, argv);
  return check_device(o);
}

}  // namespace raytree
