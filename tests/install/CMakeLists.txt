# Installation and packaging checks, run by ctest like every other test:
#  install.downstream   cmake --install into a scratch prefix, then build and run examples/downstream
#                       and the installed commands (without LD_LIBRARY_PATH)
#  install.packages     cpack -G DEB, unpack the .deb files, build the downstream project against
#                       them, run the packaged commands, and lintian on the packages when installed
#  install.standalone   core, biofab and devfab configured, built and installed one by one,
#                       biofab without CGAL and OpenVDB, devfab without OpenVDB; the installed
#                       commands run from that prefix and from the prefix moved elsewhere
#  install.without_openvdb  biofab's surface, scene and command tests in a build with
#                       BIOFAB_WITH_OPENVDB=OFF, and its refusal of a scene with surfaces
set(fab_with_biofab OFF)
set(fab_with_devfab OFF)
if(TARGET biofab::biofab)
  set(fab_with_biofab ON)
endif()
if(TARGET devfab::devfab)
  set(fab_with_devfab ON)
endif()
# FabCommon.cmake writes the manual pages when it finds help2man.
set(fab_with_manpages OFF)
if(HELP2MAN_EXECUTABLE)
  set(fab_with_manpages ON)
endif()
set(fab_install_args
  -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DBUILD_DIR=${CMAKE_BINARY_DIR}
  -DWITH_BIOFAB=${fab_with_biofab} -DWITH_DEVFAB=${fab_with_devfab}
  -DWITH_MANPAGES=${fab_with_manpages}
  -DGENERATOR=${CMAKE_GENERATOR} -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
  # The downstream program is compiled like the toolkit (the asan preset's sanitizers must
  # reach the executable too, or the runtime refuses to start).
  # The stand-alone builds get the same flags: Eigen's allocator differs under ASan, so
  # mixing sanitized and plain code across a library boundary is an ABI mismatch.
  "-DCXX_FLAGS=${CMAKE_CXX_FLAGS}" "-DLINKER_FLAGS=${CMAKE_EXE_LINKER_FLAGS}"
  "-DSHARED_LINKER_FLAGS=${CMAKE_SHARED_LINKER_FLAGS}")

set(fab_install_modes downstream packages standalone)
if(fab_with_biofab)
  list(APPEND fab_install_modes without_openvdb)
endif()
foreach(mode ${fab_install_modes})
  add_test(NAME install.${mode}
    COMMAND ${CMAKE_COMMAND} ${fab_install_args} -DMODE=${mode}
            -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/${mode}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/check_install.cmake)
endforeach()
set_tests_properties(install.standalone PROPERTIES TIMEOUT 1500)
if(fab_with_biofab)
  set_tests_properties(install.without_openvdb PROPERTIES TIMEOUT 1500)
endif()
# cpack and cmake --install both install from the build tree: keep them from running together.
set_tests_properties(install.downstream install.packages PROPERTIES RESOURCE_LOCK build_tree_install)
