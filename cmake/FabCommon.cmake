# Settings and helpers shared by the three projects (core, biofab, devfab).
# Guarded per directory, not globally: built together, core/, biofab/ and devfab/ are sibling
# directories, and each needs the variables below in its own scope (a global guard left
# biofab and devfab without them, so their installed commands had no RPATH at all).
include_guard(DIRECTORY)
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
# Installed commands find the toolkit's libraries relative to themselves, so that a prefix
# works wherever it lies and without LD_LIBRARY_PATH (cmake --install --prefix DIR, or a moved
# DIR): executables look in $ORIGIN/../lib/<multiarch>, the libraries (libbiofab needs
# libfabcore) next to themselves. Under a system prefix such as /usr, where the dynamic
# loader looks anyway, fab_drop_system_rpath() takes the RPATH out again at install time.
if(NOT DEFINED CMAKE_INSTALL_RPATH)
  file(RELATIVE_PATH fab_bin_to_lib "${CMAKE_INSTALL_FULL_BINDIR}" "${CMAKE_INSTALL_FULL_LIBDIR}")
  set(CMAKE_INSTALL_RPATH "$ORIGIN/${fab_bin_to_lib}")
  set(fab_library_install_rpath "$ORIGIN")
else()
  set(fab_library_install_rpath "${CMAKE_INSTALL_RPATH}")
endif()

# Manual pages of the installed commands, written from their --help at build time.
find_program(HELP2MAN_EXECUTABLE help2man)
find_program(GZIP_EXECUTABLE gzip)
get_property(fab_help2man_reported GLOBAL PROPERTY fab_help2man_reported)
if(NOT HELP2MAN_EXECUTABLE AND NOT fab_help2man_reported)
  message(STATUS "help2man not found: the commands are installed without manual pages "
                 "(cmake/install-deps.sh installs it)")
  set_property(GLOBAL PROPERTY fab_help2man_reported ON)
endif()

# The Debian copyright and changelog that every package carries, the changelog compressed as
# Debian wants it (gzip -9n: best compression, no name or time stamp).
set(fab_debian_dir "${CMAKE_BINARY_DIR}/fab-debian")
configure_file("${CMAKE_CURRENT_LIST_DIR}/debian/copyright" "${fab_debian_dir}/copyright" COPYONLY)
configure_file("${CMAKE_CURRENT_LIST_DIR}/debian/changelog" "${fab_debian_dir}/changelog" COPYONLY)
execute_process(COMMAND "${GZIP_EXECUTABLE}" -9n -c "${fab_debian_dir}/changelog"
                OUTPUT_FILE "${fab_debian_dir}/changelog.gz" RESULT_VARIABLE fab_gzip_status)
if(NOT fab_gzip_status EQUAL 0)
  message(FATAL_ERROR "gzip could not compress ${fab_debian_dir}/changelog")
endif()

# fab_drop_system_rpath(component file...): at install time, takes the RPATH out of the
# installed files (paths relative to the prefix) when the prefix's library folder is one of
# the compiler's implicit link folders (/usr/lib/<multiarch>, /lib/<multiarch>...), which the
# dynamic loader searches anyway: Debian's packages (CPack installs them under /usr) must not
# carry one.
function(fab_drop_system_rpath component)
  set(files "")
  foreach(file IN LISTS ARGN)
    string(APPEND files " \"${file}\"")
  endforeach()
  install(CODE "
    set(fab_system_dirs \"${CMAKE_CXX_IMPLICIT_LINK_DIRECTORIES}\")
    get_filename_component(fab_libdir \"\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_LIBDIR}\" ABSOLUTE)
    list(FIND fab_system_dirs \"\${fab_libdir}\" fab_system)
    if(NOT fab_system EQUAL -1)
      foreach(fab_file ${files})
        file(RPATH_REMOVE FILE \"\$ENV{DESTDIR}\${CMAKE_INSTALL_PREFIX}/\${fab_file}\")
      endforeach()
    endif()" COMPONENT ${component})
endfunction()

# fab_install_package_docs(component): installs the copyright and the changelog into
# share/doc/<component> (each component is one Debian package of the same name), once.
function(fab_install_package_docs component)
  get_property(done GLOBAL PROPERTY fab_package_docs_${component})
  if(done)
    return()
  endif()
  set_property(GLOBAL PROPERTY fab_package_docs_${component} ON)
  install(FILES "${fab_debian_dir}/copyright" "${fab_debian_dir}/changelog.gz"
    DESTINATION "${CMAKE_INSTALL_DATAROOTDIR}/doc/${component}" COMPONENT ${component})
endfunction()

# fab_install_command(target COMPONENT c SUMMARY text): installs the command with its
# manual page (share/man/man1/<name>.1.gz, from `<name> --help` through help2man; the NAME
# line is `<name> - <text>`) when help2man is found, and the package's copyright and
# changelog.
function(fab_install_command target)
  cmake_parse_arguments(arg "" "COMPONENT;SUMMARY" "" ${ARGN})
  install(TARGETS ${target} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT ${arg_COMPONENT})
  fab_drop_system_rpath(${arg_COMPONENT} "${CMAKE_INSTALL_BINDIR}/$<TARGET_FILE_NAME:${target}>")
  fab_install_package_docs(${arg_COMPONENT})
  if(NOT HELP2MAN_EXECUTABLE OR NOT GZIP_EXECUTABLE OR CMAKE_CROSSCOMPILING)
    return()
  endif()
  get_target_property(name ${target} OUTPUT_NAME)
  if(NOT name)
    set(name ${target})
  endif()
  # The version comes from the project, not from `--version`, which not every command has.
  set(page "${CMAKE_CURRENT_BINARY_DIR}/man/${name}.1")
  add_custom_command(OUTPUT "${page}.gz"
    COMMAND ${HELP2MAN_EXECUTABLE} --no-info --section=1 "--version-string=${PROJECT_VERSION}"
            "--name=${arg_SUMMARY}" "--output=${page}" "$<TARGET_FILE:${target}>"
    COMMAND ${GZIP_EXECUTABLE} -9nf "${page}"
    DEPENDS ${target}
    COMMENT "Writing the manual page of ${name} from its --help"
    VERBATIM)
  add_custom_target(${target}-manpage ALL DEPENDS "${page}.gz")
  install(FILES "${page}.gz" DESTINATION "${CMAKE_INSTALL_MANDIR}/man1" COMPONENT ${arg_COMPONENT})
endfunction()

# fab_library_properties(target): version and SONAME from the project's version, and the
# library's install RPATH.
function(fab_library_properties target)
  set_target_properties(${target} PROPERTIES
    VERSION ${PROJECT_VERSION}
    SOVERSION ${PROJECT_VERSION_MAJOR}
    EXPORT_NAME ${target}
    INSTALL_RPATH "${fab_library_install_rpath}")
endfunction()

# fab_install_library(target RUNTIME_COMPONENT c DEV_COMPONENT c HEADER_DIR d
#                     CONFIG_TEMPLATE f [EXTRA_CMAKE_FILES f...])
# Installs the library (runtime component), its headers and the CMake package config
# (dev component) so that find_package(<target> CONFIG) gives <target>::<target>, and each
# component's copyright and changelog.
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
  get_target_property(type ${target} TYPE)
  if(type STREQUAL "SHARED_LIBRARY")
    fab_drop_system_rpath(${arg_RUNTIME_COMPONENT}
      "${CMAKE_INSTALL_LIBDIR}/$<TARGET_FILE_NAME:${target}>")
  endif()
  fab_install_package_docs(${arg_RUNTIME_COMPONENT})
  fab_install_package_docs(${arg_DEV_COMPONENT})
endfunction()
