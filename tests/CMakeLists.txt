# GoogleTest suites, one executable per part; each part's folder holds *_test.cpp files in
# one sub-folder per stage of the part (tests/<part>/<stage>/ mirrors <part>/src/<stage>/).
find_package(GTest CONFIG REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
include(GoogleTest)

# Tests of targets the code does not meet yet, each named in an open issue: they keep
# asserting the target and fail, under the label `open` (`ctest --test-dir build/release -L open`),
# which the release and sanitizer presets leave out so that the rest of the suite gates.
# A test leaves this list when its target is met.
set(FAB_OPEN_TARGETS
  # Surface tension: Laplace pressure 2 sigma / R within 25 % (2.2 times on the 30-neighbour
  # engine; the coefficient is still calibrated, not derived).
  SurfaceTension.LaplacePressureFollowsTwiceSigmaOverTheRadius
  # Surfaces (issue: biofab surfaces, item 4): at the scenes' 100 particles per spheroid the
  # particle morphology of a static pair reads the width 1.81 against the surface's 2.00 (one
  # voxel: 0.05); within a voxel only at 2 000 particles.
  Surfaces.SilhouetteAtTheScenesResolutionMatchesTheParticles)
list(JOIN FAB_OPEN_TARGETS ":" fab_open_filter)
# Tests too long for the sanitizer build (over 30 minutes there), under the label `long`,
# which the asan preset leaves out and the release preset runs.
set(FAB_LONG_TESTS
  # The cantilever's static Newton solve at 4 and 6 particles across: about 2 minutes in
  # Release on 2 cores.
  VerifyCantilever.TipDeflectionApproachesEulerBernoulli)
list(JOIN FAB_LONG_TESTS ":" fab_long_filter)

function(fab_add_test_suite name folder)
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*.cpp")
  add_executable(${name} ${sources})
  target_link_libraries(${name} PRIVATE ${ARGN} GTest::gtest_main GTest::gmock OpenMP::OpenMP_CXX)
  target_include_directories(${name} PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/${folder}")
  fab_set_warnings(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 120 TEST_FILTER "-${fab_open_filter}:${fab_long_filter}"
    PROPERTIES ENVIRONMENT "FAB_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 120 TEST_FILTER "${fab_long_filter}" TEST_PREFIX "long."
    PROPERTIES ENVIRONMENT "FAB_SOURCE_DIR=${PROJECT_SOURCE_DIR}" LABELS long)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 120 TEST_FILTER "${fab_open_filter}" TEST_PREFIX "open."
    PROPERTIES ENVIRONMENT "FAB_SOURCE_DIR=${PROJECT_SOURCE_DIR}" LABELS open)
endfunction()

fab_add_test_suite(fabcore-tests core fabcore::fabcore)
if(TARGET biofab::biofab)
  find_package(nlohmann_json 3 REQUIRED)
  fab_add_test_suite(biofab-tests biofab biofab::biofab nlohmann_json::nlohmann_json)
  # Tests of a stage's internals include its src/<stage>/*_internal.h.
  target_include_directories(biofab-tests PRIVATE "${PROJECT_SOURCE_DIR}/biofab/src")
  # The checkpoint tests kill the command as a process.
  if(TARGET biofab-command)
    target_compile_definitions(biofab-tests PRIVATE BIOFAB_EXECUTABLE="$<TARGET_FILE:biofab-command>")
  endif()
endif()
if(TARGET devfab::devfab)
  fab_add_test_suite(devfab-tests devfab devfab::devfab)
  # The kill test runs the command as a process.
  if(TARGET devfab-command)
    target_compile_definitions(devfab-tests PRIVATE DEVFAB_EXECUTABLE="$<TARGET_FILE:devfab-command>")
  endif()
endif()

add_subdirectory(install)
add_subdirectory(fuzz)
