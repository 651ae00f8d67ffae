// offset_table.cpp: the floating origin's offset table (README.md, "Numerical robustness"): the scenes of
// tests/offset_scenes.h rendered by a raytree binary at every offset of the tests, each compared with that binary's own
// render at the origin (the share of pixels more than 2/255 apart, the parity metric), and the query rays cast at
// every offset, compared with the origin's answers (rays whose hit primitive differs). Run it on two binaries (main's
// and a branch's) to get the table before and after:
//   build/bench/raytree_offset_table RAYTREE [--size N] [--dir DIR]
// It prints one markdown table; it runs the binary as a user would (render, cast), one process per image.
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "offset_scenes.h"
#include "render/image_io.h"

namespace {

using namespace raytree;

struct Mode {
  const char* name;
  const char* args;
};
const Mode kModes[] = {{"OpenCL", "--backend opencl"},
                       {"OpenCL double", "--backend opencl --precision double"},
                       {"Embree", "--backend embree"}};

int run(const std::string& cmd) {
  int status = std::system((cmd + " > /dev/null 2>&1").c_str());
  return status;
}

// The binary's render of `scene`, or an empty image if it failed.
Image render(const std::string& exe, const std::string& scene, const Mode& m, int size, const std::string& out) {
  std::string cmd = exe + " render " + scene + " -o " + out + " " + m.args + " --width " + std::to_string(size) +
                    " --height " + std::to_string(size) + " --quiet";
  if (run(cmd) != 0) return Image{};
  return read_image(out);
}

// The hit primitive (or "miss") of each query ray, cast by the binary from a text ray file at the offset.
std::vector<std::string> cast(const std::string& exe, const std::string& kind, const std::string& scene,
                              const glm::dvec3& offset, const std::string& dir) {
  std::string rays = dir + "/rays.txt", hits = dir + "/hits.txt";
  std::ofstream r(rays);
  for (const offset_scenes::QueryRay& q : offset_scenes::query_rays(kind)) {
    glm::dvec3 o = q.origin + offset, d = q.target - q.origin;
    char buf[256];
    std::snprintf(buf, sizeof buf, "%.17g %.17g %.17g %.17g %.17g %.17g\n", o.x, o.y, o.z, d.x, d.y, d.z);
    r << buf;
  }
  r.close();
  std::vector<std::string> out;
  if (run(exe + " cast " + scene + " --rays " + rays + " -o " + hits + " --quiet") != 0) return out;
  std::ifstream in(hits);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream w(line);
    std::string t, prim;
    w >> t >> prim;
    out.push_back(t == "miss" ? "miss" : prim);
  }
  return out;
}

std::string percent(double share) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f%%", 100.0 * share);
  return buf;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s RAYTREE [--size N] [--dir DIR]\n", argv[0]);
    return 2;
  }
  std::string exe = argv[1], dir = std::filesystem::temp_directory_path().string() + "/raytree-offset-table";
  int size = 48;
  for (int i = 2; i + 1 < argc; i += 2) {
    std::string a = argv[i];
    if (a == "--size") size = std::atoi(argv[i + 1]);
    if (a == "--dir") dir = argv[i + 1];
  }
  std::filesystem::create_directories(dir);
  std::printf("Pixels more than 2/255 apart from the same backend's render at the origin (%dx%d), and cast rays\n",
              size, size);
  std::printf("whose hit differs from the origin's (of %zu and %zu), for %s:\n\n",
              offset_scenes::query_rays("spheres").size(), offset_scenes::query_rays("wall").size(), exe.c_str());
  std::string header = "| offset |", rule = "|---|";
  for (const std::string& k : offset_scenes::kinds()) {
    for (const Mode& m : kModes) header += " " + k + " " + m.name + " |", rule += "---|";
    header += " " + k + " cast |", rule += "---|";
  }
  std::printf("%s\n%s\n", header.c_str(), rule.c_str());
  std::map<std::string, Image> reference;
  std::map<std::string, std::vector<std::string>> reference_hits;
  for (const std::string& k : offset_scenes::kinds()) {
    std::string scene = offset_scenes::write_scene(dir, k, glm::dvec3(0.0), size, size);
    for (const Mode& m : kModes) reference[k + m.name] = render(exe, scene, m, size, dir + "/ref.png");
    reference_hits[k] = cast(exe, k, scene, glm::dvec3(0.0), dir);
  }
  for (const offset_scenes::Direction& d : offset_scenes::directions()) {
    for (double mag : offset_scenes::magnitudes()) {
      glm::dvec3 offset = mag * d.unit;
      char label[64];
      std::snprintf(label, sizeof label, "%g %s", mag, d.name.c_str());
      std::string row = std::string("| ") + label + " |";
      for (const std::string& k : offset_scenes::kinds()) {
        std::string scene = offset_scenes::write_scene(dir, k, offset, size, size);
        for (const Mode& m : kModes) {
          const Image& ref = reference[k + m.name];
          Image img = render(exe, scene, m, size, dir + "/img.png");
          row += " " +
                 (ref.rgb.empty() || img.rgb.size() != ref.rgb.size() ? std::string("failed")
                                                                      : percent(share_of_pixels_differing(ref, img))) +
                 " |";
        }
        std::vector<std::string> hits = cast(exe, k, scene, offset, dir);
        size_t differ = 0;
        for (size_t i = 0; i < reference_hits[k].size(); ++i)
          differ += i >= hits.size() || hits[i] != reference_hits[k][i];
        row += " " + std::to_string(differ) + " |";
      }
      std::printf("%s\n", row.c_str());
      std::fflush(stdout);
    }
  }
  return 0;
}
