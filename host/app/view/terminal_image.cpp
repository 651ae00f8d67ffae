// terminal_image.cpp: see terminal_image.h.
#include "app/view/terminal_image.h"

#include <sys/ioctl.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "util/errors.h"

namespace raytree {
namespace {

std::string env(const char* name) {
  const char* v = std::getenv(name);
  return v ? v : "";
}

// The xterm cube's levels.
constexpr int kCube[6] = {0, 95, 135, 175, 215, 255};

int nearest_cube(int v) {
  int best = 0;
  for (int i = 1; i < 6; ++i)
    if (std::abs(kCube[i] - v) < std::abs(kCube[best] - v)) best = i;
  return best;
}

int dist2(int r, int g, int b, const unsigned char* c) {
  return (r - c[0]) * (r - c[0]) + (g - c[1]) * (g - c[1]) + (b - c[2]) * (b - c[2]);
}

std::string sgr_colour(bool fg, const unsigned char* c, TermColors mode) {
  char buf[32];
  if (mode == TermColors::truecolor)
    std::snprintf(buf, sizeof buf, "\x1b[%d;2;%d;%d;%dm", fg ? 38 : 48, c[0], c[1], c[2]);
  else
    std::snprintf(buf, sizeof buf, "\x1b[%d;5;%dm", fg ? 38 : 48, xterm256_index(c));
  return buf;
}

}  // namespace

TermColors detect_term_colors() {
  std::string ct = env("COLORTERM"), term = env("TERM");
  if (ct == "truecolor" || ct == "24bit") return TermColors::truecolor;
  if (term.find("256") != std::string::npos) return TermColors::xterm256;
  return TermColors::ascii;
}

TermColors parse_term_colors(const std::string& name) {
  if (name == "auto") return detect_term_colors();
  if (name == "24bit" || name == "truecolor") return TermColors::truecolor;
  if (name == "256") return TermColors::xterm256;
  if (name == "ascii") return TermColors::ascii;
  throw InputError("--colors must be auto, 24bit, 256 or ascii, not '" + name + "'");
}

TermSize terminal_size(int fd) {
  TermSize s;
  winsize ws{};
  if (ioctl(fd, TIOCGWINSZ, &ws) == 0 && ws.ws_col > 0 && ws.ws_row > 0) {
    s.cols = ws.ws_col, s.rows = ws.ws_row;
    return s;
  }
  int c = std::atoi(env("COLUMNS").c_str()), r = std::atoi(env("LINES").c_str());
  if (c > 0) s.cols = c;
  if (r > 0) s.rows = r;
  return s;
}

std::pair<int, int> fit_to_terminal(int w, int h, int cols, int rows) {
  long long W = w, H = h, C = cols, R = 2LL * rows;
  if (W <= C && H <= R) return {w, h};
  if (W * R >= H * C) return {cols, int(std::max(1LL, H * C / W))};  // the width binds
  return {int(std::max(1LL, W * R / H)), int(R)};
}

std::vector<unsigned char> resize_rgb8(const std::vector<unsigned char>& rgb, int w, int h, int w2, int h2) {
  if (w == w2 && h == h2) return rgb;
  std::vector<unsigned char> out(3 * size_t(w2) * size_t(h2));
  for (int y = 0; y < h2; ++y) {
    int y0 = int((long long)y * h / h2), y1 = std::max(y0 + 1, int((long long)(y + 1) * h / h2));
    for (int x = 0; x < w2; ++x) {
      int x0 = int((long long)x * w / w2), x1 = std::max(x0 + 1, int((long long)(x + 1) * w / w2));
      unsigned sum[3] = {0, 0, 0};
      for (int j = y0; j < y1; ++j)
        for (int i = x0; i < x1; ++i)
          for (int k = 0; k < 3; ++k) sum[k] += rgb[3 * (size_t(j) * size_t(w) + size_t(i)) + size_t(k)];
      unsigned n = unsigned((x1 - x0) * (y1 - y0));
      for (int k = 0; k < 3; ++k) out[3 * (size_t(y) * size_t(w2) + size_t(x)) + size_t(k)] = (sum[k] + n / 2) / n;
    }
  }
  return out;
}

int xterm256_index(const unsigned char* c) {
  int r = nearest_cube(c[0]), g = nearest_cube(c[1]), b = nearest_cube(c[2]);
  int cube = 16 + 36 * r + 6 * g + b;
  int cube_d = dist2(kCube[r], kCube[g], kCube[b], c);
  int mean = (c[0] + c[1] + c[2]) / 3;
  int grey = std::clamp((mean - 8 + 5) / 10, 0, 23);  // levels 8, 18, ... 238
  int level = 8 + 10 * grey;
  return dist2(level, level, level, c) < cube_d ? 232 + grey : cube;
}

std::string terminal_image(const unsigned char* rgb, int w, int h, TermColors mode) {
  static const char kRamp[] = " .:-=+*#%@";
  std::string out;
  for (int y = 0; y < h; y += 2) {
    std::string fg, bg;
    for (int x = 0; x < w; ++x) {
      const unsigned char* top = &rgb[3 * (size_t(y) * size_t(w) + size_t(x))];
      const unsigned char* bottom = y + 1 < h ? top + 3 * size_t(w) : nullptr;
      if (mode == TermColors::ascii) {
        double l = 0.2126 * top[0] + 0.7152 * top[1] + 0.0722 * top[2];
        if (bottom) l = 0.5 * (l + 0.2126 * bottom[0] + 0.7152 * bottom[1] + 0.0722 * bottom[2]);
        out += kRamp[std::clamp(int(l / 256.0 * 10.0), 0, 9)];
        continue;
      }
      std::string f = sgr_colour(true, top, mode), b = bottom ? sgr_colour(false, bottom, mode) : "\x1b[49m";
      if (f != fg) out += f, fg = f;
      if (b != bg) out += b, bg = b;
      out += "\xe2\x96\x80";  // U+2580 UPPER HALF BLOCK
    }
    out += mode == TermColors::ascii ? "\n" : "\x1b[0m\n";
  }
  return out;
}

}  // namespace raytree
