# cmake -DMODE=downstream|packages|standalone -DSOURCE_DIR=.. -DBUILD_DIR=.. -DWORK_DIR=..
#       -DWITH_BIOFAB=ON|OFF -DWITH_DEVFAB=ON|OFF -P check_install.cmake
cmake_minimum_required(VERSION 3.22)

function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT status EQUAL 0)
    string(REPLACE ";" " " command "${ARGN}")
    message(FATAL_ERROR "command failed (${status}): ${command}\n${out}\n${err}")
  endif()
  set(run_output "${out}" PARENT_SCOPE)
endfunction()

# Configures, builds and runs examples/downstream against `prefix`.
function(check_downstream prefix)
  set(build "${WORK_DIR}/downstream-build")
  file(REMOVE_RECURSE "${build}")
  run(${CMAKE_COMMAND} -S "${SOURCE_DIR}/examples/downstream" -B "${build}" -G "${GENERATOR}"
      -DCMAKE_CXX_COMPILER=${CXX_COMPILER} "-DCMAKE_PREFIX_PATH=${prefix}"
      "-DCMAKE_CXX_FLAGS=${CXX_FLAGS}" "-DCMAKE_EXE_LINKER_FLAGS=${LINKER_FLAGS}"
      -DWITH_BIOFAB=${WITH_BIOFAB} -DWITH_DEVFAB=${WITH_DEVFAB})
  run(${CMAKE_COMMAND} --build "${build}")
  run(${CMAKE_COMMAND} -E env "LD_LIBRARY_PATH=${prefix}/lib/x86_64-linux-gnu:${prefix}/lib"
      "${build}/downstream")
  message(STATUS "downstream: ${run_output}")
  if(WITH_BIOFAB AND NOT run_output MATCHES "biofab ")
    message(FATAL_ERROR "the downstream program did not link biofab")
  endif()
  if(WITH_DEVFAB AND NOT run_output MATCHES "devfab ")
    message(FATAL_ERROR "the downstream program did not link devfab")
  endif()
endfunction()

file(REMOVE_RECURSE "${WORK_DIR}")
file(MAKE_DIRECTORY "${WORK_DIR}")

if(MODE STREQUAL "downstream")
  run(${CMAKE_COMMAND} --install "${BUILD_DIR}" --prefix "${WORK_DIR}/prefix")
  foreach(file include/fabcore/halfedge_mesh.h lib/x86_64-linux-gnu/cmake/fabcore/fabcoreConfig.cmake
               lib/x86_64-linux-gnu/cmake/fabcore/fabcoreConfigVersion.cmake
               lib/x86_64-linux-gnu/cmake/fabcore/FindCHOLMOD.cmake lib/x86_64-linux-gnu/libfabcore.so.0)
    if(NOT EXISTS "${WORK_DIR}/prefix/${file}")
      message(FATAL_ERROR "cmake --install did not install ${file}")
    endif()
  endforeach()
  check_downstream("${WORK_DIR}/prefix")

elseif(MODE STREQUAL "packages")
  run(${CMAKE_COMMAND} -E chdir "${BUILD_DIR}" cpack -G DEB -B "${WORK_DIR}/debs")
  set(expected libfabcore0 libfabcore-dev fabcore-tools)
  if(WITH_BIOFAB)
    list(APPEND expected libbiofab0 libbiofab-dev biofab-tools)
  endif()
  if(WITH_DEVFAB)
    list(APPEND expected libdevfab0 libdevfab-dev devfab-tools)
  endif()
  file(GLOB debs "${WORK_DIR}/debs/*.deb")
  set(root "${WORK_DIR}/root")
  set(found "")
  foreach(deb ${debs})
    run(dpkg-deb --field "${deb}" Package)
    string(STRIP "${run_output}" package)
    list(APPEND found ${package})
    run(dpkg-deb -x "${deb}" "${root}")
  endforeach()
  foreach(package ${expected})
    if(NOT package IN_LIST found)
      message(FATAL_ERROR "cpack did not produce the package ${package} (got: ${found})")
    endif()
  endforeach()
  # The runtime package holds the versioned library with its SONAME, the -dev package the link.
  run(objdump -p "${root}/usr/lib/x86_64-linux-gnu/libfabcore.so.0")
  if(NOT run_output MATCHES "SONAME +libfabcore\\.so\\.0")
    message(FATAL_ERROR "libfabcore.so.0 has no SONAME libfabcore.so.0:\n${run_output}")
  endif()
  message(STATUS "packages: ${found}")
  check_downstream("${root}/usr")

elseif(MODE STREQUAL "standalone")
  set(prefix "${WORK_DIR}/prefix")
  set(common -G "${GENERATOR}" -DCMAKE_CXX_COMPILER=${CXX_COMPILER} -DCMAKE_BUILD_TYPE=Release
             "-DCMAKE_PREFIX_PATH=${prefix}" -DFAB_WARNINGS_AS_ERRORS=ON
             "-DCMAKE_CXX_FLAGS=${CXX_FLAGS}" "-DCMAKE_EXE_LINKER_FLAGS=${LINKER_FLAGS}"
             "-DCMAKE_SHARED_LINKER_FLAGS=${SHARED_LINKER_FLAGS}")
  run(${CMAKE_COMMAND} -S "${SOURCE_DIR}/core" -B "${WORK_DIR}/core" ${common}
      -DFABCORE_BUILD_BENCHMARK=OFF)
  run(${CMAKE_COMMAND} --build "${WORK_DIR}/core" -j 2)
  run(${CMAKE_COMMAND} --install "${WORK_DIR}/core" --prefix "${prefix}")
  if(WITH_BIOFAB)
    run(${CMAKE_COMMAND} -S "${SOURCE_DIR}/biofab" -B "${WORK_DIR}/biofab" ${common}
        -DCMAKE_DISABLE_FIND_PACKAGE_CGAL=ON)
    run(${CMAKE_COMMAND} --build "${WORK_DIR}/biofab" -j 2)
    run(${CMAKE_COMMAND} --install "${WORK_DIR}/biofab" --prefix "${prefix}")
  endif()
  if(WITH_DEVFAB)
    run(${CMAKE_COMMAND} -S "${SOURCE_DIR}/devfab" -B "${WORK_DIR}/devfab" ${common}
        -DCMAKE_DISABLE_FIND_PACKAGE_OpenVDB=ON)
    run(${CMAKE_COMMAND} --build "${WORK_DIR}/devfab" -j 2)
    run(${CMAKE_COMMAND} --install "${WORK_DIR}/devfab" --prefix "${prefix}")
  endif()
  check_downstream("${prefix}")
else()
  message(FATAL_ERROR "unknown MODE '${MODE}'")
endif()
