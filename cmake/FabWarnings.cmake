# fab_set_warnings(target): the warning set every target of the toolkit compiles with.
# FAB_WARNINGS_AS_ERRORS (ON in the CI and asan presets) turns them into errors.
option(FAB_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)
function(fab_set_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
  if(FAB_WARNINGS_AS_ERRORS)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
  # Under -fsanitize GCC's flow analysis reports maybe-uninitialized inside library headers
  # the toolkit only instantiates (std::regex's automaton, boost::optional in CGAL's
  # point-in-mesh test); the warning stays on in every other build.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_FLAGS MATCHES "-fsanitize")
    target_compile_options(${target} PRIVATE -Wno-maybe-uninitialized)
  endif()
endfunction()
