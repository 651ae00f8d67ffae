// raytree/errors.h: the two kinds of failure raytree reports, public (installed as include/raytree/errors.h) and
// thrown by every part of raytree, the library's API and the CLI alike (host/util/errors.h includes this file):
//   InputError   -> exit 2: bad usage or bad input (a scene or mesh that is missing, unreadable or wrong, bad arrays).
//   RuntimeError -> exit 1: no usable device, a device error, an output that cannot be written.
// Messages name the file, the place (line or JSON path) and what is wrong: what the CLI prints after "raytree: ".
#pragma once

#include <stdexcept>
#include <string>

namespace raytree {

// Visible from the shared library (built with hidden symbols), so a program catches the library's own type.
struct __attribute__((visibility("default"))) InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct __attribute__((visibility("default"))) RuntimeError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace raytree
