/* bvh4.h: the scene's geometry as the kernels read it (SceneGeometry), and closest-hit and any-hit traversal of one
 * ray through the "Bvh4" layout (types.h: Bvh4Node), plus the infinite planes that live beside it, and intersect_prim,
 * the one per-primitive test every leaf calls (bvh4_packet.h's packets and the Embree path's user geometries too).
 * Stages trace with scene_intersect, under which the host may put Embree.
 * Iterative, with a fixed-size private stack: an inner node pushes at most three children, and the host builder
 * refuses a tree deeper than BVH4_MAX_DEPTH, so the stack cannot overflow. The four child boxes of a node are tested
 * at once with the slab test of intersect.h's ray_box in real4 lanes (the same operations in the same order, so the
 * same answers). Rays with non-finite or zero directions are answered as misses before any node is touched. */
#ifndef RAYTREE_BVH4_H
#define RAYTREE_BVH4_H

#include "sdf.h"

#define BVH4_MAX_DEPTH 32
#define BVH4_STACK_SIZE (3 * BVH4_MAX_DEPTH + 1)
#define PACKET_SIZE 16 /* rays per packet of bvh4_packet.h (here for the host, which launches them) */

/* The members of SceneGeometry, written once, in the order of the kernels' parameters: BUFFER(type, name) is a
 * GLOBAL type* and VALUE(type, name) a value; KIND(row of RT_PRIM_KINDS) stands for the buffer of each primitive kind
 * (types.h), after prim_refs. The struct, SCENE_GEOMETRY_PARAMS and _ARGS, scene_geometry() and the host's upload and
 * binding (host/opencl/device_scene.h: DeviceGeometry) are all made from it, so they cannot disagree. */
/* clang-format off */
#define SCENE_GEOMETRY_MEMBERS(BUFFER, VALUE, KIND)                                                        \
  BUFFER(const Bvh4Node, nodes)                                                                            \
  VALUE(uint, num_nodes)                                                                                   \
  BUFFER(const uint, prim_refs)                                                                            \
  RT_PRIM_KINDS(KIND)                                                                                      \
  VALUE(uint, num_planes)                                                                                  \
  BUFFER(const SdfNode, sdf_nodes)                                                                         \
  BUFFER(uint, sdf_counters) /* NUM_SDF_COUNTERS (types.h), or 0: marches are not counted */
/* clang-format on */

/* The host may put a traversal of its own under scene_intersect (the Embree path: host/embree/embree_scene.h), as
 * Cycles puts Embree under its scene_intersect; every stage then runs unchanged over it. */
HOST_ONLY(struct SceneGeometry;
          typedef Hit(*HostTraversal)(const void* scene, const struct SceneGeometry* g, Ray ray, int any_hit);)

#define SCENE_GEOMETRY_FIELD(type, name) type name;
#define SCENE_GEOMETRY_FIELD_BUFFER(type, name) GLOBAL type* name;
#define SCENE_GEOMETRY_FIELD_KIND(KIND, name, Type, field, feature, bounded, what) GLOBAL const Type* field;
typedef struct SceneGeometry {
  SCENE_GEOMETRY_MEMBERS(SCENE_GEOMETRY_FIELD_BUFFER, SCENE_GEOMETRY_FIELD, SCENE_GEOMETRY_FIELD_KIND)
  HOST_ONLY(HostTraversal traversal = nullptr; /* null: the BVH above */ const void* traversal_scene = nullptr;)
} SceneGeometry;

/* The kernel parameters that make a SceneGeometry, and the arguments that pass them on (each member with a leading
 * comma; RT_DROP_FIRST drops the first). */
#define RT_DROP_FIRST(...) RT_DROP_FIRST_(__VA_ARGS__)
#define RT_DROP_FIRST_(first, ...) __VA_ARGS__
#define SCENE_GEOMETRY_PARAM(type, name) , type name
#define SCENE_GEOMETRY_PARAM_BUFFER(type, name) , GLOBAL type* name
#define SCENE_GEOMETRY_PARAM_KIND(KIND, name, Type, field, feature, bounded, what) , GLOBAL const Type* field
#define SCENE_GEOMETRY_PARAMS \
  RT_DROP_FIRST(SCENE_GEOMETRY_MEMBERS(SCENE_GEOMETRY_PARAM_BUFFER, SCENE_GEOMETRY_PARAM, SCENE_GEOMETRY_PARAM_KIND))
#define SCENE_GEOMETRY_ARG(type, name) , name
#define SCENE_GEOMETRY_ARG_KIND(KIND, name, Type, field, feature, bounded, what) , field
#define SCENE_GEOMETRY_ARGS \
  RT_DROP_FIRST(SCENE_GEOMETRY_MEMBERS(SCENE_GEOMETRY_ARG, SCENE_GEOMETRY_ARG, SCENE_GEOMETRY_ARG_KIND))

#define SCENE_GEOMETRY_SET(type, name) g.name = name;
#define SCENE_GEOMETRY_SET_KIND(KIND, name, Type, field, feature, bounded, what) g.field = field;
INLINE SceneGeometry scene_geometry(SCENE_GEOMETRY_PARAMS) {
  SceneGeometry g;
  SCENE_GEOMETRY_MEMBERS(SCENE_GEOMETRY_SET, SCENE_GEOMETRY_SET, SCENE_GEOMETRY_SET_KIND)
  return g;
}

INLINE int ray_is_valid(float3 o, float3 d, float tmin, float tmax) {
  return isfinite3(o) && isfinite3(d) && dot(d, d) > 0.0f && tmin <= tmax && tmin == tmin;
}

/* Tests one primitive; on a hit inside (tmin, *tmax) updates *tmax and *hit. s: the ray's triangle_ray(d). */
INLINE int intersect_prim(SceneGeometry g, uint ref, real3 o, real3 d, TriangleRay s, real tmin, real* tmax, Hit* hit) {
  uint kind = prim_kind(ref), index = prim_index(ref);
  real t = 0, u = 0, v = 0;
  int found = 0;
  if (FEATURE(FEATURE_TRIANGLES) && kind == PRIM_TRIANGLE) {
    GLOBAL const Triangle* tri = &g.triangles[index];
    found =
        ray_triangle_with(o, d, s, tmin, *tmax, to_real3(tri->v0), to_real3(tri->v1), to_real3(tri->v2), &t, &u, &v);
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

/* Tests the planes; on a hit inside (tmin, *tmax) updates *tmax and *hit. Returns whether any plane was hit. */
INLINE int intersect_planes(SceneGeometry g, real3 o, real3 d, real tmin, real* tmax, Hit* hit, int any_hit) {
  int found = 0;
  for (uint i = 0; FEATURE(FEATURE_PLANES) && i < g.num_planes; ++i) {
    real t;
    if (ray_plane(o, d, tmin, *tmax, g.planes[i].normal_d, &t)) {
      *tmax = t;
      hit->t = (float)t;
      hit->prim = prim_ref(PRIM_PLANE, i);
      hit->u = hit->v = 0.0f;
      found = 1;
      if (any_hit) return 1;
    }
  }
  return found;
}

INLINE uint bvh4_child(GLOBAL const Bvh4Node* n, int c) { return ((GLOBAL const uint*)&n->child)[c]; }
INLINE uint bvh4_leaf_first(uint ref) { return ref & BVH4_FIRST_MASK; }
INLINE uint bvh4_leaf_count(uint ref) { return ((ref >> BVH4_COUNT_SHIFT) & 7u) + 1u; }
INLINE int bvh4_is_leaf(uint ref) { return (ref & BVH4_LEAF) != 0u; }

/* Entry distances of the ray into the four child boxes; a child whose box the ray misses within
 * [tmin, tmax] (or an empty slot) gets +infinity. */
INLINE real4 bvh4_child_entries(GLOBAL const Bvh4Node* n, real3 o, real3 inv_d, real tmin, real tmax) {
  real4 t0x = (to_real4(n->lo_x) - splat_real4(o.x)) * splat_real4(inv_d.x);
  real4 t1x = (to_real4(n->hi_x) - splat_real4(o.x)) * splat_real4(inv_d.x);
  real4 t0y = (to_real4(n->lo_y) - splat_real4(o.y)) * splat_real4(inv_d.y);
  real4 t1y = (to_real4(n->hi_y) - splat_real4(o.y)) * splat_real4(inv_d.y);
  real4 t0z = (to_real4(n->lo_z) - splat_real4(o.z)) * splat_real4(inv_d.z);
  real4 t1z = (to_real4(n->hi_z) - splat_real4(o.z)) * splat_real4(inv_d.z);
  real4 tnear = fmax(fmax(fmin(t0x, t1x), fmin(t0y, t1y)), fmax(fmin(t0z, t1z), splat_real4(tmin)));
#ifdef RT_NAIVE_INTERSECT
  real4 tfar = fmin(fmin(fmax(t0x, t1x), fmax(t0y, t1y)), fmax(t0z, t1z));
#else
  real4 tfar = fmin(fmin(fmax(t0x, t1x), fmax(t0y, t1y)), fmax(t0z, t1z)) * splat_real4((real)1.0000003576f);
#endif
  tfar = fmin(tfar, splat_real4(tmax));
  real inf = (real)RT_INFINITY;
  real4 e;
  e.x = tnear.x <= tfar.x && bvh4_child(n, 0) != NO_INDEX ? tnear.x : inf;
  e.y = tnear.y <= tfar.y && bvh4_child(n, 1) != NO_INDEX ? tnear.y : inf;
  e.z = tnear.z <= tfar.z && bvh4_child(n, 2) != NO_INDEX ? tnear.z : inf;
  e.w = tnear.w <= tfar.w && bvh4_child(n, 3) != NO_INDEX ? tnear.w : inf;
  return e;
}

/* Pushes the children the ray enters, farthest first, so the nearest is popped next. */
INLINE int bvh4_push_children(GLOBAL const Bvh4Node* n, real4 e, uint* stack, real* dist, int top) {
  real t[4] = {e.x, e.y, e.z, e.w};
  int order[4] = {0, 1, 2, 3};
  for (int i = 1; i < 4; ++i) /* insertion sort, descending */
    for (int j = i; j > 0 && t[order[j]] > t[order[j - 1]]; --j) {
      int tmp = order[j];
      order[j] = order[j - 1];
      order[j - 1] = tmp;
    }
  for (int i = 0; i < 4; ++i) {
    int c = order[i];
    if (t[c] == (real)RT_INFINITY) continue;
    stack[top] = bvh4_child(n, c);
    dist[top] = t[c];
    ++top;
  }
  return top;
}

/* Traverses the subtree at reference `root` (an inner node or a leaf); on hits inside [tmin, *tmax] updates
 * *tmax and *hit. Returns 1 if any_hit and something was hit. */
INLINE int bvh4_traverse(SceneGeometry g, uint root, real3 o, real3 d, real3 inv_d, real tmin, real* tmax, Hit* hit,
                         int any_hit) {
  TriangleRay s = triangle_ray(d);
  uint stack[BVH4_STACK_SIZE];
  real dist[BVH4_STACK_SIZE];
  int top = 0;
  stack[top] = root;
  dist[top++] = tmin;
  while (top > 0) {
    --top;
    if (dist[top] > *tmax) continue; /* entered beyond the closest hit so far */
    uint ref = stack[top];
    if (!bvh4_is_leaf(ref)) {
      GLOBAL const Bvh4Node* n = &g.nodes[ref];
      top = bvh4_push_children(n, bvh4_child_entries(n, o, inv_d, tmin, *tmax), stack, dist, top);
      continue;
    }
    uint first = bvh4_leaf_first(ref), count = bvh4_leaf_count(ref);
    for (uint i = 0; i < count; ++i)
      if (intersect_prim(g, g.prim_refs[first + i], o, d, s, tmin, tmax, hit) && any_hit) return 1;
  }
  return 0;
}

/* Traverses the BVH and the planes. any_hit: stop at the first hit (shadow rays). */
INLINE Hit intersect_bvh4(SceneGeometry g, Ray ray, int any_hit) {
  Hit hit;
  hit.t = ray.dir.w;
  hit.prim = PRIM_NONE;
  hit.u = hit.v = 0.0f;
  if (!ray_is_valid(to_float3(ray.org), to_float3(ray.dir), ray.org.w, ray.dir.w)) return hit;
  real3 o = to_real3(ray.org), d = to_real3(ray.dir);
  /* Hits are reported in float: a hit beyond the largest float (a float64 build can find one) is a miss. */
  real tmin = ray.org.w, tmax = fmin((real)ray.dir.w, (real)FLT_MAX);
  if (intersect_planes(g, o, d, tmin, &tmax, &hit, any_hit) && any_hit) return hit;
  if (g.num_nodes != 0) bvh4_traverse(g, 0, o, d, safe_inverse3(d), tmin, &tmax, &hit, any_hit);
  return hit;
}

/* The closest hit of a ray in the scene (any_hit: some hit, PRIM_NONE if there is none), as every stage traces:
 * the BVH, or on the host the traversal the geometry carries (SceneGeometry.traversal: Embree). */
INLINE Hit scene_intersect(SceneGeometry g, Ray ray, int any_hit) {
  HOST_ONLY(if (g.traversal) return g.traversal(g.traversal_scene, &g, ray, any_hit);)
  return intersect_bvh4(g, ray, any_hit);
}

#endif /* RAYTREE_BVH4_H */
