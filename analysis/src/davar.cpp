// DAVAR: the surface's layout (each window's tau grid) and the plain reference engine,
// which hands each window's phase to allan() (docs/davar.md). The fast engine is in
// davar_fast.cpp.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "davar_layout.hpp"
#include "gyronoise/analysis/davar.hpp"
#include "gyronoise/core/error.hpp"
#include "gyronoise/core/system_memory.hpp"
#include "gyronoise/core/text.hpp"

namespace gyronoise::analysis {
namespace detail {
namespace {

void check_tau0(double tau0) {
  if (!(tau0 > 0.0 && std::isfinite(tau0)))
    throw InputError("the sample interval must be a positive, finite number of seconds",
                     {.key = "tau0", .value = text::number(tau0, 10)});
}

void check_windows_in(std::span<const double> phase, std::span<const DavarWindow> windows) {
  const long n_intervals = static_cast<long>(phase.size()) - 1;
  for (const DavarWindow& w : windows) {
    GYRONOISE_EXPECTS(w.length >= kMinWindowLength);
    GYRONOISE_EXPECTS(w.start >= 0 && w.start + w.length <= n_intervals);
  }
}

/// A listed grid: every tau a multiple of tau0, and the longest within the shortest window.
std::vector<long> listed_factors(const TauGrid& taus, double tau0, long shortest) {
  const std::vector<long> ms =
      averaging_factors(taus, tau0, std::numeric_limits<long>::max() / 16);
  const long fits = window_max_factor(shortest);
  if (ms.back() > fits)
    throw InputError("tau = " + text::number(static_cast<double>(ms.back()) * tau0) +
                         " s (m = " + text::number(static_cast<double>(ms.back())) +
                         ") does not fit the shortest DAVAR window of " +
                         text::number(static_cast<double>(shortest)) +
                         " samples: a window of L samples computes m <= floor(L / 3) = " +
                         text::number(static_cast<double>(fits)),
                     {.key = "taus", .value = text::number(static_cast<double>(ms.back()) * tau0)});
  return ms;
}

/// The surface is sized by the input (windows x taus): its bytes (per cell of factor x
/// window its deviation and class; per point its noise type while it is assembled, and
/// `extra_per_point` more for the reference's AllanPoints; the point classes, at most
/// seven noise types per factor and distinct window length, twice while their table
/// grows; per window the engine's sort orders and running sums) are checked against the
/// memory there is before any is taken.
void check_surface_memory(std::size_t n_points, std::size_t n_factors, std::span<const DavarWindow> windows,
                          int threads, double extra_per_point) {
  // At most one length per window, and at most every length between the shortest and
  // the longest (a bound, not a count: no sort for a check).
  long shortest = windows.empty() ? 0 : windows.front().length, longest = shortest;
  for (const DavarWindow& w : windows) {
    shortest = std::min(shortest, w.length);
    longest = std::max(longest, w.length);
  }
  const double n_windows = static_cast<double>(windows.size());
  const double distinct = std::min(n_windows, static_cast<double>(longest - shortest) + 1.0);
  const double classes = std::min(static_cast<double>(n_points), 7.0 * static_cast<double>(n_factors) * distinct);
  const double needed =
      static_cast<double>(n_factors) * n_windows * static_cast<double>(sizeof(double) + sizeof(std::uint32_t)) +
      static_cast<double>(n_points) * (static_cast<double>(sizeof(int)) + extra_per_point) +
      2.0 * classes * static_cast<double>(sizeof(DavarPointClass)) +
      n_windows * (2.0 * sizeof(DavarWindow) + 3.0 * sizeof(std::size_t) + 16.0 * static_cast<double>(threads) +
                   sizeof(std::size_t));
  const system::AvailableMemory available = system::available_memory();
  if (needed > static_cast<double>(available.bytes))
    throw InputError("the DAVAR surface of " + text::number(n_windows) + " windows and " +
                         text::number(static_cast<double>(n_points)) + " points needs " +
                         text::bytes(static_cast<std::uint64_t>(needed)) + ", more than the " +
                         text::bytes(available.bytes) + " available (" + available.limited_by +
                         "): use a larger step or a coarser tau grid",
                     {.key = "step", .value = text::number(n_windows) + " windows"});
}

}  // namespace

DavarLayout davar_layout(std::span<const double> phase, double tau0,
                         std::span<const DavarWindow> windows, const DavarOptions& options,
                         double extra_per_point) {
  options.validate();
  check_tau0(tau0);
  check_windows_in(phase, windows);
  DavarLayout layout;
  layout.first_point.reserve(windows.size() + 1);
  layout.first_point.push_back(0);
  if (windows.empty()) return layout;
  const auto [shortest, longest] = std::minmax_element(
      windows.begin(), windows.end(),
      [](const DavarWindow& a, const DavarWindow& b) { return a.length < b.length; });
  const bool listed = options.taus.kind == TauGrid::Kind::list;
  // Generated grids are the same sequence whatever their end, so each window's grid is a
  // prefix of the longest window's (docs/davar.md, "The tau grid of a window").
  layout.ms = listed ? listed_factors(options.taus, tau0, shortest->length)
                     : averaging_factors(options.taus, tau0, window_max_factor(longest->length));
  for (const DavarWindow& w : windows) {
    const auto count = listed ? layout.ms.size()
                              : static_cast<std::size_t>(
                                    std::upper_bound(layout.ms.begin(), layout.ms.end(),
                                                     window_max_factor(w.length)) -
                                    layout.ms.begin());
    layout.first_point.push_back(layout.first_point.back() + count);
  }
  check_surface_memory(layout.first_point.back(), layout.ms.size(), windows, options.threads, extra_per_point);
  return layout;
}

DavarSurface empty_surface(double tau0, const units::Unit& rate_unit,
                           std::span<const DavarWindow> windows, const DavarOptions& options,
                           const DavarLayout& layout) {
  DavarSurface s;
  s.estimator = options.estimator;
  s.windows.assign(windows.begin(), windows.end());
  s.first_point = layout.first_point;
  s.ms = layout.ms;
  s.rate_unit = rate_unit;
  s.tau0_s = tau0;
  // Not zero-filled (HugePageAllocator): the engine writes every cell, holes too.
  s.deviations.resize(layout.ms.size() * windows.size());
  s.point_class.resize(layout.ms.size() * windows.size());
  return s;
}

}  // namespace detail

DavarSurface davar_reference(std::span<const double> phase, double tau0,
                             const units::Unit& rate_unit, std::span<const DavarWindow> windows,
                             const DavarOptions& options) {
  // The reference holds its AllanPoints as well as the compact surface.
  const detail::DavarLayout layout =
      detail::davar_layout(phase, tau0, windows, options, static_cast<double>(sizeof(AllanPoint)));
  std::vector<AllanPoint> points;
  points.reserve(layout.first_point.back());
  AllanOptions allan_options{.taus = {.kind = TauGrid::Kind::list},
                             .confidence = options.confidence,
                             .noise = options.noise,
                             .edf_model = options.edf_model,
                             .threads = options.threads};
  for (std::size_t k = 0; k < windows.size(); ++k) {
    // The window's own grid as an explicit list, so that allan() computes exactly these
    // factors (its generated grids would stop at Stable32's floor((N - 2) / 4) instead).
    const std::size_t count = layout.first_point[k + 1] - layout.first_point[k];
    allan_options.taus.taus_s.clear();
    for (std::size_t j = 0; j < count; ++j)
      allan_options.taus.taus_s.push_back(static_cast<double>(layout.ms[j]) * tau0);
    const auto slice = phase.subspan(static_cast<std::size_t>(windows[k].start),
                                     static_cast<std::size_t>(windows[k].length) + 1);
    const AllanCurve c = allan(options.estimator, slice, tau0, rate_unit, allan_options);
    GYRONOISE_EXPECTS(c.points.size() == count);
    points.insert(points.end(), c.points.begin(), c.points.end());
  }
  return DavarSurface::from_points(options.estimator, {windows.begin(), windows.end()}, layout.first_point,
                                   points, rate_unit, tau0);
}

}  // namespace gyronoise::analysis
