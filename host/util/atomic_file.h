// atomic_file.h: text outputs written whole or not at all: into a temporary file beside the target, then
// renamed over it, so a failing or interrupted run never leaves a partial file and an existing output is
// replaced only on success.
#pragma once

#include <string>

namespace raytree {

// Throws RuntimeError "PATH: cannot write WHAT[: reason]"; nothing is left behind.
void write_file_atomically(const std::string& path, const std::string& contents, const std::string& what);

}  // namespace raytree
