// PID-DAVAR's window law (davar_adaptive.hpp): the seed paper's Eq. 25 driven by a
// fluctuation index (Eq. 26, the kurtosis, or this project's noise ratio). The choices
// that fill the paper's gaps are written in docs/pid-davar.md.
#include "gyronoise/analysis/davar_adaptive.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "gyronoise/core/error.hpp"
#include "gyronoise/core/text.hpp"
#include "pid_defaults.hpp"
#include "window_moments.hpp"

namespace gyronoise::analysis {
namespace {

struct IndexName {
  FluctuationIndex index;
  std::string_view name;
};
constexpr std::array<IndexName, 3> kIndexNames{{{FluctuationIndex::paper, "paper"},
                                                {FluctuationIndex::kurtosis, "kurtosis"},
                                                {FluctuationIndex::noise_ratio, "noise-ratio"}}};

// Defaults in seconds, so that they scale with the rate (docs/pid-davar.md, "Defaults"):
// the seed's fixed windows 1001 and 3001 at 100 Hz as the bounds, a tenth of a second step.
constexpr double kMinWindowSeconds = 10.0;
constexpr double kMaxWindowSeconds = 30.0;
constexpr double kStepSeconds = 0.1;
constexpr long kShortestWindow = 3;
/// The project's "a record must vary" rule (phase.cpp, check_record_varies): a spread
/// below 1e-13 of the largest magnitude is rounding, not noise.
constexpr double kVariesRelative = 1e-13;
/// Recentre the power sums when the window's mean is this many standard deviations from
/// the centre: the central moments then lose at most about (1 + 4^2)^2 eps to cancellation.
constexpr double kRecentreSpreads = 4.0;

const pid_defaults::IndexDefaults& defaults_of(FluctuationIndex i) {
  switch (i) {
    case FluctuationIndex::paper: return pid_defaults::kPaper;
    case FluctuationIndex::kurtosis: return pid_defaults::kKurtosis;
    case FluctuationIndex::noise_ratio: break;
  }
  return pid_defaults::kNoiseRatio;
}

std::string index_choices() {
  std::string out;
  for (const auto& n : kIndexNames) out += (out.empty() ? "" : ", ") + std::string(n.name);
  return out;
}

std::string gains_text(const PidGains& g) {
  return text::number(g.kp) + "," + text::number(g.ki) + "," + text::number(g.kd);
}

void check_window_length(std::optional<long> length, const std::string& key,
                         const std::string& value) {
  if (!length) return;
  if (*length < kShortestWindow || *length % 2 == 0)
    throw InputError("a window length must be an odd number of samples, at least 3",
                     {.key = key, .value = value});
}

std::string bounds_text(const AdaptiveWindowOptions& o) {
  auto shown = [](std::optional<long> v) { return v ? std::to_string(*v) : std::string("default"); };
  return shown(o.min_length) + "," + shown(o.max_length);
}

/// The odd number of samples nearest `seconds`, at least 3 and at most `cap` (odd).
long odd_samples(double seconds, double tau0, long cap) {
  const double samples = std::min(seconds / tau0, static_cast<double>(cap));
  const long odd = 2 * std::lround(std::floor((samples - 1.0) / 2.0 + 0.5)) + 1;
  return std::clamp(odd, kShortestWindow, cap);
}

/// The odd integer nearest u (u lies within odd bounds, so the result does too).
long nearest_odd(double u) { return 2 * static_cast<long>(std::floor((u - 1.0) / 2.0 + 0.5)) + 1; }

/// Longest odd length not above n.
long largest_odd_within(long n) { return n % 2 == 1 ? n : n - 1; }

// ---- direct (two-pass) indices: the reference ----------------------------------------

/// The mean as a double and a correction: the second pass sums the residuals about the
/// first pass's mean, so y - (mean + correction) is accurate even where the mean itself
/// cannot be represented to better than an ulp of a large offset.
struct TwoPassMean {
  double mean = 0.0;
  double correction = 0.0;
};

TwoPassMean two_pass_mean(std::span<const double> y) {
  double sum = 0.0;
  for (double v : y) sum += v;
  const double n = static_cast<double>(y.size());
  TwoPassMean m{.mean = sum / n};
  for (double v : y) m.correction += v - m.mean;
  m.correction /= n;
  return m;
}

double largest_magnitude(std::span<const double> y) {
  double m = 0.0;
  for (double v : y) m = std::max(m, std::fabs(v));
  return m;
}

/// Every sample finite (a NaN or an infinity would make every index that sees it NaN).
void check_finite(std::span<const double> y) {
  for (std::size_t i = 0; i < y.size(); ++i)
    if (!std::isfinite(y[i]))
      throw InputError("a fluctuation index needs finite samples; sample " + std::to_string(i) +
                           " is not",
                       {.key = "samples", .value = text::number(y[i])});
}

/// The index, refused when it overflowed (samples near 1e77 overflow a fourth power,
/// near 1e154 a square): no result is infinite or NaN.
double finite_index(FluctuationIndex i, double index, long start, long length) {
  if (!std::isfinite(index))
    throw InputError("the " + std::string(name(i)) +
                         " index overflows on this window (the samples are too large for its "
                         "powers; rescale the record)",
                     {.key = "samples",
                      .value = "window of " + std::to_string(length) + " samples from sample " +
                               std::to_string(start)});
  return index;
}

/// The squared spread below which a window counts as constant (kVariesRelative).
double variance_floor(double magnitude) {
  const double spread = kVariesRelative * magnitude;
  return spread * spread;
}

[[noreturn]] void throw_constant_window(FluctuationIndex i, long start, long length) {
  throw InputError("the record does not vary over this window: the " + std::string(name(i)) +
                       " index is undefined there (choose another index, or cut the constant "
                       "stretch off with --start / --end)",
                   {.key = "samples",
                    .value = "window of " + std::to_string(length) + " samples from sample " +
                             std::to_string(start)});
}

double direct_noise_avar(std::span<const double> y) {
  double sum = 0.0;
  for (std::size_t i = 0; i + 1 < y.size(); ++i) {
    const double d = y[i + 1] - y[i];
    sum += d * d;
  }
  return sum / (2.0 * static_cast<double>(y.size() - 1));  // AVAR(tau0) of rate samples
}

// ---- the running index ----------------------------------------------------------------

/// The index of a window that moves along the record, from running sums
/// (window_moments.hpp); equal to fluctuation_index() on the same samples to rounding.
class RunningIndex {
 public:
  RunningIndex(FluctuationIndex i, std::span<const double> y, double baseline)
      : index_(i),
        baseline_(baseline),
        floor_(variance_floor(largest_magnitude(y))),
        moments_(y, i == FluctuationIndex::kurtosis ? 4 : 2),
        differences_(y) {}

  double at(const DavarWindow& w) {
    if (index_ == FluctuationIndex::noise_ratio) return noise_ratio(w);
    moments_.move_to(w.start, w.start + w.length);
    keep_centred();
    const double m2 = moments_.central_moment(2);
    if (index_ == FluctuationIndex::paper) {
      const double n = static_cast<double>(w.length);
      const double sd = std::sqrt(std::max(m2, 0.0) * n / (n - 1.0));
      return sd - (moments_.centre() + moments_.mean_offset());  // Eq. 26
    }
    if (!(m2 > floor_)) throw_constant_window(index_, w.start, w.length);
    return moments_.central_moment(4) / (m2 * m2);
  }

 private:
  double noise_ratio(const DavarWindow& w) {
    differences_.move_to(w.start, w.start + w.length);
    const double avar = differences_.sum() / (2.0 * static_cast<double>(differences_.count()));
    if (!(avar > floor_)) throw_constant_window(index_, w.start, w.length);
    return std::log(avar / baseline_);
  }

  /// Recentres the power sums on the window's mean when it has drifted from the centre
  /// (always on the first window), so that no central moment is a difference of large sums.
  void keep_centred() {
    const double mu = moments_.mean_offset();
    const double m2 = moments_.central_moment(2);
    const double limit = kRecentreSpreads * kRecentreSpreads * std::max(m2, 0.0);
    if (first_ || (mu * mu > limit && mu * mu > floor_)) moments_.recentre(moments_.centre() + mu);
    first_ = false;
  }

  FluctuationIndex index_;
  double baseline_;
  double floor_;
  detail::WindowMoments moments_;
  detail::WindowDifferenceSquares differences_;
  bool first_ = true;
};

// ---- the law --------------------------------------------------------------------------

/// A window of `length` at analysis sample `centre` (docs/pid-davar.md, "Ends of the
/// record"): inside, clamped to the longest odd window centred there; shifted, moved
/// inwards. Same rule as place_window (davar.hpp) for a window that fits.
DavarWindow place(long n, long centre, long length, WindowPlacement placement) {
  if (placement == WindowPlacement::inside) {
    const long fit = std::min(length, 2 * std::min(centre, n - 1 - centre) + 1);
    return {.centre = centre, .start = centre - (fit - 1) / 2, .length = fit};
  }
  const long start = std::clamp(centre - (length - 1) / 2, 0L, n - length);
  return {.centre = centre, .start = start, .length = length};
}

/// The error the law is driven by: index - set_point; for the kurtosis, the departure
/// from the Gaussian value, |kurtosis - 3| - set_point (docs/pid-davar.md, "Kurtosis").
double error_of(FluctuationIndex i, double index, double set_point) {
  if (i == FluctuationIndex::kurtosis) return std::fabs(index - 3.0) - set_point;
  return index - set_point;
}

/// The incremental PID law, Eq. 25, with its two past errors (zero before the start).
class IncrementalPid {
 public:
  explicit IncrementalPid(const PidGains& g) : g_(g) {}
  double increment(double e) {
    const double du = g_.kp * (e - e1_) + g_.ki * e + g_.kd * (e - 2.0 * e1_ + e2_);
    e2_ = e1_;
    e1_ = e;
    return du;
  }

 private:
  PidGains g_;
  double e1_ = 0.0;  // e(k - 1); the paper's eps_0 = 0
  double e2_ = 0.0;  // e(k - 2)
};

}  // namespace

std::string_view name(FluctuationIndex i) {
  for (const auto& n : kIndexNames)
    if (n.index == i) return n.name;
  return "noise-ratio";
}

FluctuationIndex parse_fluctuation_index(std::string_view text) {
  std::string wanted = text::lower(text::trim(text));
  std::replace(wanted.begin(), wanted.end(), '_', '-');
  for (const auto& n : kIndexNames)
    if (n.name == wanted) return n.index;
  throw InputError("unknown fluctuation index; choose one of " + index_choices(),
                   {.key = "index", .value = std::string(text)});
}

std::string describe_law(const AdaptiveWindowOptions& o) {
  const PidGains g = o.gains.value_or(PidGains{});
  return "adaptive (PID-DAVAR, index " + std::string(name(o.index)) + ", gains " + text::number(g.kp) + ", " +
         text::number(g.ki) + ", " + text::number(g.kd) + ", set-point " + text::number(o.set_point.value_or(0.0)) +
         ", L0 " + std::to_string(o.initial_length.value_or(0)) + ", bounds " +
         std::to_string(o.min_length.value_or(0)) + " .. " + std::to_string(o.max_length.value_or(0)) + " samples)";
}

double parse_pid_gain(std::string_view text, const ErrorContext& where) {
  ErrorContext named = where;
  named.value = std::string(text);
  if (text.empty()) throw InputError("a gain is not a number", named);
  double gain = 0.0;
  const char* last = text.data() + text.size();
  const auto [end, ec] = std::from_chars(text.data(), last, gain);
  if (end != last || (ec != std::errc{} && ec != std::errc::result_out_of_range))
    throw InputError("a gain is not a number", named);
  if (ec == std::errc::result_out_of_range || !std::isfinite(gain))  // 1e999 is a number, not a double
    throw InputError("a gain is not a finite number", named);
  return gain;
}

void check_pid_gain(double gain, const ErrorContext& where) {
  if (std::isfinite(gain)) return;
  ErrorContext named = where;
  named.value = text::number(gain);
  throw InputError("a gain is not a finite number", named);
}

PidGains parse_pid_gains(std::string_view text, const ErrorContext& where) {
  const std::vector<std::string> items = text::comma_list(text, where);
  if (items.size() != 3) {
    ErrorContext named = where;
    named.value = std::string(text);
    throw InputError("give three gains, KP,KI,KD", named);
  }
  return {.kp = parse_pid_gain(items[0], where), .ki = parse_pid_gain(items[1], where),
          .kd = parse_pid_gain(items[2], where)};
}

void AdaptiveWindowOptions::validate() const {
  if (gains && !(std::isfinite(gains->kp) && std::isfinite(gains->ki) && std::isfinite(gains->kd)))
    throw InputError("the PID gains must be finite numbers", {.key = "gains", .value = gains_text(*gains)});
  if (set_point && !std::isfinite(*set_point))
    throw InputError("the set-point must be a finite number",
                     {.key = "set_point", .value = text::number(*set_point)});
  check_window_length(min_length, "window_bounds", bounds_text(*this));
  check_window_length(max_length, "window_bounds", bounds_text(*this));
  if (min_length && max_length && *min_length > *max_length)
    throw InputError("the shortest window must not be longer than the longest",
                     {.key = "window_bounds", .value = bounds_text(*this)});
  const std::string l0 = initial_length ? std::to_string(*initial_length) : "";
  check_window_length(initial_length, "initial_length", l0);
  if (initial_length && ((min_length && *initial_length < *min_length) ||
                         (max_length && *initial_length > *max_length)))
    throw InputError("the initial window must lie within the window bounds (" + bounds_text(*this) + ")",
                     {.key = "initial_length", .value = l0});
  if (step && *step < 1)
    throw InputError("the step between analysis times must be at least one sample",
                     {.key = "step", .value = std::to_string(*step)});
}

PidGains default_gains(FluctuationIndex i) {
  const auto& d = defaults_of(i);
  return {.kp = d.kp, .ki = d.ki, .kd = d.kd};
}

double default_set_point(FluctuationIndex i) { return defaults_of(i).set_point; }

AdaptiveWindowOptions resolved(AdaptiveWindowOptions o, long n_intervals, double tau0) {
  o.validate();
  if (!(tau0 > 0.0 && std::isfinite(tau0)))
    throw InputError("the sample interval must be a positive, finite number of seconds",
                     {.key = "tau0", .value = text::number(tau0, 10)});
  if (n_intervals < kShortestWindow)
    throw InputError("too few samples for a window: the record has " + std::to_string(n_intervals) +
                         ", a window needs at least 3",
                     {.key = "samples", .value = std::to_string(n_intervals)});
  const long cap = largest_odd_within(n_intervals);
  const std::string record = " samples of the record (" + std::to_string(n_intervals) + ")";
  if ((o.max_length && *o.max_length > n_intervals) || (o.min_length && *o.min_length > n_intervals))
    throw InputError("a window bound is longer than the" + record,
                     {.key = "window_bounds", .value = bounds_text(o)});
  if (o.initial_length && *o.initial_length > n_intervals)
    throw InputError("the initial window is longer than the" + record,
                     {.key = "initial_length", .value = std::to_string(*o.initial_length)});
  // Defaults widened to include what was given, so that a given value is never refused
  // for contradicting a default.
  const long given_low = std::min(o.initial_length.value_or(cap), o.max_length.value_or(cap));
  const long given_high = std::max(o.initial_length.value_or(3), o.min_length.value_or(3));
  if (!o.min_length) o.min_length = std::min(odd_samples(kMinWindowSeconds, tau0, cap), given_low);
  if (!o.max_length) o.max_length = std::max(odd_samples(kMaxWindowSeconds, tau0, cap), given_high);
  if (!o.initial_length) o.initial_length = *o.max_length;  // start long: assume a quiet record
  if (!o.step) o.step = std::max(1L, std::lround(std::min(kStepSeconds / tau0, 1e15)));
  if (!o.gains) o.gains = default_gains(o.index);
  if (!o.set_point) o.set_point = default_set_point(o.index);
  o.validate();
  return o;
}

double noise_baseline(std::span<const double> samples, long block_length) {
  GYRONOISE_EXPECTS(block_length >= 2);
  check_finite(samples);
  const long blocks = static_cast<long>(samples.size()) / block_length;
  if (blocks < 1)
    throw InputError("the record is shorter than one baseline block",
                     {.key = "samples", .value = std::to_string(samples.size())});
  std::vector<double> levels;
  levels.reserve(static_cast<std::size_t>(blocks));
  for (long b = 0; b < blocks; ++b)
    levels.push_back(direct_noise_avar(samples.subspan(static_cast<std::size_t>(b * block_length),
                                                       static_cast<std::size_t>(block_length))));
  // The median (the mean of the two middle values for an even count) ignores bursts that
  // cover fewer than half of the blocks.
  const auto half = static_cast<std::ptrdiff_t>(levels.size() / 2);
  std::nth_element(levels.begin(), levels.begin() + half, levels.end());
  double median = levels[static_cast<std::size_t>(half)];
  if (levels.size() % 2 == 0)
    median = 0.5 * (median + *std::max_element(levels.begin(), levels.begin() + half));
  if (!(median > variance_floor(largest_magnitude(samples))))
    throw InputError("the record does not vary over most of its blocks of " +
                         std::to_string(block_length) +
                         " samples: the noise-ratio index has no baseline",
                     {.key = "samples", .value = std::to_string(samples.size())});
  return finite_index(FluctuationIndex::noise_ratio, median, 0, static_cast<long>(samples.size()));
}

namespace {

double direct_index(FluctuationIndex i, std::span<const double> y, double baseline) {
  const long n = static_cast<long>(y.size());
  const double floor = variance_floor(largest_magnitude(y));
  if (i == FluctuationIndex::noise_ratio) {
    const double avar = direct_noise_avar(y);
    if (!(baseline > 0.0 && std::isfinite(baseline)))
      throw InputError("the noise-ratio baseline must be a positive, finite level (noise_baseline)",
                       {.key = "baseline", .value = text::number(baseline)});
    if (!(avar > floor)) throw_constant_window(i, 0, n);
    return std::log(avar / baseline);
  }
  const TwoPassMean mean = two_pass_mean(y);
  double s2 = 0.0, s4 = 0.0;
  for (double v : y) {
    const double d = (v - mean.mean) - mean.correction;
    s2 += d * d;
    s4 += (d * d) * (d * d);
  }
  if (i == FluctuationIndex::paper)  // Eq. 26, the standard deviation with n - 1
    return std::sqrt(s2 / static_cast<double>(n - 1)) - (mean.mean + mean.correction);
  const double m2 = s2 / static_cast<double>(n);
  if (!(m2 > floor)) throw_constant_window(i, 0, n);
  return (s4 / static_cast<double>(n)) / (m2 * m2);
}

}  // namespace

double fluctuation_index(FluctuationIndex i, std::span<const double> y, double baseline) {
  if (y.size() < 2)
    throw InputError("a fluctuation index needs at least two samples",
                     {.key = "samples", .value = std::to_string(y.size())});
  check_finite(y);
  const long n = static_cast<long>(y.size());
  return finite_index(i, direct_index(i, y, baseline), 0, n);
}

AdaptiveTrace adaptive_windows(std::span<const double> samples, double tau0,
                               const AdaptiveWindowOptions& options) {
  const long n = static_cast<long>(samples.size());
  check_finite(samples);
  AdaptiveTrace trace;
  trace.options = resolved(options, n, tau0);
  const AdaptiveWindowOptions& o = trace.options;
  const long l0 = *o.initial_length, min_l = *o.min_length, max_l = *o.max_length, step = *o.step;
  if (o.index == FluctuationIndex::noise_ratio) trace.baseline = noise_baseline(samples, min_l);
  RunningIndex running(o.index, samples, o.index == FluctuationIndex::noise_ratio ? trace.baseline : 1.0);
  IncrementalPid pid(*o.gains);

  const bool inside = o.placement == WindowPlacement::inside;
  const long first = inside ? (l0 - 1) / 2 : 0;
  const long last = inside ? n - 1 - (min_l - 1) / 2 : n - 1;  // a shortest window still fits
  const auto count = static_cast<std::size_t>((last - first) / step + 1);
  trace.windows.reserve(count);
  trace.index_windows.reserve(count);
  trace.index.reserve(count);

  double u = static_cast<double>(l0);  // the law's continuous state, u_{-1} = L0
  long current = l0;                   // L_{k-1}
  for (long c = first;; c += step) {
    const DavarWindow now = place(n, c, current, o.placement);
    const double index = finite_index(o.index, running.at(now), now.start, now.length);
    const double du = pid.increment(error_of(o.index, index, *o.set_point));
    if (!std::isnan(du)) u = std::clamp(u - du, static_cast<double>(min_l), static_cast<double>(max_l));
    current = std::clamp(nearest_odd(u), min_l, max_l);
    trace.index_windows.push_back(now);
    trace.index.push_back(index);
    trace.windows.push_back(place(n, c, current, o.placement));
    if (last - c < step) break;  // (c + step would pass the end, or overflow for a huge step)
  }
  return trace;
}

std::vector<double> fixed_window_index(std::span<const double> samples, double tau0,
                                       const std::vector<DavarWindow>& windows, FluctuationIndex index,
                                       long length, long step, WindowPlacement placement) {
  AdaptiveWindowOptions o;
  o.index = index;
  o.gains = PidGains{};  // zero gains: the window never moves
  o.initial_length = o.min_length = o.max_length = length;
  o.step = step;
  o.placement = placement;
  AdaptiveTrace trace = adaptive_windows(samples, tau0, o);
  if (trace.windows == windows) return std::move(trace.index);
  const double baseline = index == FluctuationIndex::noise_ratio ? noise_baseline(samples, length) : 1.0;
  std::vector<double> values;
  values.reserve(windows.size());
  for (const DavarWindow& w : windows) {
    const auto first = static_cast<std::size_t>(w.start);
    const std::size_t count = std::min(static_cast<std::size_t>(w.length), samples.size() - first);
    values.push_back(fluctuation_index(index, samples.subspan(first, count), baseline));
  }
  return values;
}

std::vector<double> angle_rate_samples(std::span<const double> angle, double tau0) {
  if (angle.size() < 2) return {};
  std::vector<double> rate(angle.size() - 1);
  for (std::size_t i = 0; i + 1 < angle.size(); ++i) rate[i] = (angle[i + 1] - angle[i]) / tau0;
  return rate;
}

}  // namespace gyronoise::analysis
