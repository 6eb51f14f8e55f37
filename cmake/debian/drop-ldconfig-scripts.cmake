# CPack post-build script (CPACK_POST_BUILD_SCRIPTS, run by `cpack -G DEB`).
# CPack's DEB generator gives every package with a library under /usr/lib a postinst and a
# postrm that do nothing but call ldconfig. Debian wants the ldconfig trigger instead, which
# the library packages carry (DEBIAN/triggers, see FabPackaging.cmake): rebuild those
# packages without the two generated scripts. Scripts with any other content are kept.
cmake_minimum_required(VERSION 3.22)

set(fab_ldconfig_script_regex
    "^#!/bin/sh\n\nset -e\n\nif \\[ \"\\$1\" = \"(configure|remove)\" \\]; then\n\tldconfig\nfi\n$")

foreach(deb IN LISTS CPACK_PACKAGE_FILES)
  if(NOT deb MATCHES "\\.deb$")
    continue()
  endif()
  set(tree "${deb}.tree")
  file(REMOVE_RECURSE "${tree}")
  execute_process(COMMAND dpkg-deb --raw-extract "${deb}" "${tree}"
                  RESULT_VARIABLE status ERROR_VARIABLE err)
  if(NOT status EQUAL 0)
    message(FATAL_ERROR "dpkg-deb --raw-extract ${deb} failed (${status}): ${err}")
  endif()
  set(dropped "")
  foreach(script postinst postrm)
    set(file "${tree}/DEBIAN/${script}")
    if(EXISTS "${file}")
      file(READ "${file}" text)
      if(text MATCHES "${fab_ldconfig_script_regex}")
        file(REMOVE "${file}")
        list(APPEND dropped ${script})
      endif()
    endif()
  endforeach()
  if(dropped)
    execute_process(COMMAND dpkg-deb --root-owner-group --build "${tree}" "${deb}"
                    RESULT_VARIABLE status OUTPUT_QUIET ERROR_VARIABLE err)
    if(NOT status EQUAL 0)
      message(FATAL_ERROR "dpkg-deb --build ${deb} failed (${status}): ${err}")
    endif()
    get_filename_component(name "${deb}" NAME)
    string(REPLACE ";" " and " dropped "${dropped}")
    message(STATUS "${name}: ldconfig left to the trigger, ${dropped} dropped")
  endif()
  file(REMOVE_RECURSE "${tree}")
endforeach()
