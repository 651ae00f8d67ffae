// errors.h: the kinds of failure raytree reports and the exit code each maps to (InputError -> 2, RuntimeError -> 1).
// They are the public API's (host/include/raytree/errors.h, installed with the library), so what a loader throws is
// what a program using the library catches.
#pragma once

#include "raytree/errors.h"
