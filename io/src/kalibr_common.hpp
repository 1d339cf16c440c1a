#pragma once
// What the two Kalibr writers (io/src/fit_output.cpp: one gyro record; io/src/kalibr_imu.cpp:
// the complete imu.yaml of several axes) share: the inflation's check and its comment.
#include <string>

namespace gyronoise::io {

/// InputError (key --random-walk-inflation) unless F is in [kMinRandomWalkInflation,
/// kMaxRandomWalkInflation] (io/fit_output.hpp).
void check_random_walk_inflation(double factor);

/// The comment naming the inflation and its value, and the measured numbers it replaced.
std::string inflation_comment(double factor, const std::string& measured);

}  // namespace gyronoise::io
