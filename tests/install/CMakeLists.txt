# tests/install/: a program outside raytree, built against an installed tree (tests/install/install_test.sh): the
# README's library example (README.md, "The library"), found through find_package(raytree).
cmake_minimum_required(VERSION 3.25)
project(raytree_consumer LANGUAGES CXX)
find_package(raytree 0.1 REQUIRED)
add_executable(example example.cpp)
target_link_libraries(example PRIVATE raytree::raytree)
