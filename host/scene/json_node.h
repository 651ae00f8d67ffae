// json_node.h: a JSON value with its path, for the checked reads of the JSON scene format (scene_json.cpp,
// scene_json_sdf.cpp): every failed check throws InputError naming the file and the JSON path
// (e.g. "whitted.json: /objects/2/radius: must be > 0").
#pragma once

#include <cmath>
#include <glm/glm.hpp>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <string>

#include "util/errors.h"

namespace raytree {

// A JSON value with its path, for checked reads with clear errors.
class Node {
 public:
  Node(const nlohmann::json& j, std::string path, const std::string& file)
      : j_(j), path_(std::move(path)), file_(file) {}

  [[noreturn]] void fail(const std::string& what) const {
    throw InputError(file_ + ": " + (path_.empty() ? "/" : path_) + ": " + what);
  }
  const nlohmann::json& raw() const { return j_; }
  const std::string& path() const { return path_; }
  const std::string& file() const { return file_; }
  bool has(const char* key) const { return j_.contains(key); }

  Node operator[](const char* key) const {
    if (!j_.contains(key)) fail(std::string("missing required key '") + key + "'");
    return Node(j_.at(key), path_ + "/" + key, file_);
  }
  Node at(size_t i) const { return Node(j_.at(i), path_ + "/" + std::to_string(i), file_); }

  const Node& object(std::initializer_list<const char*> allowed) const {
    if (!j_.is_object()) fail("expected an object");
    for (auto it = j_.begin(); it != j_.end(); ++it) {
      bool ok = false;
      for (const char* k : allowed) ok = ok || it.key() == k;
      if (!ok) fail("unknown key '" + it.key() + "'");
    }
    return *this;
  }
  size_t array_size() const {
    if (!j_.is_array()) fail("expected an array");
    return j_.size();
  }
  // A number in double, as the file holds it (positions and transforms are kept in double until they are moved to
  // the working frame, floating_origin.h); number() rounds it to float.
  double real() const {
    if (!j_.is_number()) fail("expected a number");
    double v = j_.get<double>();
    if (!std::isfinite(v) || std::fabs(v) > 3.0e38) fail("must be a finite number");
    return v;
  }
  float number() const { return float(real()); }
  float positive() const {
    float v = number();
    if (!(v > 0.0f)) fail("must be > 0");
    return v;
  }
  float non_negative() const {
    float v = number();
    if (v < 0.0f) fail("must be >= 0");
    return v;
  }
  int positive_int() const {
    if (!j_.is_number_integer() || j_.get<long long>() <= 0 || j_.get<long long>() > 65536)
      fail("must be an integer from 1 to 65536");
    return int(j_.get<long long>());
  }
  std::string str() const {
    if (!j_.is_string()) fail("expected a string");
    return j_.get<std::string>();
  }
  glm::vec3 vec3() const {
    if (!j_.is_array() || j_.size() != 3) fail("expected an array of 3 numbers");
    return glm::vec3(at(0).number(), at(1).number(), at(2).number());
  }
  // A position in world coordinates, in double.
  glm::dvec3 point() const {
    if (!j_.is_array() || j_.size() != 3) fail("expected an array of 3 numbers");
    return glm::dvec3(at(0).real(), at(1).real(), at(2).real());
  }
  glm::vec3 colour() const {
    glm::vec3 c = vec3();
    if (c.x < 0.0f || c.y < 0.0f || c.z < 0.0f) fail("colour components must be >= 0");
    return c;
  }
  glm::vec3 direction() const {
    glm::vec3 d = vec3();
    float len = glm::length(d);
    if (!(len > 0.0f) || !std::isfinite(len)) fail("must be a non-zero, finite direction");
    return d / len;
  }

 private:
  const nlohmann::json& j_;
  std::string path_;
  const std::string& file_;
};

// A "transform" object: {"translate": [x, y, z], "rotate": {"axis": [x, y, z], "degrees": a}, "scale": s or [sx, sy,
// sz]}, applied scale first, then rotation, then translation; composed in double.
glm::dmat4 read_transform(const Node& n);

}  // namespace raytree
