# biofab: fusion of 3D-bioprinted cell spheroids by smoothed particle hydrodynamics
# (thesis sections 3.1 and 4.1). Depends on fabcore, OpenMP and (optionally, BIOFAB_WITH_OPENVDB)
# OpenVDB with TBB; never on CGAL.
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

# Surfaces of the spheroids (thesis 4.1.1, src/surfaces) need OpenVDB, on TBB; without it
# biofab builds and runs every scene that does not ask for surfaces, and refuses one that does.
option(BIOFAB_WITH_OPENVDB "Spheroid surfaces with OpenVDB (libopenvdb-dev, libboost-iostreams-dev)" ON)
if(BIOFAB_WITH_OPENVDB)
  # Debian ships OpenVDB's find module (no package config) in its own folder.
  find_path(BIOFAB_OPENVDB_MODULE_DIR FindOpenVDB.cmake
    PATHS "/usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/cmake/OpenVDB" /usr/lib/cmake/OpenVDB /usr/local/lib/cmake/OpenVDB
    NO_DEFAULT_PATH)
  if(BIOFAB_OPENVDB_MODULE_DIR)
    list(APPEND CMAKE_MODULE_PATH "${BIOFAB_OPENVDB_MODULE_DIR}")
    find_package(OpenVDB QUIET)
  endif()
  if(NOT OpenVDB_FOUND)
    message(FATAL_ERROR "biofab's surfaces need OpenVDB: run cmake/install-deps.sh biofab (libopenvdb-dev, "
                        "libboost-iostreams-dev), or configure with -DBIOFAB_WITH_OPENVDB=OFF to build without surfaces")
  endif()
endif()

# One folder per stage of the data flow (src/scene, particles, forces, integrators,
# morphology, output, verify, command; surfaces and studies as they land), all picked up by
# one recursive glob; the stages include each other's internal headers from src/.
file(GLOB_RECURSE biofab_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp")
file(GLOB biofab_headers CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/include/biofab/*.h")
# The surface stage's OpenVDB part, or its stand-in that refuses.
if(BIOFAB_WITH_OPENVDB)
  list(REMOVE_ITEM biofab_sources "${CMAKE_CURRENT_SOURCE_DIR}/src/surfaces/level_sets_disabled.cpp")
else()
  list(REMOVE_ITEM biofab_sources "${CMAKE_CURRENT_SOURCE_DIR}/src/surfaces/level_sets.cpp")
endif()
add_library(biofab ${biofab_sources} ${biofab_headers})
add_library(biofab::biofab ALIAS biofab)
target_include_directories(biofab PUBLIC
  "$<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>"
  "$<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>")
target_include_directories(biofab PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/src")
target_link_libraries(biofab PUBLIC fabcore::fabcore PRIVATE OpenMP::OpenMP_CXX nlohmann_json::nlohmann_json)
if(BIOFAB_WITH_OPENVDB)
  target_link_libraries(biofab PRIVATE OpenVDB::openvdb)
endif()
fab_set_warnings(biofab)
fab_library_properties(biofab)

# The `biofab` command; its logic lives in the library (command.h) so tests can drive it.
add_executable(biofab-command app/main.cpp)
set_target_properties(biofab-command PROPERTIES OUTPUT_NAME biofab)
target_link_libraries(biofab-command PRIVATE biofab)
fab_set_warnings(biofab-command)

# biofab-bench: Google Benchmark of the implicit integrator against explicit sub-stepping
# on the thesis fusion scene and a stiff variant, of the surface stage beside the engine, and
# of the per-step pair search against the KD-tree search it replaced; installed with the tools.
find_package(benchmark CONFIG QUIET)
option(BIOFAB_BUILD_BENCHMARK "Build biofab-bench (needs libbenchmark-dev)" ${benchmark_FOUND})
if(BIOFAB_BUILD_BENCHMARK)
  if(NOT benchmark_FOUND)
    message(FATAL_ERROR "biofab-bench needs Google Benchmark: run cmake/install-deps.sh, "
                        "or configure with -DBIOFAB_BUILD_BENCHMARK=OFF")
  endif()
  file(GLOB biofab_bench_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/bench/*.cpp")
  if(NOT BIOFAB_WITH_OPENVDB)
    list(REMOVE_ITEM biofab_bench_sources "${CMAKE_CURRENT_SOURCE_DIR}/bench/surface_bench.cpp")
  endif()
endif()
if(BIOFAB_BUILD_BENCHMARK AND biofab_bench_sources)
  add_executable(biofab-bench ${biofab_bench_sources})
  target_link_libraries(biofab-bench PRIVATE biofab benchmark::benchmark_main)
  target_include_directories(biofab-bench PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/src")  # the pair search
  fab_set_warnings(biofab-bench)
  fab_install_command(biofab-bench COMPONENT biofab-tools
    SUMMARY "benchmarks of the biofab implicit integrator, surface stage and pair search")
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
