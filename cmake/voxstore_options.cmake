# Compiler flags shared by every voxstore target, applied through voxstore_flags.
add_library(voxstore_flags INTERFACE)
target_compile_options(voxstore_flags INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wno-missing-field-initializers)
if(VOXSTORE_WARNINGS_AS_ERRORS)
  target_compile_options(voxstore_flags INTERFACE -Werror)
endif()
if(VOXSTORE_SANITIZE)
  target_compile_options(voxstore_flags INTERFACE -fsanitize=${VOXSTORE_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  target_link_options(voxstore_flags INTERFACE -fsanitize=${VOXSTORE_SANITIZE})
endif()

# VOXSTORE_FUZZING: VOXSTORE_BUILD_FUZZERS asked for and the compiler links libFuzzer (clang). Every
# library then carries libFuzzer's coverage instrumentation, and checksums are not verified
# (ChecksumMatches, storage/base/checksum.h); tests/fuzz links the fuzzer driver.
set(VOXSTORE_FUZZING OFF)
if(VOXSTORE_BUILD_FUZZERS)
  include(CheckCXXSourceCompiles)
  set(CMAKE_REQUIRED_LINK_OPTIONS -fsanitize=fuzzer)
  check_cxx_source_compiles([[
    #include <cstddef>
    #include <cstdint>
    extern "C" int LLVMFuzzerTestOneInput(const uint8_t*, size_t) { return 0; }]] VOXSTORE_HAVE_LIBFUZZER)
  unset(CMAKE_REQUIRED_LINK_OPTIONS)
  if(VOXSTORE_HAVE_LIBFUZZER)
    set(VOXSTORE_FUZZING ON)
    target_compile_options(voxstore_flags INTERFACE -fsanitize=fuzzer-no-link)
    target_compile_definitions(voxstore_flags INTERFACE FUZZING_BUILD_MODE_UNSAFE_FOR_PRODUCTION)
  else()
    message(STATUS "VOXSTORE_BUILD_FUZZERS: ${CMAKE_CXX_COMPILER_ID} cannot link -fsanitize=fuzzer; "
                   "fuzz targets skipped (configure with CC=clang CXX=clang++, apt-get install clang)")
  endif()
endif()

# voxstore_library(NAME SOURCES...): one static library per folder. The repo top is the include root
# of the internal headers in the build tree only: an install has include/voxstore/ (from voxstore_base).
# voxstore_flags reaches the project's own targets but is left out of the exported usage requirements.
function(voxstore_library name)
  add_library(${name} STATIC ${ARGN})
  target_include_directories(${name} PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
  target_link_libraries(${name} PUBLIC voxstore_base $<BUILD_INTERFACE:voxstore_flags>)
endfunction()
