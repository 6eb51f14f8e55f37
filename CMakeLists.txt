# Fabrication toolkit: the shared geometry core and its two tools, biofab and devfab.
# Each part is its own CMake project (core/, biofab/, devfab/) and builds alone against an
# installed core; this file only builds them together.
cmake_minimum_required(VERSION 3.22)
project(fabtoolkit VERSION 0.1.0 LANGUAGES CXX)

option(FAB_BUILD_BIOFAB "Build biofab (SPH spheroid fusion)" ON)
option(FAB_BUILD_DEVFAB "Build devfab (ruling patches)" ON)
option(FAB_BUILD_TESTS "Build the GoogleTest suites and benchmarks" ON)
# libFuzzer targets of the mesh readers, the scene loader and devfab's command lines
# (tests/fuzz/README.md): clang only, and the whole build is then instrumented for them.
option(FAB_BUILD_FUZZERS "Build the libFuzzer targets in tests/fuzz (clang, FAB_BUILD_TESTS)" OFF)

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")

if(FAB_BUILD_TESTS)
  enable_testing()
endif()
if(FAB_BUILD_FUZZERS)
  include(tests/fuzz/FabFuzzing.cmake)
endif()

add_subdirectory(core)
if(FAB_BUILD_BIOFAB)
  add_subdirectory(biofab)
endif()
if(FAB_BUILD_DEVFAB)
  add_subdirectory(devfab)
endif()
if(FAB_BUILD_TESTS)
  add_subdirectory(tests)
endif()

include(FabPackaging)
