# One GoogleTest executable per area: tests/<area>/test_*.cpp -> test_<area>.
include(GoogleTest)
set(GYRONOISE_TEST_DATA_DIR "${CMAKE_CURRENT_SOURCE_DIR}/data")
set(GYRONOISE_SOURCE_DIR "${PROJECT_SOURCE_DIR}")

# gyronoise_test_area(area [SLOW] libs...): SLOW labels the tests "slow", which the
# sanitizer run of scripts/test skips (each such test takes > ~20 s there).
function(gyronoise_test_area area)
  # One label per area: gtest_discover_tests writes PROPERTIES unquoted, so a list of
  # labels would not survive; a slow area is labelled "slow" instead of its name.
  set(_labels ${area})
  if(ARGV1 STREQUAL "SLOW")
    set(_labels slow)
    list(REMOVE_AT ARGN 0)
  endif()
  file(GLOB _srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/test_*.cpp)
  if(NOT _srcs)
    return()
  endif()
  add_executable(test_${area} ${_srcs})
  target_link_libraries(test_${area} PRIVATE ${ARGN} GTest::gtest GTest::gmock GTest::gtest_main)
  target_include_directories(test_${area} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(test_${area} PRIVATE
    GYRONOISE_TEST_DATA_DIR="${GYRONOISE_TEST_DATA_DIR}"
    GYRONOISE_SOURCE_DIR="${GYRONOISE_SOURCE_DIR}"
    GYRONOISE_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gyronoise_warnings(test_${area})
  # TIMEOUT: a test that hangs or turns quadratic (a billion-laughs scenario, 10^5
  # events, a run that should refuse before its first trial) fails here instead of
  # holding CI; no test measures its own time (speeds are benchmarks, bench/).
  gtest_discover_tests(test_${area} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "${_labels}" TIMEOUT 400)
endfunction()

gyronoise_test_area(core gyronoise::core)
gyronoise_test_area(analysis gyronoise::analysis)
# Internals of analysis/src are tested directly (the segmentation's searches and costs,
# the DAVAR engine's window noise identification).
target_include_directories(test_analysis PRIVATE ${PROJECT_SOURCE_DIR}/analysis/src)
gyronoise_test_area(simulator gyronoise::simulator gyronoise::analysis)
# The simulator's internals (fft, flicker, generators, large_buffer, random) are
# tested directly; they are not installed, so their directory is this test's alone.
target_include_directories(test_simulator PRIVATE ${PROJECT_SOURCE_DIR}/simulator/src)
gyronoise_test_area(io gyronoise::io)
# The bag readers' internals (io/src/bag_formats.hpp) are tested directly, and the bag
# tests write their bags through the formats' own libraries (tests/io/ros_bag_writers.hpp).
target_include_directories(test_io PRIVATE ${PROJECT_SOURCE_DIR}/io/src)
find_package(PkgConfig REQUIRED)
pkg_check_modules(GYRONOISE_TEST_SQLITE REQUIRED IMPORTED_TARGET sqlite3)
find_package(fastcdr REQUIRED)
# The ROS 1 libraries and include directories io/CMakeLists.txt found (cached variables).
foreach(lib rosbag_storage roslz4 roscpp_serialization rostime cpp_common console_bridge)
  target_link_libraries(test_io PRIVATE ${GYRONOISE_ROS1_${lib}})
endforeach()
foreach(dir pluginlib class_loader rcutils rcpputils ament_index_cpp)
  target_include_directories(test_io SYSTEM PRIVATE ${GYRONOISE_ROS1_INCLUDE_${dir}})
endforeach()
find_package(Boost 1.74 REQUIRED COMPONENTS filesystem)
target_link_libraries(test_io PRIVATE PkgConfig::GYRONOISE_TEST_SQLITE fastcdr Boost::filesystem)
# The MCAP test writer (tests/io/mcap_writer.hpp) compresses chunks and sums CRCs itself.
pkg_check_modules(GYRONOISE_TEST_MCAP REQUIRED IMPORTED_TARGET libzstd liblz4)
target_link_libraries(test_io PRIVATE PkgConfig::GYRONOISE_TEST_MCAP ZLIB::ZLIB)
if(TARGET gyronoise::validation)
  gyronoise_test_area(validation gyronoise::validation gyronoise::io)
  # Fixed-seed Monte Carlo regression guards on shipped scenarios (seconds each in Release).
  gyronoise_test_area(regression SLOW gyronoise::validation gyronoise::io)
endif()
if(TARGET gyronoise::plots)
  gyronoise_test_area(plots gyronoise::plots)
endif()
if(TARGET gyronoise)
  add_subdirectory(cli)
endif()
if(TARGET fit_a_record)
  # Runs the programs of examples/ and checks what they print against their known truth.
  gyronoise_test_area(examples gyronoise::core)
  target_compile_definitions(test_examples PRIVATE GYRONOISE_EXAMPLE_FIT_A_RECORD="$<TARGET_FILE:fit_a_record>")
  add_dependencies(test_examples fit_a_record)
endif()
add_subdirectory(consumer)

# The one definition rule on the library objects (scripts/check-odr): Debug builds only,
# where identical inline functions compile to identical code in every object.
if(CMAKE_BUILD_TYPE STREQUAL "Debug")
  find_program(GYRONOISE_ODR_PYTHON NAMES python3 HINTS /usr/bin REQUIRED)
  add_test(NAME odr.weak_symbols
           COMMAND ${GYRONOISE_ODR_PYTHON} ${PROJECT_SOURCE_DIR}/scripts/check-odr ${PROJECT_BINARY_DIR})
  set_tests_properties(odr.weak_symbols PROPERTIES LABELS odr TIMEOUT 120)
endif()
