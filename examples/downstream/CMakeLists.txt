# A downstream project that consumes the installed toolkit with find_package, as a lab's
# own code would. Configure with -DCMAKE_PREFIX_PATH=<install prefix>.
cmake_minimum_required(VERSION 3.22)
project(fab_downstream LANGUAGES CXX)

option(WITH_BIOFAB "Also link biofab" OFF)
option(WITH_DEVFAB "Also link devfab" OFF)

find_package(fabcore 0.1 CONFIG REQUIRED)
add_executable(downstream main.cpp)
target_link_libraries(downstream PRIVATE fabcore::fabcore)
if(WITH_BIOFAB)
  find_package(biofab 0.1 CONFIG REQUIRED)
  target_link_libraries(downstream PRIVATE biofab::biofab)
  target_compile_definitions(downstream PRIVATE WITH_BIOFAB)
endif()
if(WITH_DEVFAB)
  find_package(devfab 0.1 CONFIG REQUIRED)
  target_link_libraries(downstream PRIVATE devfab::devfab)
  target_compile_definitions(downstream PRIVATE WITH_DEVFAB)
endif()
