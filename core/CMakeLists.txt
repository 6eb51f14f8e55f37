# fabcore: what biofab and devfab share (half-edge mesh, mesh I/O, KD-tree, sparse
# Cholesky over CHOLMOD, least squares, error types). Depends on Eigen and CHOLMOD only.
cmake_minimum_required(VERSION 3.22)
project(fabcore VERSION 0.1.0 LANGUAGES CXX)

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/../cmake")
include(FabCommon)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(CHOLMOD REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)

file(GLOB fabcore_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp")
file(GLOB fabcore_headers CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/include/fabcore/*.h")
add_library(fabcore ${fabcore_sources} ${fabcore_headers})
add_library(fabcore::fabcore ALIAS fabcore)
target_compile_features(fabcore PUBLIC cxx_std_17)
target_include_directories(fabcore PUBLIC
  "$<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>"
  "$<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>")
target_link_libraries(fabcore
  PUBLIC Eigen3::Eigen
  PRIVATE SuiteSparse::CHOLMOD OpenMP::OpenMP_CXX)
fab_set_warnings(fabcore)
fab_library_properties(fabcore)

fab_install_library(fabcore
  RUNTIME_COMPONENT libfabcore0
  DEV_COMPONENT libfabcore-dev
  HEADER_DIR "${CMAKE_CURRENT_SOURCE_DIR}/include/fabcore"
  CONFIG_TEMPLATE "${CMAKE_CURRENT_SOURCE_DIR}/fabcoreConfig.cmake.in"
  EXTRA_CMAKE_FILES "${CMAKE_CURRENT_SOURCE_DIR}/../cmake/FindCHOLMOD.cmake")


# fabcore-bench: Google Benchmark of the KD-tree against nanoflann and of the Cholesky
# solver; installed with the tools (package fabcore-tools).
find_package(benchmark CONFIG QUIET)
find_path(NANOFLANN_INCLUDE_DIR nanoflann.hpp)
option(FABCORE_BUILD_BENCHMARK "Build fabcore-bench (needs libbenchmark-dev, libnanoflann-dev)"
       ${benchmark_FOUND})
if(FABCORE_BUILD_BENCHMARK)
  if(NOT benchmark_FOUND OR NOT NANOFLANN_INCLUDE_DIR)
    message(FATAL_ERROR "fabcore-bench needs Google Benchmark and nanoflann: run cmake/install-deps.sh, "
                        "or configure with -DFABCORE_BUILD_BENCHMARK=OFF")
  endif()
  file(GLOB fabcore_bench_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/bench/*.cpp")
endif()
if(FABCORE_BUILD_BENCHMARK AND fabcore_bench_sources)
  add_executable(fabcore-bench ${fabcore_bench_sources})
  # The real form of a Hermitian matrix, shared with the tests.
  target_include_directories(fabcore-bench PRIVATE "${NANOFLANN_INCLUDE_DIR}" "${PROJECT_SOURCE_DIR}/../tests/core")
  target_link_libraries(fabcore-bench PRIVATE fabcore benchmark::benchmark_main OpenMP::OpenMP_CXX)
  fab_set_warnings(fabcore-bench)
  fab_install_command(fabcore-bench COMPONENT fabcore-tools
    SUMMARY "benchmarks of the fabcore KD-tree and sparse Cholesky solver")
endif()

# fabcore-info: the core demo; reads a mesh, prints its validation report and measures.
file(GLOB fabcore_app_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/app/*.cpp")
if(fabcore_app_sources)
  add_executable(fabcore-info ${fabcore_app_sources})
  target_link_libraries(fabcore-info PRIVATE fabcore)
  target_compile_definitions(fabcore-info PRIVATE FABCORE_VERSION="${PROJECT_VERSION}")
  fab_set_warnings(fabcore-info)
  fab_install_command(fabcore-info COMPONENT fabcore-tools
    SUMMARY "print the validation report and measures of meshes")
endif()

if(PROJECT_IS_TOP_LEVEL)
  include(FabPackaging)
endif()
