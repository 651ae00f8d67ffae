// fuzz_nff.cpp: libFuzzer target for NFF scenes (host/scene/scene_nff.cpp).
#include "fuzz_common.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  raytree::fuzz::silence_warnings();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  raytree::fuzz::load_render_ready(raytree::fuzz::write("scene.nff", data, size));
  return 0;
}
