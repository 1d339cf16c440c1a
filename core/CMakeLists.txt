gyronoise_library(core
  SOURCES src/error.cpp src/units.cpp src/coefficients.cpp src/noise_model.cpp src/time_series.cpp src/text.cpp src/system_memory.cpp)
