// ray_query.cpp: see ray_query.h.
#include "render/ray_query.h"

#include <cstdio>

#include "util/atomic_file.h"

namespace raytree {

uint prim_id(const Scene& scene, uint ref) {
  uint first = 0, id = 0;  // first: the id of the kind's first primitive
  for_each_prim_kind(scene, [&](const PrimKind& k, const auto& prims) {
    if (k.kind == prim_kind(ref)) id = first + prim_index(ref);
    first += uint(prims.size());
  });
  return id;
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
