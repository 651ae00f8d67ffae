// run_limits.h: the upper bounds that keep a run's memory in check, with a clear error past them. They are
// process-wide: the command line sets them once (`--max-pixels`, `--max-input-mib`) before anything is loaded.
//   max_pixels:      pixels of one rendered image (frame buffers hold 28 bytes per pixel on the host and the device)
//   max_input_bytes: bytes of one input file, and of its contents after gunzipping (.gz bombs stop there)
//   max_texture_pixels: pixels a glTF image may claim in its header (checked before it is decoded)
//   max_triangles:   triangles a glTF scene may place, instances counted (many nodes sharing a large mesh)
// The other bounds are fixed by the formats and kernels: samples per pixel <= 256 (kMaxSpp), shadow samples
// per light <= 4096, ray-tree depth <= MAX_TREE_DEPTH (64).
#pragma once

#include <cstdint>
#include <string>

namespace raytree {

struct Limits {
  uint64_t max_pixels = uint64_t(8192) * 8192;
  uint64_t max_input_bytes = uint64_t(4) << 30;
  uint64_t max_texture_pixels = uint64_t(8192) * 8192;  // 1 GiB of float4 texels
  uint64_t max_triangles = uint64_t(1) << 27;           // 134M triangles: 8.6 GB of Triangle on the host
};

Limits& limits();

// Throws InputError if a width x height image exceeds limits().max_pixels.
void check_image_size(int width, int height);

// Throws InputError naming the file if `bytes` (its size, or what it decompresses to) exceed
// limits().max_input_bytes; `what` says which ("the file", "its decompressed contents").
void check_input_size(const std::string& path, uint64_t bytes, const char* what = "the file");

// The file's size checked against the limit (a file that cannot be examined is left to the reader's error).
void check_input_file(const std::string& path);

}  // namespace raytree
