// atomic_file.cpp: see atomic_file.h.
#include "util/atomic_file.h"

#include <unistd.h>
#include <atomic>
#include <filesystem>
#include <fstream>

#include "util/errors.h"

namespace fs = std::filesystem;

namespace raytree {

std::string unique_temp_suffix() {
  static std::atomic<unsigned> counter{0};
  char host[256] = "host";
  if (::gethostname(host, sizeof host) != 0) host[0] = 0;
  host[sizeof host - 1] = 0;
  return ".tmp-" + std::string(host) + "-" + std::to_string(::getpid()) + "-" + std::to_string(counter++);
}

bool is_special_file(const std::string& path) {
  std::error_code ec;
  fs::file_status st = fs::status(path, ec);  // through symbolic links: /dev/stdout
  return !ec && fs::exists(st) && !fs::is_regular_file(st) && !fs::is_directory(st);
}

void write_file_atomically(const std::string& path, const std::string& contents, const std::string& what) {
  fs::path target(path);
  if (is_special_file(path)) {  // renaming over /dev/null would replace the device with a file
    std::ofstream out(target, std::ios::binary);
    out << contents;
    out.flush();
    if (!out) throw RuntimeError(path + ": cannot write " + what);
    return;
  }
  fs::path tmp = target.parent_path() / ("." + target.filename().string() + unique_temp_suffix());
  std::error_code ec;
  {
    std::ofstream out(tmp, std::ios::binary);
    out << contents;
    out.flush();
    if (!out) {
      fs::remove(tmp, ec);
      throw RuntimeError(path + ": cannot write " + what);
    }
  }
  fs::rename(tmp, target, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw RuntimeError(path + ": cannot write " + what + ": " + ec.message());
  }
}

}  // namespace raytree
