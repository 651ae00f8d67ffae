/* shade_surface: the local model and the ray tree at the hits of rays [first, first + count) of a queue.
 * Item i writes the radiance that needs no shadow test to local_radiance[i], its sc.shadow_slots shadow
 * rays (light_samples(L) per light, light after light) to shadow_rays[i * sc.shadow_slots + slot], and its
 * sc.child_slots child slots child_rays/child_paths[c i .. c i + c) (c = sc.child_slots: 2, reflection and refraction,
 * or 2 N with glossy rays), dead (tmax < 0) where no child is traced, and how many are live to child_counts[i] (a
 * miss writes none of its slots: compact_rays.cl reads the slots of items with children only). The
 * medium stacks (media, child_media) exist only in variants with FEATURE_REFRACTION: the host passes null buffers
 * otherwise. When gbuffer is not null (AOVs asked for), the camera ray of each pixel's G-buffer sample
 * (gbuffer_sample_index, camera.h's camera_gbuffer_sample) also writes its primary hit to its pixel's slot of
 * gbuffer, counted in the frame window (gbuffer.h).
 */
#include "accumulate.h"
#include "gbuffer.h"
#include "shade.h"
#include "stages.h"

__kernel void shade_surface(KERNEL_PARAMS(shade_surface)) {
  uint i = get_global_id(0);
  if (i >= count) return;
  SceneGeometry g = scene_geometry(SCENE_GEOMETRY_ARGS);
  ShadingData sd = shading_data(SHADING_DATA_ARGS);
  PathState path = paths[first + i];
  MediumStack medium = FEATURE(FEATURE_REFRACTION) ? media[first + i] : air_medium();
  Ray ray = rays[first + i];
  Hit hit = hits[i];
  if (gbuffer && writes_gbuffer(path, medium, gbuffer_sample_index))
    gbuffer[path_frame_slot(path, window, 1u)] = gbuffer_sample(g, sd, ray, hit);
  float3 c = shade_surface_point(g, sd, sc, ray, hit, path, medium, &shadow_rays[i * sc.shadow_slots],
                                 &child_rays[sc.child_slots * i], &child_paths[sc.child_slots * i],
                                 &child_media[sc.child_slots * i], counters);
  local_radiance[i] = (float4)(c, 0.0f);
  if ((FEATURE(FEATURE_REFLECTION) || FEATURE(FEATURE_REFRACTION)) && sc.max_depth > 0) /* else no slots exist */
    child_counts[i] = live_children(sc, hit, &child_rays[sc.child_slots * i]);
}
