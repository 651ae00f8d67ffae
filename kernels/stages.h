/* stages.h: every kernel entry point of raytree, defined once for both sides: the program it lives in (its stage:
 * kernels/<stage>.cl, also the name its time is reported under), its launch shape and its parameters.
 *
 * A kernel declares its parameters with KERNEL_PARAMS(name) (kernels/params.h) from name_PARAMS below; the host
 * binds them from a struct with one field per parameter generated from the same list (host/opencl/kernels.h:
 * KernelArgs<Kernel::name>), so no argument can be bound out of order. */
#ifndef RAYTREE_STAGES_H
#define RAYTREE_STAGES_H

#include "params.h"
#include "types.h"

#define PACKET_SIZE 16 /* rays per packet of bvh_packet.h */

/* Launch shapes (the host sizes each launch by its kernel's shape). */
#define LAUNCH_ITEMS 0   /* one work-item per item, work-groups of STAGE_GROUP_SIZE */
#define LAUNCH_PACKETS 1 /* one work-item per packet of PACKET_SIZE rays, work-groups of PACKET_GROUP_SIZE */
#define LAUNCH_TILES 2   /* one work-group of SCAN_GROUP work-items per tile of SCAN_TILE items */
#define LAUNCH_GROUP 3   /* one work-group of SCAN_GROUP work-items */
#define STAGE_GROUP_SIZE 64
#define PACKET_GROUP_SIZE 8 /* each work-item is a whole packet: fewer, smaller groups spread better over the cores */
#define SCAN_GROUP 64
#define SCAN_PER_ITEM 8
#define SCAN_TILE (SCAN_GROUP * SCAN_PER_ITEM)

/* The one-ray-per-work-item traversal kernels are declared TRAVERSAL_KERNEL. With -DRT_NO_AUTO_VECTORIZE (the device
 * profile sets it for Intel's CPU runtime) vec_type_hint tells that compiler not to vectorize them across
 * work-items: its 2026.2 vectorizer gives neighbouring rays each other's hits there (README.md, "Devices"). */
#ifdef RT_NO_AUTO_VECTORIZE
#define TRAVERSAL_KERNEL __kernel __attribute__((vec_type_hint(float4)))
#else
#define TRAVERSAL_KERNEL __kernel
#endif

/* The stages, in the order a wave runs them (cast_rays: the ray queries of `raytree cast` and `bench`). */
#define RT_STAGES(STAGE)      \
  STAGE(generate_camera_rays) \
  STAGE(intersect_closest)    \
  STAGE(shade_surface)        \
  STAGE(intersect_shadow)     \
  STAGE(accumulate)           \
  STAGE(compact_rays)         \
  STAGE(reconstruct)          \
  STAGE(cast_rays)

/* KERNEL(name, stage, shape): every kernel; its parameters are name_PARAMS below. Packet kernels exist only in
 * float32 programs with the robust intersection (bvh_packet.h: RT_PACKETS). */
#define RT_KERNELS(KERNEL)                                            \
  KERNEL(generate_camera_rays, generate_camera_rays, LAUNCH_ITEMS)    \
  KERNEL(generate_point_rays, generate_camera_rays, LAUNCH_ITEMS)     \
  KERNEL(intersect_closest, intersect_closest, LAUNCH_ITEMS)          \
  KERNEL(intersect_closest_packet, intersect_closest, LAUNCH_PACKETS) \
  KERNEL(shade_surface, shade_surface, LAUNCH_ITEMS)                  \
  KERNEL(intersect_shadow, intersect_shadow, LAUNCH_ITEMS)            \
  KERNEL(intersect_shadow_packet, intersect_shadow, LAUNCH_PACKETS)   \
  KERNEL(accumulate, accumulate, LAUNCH_ITEMS)                        \
  KERNEL(count_tiles, compact_rays, LAUNCH_TILES)                     \
  KERNEL(scan_tile_counts, compact_rays, LAUNCH_GROUP)                \
  KERNEL(scatter_rays, compact_rays, LAUNCH_TILES)                    \
  KERNEL(reconstruct, reconstruct, LAUNCH_ITEMS)                      \
  KERNEL(cast_rays, cast_rays, LAUNCH_ITEMS)                          \
  KERNEL(cast_rays_packet, cast_rays, LAUNCH_PACKETS)

/* Camera samples of pixels first_pixel .. + count of the frame window (spp each, consecutive; tiled: in 4x4 pixel
 * tiles) into the depth-0 queue. media: only in variants with FEATURE_REFRACTION (else null). */
#define generate_camera_rays_PARAMS(VALUE, BUFFER, GROUP) \
  VALUE(Camera, cam)                                      \
  VALUE(FrameWindow, window)                              \
  VALUE(uint, first_pixel)                                \
  VALUE(uint, count)                                      \
  VALUE(uint, tiled)                                      \
  BUFFER(Ray, rays)                                       \
  BUFFER(PathState, paths)                                \
  BUFFER(MediumStack, media)
/* One camera ray through each image point (adaptive supersampling). */
#define generate_point_rays_PARAMS(VALUE, BUFFER, GROUP) \
  VALUE(Camera, cam)                                     \
  VALUE(uint, first)                                     \
  VALUE(uint, count)                                     \
  BUFFER(const float4, points)                           \
  BUFFER(Ray, rays)                                      \
  BUFFER(PathState, paths)                               \
  BUFFER(MediumStack, media)
/* The closest hit of rays[first .. first + count) into hits[0 .. count). */
#define intersect_closest_PARAMS(VALUE, BUFFER, GROUP) \
  VALUE(uint, first)                                   \
  VALUE(uint, count)                                   \
  BUFFER(const Ray, rays)                              \
  BUFFER(Hit, hits)                                    \
  GROUP(SCENE_GEOMETRY, geometry)
#define intersect_closest_packet_PARAMS intersect_closest_PARAMS
/* The local model at each hit, its shadow rays (shadow_slots per item) and its children (two slots per item). */
#define shade_surface_PARAMS(VALUE, BUFFER, GROUP) \
  VALUE(uint, first)                               \
  VALUE(uint, count)                               \
  BUFFER(const Ray, rays)                          \
  BUFFER(const PathState, paths)                   \
  BUFFER(const MediumStack, media)                 \
  BUFFER(const Hit, hits)                          \
  VALUE(SceneConstants, sc)                        \
  BUFFER(float4, local_radiance)                   \
  BUFFER(ShadowRay, shadow_rays)                   \
  BUFFER(Ray, child_rays)                          \
  BUFFER(PathState, child_paths)                   \
  BUFFER(MediumStack, child_media)                 \
  BUFFER(uint, child_counts)                       \
  BUFFER(uint, counters)                           \
  GROUP(SHADING_DATA, shading)                     \
  GROUP(SCENE_GEOMETRY, geometry)                  \
  BUFFER(GBufferSample, gbuffer)                   \
  VALUE(uint, gbuffer_sample_index)                \
  VALUE(FrameWindow, window)
/* Whether each shadow ray reaches its light (transmissive: through transparent surfaces, scaled by their kt). */
#define intersect_shadow_PARAMS(VALUE, BUFFER, GROUP) \
  VALUE(uint, count)                                  \
  BUFFER(ShadowRay, shadow_rays)                      \
  BUFFER(const Material, materials)                   \
  VALUE(uint, transmissive)                           \
  BUFFER(uint, counters)                              \
  GROUP(SCENE_GEOMETRY, geometry)
/* The same for the opaque shadow rays of coherent camera hits, PACKET_SIZE items' rays toward one light at once. */
#define intersect_shadow_packet_PARAMS(VALUE, BUFFER, GROUP) \
  VALUE(uint, count)                                         \
  VALUE(uint, slots)                                         \
  BUFFER(ShadowRay, shadow_rays)                             \
  BUFFER(uint, counters)                                     \
  GROUP(SCENE_GEOMETRY, geometry)
/* Each pixel's (or camera sample's) local radiance and unblocked shadow radiance, added to its frame slot. */
#define accumulate_PARAMS(VALUE, BUFFER, GROUP) \
  VALUE(uint, first)                            \
  VALUE(uint, count)                            \
  VALUE(uint, shadow_slots)                     \
  VALUE(uint, sample_slots)                     \
  BUFFER(const PathState, paths)                \
  BUFFER(const float4, local_radiance)          \
  BUFFER(const ShadowRay, shadow_rays)          \
  BUFFER(float4, frame)                         \
  VALUE(FrameWindow, window)
/* compact_rays.cl: the live child slots of n items (child_slots each, child_counts of them live) counted per tile, the
 * counts scanned, the live slots scattered. */
#define count_tiles_PARAMS(VALUE, BUFFER, GROUP) \
  VALUE(uint, n)                                 \
  BUFFER(const uint, child_counts)               \
  BUFFER(uint, tile_counts)
#define scan_tile_counts_PARAMS(VALUE, BUFFER, GROUP) \
  VALUE(uint, num_tiles)                              \
  BUFFER(uint, tile_counts)                           \
  BUFFER(uint, total_out)
#define scatter_rays_PARAMS(VALUE, BUFFER, GROUP) \
  VALUE(uint, n)                                  \
  VALUE(uint, child_slots)                        \
  BUFFER(const uint, child_counts)                \
  BUFFER(const Ray, slots)                        \
  BUFFER(const PathState, slot_paths)             \
  BUFFER(const MediumStack, slot_media)           \
  BUFFER(const uint, tile_offsets)                \
  BUFFER(Ray, out_rays)                           \
  BUFFER(PathState, out_paths)                    \
  BUFFER(MediumStack, out_media)
/* Each pixel of `out` the filtered mean of the camera samples around it (kernels/filter.h), from the samples of the
 * pixels of `window`. */
#define reconstruct_PARAMS(VALUE, BUFFER, GROUP) \
  VALUE(Camera, cam)                             \
  VALUE(Filter, filter)                          \
  BUFFER(const float4, samples)                  \
  VALUE(FrameWindow, window)                     \
  BUFFER(float4, image)                          \
  VALUE(FrameWindow, out)
/* Closest or any hit of arbitrary rays (`raytree cast`). */
#define cast_rays_PARAMS(VALUE, BUFFER, GROUP) \
  VALUE(uint, count)                           \
  VALUE(uint, any_hit)                         \
  BUFFER(const Ray, rays)                      \
  BUFFER(Hit, hits)                            \
  GROUP(SCENE_GEOMETRY, geometry)
#define cast_rays_packet_PARAMS cast_rays_PARAMS

#endif /* RAYTREE_STAGES_H */
