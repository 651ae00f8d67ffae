// pick.cpp: see pick.h.
#include "query/pick.h"

#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "kernels/camera.h"
#include "kernels/gbuffer.h"
#include "query/cast.h"
#include "render/host_shading.h"
#include "render/render.h"
#include "util/errors.h"
#include "util/run_limits.h"

namespace raytree {
namespace {

using nlohmann::json;

json vec3_json(float4 v) { return json::array({v.x, v.y, v.z}); }

// The hit point in world coordinates: its working-frame position plus the scene's origin, in double.
glm::dvec3 world_point(const Scene& scene, const GBufferSample& h) {
  return glm::dvec3(h.position.x, h.position.y, h.position.z) + scene.origin;
}

json pick_json(const Scene& scene, const Pick& p) {
  json j = {{"x", p.pixel.x}, {"y", p.pixel.y}, {"hit", p.hit.prim != PRIM_NONE}};
  if (p.hit.prim == PRIM_NONE) return j;
  j["object"] = {{"index", p.hit.object}, {"name", object_name(scene, p.hit.object)}};
  j["primitive"] = {{"kind", prim_kind_name(prim_kind(p.hit.prim))}, {"index", prim_index(p.hit.prim)}};
  j["material"] = {{"index", p.hit.material}, {"name", material_name(scene, p.hit.material)}};
  if (scene.origin == glm::dvec3(0.0)) {
    j["point"] = vec3_json(p.hit.position);
  } else {
    glm::dvec3 w = world_point(scene, p.hit);
    j["point"] = json::array({w.x, w.y, w.z});
  }
  j["distance"] = p.hit.position.w;
  j["normal"] = vec3_json(p.hit.normal);
  return j;
}

std::string pick_line(const Scene& scene, const Pick& p) {
  char buf[512];
  int n = std::snprintf(buf, sizeof buf, "%lld %lld: ", p.pixel.x, p.pixel.y);
  std::string line(buf, size_t(n));
  if (p.hit.prim == PRIM_NONE) return line + "miss\n";
  const GBufferSample& h = p.hit;
  glm::dvec3 w = world_point(scene, h);
  int digits = scene.origin == glm::dvec3(0.0) ? 7 : 17;  // a moved scene's points need double's digits
  std::snprintf(buf, sizeof buf,
                "object %u %s, %s %u, material %u %s, point %.*g %.*g %.*g, distance %.7g, normal %.6g %.6g %.6g\n",
                h.object, json(object_name(scene, h.object)).dump().c_str(), prim_kind_name(prim_kind(h.prim)),
                prim_index(h.prim), h.material, json(material_name(scene, h.material)).dump().c_str(), digits, w.x,
                digits, w.y, digits, w.z, double(h.position.w), double(h.normal.x), double(h.normal.y),
                double(h.normal.z));
  return line + buf;
}

}  // namespace

std::vector<PixelCoord> read_pixels(const std::string& path) {
  check_input_file(path);
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open the pixels file");
  std::vector<PixelCoord> pixels;
  std::string line;
  for (int line_no = 1; std::getline(in, line); ++line_no) {
    size_t hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    std::istringstream words(line);
    PixelCoord p;
    std::string rest;
    if (!(words >> p.x)) {
      words.clear();
      if (words >> rest) throw InputError(path + ":" + std::to_string(line_no) + ": expected 'X Y' (two integers)");
      continue;  // blank or comment
    }
    if (!(words >> p.y) || (words >> rest))
      throw InputError(path + ":" + std::to_string(line_no) + ": expected 'X Y' (two integers)");
    pixels.push_back(p);
  }
  return pixels;
}

std::vector<Pick> pick_pixels(const Scene& scene, const std::vector<PixelCoord>& pixels, const PickOptions& o) {
  RenderOptions ro;
  ro.width = o.width;
  ro.height = o.height;
  auto [w, h] = render_size(scene, ro);
  Camera cam = render_camera(scene, ro, w, h);
  std::vector<Ray> rays;
  for (const PixelCoord& p : pixels) {
    if (p.x < 0 || p.y < 0 || p.x >= w || p.y >= h)
      throw InputError("pixel (" + std::to_string(p.x) + ", " + std::to_string(p.y) + ") is outside the " +
                       std::to_string(w) + "x" + std::to_string(h) + " image (x from 0 to " + std::to_string(w - 1) +
                       ", y from 0 to " + std::to_string(h - 1) + ")");
    rays.push_back(camera_ray(cam, float(p.x) + 0.5f, float(p.y) + 0.5f));  // the one-sample ray of the pixel
  }
  CastOptions co;
  co.backend = o.backend;
  co.device = o.device;
  co.kernel_cache = o.kernel_cache;
  std::vector<Hit> hits = cast_rays(scene, rays, co);
  HostShading host(scene, ro);
  std::vector<Pick> picks;
  for (size_t i = 0; i < pixels.size(); ++i)
    picks.push_back(Pick{pixels[i], gbuffer_sample(host.g, host.sd, rays[i], hits[i])});
  return picks;
}

std::string format_picks(const Scene& scene, const std::vector<Pick>& picks, bool json_output) {
  if (json_output) {
    json all = json::array();
    for (const Pick& p : picks) all.push_back(pick_json(scene, p));
    return all.dump(2) + "\n";
  }
  std::string text;
  for (const Pick& p : picks) text += pick_line(scene, p);
  return text;
}

}  // namespace raytree
