// fuzz_rays.cpp: libFuzzer target for the ray files of `raytree cast` (host/scene/ray_file.cpp): an input with a NUL
// byte is rays.bin (binary float32), any other rays.txt (text).
#include "fuzz_common.h"
#include "scene/ray_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace raytree::fuzz;
  bool binary = std::memchr(data, 0, size) != nullptr;
  std::string path = write(binary ? "rays.bin" : "rays.txt", data, size);
  raytree::MemoryFiles in_memory(files());
  try {
    (void)raytree::read_rays(path);
  } catch (const raytree::InputError&) {
  }
  return 0;
}
