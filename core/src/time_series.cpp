#include "gyronoise/core/time_series.hpp"

namespace gyronoise {
double TimeSeries::duration_s() const {
  const auto n = static_cast<double>(values.size());
  if (kind == SampleKind::rate) return n * sample_interval_s;
  return n > 0 ? (n - 1) * sample_interval_s : 0.0;
}

const units::Unit& TimeSeries::rate_unit() const {
  return kind == SampleKind::rate ? unit : units::rate_unit_of_angle(unit);
}
}  // namespace gyronoise
