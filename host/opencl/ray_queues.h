// ray_queues.h: the wavefront's memory, sized by construction. A wave works on steps of at most step() rays; each
// ray has child_slots child slots (2: reflection and refraction; 2 N for glossy rays, kernels/ray_tree.h), so a step
// has at most child_slots * step() <= 2 chunk() children, which is the capacity of every wave's queue and of the child
// slots, and the next wave of a step is traced before the next step (depth first), so whatever the ray tree, memory
// stays within what was sized here: the chunk's scratch buffers and one queue per wave reached. Glossy rays change
// no size: a wave is shaded in steps of 2 chunk() / child_slots rays instead of chunk() (step() == chunk() for 2
// slots), so a ray's N-fold children fit the same queues.
#pragma once

#include <algorithm>
#include <vector>

#include "opencl/device_scene.h"

namespace raytree {

// A wave's rays and their states; media (the medium stacks) only in variants that keep them (else a null
// buffer, which the kernels never touch).
struct RayQueue {
  cl::Buffer rays, paths, media;
};

// What the sizes depend on.
struct QueuePlan {
  size_t pixels = 0;                    // of the whole render (or adaptive sample points)
  uint spp = 1;                         // camera samples per pixel: a chunk holds whole pixels
  uint shadow_slots = 0;                // shadow rays per item
  uint child_slots = 2;                 // child slots per item (SceneConstants.child_slots)
  uint max_depth = 0;                   // the deepest ray of the tree
  bool secondary = false;               // the variant spawns children (child slots, next-wave queues, compaction)
  bool media = false;                   // the variant keeps medium stacks
  size_t max_batch_pixels = 0;          // a cap on the pixels per chunk (tests); 0: sized from the device's memory
  size_t batch_rays = size_t(1) << 20;  // the most rays per chunk (the device profile's batch)
  size_t step_bytes = 0;                // the most bytes of one step (the device profile's; 0: no cap)
};

class RayQueues {
 public:
  RayQueues(OpenClSession& cl, const QueuePlan& plan);

  // The most rays per chunk whose buffers fit a quarter of the device memory and its largest allocation, and whose
  // steps touch at most step_bytes (CPUs): a whole number of pixels' camera samples, and a multiple of the
  // work-group size when it can be.
  size_t chunk() const { return chunk_; }
  // The most rays shaded at once: their child_slots children each fill at most the 2 chunk() slots.
  size_t step() const { return plan_.child_slots <= 2 ? chunk_ : std::max<size_t>(1, 2 * chunk_ / plan_.child_slots); }
  // The queue of wave `w`, allocated when first reached (most scenes never reach deep waves).
  RayQueue& wave(size_t w);
  // Reads the path states [first, first + count) of wave w's queue (blocking).
  void read_paths(size_t w, size_t first, size_t count, PathState* out);

  // A chunk's scratch: each ray's hit and local radiance, its shadow rays (shadow_slots each), its child slots and
  // how many of them are live, and the compaction's tile counts and total.
  cl::Buffer hits, local_radiance, shadow_rays, child_rays, child_paths, child_media, child_counts, tile_counts, total;

 private:
  size_t ray_state_bytes() const;
  size_t scratch_bytes_per_ray() const;
  size_t bytes_per_chunk_ray(size_t levels) const;
  size_t chunk_size() const;

  OpenClSession& cl_;
  QueuePlan plan_;
  size_t chunk_ = 0;
  std::vector<RayQueue> waves_;
};

}  // namespace raytree
