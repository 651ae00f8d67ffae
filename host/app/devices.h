// devices.h: `raytree devices`: every OpenCL platform and device with its properties and the device profile raytree
// uses on it; `--check`: per device, build the kernels, render small scenes on it and on the Embree path and
// compare them (ok, or what failed); `--profile`: the Mrays/s of every traversal and work-group size on a scene,
// the figures behind the profile's choices.
#pragma once

#include <string>
#include <vector>

namespace raytree {

struct DevicesOptions {
  bool check = false, profile = false;
  std::vector<std::string> scenes;  // --check: the scenes to render (default: a small built-in one); --profile: one
  std::string device;               // only this device (P:D or a name substring); default: every device
  std::string max_size = "32x24";   // --check: each scene's size, scaled down to fit
  std::string precision = "both";   // --check: float, double, or both (double where the device has fp64)
  int width = 512, height = 512;    // --profile: the camera rays
  int runs = 5;                     // --profile: timed runs per choice (the median)
  std::string json_path;            // --profile: also write the figures here
};

// argv: the command line, rerun once per device (with --device P:D) by --check without --device, so that a driver
// that crashes fails its own device only. Returns the exit code: 1 if a device failed the check.
int cmd_devices(const DevicesOptions& o, int argc, char** argv);

}  // namespace raytree
