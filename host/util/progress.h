// progress.h: a one-line progress indicator on stderr, shown only on a terminal and only once a render has
// run for about a second; it erases itself when done.
#pragma once

#include <chrono>
#include <mutex>

namespace raytree {

class Progress {
 public:
  explicit Progress(bool enabled);
  ~Progress();
  void update(double fraction);  // 0..1; safe to call from several threads

 private:
  std::mutex mutex_;
  bool enabled_, shown_ = false;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace raytree
