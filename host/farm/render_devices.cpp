// render_devices.cpp: see render_devices.h.
#include "farm/render_devices.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <memory>
#include <mutex>
#include <thread>

#include "bvh/bvh_build.h"
#include "embree/render_embree.h"
#include "opencl/opencl.h"
#include "opencl/render_opencl.h"
#include "render/gbuffer.h"
#include "render/region.h"
#include "util/errors.h"
#include "util/progress.h"

namespace raytree {
namespace {

double ms_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
}

std::string device_id(const DeviceInfo& d) {
  return std::to_string(d.platform_index) + ":" + std::to_string(d.device_index);
}

// The tiles of `region`, side x side pixels (narrower at its right and bottom edges), row by row.
std::vector<PixelRect> queue_tiles(const PixelRect& region, int side) {
  std::vector<PixelRect> tiles;
  for (int y = region.y0; y < region.y1; y += side)
    for (int x = region.x0; x < region.x1; x += side)
      tiles.push_back({x, y, std::min(region.x1, x + side), std::min(region.y1, y + side)});
  return tiles;
}

// Copies `part` (the pixels of tile t) into `out` (the pixels of region).
void place(const Image& part, const PixelRect& t, const PixelRect& region, Image& out) {
  for (int y = t.y0; y < t.y1; ++y)
    std::copy(part.at(0, y - t.y0), part.at(0, y - t.y0) + 3 * size_t(t.width()),
              out.at(t.x0 - region.x0, y - region.y0));
}

// Adds one tile's stats to its worker's: the rays and stage times summed, the device and its build and upload
// times (the same for every tile of a worker's session) kept.
void add_tile(RenderStats& worker, const RenderStats& tile) {
  worker.add_render(tile);
  worker.backend = tile.backend, worker.device = tile.device, worker.features = tile.features;
  worker.kernel_build_ms = std::max(worker.kernel_build_ms, tile.kernel_build_ms);
  worker.upload_ms = std::max(worker.upload_ms, tile.upload_ms);
  worker.geometry_bytes = std::max(worker.geometry_bytes, tile.geometry_bytes);
  worker.texture_bytes = std::max(worker.texture_bytes, tile.texture_bytes);
}

void place(const GBuffer& part, const PixelRect& t, const PixelRect& region, GBuffer& out) {
  for (int y = t.y0; y < t.y1; ++y)
    for (int x = t.x0; x < t.x1; ++x)
      out.samples[size_t(y - region.y0) * size_t(out.width) + size_t(x - region.x0)] = part.at(x - t.x0, y - t.y0);
}

}  // namespace

bool names_several_devices(const std::string& selector) {
  return selector == "all" || selector.find(',') != std::string::npos;
}

std::vector<std::string> device_workers(const std::string& selector) {
  std::vector<std::string> workers;
  auto add = [&](const std::string& w) {
    if (std::find(workers.begin(), workers.end(), w) != workers.end())
      throw InputError("--device '" + selector + "': " + w + " is named twice");
    workers.push_back(w);
  };
  size_t start = 0;
  while (true) {
    size_t comma = selector.find(',', start);
    std::string e = selector.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    if (e.empty())
      throw InputError("--device '" + selector + "': an empty entry (expected all, P:D, a name or embree)");
    if (e == "embree") {
      add(e);
    } else if (e == "all") {
      std::vector<DeviceInfo> all = list_devices();
      if (all.empty()) throw RuntimeError("no OpenCL device found (install an OpenCL driver, e.g. pocl-opencl-icd)");
      for (const DeviceInfo& d : all) add(device_id(d));
    } else {
      add(device_id(select_device(e)));
    }
    if (comma == std::string::npos) return workers;
    start = comma + 1;
  }
}

Image render_on_devices(const Scene& scene, const RenderOptions& options, const std::vector<std::string>& workers,
                        RenderStats* stats, std::vector<WorkerShare>* shares, int tile) {
  if (workers.empty()) throw InputError("--device: no workers");
  PixelRect region = render_region(scene, options);
  if (options.adaptive.on && region.pixels() > 1) {  // tiles are regions: refused where a region would be
    RenderOptions probe = options;
    probe.region = {region.x0, region.y0, region.x0 + 1, region.y0 + 1};
    try {
      render_region(scene, probe);
    } catch (const InputError& e) {
      throw InputError(std::string("--device with several workers renders tiles of the image, and ") + e.what());
    }
  }
  int side =
      tile > 0 ? tile : std::clamp(int(std::sqrt(double(region.pixels()) / (6.0 * double(workers.size())))), 16, 256);
  std::vector<PixelRect> tiles = queue_tiles(region, side);

  RenderStats local;
  RenderStats& total = stats ? *stats : local;
  bool opencl = std::any_of(workers.begin(), workers.end(), [](const std::string& w) { return w != "embree"; });
  Bvh bvh;  // built once, uploaded to each OpenCL device
  if (opencl) {
    EmbreeDevice embree;
    bvh = build_bvh(embree, scene, options.bvh_quality);
    total.bvh_build_ms = bvh.build_ms, total.bvh_flatten_ms = bvh.flatten_ms;
    total.bvh_depth = bvh.depth, total.bvh_nodes = bvh.nodes.size();
  }
  Image out;
  out.width = region.width(), out.height = region.height();
  out.rgb.assign(3 * region.pixels(), 0.0f);
  if (options.gbuffer) options.gbuffer->reset(region.width(), region.height());

  size_t n = workers.size();
  std::vector<WorkerShare> share(n);
  std::vector<RenderStats> worker_stats(n);
  std::vector<GBuffer> gbuffers(n);
  std::vector<std::exception_ptr> errors(n);
  std::atomic<size_t> next{0};
  std::atomic<bool> failed{false};
  std::mutex progress_mutex;
  Progress progress(options.progress);
  size_t done_pixels = 0;
  auto t1 = std::chrono::steady_clock::now();
  auto work = [&](size_t k) {
    try {
      RenderOptions o = options;  // each tile's: its region, the shared BVH, this worker's G-buffer
      o.progress = false;
      o.bvh = &bvh;
      o.gbuffer = options.gbuffer ? &gbuffers[k] : nullptr;
      if (o.gbuffer) o.gbuffer->origin = options.gbuffer->origin;
      share[k].worker = workers[k];
      auto ts = std::chrono::steady_clock::now();
      std::unique_ptr<OpenClRenderer> cl;
      std::unique_ptr<EmbreeRenderer> em;
      if (workers[k] == "embree") {
        em = std::make_unique<EmbreeRenderer>(scene);  // builds the Embree scene
      } else {
        cl = std::make_unique<OpenClRenderer>(scene, workers[k]);
        cl->prepare(o, &worker_stats[k]);  // builds (or loads) the kernels and uploads the scene
      }
      share[k].start_ms = ms_since(ts);
      share[k].device = worker_stats[k].device;
      for (size_t i = next++; i < tiles.size() && !failed; i = next++) {
        auto tr = std::chrono::steady_clock::now();
        o.region = tiles[i];
        RenderStats tile_stats;
        Image part = em ? em->render(o, &tile_stats) : cl->render(o, &tile_stats);
        add_tile(worker_stats[k], tile_stats);
        if (share[k].device.empty()) share[k].device = tile_stats.device;
        place(part, tiles[i], region, out);
        if (o.gbuffer) place(*o.gbuffer, tiles[i], region, *options.gbuffer);
        share[k].render_ms += ms_since(tr);
        share[k].tiles++, share[k].pixels += tiles[i].pixels();
        std::lock_guard<std::mutex> lock(progress_mutex);
        done_pixels += tiles[i].pixels();
        progress.update(double(done_pixels) / double(region.pixels()));
      }
    } catch (...) {
      errors[k] = std::current_exception();
      failed = true;
    }
  };
  std::vector<std::thread> threads;
  for (size_t k = 0; k < n; ++k) threads.emplace_back(work, k);
  for (std::thread& t : threads) t.join();
  for (const std::exception_ptr& e : errors)
    if (e) std::rethrow_exception(e);

  total.backend = std::all_of(workers.begin(), workers.end(), [](const std::string& w) { return w != "embree"; })
                      ? "opencl"
                  : opencl ? "opencl+embree"
                           : "embree";
  for (size_t k = 0; k < n; ++k) {
    const RenderStats& s = worker_stats[k];
    total.device += (k ? "; " : "") + s.device;
    total.add_render(s);
    if (s.backend == "opencl") total.features = s.features;
    total.kernel_build_ms = std::max(total.kernel_build_ms, s.kernel_build_ms);
    total.upload_ms = std::max(total.upload_ms, s.upload_ms);
    total.geometry_bytes = std::max(total.geometry_bytes, s.geometry_bytes);
    total.texture_bytes = std::max(total.texture_bytes, s.texture_bytes);
  }
  total.render_ms = ms_since(t1);
  if (options.adaptive.on) total.samples_per_pixel_mean = double(total.primary_rays) / double(region.pixels());
  if (shares) *shares = share;
  return out;
}

}  // namespace raytree
