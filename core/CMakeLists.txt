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

if(PROJECT_IS_TOP_LEVEL)
  include(FabPackaging)
endif()
