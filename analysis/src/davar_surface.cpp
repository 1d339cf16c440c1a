// The DAVAR surface's accessors and its builder from points (davar.hpp; docs/davar.md,
// "The surface in memory").
#include <map>
#include <string>
#include <tuple>
#include <utility>

#include "gyronoise/analysis/davar.hpp"
#include "gyronoise/analysis/estimators.hpp"
#include "gyronoise/core/error.hpp"

namespace gyronoise::analysis {

AllanPoint DavarSurface::point(std::size_t k, std::size_t j) const {
  GYRONOISE_EXPECTS(k < windows.size() && j < count(k));
  const std::size_t i = j * windows.size() + k;
  const DavarPointClass& c = classes[point_class[i]];
  const double d = deviations[i];
  const long m = ms[j];
  return AllanPoint{.tau_s = static_cast<double>(m) * tau0_s,
                    .m = m,
                    .n_terms = term_count(estimator, windows[k].length + 1, m),
                    .deviation = d,
                    .ci_low = d * c.low,
                    .ci_high = d * c.high,
                    .edf = c.edf,
                    .alpha = c.alpha};
}

std::vector<AllanPoint> DavarSurface::window_points(std::size_t k) const {
  GYRONOISE_EXPECTS(k + 1 < first_point.size());
  std::vector<AllanPoint> out;
  out.reserve(count(k));
  for (std::size_t j = 0; j < count(k); ++j) out.push_back(point(k, j));
  return out;
}

std::vector<AllanPoint> DavarSurface::all_points() const {
  std::vector<AllanPoint> out;
  out.reserve(size());
  for_each_point([&](std::size_t, std::size_t, const AllanPoint& p) { out.push_back(p); });
  return out;
}

AllanCurve DavarSurface::curve(std::size_t k) const {
  return AllanCurve{.estimator = estimator,
                    .points = window_points(k),
                    .rate_unit = rate_unit,
                    .tau0_s = tau0_s,
                    .n_phase_points = windows[k].length + 1};
}

DavarSurface in_unit(DavarSurface surface, const units::Unit& rate_unit) {
  if (!surface.rate_unit)
    throw InputError("the surface's unit is unknown: give davar() the record's rate unit",
                     {.source = "surface", .key = "unit", .value = std::string(name(surface.estimator))});
  const units::Unit& from = *surface.rate_unit;
  if (from.dimension != rate_unit.dimension)
    throw InputError("a surface in " + std::string(from.symbol) + " cannot be expressed in this unit (another dimension)",
                     {.source = "surface", .key = "unit", .value = std::string(rate_unit.symbol)});
  // The intervals are the deviations times their classes' factors: they follow.
  const double factor = from.to_si / rate_unit.to_si;
  for (double& d : surface.deviations) d *= factor;
  surface.rate_unit = rate_unit;
  return surface;
}

DavarSurface DavarSurface::from_points(Estimator estimator, std::vector<DavarWindow> windows,
                                       std::vector<std::size_t> first_point, std::span<const AllanPoint> points,
                                       std::optional<units::Unit> rate_unit, double tau0_s) {
  GYRONOISE_EXPECTS(first_point.size() == windows.size() + 1 && first_point.front() == 0);
  GYRONOISE_EXPECTS(first_point.back() == points.size());
  DavarSurface s{.estimator = estimator,
                 .windows = std::move(windows),
                 .first_point = std::move(first_point),
                 .rate_unit = std::move(rate_unit),
                 .tau0_s = tau0_s};
  const std::size_t w = s.windows.size();
  std::size_t longest = 0;
  for (std::size_t k = 0; k < w; ++k)
    if (s.count(k) > s.count(longest)) longest = k;
  for (std::size_t j = 0; w > 0 && j < s.count(longest); ++j) s.ms.push_back(points[s.first_point[longest] + j].m);
  s.deviations.assign(s.ms.size() * w, 0.0);
  s.point_class.assign(s.ms.size() * w, 0);
  // Each distinct (alpha, EDF, interval per unit deviation) is one class; a zero
  // deviation's interval is zero whatever its factors.
  std::map<std::tuple<int, double, double, double>, std::uint32_t> index;
  for (std::size_t k = 0; k < w; ++k) {
    GYRONOISE_EXPECTS(s.count(k) <= s.ms.size());
    for (std::size_t j = 0; j < s.count(k); ++j) {
      const AllanPoint& p = points[s.first_point[k] + j];
      GYRONOISE_EXPECTS(p.m == s.ms[j]);
      // What a point does not store must be what point() derives.
      GYRONOISE_EXPECTS(p.tau_s == static_cast<double>(p.m) * s.tau0_s);
      GYRONOISE_EXPECTS(p.n_terms == term_count(estimator, s.windows[k].length + 1, p.m));
      const bool zero = p.deviation == 0.0;
      const DavarPointClass c{.alpha = p.alpha,
                              .edf = p.edf,
                              .low = zero ? 0.0 : p.ci_low / p.deviation,
                              .high = zero ? 0.0 : p.ci_high / p.deviation};
      const auto [it, inserted] =
          index.try_emplace({c.alpha, c.edf, c.low, c.high}, static_cast<std::uint32_t>(s.classes.size()));
      if (inserted) s.classes.push_back(c);
      s.deviations[j * w + k] = p.deviation;
      s.point_class[j * w + k] = it->second;
    }
  }
  if (s.classes.empty()) s.classes.push_back({});  // the holes' class 0
  return s;
}

}  // namespace gyronoise::analysis
