cmake_minimum_required(VERSION 3.25)
project(raytree LANGUAGES CXX)

# Reliability builds (README.md, "Reliability"): tests/fuzz.sh and tests/sanitize.sh configure these.
option(RAYTREE_FUZZ "Build only the loaders and their libFuzzer targets (tests/fuzz/; needs clang)" OFF)
option(RAYTREE_SANITIZE "Build the library, the CLI and the tests with AddressSanitizer and UBSan" OFF)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
# Host copies of the kernel math must round like the kernels: no contraction into FMA.
add_compile_options(-Wall -Wextra -ffp-contract=off)
if(RAYTREE_FUZZ OR RAYTREE_SANITIZE)
  # Every UB report is fatal, so a fuzzer or ctest run fails on it; frames stay readable in the reports.
  set(RAYTREE_SANITIZERS -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_compile_options(${RAYTREE_SANITIZERS} -g)
  add_link_options(-fsanitize=address,undefined)
endif()
if(RAYTREE_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "RAYTREE_FUZZ needs clang (libFuzzer): configure with CC=clang CXX=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

find_package(nlohmann_json REQUIRED)
find_package(tinyobjloader REQUIRED)
# Debian's tinygltf is a shared library (built with stb_image from libstb): no TINYGLTF_IMPLEMENTATION here.
find_package(TinyGLTF REQUIRED)
find_package(glm REQUIRED)
find_package(ZLIB REQUIRED)

# The scene, mesh and ray-file loaders and the scene helpers that run after loading (dropping invalid
# primitives, the default camera, the feature mask): no OpenCL, no Embree, no image files, so that the fuzz
# targets link them alone.
add_library(raytree_loaders STATIC
  host/file_bytes.cpp
  host/mesh_normals.cpp
  host/mesh_obj.cpp
  host/mesh_ply.cpp
  host/ray_file.cpp
  host/run_limits.cpp
  host/scene.cpp
  host/scene_features.cpp
  host/scene_gltf.cpp
  host/scene_json.cpp
  host/scene_json_sdf.cpp
  host/scene_nff.cpp
  host/sdf_build.cpp)
target_include_directories(raytree_loaders PUBLIC ${CMAKE_SOURCE_DIR}/host)
target_link_libraries(raytree_loaders PUBLIC nlohmann_json::nlohmann_json tinyobjloader::tinyobjloader TinyGLTF::TinyGLTF
  glm::glm ZLIB::ZLIB)

if(RAYTREE_FUZZ)
  add_subdirectory(tests/fuzz)
  return()
endif()

find_package(OpenCL REQUIRED)
find_package(embree 3 REQUIRED)
find_package(TBB REQUIRED)
# Debian 12's OpenImageIO CMake package refers to tools that libopenimageio-dev does not install, so use
# its pkg-config file instead.
find_package(PkgConfig REQUIRED)
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)
find_package(CLI11 REQUIRED)

# The kernel sources travel inside the binary.
file(GLOB KERNEL_FILES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/kernels/*.cl ${CMAKE_SOURCE_DIR}/kernels/*.h)
set(KERNEL_CPP ${CMAKE_BINARY_DIR}/kernel_sources.cpp)
string(REPLACE ";" "|" KERNEL_FILES_ARG "${KERNEL_FILES}")
add_custom_command(
  OUTPUT ${KERNEL_CPP}
  COMMAND ${CMAKE_COMMAND} -DOUT=${KERNEL_CPP} "-DFILES=${KERNEL_FILES_ARG}" -P ${CMAKE_SOURCE_DIR}/host/embed_kernels.cmake
  DEPENDS ${KERNEL_FILES} ${CMAKE_SOURCE_DIR}/host/embed_kernels.cmake
  COMMENT "Embedding kernels/"
  VERBATIM)

add_library(raytree_core STATIC
  host/atomic_file.cpp
  host/bench.cpp
  host/bench_variants.cpp
  host/bvh4_build.cpp
  host/cast.cpp
  host/device_scene.cpp
  host/embree_device.cpp
  host/embree_scene.cpp
  host/gbuffer.cpp
  host/image_io.cpp
  host/opencl.cpp
  host/pick.cpp
  host/program_loader.cpp
  host/progress.cpp
  host/render_common.cpp
  host/adaptive.cpp
  host/render_embree.cpp
  host/render_opencl.cpp
  ${KERNEL_CPP})
target_include_directories(raytree_core PUBLIC ${CMAKE_SOURCE_DIR}/host)
# `raytree bench` finds ../shared/scenes beside the source tree too, and names the commit it measured (the
# source tree's HEAD at run time; this configure-time one if git cannot tell then).
execute_process(COMMAND git rev-parse HEAD WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
  OUTPUT_VARIABLE RAYTREE_GIT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
set_source_files_properties(host/bench.cpp PROPERTIES COMPILE_DEFINITIONS
  "RAYTREE_SOURCE_DIR=\"${CMAKE_SOURCE_DIR}\";RAYTREE_GIT_COMMIT=\"${RAYTREE_GIT_COMMIT}\"")
target_link_libraries(raytree_core PUBLIC raytree_loaders OpenCL::OpenCL embree TBB::tbb PkgConfig::OIIO)

add_executable(raytree host/main.cpp)
target_link_libraries(raytree PRIVATE raytree_core CLI11::CLI11)
set_target_properties(raytree PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

enable_testing()
add_subdirectory(tests)
add_subdirectory(bench)
