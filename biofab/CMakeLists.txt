# biofab: fusion of 3D-bioprinted cell spheroids by smoothed particle hydrodynamics
# (thesis sections 3.1 and 4.1). Depends on fabcore, OpenMP and (optionally) OpenVDB; never on CGAL.
cmake_minimum_required(VERSION 3.22)
project(biofab VERSION 0.1.0 LANGUAGES CXX)

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/../cmake")
include(FabCommon)

if(NOT TARGET fabcore::fabcore)
  find_package(fabcore 0.1 CONFIG REQUIRED)
endif()
find_package(OpenMP REQUIRED COMPONENTS CXX)
# Scene files are JSON; nlohmann-json stays private (no public header includes it).
find_package(nlohmann_json 3 REQUIRED)

# One folder per stage of the data flow (src/scene, particles, forces, integrators,
# morphology, output, verify, command; surfaces and studies as they land), all picked up by
# one recursive glob; the stages include each other's internal headers from src/.
file(GLOB_RECURSE biofab_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp")
file(GLOB biofab_headers CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/include/biofab/*.h")
add_library(biofab ${biofab_sources} ${biofab_headers})
add_library(biofab::biofab ALIAS biofab)
target_include_directories(biofab PUBLIC
  "$<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>"
  "$<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>")
target_include_directories(biofab PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/src")
target_link_libraries(biofab PUBLIC fabcore::fabcore PRIVATE OpenMP::OpenMP_CXX nlohmann_json::nlohmann_json)
fab_set_warnings(biofab)
fab_library_properties(biofab)

# The `biofab` command; its logic lives in the library (command.h) so tests can drive it.
add_executable(biofab-command app/main.cpp)
set_target_properties(biofab-command PROPERTIES OUTPUT_NAME biofab)
target_link_libraries(biofab-command PRIVATE biofab)
fab_set_warnings(biofab-command)

# biofab-bench: Google Benchmark of the implicit integrator against explicit sub-stepping
# on the thesis fusion scene and a stiff variant; installed with the tools.
find_package(benchmark CONFIG QUIET)
option(BIOFAB_BUILD_BENCHMARK "Build biofab-bench (needs libbenchmark-dev)" ${benchmark_FOUND})
if(BIOFAB_BUILD_BENCHMARK)
  if(NOT benchmark_FOUND)
    message(FATAL_ERROR "biofab-bench needs Google Benchmark: run cmake/install-deps.sh, "
                        "or configure with -DBIOFAB_BUILD_BENCHMARK=OFF")
  endif()
  file(GLOB biofab_bench_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/bench/*.cpp")
endif()
if(BIOFAB_BUILD_BENCHMARK AND biofab_bench_sources)
  add_executable(biofab-bench ${biofab_bench_sources})
  target_link_libraries(biofab-bench PRIVATE biofab benchmark::benchmark_main)
  fab_set_warnings(biofab-bench)
  fab_install_command(biofab-bench COMPONENT biofab-tools
    SUMMARY "benchmark of the biofab implicit integrator against explicit sub-stepping")
endif()

# A static libbiofab carries its private dependencies into the package config.
get_target_property(biofab_library_type biofab TYPE)
if(biofab_library_type STREQUAL "STATIC_LIBRARY")
  set(BIOFAB_STATIC_LIBRARY ON)
else()
  set(BIOFAB_STATIC_LIBRARY OFF)
endif()
fab_install_library(biofab
  RUNTIME_COMPONENT libbiofab0
  DEV_COMPONENT libbiofab-dev
  HEADER_DIR "${CMAKE_CURRENT_SOURCE_DIR}/include/biofab"
  CONFIG_TEMPLATE "${CMAKE_CURRENT_SOURCE_DIR}/biofabConfig.cmake.in")
fab_install_command(biofab-command COMPONENT biofab-tools
  SUMMARY "simulate the fusion of bioprinted cell spheroids by SPH")

if(PROJECT_IS_TOP_LEVEL)
  include(FabPackaging)
endif()
