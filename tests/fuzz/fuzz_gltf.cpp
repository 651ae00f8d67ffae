// fuzz_gltf.cpp: libFuzzer target for glTF 2.0 scenes (host/scene/scene_gltf.cpp): scene.glb if the input starts
// with the GLB magic "glTF", else scene.gltf (buffers and images then come as data: URIs).
#include "fuzz_common.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  raytree::fuzz::silence_warnings();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace raytree::fuzz;
  bool glb = starts_with(data, size, "glTF", 4);
  load_render_ready(write_to_disk(glb ? "scene.glb" : "scene.gltf", data, size));
  return 0;
}
