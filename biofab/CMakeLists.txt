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

file(GLOB biofab_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp")
file(GLOB biofab_headers CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/include/biofab/*.h")
add_library(biofab ${biofab_sources} ${biofab_headers})
add_library(biofab::biofab ALIAS biofab)
target_include_directories(biofab PUBLIC
  "$<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>"
  "$<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>")
target_link_libraries(biofab PUBLIC fabcore::fabcore PRIVATE OpenMP::OpenMP_CXX)
fab_set_warnings(biofab)
fab_library_properties(biofab)

add_executable(biofab-command app/main.cpp)
set_target_properties(biofab-command PROPERTIES OUTPUT_NAME biofab)
target_link_libraries(biofab-command PRIVATE biofab)
fab_set_warnings(biofab-command)

fab_install_library(biofab
  RUNTIME_COMPONENT libbiofab0
  DEV_COMPONENT libbiofab-dev
  HEADER_DIR "${CMAKE_CURRENT_SOURCE_DIR}/include/biofab"
  CONFIG_TEMPLATE "${CMAKE_CURRENT_SOURCE_DIR}/biofabConfig.cmake.in")
install(TARGETS biofab-command RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT biofab-tools)

if(PROJECT_IS_TOP_LEVEL)
  include(FabPackaging)
endif()
