// Placeholder, replaced by the engine part: DavarSurface's two accessors, which the
// coefficient tracks need before the engine (davar.cpp) is merged. The integrator
// deletes this file.
#include <cstddef>

#include "gyronoise/analysis/davar.hpp"
#include "gyronoise/core/error.hpp"

namespace gyronoise::analysis {

std::span<const AllanPoint> DavarSurface::window_points(std::size_t k) const {
  GYRONOISE_EXPECTS(k < windows.size() && first_point.size() == windows.size() + 1);
  GYRONOISE_EXPECTS(first_point[k] <= first_point[k + 1] && first_point[k + 1] <= points.size());
  return std::span<const AllanPoint>(points).subspan(first_point[k], first_point[k + 1] - first_point[k]);
}

AllanCurve DavarSurface::curve(std::size_t k) const {
  const auto p = window_points(k);
  AllanCurve c;
  c.estimator = estimator;
  c.points.assign(p.begin(), p.end());
  c.rate_unit = rate_unit;
  c.tau0_s = tau0_s;
  c.n_phase_points = windows[k].length + 1;
  return c;
}

}  // namespace gyronoise::analysis
