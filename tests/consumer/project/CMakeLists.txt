cmake_minimum_required(VERSION 3.25)
project(gyronoise_consumer LANGUAGES CXX)
find_package(gyronoise REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE gyronoise::analysis gyronoise::simulator gyronoise::plots)
# The program of examples/ builds the same way against the installed package.
if(GYRONOISE_EXAMPLES_DIR)
  add_executable(fit_a_record ${GYRONOISE_EXAMPLES_DIR}/fit_a_record.cpp)
  target_link_libraries(fit_a_record PRIVATE gyronoise::analysis gyronoise::simulator)
endif()

# Every installed header compiles on its own against the installed tree: an installed
# header that included an internal one (simulator/src, io/src) would fail here.
get_target_property(_include_dirs gyronoise::core INTERFACE_INCLUDE_DIRECTORIES)
list(GET _include_dirs 0 _include)
file(GLOB_RECURSE _headers RELATIVE ${_include} ${_include}/gyronoise/*.hpp)
set(_units "")
foreach(_header ${_headers})
  string(MAKE_C_IDENTIFIER ${_header} _name)
  set(_unit ${CMAKE_CURRENT_BINARY_DIR}/headers/${_name}.cpp)
  file(WRITE ${_unit} "#include <${_header}>\n")
  list(APPEND _units ${_unit})
endforeach()
add_library(installed_headers OBJECT ${_units})
target_link_libraries(installed_headers PRIVATE gyronoise::core gyronoise::analysis gyronoise::simulator
                      gyronoise::validation gyronoise::io gyronoise::plots)
