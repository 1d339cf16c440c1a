# One libFuzzer target per reader (tests/fuzz/README.md), and ctests (label "fuzz") that
# replay each target's seed corpus, its crash reproducers and its over-long-message
# reproducers once (the last with GYRONOISE_FUZZ_MAX_MESSAGE set, see fuzz_support.hpp).
# Only the libraries the readers need are built: `cmake --build build/fuzz --target fuzz`.
set(GYRONOISE_FUZZ_TARGETS fuzz_record_csv fuzz_record_f64 fuzz_curve fuzz_scenario_yaml fuzz_bag_mcap
                           fuzz_bag_ros1)
add_custom_target(fuzz)
foreach(_target ${GYRONOISE_FUZZ_TARGETS})
  add_executable(${_target} ${_target}.cpp)
  target_link_libraries(${_target} PRIVATE gyronoise::io)
  target_include_directories(${_target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_options(${_target} PRIVATE -fsanitize=fuzzer)
  gyronoise_warnings(${_target})
  add_dependencies(fuzz ${_target})

  # libFuzzer given files (not directories) runs each once and exits; a crash, a leak,
  # UB or an escaped exception fails the test.
  foreach(_set corpus crashes messages)
    file(GLOB _inputs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${_set}/${_target}/*)
    if(_inputs)
      add_test(NAME ${_target}_${_set} COMMAND ${_target} -rss_limit_mb=2048 -timeout=10 ${_inputs})
      set_tests_properties(${_target}_${_set} PROPERTIES LABELS fuzz)
    endif()
  endforeach()
  if(TEST ${_target}_messages)
    # A quoted value is cut to about 80 characters: 600 leaves room for the source, the
    # key, the value and the longest rule, and catches a whole line or file echoed.
    set_tests_properties(${_target}_messages PROPERTIES ENVIRONMENT GYRONOISE_FUZZ_MAX_MESSAGE=600)
  endif()
endforeach()
# The MCAP and ROS 1 readers are internal to io (io/src/bag_formats.hpp).
target_include_directories(fuzz_bag_mcap PRIVATE ${PROJECT_SOURCE_DIR}/io/src)
target_include_directories(fuzz_bag_ros1 PRIVATE ${PROJECT_SOURCE_DIR}/io/src)
