# Settings and helpers shared by the three projects (core, biofab, devfab).
include_guard(GLOBAL)
# Debian's multiarch library folder (lib/x86_64-linux-gnu) for every prefix, as Debian's
# packages and /usr/local use it; GNUInstallDirs would pick it only for the /usr prefix.
if(NOT DEFINED CMAKE_INSTALL_LIBDIR AND CMAKE_LIBRARY_ARCHITECTURE AND EXISTS /etc/debian_version)
  set(CMAKE_INSTALL_LIBDIR "lib/${CMAKE_LIBRARY_ARCHITECTURE}" CACHE PATH "Object code libraries")
endif()
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
include(FabWarnings)

# A cache option, so it holds in every project's directory scope when built together.
option(BUILD_SHARED_LIBS "Build shared libraries (with SONAME) instead of static ones" ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
# Installed executables find the toolkit's libraries in a non-system prefix.
if(NOT DEFINED CMAKE_INSTALL_RPATH)
  set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
endif()

# fab_library_properties(target): version and SONAME from the project's version.
function(fab_library_properties target)
  set_target_properties(${target} PROPERTIES
    VERSION ${PROJECT_VERSION}
    SOVERSION ${PROJECT_VERSION_MAJOR}
    EXPORT_NAME ${target})
endfunction()

# fab_install_library(target RUNTIME_COMPONENT c DEV_COMPONENT c HEADER_DIR d
#                     CONFIG_TEMPLATE f [EXTRA_CMAKE_FILES f...])
# Installs the library (runtime component), its headers and the CMake package config
# (dev component) so that find_package(<target> CONFIG) gives <target>::<target>.
function(fab_install_library target)
  cmake_parse_arguments(arg "" "RUNTIME_COMPONENT;DEV_COMPONENT;HEADER_DIR;CONFIG_TEMPLATE"
                        "EXTRA_CMAKE_FILES" ${ARGN})
  set(config_dir "${CMAKE_INSTALL_LIBDIR}/cmake/${target}")
  install(TARGETS ${target} EXPORT ${target}Targets
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT ${arg_RUNTIME_COMPONENT}
      NAMELINK_COMPONENT ${arg_DEV_COMPONENT}
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT ${arg_DEV_COMPONENT}
    RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT ${arg_RUNTIME_COMPONENT}
    INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(DIRECTORY "${arg_HEADER_DIR}" DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
    COMPONENT ${arg_DEV_COMPONENT})
  install(EXPORT ${target}Targets NAMESPACE ${target}:: DESTINATION ${config_dir}
    COMPONENT ${arg_DEV_COMPONENT})
  configure_package_config_file("${arg_CONFIG_TEMPLATE}"
    "${CMAKE_CURRENT_BINARY_DIR}/${target}Config.cmake" INSTALL_DESTINATION ${config_dir})
  write_basic_package_version_file("${CMAKE_CURRENT_BINARY_DIR}/${target}ConfigVersion.cmake"
    VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
  install(FILES "${CMAKE_CURRENT_BINARY_DIR}/${target}Config.cmake"
    "${CMAKE_CURRENT_BINARY_DIR}/${target}ConfigVersion.cmake" ${arg_EXTRA_CMAKE_FILES}
    DESTINATION ${config_dir} COMPONENT ${arg_DEV_COMPONENT})
endfunction()
