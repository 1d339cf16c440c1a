# gnuplot pictures through gnuplot-iostream (header-only; needs Boost.Iostreams).
find_package(Boost 1.74 REQUIRED COMPONENTS iostreams system filesystem)
file(GLOB GYRONOISE_PLOTS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
if(GYRONOISE_PLOTS_SOURCES)
  gyronoise_library(plots
    SOURCES ${GYRONOISE_PLOTS_SOURCES}
    PUBLIC_DEPS gyronoise::core gyronoise::analysis gyronoise::simulator
    PRIVATE_DEPS gyronoise::io Boost::iostreams Boost::system Boost::filesystem)
  target_include_directories(gyronoise_plots PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
endif()
