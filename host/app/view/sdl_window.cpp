// sdl_window.cpp: see sdl_window.h. Compiled only where SDL2 was found (host/CMakeLists.txt).
#include "app/view/sdl_window.h"

#include <SDL.h>

#include <cstdlib>

#include "app/view/view_keys.h"
#include "util/errors.h"

namespace raytree {
namespace {

int translate_key(const SDL_Keysym& k) {
  bool shift = (k.mod & KMOD_SHIFT) != 0, ctrl = (k.mod & KMOD_CTRL) != 0;
  switch (k.sym) {
    case SDLK_ESCAPE:
      return VKEY_ESCAPE;
    case SDLK_UP:
      return VKEY_UP;
    case SDLK_DOWN:
      return VKEY_DOWN;
    case SDLK_LEFT:
      return VKEY_LEFT;
    case SDLK_RIGHT:
      return VKEY_RIGHT;
    case SDLK_PAGEUP:
      return VKEY_PAGE_UP;
    case SDLK_PAGEDOWN:
      return VKEY_PAGE_DOWN;
    case SDLK_TAB:
      return VKEY_TAB;
    case SDLK_KP_PLUS:
      return '+';
    case SDLK_KP_MINUS:
      return '-';
  }
  if (ctrl && k.sym == SDLK_s) return VKEY_CTRL_S;
  if (ctrl || k.sym < 32 || k.sym >= 127) return 0;
  int c = int(k.sym);
  if (shift && c >= 'a' && c <= 'z') return c - 'a' + 'A';
  if (shift && c == '=') return '+';
  if (shift && c == '/') return '?';
  return c;
}

[[noreturn]] void fail(const std::string& what) {
  throw RuntimeError("cannot open a window (" + what + ": " + SDL_GetError() +
                     "); without a display, raytree view --terminal draws in the terminal");
}

}  // namespace

SdlWindow::SdlWindow(const std::string& title, int width, int height) : width_(width), height_(height) {
  SDL_SetHint(SDL_HINT_RENDER_DRIVER, "software");
  // No OpenGL behind the window either: by default SDL would show the software renderer's surface through an
  // accelerated renderer (Mesa's llvmpipe under Xvfb); the X11 framebuffer (XShm) is the software path.
  SDL_SetHint(SDL_HINT_FRAMEBUFFER_ACCELERATION, "0");
  // SDL's X11 keyboard probes IBus over D-Bus; without a session bus, libdbus would try to autolaunch one and keep
  // what it allocated for that to the end (LeakSanitizer reports it). raytree view takes no text input.
  if (!std::getenv("DBUS_SESSION_BUS_ADDRESS")) setenv("DBUS_SESSION_BUS_ADDRESS", "disabled:", 0);
  if (SDL_Init(SDL_INIT_VIDEO) != 0) fail("SDL_Init");
  // Without a display SDL falls back to its offscreen driver, whose window nobody sees: refuse it unless asked
  // for by name ($SDL_VIDEODRIVER, e.g. for --benchmark without X).
  std::string driver = SDL_GetCurrentVideoDriver() ? SDL_GetCurrentVideoDriver() : "";
  const char* asked = std::getenv("SDL_VIDEODRIVER");
  if ((driver == "offscreen" || driver == "dummy") && !(asked && driver == asked)) {
    SDL_Quit();
    throw RuntimeError(
        "cannot open a window: no display (DISPLAY and WAYLAND_DISPLAY are not set, so SDL found "
        "only its " +
        driver + " driver); raytree view --terminal draws in the terminal");
  }
  SDL_Window* w = SDL_CreateWindow(title.c_str(), SDL_WINDOWPOS_UNDEFINED, SDL_WINDOWPOS_UNDEFINED, width, height,
                                   SDL_WINDOW_SHOWN);
  window_ = w;
  if (!w) {
    SDL_Quit();
    fail("SDL_CreateWindow");
  }
  SDL_Renderer* r = SDL_CreateRenderer(w, -1, SDL_RENDERER_SOFTWARE);
  renderer_ = r;
  SDL_Texture* t =
      r ? SDL_CreateTexture(r, SDL_PIXELFORMAT_RGB24, SDL_TEXTUREACCESS_STREAMING, width, height) : nullptr;
  texture_ = t;
  if (!t) {
    std::string what = r ? "SDL_CreateTexture" : "SDL_CreateRenderer (software)";
    release();
    fail(what);
  }
  wake_event_ = SDL_RegisterEvents(1);
  SDL_SetRenderDrawColor(r, 0, 0, 0, 255);
  SDL_RenderClear(r);
  SDL_RenderPresent(r);
}

SdlWindow::~SdlWindow() { release(); }

void SdlWindow::release() {
  if (texture_) SDL_DestroyTexture(static_cast<SDL_Texture*>(texture_));
  if (renderer_) SDL_DestroyRenderer(static_cast<SDL_Renderer*>(renderer_));
  if (window_) SDL_DestroyWindow(static_cast<SDL_Window*>(window_));
  texture_ = renderer_ = window_ = nullptr;
  SDL_Quit();
}

bool SdlWindow::translate(const void* p, WindowEvent& e) {
  const SDL_Event& s = *static_cast<const SDL_Event*>(p);
  e = WindowEvent{};
  e.shift = (SDL_GetModState() & KMOD_SHIFT) != 0;
  switch (s.type) {
    case SDL_QUIT:
      e.type = WindowEvent::QUIT;
      return true;
    case SDL_WINDOWEVENT:
      if (s.window.event != SDL_WINDOWEVENT_EXPOSED) return false;
      e.type = WindowEvent::EXPOSED;
      return true;
    case SDL_KEYDOWN:
      e.type = WindowEvent::KEY;
      e.key = translate_key(s.key.keysym);
      return e.key != 0;
    case SDL_MOUSEBUTTONDOWN:
    case SDL_MOUSEBUTTONUP:
      e.type = s.type == SDL_MOUSEBUTTONDOWN ? WindowEvent::BUTTON_DOWN : WindowEvent::BUTTON_UP;
      e.button = s.button.button;
      e.x = s.button.x, e.y = s.button.y;
      return true;
    case SDL_MOUSEMOTION:
      e.type = WindowEvent::MOTION;
      e.x = s.motion.x, e.y = s.motion.y;
      return true;
    case SDL_MOUSEWHEEL:
      e.type = WindowEvent::WHEEL;
      e.wheel = float(s.wheel.y) * (s.wheel.direction == SDL_MOUSEWHEEL_FLIPPED ? -1.0f : 1.0f);
      return true;
  }
  if (s.type == wake_event_) {
    e.type = WindowEvent::WAKE;
    return true;
  }
  return false;
}

bool SdlWindow::wait(WindowEvent& e, int timeout_ms) {
  SDL_Event s;
  Uint32 until = SDL_GetTicks() + Uint32(timeout_ms);
  while (true) {
    int left = int(until - SDL_GetTicks());
    if (left <= 0 || !SDL_WaitEventTimeout(&s, left)) return false;
    if (translate(&s, e)) return true;
  }
}

bool SdlWindow::poll(WindowEvent& e) {
  SDL_Event s;
  while (SDL_PollEvent(&s))
    if (translate(&s, e)) return true;
  return false;
}

void SdlWindow::present(const unsigned char* rgb) {
  auto* r = static_cast<SDL_Renderer*>(renderer_);
  auto* t = static_cast<SDL_Texture*>(texture_);
  SDL_UpdateTexture(t, nullptr, rgb, 3 * width_);
  SDL_RenderClear(r);
  SDL_RenderCopy(r, t, nullptr, nullptr);
  SDL_RenderPresent(r);
}

void SdlWindow::set_title(const std::string& title) {
  SDL_SetWindowTitle(static_cast<SDL_Window*>(window_), title.c_str());
}

void SdlWindow::wake() {
  SDL_Event e{};
  e.type = wake_event_;
  SDL_PushEvent(&e);
}

void SdlWindow::push_mouse(WindowEvent::Type type, int button, int x, int y) {
  SDL_Event e{};
  if (type == WindowEvent::MOTION) {
    e.type = SDL_MOUSEMOTION;
    e.motion.x = x, e.motion.y = y;
    e.motion.state = buttons_;
  } else {
    e.type = type == WindowEvent::BUTTON_DOWN ? SDL_MOUSEBUTTONDOWN : SDL_MOUSEBUTTONUP;
    e.button.button = Uint8(button);
    e.button.state = type == WindowEvent::BUTTON_DOWN ? SDL_PRESSED : SDL_RELEASED;
    e.button.x = x, e.button.y = y;
    buttons_ = type == WindowEvent::BUTTON_DOWN ? (buttons_ | SDL_BUTTON(button)) : (buttons_ & ~SDL_BUTTON(button));
  }
  SDL_PushEvent(&e);
}

}  // namespace raytree
