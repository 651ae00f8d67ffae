/* bvh_packet.h: closest-hit and any-hit traversal of a packet of PACKET_SIZE coherent rays through the
 * "Bvh" layout, one ray per float16 lane (OpenCL C, float32 only: PoCL runs each work-item as scalar code,
 * so the SIMD has to be written out). The packet shares one stack whose entries carry the lanes that entered
 * the box: a child is visited when one of its lanes enters it, nearest entry first; a child entered beyond
 * every such lane's closest hit is skipped; any-hit packets stop when every lane has hit. A subtree that
 * fewer than PACKET_MIN_LANES lanes reach is traced by each of them alone (bvh.h: bvh_traverse), as
 * Embree's hybrid traversal does: packets pay only while their rays stay together.
 *
 * Every lane finds the closest hit intersect_bvh finds for its ray alone, distance and primitive (an exact tie goes to
 * the smaller reference, bvh.h: hit_is_closer, whatever the visiting order): the slab test is ray_box's and the
 * triangle test is ray_triangle's (watertight), operation for operation, in lanes. The watertight test permutes the
 * axes by each ray's dominant direction; the packet runs it once per permutation present among its live
 * lanes (almost always one), each lane taking the run of its own permutation. Other primitive kinds go lane
 * by lane through intersect_leaf_prim (intersect_prim, the one per-primitive dispatch, for kinds a leaf does not
 * copy). A node's children are first culled all at once by an interval slab test over the packet's bounds
 * (packet_children_entered), which rules out only children no lane enters. Rays that ray_is_valid refuses are
 * misses. */
#ifndef RAYTREE_BVH_PACKET_H
#define RAYTREE_BVH_PACKET_H

#include "bvh.h"

/* Packets exist in float32 kernels with the robust (watertight) triangle test only, and not in builds for a device
 * that traces single rays (-DRT_NO_PACKETS, the device profile's choice: smaller programs): RT_PACKETS says so. */
#if defined(__OPENCL_C_VERSION__) && !defined(RT_DOUBLE) && !defined(RT_NAIVE_INTERSECT) && !defined(RT_NO_PACKETS)
#define RT_PACKETS 1

/* The packet's rays in lanes, and the lanes' answers so far. */
typedef struct Packet {
  float16 ox, oy, oz, dx, dy, dz;
  float16 ix, iy, iz; /* safe_inverse of the direction */
  float16 tmin, tmax; /* tmax: the closest hit so far */
  float16 sx, sy, sz; /* ray_triangle's shear constants, in the lane's own axis permutation */
  int16 key;          /* the lane's permutation: 2 kz + (direction along kz < 0) */
  int16 live;         /* -1: a valid ray that (any-hit) has not hit yet */
  uint keys;          /* bit k set: some live lane has permutation k */
  float16 t, u, v;    /* the hit reported so far */
  uint16 prim;
  /* Over the live lanes at load: the smallest and largest origin and inverse direction per axis, and the smallest
   * tmin, the intervals packet_children_entered tests a node's boxes with. */
  float3 o_lo, o_hi, i_lo, i_hi;
  float tmin_lo;
} Packet;

INLINE float16 lanes_f(const float* a) { return vload16(0, a); }

/* The smallest of v's lanes, and the largest. */
INLINE float hmin16(float16 v) {
  float8 a = fmin(v.lo, v.hi);
  float4 b = fmin(a.lo, a.hi);
  float2 c = fmin(b.lo, b.hi);
  return fmin(c.x, c.y);
}
INLINE float hmax16(float16 v) {
  float8 a = fmax(v.lo, v.hi);
  float4 b = fmax(a.lo, a.hi);
  float2 c = fmax(b.lo, b.hi);
  return fmax(c.x, c.y);
}

#define LANE_BITS (uint16)(1u, 2u, 4u, 8u, 16u, 32u, 64u, 128u, 256u, 512u, 1024u, 2048u, 4096u, 8192u, 16384u, 32768u)

/* A lane mask (-1 / 0 per lane) as bits, lane k at bit k, and back. */
INLINE uint mask_bits(int16 m) {
  uint16 b = as_uint16(m) & LANE_BITS;
  uint8 a = b.lo | b.hi;
  uint4 c = a.lo | a.hi;
  uint2 e = c.lo | c.hi;
  return e.x | e.y;
}
INLINE int16 bits_mask(uint bits) { return as_int16(((uint16)(bits)&LANE_BITS) != (uint16)(0u)); }

/* Field f of the rays a[0 .. 15], in lanes. */
#define PACKET_LANES_(a, f)                                                                                            \
  (float16)(a[0].f, a[1].f, a[2].f, a[3].f, a[4].f, a[5].f, a[6].f, a[7].f, a[8].f, a[9].f, a[10].f, a[11].f, a[12].f, \
            a[13].f, a[14].f, a[15].f)

/* safe_inverse (intersect.h) in lanes. */
INLINE float16 safe_inverse16(float16 x) {
  float16 tiny = (float16)(1e-20f);
  x = select(x, select(tiny, -tiny, signbit(x)), fabs(x) < tiny);
  return (float16)(1.0f) / x;
}

/* intersect_planes (bvh.h) for every live lane at once: ray_plane's operations (plane_dot) in lanes; an any-hit lane
 * that hits a plane is done. */
INLINE void packet_planes(SceneGeometry g, Packet* p, int any_hit) {
  for (uint i = 0; FEATURE(FEATURE_PLANES) && i < g.num_planes; ++i) {
    float4 nd = g.planes[i].normal_d;
    float16 nx = (float16)(nd.x), ny = (float16)(nd.y), nz = (float16)(nd.z);
    float16 denom = nx * p->dx + ny * p->dy + nz * p->dz;
    float16 t = ((float16)(nd.w) - (nx * p->ox + ny * p->oy + nz * p->oz)) / denom;
    uint16 ref = (uint16)(prim_ref(PRIM_PLANE, i));
    int16 hit = p->live & (denom != (float16)(0.0f)) & (t >= p->tmin) & (t <= p->tmax) &
                ((t < p->tmax) | (ref < p->prim)); /* hit_is_closer: before any leaf, prim is a reference */
    p->tmax = select(p->tmax, t, hit);
    p->t = select(p->t, t, hit);
    p->u = select(p->u, (float16)(0.0f), hit);
    p->v = select(p->v, (float16)(0.0f), hit);
    p->prim = select(p->prim, ref, hit);
    if (any_hit) p->live &= ~hit;
  }
}

#define PACKET_LANE_INDEX (int16)(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15)

/* Loads rays[0, n) into lanes (lanes from n on are dead) and tests the planes (packet_planes), all in lanes, with
 * the operations of the single-ray code: ray_is_valid (a sum of squares is zero exactly where each square rounds to
 * zero, with or without fused multiply-adds), safe_inverse, triangle_ray's permutation and shear. */
INLINE Packet packet_load(SceneGeometry g, const Ray* rays, uint n, int any_hit) {
  Ray r[PACKET_SIZE];
  for (uint k = 0; k < PACKET_SIZE; ++k) r[k] = rays[k < n ? k : 0];
  float16 ox = PACKET_LANES_(r, org.x), oy = PACKET_LANES_(r, org.y), oz = PACKET_LANES_(r, org.z);
  float16 dx = PACKET_LANES_(r, dir.x), dy = PACKET_LANES_(r, dir.y), dz = PACKET_LANES_(r, dir.z);
  float16 tmin = PACKET_LANES_(r, org.w), tmax = PACKET_LANES_(r, dir.w);
  int16 in = (PACKET_LANE_INDEX < (int16)((int)n)) & isfinite(ox) & isfinite(oy) & isfinite(oz) & isfinite(dx) &
             isfinite(dy) & isfinite(dz) & (dx * dx + dy * dy + dz * dz > (float16)(0.0f)) & (tmin <= tmax) &
             (tmin == tmin);
  Packet p;
  p.live = in;
  p.ox = select((float16)(0.0f), ox, in), p.oy = select((float16)(0.0f), oy, in);
  p.oz = select((float16)(0.0f), oz, in);
  p.dx = select((float16)(1.0f), dx, in), p.dy = select((float16)(1.0f), dy, in);
  p.dz = select((float16)(1.0f), dz, in);
  p.tmin = select((float16)(INFINITY), tmin, in);
  p.tmax = select((float16)(-INFINITY), fmin(tmax, (float16)(FLT_MAX)), in);
  p.t = tmax;
  p.u = p.v = (float16)(0.0f);
  p.prim = (uint16)(PRIM_NONE);
  packet_planes(g, &p, any_hit);
  p.ix = safe_inverse16(p.dx), p.iy = safe_inverse16(p.dy), p.iz = safe_inverse16(p.dz);
  /* triangle_ray: kz the dominant axis, (kx, ky) the next two, swapped where d[kz] < 0 */
  float16 ax = fabs(p.dx), ay = fabs(p.dy), az = fabs(p.dz);
  int16 kz = select(select((int16)(2), (int16)(1), ay > az), select((int16)(2), (int16)(0), ax > az), ax > ay);
  int16 z0 = kz == (int16)(0), z1 = kz == (int16)(1);
  float16 dkz = select(select(p.dz, p.dy, z1), p.dx, z0);
  float16 dkx = select(select(p.dx, p.dz, z1), p.dy, z0), dky = select(select(p.dy, p.dx, z1), p.dz, z0);
  int16 flip = dkz < (float16)(0.0f);
  p.sx = select(dkx, dky, flip) / dkz;
  p.sy = select(dky, dkx, flip) / dkz;
  p.sz = (float16)(1.0f) / dkz;
  p.key = 2 * kz - (p.sz < (float16)(0.0f)); /* a comparison's true is -1 */
  p.keys = 0u;
  for (int key = 0; key < 6; ++key)
    if (any(p.live & (p.key == (int16)(key)))) p.keys |= 1u << key;
  float16 inf = (float16)(INFINITY);
  p.o_lo =
      (float3)(hmin16(select(inf, p.ox, p.live)), hmin16(select(inf, p.oy, p.live)), hmin16(select(inf, p.oz, p.live)));
  p.o_hi = (float3)(hmax16(select(-inf, p.ox, p.live)), hmax16(select(-inf, p.oy, p.live)),
                    hmax16(select(-inf, p.oz, p.live)));
  p.i_lo =
      (float3)(hmin16(select(inf, p.ix, p.live)), hmin16(select(inf, p.iy, p.live)), hmin16(select(inf, p.iz, p.live)));
  p.i_hi = (float3)(hmax16(select(-inf, p.ix, p.live)), hmax16(select(-inf, p.iy, p.live)),
                    hmax16(select(-inf, p.iz, p.live)));
  p.tmin_lo = hmin16(select(inf, p.tmin, p.live));
  return p;
}

INLINE void packet_store(const Packet* p, uint n, Hit* hits) {
  float t[PACKET_SIZE], u[PACKET_SIZE], v[PACKET_SIZE];
  uint prim[PACKET_SIZE];
  vstore16(p->t, 0, t);
  vstore16(p->u, 0, u);
  vstore16(p->v, 0, v);
  vstore16(p->prim, 0, prim);
  for (uint k = 0; k < n; ++k) {
    hits[k].t = t[k];
    hits[k].prim = prim[k];
    hits[k].u = u[k];
    hits[k].v = v[k];
  }
}

/* ray_box in lanes: the lanes that enter [lo, hi] within [tmin, tmax], and their entry distances. */
INLINE int16 packet_box(const Packet* p, float3 lo, float3 hi, float16* entry) {
  float16 t0x = ((float16)(lo.x) - p->ox) * p->ix, t1x = ((float16)(hi.x) - p->ox) * p->ix;
  float16 t0y = ((float16)(lo.y) - p->oy) * p->iy, t1y = ((float16)(hi.y) - p->oy) * p->iy;
  float16 t0z = ((float16)(lo.z) - p->oz) * p->iz, t1z = ((float16)(hi.z) - p->oz) * p->iz;
  float16 tnear = fmax(fmax(fmin(t0x, t1x), fmin(t0y, t1y)), fmax(fmin(t0z, t1z), p->tmin));
  float16 tfar = fmin(fmin(fmax(t0x, t1x), fmax(t0y, t1y)), fmax(t0z, t1z)) * (float16)(1.0000003576f);
  tfar = fmin(tfar, p->tmax);
  *entry = tnear;
  return (tnear <= tfar) & p->live;
}

/* plane_crossing (intersect.h) in lanes, operation for operation: the lanes whose crossing is certainly behind the
 * origin, those where it is certainly in front, and its t there (*t). */
INLINE void packet_plane_crossing(const Packet* p, float3 p0, float3 p1, float3 p2, int16* behind, int16* front,
                                  float16* t) {
  float16 ax = (float16)(p0.x) - p->ox, ay = (float16)(p0.y) - p->oy, az = (float16)(p0.z) - p->oz;
  float16 bx = (float16)(p1.x) - p->ox, by = (float16)(p1.y) - p->oy, bz = (float16)(p1.z) - p->oz;
  float16 cx = (float16)(p2.x) - p->ox, cy = (float16)(p2.y) - p->oy, cz = (float16)(p2.z) - p->oz;
  float16 side = TRIPLE_PRODUCT(ax, ay, az, bx, by, bz, cx, cy, cz);
  int16 certain = fabs(side) > TRIPLE_PRODUCT_BOUND(fabs(ax), fabs(ay), fabs(az), fabs(bx), fabs(by), fabs(bz),
                                                    fabs(cx), fabs(cy), fabs(cz));
  *behind = *front = (int16)(0);
  *t = (float16)(0.0f);
  if (!any(certain)) return;
  float3 e1 = p1 - p0, e2 = p2 - p0, f1 = fabs(e1), f2 = fabs(e2);
  float16 facing = TRIPLE_PRODUCT(p->dx, p->dy, p->dz, e1.x, e1.y, e1.z, e2.x, e2.y, e2.z);
  certain &=
      fabs(facing) > TRIPLE_PRODUCT_BOUND(fabs(p->dx), fabs(p->dy), fabs(p->dz), f1.x, f1.y, f1.z, f2.x, f2.y, f2.z);
  float16 zero = (float16)(0.0f);
  int16 opposite = (side < zero) ^ (facing < zero);
  *behind = certain & opposite;
  *front = certain & ~opposite;
  *t = side / facing;
}

INLINE float16 pick_axis(int k, float16 x, float16 y, float16 z) { return k == 0 ? x : (k == 1 ? y : z); }

/* ray_triangle_with in the lanes `mask`, all of permutation `key` (triangle_ray's kz, and whether it swapped kx
 * and ky: d[kz] < 0); returns the lanes it hits within [tmin, tmax]. */
INLINE int16 packet_triangle_axes(Packet* p, int16 mask, int key, float3 p0, float3 p1, float3 p2, float16* u,
                                  float16* v, float16* t) {
  int kz = key >> 1, kx = (kz + 1) % 3, ky = (kx + 1) % 3;
  if (key & 1) {
    int tmp = kx;
    kx = ky;
    ky = tmp;
  }
  float16 okx = pick_axis(kx, p->ox, p->oy, p->oz), oky = pick_axis(ky, p->ox, p->oy, p->oz);
  float16 okz = pick_axis(kz, p->ox, p->oy, p->oz);
  float16 akx = (float16)(comp3(p0, kx)) - okx, aky = (float16)(comp3(p0, ky)) - oky,
          akz = (float16)(comp3(p0, kz)) - okz;
  float16 bkx = (float16)(comp3(p1, kx)) - okx, bky = (float16)(comp3(p1, ky)) - oky,
          bkz = (float16)(comp3(p1, kz)) - okz;
  float16 ckx = (float16)(comp3(p2, kx)) - okx, cky = (float16)(comp3(p2, ky)) - oky,
          ckz = (float16)(comp3(p2, kz)) - okz;
  float16 ax = akx - p->sx * akz, ay = aky - p->sy * akz;
  float16 bx = bkx - p->sx * bkz, by = bky - p->sy * bkz;
  float16 cx = ckx - p->sx * ckz, cy = cky - p->sy * ckz;
  float16 e0 = cx * by - cy * bx, e1 = ax * cy - ay * cx, e2 = bx * ay - by * ax;
  float16 zero = (float16)(0.0f);
  int16 outside = ((e0 < zero) | (e1 < zero) | (e2 < zero)) & ((e0 > zero) | (e1 > zero) | (e2 > zero));
  float16 det = e0 + e1 + e2;
  mask &= ~outside & (det != zero) & (det == det);
  if (!any(mask)) return mask;
  float16 tz = e0 * p->sz * akz + e1 * p->sz * bkz + e2 * p->sz * ckz;
  float16 inv = (float16)(1.0f) / det;
  *t = tz * inv;
  *u = e1 * inv;
  *v = e2 * inv;
  mask &= *t <= p->tmax;
  if (!any(mask)) return mask;
  /* As ray_triangle_with: plane_crossing decides about 0 where t is within TRIANGLE_T_ERROR of it. */
  float16 max_x = fmax(fmax(fabs(ax), fabs(bx)), fabs(cx)), max_y = fmax(fmax(fabs(ay), fabs(by)), fabs(cy));
  float16 max_z = fabs(p->sz) * fmax(fmax(fabs(akz), fabs(bkz)), fabs(ckz));
  float16 max_e = fmax(fmax(fabs(e0), fabs(e1)), fabs(e2));
  int16 before = *t < p->tmin, near_zero = mask & (fabs(*t) <= TRIANGLE_T_ERROR(max_x, max_y, max_z, max_e, inv));
  if (!any(near_zero)) return mask & ~before;
  int16 behind, front;
  float16 tp;
  packet_plane_crossing(p, p0, p1, p2, &behind, &front, &tp);
  behind &= near_zero, front &= near_zero;
  int16 rescued = mask & before & (p->tmin <= zero) & front & (tp <= p->tmax);
  *t = select(*t, fmax(tp, p->tmin), rescued);
  return (mask & ~before & ~((p->tmin >= zero) & behind)) | rescued;
}

/* hit_ref (bvh.h) of each lane's primitive so far. */
INLINE uint16 packet_hit_refs(SceneGeometry g, uint16 prim) {
  uint r[PACKET_SIZE];
  vstore16(prim, 0, r);
  for (int k = 0; k < PACKET_SIZE; ++k) r[k] = hit_ref(g, r[k]);
  return vload16(0, r);
}

/* ray_triangle_with for the lanes `lanes`, against the leaf copy `copy` (Hit.prim: bvh.h hit_ref) of triangle ref. */
INLINE int16 packet_triangle(SceneGeometry g, Packet* p, int16 lanes, uint ref, uint copy,
                             GLOBAL const LeafTriangle* tri) {
  float3 p0 = tri->v0.xyz, p1 = tri->v1.xyz, p2 = tri->v2.xyz;
  int16 found = (int16)(0);
  for (uint keys = p->keys; keys != 0u; keys &= keys - 1u) {
    int key = (int)(31 - clz(keys & (0u - keys))); /* the lowest set bit */
    float16 u, v, t;
    int16 m = packet_triangle_axes(p, lanes & (p->key == (int16)(key)), key, p0, p1, p2, &u, &v, &t);
    int16 tie = m & (t == p->tmax); /* bvh.h: hit_is_closer, the closest's reference read only for a tie */
    if (any(tie)) m &= (t < p->tmax) | ((uint16)(ref) < packet_hit_refs(g, p->prim));
    if (!any(m)) continue;
    p->tmax = select(p->tmax, t, m);
    p->t = select(p->t, t, m);
    p->u = select(p->u, u, m);
    p->v = select(p->v, v, m);
    p->prim = select(p->prim, (uint16)(copy), m);
    found |= m;
  }
  return found;
}

/* intersect_leaf_prim for each of the lanes, one by one (a sphere from its leaf entry, as a single ray reads it). */
INLINE int16 packet_prim_by_lane(SceneGeometry g, Packet* p, int16 lanes, GLOBAL const LeafPrim* lp) {
  float f[12][PACKET_SIZE];
  float16 v[12] = {p->ox, p->oy, p->oz, p->dx, p->dy, p->dz, p->tmin, p->tmax, p->t, p->u, p->v, p->t};
  for (int c = 0; c < 12; ++c) vstore16(v[c], 0, f[c]);
  int live[PACKET_SIZE], found[PACKET_SIZE];
  uint prim[PACKET_SIZE];
  vstore16(lanes, 0, live);
  vstore16(p->prim, 0, prim);
  for (int k = 0; k < PACKET_SIZE; ++k) {
    found[k] = 0;
    if (!live[k]) continue;
    Hit h;
    h.t = f[8][k], h.prim = prim[k], h.u = f[9][k], h.v = f[10][k];
    float tmax = f[7][k];
    float3 d = (float3)(f[3][k], f[4][k], f[5][k]);
    if (!intersect_leaf_prim(g, lp, (float3)(f[0][k], f[1][k], f[2][k]), d, triangle_ray(d), f[6][k], &tmax, &h))
      continue;
    found[k] = -1;
    f[7][k] = tmax, f[8][k] = h.t, f[9][k] = h.u, f[10][k] = h.v, prim[k] = h.prim;
  }
  p->tmax = lanes_f(f[7]), p->t = lanes_f(f[8]), p->u = lanes_f(f[9]), p->v = lanes_f(f[10]);
  p->prim = vload16(0, prim);
  return vload16(0, found);
}

/* The packet form of intersect_leaf_prim, for the lanes `lanes`: triangles in lanes, any other kind lane by lane. */
INLINE int16 intersect_prim_packet(SceneGeometry g, Packet* p, int16 lanes, GLOBAL const LeafPrim* lp) {
  uint ref = leaf_prim_ref(lp);
  if (FEATURE(FEATURE_TRIANGLES) && prim_kind(ref) == PRIM_TRIANGLE)
    return packet_triangle(g, p, lanes, ref, leaf_prim_hit(g, lp), &lp->triangle);
  return packet_prim_by_lane(g, p, lanes, lp);
}

/* A node's child boxes, dequantized once per node (bvh.h: bvh_planes) for the float8 cull and each child's test. */
typedef struct PacketBoxes {
  float8 lo_x, lo_y, lo_z, hi_x, hi_y, hi_z;
} PacketBoxes;

INLINE PacketBoxes packet_boxes(GLOBAL const BvhNode* n) {
  PacketBoxes b;
  b.lo_x = bvh_planes(n, n->lo_x, 0), b.lo_y = bvh_planes(n, n->lo_y, 1), b.lo_z = bvh_planes(n, n->lo_z, 2);
  b.hi_x = bvh_planes(n, n->hi_x, 0), b.hi_y = bvh_planes(n, n->hi_y, 1), b.hi_z = bvh_planes(n, n->hi_z, 2);
  return b;
}

/* The interval [lo, hi] of (b - o) * inv over o in [o_lo, o_hi] and inv in [i_lo, i_hi], as floats: the extremes of
 * a product lie at the corners, and rounding is monotonic, so every lane's own rounded (b - o) * inv lies inside. */
INLINE void slab_interval(float8 b, float o_lo, float o_hi, float i_lo, float i_hi, float8* lo, float8* hi) {
  float8 a0 = b - (float8)(o_hi), a1 = b - (float8)(o_lo);
  float8 p00 = a0 * (float8)(i_lo), p01 = a0 * (float8)(i_hi), p10 = a1 * (float8)(i_lo), p11 = a1 * (float8)(i_hi);
  *lo = fmin(fmin(p00, p01), fmin(p10, p11));
  *hi = fmax(fmax(p00, p01), fmax(p10, p11));
}

/* The children of n that some lane of the packet may enter, as a lane mask: the slab test of packet_box run on the
 * packet's intervals (Packet: o_lo ...), lower bounds for the entry and upper bounds for the exit, every operation
 * monotonic, so a child it rules out is one that packet_box would find no lane entering. tmax_hi: the largest tmax
 * among the lanes. One float8 pass over all eight boxes, where packet_box takes one float16 pass per box. */
INLINE int8 packet_children_entered(const Packet* p, const PacketBoxes* b, GLOBAL const BvhNode* n, float tmax_hi) {
  float8 t0x_lo, t0x_hi, t1x_lo, t1x_hi, t0y_lo, t0y_hi, t1y_lo, t1y_hi, t0z_lo, t0z_hi, t1z_lo, t1z_hi;
  slab_interval(b->lo_x, p->o_lo.x, p->o_hi.x, p->i_lo.x, p->i_hi.x, &t0x_lo, &t0x_hi);
  slab_interval(b->hi_x, p->o_lo.x, p->o_hi.x, p->i_lo.x, p->i_hi.x, &t1x_lo, &t1x_hi);
  slab_interval(b->lo_y, p->o_lo.y, p->o_hi.y, p->i_lo.y, p->i_hi.y, &t0y_lo, &t0y_hi);
  slab_interval(b->hi_y, p->o_lo.y, p->o_hi.y, p->i_lo.y, p->i_hi.y, &t1y_lo, &t1y_hi);
  slab_interval(b->lo_z, p->o_lo.z, p->o_hi.z, p->i_lo.z, p->i_hi.z, &t0z_lo, &t0z_hi);
  slab_interval(b->hi_z, p->o_lo.z, p->o_hi.z, p->i_lo.z, p->i_hi.z, &t1z_lo, &t1z_hi);
  float8 tnear_lo =
      fmax(fmax(fmin(t0x_lo, t1x_lo), fmin(t0y_lo, t1y_lo)), fmax(fmin(t0z_lo, t1z_lo), (float8)(p->tmin_lo)));
  float8 tfar_hi =
      fmin(fmin(fmax(t0x_hi, t1x_hi), fmax(t0y_hi, t1y_hi)), fmax(t0z_hi, t1z_hi)) * (float8)(1.0000003576f);
  tfar_hi = fmin(tfar_hi, (float8)(tmax_hi));
  return (tnear_lo <= tfar_hi) & (convert_int8(vload8(0, n->child)) != (int8)(BVH_CHILD_NONE));
}

/* Pushes the children that some of the lanes `lanes` enter, with those lanes, farthest (by the earliest
 * entry of a lane) first; in child order for any-hit rays, which stop at any hit. */
INLINE int packet_push_children(const Packet* p, int16 lanes, GLOBAL const BvhNode* n, float tmax_hi, uint* stack,
                                float* dist, uint* bits, int top, int any_hit) {
  float t[BVH_WIDTH];
  uint b[BVH_WIDTH];
  int order[BVH_WIDTH], hits = 0;
  int entered[BVH_WIDTH];
  PacketBoxes boxes = packet_boxes(n);
  float lo[3][BVH_WIDTH], hi[3][BVH_WIDTH];
  vstore8(boxes.lo_x, 0, lo[0]), vstore8(boxes.lo_y, 0, lo[1]), vstore8(boxes.lo_z, 0, lo[2]);
  vstore8(boxes.hi_x, 0, hi[0]), vstore8(boxes.hi_y, 0, hi[1]), vstore8(boxes.hi_z, 0, hi[2]);
  vstore8(packet_children_entered(p, &boxes, n, tmax_hi), 0, entered);
  for (int c = 0; c < BVH_WIDTH; ++c) {
    if (!entered[c]) continue;
    float16 entry;
    float3 box_lo = (float3)(lo[0][c], lo[1][c], lo[2][c]), box_hi = (float3)(hi[0][c], hi[1][c], hi[2][c]);
    int16 m = packet_box(p, box_lo, box_hi, &entry) & lanes;
    if (!any(m)) continue;
    t[c] = hmin16(select((float16)(INFINITY), entry, m));
    b[c] = mask_bits(m);
    int j = hits++;
    for (; !any_hit && j > 0 && t[order[j - 1]] < t[c]; --j) order[j] = order[j - 1]; /* descending */
    order[j] = c;
  }
  for (int i = 0; i < hits; ++i) {
    stack[top] = bvh_child(n, order[i]);
    dist[top] = t[order[i]];
    bits[top++] = b[order[i]];
  }
  return top;
}

/* The subtree at `ref` for each lane of `bits` alone (bvh_traverse): cheaper than the packet once few lanes
 * are left in it. Returns the lanes that hit something (any-hit). */
INLINE int16 packet_lanes_alone(SceneGeometry g, Packet* p, uint ref, uint bits, int any_hit) {
  float f[14][PACKET_SIZE];
  float16 v[14] = {p->ox, p->oy, p->oz, p->dx, p->dy, p->dz, p->ix, p->iy, p->iz, p->tmin, p->tmax, p->t, p->u, p->v};
  for (int c = 0; c < 14; ++c) vstore16(v[c], 0, f[c]);
  uint prim[PACKET_SIZE];
  vstore16(p->prim, 0, prim);
  uint found = 0u;
  for (; bits != 0u; bits &= bits - 1u) {
    int k = (int)(31 - clz(bits & (0u - bits)));
    Hit h;
    h.t = f[11][k], h.prim = prim[k], h.u = f[12][k], h.v = f[13][k];
    float tmax = f[10][k];
    if (bvh_traverse(g, ref, (float3)(f[0][k], f[1][k], f[2][k]), (float3)(f[3][k], f[4][k], f[5][k]),
                     (float3)(f[6][k], f[7][k], f[8][k]), f[9][k], &tmax, &h, any_hit))
      found |= 1u << k;
    f[10][k] = tmax, f[11][k] = h.t, f[12][k] = h.u, f[13][k] = h.v, prim[k] = h.prim;
  }
  p->tmax = lanes_f(f[10]), p->t = lanes_f(f[11]), p->u = lanes_f(f[12]), p->v = lanes_f(f[13]);
  p->prim = vload16(0, prim);
  return bits_mask(found);
}

/* Below this many lanes in a subtree, they go on alone (incoherent rays, or geometry finer than their spacing). */
#define PACKET_MIN_LANES 8

/* Traces rays[0, n) (n <= PACKET_SIZE) into hits[0, n), as intersect_bvh would one by one. */
INLINE void intersect_bvh_packet(SceneGeometry g, const Ray* rays, uint n, int any_hit, Hit* hits) {
  Packet p = packet_load(g, rays, n, any_hit);
  uint stack[BVH_STACK_SIZE], bits[BVH_STACK_SIZE];
  float dist[BVH_STACK_SIZE];
  int top = 0;
  if (g.num_nodes != 0 && any(p.live)) {
    stack[top] = 0;
    dist[top] = -INFINITY;
    bits[top++] = mask_bits(p.live);
  }
  while (top > 0) {
    --top;
    int16 lanes = bits_mask(bits[top]) & p.live;
    float tmax_hi = hmax16(select((float16)(-INFINITY), p.tmax, lanes));
    if (!any(lanes) || dist[top] > tmax_hi) continue;
    uint ref = stack[top], lane_bits = mask_bits(lanes);
    int16 found;
    if (popcount(lane_bits) < PACKET_MIN_LANES) {
      found = packet_lanes_alone(g, &p, ref, lane_bits, any_hit);
    } else if (!bvh_is_leaf(ref)) {
      top = packet_push_children(&p, lanes, &g.nodes[ref], tmax_hi, stack, dist, bits, top, any_hit);
      continue;
    } else {
      uint first = bvh_leaf_first(ref), count = bvh_leaf_count(ref);
      found = (int16)(0);
      for (uint i = 0; i < count; ++i)
        found |= intersect_prim_packet(g, &p, any_hit ? lanes & ~found : lanes, &g.leaf_prims[first + i]);
    }
    if (any_hit) {
      p.live &= ~found;
      if (!any(p.live)) break;
    }
  }
  packet_store(&p, n, hits);
}

/* A packet kernel's work-item: the rays rays[base, base + PACKET_SIZE) that lie below count, traced as one packet,
 * their hits into hits[base, ...), naming their primitives by reference where `refs` (bvh.h: hit_ref; ray queries).
 * (The caller offsets rays to its queue's range.) */
INLINE void intersect_packet_item(SceneGeometry g, GLOBAL const Ray* rays, GLOBAL Hit* hits, uint base, uint count,
                                  int any_hit, int refs) {
  if (base >= count) return;
  uint n = min((uint)PACKET_SIZE, count - base);
  Ray r[PACKET_SIZE];
  Hit h[PACKET_SIZE];
  for (uint k = 0; k < n; ++k) r[k] = rays[base + k];
  intersect_bvh_packet(g, r, n, any_hit, h);
  for (uint k = 0; k < n; ++k) {
    if (refs) h[k].prim = hit_ref(g, h[k].prim);
    hits[base + k] = h[k];
  }
}

#endif /* RT_PACKETS */
#endif /* RAYTREE_BVH_PACKET_H */
