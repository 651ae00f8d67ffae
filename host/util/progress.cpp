// progress.cpp: see progress.h.
#include "util/progress.h"

#include <unistd.h>
#include <cstdio>

namespace raytree {

Progress::Progress(bool enabled) : enabled_(enabled && ::isatty(2)), start_(std::chrono::steady_clock::now()) {}

Progress::~Progress() {
  if (shown_) std::fprintf(stderr, "\r%40s\r", "");
}

void Progress::update(double fraction) {
  if (!enabled_) return;
  std::lock_guard<std::mutex> lock(mutex_);
  double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  if (s < 1.0) return;
  shown_ = true;
  std::fprintf(stderr, "\rrendering: %5.1f%% (%.1f s)", 100.0 * fraction, s);
  std::fflush(stderr);
}

}  // namespace raytree
