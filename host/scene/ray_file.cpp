// ray_file.cpp: see ray_file.h.
#include "scene/ray_file.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "util/errors.h"
#include "util/memory_files.h"
#include "util/run_limits.h"

namespace raytree {
namespace {

// Parses one number of a ray line; nan, inf, -inf and denormals are valid.
bool parse_number(const char*& p, double& out) {
  while (*p == ' ' || *p == '\t' || *p == '\r') ++p;
  if (!*p) return false;
  char* end = nullptr;
  errno = 0;
  out = std::strtod(p, &end);
  if (end == p) return false;
  p = end;
  return *p == 0 || *p == ' ' || *p == '\t' || *p == '\r';
}

// A ray whose origin (world, double) moves to the frame of `origin`.
Ray frame_ray(const double* v, const glm::dvec3& origin) {
  glm::vec3 o(glm::dvec3(v[0], v[1], v[2]) - origin);
  return Ray{make_float4(o.x, o.y, o.z, float(v[6])), make_float4(float(v[3]), float(v[4]), float(v[5]), float(v[7]))};
}

std::vector<Ray> read_text_rays(const std::string& path, const glm::dvec3& origin) {
  check_input_file(path);
  std::unique_ptr<std::istream> stream = open_input_file(path);
  std::istream& in = *stream;
  if (!in) throw InputError(path + ": cannot open the rays file");
  std::vector<Ray> rays;
  std::string line;
  for (int line_no = 1; std::getline(in, line); ++line_no) {
    size_t hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    double v[8];
    int n = 0;
    const char* p = line.c_str();
    while (n < 8 && parse_number(p, v[n])) ++n;
    while (*p == ' ' || *p == '\t' || *p == '\r') ++p;
    if (n == 0 && *p == 0) continue;  // blank or comment
    if (*p != 0 || (n != 6 && n != 8))
      throw InputError(path + ":" + std::to_string(line_no) +
                       ": expected 'ox oy oz dx dy dz [tmin tmax]' (6 or 8 numbers)");
    if (n == 6) v[6] = 0.0, v[7] = INFINITY;
    check_ray_tmin(v[6], path + ":" + std::to_string(line_no));
    rays.push_back(frame_ray(v, origin));
  }
  return rays;
}

std::vector<Ray> read_binary_rays(const std::string& path, const glm::dvec3& origin) {
  check_input_file(path);
  std::unique_ptr<std::istream> stream = open_input_file(path);
  std::istream& in = *stream;
  if (!in) throw InputError(path + ": cannot open the rays file");
  std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (bytes.size() % 32 != 0)
    throw InputError(path + ": " + std::to_string(bytes.size()) +
                     " bytes is not a whole number of rays (32 bytes each)");
  std::vector<Ray> rays(bytes.size() / 32);
  for (size_t i = 0; i < rays.size(); ++i) {
    double v[8];
    for (int k = 0; k < 8; ++k) {
      uint32_t u = 0;
      for (int b = 0; b < 4; ++b) u |= uint32_t((unsigned char)bytes[32 * i + 4 * size_t(k) + size_t(b)]) << (8 * b);
      float f;
      std::memcpy(&f, &u, 4);
      v[k] = double(f);
    }
    check_ray_tmin(v[6], path + ": ray " + std::to_string(i));
    rays[i] = frame_ray(v, origin);
  }
  return rays;
}

}  // namespace

void check_ray_tmin(double tmin, const std::string& where) {
  if (tmin < 0.0)
    throw InputError(where + ": tmin " + std::to_string(tmin) + " is negative (a ray's interval starts at tmin >= 0)");
}

std::vector<Ray> read_rays(const std::string& path, const glm::dvec3& origin) {
  std::string ext = std::filesystem::path(path).extension().string();
  return ext == ".bin" ? read_binary_rays(path, origin) : read_text_rays(path, origin);
}

}  // namespace raytree
