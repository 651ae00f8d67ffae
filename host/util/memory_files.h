// memory_files.h: files held in memory that the loaders read in place of the disk, so that a scene can be loaded from
// bytes (the API's Scene::load_from_memory) and the fuzz targets need no temporary file per input. While a
// MemoryFiles lives, on its own thread, every path it holds (compared after lexical normalisation: "d/./x.obj" is
// "d/x.obj") is read from it by read_file_bytes, open_input_file and check_input_file, and is_input_file says it
// exists; every other path goes to the disk as before. glTF files are not read through it (tinygltf reads its own).
#pragma once

#include <istream>
#include <map>
#include <memory>
#include <string>

namespace raytree {

class MemoryFiles {
 public:
  explicit MemoryFiles(std::map<std::string, std::string> files);  // path -> bytes
  ~MemoryFiles();
  MemoryFiles(const MemoryFiles&) = delete;
  MemoryFiles& operator=(const MemoryFiles&) = delete;

 private:
  std::map<std::string, std::string> files_;
  const MemoryFiles* previous_;
  friend const std::string* memory_file(const std::string& path);
};

// The bytes of path if a MemoryFiles of this thread holds it, else nullptr.
const std::string* memory_file(const std::string& path);

// Whether path is a regular file, in memory or on the disk.
bool is_input_file(const std::string& path);

// The file as a stream (binary): from memory, else an std::ifstream (test it: !*stream when it cannot be opened).
std::unique_ptr<std::istream> open_input_file(const std::string& path);

}  // namespace raytree
