file(GLOB GYRONOISE_VALIDATION_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
if(GYRONOISE_VALIDATION_SOURCES)
  gyronoise_library(validation
    SOURCES ${GYRONOISE_VALIDATION_SOURCES}
    PUBLIC_DEPS gyronoise::analysis gyronoise::simulator
    PRIVATE_DEPS Threads::Threads Boost::boost NLopt::nlopt)  # NLopt: the PID tuning's search
  target_include_directories(gyronoise_validation PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
endif()
