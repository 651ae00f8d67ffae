// render_devices.h: one image on every device of a machine (`raytree render --device all`, or a list). Each worker, an
// OpenCL device or the Embree path, keeps its own renderer (context, queue, programs and scene buffers; the BVH is
// built once and uploaded to each device) and takes tiles of the image from one shared queue until it is empty, so
// a slow device takes fewer. A tile is a region render (render/region.h), so each pixel is exactly what its worker
// would give it in a render of the whole image: on one device, or on devices that round alike, the image is the
// same bit for bit as today's; where workers round differently (the Embree path against OpenCL, or two kinds of
// device), each pixel is still one worker's whole-image value, and two renders differ by at most what those
// workers' whole images differ by (README.md, "Every device at once").
#pragma once

#include <string>
#include <vector>

#include "render/render.h"

namespace raytree {

// Whether a --device selector names several workers: "all", or a comma-separated list.
bool names_several_devices(const std::string& selector);

// The workers of a selector: "all" is every OpenCL device (as "P:D"); list entries are "all", "P:D", a name
// substring (as select_device takes it; its first match), or "embree" (the Embree path as one more worker). Throws
// InputError for an empty entry or a worker named twice, RuntimeError if an entry matches no device.
std::vector<std::string> device_workers(const std::string& selector);

// What one worker did: its tiles, their pixels, the time it rendered and the time its start took (kernels built or
// loaded, scene uploaded).
struct WorkerShare {
  std::string worker, device;
  size_t tiles = 0, pixels = 0;
  double start_ms = 0.0, render_ms = 0.0;
};

// The options' region (the whole image by default) on the workers, in tiles of tile x tile pixels (0: chosen from
// the image and the number of workers, a few tiles each), into the returned image (and options.gbuffer). stats
// gets the rays of all workers, the wall time and one device line; shares one entry per worker.
Image render_on_devices(const Scene& scene, const RenderOptions& options, const std::vector<std::string>& workers,
                        RenderStats* stats, std::vector<WorkerShare>* shares, int tile = 0);

}  // namespace raytree
