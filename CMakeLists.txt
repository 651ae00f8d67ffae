cmake_minimum_required(VERSION 3.25)
project(raytree VERSION 0.1.0 LANGUAGES CXX)

# Reliability builds (README.md, "Reliability"): tests/fuzz.sh and tests/sanitize.sh configure these.
option(RAYTREE_FUZZ "Build only the loaders and their libFuzzer targets (tests/fuzz/; needs clang)" OFF)
option(RAYTREE_SANITIZE "Build the library, the CLI and the tests with AddressSanitizer and UBSan" OFF)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
# Every library goes into the shared libraytree and the Python module too (host/CMakeLists.txt).
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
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

# host/CMakeLists.txt: one library per folder of host/ (README.md, "How it is built").
if(RAYTREE_FUZZ)
  add_subdirectory(host)
  add_subdirectory(tests/fuzz)
  return()
endif()

find_package(OpenCL REQUIRED)
find_package(embree 3 REQUIRED)
find_package(TBB REQUIRED)
find_package(Threads REQUIRED)
# Debian 12's OpenImageIO CMake package refers to tools that libopenimageio-dev does not install, so use
# its pkg-config file instead.
find_package(PkgConfig REQUIRED)
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
# raytree view's window (host/app/view/view_window.cpp); without SDL2, raytree view says it has no window and
# its window tests skip ("skipped: SDL2 missing"), but view --terminal and render --preview still work.
find_package(SDL2 CONFIG QUIET)
if(SDL2_FOUND)
  message(STATUS "raytree view: window with SDL2 ${SDL2_VERSION}")
else()
  message(STATUS "raytree view: SDL2 not found (Debian libsdl2-dev): raytree view will have no window")
endif()

add_subdirectory(host)

enable_testing()
add_subdirectory(tests)
add_subdirectory(bench)
