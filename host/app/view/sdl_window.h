// sdl_window.h: the SDL2 calls of raytree view's window behind plain types. SDL's headers pull in <math.h>, whose
// global functions clash with kernels/compat.h's, so only sdl_window.cpp includes them. The window uses SDL's
// software renderer (no GPU, no OpenGL) and shows an image 1:1, one window pixel per image pixel.
#pragma once

#include <string>

namespace raytree {

struct WindowEvent {
  enum Type { NONE, QUIT, EXPOSED, KEY, BUTTON_DOWN, BUTTON_UP, MOTION, WHEEL, WAKE } type = NONE;
  int key = 0;         // KEY: ASCII or a ViewKey (view_keys.h); 0 for keys raytree view does not use
  int button = 0;      // BUTTON_*: 1 left, 2 middle, 3 right
  int x = 0, y = 0;    // the mouse, in window pixels
  float wheel = 0.0f;  // WHEEL: clicks away from the user (positive: toward the scene)
  bool shift = false;  // Shift held
};

class SdlWindow {
 public:
  SdlWindow(const std::string& title, int width, int height);  // RuntimeError if SDL cannot open it
  ~SdlWindow();
  SdlWindow(const SdlWindow&) = delete;
  SdlWindow& operator=(const SdlWindow&) = delete;
  bool wait(WindowEvent& e, int timeout_ms);  // false if none came in time
  bool poll(WindowEvent& e);                  // false if none is waiting
  void present(const unsigned char* rgb);     // width x height 8-bit RGB, row by row
  void set_title(const std::string& title);
  void wake();  // from any thread: wait() returns a WAKE event
  // A mouse event as if the user made it (raytree view --benchmark): BUTTON_DOWN, BUTTON_UP or MOTION.
  void push_mouse(WindowEvent::Type type, int button, int x, int y);

 private:
  bool translate(const void* sdl_event, WindowEvent& e);
  void release();
  void* window_ = nullptr;
  void* renderer_ = nullptr;
  void* texture_ = nullptr;
  int width_ = 0, height_ = 0, buttons_ = 0;
  unsigned wake_event_ = 0;
};

}  // namespace raytree
