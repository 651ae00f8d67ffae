// adaptive.h: Whitted's adaptive supersampling (1980), shared by both backends. The samples lie on a lattice of
// step 1 / 2^depth pixel. The (W+1) x (H+1) pixel corners are traced once, shared by the up to four pixels that
// meet there (and, with `centre`, each pixel's centre too). A square whose samples (its four corners, and its
// centre where traced) differ by more than the threshold (the largest per-channel spread, in linear radiance, or
// with `perceptual` in display values: clamped to [0, 1] and sRGB-encoded)
// is split into four, whose new lattice points (edge midpoints and centre) are traced in the next pass, reusing
// every point already traced, its neighbours' included, down to the depth limit and under a per-pixel cap. A
// leaf square's value is the mean of its four corners (or, where its centre was traced, half the centre plus
// half the corners' mean); a pixel is the area-weighted sum of its leaves (a box filter over the pixel).
//
// Samples are counted honestly: every lattice point is traced once and shared equally by the pixels it lies in
// (1 inside a pixel, 1/2 to each of two on a pixel edge, 1/4 to each of four at a pixel corner; on the image
// border only the pixels that exist share it). The mean samples per pixel is the number of camera rays over the
// number of pixels; a split is made only if no pixel's share then passes the cap, so a pixel split twice
// everywhere (a 5 x 5 lattice) costs exactly 16, as 16 uniform samples do. With `neighbours`, the first split
// is also made where one of the 8 neighbouring pixels exceeds the threshold.
#pragma once

#include <functional>
#include <vector>

#include "render/render.h"

namespace raytree {

// The radiance of camera rays through image points (x, y) (xy of each float4; z the point's footprint), in that
// order. The backend keys their random numbers on the point (kernels/camera.h: camera_point_key), so a point's
// radiance does not depend on the call it comes in.
using TracePoints = std::function<std::vector<float3>(const std::vector<float4>& points)>;

// Every point's ray cone (kernels/cone.h) is that of a sample of the densest uniform grid the cap allows: it stands for
// a square 1 / n pixel wide, n x n being the cap rounded to a square (1 / 2^depth without a cap). So where adaptive
// sampling splits as far as the cap, it filters textures as uniform sampling at the cap does, and texture detail
// finer than that (a checkered floor towards the horizon) is averaged out instead of aliasing into contrast that
// would make it split. Larger cones (the spacing of the level a point is made at) blur what finer leaves resolve.
float adaptive_footprint(const AdaptiveSampling& a);

// The adaptively supersampled pixels of `window` (of the whole image, whose lattice it shares: points lie at the
// same image positions as in a render of the whole image); fills stats' samples per pixel (mean: camera rays per
// pixel; max: the largest share of one pixel, rounded up) and counts the points traced as primary rays. A pixel's
// value depends only on the points inside it and, with `neighbours`, on whether its 8 neighbours exceed the
// threshold, as long as the cap does not bind (render/region.h): pixels at least one pixel inside the window
// (with neighbours; all of them without) are then those of the whole image.
Image adaptive_supersample(const PixelRect& window, const AdaptiveSampling& a, const TracePoints& trace,
                           RenderStats& stats);

}  // namespace raytree
