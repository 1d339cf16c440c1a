# File formats live here, at the edge: record readers, scenario YAML, JSON/CSV writers.
file(GLOB GYRONOISE_IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
set(_io_deps gyronoise::core gyronoise::analysis gyronoise::simulator)
if(TARGET gyronoise::validation)
  list(APPEND _io_deps gyronoise::validation)
endif()
gyronoise_library(io
  SOURCES ${GYRONOISE_IO_SOURCES}
  PUBLIC_DEPS ${_io_deps}
  PRIVATE_DEPS yaml-cpp nlohmann_json::nlohmann_json ZLIB::ZLIB)
target_include_directories(gyronoise_io PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
