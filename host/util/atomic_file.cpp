// atomic_file.cpp: see atomic_file.h.
#include "util/atomic_file.h"

#include <unistd.h>
#include <filesystem>
#include <fstream>

#include "util/errors.h"

namespace fs = std::filesystem;

namespace raytree {

void write_file_atomically(const std::string& path, const std::string& contents, const std::string& what) {
  fs::path target(path);
  fs::path tmp = target.parent_path() / ("." + target.filename().string() + ".tmp" + std::to_string(::getpid()));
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
