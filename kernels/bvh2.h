/* bvh2.h: closest-hit and any-hit traversal of the "Bvh2" layout (types.h: Bvh2Node), plus the infinite
 * planes that live beside it. Iterative, with a fixed-size private stack: a tree deeper than
 * BVH2_STACK_SIZE is refused by the host builder, so the stack cannot overflow.
 * Rays with non-finite or zero directions are answered as misses before any node is touched. */
#ifndef RAYTREE_BVH2_H
#define RAYTREE_BVH2_H

#include "sdf.h"

#define BVH2_STACK_SIZE 64

typedef struct SceneGeometry {
  GLOBAL const Bvh2Node* nodes;
  GLOBAL const uint* prim_refs;
  GLOBAL const Triangle* triangles;
  GLOBAL const Sphere* spheres;
  GLOBAL const Plane* planes;
  uint num_nodes;
  uint num_planes;
  GLOBAL const SdfObject* sdf_objects;
  GLOBAL const SdfNode* sdf_nodes;
  GLOBAL uint* sdf_counters; /* NUM_SDF_COUNTERS (types.h), or 0: marches are not counted */
} SceneGeometry;

/* The kernel parameters that make a SceneGeometry, in the order scene_geometry() takes them. */
#define SCENE_GEOMETRY_PARAMS                                                                                \
  GLOBAL const Bvh2Node *nodes, uint num_nodes, GLOBAL const uint *prim_refs, GLOBAL const Triangle *triangles, \
      GLOBAL const Sphere *spheres, GLOBAL const Plane *planes, uint num_planes, GLOBAL const SdfObject *sdf_objects, \
      GLOBAL const SdfNode *sdf_nodes, GLOBAL uint *sdf_counters
#define SCENE_GEOMETRY_ARGS nodes, num_nodes, prim_refs, triangles, spheres, planes, num_planes, sdf_objects, sdf_nodes, sdf_counters

INLINE SceneGeometry scene_geometry(SCENE_GEOMETRY_PARAMS) {
  SceneGeometry g;
  g.nodes = nodes;
  g.num_nodes = num_nodes;
  g.prim_refs = prim_refs;
  g.triangles = triangles;
  g.spheres = spheres;
  g.planes = planes;
  g.num_planes = num_planes;
  g.sdf_objects = sdf_objects;
  g.sdf_nodes = sdf_nodes;
  g.sdf_counters = sdf_counters;
  return g;
}

INLINE int ray_is_valid(float3 o, float3 d, float tmin, float tmax) {
  return isfinite3(o) && isfinite3(d) && dot(d, d) > 0.0f && tmin <= tmax && tmin == tmin;
}

/* Tests one primitive; on a hit inside (tmin, *tmax) updates *tmax and *hit. */
INLINE int intersect_prim(SceneGeometry g, uint ref, real3 o, real3 d, real tmin, real* tmax, Hit* hit) {
  uint kind = ref >> PRIM_KIND_SHIFT, index = ref & PRIM_INDEX_MASK;
  real t = 0, u = 0, v = 0;
  int found = 0;
  if (FEATURE(FEATURE_TRIANGLES) && kind == PRIM_TRIANGLE) {
    GLOBAL const Triangle* tri = &g.triangles[index];
    found = ray_triangle(o, d, tmin, *tmax, to_real3(tri->v0), to_real3(tri->v1), to_real3(tri->v2), &t, &u, &v);
  } else if (FEATURE(FEATURE_SPHERES) && kind == PRIM_SPHERE) {
    float4 s = g.spheres[index].center_radius;
    found = ray_sphere(o, d, tmin, *tmax, to_real3(s), (real)s.w, &t);
  } else if (FEATURE(FEATURE_SDF) && kind == PRIM_SDF) {
    SdfMarch m = sdf_march(g.sdf_nodes, &g.sdf_objects[index], real3_to_float3(o), real3_to_float3(d), (float)tmin,
                           (float)*tmax);
    sdf_count(g.sdf_counters, m);
    found = m.hit;
    t = (real)m.t;
  }
  if (found) {
    *tmax = t;
    hit->t = (float)t;
    hit->prim = ref;
    hit->u = (float)u;
    hit->v = (float)v;
  }
  return found;
}

INLINE real3 node_lo(GLOBAL const Bvh2Node* n) { return make_real3(n->lo_x, n->lo_y, n->lo_z); }
INLINE real3 node_hi(GLOBAL const Bvh2Node* n) { return make_real3(n->hi_x, n->hi_y, n->hi_z); }

/* Traverses the BVH and the planes. any_hit: stop at the first hit (shadow rays). */
INLINE Hit intersect_bvh2(SceneGeometry g, Ray ray, int any_hit) {
  Hit hit;
  hit.t = ray.dir.w;
  hit.prim = PRIM_NONE;
  hit.u = hit.v = 0.0f;
  if (!ray_is_valid(to_float3(ray.org), to_float3(ray.dir), ray.org.w, ray.dir.w)) return hit;
  real3 o = to_real3(ray.org), d = to_real3(ray.dir);
  /* Hits are reported in float: a hit beyond the largest float (a float64 build can find one) is a miss. */
  real tmin = ray.org.w, tmax = fmin((real)ray.dir.w, (real)FLT_MAX);

  for (uint i = 0; FEATURE(FEATURE_PLANES) && i < g.num_planes; ++i) {
    real t;
    if (ray_plane(o, d, tmin, tmax, g.planes[i].normal_d, &t)) {
      tmax = t;
      hit.t = (float)t;
      hit.prim = (PRIM_PLANE << PRIM_KIND_SHIFT) | i;
      hit.u = hit.v = 0.0f;
      if (any_hit) return hit;
    }
  }
  if (g.num_nodes == 0) return hit;

  real3 inv_d = safe_inverse3(d);
  uint stack[BVH2_STACK_SIZE];
  int top = 0;
  uint node = 0;
  if (ray_box(o, inv_d, tmin, tmax, node_lo(&g.nodes[0]), node_hi(&g.nodes[0])) == RT_INFINITY) return hit;
  for (;;) {
    GLOBAL const Bvh2Node* n = &g.nodes[node];
    if (n->count == 0) {
      uint l = n->first, r = n->first + 1;
      real tl = ray_box(o, inv_d, tmin, tmax, node_lo(&g.nodes[l]), node_hi(&g.nodes[l]));
      real tr = ray_box(o, inv_d, tmin, tmax, node_lo(&g.nodes[r]), node_hi(&g.nodes[r]));
      if (tl != RT_INFINITY && tr != RT_INFINITY) {
        uint near_child = tl <= tr ? l : r;
        stack[top++] = tl <= tr ? r : l;
        node = near_child;
        continue;
      }
      if (tl != RT_INFINITY) {
        node = l;
        continue;
      }
      if (tr != RT_INFINITY) {
        node = r;
        continue;
      }
    } else {
      for (uint i = 0; i < n->count; ++i) {
        if (intersect_prim(g, g.prim_refs[n->first + i], o, d, tmin, &tmax, &hit) && any_hit) return hit;
      }
    }
    /* Pop the next node that the ray may still reach before its current tmax. */
    for (;;) {
      if (top == 0) return hit;
      node = stack[--top];
      if (ray_box(o, inv_d, tmin, tmax, node_lo(&g.nodes[node]), node_hi(&g.nodes[node])) != RT_INFINITY) break;
    }
  }
}

#endif /* RAYTREE_BVH2_H */
