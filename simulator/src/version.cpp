#include "gyronoise/simulator/version.hpp"
namespace gyronoise::simulator {
std::string_view generator_version() { return "gyronoise-sim " GYRONOISE_VERSION " gen2"; }
}  // namespace gyronoise::simulator
