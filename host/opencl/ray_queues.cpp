// ray_queues.cpp: see ray_queues.h.
#include "opencl/ray_queues.h"

#include <algorithm>
#include <string>

#include "kernels/stages.h"

namespace raytree {

RayQueues::RayQueues(OpenClSession& cl, const QueuePlan& plan) : cl_(cl), plan_(plan), chunk_(chunk_size()) {
  cl_.doing = "allocating the wavefront queues";
  size_t shadow = std::max<size_t>(1, chunk_ * plan_.shadow_slots);
  hits = cl::Buffer(cl_.context, CL_MEM_READ_WRITE, chunk_ * sizeof(Hit));
  local_radiance = cl::Buffer(cl_.context, CL_MEM_READ_WRITE, chunk_ * sizeof(float4));
  shadow_rays = cl::Buffer(cl_.context, CL_MEM_READ_WRITE, shadow * sizeof(ShadowRay));
  size_t slots = plan_.secondary ? 2 * chunk_ : 1;  // no child slots without secondary rays
  child_rays = cl::Buffer(cl_.context, CL_MEM_READ_WRITE, slots * sizeof(Ray));
  child_paths = cl::Buffer(cl_.context, CL_MEM_READ_WRITE, slots * sizeof(PathState));
  if (plan_.media) child_media = cl::Buffer(cl_.context, CL_MEM_READ_WRITE, slots * sizeof(MediumStack));
  size_t items = plan_.secondary ? step() : 1;  // the most items shaded at once, each with its live-children count
  child_counts = cl::Buffer(cl_.context, CL_MEM_READ_WRITE, items * sizeof(uint));
  tile_counts = cl::Buffer(cl_.context, CL_MEM_READ_WRITE, ((items + SCAN_TILE - 1) / SCAN_TILE) * sizeof(uint));
  total = cl::Buffer(cl_.context, CL_MEM_READ_WRITE, sizeof(uint));
}

RayQueue& RayQueues::wave(size_t w) {
  while (waves_.size() <= w) {
    cl_.doing = "allocating the queue of wave " + std::to_string(waves_.size());
    size_t capacity = plan_.secondary ? 2 * chunk_ : chunk_;
    waves_.push_back(
        {cl::Buffer(cl_.context, CL_MEM_READ_WRITE, capacity * sizeof(Ray)),
         cl::Buffer(cl_.context, CL_MEM_READ_WRITE, capacity * sizeof(PathState)),
         plan_.media ? cl::Buffer(cl_.context, CL_MEM_READ_WRITE, capacity * sizeof(MediumStack)) : cl::Buffer()});
  }
  return waves_[w];
}

void RayQueues::read_paths(size_t w, size_t first, size_t count, PathState* out) {
  cl_.queue.enqueueReadBuffer(wave(w).paths, CL_TRUE, first * sizeof(PathState), count * sizeof(PathState), out);
}

// Device bytes of one ray's state in a queue: its ray, path state and, in variants that keep one, medium stack.
size_t RayQueues::ray_state_bytes() const {
  return sizeof(Ray) + sizeof(PathState) + (plan_.media ? sizeof(MediumStack) : 0);
}

// Device bytes of a chunk's scratch per ray: its hit, local radiance, shadow rays and two child slots.
size_t RayQueues::scratch_bytes_per_ray() const {
  return sizeof(Hit) + sizeof(float4) + plan_.shadow_slots * sizeof(ShadowRay) +
         (plan_.secondary ? 2 * ray_state_bytes() : 0);
}

// Device bytes per ray of a chunk: its scratch plus one wave queue for each level the tree may reach.
size_t RayQueues::bytes_per_chunk_ray(size_t levels) const {
  return scratch_bytes_per_ray() + levels * (plan_.secondary ? 2 : 1) * ray_state_bytes();
}

size_t RayQueues::chunk_size() const {
  size_t spp = plan_.spp;
  if (plan_.max_batch_pixels)
    return std::max<size_t>(std::min(plan_.pixels, plan_.max_batch_pixels) * spp, plan_.child_slots / 2);
  // With glossy rays a wave is shaded in steps of 2 chunk / child_slots rays (step()): a chunk of up to child_slots / 2
  // times the render's rays lets a small render still go in one step per wave.
  size_t rays = plan_.pixels * spp * std::max<size_t>(1, plan_.child_slots / 2);
  size_t levels = plan_.secondary ? 2 * (size_t(plan_.max_depth) + 1) : 1;
  size_t by_memory = size_t(cl_.device.global_mem / 4) / bytes_per_chunk_ray(levels);
  size_t biggest = std::max({2 * sizeof(PathState), std::max<size_t>(1, plan_.shadow_slots) * sizeof(ShadowRay)});
  size_t by_alloc = size_t(cl_.device.max_alloc) / biggest;
  size_t chunk = std::min({rays, by_memory, by_alloc, std::max<size_t>(STAGE_GROUP_SIZE, plan_.batch_rays)});
  // A step's rays with their hits, radiance, shadow rays and child slots in step_bytes. Not with glossy rays: their
  // steps are already child_slots / 2 times shorter than the chunk, and shorter chunks cost them more waves
  // (Suzanne.gltf, 16 glossy rays per hit: 381-404 ms whole, 457-508 with the cap).
  if (plan_.step_bytes && plan_.child_slots <= 2)
    chunk = std::min(chunk, std::max<size_t>(1, plan_.step_bytes / (scratch_bytes_per_ray() + ray_state_bytes())));
  chunk = std::max<size_t>({STAGE_GROUP_SIZE, chunk / STAGE_GROUP_SIZE * STAGE_GROUP_SIZE, plan_.child_slots / 2});
  return std::max<size_t>(spp, chunk / spp * spp);
}

}  // namespace raytree
