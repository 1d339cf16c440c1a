#include "gyronoise/simulator/scenario.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <string>
#include <string_view>
#include <unordered_map>
#include <unordered_set>

#include "gyronoise/core/error.hpp"
#include "gyronoise/core/text.hpp"
#include "gyronoise/core/units.hpp"
#include "gyronoise/simulator/limits.hpp"
#include "schedule.hpp"

namespace gyronoise::simulator {

double Change::apply(double baseline) const {
  switch (mode) {
    case Mode::keep: return baseline;
    case Mode::factor: return baseline * value;
    case Mode::absolute: return value;
  }
  return baseline;
}

bool CoefficientChange::changes_anything() const {
  auto changes = [](const Change& c) {
    return c.mode == Change::Mode::absolute || (c.mode == Change::Mode::factor && c.value != 1.0);
  };
  return std::any_of(terms.begin(), terms.end(), changes) || changes(gauss_markov_sigma);
}

std::size_t Scenario::sample_count() const {
  const double n = std::round(duration_s * sample_rate_hz);
  if (!(n >= 0.0) || !std::isfinite(n)) return 0;
  if (n >= 18446744073709551616.0) return std::numeric_limits<std::size_t>::max();  // 2^64: saturate
  return static_cast<std::size_t>(n);
}

namespace {

/// A bound for a message: two significant digits, "1e6" rather than "1e+06".
std::string short_number(double v) {
  std::string s = text::number(v, 2);
  for (const char* from : {"e+0", "e+", "e-0"}) {
    if (const auto at = s.find(from); at != std::string::npos) {
      s.replace(at, std::strlen(from), std::string(from) == "e-0" ? "e-" : "e");
      break;
    }
  }
  return s;
}

[[noreturn]] void fail(const std::string& key, double value, const std::string& rule) {
  throw InputError(rule, {.key = key, .value = text::number(value)});
}
[[noreturn]] void fail(const std::string& key, const std::string& value, const std::string& rule) {
  throw InputError(rule, {.key = key, .value = value});
}

void require_finite(const std::string& key, double v) {
  if (!std::isfinite(v)) fail(key, v, "must be a finite number");
}
void require_non_negative(const std::string& key, double v) {
  require_finite(key, v);
  if (v < 0.0) fail(key, v, "must be >= 0");
}
void require_positive(const std::string& key, double v) {
  require_finite(key, v);
  if (!(v > 0.0)) fail(key, v, "must be > 0");
}

/// The largest value of a kind of quantity, with its text in SI and a conventional unit.
struct Bound {
  double max;
  std::string text;  ///< e.g. "1e6 rad/s (5.7e7 deg/s)"
};

Bound bound(double max_si, std::string_view si_symbol, double conventional, std::string_view symbol) {
  return {max_si, short_number(max_si) + " " + std::string(si_symbol) + " (" + short_number(conventional) + " " +
                      std::string(symbol) + ")"};
}
Bound plain_bound(double max, std::string_view unit) { return {max, short_number(max) + " " + std::string(unit)}; }

const Bound& rate_bound() {
  static const Bound b = bound(limits::kMaxRate, "rad/s", limits::kMaxRate / units::degree, "deg/s");
  return b;
}

/// The bound of a noise term's coefficient (and of a level an event sets it to).
const Bound& term_bound(NoiseTerm t) {
  static const std::array<Bound, 5> bounds = [] {
    std::array<Bound, 5> out{};
    const double max[] = {limits::kMaxAngle, limits::kMaxAngleRandomWalk, limits::kMaxRate, limits::kMaxRateRandomWalk,
                          limits::kMaxRateRamp};
    for (NoiseTerm term : kAllTerms) {
      const auto i = static_cast<std::size_t>(term);
      out[i] = bound(max[i], si_unit_symbol(term), to_conventional(term, max[i]), conventional_unit_symbol(term));
    }
    return out;
  }();
  return bounds[static_cast<std::size_t>(t)];
}

/// The bound of each schedule level: the five terms, then the Gauss-Markov sigma.
const Bound& level_bound(std::size_t level) {
  return level < kAllTerms.size() ? term_bound(kAllTerms[level]) : rate_bound();
}
std::string level_key(std::size_t level) {
  return level < kAllTerms.size() ? std::string(symbol(kAllTerms[level])) : "gauss_markov_sigma";
}

void require_at_most(const std::string& key, double v, const Bound& b) {
  if (v > b.max) fail(key, v, "must be at most " + b.text);
}
/// >= 0, finite and at most the bound.
void require_bounded(const std::string& key, double v, const Bound& b) {
  require_non_negative(key, v);
  require_at_most(key, v, b);
}
void require_magnitude(const std::string& key, double v, const Bound& b) {
  require_finite(key, v);
  if (std::fabs(v) > b.max) fail(key, v, "must be at most " + b.text + " in magnitude");
}

std::string index_key(const std::string& list, std::size_t i) { return list + "[" + std::to_string(i) + "]"; }

void validate_change(const std::string& at, const CoefficientChange& change) {
  static const Bound factor = plain_bound(limits::kMaxFactor, "(dimensionless)");
  for (std::size_t level = 0; level < detail::kLevelCount; ++level) {
    const Change& c = level < kAllTerms.size() ? change.terms[level] : change.gauss_markov_sigma;
    if (c.mode == Change::Mode::keep) continue;
    const std::string key = at + "." + level_key(level);
    require_bounded(key, c.value, c.mode == Change::Mode::factor ? factor : level_bound(level));
  }
}

void validate_sinusoid(const std::string& at, const Sinusoid& v) {
  static const Bound frequency = plain_bound(limits::kMaxFrequencyHz, "Hz");
  static const Bound phase = plain_bound(limits::kMaxPhaseRad, "rad");
  require_bounded(at + ".frequency_hz", v.frequency_hz, frequency);
  require_bounded(at + ".amplitude", v.amplitude, rate_bound());
  require_magnitude(at + ".phase_rad", v.phase_rad, phase);
}

void validate_axis(const std::string& at, const AxisSpec& a) {
  static const Bound correlation_time = plain_bound(limits::kMaxCorrelationTimeS, "s");
  static const Bound quantizer = bound(limits::kMaxAngle, "rad", limits::kMaxAngle / units::arcsec, "arcsec");
  for (NoiseTerm t : kAllTerms)
    require_bounded(at + ".coefficients." + std::string(symbol(t)), a.coefficients[t], term_bound(t));
  require_bounded(at + ".gauss_markov.sigma", a.gauss_markov.sigma, rate_bound());
  require_bounded(at + ".gauss_markov.correlation_time", a.gauss_markov.correlation_time, correlation_time);
  if (a.gauss_markov.sigma > 0.0 && !(a.gauss_markov.correlation_time > 0.0))
    fail(at + ".gauss_markov.correlation_time", a.gauss_markov.correlation_time,
         "must be > 0 when gauss_markov.sigma > 0");
  require_magnitude(at + ".bias", a.bias, rate_bound());
  require_bounded(at + ".quantizer_step", a.quantizer_step, quantizer);
  if (a.quantizer_step > 0.0 && a.quantizer_step < limits::kMinQuantizerStep)
    fail(at + ".quantizer_step", a.quantizer_step,
         "must be 0 (no quantizer) or at least " + short_number(limits::kMinQuantizerStep) + " rad (" +
             short_number(limits::kMinQuantizerStep / units::arcsec) + " arcsec)");
  if (a.vibration.size() > limits::kMaxVibrationsPerAxis)
    fail(at + ".vibration", std::to_string(a.vibration.size()) + " vibrations",
         "an axis may have at most " + std::to_string(limits::kMaxVibrationsPerAxis) + " always-on vibrations");
  for (std::size_t j = 0; j < a.vibration.size(); ++j) validate_sinusoid(at + index_key(".vibration", j), a.vibration[j]);
}

/// The record's size: at least one sample, at most limits::kMaxSamples per axis.
void validate_record_size(const Scenario& s) {
  static const Bound rate = plain_bound(limits::kMaxSampleRateHz, "Hz");
  static const Bound duration = plain_bound(limits::kMaxDurationS, "s");
  require_positive("sample_rate_hz", s.sample_rate_hz);
  require_at_most("sample_rate_hz", s.sample_rate_hz, rate);
  require_positive("duration_s", s.duration_s);
  require_at_most("duration_s", s.duration_s, duration);
  const double samples = std::round(s.duration_s * s.sample_rate_hz);
  if (samples > limits::kMaxSamples)
    fail("duration_s", s.duration_s,
         "the record would hold " + short_number(samples) + " samples per axis (duration_s x sample_rate_hz = " +
             text::number(s.sample_rate_hz) + " Hz), more than the " + short_number(limits::kMaxSamples) +
             " the simulator allows");
  if (s.sample_count() < 1)
    fail("duration_s", s.duration_s, "holds no sample at sample_rate_hz = " + text::number(s.sample_rate_hz));
}

/// Events acting on each axis, summed over the axes (an event without `axes` acts on all).
std::size_t axis_event_count(const Scenario& s) {
  std::size_t total = 0;
  auto count = [&](const std::vector<std::string>& list) { total += list.empty() ? s.axes.size() : list.size(); };
  for (const VibrationBurst& b : s.bursts) count(b.axes);
  for (const CoefficientStep& st : s.steps) count(st.axes);
  return total;
}

void validate_counts(const Scenario& s) {
  if (s.axes.empty()) throw InputError("a scenario needs at least one axis", {.key = "axes"});
  if (s.axes.size() > limits::kMaxAxes)
    fail("axes", std::to_string(s.axes.size()) + " axes",
         "a scenario may have at most " + std::to_string(limits::kMaxAxes) + " axes");
  const std::size_t events = s.bursts.size() + s.steps.size();
  if (events > limits::kMaxEvents)
    fail("timeline", std::to_string(events) + " events",
         "a timeline may hold at most " + std::to_string(limits::kMaxEvents) + " events");
  const std::size_t axis_events = axis_event_count(s);
  if (axis_events > limits::kMaxAxisEvents)
    fail("timeline", std::to_string(axis_events) + " (event, axis) pairs",
         "the events act on the axes " + std::to_string(axis_events) + " times in all (an event without 'axes' "
         "acts on every axis); at most " + std::to_string(limits::kMaxAxisEvents) + " are allowed");
}

/// The time span [begin, end) over which `event` acts on each axis it names.
struct Span {
  double begin, end;
  std::size_t event;
};

/// The events acting on each axis (indices into bursts / steps), in one pass over the
/// events: O(events + pairs), not O(axes x events) list searches.
struct AxisEvents {
  std::vector<std::vector<std::size_t>> bursts, steps;
};

AxisEvents events_by_axis(const Scenario& s, const std::unordered_map<std::string, std::size_t>& index) {
  AxisEvents out;
  out.bursts.resize(s.axes.size());
  out.steps.resize(s.axes.size());
  auto add = [&](std::vector<std::vector<std::size_t>>& per_axis, const std::vector<std::string>& list, std::size_t i) {
    if (list.empty()) {
      for (auto& events : per_axis) events.push_back(i);
    } else {
      for (const std::string& name : list) per_axis[index.at(name)].push_back(i);
    }
  };
  for (std::size_t i = 0; i < s.bursts.size(); ++i) add(out.bursts, s.bursts[i].axes, i);
  for (std::size_t i = 0; i < s.steps.size(); ++i) add(out.steps, s.steps[i].axes, i);
  return out;
}

void check_overlaps(std::vector<Span> spans, const char* list, const char* key, const char* what,
                    const std::string& axis) {
  std::sort(spans.begin(), spans.end(), [](const Span& x, const Span& y) {
    return x.begin < y.begin || (x.begin == y.begin && x.event < y.event);
  });
  for (std::size_t j = 1; j < spans.size(); ++j)
    if (spans[j].begin < spans[j - 1].end)
      fail(index_key(list, spans[j].event) + "." + key, spans[j].begin,
           std::string(what) + " overlaps " + index_key(list, spans[j - 1].event) + " (which lasts until " +
               text::number(spans[j - 1].end) + " s) on axis '" + axis + "'");
}

/// Factors compose: a level reached through the steps (and the bursts on top) must stay
/// within its bound too. Steps ramp between consecutive levels, so the highest level
/// outside bursts is the highest of those after each step; a burst's factor is checked
/// against that highest level (conservative by at most the spread of the base level).
void check_levels(const Scenario& s, std::size_t axis, const std::vector<std::size_t>& steps_on_axis,
                  const std::vector<std::size_t>& bursts_on_axis) {
  const AxisSpec& a = s.axes[axis];
  detail::Levels level{};
  for (NoiseTerm t : kAllTerms) level[static_cast<std::size_t>(t)] = a.coefficients[t];
  level[detail::kGaussMarkovLevel] = a.gauss_markov.sigma;
  detail::Levels highest = level;
  std::vector<std::size_t> order = steps_on_axis;
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t x, std::size_t y) { return s.steps[x].time_s < s.steps[y].time_s; });
  for (std::size_t i : order) {
    level = detail::apply(s.steps[i].change, level);
    for (std::size_t l = 0; l < detail::kLevelCount; ++l) {
      if (level[l] > level_bound(l).max)
        fail(index_key("steps", i) + ".change." + level_key(l), level[l],
             "after this step the level on axis '" + a.name + "' would be " + short_number(level[l]) +
                 ", above the bound of " + level_bound(l).text);
      highest[l] = std::max(highest[l], level[l]);
    }
  }
  for (std::size_t i : bursts_on_axis) {
    const detail::Levels during = detail::apply(s.bursts[i].noise, highest);
    for (std::size_t l = 0; l < detail::kLevelCount; ++l)
      if (during[l] > level_bound(l).max)
        fail(index_key("bursts", i) + ".noise." + level_key(l), during[l],
             "during this burst the level on axis '" + a.name + "' could reach " + short_number(during[l]) +
                 " (its change applied to the highest level of the axis, " + short_number(highest[l]) +
                 "), above the bound of " + level_bound(l).text);
  }
}

void check_axis_list(const std::string& at, const std::vector<std::string>& list,
                     const std::unordered_map<std::string, std::size_t>& index) {
  std::unordered_set<std::string_view> seen;
  for (std::size_t j = 0; j < list.size(); ++j) {
    if (!index.count(list[j])) fail(at + index_key(".axes", j), list[j], "unknown axis name");
    if (!seen.insert(list[j]).second) fail(at + index_key(".axes", j), list[j], "the axis is listed twice");
  }
}

}  // namespace

void validate_scenario_name(const std::string& name) {
  constexpr std::size_t kMaxName = 128;
  auto refuse = [&](const std::string& rule) { fail("name", name, rule); };
  const std::string rule_text =
      "a scenario name is a single file-name component (the default output directory is out/<name>)";
  if (name.empty()) refuse("must not be empty: " + rule_text);
  if (name == "." || name == "..") refuse("must not be '.' or '..': " + rule_text);
  if (name.size() > kMaxName) refuse("is longer than " + std::to_string(kMaxName) + " bytes: " + rule_text);
  for (unsigned char c : name) {
    if (c == '/' || c == '\\') refuse("must not contain '/' or '\\': " + rule_text);
    if (c < 0x20 || c == 0x7f) refuse("must hold printable characters only (no control characters)");
  }
}

void Scenario::validate() const {
  validate_record_size(*this);
  require_finite("axis_correlation", axis_correlation);
  if (axis_correlation < 0.0 || axis_correlation >= 1.0)
    fail("axis_correlation", axis_correlation, "must be in [0, 1)");
  if (!name.empty()) validate_scenario_name(name);
  validate_counts(*this);

  std::unordered_map<std::string, std::size_t> index;
  for (std::size_t i = 0; i < axes.size(); ++i) {
    const AxisSpec& a = axes[i];
    const std::string at = index_key("axes", i);
    if (a.name.empty()) fail(at + ".name", a.name, "an axis needs a name");
    if (!index.emplace(a.name, i).second) fail(at + ".name", a.name, "axis names must be unique");
    validate_axis(at, a);
  }

  static const Bound seconds = plain_bound(limits::kMaxDurationS, "s");
  for (std::size_t i = 0; i < bursts.size(); ++i) {
    const VibrationBurst& b = bursts[i];
    const std::string at = index_key("bursts", i);
    require_bounded(at + ".start_s", b.start_s, seconds);
    require_positive(at + ".duration_s", b.duration_s);
    if (b.start_s >= duration_s)
      fail(at + ".start_s", b.start_s, "the burst starts at or after the end of the record (duration_s = " + text::number(duration_s) + ")");
    if (b.start_s + b.duration_s > duration_s)
      fail(at + ".duration_s", b.duration_s,
           "the burst ends at " + text::number(b.start_s + b.duration_s) + " s, after the end of the record (duration_s = " +
               text::number(duration_s) + ")");
    require_non_negative(at + ".ramp_s", b.ramp_s);
    if (2.0 * b.ramp_s > b.duration_s)
      fail(at + ".ramp_s", b.ramp_s, "the ramps in and out must fit in the burst: 2 ramp_s <= duration_s");
    validate_sinusoid(at + ".vibration", {b.vibration.frequency_hz, b.vibration.amplitude, 0.0});
    validate_change(at + ".noise", b.noise);
    check_axis_list(at, b.axes, index);
  }
  for (std::size_t i = 0; i < steps.size(); ++i) {
    const CoefficientStep& s = steps[i];
    const std::string at = index_key("steps", i);
    require_bounded(at + ".time_s", s.time_s, seconds);
    if (s.time_s >= duration_s)
      fail(at + ".time_s", s.time_s, "the step is at or after the end of the record (duration_s = " + text::number(duration_s) + ")");
    require_non_negative(at + ".ramp_s", s.ramp_s);
    if (s.time_s + s.ramp_s > duration_s)
      fail(at + ".ramp_s", s.ramp_s, "the ramp ends after the end of the record (duration_s = " + text::number(duration_s) + ")");
    validate_change(at + ".change", s.change);
    check_axis_list(at, s.axes, index);
  }

  // On one axis, bursts must not overlap (each has one sinusoid and one noise change),
  // and steps must not overlap (each ramps from the level the previous one left).
  const AxisEvents on_axis = events_by_axis(*this, index);
  for (std::size_t a = 0; a < axes.size(); ++a) {
    std::vector<Span> spans;
    for (std::size_t i : on_axis.bursts[a]) spans.push_back({bursts[i].start_s, bursts[i].start_s + bursts[i].duration_s, i});
    check_overlaps(std::move(spans), "bursts", "start_s", "the burst", axes[a].name);
    spans.clear();
    for (std::size_t i : on_axis.steps[a]) spans.push_back({steps[i].time_s, steps[i].time_s + steps[i].ramp_s, i});
    check_overlaps(std::move(spans), "steps", "time_s", "the step's ramp", axes[a].name);
    check_levels(*this, a, on_axis.steps[a], on_axis.bursts[a]);
  }
}

}  // namespace gyronoise::simulator
