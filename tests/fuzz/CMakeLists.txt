# One libFuzzer target per reader (tests/fuzz/README.md), and a ctest per target that
# replays its seed corpus and its saved crash reproducers once (label "fuzz").
# Only the libraries the readers need are built: `cmake --build build/fuzz --target fuzz`.
set(GYRONOISE_FUZZ_TARGETS fuzz_record_csv fuzz_record_f64 fuzz_curve fuzz_scenario_yaml)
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
  foreach(_set corpus crashes)
    file(GLOB _inputs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${_set}/${_target}/*)
    if(_inputs)
      add_test(NAME ${_target}_${_set} COMMAND ${_target} -rss_limit_mb=2048 -timeout=10 ${_inputs})
      set_tests_properties(${_target}_${_set} PROPERTIES LABELS fuzz)
    endif()
  endforeach()
endforeach()
