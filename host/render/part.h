// part.h: parts of an image and `raytree merge`. A part is the EXR of a region render (render/region.h): its data
// window is its region inside the full image's display window, and string attributes say what it is a part of:
//   raytree:scene_hash  the loaded scene's fingerprint: every primitive, material, light, texture and the camera
//   raytree:image       "WxH", the whole image
//   raytree:settings    every render option that changes a pixel, resolved against the scene (scene_settings)
//   raytree:region      "X0,Y0,X1,Y1", the pixels it holds
//   raytree:tile        "I/N" for a part made with --tile (so a merge can name the tiles that are missing)
//   raytree:scene, raytree:backend, raytree:device: where it came from, for people (not compared: devices differ only
//   by their rounding, README.md "Every device at once")
// merge_parts puts parts of one render together, refusing anything that would not be that render: parts of another
// scene, image size or settings, a pixel no part holds, a pixel two parts hold with different values.
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

#include "render/image_io.h"
#include "render/region.h"

namespace raytree {

// 16 hex digits: a fingerprint (OpenImageIO's farmhash Fingerprint64, fixed across versions and machines) of the
// scene as loaded: the bytes of its primitives, attributes, materials, lights, SDF trees and texels, its camera, its
// background, ambient light, ray-tree and sampling settings, and its working origin.
std::string scene_hash(const Scene& scene);

// The options that change what a render computes, resolved against the scene (depth limit, weight cutoff, samples
// and their placement, light samples, filter, adaptive sampling, texture filter, precision, intersection), as one
// line of name=value words. Options that give the same pixels (kernel variant, traversal, BVH quality, device) are
// not in it.
std::string scene_settings(const Scene& scene, const RenderOptions& o);

// The attributes of a part of this render (tile: the --tile index, or count 0).
ImageAttributes part_attributes(const Scene& scene, const RenderOptions& o, const TileIndex& tile,
                                const std::string& backend, const std::string& device);

// Whether the file at `path` is already this part: an EXR with these attributes' scene, image, settings and region
// (a rerun of a farm job keeps it). Returns false, with the reason in *why, if it is missing or differs.
bool part_matches(const std::string& path, const ImageAttributes& attributes, std::string* why);

// Merges the parts into `out` (any format render writes: .exr with every channel of the parts; .png or .hdr with
// R G B and, for AOV channels, one EXR per AOV beside it, gbuffer.h's aov_path). Throws InputError (written before
// anything is: nothing is written then) naming the part and what is wrong: not a part, another scene, image size,
// settings or channels, a region outside the image, a pixel held twice with different values, or pixels no part
// holds (naming the missing tiles of --tile parts, else the rows and columns without pixels). Prints one line per
// part and a summary to log.
void merge_parts(const std::vector<std::string>& parts, const std::string& out, std::ostream& log);

}  // namespace raytree
