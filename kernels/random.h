/* random.h: deterministic random numbers for sampling, the same in the kernels and on the host. A number is
 * a pure function of (pixel, sample, purpose): no state, so any stage of either backend draws the same value
 * for the same key. The hash is the PCG hash (Jarkko & Olano, "Hash Functions for GPU Rendering", JCGT 2020),
 * chained over the three keys. */
#ifndef RAYTREE_RANDOM_H
#define RAYTREE_RANDOM_H

#include "compat.h"

/* What a number is for; light samples use RANDOM_LIGHT_BASE + 2 * (shadow slot) + dimension. */
#define RANDOM_CAMERA_X 0u
#define RANDOM_CAMERA_Y 1u
#define RANDOM_LIGHT_BASE 16u
#define RANDOM_GLOSSY_REFLECTION 8u /* the pattern of a hit's glossy reflection rays (ray_tree.h) */
#define RANDOM_GLOSSY_REFRACTION 9u /* and of its glossy refraction rays */

INLINE uint pcg_hash(uint v) {
  uint state = v * 747796405u + 2891336453u;
  uint word = ((state >> ((state >> 28u) + 4u)) ^ state) * 277803737u;
  return (word >> 22u) ^ word;
}

/* 32 random bits for the key. */
INLINE uint random_uint(uint pixel, uint sample, uint purpose) {
  return pcg_hash(purpose + pcg_hash(sample + pcg_hash(pixel)));
}

/* A uniform float in [0, 1) (24 random bits) for the key. */
INLINE float random_float(uint pixel, uint sample, uint purpose) {
  uint h = pcg_hash(purpose + pcg_hash(sample + pcg_hash(pixel)));
  return (float)(h >> 8) * (1.0f / 16777216.0f);
}

/* The side n of the n x n sample grid of n * n samples (camera samples, area-light samples). */
INLINE uint sample_grid_side(uint spp) {
  uint n = (uint)(sqrt((float)spp) + 0.5f);
  return n > 0u ? n : 1u;
}

/* Kensler's hashed permutation of [0, l) ("Correlated Multi-Jittered Sampling", Pixar 2013): element i of the
 * permutation with pattern p. Counter-based like the rest of this file. */
INLINE uint cmj_permute(uint i, uint l, uint p) {
  uint w = l - 1u;
  w |= w >> 1;
  w |= w >> 2;
  w |= w >> 4;
  w |= w >> 8;
  w |= w >> 16;
  do {
    i ^= p;
    i *= 0xe170893du;
    i ^= p >> 16;
    i ^= (i & w) >> 4;
    i ^= p >> 8;
    i *= 0x0929eb3fu;
    i ^= p >> 23;
    i ^= (i & w) >> 1;
    i *= 1u | p >> 27;
    i *= 0x6935fa69u;
    i ^= (i & w) >> 11;
    i *= 0x74dcb303u;
    i ^= (i & w) >> 2;
    i *= 0x9e501cc3u;
    i ^= (i & w) >> 2;
    i *= 0xc860a3dfu;
    i &= w;
    i ^= i >> 5;
  } while (i >= l);
  return (i + p) % l;
}

/* Sample s of n stratified points of the unit square with pattern p (correlated multi-jittered: one point in each
 * cell of an m x ceil(n / m) grid, m = floor(sqrt(n)), and in each of n strata of either axis), for any n >= 1. Into
 * u[0], u[1], each in [0, 1). */
INLINE void stratified_2d(uint s, uint n, uint p, float* u0, float* u1) {
  uint m = sample_grid_side(n);
  if (m * m > n) m -= 1u;
  uint k = (n + m - 1u) / m;
  s = cmj_permute(s, n, p * 0x51633e2du);
  uint sx = cmj_permute(s % m, m, p * 0x68bc21ebu), sy = cmj_permute(s / m, k, p * 0x02e5be93u);
  float jx = (float)(pcg_hash(s ^ (p * 0x967a889bu)) >> 8) * (1.0f / 16777216.0f);
  float jy = (float)(pcg_hash(s ^ (p * 0x368cc8b7u)) >> 8) * (1.0f / 16777216.0f);
  *u0 = fmin(((float)sx + ((float)sy + jx) / (float)k) / (float)m, 0.99999994f);
  *u1 = fmin(((float)s + jy) / (float)n, 0.99999994f);
}

#endif /* RAYTREE_RANDOM_H */
