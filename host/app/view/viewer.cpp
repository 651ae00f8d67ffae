// viewer.cpp: see viewer.h.
#include "app/view/viewer.h"

#include <chrono>
#include <cstdio>
#include <cstdlib>

#include "app/view/view_camera.h"
#include "embree/render_embree.h"
#include "opencl/render_opencl.h"
#include "util/errors.h"

namespace raytree {

ViewerCore::ViewerCore(Scene scene, ViewOptions options) : scene_(std::move(scene)), options_(std::move(options)) {
  RenderOptions& o = options_.render;
  std::tie(width_, height_) = render_size(scene_, o);
  o.width = width_, o.height = height_;
  o.progress = false;
  // Batches of kViewBatchPixels: a cancelled pass stops within one wave of one batch (about a fifth of a
  // 320x240 pass), and on PoCL such batches trace as fast as whole images (README.md, "Looking at it live").
  // $RAYTREE_VIEW_BATCH overrides it (0: as large as the device allows, as render does).
  o.max_batch_pixels = kViewBatchPixels;
  if (const char* b = std::getenv("RAYTREE_VIEW_BATCH")) o.max_batch_pixels = size_t(std::atoll(b));
  state_.camera = explicit_camera(scene_.camera, width_, height_);
  state_.depth = o.max_depth >= 0 ? o.max_depth : scene_.ray_tree.max_depth;
  state_.spp = render_spp(scene_, o);
  state_.backend = options_.backend;
  last_good_backend_ = state_.backend;
  thread_ = std::thread([this] { run(); });
}

ViewerCore::~ViewerCore() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    quit_ = true;
    cancel_ = true;
  }
  wake_.notify_all();
  thread_.join();
}

CameraSpec ViewerCore::camera() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return state_.camera;
}

void ViewerCore::set_camera(const CameraSpec& c) {
  std::lock_guard<std::mutex> lock(mutex_);
  state_.camera = c;
  changed();
}

int ViewerCore::depth() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return state_.depth;
}

void ViewerCore::set_depth(int d) {
  std::lock_guard<std::mutex> lock(mutex_);
  state_.depth = std::clamp(d, 0, MAX_TREE_DEPTH);
  changed();
}

int ViewerCore::spp() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return state_.spp;
}

void ViewerCore::set_spp(int spp) {
  std::lock_guard<std::mutex> lock(mutex_);
  state_.spp = std::clamp(spp, 1, kMaxSpp);
  changed();
}

std::string ViewerCore::backend() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return state_.backend;
}

void ViewerCore::set_backend(const std::string& b) {
  std::lock_guard<std::mutex> lock(mutex_);
  state_.backend = b;
  changed();
}

unsigned long long ViewerCore::generation() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return generation_;
}

void ViewerCore::pick(int x, int y) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    picks_.emplace_back(x, y);
  }
  wake_.notify_all();
}

ViewFrame ViewerCore::frame() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return frame_;
}

ViewPick ViewerCore::last_pick() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return pick_;
}

std::string ViewerCore::error() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return error_;
}

bool ViewerCore::fatal() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return fatal_;
}

int ViewerCore::exit_code() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return exit_code_;
}

void ViewerCore::changed() {
  ++generation_;
  cancel_ = true;  // the pass in flight, if any, stops at its next wave or row
  wake_.notify_all();
}

void ViewerCore::notify() {
  if (options_.on_update) options_.on_update();
}

void ViewerCore::answer_pick(const State& s, int x, int y) {
  scene_.camera = s.camera;
  PickOptions po;
  po.backend = s.backend;
  po.device = options_.render.device;
  po.width = width_;
  po.height = height_;
  po.kernel_cache = options_.render.kernel_cache;
  ViewPick p;
  auto t0 = std::chrono::steady_clock::now();
  try {
    std::vector<Pick> picks = pick_pixels(scene_, {PixelCoord{x, y}}, po);
    std::string text = format_picks(scene_, picks, false);
    std::fputs(text.c_str(), options_.out);
    std::fflush(options_.out);
    p.hit = picks[0].hit.prim != PRIM_NONE;
    p.object = p.hit ? picks[0].hit.object : NO_INDEX;
    p.line = text.substr(0, text.find('\n'));
    if (p.hit) p.object_name = object_name(scene_, p.object);
  } catch (const std::exception& e) {
    p.line = std::string("pick failed: ") + e.what();
    std::fprintf(stderr, "raytree view: %s\n", p.line.c_str());
  }
  p.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    p.serial = pick_.serial + 1;
    pick_ = p;
  }
  notify();
}

namespace {

// `img` of (w + 1) / 2 x (h + 1) / 2 pixels scaled up to w x h, each pixel copied to its 2x2 block.
template <class T>
std::vector<T> double_size(const std::vector<T>& v, size_t per_pixel, int w, int h) {
  int hw = (w + 1) / 2;
  std::vector<T> out(size_t(w) * size_t(h) * per_pixel);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (size_t k = 0; k < per_pixel; ++k)
        out[(size_t(y) * size_t(w) + size_t(x)) * per_pixel + k] =
            v[(size_t(y / 2) * size_t(hw) + size_t(x / 2)) * per_pixel + k];
  return out;
}

}  // namespace

void ViewerCore::run() {
  std::unique_ptr<OpenClRenderer> opencl;  // made on first use, kept until the viewer closes
  std::unique_ptr<EmbreeRenderer> embree;
  Accumulation acc;
  std::shared_ptr<const GBuffer> gbuffer;
  std::vector<int> order;
  unsigned long long acc_generation = 0;
  bool preview = false;       // the next pass is the preview of a new generation
  double full_pass_ms = 0.0;  // the last full-resolution pass's time
  std::unique_lock<std::mutex> lock(mutex_);
  while (!quit_) {
    if (!picks_.empty()) {
      auto [x, y] = picks_.front();
      picks_.erase(picks_.begin());
      State s = state_;
      lock.unlock();
      answer_pick(s, x, y);
      lock.lock();
      continue;
    }
    if (acc_generation != generation_) {
      acc_generation = generation_;
      acc.reset(width_, height_, state_.spp);
      order = progressive_order(state_.spp);
      gbuffer.reset();
      preview = full_pass_ms > kPreviewAboveMs && width_ > 1 && height_ > 1;
    }
    if (fatal_ || acc.done()) {
      wake_.wait(lock);
      continue;
    }
    State s = state_;
    unsigned long long generation = generation_;
    cancel_ = false;
    lock.unlock();

    RenderOptions o = options_.render;
    o.max_depth = s.depth;
    o.spp = s.spp;
    o.sample_index = order[size_t(acc.passes())];
    bool is_preview = preview;
    if (is_preview) {  // one regular sample per pixel at half the size: the centre of each 2x2 block
      o.width = (width_ + 1) / 2, o.height = (height_ + 1) / 2;
      o.spp = 1, o.sampling = int(SAMPLING_REGULAR), o.sample_index = -1;
    }
    std::shared_ptr<GBuffer> pass_gbuffer = acc.passes() == 0 ? std::make_shared<GBuffer>() : nullptr;
    if (pass_gbuffer) pass_gbuffer->origin = scene_.origin;  // AOV P (display, S) in world coordinates
    o.gbuffer = pass_gbuffer.get();
    o.cancel = &cancel_;
    RenderStats stats;
    Image pass;
    std::string error;
    int code = 0;
    try {
      scene_.camera = s.camera;
      if (s.backend == "embree") {
        if (!embree) embree = std::make_unique<EmbreeRenderer>(scene_);
        pass = embree->render(o, &stats);
      } else {
        if (!opencl) opencl = std::make_unique<OpenClRenderer>(scene_, o.device);
        pass = opencl->render(o, &stats);
      }
    } catch (const RenderCancelled&) {
      lock.lock();
      continue;
    } catch (const InputError& e) {
      error = e.what(), code = 2;
    } catch (const std::exception& e) {
      error = e.what(), code = 1;
    }

    lock.lock();
    if (!error.empty()) {
      if (error_.empty()) error_ = error;
      // Bad options, or a failure before any frame, end the viewer; a backend that fails later is switched back.
      if (code == 2 || frame_.serial == 0 || s.backend == last_good_backend_) {
        fatal_ = true;
        exit_code_ = code;
      } else {
        std::fprintf(stderr, "raytree view: the %s backend failed (%s); back to %s\n", s.backend.c_str(), error.c_str(),
                     last_good_backend_.c_str());
        error_.clear();
        state_.backend = last_good_backend_;
        changed();
      }
      lock.unlock();
      notify();
      lock.lock();
      continue;
    }
    if (generation != generation_) continue;  // the state changed during the pass: its samples are stale
    last_good_backend_ = s.backend;
    ViewFrame f;
    f.preview = is_preview;
    if (is_preview) {
      preview = false;
      Image big;
      big.width = width_, big.height = height_, big.rgb = double_size(pass.rgb, 3, width_, height_);
      auto big_gbuffer = std::make_shared<GBuffer>();
      big_gbuffer->width = width_, big_gbuffer->height = height_;
      big_gbuffer->origin = pass_gbuffer->origin;
      big_gbuffer->samples = double_size(pass_gbuffer->samples, 1, width_, height_);
      f.image = std::make_shared<const Image>(std::move(big));
      f.gbuffer = big_gbuffer;
    } else {
      full_pass_ms = stats.render_ms;
      acc.add(pass);
      if (pass_gbuffer) gbuffer = pass_gbuffer;
      f.image = std::make_shared<const Image>(acc.image());
      f.gbuffer = gbuffer;
    }
    f.serial = frame_.serial + 1;
    f.generation = generation;
    f.passes = acc.passes();
    f.spp = acc.spp();
    f.depth = s.depth;
    f.pass_ms = stats.render_ms;
    f.rays = stats.total_rays();
    f.mrays = stats.render_ms > 0.0 ? double(f.rays) / (stats.render_ms * 1e3) : 0.0;
    f.backend = s.backend;
    f.device = stats.device;
    frame_ = std::move(f);
    lock.unlock();
    notify();
    lock.lock();
  }
}

}  // namespace raytree
