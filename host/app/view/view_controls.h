// view_controls.h: what raytree view's keys and mouse do, and what it shows, the same in the window
// (view_window.cpp) and in the terminal (view_terminal.cpp): they only translate their events into these calls
// and draw display(). The key table is key_help() (README.md, "Looking at it live").
#pragma once

#include <cstdio>
#include <string>
#include <vector>

#include "app/view/view_keys.h"
#include "app/view/viewer.h"

namespace raytree {

struct ViewUiOptions {
  uint aovs = 0;                               // the AOV display modes offered (--aov); 0: every AOV
  std::string save_path = "raytree-view.png";  // S writes here (-o)
  FILE* out = stdout;                          // the camera, saves and help are printed here
};

class ViewControls {
 public:
  ViewControls(ViewerCore& core, ViewUiOptions options);

  bool key(int key);                    // false: quit
  void orbit_drag(int dx, int dy);      // mouse motion in pixels, a button held
  void pan_drag(int dx, int dy);        // the point under the mouse follows it
  void wheel(float clicks, bool zoom);  // dolly (zoom: the field of view instead); positive: closer
  void click(int x, int y);             // pick

  int mode() const { return mode_; }
  bool set_mode(int mode);  // false if the mode is not offered
  // The frame in the current display mode (the image until the G-buffer comes), with the picked object outlined.
  std::vector<unsigned char> display(const ViewFrame& f, const ViewPick& p) const;
  // One line: samples so far, pass time, Mrays/s, backend and device, the mode and the last pick.
  std::string status(const ViewFrame& f, const ViewPick& p) const;
  void save(const ViewFrame& f);
  static const char* key_help();
  // The last line printed (camera, save), for a front end without a console of its own to show.
  std::string message() const { return message_; }

 private:
  void move(const CameraSpec& c) { core_.set_camera(c); }
  ViewerCore& core_;
  ViewUiOptions options_;
  CameraSpec home_;
  int mode_ = 0;
  std::string message_;
};

}  // namespace raytree
