// view_camera.cpp: see view_camera.h.
#include "app/view/view_camera.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "scene/floating_origin.h"

namespace raytree {
namespace {

glm::vec3 forward(const CameraSpec& c) { return glm::normalize(c.look_at - c.position); }
glm::vec3 right(const CameraSpec& c) { return glm::normalize(glm::cross(forward(c), c.up)); }

// Rodrigues' rotation of v about the unit axis k by angle a.
glm::vec3 rotate(glm::vec3 v, glm::vec3 k, float a) {
  float cs = std::cos(a), sn = std::sin(a);
  return v * cs + glm::cross(k, v) * sn + k * glm::dot(k, v) * (1.0f - cs);
}

}  // namespace

CameraSpec explicit_camera(const CameraSpec& spec, int width, int height) {
  if (spec.frame_half_extent == glm::vec3(0.0f)) return spec;
  Camera cam = make_camera(spec, width, height);
  CameraSpec c = spec;
  c.position = glm::vec3(cam.origin.x, cam.origin.y, cam.origin.z);
  c.frame_half_extent = glm::vec3(0.0f);
  return c;
}

CameraSpec orbit(const CameraSpec& c, float yaw, float pitch) {
  glm::vec3 up = glm::normalize(c.up);
  glm::vec3 offset = c.position - c.look_at;  // from the pivot to the eye
  float dist = glm::length(offset);
  glm::vec3 dir = offset / dist;
  // The pitch is the angle between dir and up; keep it within [1, 179] degrees.
  float angle = std::acos(std::clamp(glm::dot(dir, up), -1.0f, 1.0f));
  const float limit = glm::radians(1.0f);
  float target = std::clamp(angle - pitch, limit, 3.14159265f - limit);
  glm::vec3 axis = glm::normalize(glm::cross(up, dir));  // horizontal, perpendicular to dir
  dir = rotate(dir, axis, target - angle);               // positive turns away from up
  dir = rotate(dir, up, yaw);
  CameraSpec out = c;
  out.position = c.look_at + dir * dist;
  return out;
}

CameraSpec pan(const CameraSpec& c, float r, float u) {
  glm::vec3 x = right(c), y = glm::cross(x, forward(c));
  glm::vec3 d = x * r + y * u;
  CameraSpec out = c;
  out.position += d;
  out.look_at += d;
  return out;
}

CameraSpec dolly(const CameraSpec& c, float factor) {
  CameraSpec out = c;
  glm::vec3 offset = (c.position - c.look_at) * factor;
  float len = glm::length(offset);
  float min_len = 1e-4f * std::max(1.0f, glm::length(c.look_at));
  if (!(len >= min_len)) offset = glm::normalize(c.position - c.look_at) * min_len;
  out.position = c.look_at + offset;
  return out;
}

CameraSpec zoom(const CameraSpec& c, float factor) {
  CameraSpec out = c;
  float t = std::tan(glm::radians(c.fov_deg) * 0.5f) * factor;
  out.fov_deg = std::clamp(glm::degrees(2.0f * std::atan(t)), 1.0f, 170.0f);
  return out;
}

CameraSpec fly(const CameraSpec& c, float f, float r, float u) {
  glm::vec3 d = forward(c) * f + right(c) * r + glm::normalize(c.up) * u;
  CameraSpec out = c;
  out.position += d;
  out.look_at += d;
  return out;
}

float pixel_size_at_pivot(const CameraSpec& c, int height) {
  float dist = glm::length(c.look_at - c.position);
  return 2.0f * dist * std::tan(glm::radians(c.fov_deg) * 0.5f) / float(std::max(1, height));
}

std::string camera_json(const CameraSpec& c, int width, int height, const glm::dvec3& origin) {
  char buf[1024];
  int digits = origin == glm::dvec3(0.0) ? 9 : 17;  // a moved scene's world positions need double's digits
  auto v = [digits](glm::dvec3 p) {
    char b[256];
    std::snprintf(b, sizeof b, "[%.*g, %.*g, %.*g]", digits, p.x, digits, p.y, digits, p.z);
    return std::string(b);
  };
  std::snprintf(buf, sizeof buf,
                "\"camera\": {\"position\": %s, \"look_at\": %s, \"up\": %s, \"fov\": %.9g, \"width\": %d, "
                "\"height\": %d}",
                v(to_world(origin, c.position)).c_str(), v(to_world(origin, c.look_at)).c_str(),
                v(glm::dvec3(c.up)).c_str(), double(c.fov_deg), width, height);
  return buf;
}

}  // namespace raytree
