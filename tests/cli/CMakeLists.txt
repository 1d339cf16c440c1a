# End-to-end tests of the gyronoise executable (exit codes, messages, outputs).
file(GLOB _srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
if(_srcs)
  add_executable(test_cli ${_srcs})
  target_link_libraries(test_cli PRIVATE gyronoise::io nlohmann_json::nlohmann_json
                        GTest::gtest GTest::gmock GTest::gtest_main)
  target_include_directories(test_cli PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(test_cli PRIVATE
    GYRONOISE_CLI="$<TARGET_FILE:gyronoise>"
    GYRONOISE_TEST_DATA_DIR="${GYRONOISE_TEST_DATA_DIR}"
    GYRONOISE_SOURCE_DIR="${GYRONOISE_SOURCE_DIR}")
  # The bag tests write their bags through the formats' own libraries (tests/io's
  # ros_bag_writers.hpp and mcap_writer.hpp): rosbag_storage, sqlite3, Fast-CDR, zstd, lz4.
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(GYRONOISE_CLI_TEST_BAGS REQUIRED IMPORTED_TARGET sqlite3 libzstd liblz4)
  find_package(fastcdr REQUIRED)
  find_package(Boost 1.74 REQUIRED COMPONENTS filesystem)
  # The ROS 1 libraries and include directories io/CMakeLists.txt found (cached variables).
  foreach(lib rosbag_storage roslz4 roscpp_serialization rostime cpp_common console_bridge)
    target_link_libraries(test_cli PRIVATE ${GYRONOISE_ROS1_${lib}})
  endforeach()
  foreach(dir pluginlib class_loader rcutils rcpputils ament_index_cpp)
    target_include_directories(test_cli SYSTEM PRIVATE ${GYRONOISE_ROS1_INCLUDE_${dir}})
  endforeach()
  target_link_libraries(test_cli PRIVATE PkgConfig::GYRONOISE_CLI_TEST_BAGS fastcdr Boost::filesystem)
  add_dependencies(test_cli gyronoise)
  gtest_discover_tests(test_cli DISCOVERY_TIMEOUT 60 PROPERTIES LABELS cli)
endif()
