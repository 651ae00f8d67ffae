# One test binary, discovered test by test by ctest. Tests that render use images of 128x128 or less, but the
# adaptive-sampling target (tests/host/render/adaptive_test.cpp: the Whitted scene at 320x240, about 10 s; it says why).
find_package(GTest REQUIRED)
include(GoogleTest)

# tests/ mirrors the code: tests/kernels/ for kernels/, tests/host/FOLDER/ for host/FOLDER/.
add_executable(raytree_tests
  offset_scenes.cpp
  robustness_cases.cpp
  kernels/accumulate_test.cpp
  kernels/bvh_packet_test.cpp
  kernels/camera_test.cpp
  kernels/cone_test.cpp
  kernels/intersect_shadow_test.cpp
  kernels/intersect_test.cpp
  kernels/layout_test.cpp
  kernels/microfacet_test.cpp
  kernels/refraction_test.cpp
  kernels/sdf_test.cpp
  kernels/shade_test.cpp
  kernels/surface_test.cpp
  host/api/api_test.cpp
  host/app/bench_test.cpp
  host/app/cli_test.cpp
  host/app/view_test.cpp
  host/app/view_ui_test.cpp
  host/embree/embree_scene_test.cpp
  host/opencl/device_profile_test.cpp
  host/opencl/faults_test.cpp
  host/opencl/program_loader_test.cpp
  host/query/far_from_origin_test.cpp
  host/query/pick_test.cpp
  host/query/robustness_test.cpp
  host/render/adaptive_test.cpp
  host/render/filter_test.cpp
  host/render/gbuffer_test.cpp
  host/farm/render_devices_test.cpp
  host/render/many_spheres_test.cpp
  host/render/microfacet_render_test.cpp
  host/render/part_test.cpp
  host/render/region_test.cpp
  host/render/progressive_pass_test.cpp
  host/render/render_test.cpp
  host/render/sampling_test.cpp
  host/render/sdf_render_test.cpp
  host/scene/default_camera_test.cpp
  host/scene/floating_origin_test.cpp
  host/scene/kinds_test.cpp
  host/scene/mesh_normals_test.cpp
  host/scene/mesh_obj_test.cpp
  host/scene/mesh_ply_test.cpp
  host/scene/scene_features_test.cpp
  host/scene/scene_gltf_test.cpp
  host/scene/scene_json_sdf_test.cpp
  host/scene/scene_json_test.cpp
  host/scene/scene_nff_test.cpp
  )
raytree_use_view(raytree_tests app)
target_include_directories(raytree_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(raytree_tests PRIVATE raytree_app GTest::gtest_main)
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

# The render farm on a private single-node Slurm cluster (tests/slurm_farm.sh): exit 77, "skipped: ...", without
# Slurm or root. Its tasks share the tests' kernel cache.
add_test(NAME Farm.Slurm COMMAND bash ${CMAKE_SOURCE_DIR}/tests/slurm_farm.sh ${CMAKE_BINARY_DIR})
set_tests_properties(Farm.Slurm PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600 ENVIRONMENT "XDG_CACHE_HOME=${RAYTREE_TEST_CACHE}")

# Formatting: every source as clang-format and .clang-format make it (tests/format.sh --fix repairs it).
add_test(NAME Format.Clean COMMAND bash ${CMAKE_SOURCE_DIR}/tests/format.sh)

# The installed tree: cmake --install into a temporary prefix, the README's library example built against it
# (find_package and pkg-config) and run (tests/install/install_test.sh).
add_test(NAME Install.ConsumerProject COMMAND bash ${CMAKE_SOURCE_DIR}/tests/install/install_test.sh ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR})
set_tests_properties(Install.ConsumerProject PROPERTIES TIMEOUT 300 ENVIRONMENT "XDG_CACHE_HOME=${RAYTREE_TEST_CACHE}")

# The Python module's tests (pytest in a venv, tests/python/run.sh): skipped, not passed, without the module, numpy
# or pytest.
add_test(NAME Python.Module COMMAND bash ${CMAKE_SOURCE_DIR}/tests/python/run.sh ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR} "${Python_EXECUTABLE}")
set_tests_properties(Python.Module PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77 ENVIRONMENT "XDG_CACHE_HOME=${RAYTREE_TEST_CACHE}")
