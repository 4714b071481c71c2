# Sanitizer and fuzzing builds (scripts/sanitize_and_fuzz.sh configures one; `make test` runs it).
#   -DGRANMD_SANITIZE=ON  AddressSanitizer + UndefinedBehaviorSanitizer on everything compiled here:
#                         out-of-bounds reads, use-after-free, leaks, signed overflow, misaligned
#                         or null accesses abort the test that hits them (no recovery).
#   -DGRANMD_FUZZ=ON      clang only: every module also instrumented for libFuzzer's coverage
#                         (-fsanitize=fuzzer-no-link), and the fuzz targets of fuzz/ built
#                         (cmake/fuzz.cmake).
# Neither changes a normal build: both are OFF by default, and the release flags stay as they are.
option(GRANMD_SANITIZE "build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(GRANMD_FUZZ "build the libFuzzer targets of fuzz/ (clang)" OFF)
if(GRANMD_SANITIZE OR GRANMD_FUZZ)
  # Frame pointers for readable reports; -O1 keeps the build and the tests quick under ASan.
  set(GRANMD_SAN_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=all
      -fno-omit-frame-pointer)
  add_compile_options(${GRANMD_SAN_FLAGS})
  add_link_options(-fsanitize=address,undefined)
endif()
if(GRANMD_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "GRANMD_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
