// errors.h: the three kinds of failure raytree reports, and the exit code each maps to.
//   InputError   -> exit 2: bad usage or bad input (a scene or mesh that is missing, unreadable or wrong).
//   RuntimeError -> exit 1: no usable device, a device error, an output that cannot be written.
// Messages name the file, the place (line or JSON path) and what is wrong.
#pragma once

#include <stdexcept>
#include <string>

namespace raytree {

struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct RuntimeError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace raytree
