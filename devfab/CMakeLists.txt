# devfab: ruling patches: developable strips that approximate a triangle mesh
# (thesis sections 3.2 and 4.2). Depends on fabcore and CGAL (private); never on OpenVDB.
cmake_minimum_required(VERSION 3.22)
project(devfab VERSION 0.1.0 LANGUAGES CXX)

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/../cmake")
include(FabCommon)

if(NOT TARGET fabcore::fabcore)
  find_package(fabcore 0.1 CONFIG REQUIRED)
endif()
find_package(OpenMP REQUIRED COMPONENTS CXX)
# CGAL stays private: its headers appear only in a few .cpp files (preparation, curvature,
# closest-point projection), never in the public headers, and -frounding-math does not
# reach consumers.
find_package(CGAL 5.5 CONFIG REQUIRED)

# One folder per stage of the pipeline under src/ (prepare, field, paths, command, and the
# later ones as they come), gathered by one recursive glob: a new stage folder needs no
# CMake of its own. Public headers stay flat in include/devfab/, one per stage; a stage's
# internal headers stay in its folder, reached as "<stage>/<name>_internal.h".
file(GLOB_RECURSE devfab_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp")
file(GLOB_RECURSE devfab_internal_headers CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/*.h")
file(GLOB devfab_headers CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/include/devfab/*.h")
add_library(devfab ${devfab_sources} ${devfab_internal_headers} ${devfab_headers})
add_library(devfab::devfab ALIAS devfab)
target_include_directories(devfab PUBLIC
  "$<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>"
  "$<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>"
  PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/src")
target_link_libraries(devfab PUBLIC fabcore::fabcore PRIVATE OpenMP::OpenMP_CXX CGAL::CGAL)
# Monge_via_jet_fitting solves its fit with Eigen (which fabcore already provides).
target_compile_definitions(devfab PRIVATE CGAL_EIGEN3_ENABLED)
fab_set_warnings(devfab)
fab_library_properties(devfab)

add_executable(devfab-command app/main.cpp)
set_target_properties(devfab-command PROPERTIES OUTPUT_NAME devfab)
target_link_libraries(devfab-command PRIVATE devfab)
fab_set_warnings(devfab-command)

fab_install_library(devfab
  RUNTIME_COMPONENT libdevfab0
  DEV_COMPONENT libdevfab-dev
  HEADER_DIR "${CMAKE_CURRENT_SOURCE_DIR}/include/devfab"
  CONFIG_TEMPLATE "${CMAKE_CURRENT_SOURCE_DIR}/devfabConfig.cmake.in")
fab_install_command(devfab-command COMPONENT devfab-tools
  SUMMARY "ruling patches of triangle meshes: curvature cross-field and paths")

if(PROJECT_IS_TOP_LEVEL)
  include(FabPackaging)
endif()
