// view.h: `raytree view SCENE [render options]`: the scene live, in a window (SDL2, software renderer:
// view_window.cpp) or in the terminal (--terminal: view_terminal.cpp), refined progressively (viewer.h), moved
// and picked with the mouse and keys (view_controls.h). README.md, "Looking at it live", is its manual.
#pragma once

#include <chrono>
#include <string>

#include "render/render.h"

namespace raytree {

struct ViewArgs {
  std::string scene_name;  // for the title
  RenderOptions render;    // the render options of the command line (size, depth, spp, ...)
  std::string backend = "opencl";
  uint aovs = 0;                               // --aov: the display modes offered and what S saves; 0: every mode
  std::string save_path = "raytree-view.png";  // -o
  bool terminal = false;                       // --terminal
  std::string colors = "auto";                 // --colors (terminal)
  bool timings = false;                        // --timings or $RAYTREE_VIEW_TIMINGS: a line per frame on stderr
  bool benchmark = false;                      // --benchmark: measure, print and quit (view_window.cpp)
  int benchmark_moves = 20;
  std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now();  // the process's start
};

// Runs the viewer until Esc or the window closes; returns the exit code. InputError for bad options.
int run_view(Scene scene, ViewArgs args);

// Whether this raytree has a window: SDL2 was found when it was configured.
bool view_has_window();

// The window front end (view_window.cpp); without SDL2 it throws RuntimeError saying so.
struct ViewOptions;
struct ViewUiOptions;
int run_view_window(Scene scene, ViewOptions options, const ViewUiOptions& ui, const ViewArgs& args);

// The terminal front end (view_terminal.cpp).
int run_view_terminal(Scene scene, ViewOptions options, ViewUiOptions ui, const ViewArgs& args);

}  // namespace raytree
