# Compiler flags of the fuzz build (-DGYRONOISE_BUILD_FUZZ=ON), included by the top-level
# CMakeLists.txt before the libraries are defined, so that every library the readers use
# is instrumented: libFuzzer's coverage (fuzzer-no-link; the fuzz targets link the
# libFuzzer driver with -fsanitize=fuzzer) and AddressSanitizer + UBSan (leaks, overflows,
# undefined behaviour such as a double too large for the integer it is cast to).
# Use a Release-like build type (RelWithDebInfo: -O2 -g) so that the fuzzer runs fast and
# the stacks name the lines. See tests/fuzz/README.md.
# Clang 15 or later: the project uses std::source_location, which libstdc++ 12 provides
# only with __builtin_source_location (Debian 12's default clang 14 lacks it).
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang" OR CMAKE_CXX_COMPILER_VERSION VERSION_LESS 15)
  message(FATAL_ERROR "GYRONOISE_BUILD_FUZZ needs clang >= 15 with libFuzzer: configure with "
                      "-DCMAKE_CXX_COMPILER=clang++-16 (packages clang-16, libclang-rt-16-dev)")
endif()
add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                    -fno-omit-frame-pointer)
add_link_options(-fsanitize=address,undefined)
