// run_limits.cpp: see run_limits.h.
#include "util/run_limits.h"

#include "util/memory_files.h"

#include <filesystem>

#include "util/errors.h"

namespace raytree {

Limits& limits() {
  static Limits l;
  return l;
}

void check_image_size(int width, int height) {
  uint64_t pixels = uint64_t(width) * uint64_t(height);
  if (pixels <= limits().max_pixels) return;
  throw InputError("the image " + std::to_string(width) + "x" + std::to_string(height) + " has " +
                   std::to_string(pixels) + " pixels, more than the limit of " + std::to_string(limits().max_pixels) +
                   " (--max-pixels raises it)");
}

static std::string mib(uint64_t bytes) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g MiB", double(bytes) / 1048576.0);
  return buf;
}

void check_input_size(const std::string& path, uint64_t bytes, const char* what) {
  if (bytes <= limits().max_input_bytes) return;
  throw InputError(path + ": " + what + " exceed" + (std::string(what) == "the file" ? "s" : "") +
                   " the input size limit of " + mib(limits().max_input_bytes) + " (" +
                   (bytes == UINT64_MAX ? std::string("more") : mib(bytes)) + "; --max-input-mib raises it)");
}

void check_input_file(const std::string& path) {
  if (const std::string* bytes = memory_file(path)) return check_input_size(path, bytes->size());
  std::error_code ec;
  uintmax_t size = std::filesystem::file_size(path, ec);
  if (!ec) check_input_size(path, uint64_t(size));
}

}  // namespace raytree
