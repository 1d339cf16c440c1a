// Coefficient tracks against the truth's piecewise coefficients, windows classed as
// static, burst or straddling an edge (edge_scoring.hpp; docs/dynamic-validation.md,
// "Reference edges and scoring").
#include <algorithm>
#include <cmath>
#include <vector>

#include "gyronoise/core/error.hpp"
#include "gyronoise/validation/edge_scoring.hpp"

namespace gyronoise::validation {
namespace {

constexpr std::array kClasses{WindowClass::static_stretch, WindowClass::burst, WindowClass::straddling};

const simulator::TruthSegment& segment_at(const simulator::AxisTruth& truth, double t) {
  GYRONOISE_EXPECTS(!truth.segments.empty());
  const auto it = std::upper_bound(truth.segments.begin(), truth.segments.end(), t,
                                   [](double time, const simulator::TruthSegment& s) { return time < s.end_s; });
  return it == truth.segments.end() ? truth.segments.back() : *it;
}

/// The truth of a straddling window: the root mean square of the segments' coefficient
/// over its span (clipped to the record).
double rms_over(const simulator::AxisTruth& truth, NoiseTerm term, double from, double to) {
  double weighted = 0.0, total = 0.0;
  for (const simulator::TruthSegment& s : truth.segments) {
    const double overlap = std::min(to, s.end_s) - std::max(from, s.start_s);
    if (!(overlap > 0.0)) continue;
    weighted += overlap * s.coefficients[term] * s.coefficients[term];
    total += overlap;
  }
  if (!(total > 0.0)) return segment_at(truth, from).coefficients[term];
  return std::sqrt(weighted / total);
}

double truth_of(const WindowEstimate& w, WindowClass c, const simulator::AxisTruth& truth, NoiseTerm term) {
  if (c == WindowClass::straddling) return rms_over(truth, term, w.time_s - 0.5 * w.window_s, w.time_s + 0.5 * w.window_s);
  return segment_at(truth, w.time_s).coefficients[term];
}

double mean_of(const std::vector<double>& v) {
  double sum = 0.0;
  for (double x : v) sum += x;
  return sum / static_cast<double>(v.size());
}

/// The score of one term over the windows of one class.
struct Accumulator {
  std::vector<double> estimate, truth, error, relative;
  bool all_truths_positive = true;
  TrackTermScore score;

  void add(const TermSample& s, double t) {
    ++score.windows;
    if (!s.estimated || !std::isfinite(s.value)) return;
    ++score.estimates;
    if (s.upper_bound) ++score.unresolved;
    estimate.push_back(s.value);
    truth.push_back(t);
    error.push_back(s.value - t);
    if (t > 0.0) relative.push_back(s.value / t - 1.0);
    else all_truths_positive = false;
    if (!s.has_interval || !std::isfinite(s.ci_low) || !std::isfinite(s.ci_high)) return;
    ++score.intervals;
    const bool covers = s.upper_bound ? t <= s.ci_high : s.ci_low <= t && t <= s.ci_high;
    if (covers) ++score.covered;
  }

  TrackTermScore finish() {
    if (!estimate.empty()) {
      score.mean_estimate = mean_of(estimate);
      score.mean_truth = mean_of(truth);
      score.bias = mean_of(error);
      std::vector<double> squared;
      for (double e : error) squared.push_back(e * e);
      score.rmse = std::sqrt(mean_of(squared));
      if (all_truths_positive) {
        score.relative_bias = mean_of(relative);
        squared.clear();
        for (double e : relative) squared.push_back(e * e);
        score.relative_rmse = std::sqrt(mean_of(squared));
      }
    }
    if (score.intervals > 0) {
      score.coverage = static_cast<double>(score.covered) / static_cast<double>(score.intervals);
      const ProportionInterval ci = clopper_pearson(score.covered, score.intervals);
      score.coverage_ci_low = ci.low;
      score.coverage_ci_high = ci.high;
    }
    return score;
  }
};

}  // namespace

std::vector<WindowEstimate> window_estimates(const analysis::DavarSurface& surface,
                                             const analysis::CoefficientTracks& tracks, double t0_s) {
  GYRONOISE_EXPECTS(surface.windows.size() == tracks.points.size());
  std::vector<WindowEstimate> out;
  out.reserve(surface.windows.size());
  for (std::size_t k = 0; k < surface.windows.size(); ++k) {
    const analysis::DavarWindow& w = surface.windows[k];
    const analysis::TrackPoint& p = tracks.points[k];
    WindowEstimate e;
    e.window_s = static_cast<double>(w.length) * surface.tau0_s;
    e.time_s = t0_s + (static_cast<double>(w.start) + 0.5 * static_cast<double>(w.length)) * surface.tau0_s;
    for (std::size_t t = 0; t < e.terms.size(); ++t) {
      const analysis::TermEstimate& te = p.terms[t];
      if (!p.ok || !te.fitted) continue;
      e.terms[t] = {.estimated = true, .value = te.value, .has_interval = te.has_interval,
                    .ci_low = te.ci_low, .ci_high = te.ci_high, .upper_bound = !te.resolved};
    }
    out.push_back(e);
  }
  return out;
}

std::string_view name(WindowClass c) {
  switch (c) {
    case WindowClass::static_stretch: return "static";
    case WindowClass::burst: return "burst";
    case WindowClass::straddling: return "straddling";
  }
  return "static";
}

WindowClass classify_window(double time_s, double window_s, std::span<const ReferenceEdge> edges,
                            const simulator::AxisTruth& truth) {
  const double from = time_s - 0.5 * window_s, to = time_s + 0.5 * window_s;
  for (const ReferenceEdge& e : edges)
    if (from <= e.time_s + 0.5 * e.ramp_s && e.time_s - 0.5 * e.ramp_s <= to) return WindowClass::straddling;
  return segment_at(truth, time_s).in_burst ? WindowClass::burst : WindowClass::static_stretch;
}

TrackingScore score_tracks(std::span<const WindowEstimate> windows, const simulator::AxisTruth& truth,
                           std::span<const ReferenceEdge> edges, std::span<const NoiseTerm> terms) {
  TrackingScore result;
  std::vector<Accumulator> acc(terms.size() * kClasses.size());
  for (const WindowEstimate& w : windows) {
    const WindowClass c = classify_window(w.time_s, w.window_s, edges, truth);
    ++(c == WindowClass::static_stretch ? result.static_windows
       : c == WindowClass::burst       ? result.burst_windows
                                       : result.straddling_windows);
    for (std::size_t k = 0; k < terms.size(); ++k) {
      const auto slot = static_cast<std::size_t>(terms[k]);
      acc[k * kClasses.size() + static_cast<std::size_t>(c)].add(w.terms[slot], truth_of(w, c, truth, terms[k]));
    }
  }
  for (std::size_t k = 0; k < terms.size(); ++k)
    for (std::size_t c = 0; c < kClasses.size(); ++c) {
      Accumulator& a = acc[k * kClasses.size() + c];
      a.score.term = terms[k];
      a.score.where = kClasses[c];
      result.scores.push_back(a.finish());
    }
  return result;
}

}  // namespace gyronoise::validation
