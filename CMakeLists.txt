cmake_minimum_required(VERSION 3.25)
project(gyronoise VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Gyroscope noise simulation, Allan analysis and estimator validation")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(GYRONOISE_BUILD_TESTS "Build the GoogleTest suite" ON)
option(GYRONOISE_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(GYRONOISE_BUILD_CLI "Build the gyronoise command-line tool" ON)
option(GYRONOISE_BUILD_EXAMPLES "Build the programs of examples/" ON)
option(GYRONOISE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(GYRONOISE_BUILD_PYTHON "Build the Python module gyronoise (python/; skipped when Python or pybind11 is missing)" ON)
option(GYRONOISE_BUILD_FUZZ "Build the libFuzzer targets of tests/fuzz (clang; instruments the libraries)" OFF)

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(GyronoiseWarnings)
include(GNUInstallDirs)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

if(GYRONOISE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(GYRONOISE_BUILD_FUZZ)
  include(tests/fuzz/fuzz_flags.cmake)
endif()

# Dependencies (all Debian 12 packages; see scripts/install-deps and README.md).
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)
find_package(Ceres REQUIRED)
find_package(NLopt REQUIRED)
find_package(Threads REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(ZLIB REQUIRED)
find_package(CLI11 REQUIRED)

add_subdirectory(core)
add_subdirectory(analysis)
add_subdirectory(simulator)
add_subdirectory(validation)
add_subdirectory(io)
add_subdirectory(plots)
if(GYRONOISE_BUILD_CLI)
  add_subdirectory(cli)
endif()

if(GYRONOISE_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()

if(GYRONOISE_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(GYRONOISE_BUILD_FUZZ)
  enable_testing()
  add_subdirectory(tests/fuzz)
endif()
# After the tests: the Python module registers its pytest suite with ctest.
if(GYRONOISE_BUILD_PYTHON)
  add_subdirectory(python)
endif()
if(GYRONOISE_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()

# Install and export: find_package(gyronoise) in a user's project.
include(CMakePackageConfigHelpers)
install(EXPORT gyronoiseTargets NAMESPACE gyronoise::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/gyronoise)
configure_package_config_file(cmake/gyronoiseConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/gyronoiseConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/gyronoise)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/gyronoiseConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/gyronoiseConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/gyronoiseConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/gyronoise)
