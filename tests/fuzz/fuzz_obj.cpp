// fuzz_obj.cpp: libFuzzer target for OBJ meshes with their MTL file (host/scene/mesh_obj.cpp), loaded as a bare mesh
// scene. The input is the OBJ text, then optionally a NUL byte and the text of mesh.mtl (which the OBJ names
// with "mtllib mesh.mtl"); an input that starts with the gzip magic is mesh.obj.gz.
#include "fuzz_common.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  raytree::fuzz::silence_warnings();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace raytree::fuzz;
  const uint8_t* nul = static_cast<const uint8_t*>(std::memchr(data, 0, size));
  size_t obj_size = nul ? size_t(nul - data) : size;
  bool gz = starts_with(data, size, "\x1f\x8b", 2);
  if (gz) obj_size = size;  // gzip data has NUL bytes of its own
  if (nul && !gz)
    write("mesh.mtl", nul + 1, size - obj_size - 1);
  else
    remove("mesh.mtl");
  load_render_ready(write(gz ? "mesh.obj.gz" : "mesh.obj", data, obj_size));
  return 0;
}
