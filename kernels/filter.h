/* filter.h: pixel reconstruction from camera samples, the same code on both backends (kernels/reconstruct.cl
 * and host/embree/render_embree.cpp). Each pixel gathers the samples of the pixels around it whose filter weight
 * (types.h, Filter) may be non-zero, in a fixed order (rows, then columns, then samples), and divides by the sum
 * of the weights, so a constant image stays constant under every filter, at the image borders too, and the
 * result is the same bit for bit run after run. No sample is written by two pixels: there is no splatting. */
#ifndef RAYTREE_FILTER_H
#define RAYTREE_FILTER_H

#include "accumulate.h"
#include "camera.h"

/* The weight of a sample at offset d (pixels) from a pixel centre along one axis. */
INLINE float filter_1d(Filter f, float d) {
  float a = fabs(d);
  if (a > f.radius) return 0.0f;
  if (f.type == FILTER_TENT) return f.radius - a;
  if (f.type == FILTER_GAUSSIAN)
    return fmax(0.0f, (float)exp(-f.alpha * a * a) - (float)exp(-f.alpha * f.radius * f.radius));
  return 1.0f;
}

INLINE float filter_weight(Filter f, float dx, float dy) { return filter_1d(f, dx) * filter_1d(f, dy); }

/* Pixel (x, y) of the image whose camera sample s of pixel (px, py) is in its frame slot (accumulate.h:
 * samples[frame_slot(slot, s, spp)], slot being the pixel's index in the frame window `win`, which must hold every
 * pixel within the filter's radius that lies in the image), each already scaled by its path weight 1 / spp
 * (kernels/camera.h). The borders are the image's, not the window's: a region gets the pixels of the whole render. */
INLINE float4 reconstruct_pixel(Camera cam, Filter f, GLOBAL const float4* samples, FrameWindow win, int x, int y) {
  int w = (int)cam.width, h = (int)cam.height;
  uint spp = camera_spp(cam);
  float cx = (float)x + 0.5f, cy = (float)y + 0.5f;
  int x0 = max(0, (int)floor(cx - f.radius)), x1 = min(w - 1, (int)floor(cx + f.radius));
  int y0 = max(0, (int)floor(cy - f.radius)), y1 = min(h - 1, (int)floor(cy + f.radius));
  float4 sum = make_float4(0.0f, 0.0f, 0.0f, 0.0f);
  float weights = 0.0f;
  for (int py = y0; py <= y1; ++py)
    for (int px = x0; px <= x1; ++px)
      for (uint s = 0; s < spp; ++s) {
        float4 o = camera_sample_offset(cam, (uint)px, (uint)py, s);
        float k = filter_weight(f, (float)px + o.x - cx, (float)py + o.y - cy);
        if (k == 0.0f) continue;
        sum = sum + samples[frame_slot(((uint)py - win.y0) * win.width + (uint)px - win.x0, s, spp)] * k;
        weights += k;
      }
  return weights > 0.0f ? sum * ((float)spp / weights) : sum;
}

#endif /* RAYTREE_FILTER_H */
