// fuzz_ply.cpp: libFuzzer target for PLY meshes, ascii and binary (host/scene/mesh_ply.cpp), loaded as a bare mesh
// scene; an input that starts with the gzip magic is mesh.ply.gz.
#include "fuzz_common.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  raytree::fuzz::silence_warnings();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace raytree::fuzz;
  bool gz = starts_with(data, size, "\x1f\x8b", 2);
  load_render_ready(write(gz ? "mesh.ply.gz" : "mesh.ply", data, size));
  return 0;
}
