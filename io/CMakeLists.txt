# File formats live here, at the edge: record readers, scenario YAML, JSON/CSV writers.
file(GLOB GYRONOISE_IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
set(_io_deps gyronoise::core gyronoise::analysis gyronoise::simulator)
if(TARGET gyronoise::validation)
  list(APPEND _io_deps gyronoise::validation)
endif()
# IMU bags (docs/bags.md): ROS 1 by the reader's own walk (bz2 and lz4 chunks through
# libbz2 and rosbag's roslz4; the sensor_msgs/Imu type's MD5), ROS 2 sqlite3 storage
# through sqlite3 and Fast-CDR, MCAP chunks through zstd and lz4. rosbag_storage itself
# is the tests' writer and reference reader, found here for them (cached variables).
find_package(PkgConfig REQUIRED)
pkg_check_modules(GYRONOISE_BAGS REQUIRED IMPORTED_TARGET sqlite3 libzstd liblz4)
find_package(fastcdr REQUIRED)
# rosbag_storage ships catkin's CMake files and a .pc that needs ROS 2's pluginlib.pc,
# neither usable here: its libraries are linked by path (exported as such).
set(GYRONOISE_ROS1_LIBRARIES "")
foreach(lib rosbag_storage roslz4 roscpp_serialization rostime cpp_common console_bridge bz2)
  find_library(GYRONOISE_ROS1_${lib} ${lib} REQUIRED)
  if(NOT lib STREQUAL "rosbag_storage")
    list(APPEND GYRONOISE_ROS1_LIBRARIES ${GYRONOISE_ROS1_${lib}})
  endif()
endforeach()
# rosbag/bag.h includes ROS 2's pluginlib, whose headers Debian keeps one directory
# deeper (/usr/include/pluginlib/pluginlib/...), with those of its own dependencies.
set(GYRONOISE_ROS1_INCLUDE_DIRS "")
foreach(pair pluginlib:pluginlib/class_loader.hpp class_loader:class_loader/class_loader.hpp
             rcutils:rcutils/types.h rcpputils:rcpputils/filesystem_helper.hpp
             ament_index_cpp:ament_index_cpp/get_package_prefix.hpp)
  string(REPLACE ":" ";" pair "${pair}")
  list(GET pair 0 dir)
  list(GET pair 1 header)
  find_path(GYRONOISE_ROS1_INCLUDE_${dir} ${header} PATH_SUFFIXES ${dir} REQUIRED)
  list(APPEND GYRONOISE_ROS1_INCLUDE_DIRS ${GYRONOISE_ROS1_INCLUDE_${dir}})
endforeach()
find_package(Boost 1.74 REQUIRED COMPONENTS filesystem)
gyronoise_library(io
  SOURCES ${GYRONOISE_IO_SOURCES}
  PUBLIC_DEPS ${_io_deps}
  PRIVATE_DEPS yaml-cpp nlohmann_json::nlohmann_json ZLIB::ZLIB PkgConfig::GYRONOISE_BAGS fastcdr
                 ${GYRONOISE_ROS1_LIBRARIES} Boost::filesystem)
target_include_directories(gyronoise_io PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_include_directories(gyronoise_io SYSTEM PRIVATE ${GYRONOISE_ROS1_INCLUDE_DIRS})
# The MCAP reader's CRC-32s through libdeflate (about 3x zlib's: docs/performance.md, "MCAP reader").
pkg_check_modules(GYRONOISE_MCAP_CRC REQUIRED IMPORTED_TARGET libdeflate)
target_link_libraries(gyronoise_io PRIVATE PkgConfig::GYRONOISE_MCAP_CRC)
