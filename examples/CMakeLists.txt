# Programs that show the library's API as a user calls it (README.md, "Use as a library").
# Each is built with the project and run by the tests (tests/examples).
add_executable(fit_a_record fit_a_record.cpp)
target_link_libraries(fit_a_record PRIVATE gyronoise::analysis gyronoise::simulator)
gyronoise_warnings(fit_a_record)
