#pragma once
// A uniformly sampled record of rate (frequency) or angle (phase) samples.
#include <string>
#include <vector>

#include "gyronoise/core/units.hpp"

namespace gyronoise {

/// Rate samples are averages over each sample interval (what a gyro outputs);
/// angle samples are instantaneous integrated angles (phase).
enum class SampleKind { rate, angle };

struct TimeSeries {
  std::vector<double> values;        ///< samples, in `unit`
  double sample_interval_s = 1.0;    ///< tau0 = 1 / sample rate, s
  SampleKind kind = SampleKind::rate;
  units::Unit unit{"rad/s", units::Dimension::rate, 1.0};  ///< unit of `values`
  std::string name;                  ///< e.g. the column or axis name

  double sample_rate_hz() const { return 1.0 / sample_interval_s; }
  /// The rate unit of the record's phase per second, in which its Allan deviations come
  /// out: `unit` for rate samples, the angle unit per second for angle samples (deg ->
  /// deg/s; s -> 1). units::rate_unit_of_angle.
  const units::Unit& rate_unit() const;
  double duration_s() const;  ///< span covered: N * tau0 for rate, (N - 1) * tau0 for angle
};

}  // namespace gyronoise
