/* bvh.h: the scene's geometry as the kernels read it (SceneGeometry), and closest-hit and any-hit traversal of one
 * ray through the "Bvh" layout (types.h: BvhNode), plus the infinite planes that live beside it, and intersect_prim,
 * the one per-primitive test every leaf calls (bvh_packet.h's packets and the Embree path's user geometries too).
 * Stages trace with scene_intersect, under which the host may put Embree.
 * Iterative, with a fixed-size private stack: an inner node replaces itself by at most BVH_WIDTH children, and the
 * host builder refuses a tree deeper than BVH_MAX_DEPTH, so the stack cannot overflow. The BVH_WIDTH (8) child boxes
 * of a node are tested at once with the slab test of intersect.h's ray_box in float8 lanes (one AVX register; the same
 * operations in the same order, so the same answers; the host runs the same code on compat.h's float8, lane by
 * lane). Rays with non-finite or zero directions are answered as misses before any node is touched.
 *
 * The closest hit is the smallest (t, primitive reference) pair, compared as a pair (hit_is_closer): where two
 * primitives are hit at exactly the same distance (a shared edge, coplanar faces), the smaller reference wins,
 * whatever order the tree is walked in, so one ray gets the same hit alone, in any packet (bvh_packet.h), in a render
 * of the whole image or of a region of it. */
#ifndef RAYTREE_BVH_H
#define RAYTREE_BVH_H

#include "params.h"
#include "sdf.h"
#include "stages.h"

/* An 8-wide tree is about half as deep as a 4-wide one (the dragon: 10 levels against 15); the builder stops
 * splitting 8 levels above this (bvh_build.cpp). */
#define BVH_MAX_DEPTH 24
#define BVH_STACK_SIZE ((BVH_WIDTH - 1) * BVH_MAX_DEPTH + 1)
#if BVH_WIDTH != 8
#error "bvh.h and bvh_packet.h test a node's children in one float8 (vload8, lanes s0 to s7)"
#endif

/* The members of SceneGeometry, written once, in the order of the kernels' parameters: a parameter list of
 * kernels/params.h whose KIND(row of RT_PRIM_KINDS) entries stand for the buffer of each primitive kind (types.h),
 * after leaf_prims. The struct, SCENE_GEOMETRY_PARAMS and _ARGS, scene_geometry() and the host's upload and binding
 * (host/opencl/device_scene.h: DeviceGeometry) are all made from it, so they cannot disagree. */
/* clang-format off */
#define SCENE_GEOMETRY_LIST(VALUE, BUFFER, KIND)                                                           \
  BUFFER(const BvhNode, nodes)                                                                            \
  VALUE(uint, num_nodes)                                                                                   \
  BUFFER(const LeafPrim, leaf_prims)                                                                       \
  BUFFER(const TriangleOwner, triangle_owners) /* what the copies' v0.w name (types.h: LeafTriangle) */     \
  RT_PRIM_KINDS(KIND)                                                                                      \
  VALUE(uint, num_planes)                                                                                  \
  BUFFER(const SdfNode, sdf_nodes)                                                                         \
  BUFFER(uint, sdf_counters) /* NUM_SDF_COUNTERS (types.h), or 0: marches are not counted */
/* clang-format on */

/* The host may put a traversal of its own under scene_intersect (the Embree path: host/embree/embree_scene.h), as
 * Cycles puts Embree under its scene_intersect; every stage then runs unchanged over it. */
HOST_ONLY(struct SceneGeometry;
          typedef Hit(*HostTraversal)(const void* scene, const struct SceneGeometry* g, Ray ray, int any_hit);)

/* SCENE_GEOMETRY_LIST's kind rows as the params.h entries they stand for. */
#define SCENE_GEOMETRY_KIND_FIELD_(KIND, name, Type, field, feature, bounded, what) \
  PARAM_FIELD_BUFFER_(const Type, field)
#define SCENE_GEOMETRY_KIND_PARAM_(KIND, name, Type, field, feature, bounded, what) PARAM_BUFFER_(const Type, field)
#define SCENE_GEOMETRY_KIND_NAME_(KIND, name, Type, field, feature, bounded, what) PARAM_NAME_(const Type, field)
#define SCENE_GEOMETRY_KIND_ASSIGN_(KIND, name, Type, field, feature, bounded, what) PARAM_ASSIGN_(const Type, field)

typedef struct SceneGeometry {
  SCENE_GEOMETRY_LIST(PARAM_FIELD_VALUE_, PARAM_FIELD_BUFFER_, SCENE_GEOMETRY_KIND_FIELD_)
  HOST_ONLY(HostTraversal traversal = nullptr; /* null: the BVH above */ const void* traversal_scene = nullptr;)
} SceneGeometry;

/* The kernel parameters that make a SceneGeometry (a parameter group of kernels/stages.h), and the arguments that
 * pass them on. */
#define SCENE_GEOMETRY_PARAMS \
  PARAMS_EXPAND_(SCENE_GEOMETRY_LIST(PARAM_VALUE_, PARAM_BUFFER_, SCENE_GEOMETRY_KIND_PARAM_))
#define SCENE_GEOMETRY_ARGS PARAMS_EXPAND_(SCENE_GEOMETRY_LIST(PARAM_NAME_, PARAM_NAME_, SCENE_GEOMETRY_KIND_NAME_))

INLINE SceneGeometry scene_geometry(SCENE_GEOMETRY_PARAMS) {
  SceneGeometry s;
  SCENE_GEOMETRY_LIST(PARAM_ASSIGN_, PARAM_ASSIGN_, SCENE_GEOMETRY_KIND_ASSIGN_)
  return s;
}

INLINE int ray_is_valid(float3 o, float3 d, float tmin, float tmax) {
  return isfinite3(o) && isfinite3(d) && dot(d, d) > 0.0f && tmin <= tmax && tmin == tmin;
}

/* A hit's primitive (Hit.prim) as the geometry names it. Where the geometry has the BVH's leaf copies (the device's
 * only copies of its triangles and spheres: LeafPrim), a triangle or a sphere is named by its copy, prim_ref(kind,
 * i) for leaf_prims[i], so that shading reads it without a table from the scene's index to the copy; every other
 * primitive, and every primitive of a geometry without them (the Embree path), by its reference. hit_ref gives the
 * reference, what hits report (the G-buffer, ray queries) and what ties are broken by. */
INLINE int hit_names_leaf(SceneGeometry g, uint prim) { return g.leaf_prims != 0 && leaf_holds_kind(prim_kind(prim)); }
INLINE uint hit_ref(SceneGeometry g, uint prim) {
  return hit_names_leaf(g, prim) ? leaf_prim_ref(&g.leaf_prims[prim_index(prim)]) : prim;
}
/* How a hit names the triangle or sphere of leaf copy lp (the inverse of hit_ref). */
INLINE uint leaf_prim_hit(SceneGeometry g, GLOBAL const LeafPrim* lp) {
  return prim_ref(prim_kind(leaf_prim_ref(lp)), (uint)(lp - g.leaf_prims));
}

/* Whether a hit at t on primitive ref replaces the closest so far, at tmax on primitive `prim` (Hit.prim; t <= tmax:
 * the tests report hits within [tmin, tmax]): nearer, or as near with a smaller reference (a miss has PRIM_NONE, the
 * largest). The closest's reference is read only for a tie. */
INLINE int hit_is_closer(SceneGeometry g, real t, uint ref, real tmax, uint prim) {
  return t < tmax || ref < hit_ref(g, prim);
}

/* The triangle of a hit, prim_index(Hit.prim): its copy in leaf order where the geometry has the BVH's (the device's
 * only copy, LeafTriangle), else the scene's own triangle of that index. */
INLINE Triangle triangle_at(SceneGeometry g, uint index) {
  if (!g.leaf_prims) return g.triangles[index];
  GLOBAL const LeafTriangle* c = &g.leaf_prims[index].triangle;
  TriangleOwner o = g.triangle_owners[as_uint(c->v0.w)];
  Triangle t;
  t.v0 = c->v0, t.v1 = c->v1, t.v2 = c->v2;
  t.material = o.material, t.object = o.object, t.shading = o.shading, t.attributes = as_uint(c->v1.w);
  return t;
}
INLINE GLOBAL const Sphere* sphere_at(SceneGeometry g, uint index) {
  return g.leaf_prims ? &g.leaf_prims[index].sphere : &g.spheres[index];
}

/* Where `found` (a hit at t, barycentrics u, v on primitive ref, which the hit names `prim`: hit_ref) is closer than
 * *hit (hit_is_closer), makes it *hit and *tmax; returns whether it did. */
INLINE int record_hit(SceneGeometry g, int found, uint ref, uint prim, real t, real u, real v, real* tmax, Hit* hit) {
  found = found && hit_is_closer(g, t, ref, *tmax, hit->prim);
  if (found) {
    *tmax = t;
    hit->t = (float)t;
    hit->prim = prim;
    hit->u = (float)u;
    hit->v = (float)v;
  }
  return found;
}

/* Tests one primitive, by its reference; on a hit inside [tmin, *tmax] that is closer (hit_is_closer) updates *tmax
 * and *hit. s: the ray's triangle_ray(d). A geometry with leaf copies reaches it only for the kinds a leaf does not
 * copy (intersect_leaf_prim): its triangle_at and sphere_at take a copy's index. */
INLINE int intersect_prim(SceneGeometry g, uint ref, real3 o, real3 d, TriangleRay s, real tmin, real* tmax, Hit* hit) {
  uint kind = prim_kind(ref), index = prim_index(ref);
  real t = 0, u = 0, v = 0;
  int found = 0;
  if (FEATURE(FEATURE_TRIANGLES) && kind == PRIM_TRIANGLE) {
    Triangle tri = triangle_at(g, index);
    found = ray_triangle_with(o, d, s, tmin, *tmax, to_real3(tri.v0), to_real3(tri.v1), to_real3(tri.v2), &t, &u, &v);
  } else if (FEATURE(FEATURE_SPHERES) && kind == PRIM_SPHERE) {
    float4 s = sphere_at(g, index)->center_radius;
    found = ray_sphere(o, d, tmin, *tmax, to_real3(s), (real)s.w, &t);
  } else if (FEATURE(FEATURE_SDF) && kind == PRIM_SDF) {
    SdfMarch m = sdf_march(g.sdf_nodes, &g.sdf_objects[index], real3_to_float3(o), real3_to_float3(d), (float)tmin,
                           (float)*tmax);
    sdf_count(g.sdf_counters, m);
    found = m.hit;
    t = (real)m.t;
  }
  return record_hit(g, found, ref, ref, t, u, v, tmax, hit);
}

/* intersect_prim for the primitive of a leaf: a triangle or a sphere from the leaf's own copy, which the hit names
 * (hit_ref). */
INLINE int intersect_leaf_prim(SceneGeometry g, GLOBAL const LeafPrim* lp, real3 o, real3 d, TriangleRay s, real tmin,
                               real* tmax, Hit* hit) {
  uint ref = leaf_prim_ref(lp);
  real t = 0, u = 0, v = 0;
  int found = 0;
  if (FEATURE(FEATURE_TRIANGLES) && prim_kind(ref) == PRIM_TRIANGLE) {
    GLOBAL const LeafTriangle* tri = &lp->triangle;
    found =
        ray_triangle_with(o, d, s, tmin, *tmax, to_real3(tri->v0), to_real3(tri->v1), to_real3(tri->v2), &t, &u, &v);
  } else if (FEATURE(FEATURE_SPHERES) && prim_kind(ref) == PRIM_SPHERE) {
    float4 c = lp->sphere.center_radius;
    found = ray_sphere(o, d, tmin, *tmax, to_real3(c), (real)c.w, &t);
  } else {
    return intersect_prim(g, ref, o, d, s, tmin, tmax, hit);
  }
  return record_hit(g, found, ref, leaf_prim_hit(g, lp), t, u, v, tmax, hit);
}

/* Tests the planes; on a closer hit inside [tmin, *tmax] (hit_is_closer) updates *tmax and *hit. Returns whether any
 * plane was hit. */
INLINE int intersect_planes(SceneGeometry g, real3 o, real3 d, real tmin, real* tmax, Hit* hit, int any_hit) {
  int found = 0;
  for (uint i = 0; FEATURE(FEATURE_PLANES) && i < g.num_planes; ++i) {
    real t;
    uint ref = prim_ref(PRIM_PLANE, i);
    if (ray_plane(o, d, tmin, *tmax, g.planes[i].normal_d, &t) && hit_is_closer(g, t, ref, *tmax, hit->prim)) {
      *tmax = t;
      hit->t = (float)t;
      hit->prim = ref;
      hit->u = hit->v = 0.0f;
      found = 1;
      if (any_hit) return 1;
    }
  }
  return found;
}

/* The reference of child c of n, a slot that holds one (types.h: BvhNode): an inner node's index, or a leaf. */
INLINE uint bvh_child(GLOBAL const BvhNode* n, int c) {
  uint b = n->child[c];
  if ((b & BVH_CHILD_LEAF) == 0u) return n->first_node + (b & BVH_CHILD_NODE_MASK);
  return BVH_LEAF | ((b >> BVH_CHILD_COUNT_SHIFT) & BVH_CHILD_COUNT_MASK) << BVH_COUNT_SHIFT |
         (n->first_prim + (b & BVH_CHILD_OFFSET_MASK));
}
INLINE uint bvh_leaf_first(uint ref) { return ref & BVH_FIRST_MASK; }
INLINE uint bvh_leaf_count(uint ref) { return ((ref >> BVH_COUNT_SHIFT) & 7u) + 1u; }
INLINE int bvh_is_leaf(uint ref) { return (ref & BVH_LEAF) != 0u; }

/* The step of a node's quantized planes on an axis (types.h: BvhNode): 2^(exponent - 127), a normal float. */
INLINE float bvh_step(GLOBAL const BvhNode* n, int axis) {
  return as_float(((n->exponents >> (8u * (uint)axis)) & 0xffu) << 23);
}
/* Child c's plane q on an axis as a float: origin + q * step, the product exact (BvhNode). */
INLINE float bvh_plane(GLOBAL const BvhNode* n, GLOBAL const ushort* q, int axis, int c) {
  return n->origin[axis] + (float)q[c] * bvh_step(n, axis);
}

/* realw: BVH_WIDTH lanes of real; load_realw(n, q, axis): the BVH_WIDTH planes of array q of node n, bvh_plane in
 * lanes (bvh_planes); splat_realw; and realw_entries, tnear where tnear <= tfar and the slot holds a child, else
 * +infinity. */
#ifdef __OPENCL_C_VERSION__
INLINE float8 bvh_planes(GLOBAL const BvhNode* n, GLOBAL const ushort* q, int axis) {
  return (float8)(n->origin[axis]) + convert_float8(vload8(0, q)) * (float8)(bvh_step(n, axis));
}
#ifdef RT_DOUBLE
typedef double8 realw;
#define load_realw(n, q, axis) convert_double8(bvh_planes(n, q, axis))
#define realw_mask_(m) convert_long8(m)
#else
typedef float8 realw;
#define load_realw(n, q, axis) bvh_planes(n, q, axis)
#define realw_mask_(m) (m)
#endif
#define splat_realw(x) ((realw)(x))
INLINE realw realw_entries(realw tnear, realw tfar, GLOBAL const uchar* child) {
  return select(splat_realw((real)RT_INFINITY), tnear,
                (tnear <= tfar) & realw_mask_(convert_int8(vload8(0, child)) != (int8)(BVH_CHILD_NONE)));
}
#define BVH_LANE_(e, c) ((e).s##c)
#else
typedef float8 realw;
inline float8 bvh_planes(const BvhNode* n, const ushort* q, int axis) {
  float8 r;
  for (int c = 0; c < BVH_WIDTH; ++c) r.s[c] = bvh_plane(n, q, axis, c);
  return r;
}
#define load_realw(n, q, axis) bvh_planes(n, q, axis)
#define splat_realw(x) splat8(x)
INLINE realw realw_entries(realw tnear, realw tfar, GLOBAL const uchar* child) {
  realw e;
  for (int c = 0; c < BVH_WIDTH; ++c)
    e.s[c] = tnear.s[c] <= tfar.s[c] && child[c] != BVH_CHILD_NONE ? tnear.s[c] : (real)RT_INFINITY;
  return e;
}
#define BVH_LANE_(e, c) ((e).s[c])
#endif

/* Entry distances of the ray into the child boxes, ray_box's slab test in realw lanes; a child whose box the ray
 * misses within [tmin, tmax] (or an empty slot) gets +infinity. */
INLINE realw bvh_child_entries(GLOBAL const BvhNode* n, real3 o, real3 inv_d, real tmin, real tmax) {
  realw t0x = (load_realw(n, n->lo_x, 0) - splat_realw(o.x)) * splat_realw(inv_d.x);
  realw t1x = (load_realw(n, n->hi_x, 0) - splat_realw(o.x)) * splat_realw(inv_d.x);
  realw t0y = (load_realw(n, n->lo_y, 1) - splat_realw(o.y)) * splat_realw(inv_d.y);
  realw t1y = (load_realw(n, n->hi_y, 1) - splat_realw(o.y)) * splat_realw(inv_d.y);
  realw t0z = (load_realw(n, n->lo_z, 2) - splat_realw(o.z)) * splat_realw(inv_d.z);
  realw t1z = (load_realw(n, n->hi_z, 2) - splat_realw(o.z)) * splat_realw(inv_d.z);
  realw tnear = fmax(fmax(fmin(t0x, t1x), fmin(t0y, t1y)), fmax(fmin(t0z, t1z), splat_realw(tmin)));
#ifdef RT_NAIVE_INTERSECT
  realw tfar = fmin(fmin(fmax(t0x, t1x), fmax(t0y, t1y)), fmax(t0z, t1z));
#else
  realw tfar = fmin(fmin(fmax(t0x, t1x), fmax(t0y, t1y)), fmax(t0z, t1z)) * splat_realw((real)1.0000003576f);
#endif
  return realw_entries(tnear, fmin(tfar, splat_realw(tmax)), n->child);
}

/* Pushes the children the ray enters, farthest first, so the nearest is popped next; in child order for any-hit
 * rays, which stop at any hit and gain nothing from the order. The entries go onto the stack in reverse child order
 * and the pushed run is then sorted in place (stable insertion sort, descending distance). */
INLINE int bvh_push_children(GLOBAL const BvhNode* n, realw e, uint* stack, real* dist, int top, int any_hit) {
  real inf = (real)RT_INFINITY;
  int base = top;
#define BVH_PUSH_(c)                                                                         \
  do {                                                                                       \
    if (BVH_LANE_(e, c) != inf) stack[top] = bvh_child(n, c), dist[top++] = BVH_LANE_(e, c); \
  } while (0)
  BVH_PUSH_(7);
  BVH_PUSH_(6);
  BVH_PUSH_(5);
  BVH_PUSH_(4);
  BVH_PUSH_(3);
  BVH_PUSH_(2);
  BVH_PUSH_(1);
  BVH_PUSH_(0);
#undef BVH_PUSH_
  if (any_hit) return top;
  for (int i = base + 1; i < top; ++i) {
    uint s = stack[i];
    real d = dist[i];
    int j = i;
    for (; j > base && dist[j - 1] < d; --j) stack[j] = stack[j - 1], dist[j] = dist[j - 1];
    stack[j] = s, dist[j] = d;
  }
  return top;
}

/* Traverses the subtree at reference `root` (an inner node or a leaf); on hits inside [tmin, *tmax] updates
 * *tmax and *hit. Returns 1 if any_hit and something was hit. */
INLINE int bvh_traverse(SceneGeometry g, uint root, real3 o, real3 d, real3 inv_d, real tmin, real* tmax, Hit* hit,
                        int any_hit) {
  TriangleRay s = triangle_ray(d);
  uint stack[BVH_STACK_SIZE];
  real dist[BVH_STACK_SIZE];
  int top = 0;
  stack[top] = root;
  dist[top++] = tmin;
  while (top > 0) {
    --top;
    if (dist[top] > *tmax) continue; /* entered beyond the closest hit so far */
    uint ref = stack[top];
    if (!bvh_is_leaf(ref)) {
      GLOBAL const BvhNode* n = &g.nodes[ref];
      top = bvh_push_children(n, bvh_child_entries(n, o, inv_d, tmin, *tmax), stack, dist, top, any_hit);
      continue;
    }
    uint first = bvh_leaf_first(ref), count = bvh_leaf_count(ref);
    for (uint i = 0; i < count; ++i)
      if (intersect_leaf_prim(g, &g.leaf_prims[first + i], o, d, s, tmin, tmax, hit) && any_hit) return 1;
  }
  return 0;
}

/* Traverses the BVH and the planes. any_hit: stop at the first hit (shadow rays). The hit names a triangle or a
 * sphere by its leaf copy (hit_ref). */
INLINE Hit intersect_bvh(SceneGeometry g, Ray ray, int any_hit) {
  Hit hit;
  hit.t = ray.dir.w;
  hit.prim = PRIM_NONE;
  hit.u = hit.v = 0.0f;
  if (!ray_is_valid(to_float3(ray.org), to_float3(ray.dir), ray.org.w, ray.dir.w)) return hit;
  real3 o = to_real3(ray.org), d = to_real3(ray.dir);
  /* Hits are reported in float: a hit beyond the largest float (a float64 build can find one) is a miss. */
  real tmin = ray.org.w, tmax = fmin((real)ray.dir.w, (real)FLT_MAX);
  if (intersect_planes(g, o, d, tmin, &tmax, &hit, any_hit) && any_hit) return hit;
  if (g.num_nodes != 0) bvh_traverse(g, 0, o, d, safe_inverse3(d), tmin, &tmax, &hit, any_hit);
  return hit;
}

/* The closest hit of a ray in the scene (any_hit: some hit, PRIM_NONE if there is none), as every stage traces:
 * the BVH, or on the host the traversal the geometry carries (SceneGeometry.traversal: Embree). */
INLINE Hit scene_intersect(SceneGeometry g, Ray ray, int any_hit) {
  HOST_ONLY(if (g.traversal) return g.traversal(g.traversal_scene, &g, ray, any_hit);)
  return intersect_bvh(g, ray, any_hit);
}

#endif /* RAYTREE_BVH_H */
