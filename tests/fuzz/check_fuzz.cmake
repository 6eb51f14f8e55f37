# The ctest test fuzz.smoke (tests/fuzz/CMakeLists.txt):
#   cmake -DSOURCE_DIR=.. -DWORK_DIR=.. -DCXX_COMPILER=clang++ -DGENERATOR=Ninja -DSECONDS=30
#         "-DTARGETS=fuzz_obj;fuzz_off;..." -P check_fuzz.cmake
# Configures a lean clang build with FAB_BUILD_FUZZERS=ON in WORK_DIR/build (core, biofab
# without OpenVDB, no devfab library, no benchmarks; kept between runs, so a second run only
# rebuilds what changed), builds the fuzz targets and runs each for SECONDS from its seed
# corpus. Fails when a target does not build, or when a run ends with a finding (a crash, a
# sanitizer report, an uncaught exception, a timeout or running out of memory): the input
# that caused it is kept in WORK_DIR/runs/<target>/artifacts/.
cmake_minimum_required(VERSION 3.22)

function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT status EQUAL 0)
    string(REPLACE ";" " " command "${ARGN}")
    message(FATAL_ERROR "command failed (${status}): ${command}\n${out}\n${err}")
  endif()
endfunction()

string(TIMESTAMP start "%s")
set(build "${WORK_DIR}/build")
run(${CMAKE_COMMAND} -S "${SOURCE_DIR}" -B "${build}" -G "${GENERATOR}" "-DCMAKE_CXX_COMPILER=${CXX_COMPILER}"
    -DCMAKE_BUILD_TYPE=RelWithDebInfo -DFAB_BUILD_FUZZERS=ON -DFAB_WARNINGS_AS_ERRORS=OFF
    -DBUILD_SHARED_LIBS=OFF -DFAB_BUILD_DEVFAB=OFF -DBIOFAB_WITH_OPENVDB=OFF
    -DFABCORE_BUILD_BENCHMARK=OFF -DBIOFAB_BUILD_BENCHMARK=OFF)
run(${CMAKE_COMMAND} --build "${build}" -j 2 --target ${TARGETS})
string(TIMESTAMP built "%s")
math(EXPR build_seconds "${built} - ${start}")
message(STATUS "fuzz targets built in ${build_seconds} s")

set(failures "")
foreach(target ${TARGETS})
  string(REGEX REPLACE "^fuzz_" "" what "${target}")
  # New inputs go to the first corpus folder, a scratch one: the seeds in the source tree stay as
  # they are.
  set(runs "${WORK_DIR}/runs/${target}")
  file(REMOVE_RECURSE "${runs}")
  file(MAKE_DIRECTORY "${runs}/corpus" "${runs}/artifacts")
  set(corpora "${runs}/corpus" "${SOURCE_DIR}/tests/fuzz/corpus/${what}")
  if(EXISTS "${build}/tests/fuzz/corpus/${what}")
    list(APPEND corpora "${build}/tests/fuzz/corpus/${what}")
  endif()
  execute_process(
    COMMAND "${build}/tests/fuzz/${target}" ${corpora} -max_total_time=${SECONDS} -timeout=10
            -rss_limit_mb=2048 -print_final_stats=1 "-dict=${SOURCE_DIR}/tests/fuzz/${what}.dict"
            "-artifact_prefix=${runs}/artifacts/"
    RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE err)
  string(REGEX MATCH "stat::number_of_executed_units: *[0-9]+" executions "${err}")
  string(REGEX REPLACE ".*: *" "" executions "${executions}")
  file(GLOB artifacts "${runs}/artifacts/*")
  if(NOT status EQUAL 0 OR artifacts)
    # The report: libFuzzer's and the sanitizer's lines, the end of them being the most useful.
    string(LENGTH "${err}" length)
    if(length GREATER 12000)
      math(EXPR from "${length} - 12000")
      string(SUBSTRING "${err}" ${from} 12000 err)
    endif()
    message("${target}: a finding (exit status ${status}), input kept in ${runs}/artifacts:\n${artifacts}\n${err}")
    list(APPEND failures ${target})
  else()
    message(STATUS "${target}: ${SECONDS} s, ${executions} executions, no finding")
  endif()
endforeach()

string(TIMESTAMP end "%s")
math(EXPR total_seconds "${end} - ${start}")
if(failures)
  message(FATAL_ERROR "fuzz.smoke: findings in ${failures} (${total_seconds} s in all); to reproduce, run the "
                      "target on the kept input (tests/fuzz/README.md)")
endif()
message(STATUS "fuzz.smoke: no finding in ${TARGETS} (${total_seconds} s in all, ${build_seconds} s of it building)")
