# host/: one library per folder, and the rule of the folders made a build error. A folder may include only
# itself, the folders it depends on (directly or through another) and kernels/: each target compiles against an
# include view (build/include/TARGET/) holding links to exactly those folders, so an upward #include does not
# compile, and it links only the libraries it depends on. host/README.md draws the same graph.
#
#   util  <-  scene  <-  bvh  <-  render  <-  opencl, embree  <-  query, farm  <-  api  <-  app
#
# include/raytree/ holds the public headers (the library's API, installed as include/raytree/): api/ implements them,
# and every folder sees raytree/errors.h alone (util/errors.h includes it: the exceptions are the public ones).
#
# raytree_module(NAME [SOURCES...] DEPS folder... LIBS target...): the library raytree_NAME of host/NAME/.
function(raytree_module name)
  cmake_parse_arguments(M "" "" "SOURCES;DEPS;LIBS" ${ARGN})
  set(view ${CMAKE_BINARY_DIR}/include/${name})
  set(folders ${name})
  foreach(d ${M_DEPS})
    get_property(closure GLOBAL PROPERTY RAYTREE_FOLDERS_${d})
    list(APPEND folders ${closure})
  endforeach()
  list(REMOVE_DUPLICATES folders)
  set_property(GLOBAL PROPERTY RAYTREE_FOLDERS_${name} ${folders})
  file(REMOVE_RECURSE ${view})
  file(MAKE_DIRECTORY ${view})
  file(CREATE_LINK ${CMAKE_SOURCE_DIR}/kernels ${view}/kernels SYMBOLIC)
  file(MAKE_DIRECTORY ${view}/raytree)
  file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR}/include/raytree/errors.h ${view}/raytree/errors.h SYMBOLIC)
  foreach(f ${folders})
    file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR}/${f} ${view}/${f} SYMBOLIC)
  endforeach()
  add_library(raytree_${name} STATIC ${M_SOURCES})
  target_include_directories(raytree_${name} PRIVATE ${view})
  set(deps)
  foreach(d ${M_DEPS})
    list(APPEND deps raytree_${d})
  endforeach()
  target_link_libraries(raytree_${name} PUBLIC ${deps} ${M_LIBS})
endfunction()

# raytree_use_view(TARGET FOLDER): TARGET (a test or benchmark executable) may include what FOLDER may.
function(raytree_use_view target folder)
  target_include_directories(${target} PRIVATE ${CMAKE_BINARY_DIR}/include/${folder})
endfunction()

raytree_module(util
  SOURCES util/atomic_file.cpp util/file_bytes.cpp util/memory_files.cpp util/progress.cpp util/run_limits.cpp
  LIBS ZLIB::ZLIB)
# The scene and its loaders: no OpenCL, no Embree, no image files, so that the fuzz targets link them alone. stb_image
# (Debian libstb-dev, which tinygltf decodes with) reads the size a glTF image claims before it is decoded.
find_path(STB_INCLUDE_DIR stb_image.h PATH_SUFFIXES stb REQUIRED)
find_library(STB_LIBRARY stb REQUIRED)
raytree_module(scene
  SOURCES scene/floating_origin.cpp scene/mesh_normals.cpp scene/mesh_obj.cpp scene/mesh_ply.cpp scene/ray_file.cpp
          scene/scene.cpp scene/scene_features.cpp scene/scene_gltf.cpp scene/scene_json.cpp scene/scene_json_sdf.cpp
          scene/scene_nff.cpp scene/sdf_build.cpp
  DEPS util
  LIBS nlohmann_json::nlohmann_json tinyobjloader::tinyobjloader_double TinyGLTF::TinyGLTF glm::glm ${STB_LIBRARY})
target_include_directories(raytree_scene SYSTEM PRIVATE ${STB_INCLUDE_DIR})
if(RAYTREE_FUZZ)
  return()
endif()

raytree_module(bvh SOURCES bvh/bvh_build.cpp bvh/embree_device.cpp DEPS scene LIBS embree TBB::tbb)
raytree_module(render
  SOURCES render/adaptive.cpp render/gbuffer.cpp render/image_io.cpp render/part.cpp render/ray_query.cpp
          render/region.cpp render/render_common.cpp
  DEPS bvh
  LIBS PkgConfig::OIIO)

# The kernel sources travel inside the binary.
file(GLOB KERNEL_FILES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/kernels/*.cl ${CMAKE_SOURCE_DIR}/kernels/*.h)
set(KERNEL_CPP ${CMAKE_BINARY_DIR}/kernel_sources.cpp)
string(REPLACE ";" "|" KERNEL_FILES_ARG "${KERNEL_FILES}")
add_custom_command(
  OUTPUT ${KERNEL_CPP}
  COMMAND ${CMAKE_COMMAND} -DOUT=${KERNEL_CPP} "-DFILES=${KERNEL_FILES_ARG}" -P ${CMAKE_CURRENT_SOURCE_DIR}/opencl/embed_kernels.cmake
  DEPENDS ${KERNEL_FILES} ${CMAKE_CURRENT_SOURCE_DIR}/opencl/embed_kernels.cmake
  COMMENT "Embedding kernels/"
  VERBATIM)
raytree_module(opencl
  SOURCES opencl/device_profile.cpp opencl/device_scene.cpp opencl/kernels.cpp opencl/opencl.cpp opencl/program_loader.cpp
          opencl/ray_caster.cpp opencl/ray_queues.cpp opencl/render_opencl.cpp ${KERNEL_CPP}
  DEPS render
  LIBS OpenCL::OpenCL)
raytree_module(embree SOURCES embree/cast_embree.cpp embree/embree_scene.cpp embree/render_embree.cpp DEPS render)
raytree_module(query SOURCES query/cast.cpp query/pick.cpp DEPS opencl embree)
raytree_module(farm SOURCES farm/render_devices.cpp DEPS opencl embree LIBS Threads::Threads)

# The public API (include/raytree/raytree.h) on the folders below: the static raytree_api for the CLI, the tests and
# the Python module, and the installed shared libraytree (only the API's symbols exported; the kernels inside it).
raytree_module(api SOURCES api/api.cpp DEPS query)
target_include_directories(raytree_api PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
add_library(raytree_shared SHARED api/api.cpp)
target_include_directories(raytree_shared PRIVATE ${CMAKE_BINARY_DIR}/include/api
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(raytree_shared PRIVATE raytree_query)
target_link_options(raytree_shared PRIVATE -Wl,--exclude-libs,ALL -Wl,--no-undefined)
target_compile_features(raytree_shared PUBLIC cxx_std_17)
set_target_properties(raytree_shared PROPERTIES OUTPUT_NAME raytree EXPORT_NAME raytree
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
add_library(raytree::raytree ALIAS raytree_shared)

raytree_module(app
  SOURCES app/bench.cpp app/bench_variants.cpp app/devices.cpp app/view/display.cpp app/view/progressive.cpp
          app/view/terminal_image.cpp app/view/view.cpp app/view/view_camera.cpp app/view/view_controls.cpp
          app/view/view_terminal.cpp app/view/view_window.cpp app/view/viewer.cpp
  DEPS api farm
  LIBS CLI11::CLI11 Threads::Threads $<$<BOOL:${SDL2_FOUND}>:SDL2::SDL2>)
target_compile_definitions(raytree_app PUBLIC RAYTREE_HAVE_SDL2=$<BOOL:${SDL2_FOUND}>)
if(SDL2_FOUND)
  target_sources(raytree_app PRIVATE app/view/sdl_window.cpp)
endif()

# `raytree bench` finds ../shared/scenes beside the source tree too, and names the commit it measured (the
# source tree's HEAD at run time; this configure-time one if git cannot tell then).
execute_process(COMMAND git rev-parse HEAD WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
  OUTPUT_VARIABLE RAYTREE_GIT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
set_source_files_properties(app/bench.cpp PROPERTIES COMPILE_DEFINITIONS
  "RAYTREE_SOURCE_DIR=\"${CMAKE_SOURCE_DIR}\";RAYTREE_GIT_COMMIT=\"${RAYTREE_GIT_COMMIT}\"")

add_executable(raytree app/main.cpp)
raytree_use_view(raytree app)
target_link_libraries(raytree PRIVATE raytree_app)
set_target_properties(raytree PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# Installed like a Debian library (README.md, "The library"): the shared library, its headers, the CLI, a CMake package
# (find_package(raytree) -> raytree::raytree) and a pkg-config file (raytree.pc).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
install(TARGETS raytree RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS raytree_shared EXPORT raytreeTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY include/raytree DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT raytreeTargets NAMESPACE raytree:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/raytree)
configure_package_config_file(raytreeConfig.cmake.in ${CMAKE_BINARY_DIR}/raytreeConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/raytree)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/raytreeConfigVersion.cmake COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_BINARY_DIR}/raytreeConfig.cmake ${CMAKE_BINARY_DIR}/raytreeConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/raytree)
# The prefix relative to the .pc file, so that the installed tree may move (cmake --install --prefix P).
file(RELATIVE_PATH RAYTREE_PC_UP ${CMAKE_INSTALL_FULL_LIBDIR}/pkgconfig ${CMAKE_INSTALL_PREFIX})
configure_file(raytree.pc.in ${CMAKE_BINARY_DIR}/raytree.pc @ONLY)
install(FILES ${CMAKE_BINARY_DIR}/raytree.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

# host/python/: the Python module `raytree` on the public API alone (pybind11: Debian's python3-pybind11 for Debian's
# python3, whose python3-numpy the tests use; `pip install .` builds the same target through scikit-build-core,
# pyproject.toml). Without pybind11 there is no module, and the Python tests say "skipped: pybind11 missing".
if(NOT DEFINED Python_EXECUTABLE AND NOT DEFINED SKBUILD AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "the Python the module is built for")
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(Python COMPONENTS Interpreter Development.Module QUIET)
find_package(pybind11 CONFIG QUIET)
if(pybind11_FOUND AND Python_FOUND)
  message(STATUS "Python module: pybind11 ${pybind11_VERSION}, ${Python_EXECUTABLE}")
  pybind11_add_module(raytree_python NO_EXTRAS python/raytree_python.cpp)
  set_target_properties(raytree_python PROPERTIES OUTPUT_NAME raytree LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)
  target_link_libraries(raytree_python PRIVATE raytree_api)
  target_link_options(raytree_python PRIVATE -Wl,--exclude-libs,ALL)
  if(DEFINED SKBUILD)
    install(TARGETS raytree_python LIBRARY DESTINATION . COMPONENT python)
  endif()
else()
  message(STATUS "Python module: pybind11 not found (Debian python3-pybind11): no Python module")
endif()
