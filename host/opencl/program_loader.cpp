// program_loader.cpp: include expansion, build options, the program-binary cache and build-log reporting.
#include "opencl/program_loader.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>
#include <set>
#include <sstream>

#include "util/atomic_file.h"
#include "util/errors.h"

namespace fs = std::filesystem;

namespace raytree {

const char* kernel_source(const std::string& name) {
  for (size_t i = 0; i < kKernelSourceCount; ++i)
    if (name == kKernelSources[i].name) return kKernelSources[i].text;
  throw RuntimeError("no embedded kernel source named '" + name + "'");
}

static void expand_into(const std::string& file, const char* text, std::set<std::string>& seen,
                        std::ostringstream& out) {
  if (!seen.insert(file).second) return;
  std::istringstream in(text);
  std::string line;
  int line_no = 0;
  out << "#line 1 \"" << file << "\"\n";
  while (std::getline(in, line)) {
    ++line_no;
    size_t inc = line.find("#include \"");
    if (inc != std::string::npos && line.find_first_not_of(" \t") == inc) {
      size_t begin = inc + 10, end = line.find('"', begin);
      std::string name = line.substr(begin, end - begin);
      expand_into(name, kernel_source(name), seen, out);
      out << "#line " << line_no + 1 << " \"" << file << "\"\n";
      continue;
    }
    out << line << '\n';
  }
}

static std::string expand_text(const std::string& name, const char* text) {
  std::set<std::string> seen;
  std::ostringstream out;
  out << "#pragma OPENCL FP_CONTRACT OFF\n";
  expand_into(name, text, seen, out);
  return out.str();
}

std::string ProgramLoader::expand(const std::string& file) const { return expand_text(file, kernel_source(file)); }

ProgramLoader::ProgramLoader(cl::Context context, DeviceInfo device, bool use_cache, std::string extra_options)
    : context_(std::move(context)), device_(std::move(device)), use_cache_(use_cache) {
  options_ = "-cl-std=CL1.2";
  if (!extra_options.empty()) options_ += " " + extra_options;
}

static uint64_t fnv1a(const std::string& s, uint64_t h = 1469598103934665603ull) {
  for (unsigned char c : s) h = (h ^ c) * 1099511628211ull;
  return h;
}

std::string ProgramLoader::cache_path(const std::string& file, const std::string& source) const {
  const char* xdg = std::getenv("XDG_CACHE_HOME");
  const char* home = std::getenv("HOME");
  fs::path dir = xdg && *xdg ? fs::path(xdg) : fs::path(home ? home : "/tmp") / ".cache";
  uint64_t h =
      fnv1a(device_.platform_name + '\n' + device_.name + '\n' + device_.driver + '\n' + options_ + '\n' + source);
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", (unsigned long long)h);
  return (dir / "raytree" / (fs::path(file).stem().string() + "-" + hex + ".bin")).string();
}

cl::Program ProgramLoader::build_from_source(const std::string& file, const std::string& source) {
  cl::Program program(context_, source);
  try {
    program.build({device_.device}, options_.c_str());
  } catch (const cl::Error& e) {
    std::string log;
    try {
      log = program.getBuildInfo<CL_PROGRAM_BUILD_LOG>(device_.device);
    } catch (const cl::Error&) {
    }
    throw RuntimeError("building kernels/" + file + " for '" + device_.name + "' failed: " + cl_error_name(e.err()) +
                       "\nbuild options: " + options_ + "\nbuild log:\n" + log);
  }
  return program;
}

static bool read_file(const std::string& path, std::vector<unsigned char>& data) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  data.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  return !data.empty();
}

static void write_file_atomically(const std::string& path, const std::vector<unsigned char>& data) {
  std::error_code ec;
  fs::create_directories(fs::path(path).parent_path(), ec);
  std::string tmp = path + unique_temp_suffix();
  {
    std::ofstream out(tmp, std::ios::binary);
    if (!out) return;  // an unwritable cache only costs a rebuild next time
    out.write(reinterpret_cast<const char*>(data.data()), std::streamsize(data.size()));
    if (!out) {
      fs::remove(tmp, ec);
      return;
    }
  }
  fs::rename(tmp, path, ec);
  if (ec) fs::remove(tmp, ec);
}

namespace {

// An exclusive lock on PATH.lock for as long as it lives (flock: released by the kernel if the process dies). Processes
// that build the same program into one cache folder (the tests run in parallel; a farm's tasks share a folder) then
// build it one at a time, and the later ones load the binary the first wrote. Two PoCL processes building the same
// program at once share PoCL's own kernel cache too, and a binary serialized meanwhile can lack its kernels' metadata:
// loading it aborts inside PoCL (pocl_binary_get_kernels_metadata: len > 0). No lock (an unwritable folder, a file
// system without flock) only loses that ordering.
class CacheLock {
 public:
  explicit CacheLock(const std::string& path) {
    std::error_code ec;
    fs::create_directories(fs::path(path).parent_path(), ec);
    fd_ = ::open((path + ".lock").c_str(), O_CREAT | O_RDWR | O_CLOEXEC, 0644);
    if (fd_ >= 0 && ::flock(fd_, LOCK_EX) != 0) ::close(fd_), fd_ = -1;
  }
  ~CacheLock() {
    if (fd_ >= 0) ::flock(fd_, LOCK_UN), ::close(fd_);
  }
  CacheLock(const CacheLock&) = delete;
  CacheLock& operator=(const CacheLock&) = delete;

 private:
  int fd_ = -1;
};

}  // namespace

cl::Program ProgramLoader::load(const std::string& file) { return load_text(file, kernel_source(file)); }

cl::Program ProgramLoader::load_text(const std::string& file, const std::string& text) {
  std::string source = expand_text(file, text.c_str());
  std::string path = use_cache_ ? cache_path(file, source) : std::string();
  std::optional<CacheLock> lock;
  if (use_cache_) lock.emplace(path);
  std::vector<unsigned char> binary;
  if (use_cache_ && read_file(path, binary)) {
    try {
      cl::Program program(context_, {device_.device}, cl::Program::Binaries{binary});
      program.build({device_.device}, options_.c_str());
      ++cache_hits_;
      return program;
    } catch (const cl::Error&) {
      // a stale or foreign binary: rebuild from source below and overwrite it
    }
  }
  cl::Program program = build_from_source(file, source);
  if (use_cache_) {
    try {
      cl::Program::Binaries binaries = program.getInfo<CL_PROGRAM_BINARIES>();
      if (!binaries.empty() && !binaries[0].empty()) write_file_atomically(path, binaries[0]);
    } catch (const cl::Error&) {
    }
  }
  return program;
}

}  // namespace raytree
