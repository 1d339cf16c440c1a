// The IEEE Std 952-1997 (Annex C) read-off, the textbook baseline:
//   N = the -1/2 line at tau = 1 s,  K = the +1/2 line at tau = 3 s,
//   Q = the -1 line at tau = sqrt(3) s,  R = the +1 line at tau = sqrt(2) s,
//   B = the curve's minimum / sqrt(2 ln 2 / pi) (0.664).
// Made concrete as follows. Each segment between neighbouring points gets the term
// whose ADEV slope (-1, -1/2, 0, +1/2, +1) is nearest to the segment's log-log slope
// (within 1/4; steeper segments belong to no term). A line term is present when some
// run of consecutive segments has its slope; of several runs the one containing the
// read-off tau, else the one nearest to it (in ln tau), is used. If the read-off tau lies
// inside that run, the curve itself is read there (log-log interpolation); otherwise
// the line of the term's slope through the run's points (least squares in log-log with
// the slope fixed) is extrapolated to it. B is present when the minimum is an interior
// point of the curve. No intervals.
// Known biases, kept on purpose (this is the textbook): the read-off takes the whole
// curve at the read-off tau as one term (overlapping terms inflate it), and the floor
// of an N + B + K curve lies above 0.664 B (e.g. +51 % for the seed paper's gyro,
// docs/theory.md s.5); short noisy curves produce spurious segments of any slope.
#include <algorithm>
#include <cmath>
#include <optional>
#include <string>

#include "fit_internal.hpp"
#include "gyronoise/core/error.hpp"
#include "gyronoise/core/noise_model.hpp"

namespace gyronoise::analysis::fit_detail {
namespace {

struct Run {
  std::size_t first = 0;  ///< first point
  std::size_t last = 0;   ///< last point (segments first..last-1)
};

std::optional<NoiseTerm> segment_term(double slope) {
  std::optional<NoiseTerm> best;
  double distance = 0.25;
  for (auto t : kAllTerms) {
    const double d = std::fabs(slope - model::adev_slope(t));
    if (d <= distance) {
      distance = d;
      best = t;
    }
  }
  return best;
}

std::vector<Run> runs_of(const std::vector<std::optional<NoiseTerm>>& segments, NoiseTerm t) {
  std::vector<Run> runs;
  for (std::size_t s = 0; s < segments.size(); ++s) {
    if (segments[s] != t) continue;
    if (!runs.empty() && runs.back().last == s) runs.back().last = s + 1;
    else runs.push_back({s, s + 1});
  }
  return runs;
}

/// ln-tau distance from the read-off tau to a run (0 inside).
double distance(const Curve& c, const Run& r, double log_tau) {
  const double lo = std::log(c.tau[r.first]), hi = std::log(c.tau[r.last]);
  if (log_tau < lo) return lo - log_tau;
  if (log_tau > hi) return log_tau - hi;
  return 0.0;
}

/// The line term's coefficient read from run r at the IEEE read-off tau.
double read_line(const Curve& c, const Run& r, NoiseTerm t, bool& extrapolated) {
  const double tau_ref = model::readoff_tau(t);
  const double x = std::log(tau_ref);
  extrapolated = distance(c, r, x) > 0.0;
  if (!extrapolated) {
    // The curve at tau_ref, interpolated linearly in log-log; on the line sigma =
    // c sqrt(basis(tau_ref)) = c at the read-off tau, so the value is the coefficient.
    for (std::size_t j = r.first; j < r.last; ++j) {
      const double x0 = std::log(c.tau[j]), x1 = std::log(c.tau[j + 1]);
      if (x < x0 || x > x1) continue;
      const double y0 = 0.5 * std::log(c.avar[j]), y1 = 0.5 * std::log(c.avar[j + 1]);
      return std::exp(y0 + (y1 - y0) * (x - x0) / (x1 - x0));
    }
  }
  // Fixed-slope least-squares line through the run: ln c = mean(ln sigma_j - ln sqrt(basis_t)).
  double sum = 0.0;
  for (std::size_t j = r.first; j <= r.last; ++j)
    sum += 0.5 * std::log(c.avar[j]) - 0.5 * std::log(model::basis(t, c.tau[j]));
  return std::exp(sum / static_cast<double>(r.last - r.first + 1));
}

bool wanted(const FitOptions& o, NoiseTerm t) {
  return !o.terms || std::find(o.terms->begin(), o.terms->end(), t) != o.terms->end();
}

}  // namespace

FitResult fit_slopes(const Curve& curve, const FitOptions& options) {
  std::vector<std::optional<NoiseTerm>> segments;
  for (std::size_t j = 0; j + 1 < curve.size(); ++j) {
    const double slope = 0.5 * std::log(curve.avar[j + 1] / curve.avar[j]) /
                         std::log(curve.tau[j + 1] / curve.tau[j]);
    segments.push_back(segment_term(slope));
  }
  FitResult result;
  SquaredCoefficients full{};
  int fitted = 0;
  auto set = [&](NoiseTerm t, double value) {
    TermEstimate& e = result.terms[static_cast<std::size_t>(t)];
    e.fitted = true;
    e.value = e.ci_low = e.ci_high = value;
    full[static_cast<std::size_t>(t)] = value * value;
    ++fitted;
  };
  for (auto t : {NoiseTerm::Q, NoiseTerm::N, NoiseTerm::K, NoiseTerm::R}) {
    if (!wanted(options, t)) continue;
    const std::vector<Run> runs = runs_of(segments, t);
    if (runs.empty()) {
      if (options.terms)
        result.notes.push_back({.code = FitNoteCode::no_slope_region, .term = t});
      continue;
    }
    const double x = std::log(model::readoff_tau(t));
    const Run best = *std::min_element(runs.begin(), runs.end(), [&](const Run& a, const Run& b) {
      return distance(curve, a, x) < distance(curve, b, x);
    });
    bool extrapolated = false;
    set(t, read_line(curve, best, t, extrapolated));
    if (extrapolated)
      result.notes.push_back({.code = FitNoteCode::readoff_extrapolated, .term = t, .values = {model::readoff_tau(t)}});
  }
  if (wanted(options, NoiseTerm::B)) {
    const auto lowest = std::min_element(curve.avar.begin(), curve.avar.end());
    const auto index = static_cast<std::size_t>(lowest - curve.avar.begin());
    if (index > 0 && index + 1 < curve.size()) set(NoiseTerm::B, std::sqrt(*lowest) / model::bias_instability_factor());
    else if (options.terms)
      result.notes.push_back({.code = FitNoteCode::no_minimum, .term = NoiseTerm::B});
  }
  if (fitted == 0)
    throw InputError("the slopes method found no part of the curve with a term's slope",
                     {.source = "curve", .key = "method", .value = "slopes"});
  fill_quality(curve, full, fitted, result);
  return result;
}

}  // namespace gyronoise::analysis::fit_detail
