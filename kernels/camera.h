/* camera.h: the camera ray through a continuous image point, and where the camera samples of a pixel lie.
 * Pixel (0, 0) is the top-left; x grows right, y grows down; the one-sample ray of pixel (px, py) passes
 * through (px + 0.5, py + 0.5). */
#ifndef RAYTREE_CAMERA_H
#define RAYTREE_CAMERA_H

#include "random.h"
#include "types.h"

INLINE Ray camera_ray(Camera cam, float x, float y) {
  float3 d = normalize(to_float3(cam.corner) + x * to_float3(cam.du) + y * to_float3(cam.dv));
  Ray r;
  r.org = make_float4(cam.origin.x, cam.origin.y, cam.origin.z, 0.0f);
  r.dir = make_float4(d.x, d.y, d.z, RT_INFINITY);
  return r;
}

INLINE uint camera_spp(Camera cam) { return cam.spp > 0u ? cam.spp : 1u; }

/* Where sample s (0 <= s < spp, row by row over the grid) of pixel (x, y) lies within the pixel, in [0, 1)^2 (xy):
 * the centre of grid cell s (regular) or a random point of it (jittered). The reconstruction filter
 * (kernels/filter.h) finds the samples of neighbouring pixels again through it. */
INLINE float4 camera_sample_offset(Camera cam, uint x, uint y, uint s) {
  uint n = sample_grid_side(camera_spp(cam));
  uint pixel = y * cam.width + x;
  float jx = 0.5f, jy = 0.5f;
  if (cam.sampling == SAMPLING_JITTERED) {
    jx = random_float(pixel, s, RANDOM_CAMERA_X);
    jy = random_float(pixel, s, RANDOM_CAMERA_Y);
  }
  float inv = 1.0f / (float)n;
  return make_float4(((float)(s % n) + jx) * inv, ((float)(s / n) + jy) * inv, 0.0f, 0.0f);
}

/* The samples a render traces per pixel: the whole grid, or one sample of it in a progressive pass
 * (cam.sample_pass = s + 1). A pass traces sample s exactly as the whole render does (same ray, weight 1 / spp and
 * random keys), so the passes s = 0 .. spp - 1 of a box-filtered render sum to it. */
INLINE uint camera_traced_samples(Camera cam) { return cam.sample_pass > 0u ? 1u : camera_spp(cam); }

/* The grid index of the j-th traced sample of a pixel (0 <= j < camera_traced_samples). */
INLINE uint camera_traced_sample(Camera cam, uint j) { return cam.sample_pass > 0u ? cam.sample_pass - 1u : j; }

/* The camera ray of sample s of pixel (x, y), through camera_sample_offset. Every sample starts with the same
 * weight, 1 / spp: with the box filter the pixel is their sum. */
INLINE Ray camera_sample_ray(Camera cam, uint x, uint y, uint s) {
  float4 o = camera_sample_offset(cam, x, y, s);
  return camera_ray(cam, (float)x + o.x, (float)y + o.y);
}

/* The camera sample whose primary hit is its pixel's G-buffer: the centre cell of the n x n grid, row n / 2 and
 * column n / 2 (the pixel's centre for odd n; just below and right of it for even n). */
INLINE uint camera_gbuffer_sample(Camera cam) {
  uint n = sample_grid_side(camera_spp(cam));
  return (n / 2u) * n + n / 2u;
}

/* The spread of the ray cone (cone.h) of a camera ray through image point (x, y) whose sample stands for a square of
 * `footprint` pixels on a side: the angle that square subtends at the eye (times cam.cone, 0 for no cones). */
INLINE float camera_cone_spread(Camera cam, float x, float y, float footprint) {
  float3 d = to_float3(cam.corner) + x * to_float3(cam.du) + y * to_float3(cam.dv);
  return cam.cone * footprint * length(to_float3(cam.du)) / length(d);
}

/* The side of one grid sample's share of its pixel: 1 / n for an n x n grid. */
INLINE float camera_sample_footprint(Camera cam) { return 1.0f / (float)sample_grid_side(camera_spp(cam)); }

/* The path state of a camera sample: weight 1 / spp (the box filter), depth 0 (in air: ray_tree.h air_medium), a
 * cone of width 0 and the given spread (camera_cone_spread). */
INLINE PathState camera_sample_path(Camera cam, uint pixel, uint s, float spread) {
  PathState p;
  float w = 1.0f / (float)camera_spp(cam);
  p.weight = make_float4(w, w, w, spread);
  p.pixel = pixel;
  p.depth = 0;
  p.kind = RAY_CAMERA;
  p.cone_width = 0.0f;
  p.sample = s;
  return p;
}

/* The random-number key of the rays through image point p (adaptive supersampling): a hash of its position on the
 * lattice of 1/256 pixel (adaptive points lie on it: host/render/adaptive.h), so a point draws the same numbers in
 * every pass and every render that traces it, whatever its place in the pass. */
INLINE uint camera_point_key(float4 p) { return pcg_hash((uint)(p.x * 256.0f) + pcg_hash((uint)(p.y * 256.0f))); }

/* The path state of the camera ray through image point p (xy; z the side in pixels of the square it stands for),
 * the index-th of a point list (adaptive supersampling): its frame slot is that index (POINT_SAMPLE | index), its
 * random numbers are keyed on the point (camera_point_key). */
INLINE PathState camera_point_path(Camera cam, uint index, float4 p) {
  return camera_sample_path(cam, camera_point_key(p), POINT_SAMPLE | index, camera_cone_spread(cam, p.x, p.y, p.z));
}

/* The path state of camera sample s of pixel (x, y), whose ray is camera_sample_ray's. */
INLINE PathState camera_grid_path(Camera cam, uint x, uint y, uint s) {
  float4 o = camera_sample_offset(cam, x, y, s);
  float spread = camera_cone_spread(cam, (float)x + o.x, (float)y + o.y, camera_sample_footprint(cam));
  return camera_sample_path(cam, y * cam.width + x, s, spread);
}

/* Camera rays may go in CAMERA_TILE x CAMERA_TILE pixel tiles: bands of CAMERA_TILE rows top to bottom,
 * tiles left to right in a band, pixels row by row in a tile (tiles at the right and bottom edges are
 * narrower or shorter), so that PACKET_SIZE consecutive one-sample rays cover one tile (bvh_packet.h).
 * Returns the index (y * width + x) of the i-th pixel in that order. */
#define CAMERA_TILE 4u
INLINE uint tile_order_pixel(uint i, uint width, uint height) {
  uint band = i / (CAMERA_TILE * width), o = i % (CAMERA_TILE * width);
  uint bh = min(CAMERA_TILE, height - band * CAMERA_TILE);
  uint tx = o / (CAMERA_TILE * bh), k = o % (CAMERA_TILE * bh);
  uint tw = min(CAMERA_TILE, width - tx * CAMERA_TILE);
  return (band * CAMERA_TILE + k / tw) * width + tx * CAMERA_TILE + k % tw;
}

#endif /* RAYTREE_CAMERA_H */
