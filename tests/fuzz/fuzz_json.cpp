// fuzz_json.cpp: libFuzzer target for JSON scenes (host/scene/scene_json.cpp). The input is scene.json; the meshes of
// scenes/ (.obj, .mtl) lie beside it, so that scenes naming them load their meshes too.
#include "fuzz_common.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  raytree::fuzz::silence_warnings();
  for (const auto& e : std::filesystem::directory_iterator(RAYTREE_SCENES))
    if (e.path().extension() == ".obj" || e.path().extension() == ".mtl")
      std::filesystem::copy_file(e.path(), raytree::fuzz::dir() / e.path().filename());
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  raytree::fuzz::load_render_ready(raytree::fuzz::write("scene.json", data, size));
  return 0;
}
