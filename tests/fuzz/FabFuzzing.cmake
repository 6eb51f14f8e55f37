# Included by the top-level CMakeLists.txt when FAB_BUILD_FUZZERS is ON, before any part is
# added. The fuzz targets need clang's libFuzzer, and everything they call compiled with
# coverage instrumentation (-fsanitize=fuzzer-no-link) under AddressSanitizer and
# UndefinedBehaviorSanitizer. The flags go to the whole build, not to the targets alone:
# Eigen's allocator differs under ASan, so sanitized and plain code must not be mixed.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR
    "FAB_BUILD_FUZZERS=ON needs clang (libFuzzer comes with it), but this build folder compiles with "
    "${CMAKE_CXX_COMPILER_ID} (${CMAKE_CXX_COMPILER}). Configure a fresh build folder with "
    "-DCMAKE_CXX_COMPILER=clang++ (see tests/fuzz/README.md), or leave FAB_BUILD_FUZZERS off.")
endif()
if(NOT FAB_BUILD_TESTS)
  message(FATAL_ERROR "FAB_BUILD_FUZZERS=ON needs FAB_BUILD_TESTS=ON: the fuzz targets live in tests/fuzz")
endif()

set(fab_fuzz_flags -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                   -fno-omit-frame-pointer)
include(CheckCXXSourceCompiles)
set(CMAKE_REQUIRED_FLAGS "-fsanitize=fuzzer,address,undefined")
set(CMAKE_REQUIRED_LINK_OPTIONS -fsanitize=fuzzer,address,undefined)
check_cxx_source_compiles([=[
#include <cstddef>
#include <cstdint>
extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t*, std::size_t) { return 0; }
]=] FAB_LIBFUZZER_LINKS)
unset(CMAKE_REQUIRED_FLAGS)
unset(CMAKE_REQUIRED_LINK_OPTIONS)
if(NOT FAB_LIBFUZZER_LINKS)
  message(FATAL_ERROR
    "${CMAKE_CXX_COMPILER} cannot link a program with -fsanitize=fuzzer,address,undefined: clang's "
    "runtime libraries (Debian: libclang-rt-dev or libclang-common-<version>-dev) are missing")
endif()

add_compile_options(${fab_fuzz_flags})
add_link_options(-fsanitize=address,undefined)
message(STATUS "FAB_BUILD_FUZZERS: the whole build is instrumented (${fab_fuzz_flags}); "
               "fuzz targets in tests/fuzz")
