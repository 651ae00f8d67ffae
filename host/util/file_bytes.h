// file_bytes.h: a whole file in memory, decompressed through zlib when its name ends in .gz, for the loaders
// of formats that may come gzipped (PLY, OBJ).
#pragma once

#include <string>

namespace raytree {

// Whether s ends with the lower-case suffix, ignoring the case of s.
bool ends_with_ignoring_case(const std::string& s, const std::string& suffix);

// The bytes of the file at path, gunzipped if the name ends in .gz (any case). Throws InputError naming the
// file if it cannot be opened or read, or if its gzip data is corrupt or truncated.
std::string read_file_bytes(const std::string& path);

}  // namespace raytree
