// atomic_file.h: text outputs written whole or not at all: into a temporary file beside the target, then
// renamed over it, so a failing or interrupted run never leaves a partial file and an existing output is
// replaced only on success.
#pragma once

#include <string>

namespace raytree {

// A suffix for a temporary file that no other writer uses at the same time: the host name, the process id and a
// number counted up in the process (threads of one process, and processes of two hosts sharing a folder, such as the
// render farm's kernel cache, never write into one temporary file).
std::string unique_temp_suffix();

// Whether path names something other than a regular file or a folder: a device, a pipe or a socket (/dev/null,
// /dev/stdout, a FIFO), which a rename would replace.
bool is_special_file(const std::string& path);

// Throws RuntimeError "PATH: cannot write WHAT[: reason]"; nothing is left behind. A special file (is_special_file) is
// written in place, as a stream: there is no whole-or-nothing on a pipe.
void write_file_atomically(const std::string& path, const std::string& contents, const std::string& what);

}  // namespace raytree
