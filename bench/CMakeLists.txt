# One benchmark program per file bench/bench_*.cpp.
file(GLOB _benches CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(_src ${_benches})
  get_filename_component(_name ${_src} NAME_WE)
  add_executable(${_name} ${_src})
  target_link_libraries(${_name} PRIVATE gyronoise::io benchmark::benchmark Threads::Threads)
  foreach(_lib plots validation)
    if(TARGET gyronoise::${_lib})
      target_link_libraries(${_name} PRIVATE gyronoise::${_lib})
    endif()
  endforeach()
endforeach()
# bench_simulator times the internal FFT and flicker generators (not installed).
target_include_directories(bench_simulator PRIVATE ${PROJECT_SOURCE_DIR}/simulator/src)
# bench_segmentation runs the internal optimal-partitioning reference (analysis/src).
target_include_directories(bench_segmentation PRIVATE ${PROJECT_SOURCE_DIR}/analysis/src)
# bench_window_noise_id times the DAVAR engine's internal noise identification.
target_include_directories(bench_window_noise_id PRIVATE ${PROJECT_SOURCE_DIR}/analysis/src)
# bench_mcap times the internal MCAP reader (io/src) on bags of the tests' MCAP writer.
target_include_directories(bench_mcap PRIVATE ${PROJECT_SOURCE_DIR}/io/src ${PROJECT_SOURCE_DIR}/tests)
# bench_bags writes its bags once with the tests' writers (tests/io/ros_bag_writers.hpp,
# mcap_writer.hpp), which need the formats' own libraries (io/CMakeLists.txt found them).
if(TARGET bench_bags)
  target_include_directories(bench_bags PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(GYRONOISE_BENCH_BAGS REQUIRED IMPORTED_TARGET sqlite3 libzstd liblz4)
  find_package(fastcdr REQUIRED)
  find_package(Boost 1.74 REQUIRED COMPONENTS filesystem)
  foreach(lib rosbag_storage roslz4 roscpp_serialization rostime cpp_common console_bridge)
    target_link_libraries(bench_bags PRIVATE ${GYRONOISE_ROS1_${lib}})
  endforeach()
  foreach(dir pluginlib class_loader rcutils rcpputils ament_index_cpp)
    target_include_directories(bench_bags SYSTEM PRIVATE ${GYRONOISE_ROS1_INCLUDE_${dir}})
  endforeach()
  target_link_libraries(bench_bags PRIVATE PkgConfig::GYRONOISE_BENCH_BAGS fastcdr Boost::filesystem)
endif()
