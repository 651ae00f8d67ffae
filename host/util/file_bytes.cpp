// file_bytes.cpp: see file_bytes.h.
#include "util/file_bytes.h"

#include <zlib.h>
#include <algorithm>
#include <cctype>
#include <fstream>
#include <iterator>

#include "util/errors.h"
#include "util/memory_files.h"
#include "util/run_limits.h"

namespace raytree {
namespace {

std::string read_gzip_file(const std::string& path) {
  gzFile f = gzopen(path.c_str(), "rb");
  if (!f) throw InputError(path + ": cannot open the file");
  gzbuffer(f, 1u << 20);
  std::string data;
  for (;;) {
    size_t old = data.size(), chunk = std::max<size_t>(1u << 20, old);
    if (old > limits().max_input_bytes) {
      gzclose(f);
      check_input_size(path, UINT64_MAX, "its decompressed contents");
    }
    chunk = size_t(std::min<uint64_t>(chunk, limits().max_input_bytes - old + 1));
    data.resize(old + chunk);
    int n = gzread(f, &data[old], unsigned(chunk));
    data.resize(old + size_t(std::max(n, 0)));
    if (n <= 0) break;
  }
  int err = Z_OK;
  std::string msg = gzerror(f, &err);
  gzclose(f);
  if (err != Z_OK) throw InputError(path + ": cannot decompress the gzip data: " + msg);
  check_input_size(path, data.size(), "its decompressed contents");
  return data;
}

// Gunzips bytes held in memory, with the same limit and messages as read_gzip_file.
std::string gunzip(const std::string& path, const std::string& in) {
  z_stream z{};
  if (inflateInit2(&z, 16 + MAX_WBITS) != Z_OK) throw InputError(path + ": cannot decompress the gzip data");
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(in.data()));
  z.avail_in = uInt(in.size());
  std::string data;
  int rc = Z_OK;
  while (rc == Z_OK) {
    size_t old = data.size(), chunk = std::max<size_t>(1u << 20, old);
    if (old > limits().max_input_bytes) {
      inflateEnd(&z);
      check_input_size(path, UINT64_MAX, "its decompressed contents");
    }
    data.resize(old + chunk);
    z.next_out = reinterpret_cast<Bytef*>(&data[old]);
    z.avail_out = uInt(chunk);
    rc = inflate(&z, Z_NO_FLUSH);
    data.resize(old + chunk - z.avail_out);
    if (rc == Z_BUF_ERROR && z.avail_in == 0) break;  // truncated
  }
  inflateEnd(&z);
  if (rc != Z_STREAM_END)
    throw InputError(
        path + ": cannot decompress the gzip data: " + (rc == Z_BUF_ERROR || rc == Z_OK ? "truncated" : "corrupt"));
  check_input_size(path, data.size(), "its decompressed contents");
  return data;
}

}  // namespace

bool ends_with_ignoring_case(const std::string& s, const std::string& suffix) {
  if (s.size() < suffix.size()) return false;
  size_t start = s.size() - suffix.size();
  for (size_t i = 0; i < suffix.size(); ++i)
    if (std::tolower((unsigned char)s[start + i]) != suffix[i]) return false;
  return true;
}

std::string read_file_bytes(const std::string& path) {
  check_input_file(path);
  if (const std::string* bytes = memory_file(path))
    return ends_with_ignoring_case(path, ".gz") ? gunzip(path, *bytes) : *bytes;
  if (ends_with_ignoring_case(path, ".gz")) return read_gzip_file(path);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open the file");
  std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw InputError(path + ": cannot read the file");
  return data;
}

}  // namespace raytree
