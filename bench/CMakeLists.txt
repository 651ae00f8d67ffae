# Benchmarks: not part of ctest. Run build/bench/raytree_bench (see README.md, "Benchmarks").
find_package(benchmark REQUIRED)
add_executable(raytree_bench render_bench.cpp)
raytree_use_view(raytree_bench app)
target_link_libraries(raytree_bench PRIVATE raytree_app benchmark::benchmark)
target_compile_definitions(raytree_bench PRIVATE RAYTREE_SCENES="${CMAKE_SOURCE_DIR}/scenes")

# The numerical hard cases on every backend, and what robustness costs (README.md, "Benchmarks").
add_executable(raytree_robustness robustness_report.cpp ${CMAKE_SOURCE_DIR}/tests/robustness_cases.cpp)
raytree_use_view(raytree_robustness app)
target_include_directories(raytree_robustness PRIVATE ${CMAKE_SOURCE_DIR}/tests)
target_link_libraries(raytree_robustness PRIVATE raytree_app)

# Specialized against generic kernels (README.md, "Benchmarks").
# The gallery's contact sheet (bench/gallery.sh).
add_executable(raytree_contact_sheet contact_sheet.cpp)
target_link_libraries(raytree_contact_sheet PRIVATE PkgConfig::OIIO)

# Adaptive supersampling against uniform sampling, with and without ray cones (README.md, "Benchmarks").
add_executable(raytree_adaptive_report adaptive_report.cpp)
raytree_use_view(raytree_adaptive_report app)
target_link_libraries(raytree_adaptive_report PRIVATE raytree_app)
target_compile_definitions(raytree_adaptive_report PRIVATE RAYTREE_SCENES="${CMAKE_SOURCE_DIR}/scenes")

# The floating origin's offset table for any raytree binary, and pixel-wise image comparison (README.md, "Numerical
# robustness").
add_executable(raytree_offset_table offset_table.cpp ${CMAKE_SOURCE_DIR}/tests/offset_scenes.cpp)
raytree_use_view(raytree_offset_table render)
target_include_directories(raytree_offset_table PRIVATE ${CMAKE_SOURCE_DIR}/tests)
target_link_libraries(raytree_offset_table PRIVATE raytree_render)
add_executable(raytree_image_diff image_diff.cpp)
raytree_use_view(raytree_image_diff render)
target_link_libraries(raytree_image_diff PRIVATE raytree_render)

# The C++ side of bench/python_cast.py: casting through the public API alone (README.md, "Benchmarks").
add_executable(raytree_api_cast api_cast.cpp)
target_link_libraries(raytree_api_cast PRIVATE raytree_api)
