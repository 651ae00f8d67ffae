// region.h: rendering part of an image (`raytree render --region`, `--tile I/N`). A region render has the camera of
// the whole image and gives each of its pixels exactly the value the whole render gives it: every random number is
// keyed on the pixel's index in the whole image (kernels/random.h), a closest hit does not depend on which rays share
// a packet (kernels/bvh.h: hit_is_closer), and a pixel's sum does not depend on where batches fall (the wavefront
// splits its chunks between pixels). What a pixel reads beyond itself is rendered as a margin around the region and
// dropped: the samples of its neighbours within a wide filter's radius, and for adaptive supersampling with
// --aa-neighbours the contrast of its 8 neighbours. Tiles cut the image into N rectangles of about the same estimated
// cost (tile_plan), the same on every machine that loads the same scene.
#pragma once

#include <string>
#include <vector>

#include "render/render.h"

namespace raytree {

// "X0,Y0,X1,Y1" (pixels, [X0, X1) x [Y0, Y1), X1 > X0 and Y1 > Y0). Throws InputError naming the text.
PixelRect parse_region(const std::string& text);

// "I/N" with 0 <= I < N. Throws InputError naming the text.
struct TileIndex {
  int index = 0, count = 0;
};
TileIndex parse_tile(const std::string& text);

// The whole image of a render.
PixelRect whole_image(const Scene& scene, const RenderOptions& o);

// The pixels a render writes: the options' region, or the whole image when it is empty. Throws InputError if the
// region is not inside the image, or if it cannot be rendered alone: adaptive supersampling under a cap that can bind
// (below (2^depth + 1)^2 samples, what a pixel at an image corner is charged when split all over) decides a pixel's
// splits from the charges of its neighbours, and theirs from their neighbours', without bound.
PixelRect render_region(const Scene& scene, const RenderOptions& o);

// How many pixels beyond the region, on each side, its pixels read: a gathering filter's reach (floor(radius +
// 0.5)), 1 for adaptive supersampling with neighbours, else 0.
int render_margin(const Scene& scene, const RenderOptions& o);

// The pixels a render traces: its region grown by its margin, within the image.
PixelRect render_window(const Scene& scene, const RenderOptions& o);

// The estimated cost of each pixel of the image, on a grid of cells of `cell` x `cell` pixels (cells_x x cells_y,
// row by row): one for the camera ray, plus, where the projected bounds of some primitive (or a plane) cover the
// cell, the cost of a hit (its shadow rays and, for mirrors and glass, its children; more where the bounds of many
// primitives overlap, for the traversal). Deterministic: host arithmetic
// on the loaded scene only.
struct CostMap {
  int cell = 1, cells_x = 0, cells_y = 0;
  std::vector<double> cost;  // per pixel of each cell
};
CostMap estimate_cost(const Scene& scene, const RenderOptions& o);

// Tile i of n: the image cut into about sqrt(n H / W) bands of rows, each cut into columns, the cuts placed so that
// every tile gets the same share of estimate_cost (as near as whole pixels allow), numbered row by row. Throws
// InputError if n tiles do not fit the image (each needs a pixel).
std::vector<PixelRect> tile_plan(const Scene& scene, const RenderOptions& o, int n);

// "X0,Y0,X1,Y1".
std::string format_rect(const PixelRect& r);

}  // namespace raytree
