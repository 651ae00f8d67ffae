// viewer.h: the part of raytree view that is neither a window nor a terminal: the scene, its camera and options,
// and the render thread that refines the image progressively. The render thread keeps one renderer per backend
// alive (OpenClRenderer, EmbreeRenderer: device, programs and the uploaded scene live across frames) and renders
// pass after pass (progressive.h: the G-buffer's sample first, with the G-buffer, then the others) until spp
// passes are in. Any change of camera or options starts over and cancels the pass in flight
// (RenderOptions::cancel), so input never queues behind a long frame; and where a full pass takes longer than
// kPreviewAboveMs, the first frame after a change is a preview at half the width and height (a quarter of the
// rays: one ray through each 2x2 block's centre, with its G-buffer), shown scaled up until the first pass is in. Picks
// go through raytree pick's own pick_pixels on the current backend, between passes; the pick is printed on stdout as
// `raytree pick` prints it. Every public member is safe to call from the UI thread while the render thread runs.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "app/view/progressive.h"
#include "query/pick.h"
#include "render/gbuffer.h"
#include "render/render.h"

namespace raytree {

// Passes slower than this get a half-resolution preview after each change.
constexpr double kPreviewAboveMs = 25.0;
// The most pixels per batch of a pass (RenderOptions::max_batch_pixels).
constexpr size_t kViewBatchPixels = 16384;

struct ViewOptions {
  RenderOptions render;             // the command line's (width, height and spp resolved)
  std::string backend = "opencl";   // or "embree"; a key switches
  FILE* out = stdout;               // where picks are printed
  std::function<void()> on_update;  // called on the render thread after each new frame, pick or error
};

// A frame as the UI shows it: the accumulation so far and the G-buffer of its first pass.
struct ViewFrame {
  unsigned long long serial = 0;      // counts the frames published; 0: none yet
  unsigned long long generation = 0;  // the state (camera, options) it shows (ViewerCore::generation)
  std::shared_ptr<const Image> image;
  std::shared_ptr<const GBuffer> gbuffer;
  int passes = 0, spp = 1, depth = 0;
  bool preview = false;         // a half-resolution preview, scaled up (passes is 0)
  double pass_ms = 0.0;         // the last pass's render time
  double mrays = 0.0;           // its rays per microsecond
  unsigned long long rays = 0;  // its rays
  std::string backend, device;
};

// The last pick: what pick_pixels found, and its line as raytree pick prints it.
struct ViewPick {
  unsigned long long serial = 0;  // counts the picks answered; 0: none yet
  bool hit = false;
  uint object = NO_INDEX;
  std::string line;  // "X Y: object ..." or "X Y: miss", without the newline
  std::string object_name;
  double ms = 0.0;  // how long pick_pixels took
};

class ViewerCore {
 public:
  ViewerCore(Scene scene, ViewOptions options);  // starts the render thread
  ~ViewerCore();                                 // cancels the pass in flight and joins the thread
  ViewerCore(const ViewerCore&) = delete;
  ViewerCore& operator=(const ViewerCore&) = delete;

  const Scene& scene() const { return scene_; }  // its camera is the render thread's: read camera() instead
  int width() const { return width_; }
  int height() const { return height_; }

  // The state a frame is rendered from; each change restarts the accumulation and bumps generation().
  CameraSpec camera() const;
  void set_camera(const CameraSpec& c);
  int depth() const;  // the ray tree's depth limit
  void set_depth(int d);
  int spp() const;  // the samples the accumulation refines to (a square)
  void set_spp(int spp);
  std::string backend() const;
  void set_backend(const std::string& b);
  unsigned long long generation() const;

  void pick(int x, int y);  // answered between passes: printed, then in last_pick()

  // The latest frame (its serial 0 before the first) and pick.
  ViewFrame frame() const;
  ViewPick last_pick() const;
  // The first error of a render, "" if none; fatal() tells whether it stopped the viewer (a failure before any frame,
  // or bad options), else the viewer went back to the backend that worked.
  std::string error() const;
  bool fatal() const;
  int exit_code() const;  // 2 for bad input, 1 for a runtime failure

 private:
  struct State {
    CameraSpec camera;
    int depth = 0, spp = 1;
    std::string backend;
  };
  void run();
  void changed();  // with mutex_ held
  void answer_pick(const State& s, int x, int y);
  void notify();

  Scene scene_;  // camera written by the render thread only, before each pass
  ViewOptions options_;
  int width_ = 0, height_ = 0;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  State state_;
  unsigned long long generation_ = 1;
  std::vector<std::pair<int, int>> picks_;  // pending
  ViewFrame frame_;
  ViewPick pick_;
  std::string error_, last_good_backend_;
  bool fatal_ = false;
  int exit_code_ = 0;
  bool quit_ = false;
  std::atomic<bool> cancel_{false};
  std::thread thread_;
};

}  // namespace raytree
