/* compact_rays: order-preserving compaction of the child slots of a wave (live slots: tmax >= 0) into the
 * next depth's ray queue, by a prefix sum on the device. The host reads back only the total. Each item of the wave
 * has child_slots slots, of which shade_surface counted child_counts[item] live: the counts are scanned instead of
 * the slots, and the slots of an item without children (a miss, a matte surface) are never read, nor written.
 *   count_tiles:      live slots per tile of SCAN_TILE items
 *   scan_tile_counts: one work-group turns the tile counts into exclusive offsets and writes the total
 *   scatter_rays:     each live slot goes to its tile's offset plus its rank within the tile, in item and slot order
 *                     (its ray, path state and, with FEATURE_REFRACTION, its medium stack)
 * Every kernel runs with work-groups of SCAN_GROUP items (stages.h: LAUNCH_TILES, LAUNCH_GROUP). */
#include "stages.h"
#include "types.h"

/* Exclusive prefix sum of v over the work-group (Hillis-Steele in local memory); *total gets the sum. */
INLINE uint group_exclusive_scan(__local uint* s, uint lid, uint v, uint* total) {
  s[lid] = v;
  barrier(CLK_LOCAL_MEM_FENCE);
  for (uint off = 1; off < SCAN_GROUP; off <<= 1) {
    uint t = lid >= off ? s[lid - off] : 0u;
    barrier(CLK_LOCAL_MEM_FENCE);
    s[lid] += t;
    barrier(CLK_LOCAL_MEM_FENCE);
  }
  *total = s[SCAN_GROUP - 1];
  uint r = s[lid] - v;
  barrier(CLK_LOCAL_MEM_FENCE);
  return r;
}

INLINE uint live_in_run(uint n, __global const uint* child_counts, uint begin) {
  uint c = 0;
  for (uint k = begin; k < begin + SCAN_PER_ITEM && k < n; ++k) c += child_counts[k];
  return c;
}

__kernel void count_tiles(KERNEL_PARAMS(count_tiles)) {
  __local uint s[SCAN_GROUP];
  uint lid = get_local_id(0), tile = get_group_id(0);
  uint c = live_in_run(n, child_counts, tile * SCAN_TILE + lid * SCAN_PER_ITEM);
  uint total;
  group_exclusive_scan(s, lid, c, &total);
  if (lid == 0) tile_counts[tile] = total;
}

__kernel void scan_tile_counts(KERNEL_PARAMS(scan_tile_counts)) {
  __local uint s[SCAN_GROUP];
  uint lid = get_local_id(0);
  uint per = (num_tiles + SCAN_GROUP - 1) / SCAN_GROUP;
  uint begin = lid * per, end = min(begin + per, num_tiles);
  uint sum = 0;
  for (uint t = begin; t < end; ++t) sum += tile_counts[t];
  uint total;
  uint offset = group_exclusive_scan(s, lid, sum, &total);
  for (uint t = begin; t < end; ++t) {
    uint c = tile_counts[t];
    tile_counts[t] = offset;
    offset += c;
  }
  if (lid == 0) total_out[0] = total;
}

__kernel void scatter_rays(KERNEL_PARAMS(scatter_rays)) {
  __local uint s[SCAN_GROUP];
  uint lid = get_local_id(0), tile = get_group_id(0);
  uint begin = tile * SCAN_TILE + lid * SCAN_PER_ITEM;
  uint total;
  uint dst = tile_offsets[tile] + group_exclusive_scan(s, lid, live_in_run(n, child_counts, begin), &total);
  for (uint i = begin; i < begin + SCAN_PER_ITEM && i < n; ++i) {
    if (child_counts[i] == 0u) continue;
    for (uint k = i * child_slots; k < (i + 1u) * child_slots; ++k) {
      if (ray_is_dead(slots[k])) continue;
      out_rays[dst] = slots[k];
      out_paths[dst] = slot_paths[k];
      if (FEATURE(FEATURE_REFRACTION)) out_media[dst] = slot_media[k];
      ++dst;
    }
  }
}
