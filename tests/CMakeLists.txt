# One test binary, discovered test by test by ctest. Tests that render use images of 128x128 or less, but the
# adaptive-sampling target (tests/host/adaptive_test.cpp: the Whitted scene at 320x240, about 10 s; it says why).
find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(raytree_tests
  robustness_cases.cpp
  kernels/bvh4_packet_test.cpp
  kernels/camera_test.cpp
  kernels/cone_test.cpp
  kernels/intersect_test.cpp
  kernels/layout_test.cpp
  kernels/refraction_test.cpp
  kernels/sdf_test.cpp
  kernels/shade_test.cpp
  kernels/surface_test.cpp
  host/bench_test.cpp
  host/gbuffer_test.cpp
  host/pick_test.cpp
  host/cli_test.cpp
  host/default_camera_test.cpp
  host/faults_test.cpp
  host/many_spheres_test.cpp
  host/mesh_normals_test.cpp
  host/mesh_obj_test.cpp
  host/mesh_ply_test.cpp
  host/program_loader_test.cpp
  host/render_test.cpp
  host/robustness_test.cpp
  host/sampling_test.cpp
  host/scene_gltf_test.cpp
  host/scene_features_test.cpp
  host/scene_json_test.cpp
  host/scene_json_sdf_test.cpp
  host/sdf_render_test.cpp
  host/scene_nff_test.cpp
  host/filter_test.cpp
  host/adaptive_test.cpp)
target_link_libraries(raytree_tests PRIVATE raytree_core GTest::gtest_main)
target_compile_definitions(raytree_tests PRIVATE
  RAYTREE_EXE="$<TARGET_FILE:raytree>"
  RAYTREE_SCENES="${CMAKE_SOURCE_DIR}/scenes")
add_dependencies(raytree_tests raytree)

# A private kernel cache per build tree (tests/sanitize.sh points it at build/'s, whose programs are the same,
# so the sanitizer run does not rebuild every kernel through an instrumented process); a fixed per-test timeout,
# four times as long under the sanitizers, whose host code runs several times slower.
set(RAYTREE_TEST_CACHE "${CMAKE_BINARY_DIR}/test-cache" CACHE PATH "XDG_CACHE_HOME of the tests (the kernel binary cache)")
set(RAYTREE_TEST_TIMEOUT 300)
if(RAYTREE_SANITIZE)
  set(RAYTREE_TEST_TIMEOUT 1200)
endif()
gtest_discover_tests(raytree_tests
  DISCOVERY_TIMEOUT 60
  PROPERTIES TIMEOUT ${RAYTREE_TEST_TIMEOUT} ENVIRONMENT "XDG_CACHE_HOME=${RAYTREE_TEST_CACHE}")
