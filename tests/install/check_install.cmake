# cmake -DMODE=downstream|packages|standalone|without_openvdb -DSOURCE_DIR=.. -DBUILD_DIR=.. -DWORK_DIR=..
#       -DWITH_BIOFAB=ON|OFF -DWITH_DEVFAB=ON|OFF [-DWITH_MANPAGES=ON|OFF] -P check_install.cmake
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

# The commands a prefix must hold: fabcore-info always, biofab and devfab with their halves;
# the benchmarks only when they were built (Google Benchmark found).
function(expected_commands prefix out)
  set(commands fabcore-info)
  if(WITH_BIOFAB)
    list(APPEND commands biofab)
  endif()
  if(WITH_DEVFAB)
    list(APPEND commands devfab)
  endif()
  foreach(command fabcore-bench biofab-bench)
    if(EXISTS "${prefix}/bin/${command}")
      list(APPEND commands ${command})
    endif()
  endforeach()
  set(${out} ${commands} PARENT_SCOPE)
endfunction()

# The RPATH/RUNPATH entries of an ELF file ("" when it has none).
function(elf_rpath file out)
  run(objdump -p "${file}")
  string(REGEX MATCHALL "(RPATH|RUNPATH) +[^\n]*" entries "${run_output}")
  string(REGEX REPLACE "(RPATH|RUNPATH) +" "" entries "${entries}")
  set(${out} "${entries}" PARENT_SCOPE)
endfunction()

# Runs the installed commands of `prefix` (--help, and fabcore-info on a tetrahedron) with the
# environment given after ENV; without LD_LIBRARY_PATH unless that environment sets it.
function(check_commands prefix)
  cmake_parse_arguments(arg "" "" "ENV" ${ARGN})
  expected_commands("${prefix}" commands)
  foreach(command ${commands})
    set(exe "${prefix}/bin/${command}")
    if(NOT EXISTS "${exe}")
      message(FATAL_ERROR "${exe} was not installed")
    endif()
    execute_process(COMMAND ${CMAKE_COMMAND} -E env --unset=LD_LIBRARY_PATH ${arg_ENV} "${exe}" --help
                    RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE err)
    if(NOT status EQUAL 0 OR out STREQUAL "")
      message(FATAL_ERROR "the installed ${command} does not start (exit status ${status}): "
                          "${exe} --help\n${out}${err}")
    endif()
    # --version names the command and its version (what help2man reads for the manual page);
    # the Google Benchmark programs have their own flags.
    if(command MATCHES "-bench$")
      continue()
    endif()
    execute_process(COMMAND ${CMAKE_COMMAND} -E env --unset=LD_LIBRARY_PATH ${arg_ENV} "${exe}" --version
                    RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE err)
    if(NOT status EQUAL 0 OR NOT out MATCHES "${command} [0-9]+\\.[0-9]+\\.[0-9]+")
      message(FATAL_ERROR "the installed ${command} does not print its version (exit status ${status}): "
                          "${exe} --version\n${out}${err}")
    endif()
  endforeach()
  set(mesh "${WORK_DIR}/tetrahedron.off")
  file(WRITE "${mesh}" "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n")
  execute_process(COMMAND ${CMAKE_COMMAND} -E env --unset=LD_LIBRARY_PATH ${arg_ENV}
                          "${prefix}/bin/fabcore-info" "${mesh}"
                  RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT status EQUAL 0 OR NOT out MATCHES "4 vertices, 4 faces.*genus +0")
    message(FATAL_ERROR "the installed fabcore-info did not describe a tetrahedron "
                        "(exit status ${status}):\n${out}${err}")
  endif()
  string(REPLACE ";" " " commands "${commands}")
  message(STATUS "commands start from ${prefix}: ${commands}")
endfunction()

# A biofab built without OpenVDB: its library needs no OpenVDB or TBB, it runs a scene without
# surfaces, and refuses one with them (exit status 2, saying how to enable them, nothing written).
function(check_without_openvdb biofab library_dir)
  file(GLOB libraries "${library_dir}/libbiofab.so.*.*")
  foreach(library ${libraries})
    run(objdump -p "${library}")
    if(run_output MATCHES "NEEDED +lib(openvdb|tbb)")
      message(FATAL_ERROR "${library}, built with BIOFAB_WITH_OPENVDB=OFF, still needs ${CMAKE_MATCH_1}")
    endif()
  endforeach()
  set(plain "${WORK_DIR}/no_surface.json")
  file(WRITE "${plain}" [=[{"spheroids": [{"center": [0, 0, 0], "radius": 1, "particles": 30}], "time": {"frames": 2}}]=])
  execute_process(COMMAND "${biofab}" run "${plain}" --out "${WORK_DIR}/no_surface" --quiet
                  RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT status EQUAL 0)
    message(FATAL_ERROR "biofab without OpenVDB did not run a scene without surfaces (status ${status}):\n${out}${err}")
  endif()
  set(surface "${WORK_DIR}/surface.json")
  file(WRITE "${surface}"
       [=[{"spheroids": [{"center": [0, 0, 0], "radius": 1, "particles": 30}], "time": {"frames": 2}, "output": {"surface": true}}]=])
  file(REMOVE_RECURSE "${WORK_DIR}/surface_out")
  execute_process(COMMAND "${biofab}" run "${surface}" --out "${WORK_DIR}/surface_out" --quiet
                  RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT status EQUAL 2 OR NOT err MATCHES "output.surface: .*BIOFAB_WITH_OPENVDB=ON" OR EXISTS "${WORK_DIR}/surface_out")
    message(FATAL_ERROR "biofab without OpenVDB did not refuse a scene with surfaces as it should "
                        "(status ${status}, want 2, and no output):\n${out}${err}")
  endif()
  message(STATUS "biofab without OpenVDB runs scenes without surfaces and refuses surfaces: ${err}")
endfunction()

# A prefix install: every command runs without LD_LIBRARY_PATH, because the commands and
# the libraries carry only RPATHs relative to themselves ($ORIGIN...), so the prefix works
# anywhere; and each command has its manual page when help2man made them.
function(check_prefix_commands prefix)
  expected_commands("${prefix}" commands)
  file(GLOB libraries "${prefix}/lib/x86_64-linux-gnu/lib*.so.*.*")
  foreach(command ${commands})
    list(APPEND elf_files "${prefix}/bin/${command}")
  endforeach()
  foreach(file ${elf_files} ${libraries})
    elf_rpath("${file}" rpath)
    if(rpath STREQUAL "")
      message(FATAL_ERROR "${file} has no RPATH: it finds the toolkit's libraries only "
                          "through LD_LIBRARY_PATH")
    endif()
    string(REPLACE ":" ";" entries "${rpath}")
    foreach(entry ${entries})
      if(NOT entry MATCHES "^\\$ORIGIN(/|$)")
        message(FATAL_ERROR "${file} has the RPATH ${rpath}: ${entry} is not relative to the "
                            "file ($ORIGIN), so the prefix cannot move")
      endif()
    endforeach()
  endforeach()
  if(WITH_MANPAGES)
    foreach(command ${commands})
      if(NOT EXISTS "${prefix}/share/man/man1/${command}.1.gz")
        message(FATAL_ERROR "no manual page share/man/man1/${command}.1.gz in ${prefix}")
      endif()
    endforeach()
  endif()
  check_commands("${prefix}")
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
  check_prefix_commands("${WORK_DIR}/prefix")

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

  # Debian's packages carry no RPATH (the libraries lie where the dynamic loader looks), so
  # the unpacked commands need LD_LIBRARY_PATH here.
  file(GLOB libraries "${root}/usr/lib/x86_64-linux-gnu/lib*.so.*.*")
  file(GLOB commands "${root}/usr/bin/*")
  foreach(file ${libraries} ${commands})
    elf_rpath("${file}" rpath)
    if(NOT rpath STREQUAL "")
      message(FATAL_ERROR "the packaged ${file} has the RPATH ${rpath}")
    endif()
  endforeach()
  check_commands("${root}/usr" ENV "LD_LIBRARY_PATH=${root}/usr/lib/x86_64-linux-gnu")

  # Every package has its copyright, and a changelog.gz that starts with its version.
  foreach(deb ${debs})
    run(dpkg-deb --field "${deb}" Package Version)
    string(REGEX MATCH "Package: ([^\n]+)" _ "${run_output}")
    set(package "${CMAKE_MATCH_1}")
    string(REGEX MATCH "Version: ([^\n]+)" _ "${run_output}")
    set(version "${CMAKE_MATCH_1}")
    if(NOT EXISTS "${root}/usr/share/doc/${package}/copyright")
      message(FATAL_ERROR "${package} has no usr/share/doc/${package}/copyright")
    endif()
    set(changelog "${root}/usr/share/doc/${package}/changelog.gz")
    if(NOT EXISTS "${changelog}")
      message(FATAL_ERROR "${package} has no usr/share/doc/${package}/changelog.gz")
    endif()
    run(gzip -dc "${changelog}")
    if(NOT run_output MATCHES "^[a-z0-9.+-]+ \\(([^)]+)\\)")
      message(FATAL_ERROR "${changelog} does not start with a Debian changelog entry")
    endif()
    if(NOT CMAKE_MATCH_1 STREQUAL version)
      message(FATAL_ERROR "the changelog of ${package} starts at ${CMAKE_MATCH_1}, the package "
                          "is ${version}: add an entry to cmake/debian/changelog")
    endif()
  endforeach()

  # lintian, when installed (cmake/install-deps.sh installs it): no error and no warning.
  find_program(LINTIAN lintian)
  if(LINTIAN)
    execute_process(COMMAND "${LINTIAN}" --fail-on error,warning ${debs}
                    RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE err)
    if(NOT status EQUAL 0 OR out MATCHES "(^|\n)[EW]: ")
      message(FATAL_ERROR "lintian reports on the packages (exit status ${status}):\n${out}${err}")
    endif()
    string(REPLACE ";" " " packages "${found}")
    message(STATUS "lintian: no error and no warning on ${packages}")
  else()
    message(STATUS "lintian not found: the packages are not checked with it")
  endif()

elseif(MODE STREQUAL "without_openvdb")
  # The whole biofab test suite's surface, scene and command parts in a build without OpenVDB
  # (the option only swaps src/surfaces/level_sets.cpp for its refusing stand-in), and that
  # build's command refusing a scene that asks for surfaces.
  set(build "${WORK_DIR}/build")
  run(${CMAKE_COMMAND} -S "${SOURCE_DIR}" -B "${build}" -G "${GENERATOR}" -DCMAKE_CXX_COMPILER=${CXX_COMPILER}
      -DCMAKE_BUILD_TYPE=Release -DFAB_WARNINGS_AS_ERRORS=ON -DFAB_BUILD_DEVFAB=OFF
      -DBIOFAB_WITH_OPENVDB=OFF -DCMAKE_DISABLE_FIND_PACKAGE_OpenVDB=ON -DBIOFAB_BUILD_BENCHMARK=OFF
      "-DCMAKE_CXX_FLAGS=${CXX_FLAGS}" "-DCMAKE_EXE_LINKER_FLAGS=${LINKER_FLAGS}"
      "-DCMAKE_SHARED_LINKER_FLAGS=${SHARED_LINKER_FLAGS}")
  run(${CMAKE_COMMAND} --build "${build}" -j 2 --target biofab-tests biofab-command)
  run("${build}/tests/biofab-tests" "--gtest_filter=Surfaces*:AppCommand.*:AppScene.*:AppExamples.*")
  string(REGEX MATCH "\\[  PASSED  \\] [0-9]+ tests" passed "${run_output}")
  message(STATUS "biofab tests without OpenVDB: ${passed}")
  check_without_openvdb("${build}/biofab/biofab" "${build}/biofab")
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
    # The lab that needs no surfaces: biofab without OpenVDB (and never CGAL).
    run(${CMAKE_COMMAND} -S "${SOURCE_DIR}/biofab" -B "${WORK_DIR}/biofab" ${common}
        -DCMAKE_DISABLE_FIND_PACKAGE_CGAL=ON -DBIOFAB_WITH_OPENVDB=OFF -DCMAKE_DISABLE_FIND_PACKAGE_OpenVDB=ON)
    run(${CMAKE_COMMAND} --build "${WORK_DIR}/biofab" -j 2)
    run(${CMAKE_COMMAND} --install "${WORK_DIR}/biofab" --prefix "${prefix}")
    check_without_openvdb("${prefix}/bin/biofab" "${prefix}/lib/x86_64-linux-gnu")
  endif()
  if(WITH_DEVFAB)
    run(${CMAKE_COMMAND} -S "${SOURCE_DIR}/devfab" -B "${WORK_DIR}/devfab" ${common}
        -DCMAKE_DISABLE_FIND_PACKAGE_OpenVDB=ON)
    run(${CMAKE_COMMAND} --build "${WORK_DIR}/devfab" -j 2)
    run(${CMAKE_COMMAND} --install "${WORK_DIR}/devfab" --prefix "${prefix}")
  endif()
  check_downstream("${prefix}")
  # The README's stand-alone steps give a prefix whose commands start as they are; a prefix
  # that moves keeps working (nothing points back into the build folders).
  check_prefix_commands("${prefix}")
  file(RENAME "${prefix}" "${WORK_DIR}/moved-prefix")
  check_commands("${WORK_DIR}/moved-prefix")
else()
  message(FATAL_ERROR "unknown MODE '${MODE}'")
endif()
