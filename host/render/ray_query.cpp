// ray_query.cpp: see ray_query.h.
#include "render/ray_query.h"

#include <cstdio>

#include "util/atomic_file.h"

namespace raytree {

uint prim_id(const Scene& scene, uint ref) {
  uint kind = prim_kind(ref), index = prim_index(ref);
  if (kind == PRIM_TRIANGLE) return index;
  if (kind == PRIM_SPHERE) return uint(scene.triangles.size()) + index;
  if (kind == PRIM_SDF) return uint(scene.triangles.size() + scene.spheres.size() + scene.planes.size()) + index;
  return uint(scene.triangles.size() + scene.spheres.size()) + index;
}

void write_hits(const std::string& path, const Scene& scene, const std::vector<Hit>& hits, bool any_hit) {
  std::string text;
  text.reserve(hits.size() * 40);
  char buf[160];
  for (const Hit& h : hits) {
    if (any_hit) {
      text += h.prim == PRIM_NONE ? "0\n" : "1\n";
    } else if (h.prim == PRIM_NONE) {
      text += "miss\n";
    } else {
      std::snprintf(buf, sizeof buf, "%.9g %u %u %.9g %.9g\n", double(h.t), prim_id(scene, h.prim),
                    prim_owner(scene, h.prim).object, double(h.u), double(h.v));
      text += buf;
    }
  }
  write_file_atomically(path, text, "the hits file");
}

}  // namespace raytree
