#include "schedule.hpp"

#include <algorithm>
#include <cmath>

#include "gyronoise/core/error.hpp"

namespace gyronoise::simulator::detail {

Levels apply(const CoefficientChange& change, const Levels& levels) {
  Levels out = levels;
  for (std::size_t i = 0; i < change.terms.size(); ++i) out[i] = change.terms[i].apply(levels[i]);
  out[kGaussMarkovLevel] = change.gauss_markov_sigma.apply(levels[kGaussMarkovLevel]);
  return out;
}

namespace {

bool acts_on(const std::vector<std::string>& axes, const std::string& name) {
  return axes.empty() || std::find(axes.begin(), axes.end(), name) != axes.end();
}

/// from + weight (to - from), exact at weight 0 and 1.
Levels blend(const Levels& from, const Levels& to, double weight) {
  if (weight <= 0.0) return from;
  if (weight >= 1.0) return to;
  Levels out{};
  for (std::size_t i = 0; i < kLevelCount; ++i) out[i] = from[i] + weight * (to[i] - from[i]);
  return out;
}

}  // namespace

AxisSchedule::AxisSchedule(const Scenario& scenario, std::size_t axis, const std::vector<double>& burst_phases)
    : sample_rate_hz_(scenario.sample_rate_hz), samples_(scenario.sample_count()) {
  GYRONOISE_EXPECTS(axis < scenario.axes.size());
  GYRONOISE_EXPECTS(burst_phases.size() == scenario.bursts.size());
  const AxisSpec& spec = scenario.axes[axis];
  for (NoiseTerm t : kAllTerms) baseline_[static_cast<std::size_t>(t)] = spec.coefficients[t];
  baseline_[kGaussMarkovLevel] = spec.gauss_markov.sigma;

  for (const CoefficientStep& s : scenario.steps)
    if (acts_on(s.axes, spec.name)) steps_.push_back({s.time_s, s.ramp_s, s.change});
  std::stable_sort(steps_.begin(), steps_.end(), [](const AxisStep& a, const AxisStep& b) { return a.time_s < b.time_s; });
  for (std::size_t i = 0; i < scenario.bursts.size(); ++i) {
    const VibrationBurst& b = scenario.bursts[i];
    if (!acts_on(b.axes, spec.name)) continue;
    Sinusoid v = b.vibration;
    v.phase_rad = burst_phases[i];
    bursts_.push_back({i, b.start_s, b.start_s + b.duration_s, b.ramp_s, v, b.noise});
  }
  std::stable_sort(bursts_.begin(), bursts_.end(), [](const AxisBurst& a, const AxisBurst& b) { return a.start_s < b.start_s; });
  after_steps_.reserve(steps_.size() + 1);
  after_steps_.push_back(baseline_);
  for (const AxisStep& s : steps_) after_steps_.push_back(apply(s.change, after_steps_.back()));

  // Every edge where a level or a burst amplitude starts or stops changing.
  const double duration = scenario.duration_s;
  std::vector<double> edges{0.0, duration};
  for (const AxisStep& s : steps_) {
    edges.push_back(s.time_s);
    edges.push_back(s.time_s + s.ramp_s);
  }
  for (const AxisBurst& b : bursts_) {
    edges.insert(edges.end(), {b.start_s, b.end_s, b.start_s + b.ramp_s, b.end_s - b.ramp_s});
  }
  for (double& e : edges) e = std::clamp(e, 0.0, duration);
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());

  for (std::size_t i = 0; i + 1 < edges.size(); ++i) {
    ScheduleSegment seg;
    seg.start_s = edges[i];
    seg.end_s = edges[i + 1];
    seg.begin = first_sample_at_or_after(seg.start_s);
    seg.end = i + 2 == edges.size() ? samples_ : first_sample_at_or_after(seg.end_s);
    const double mid = 0.5 * (seg.start_s + seg.end_s);
    seg.stationary = !in_ramp(mid);
    seg.levels = levels_at(mid);
    seg.burst_weight = burst_weight_at(mid, &seg.burst);
    segments_.push_back(seg);
    for (std::size_t l = 0; l < kLevelCount; ++l)
      present_[l] = present_[l] || seg.levels[l] != 0.0 || levels_at(seg.start_s)[l] != 0.0;
  }
}

std::size_t AxisSchedule::first_sample_at_or_after(double t) const {
  // Sample n is at t_n = n / fs (computed exactly so everywhere); step to the first n
  // with t_n >= t from the rounded guess.
  double guess = std::ceil(t * sample_rate_hz_);
  auto n = static_cast<std::size_t>(std::clamp(guess, 0.0, static_cast<double>(samples_)));
  while (n > 0 && sample_time(n - 1) >= t) --n;
  while (n < samples_ && sample_time(n) < t) ++n;
  return n;
}

std::size_t AxisSchedule::step_at(double t) const {
  const auto it = std::upper_bound(steps_.begin(), steps_.end(), t,
                                   [](double time, const AxisStep& s) { return time < s.end_s(); });
  return static_cast<std::size_t>(it - steps_.begin());
}

int AxisSchedule::burst_at(double t) const {
  const auto it = std::upper_bound(bursts_.begin(), bursts_.end(), t,
                                   [](double time, const AxisBurst& b) { return time < b.start_s; });
  if (it == bursts_.begin()) return -1;
  const auto i = static_cast<std::size_t>(it - bursts_.begin()) - 1;  // the last burst started at or before t
  return t < bursts_[i].end_s ? static_cast<int>(i) : -1;
}

bool AxisSchedule::in_ramp(double t) const {
  const std::size_t k = step_at(t);
  if (k < steps_.size() && steps_[k].ramp_s > 0.0 && t > steps_[k].time_s && t < steps_[k].end_s()) return true;
  const int i = burst_at(t);
  if (i < 0) return false;
  const AxisBurst& b = bursts_[static_cast<std::size_t>(i)];
  return b.ramp_s > 0.0 && ((t > b.start_s && t < b.start_s + b.ramp_s) || (t > b.end_s - b.ramp_s && t < b.end_s));
}

Levels AxisSchedule::base_at(double t) const {
  // The steps that have ended have acted in full (after_steps_, the same sequence of
  // apply() as one step after the other, so bit-identical); the next one may be ramping.
  const std::size_t k = step_at(t);
  const Levels& v = after_steps_[k];
  if (k == steps_.size()) return v;
  const AxisStep& s = steps_[k];
  if (s.ramp_s > 0.0 && t > s.time_s) return blend(v, apply(s.change, v), (t - s.time_s) / s.ramp_s);
  return v;
}

double AxisSchedule::burst_weight_at(double t, int* burst) const {
  *burst = burst_at(t);
  if (*burst < 0) return 0.0;
  const AxisBurst& b = bursts_[static_cast<std::size_t>(*burst)];
  if (b.ramp_s <= 0.0) return 1.0;
  return std::min({1.0, (t - b.start_s) / b.ramp_s, (b.end_s - t) / b.ramp_s});
}

Levels AxisSchedule::levels_at(double t) const {
  const Levels base = base_at(t);
  int burst = -1;
  const double weight = burst_weight_at(t, &burst);
  if (burst < 0) return base;
  return blend(base, apply(bursts_[static_cast<std::size_t>(burst)].noise, base), weight);
}

}  // namespace gyronoise::simulator::detail
