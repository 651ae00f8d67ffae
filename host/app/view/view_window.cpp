// view_window.cpp: raytree view's window (sdl_window.h: SDL2's software renderer, the image shown 1:1, so a
// screenshot of the window is the image), the status in its title. The render thread wakes the event loop
// whenever it publishes a frame or a pick. With --timings each frame shown prints a line on stderr; --benchmark
// drives the window itself (the first frame, the passes to convergence, then mouse drags pushed as window events
// and handled as the user's would be) and prints the figures of README.md's "Looking at it live". Without SDL2 at
// configure time, run_view_window says so.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <vector>

#include "app/view/view.h"
#include "app/view/view_controls.h"
#include "util/errors.h"
#if RAYTREE_HAVE_SDL2
#include "app/view/sdl_window.h"
#endif

namespace raytree {

#if !RAYTREE_HAVE_SDL2

bool view_has_window() { return false; }

int run_view_window(Scene, ViewOptions, const ViewUiOptions&, const ViewArgs&) {
  throw RuntimeError(
      "this raytree was built without a window: SDL2 (Debian libsdl2-dev) was missing when it was configured; "
      "install it and configure again, or use raytree view --terminal");
}

#else

bool view_has_window() { return true; }

namespace {

using Clock = std::chrono::steady_clock;

double ms_between(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// --benchmark: what it measures, in the order it goes.
struct Benchmark {
  enum Phase { FIRST_FRAME, CONVERGING, MOVING, DONE } phase = FIRST_FRAME;
  double first_frame_ms = 0.0, first_frame_from_start_ms = 0.0, first_pass_ms = 0.0, converged_ms = 0.0;
  std::vector<double> pass_ms, pass_mrays, latency_ms;
  int moves_pushed = 0, previews = 0;
};

}  // namespace

int run_view_window(Scene scene, ViewOptions options, const ViewUiOptions& ui, const ViewArgs& args) {
  auto [w, h] = render_size(scene, options.render);
  std::string name = std::filesystem::path(args.scene_name).filename().string();
  SdlWindow window("raytree view: " + name, w, h);
  Clock::time_point opened = Clock::now();
  options.on_update = [&window] { window.wake(); };
  ViewerCore core(std::move(scene), std::move(options));
  ViewControls controls(core, ui);

  struct {
    int button = 0;
    bool pan = false, moved = false;
    int x0 = 0, y0 = 0, x = 0, y = 0;
  } drag;
  // The earliest input not shown yet, and the generation it made: a frame of that generation or a later one ends
  // its latency.
  bool input_pending = false;
  Clock::time_point input_time;
  unsigned long long input_generation = 0;
  auto input = [&](auto&& action) {
    if (!input_pending) input_pending = true, input_time = Clock::now(), input_generation = 0;
    bool keep = action();
    if (!input_generation) input_generation = core.generation();
    return keep;
  };

  Benchmark bench;
  unsigned long long shown_serial = 0, shown_pick = 0;
  int shown_mode = -1;
  bool running = true, dirty = true;
  int code = 0;
  while (running) {
    WindowEvent e;
    for (bool got = window.wait(e, 100); got && running; got = window.poll(e)) {
      switch (e.type) {
        case WindowEvent::QUIT:
          running = false;
          break;
        case WindowEvent::EXPOSED:
          dirty = true;
          break;
        case WindowEvent::KEY:
          running = input([&] { return controls.key(e.key); });
          break;
        case WindowEvent::BUTTON_DOWN:
          if (drag.button) break;
          drag.button = e.button;
          drag.pan = e.button != 1 || e.shift;
          drag.moved = false;
          drag.x0 = drag.x = e.x, drag.y0 = drag.y = e.y;
          break;
        case WindowEvent::MOTION:
          if (!drag.button) break;
          if (std::abs(e.x - drag.x0) + std::abs(e.y - drag.y0) > 3) drag.moved = true;
          if (!drag.moved) break;
          input([&] {
            if (drag.pan)
              controls.pan_drag(e.x - drag.x, e.y - drag.y);
            else
              controls.orbit_drag(e.x - drag.x, e.y - drag.y);
            return true;
          });
          drag.x = e.x, drag.y = e.y;
          break;
        case WindowEvent::BUTTON_UP:
          if (e.button != drag.button) break;
          if (!drag.moved && drag.button == 1) controls.click(drag.x0, drag.y0);
          drag.button = 0;
          break;
        case WindowEvent::WHEEL:
          input([&] {
            controls.wheel(e.wheel, e.shift);
            return true;
          });
          break;
        default:
          break;
      }
    }
    if (core.fatal()) {
      std::fprintf(stderr, "raytree: %s\n", core.error().c_str());
      code = core.exit_code();
      break;
    }
    ViewFrame f = core.frame();
    ViewPick p = core.last_pick();
    if (!running || !(dirty || f.serial != shown_serial || p.serial != shown_pick || controls.mode() != shown_mode))
      continue;
    if (args.timings && p.serial != shown_pick)
      std::fprintf(stderr, "view-timing: pick answered in %.1f ms: %s\n", p.ms, p.line.c_str());
    window.present(controls.display(f, p).data());
    Clock::time_point now = Clock::now();
    bool new_frame = f.serial != shown_serial && f.serial != 0;
    shown_serial = f.serial, shown_pick = p.serial, shown_mode = controls.mode(), dirty = false;
    window.set_title("raytree view: " + name + " | " + controls.status(f, p));
    if (!new_frame) continue;
    double latency = -1.0;
    if (input_pending && input_generation && f.generation >= input_generation) {
      latency = ms_between(input_time, now);
      input_pending = false;
    }
    if (args.timings) {
      std::string since_input = latency >= 0 ? ", " + std::to_string(latency) + " ms after the input" : "";
      std::fprintf(stderr,
                   "view-timing: frame %llu, %d/%d spp, pass %.2f ms, %.2f Mrays/s, %s, shown %.1f ms after the window "
                   "opened%s\n",
                   f.serial, f.passes, f.spp, f.pass_ms, f.mrays, f.backend.c_str(), ms_between(opened, now),
                   since_input.c_str());
    }
    if (!args.benchmark) continue;
    if (bench.phase == Benchmark::FIRST_FRAME) {
      bench.first_frame_ms = ms_between(opened, now);
      bench.first_frame_from_start_ms = ms_between(args.start, now);
      bench.first_pass_ms = f.pass_ms;
      bench.phase = Benchmark::CONVERGING;
    }
    if (bench.phase == Benchmark::CONVERGING) {
      if (f.passes > 1) bench.pass_ms.push_back(f.pass_ms), bench.pass_mrays.push_back(f.mrays);
      if (f.passes < f.spp) continue;
      bench.converged_ms = ms_between(opened, now);
      bench.phase = Benchmark::MOVING;
    } else if (bench.phase == Benchmark::MOVING && latency >= 0) {
      bench.latency_ms.push_back(latency);
      bench.previews += f.preview;
    }
    if (bench.phase != Benchmark::MOVING || input_pending) continue;
    if (bench.moves_pushed == args.benchmark_moves) {
      window.push_mouse(WindowEvent::BUTTON_UP, 1, w / 2 + 8 * bench.moves_pushed, h / 2);
      bench.phase = Benchmark::DONE;
      running = false;
      continue;
    }
    // A drag by 8 pixels, pushed just after a frame was shown: the next pass is in flight, and is cancelled.
    if (bench.moves_pushed == 0) window.push_mouse(WindowEvent::BUTTON_DOWN, 1, w / 2, h / 2);
    window.push_mouse(WindowEvent::MOTION, 0, w / 2 + 8 * (bench.moves_pushed + 1), h / 2);
    bench.moves_pushed++;
  }
  if (bench.phase == Benchmark::DONE) {
    ViewFrame f = core.frame();
    double worst = bench.latency_ms.empty() ? 0.0 : *std::max_element(bench.latency_ms.begin(), bench.latency_ms.end());
    std::printf("benchmark: %s at %dx%d, %d spp, %s on %s\n", name.c_str(), w, h, f.spp, f.backend.c_str(),
                f.device.c_str());
    std::printf("first frame: %.1f ms after the window opened (%.1f ms after raytree started; its pass %.2f ms)\n",
                bench.first_frame_ms, bench.first_frame_from_start_ms, bench.first_pass_ms);
    std::printf("frame (one pass, 1 sample per pixel): median %.2f ms, %.2f Mrays/s, over %zu passes\n",
                median(bench.pass_ms), median(bench.pass_mrays), bench.pass_ms.size());
    std::printf("converged (%d spp): %.1f ms after the window opened\n", f.spp, bench.converged_ms);
    std::printf(
        "mouse move to updated frame: median %.1f ms, max %.1f ms, over %zu moves (%d shown first as previews)\n",
        median(bench.latency_ms), worst, bench.latency_ms.size(), bench.previews);
  }
  return code;
}

#endif

}  // namespace raytree
