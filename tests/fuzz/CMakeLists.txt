# libFuzzer targets, one per input format (README.md, "Reliability"); configured by -DRAYTREE_FUZZ=ON with clang
# (tests/fuzz.sh). Each links the scene library (host/scene/, the loaders) only; seeds are in corpus/<target>/ and scenes/.
foreach(target json nff obj ply gltf rays)
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  raytree_use_view(fuzz_${target} scene)
  target_link_libraries(fuzz_${target} PRIVATE raytree_scene)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(fuzz_${target} PRIVATE RAYTREE_SCENES="${CMAKE_SOURCE_DIR}/scenes")
  set_target_properties(fuzz_${target} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
endforeach()
