# fab_set_warnings(target): the warning set every target of the toolkit compiles with.
# FAB_WARNINGS_AS_ERRORS (ON in the CI and asan presets) turns them into errors.
option(FAB_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)
function(fab_set_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
  if(FAB_WARNINGS_AS_ERRORS)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()
