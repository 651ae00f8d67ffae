/* generate_camera_rays: the camera rays of the pixels [first_pixel, first_pixel + count) of the image in row
 * order, or with `tiled` in tile order (camera.h: tile_order_pixel; for packets): cam.spp per pixel (one in a
 * progressive pass: camera_traced_samples), consecutive in the depth-0 ray queue (so a pixel's items stay
 * contiguous, as accumulate needs), each with weight 1 / spp, in air (media: with FEATURE_REFRACTION only). */
#include "camera.h"
#include "ray_tree.h"
#include "stages.h"

__kernel void generate_camera_rays(KERNEL_PARAMS(generate_camera_rays)) {
  uint i = get_global_id(0);
  uint spp = camera_traced_samples(cam);
  if (i >= count * spp) return;
  uint pixel = first_pixel + i / spp, s = camera_traced_sample(cam, i % spp);
  if (tiled) pixel = tile_order_pixel(pixel, cam.width, cam.height);
  uint x = pixel % cam.width, y = pixel / cam.width;
  rays[i] = camera_sample_ray(cam, x, y, s);
  paths[i] = camera_grid_path(cam, x, y, s);
  if (FEATURE(FEATURE_REFRACTION)) media[i] = air_medium();
}

/* generate_point_rays: the camera rays through image points points[first, first + count) (xy; z the side in pixels
 * of the square the point stands for, its ray cone's footprint; adaptive supersampling, host/render/adaptive.h), unit
 * weight; item i's "pixel" is its point's index, first + i. */
__kernel void generate_point_rays(KERNEL_PARAMS(generate_point_rays)) {
  uint i = get_global_id(0);
  if (i >= count) return;
  float4 p = points[first + i];
  rays[i] = camera_ray(cam, p.x, p.y);
  paths[i] = camera_point_path(cam, first + i, p);
  if (FEATURE(FEATURE_REFRACTION)) media[i] = air_medium();
}
