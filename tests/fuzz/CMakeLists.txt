# Fuzz testing (README.md here). With FAB_BUILD_FUZZERS=ON (clang; FabFuzzing.cmake has
# instrumented the whole build) this folder builds the libFuzzer targets
#   fuzz_obj, fuzz_off, fuzz_ply   the mesh readers of core (mesh_io_*.cpp)
#   fuzz_scene                     biofab's scene loader (biofab::parse_scene)
#   fuzz_devfab_args               devfab's command lines (devfab::internal::parse_command)
# and the binary PLY seeds. In every other build it adds the ctest test fuzz.smoke, which
# configures such a build with clang, builds the targets and runs each for a fixed time.
set(fab_fuzz_targets fuzz_obj fuzz_off fuzz_ply fuzz_scene fuzz_devfab_args)

if(FAB_BUILD_FUZZERS)
  # fab_add_fuzzer(name SOURCES ... LIBRARIES ... INCLUDES ...): tests/fuzz/<name>.cpp and the
  # given sources, linked with libFuzzer's main.
  function(fab_add_fuzzer name)
    cmake_parse_arguments(arg "" "" "SOURCES;LIBRARIES;INCLUDES" ${ARGN})
    add_executable(${name} "${CMAKE_CURRENT_SOURCE_DIR}/${name}.cpp" ${arg_SOURCES})
    target_link_libraries(${name} PRIVATE ${arg_LIBRARIES})
    target_include_directories(${name} PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}" ${arg_INCLUDES})
    target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
    target_link_options(${name} PRIVATE -fsanitize=fuzzer)
    # The toolkit's warnings, as errors in every build: clang warns of some things GCC does not,
    # in the parts' own code too, which FAB_WARNINGS_AS_ERRORS decides about.
    fab_set_warnings(${name})
    target_compile_options(${name} PRIVATE -Werror)
  endfunction()

  # The readers are fuzzed on bytes, through the functions read_mesh hands a file's bytes to.
  set(fab_core_internal "${PROJECT_SOURCE_DIR}/core/src")
  fab_add_fuzzer(fuzz_obj LIBRARIES fabcore::fabcore INCLUDES "${fab_core_internal}")
  fab_add_fuzzer(fuzz_off LIBRARIES fabcore::fabcore INCLUDES "${fab_core_internal}")
  fab_add_fuzzer(fuzz_ply LIBRARIES fabcore::fabcore INCLUDES "${fab_core_internal}")

  # Binary PLY seeds (little and big endian, whole and broken), written at build time by the
  # project's own PLY writer and byte packing into <build>/tests/fuzz/corpus/ply.
  add_executable(fuzz_ply_seeds "${CMAKE_CURRENT_SOURCE_DIR}/make_ply_seeds.cpp")
  target_link_libraries(fuzz_ply_seeds PRIVATE fabcore::fabcore)
  fab_set_warnings(fuzz_ply_seeds)
  target_compile_options(fuzz_ply_seeds PRIVATE -Werror)
  set(fab_ply_seeds "${CMAKE_CURRENT_BINARY_DIR}/corpus/ply")
  add_custom_command(OUTPUT "${fab_ply_seeds}/seeds.stamp"
    COMMAND fuzz_ply_seeds "${fab_ply_seeds}"
    COMMAND ${CMAKE_COMMAND} -E touch "${fab_ply_seeds}/seeds.stamp"
    DEPENDS fuzz_ply_seeds
    COMMENT "Writing the binary PLY seeds of fuzz_ply"
    VERBATIM)
  add_custom_target(fuzz_ply_corpus DEPENDS "${fab_ply_seeds}/seeds.stamp")
  add_dependencies(fuzz_ply fuzz_ply_corpus)

  if(TARGET biofab::biofab)
    fab_add_fuzzer(fuzz_scene LIBRARIES biofab::biofab)
  else()
    message(STATUS "fuzz_scene is not built: biofab is off (FAB_BUILD_BIOFAB)")
  endif()

  # devfab's argument reading alone: its two sources need fabcore only (no CGAL, no pipeline),
  # so the target builds whether or not devfab itself is part of this build.
  set(fab_devfab "${PROJECT_SOURCE_DIR}/devfab")
  fab_add_fuzzer(fuzz_devfab_args
    SOURCES "${fab_devfab}/src/command/arguments.cpp" "${fab_devfab}/src/blueprint/page_size.cpp"
    LIBRARIES fabcore::fabcore
    INCLUDES "${fab_devfab}/include" "${fab_devfab}/src")
  return()
endif()

# ---- fuzz.smoke: the targets built with clang in a nested build and run briefly -------------
find_program(FAB_FUZZ_CXX_COMPILER NAMES clang++ clang++-19 clang++-18 clang++-17 clang++-16 clang++-15 clang++-14
             DOC "clang++ for the nested fuzz build of the test fuzz.smoke")
if(NOT FAB_FUZZ_CXX_COMPILER)
  message(STATUS "clang++ not found: the fuzz smoke test (fuzz.smoke) is not added")
  return()
endif()
if(CMAKE_CXX_FLAGS MATCHES "-fsanitize")
  message(STATUS "sanitizer build: the fuzz smoke test (fuzz.smoke) runs in the plain builds only")
  return()
endif()
set(FAB_FUZZ_SMOKE_SECONDS 30 CACHE STRING "Seconds fuzz.smoke runs each fuzz target")
add_test(NAME fuzz.smoke
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/smoke
          -DGENERATOR=${CMAKE_GENERATOR} -DCXX_COMPILER=${FAB_FUZZ_CXX_COMPILER}
          -DSECONDS=${FAB_FUZZ_SMOKE_SECONDS} "-DTARGETS=${fab_fuzz_targets}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/check_fuzz.cmake)
# The nested build takes both cores; the whole run about 6.5 minutes on two from scratch.
set_tests_properties(fuzz.smoke PROPERTIES TIMEOUT 1500 PROCESSORS 2 LABELS fuzz)
message(STATUS "fuzz.smoke: fuzz targets built with ${FAB_FUZZ_CXX_COMPILER}, ${FAB_FUZZ_SMOKE_SECONDS} s each")
