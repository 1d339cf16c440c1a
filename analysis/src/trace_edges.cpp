// Edges of the disturbed stretches of a DAVAR output (changes.hpp, detect_edges_on_trace).
// The rule, its assumptions, the smear correction and the interval are derived in
// docs/changes-davar.md; the section numbers below point there.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include <boost/math/distributions/students_t.hpp>

#include "gyronoise/analysis/changes.hpp"
#include "gyronoise/core/error.hpp"
#include "gyronoise/core/text.hpp"

namespace gyronoise::analysis {
namespace {

constexpr double kDefaultHysteresis = 0.25;
constexpr std::size_t kMinimumPoints = 8;
/// A stretch opens where the log trace exceeds the static level by kEnterZ robust
/// standard deviations and is extended to where it falls to kLeaveZ (s.2): 5 sigma of
/// a nearly Gaussian log level is a false-alarm rate of ~3e-7 per independent window.
constexpr double kEnterZ = 5.0;
constexpr double kLeaveZ = 2.0;
/// The static set is trimmed at centre + kTrimZ scale while its level is refined.
constexpr double kTrimZ = 3.0;
constexpr int kMaxRefinements = 20;
/// 1 / Phi^-1(3/4): a Gaussian's standard deviation from its median absolute deviation.
constexpr double kMadToSd = 1.482602218505602;
/// Phi^-1(1/4) - Phi^-1(1/16): the spread of the lower quantiles the first guess uses.
constexpr double kLowerQuantileSpread = 0.6744897501960817 - 1.5341205443525463;
constexpr double kMedianEfficiency = 1.5707963267948966;  ///< var(median) = pi/2 sigma^2 / n
/// The MAD's relative standard error, 1.166 / sqrt(n) (asymptotic, Gaussian data); the
/// thresholds use the scale's upper bound at 2 such errors (s.2).
constexpr double kMadRelativeError = 1.166;

// ---- input checks --------------------------------------------------------------------

[[noreturn]] void refuse(const std::string& key, double value, const std::string& rule) {
  throw InputError(rule, {.source = "DAVAR trace", .key = key, .value = text::number(value)});
}

void check_trace(const DavarTrace& t) {
  const std::size_t n = t.time_s.size();
  if (t.value.size() != n)
    refuse("value", static_cast<double>(t.value.size()),
           "the trace needs one value per time (" + text::number(static_cast<double>(n)) + " times)");
  if (t.window_s.size() != n)
    refuse("window_s", static_cast<double>(t.window_s.size()),
           "the trace needs one window length per time (" + text::number(static_cast<double>(n)) + " times)");
  if (n < kMinimumPoints)
    refuse("time_s", static_cast<double>(n), "a trace needs at least 8 points to tell a level");
  for (std::size_t k = 0; k < n; ++k) {
    if (!std::isfinite(t.time_s[k])) refuse("time_s", t.time_s[k], "times must be finite");
    if (k > 0 && !(t.time_s[k] > t.time_s[k - 1]))
      refuse("time_s", t.time_s[k], "times must be strictly ascending (point " + text::number(static_cast<double>(k)) + ")");
    if (!(t.value[k] > 0.0) || !std::isfinite(t.value[k])) refuse("value", t.value[k], "values must be finite and > 0");
    if (!(t.window_s[k] > 0.0) || !std::isfinite(t.window_s[k]))
      refuse("window_s", t.window_s[k], "window lengths must be finite and > 0 s");
  }
}

// ---- robust levels (s.2) ---------------------------------------------------------------

double median_of(std::vector<double> v) {
  GYRONOISE_EXPECTS(!v.empty());
  const auto mid = static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), v.begin() + mid, v.end());
  const double upper = v[static_cast<std::size_t>(mid)];
  if (v.size() % 2 == 1) return upper;
  return 0.5 * (upper + *std::max_element(v.begin(), v.begin() + mid));
}

double quantile_of(std::vector<double> v, double q) {
  const auto k = static_cast<std::ptrdiff_t>(std::floor(q * static_cast<double>(v.size() - 1)));
  std::nth_element(v.begin(), v.begin() + k, v.end());
  return v[static_cast<std::size_t>(k)];
}

/// Robust standard deviation about `centre`, never below a floor that keeps a noiseless
/// trace's thresholds apart from its level.
double robust_sd(const std::vector<double>& v, double centre) {
  std::vector<double> deviations;
  deviations.reserve(v.size());
  for (double x : v) deviations.push_back(std::fabs(x - centre));
  const double floor = 1e-12 * (1.0 + std::fabs(centre));
  return std::max(kMadToSd * median_of(std::move(deviations)), floor);
}

struct Level {
  double centre = 0.0;  ///< log level
  double sd = 0.0;      ///< robust SD of the log trace about it
  long points = 0;      ///< points the level was taken from
  /// Independent windows among them (their time span / the median window), >= 2: the
  /// trace is smooth over a window, so its scatter is known from this many draws.
  double independent = 2.0;
};

/// The static (undisturbed, lowest) level: a first guess from the lower quantiles,
/// so that the static points need only be a quarter of the trace, then the median and
/// MAD of the points below centre + 3 sd, refined until that set stops changing.
Level static_level(const std::vector<double>& x) {
  const double q25 = quantile_of(x, 0.25);
  const double q06 = quantile_of(x, 0.0625);
  Level level;
  level.sd = std::max((q25 - q06) / -kLowerQuantileSpread, 1e-12 * (1.0 + std::fabs(q25)));
  level.centre = q25 + 0.6744897501960817 * level.sd;
  std::vector<double> kept;
  std::size_t previous = 0;
  for (int i = 0; i < kMaxRefinements; ++i) {
    kept.clear();
    const double cut = level.centre + kTrimZ * level.sd;
    for (double v : x)
      if (v <= cut) kept.push_back(v);
    if (kept.empty() || kept.size() == previous) break;
    previous = kept.size();
    level.centre = median_of(kept);
    level.sd = robust_sd(kept, level.centre);
  }
  level.points = static_cast<long>(previous);
  return level;
}

double independent_windows(const DavarTrace& t, long points) {
  std::vector<double> w(t.window_s);
  const double spacing = (t.time_s.back() - t.time_s.front()) / static_cast<double>(t.time_s.size() - 1);
  return std::max(2.0, static_cast<double>(points) * spacing / median_of(std::move(w)));
}

// ---- stretches (s.2) -------------------------------------------------------------------

/// Points [first, last] of the trace, inclusive.
struct Span {
  std::size_t first = 0;
  std::size_t last = 0;
};

/// Runs that reach above `enter`, each extended to the points still above `leave`.
std::vector<Span> runs_above(const std::vector<double>& x, std::size_t from, std::size_t to, double enter,
                             double leave) {
  std::vector<Span> runs;
  std::size_t k = from;
  while (k <= to) {
    if (x[k] < enter) {
      ++k;
      continue;
    }
    std::size_t first = k;
    while (first > from && x[first - 1] >= leave) --first;
    std::size_t last = k;
    while (last < to && x[last + 1] >= leave) ++last;
    if (!runs.empty() && first <= runs.back().last) runs.back().last = last;
    else runs.push_back({first, last});
    k = last + 1;
  }
  return runs;
}

/// The disturbed level of a span: the median of the points at least one window inside
/// each of its ends (where a centred window lies wholly in the disturbance, s.2), or its
/// largest value when no three points are that far in (a burst shorter than the window:
/// the trace never reaches its plateau). `resolved` says which.
struct Plateau {
  double level = 0.0;
  double sd = 0.0;
  double duration_s = 0.0;
  bool resolved = false;
};

Plateau plateau_of(const std::vector<double>& x, const DavarTrace& t, Span s, double fallback_sd) {
  const double from = t.time_s[s.first] + t.window_s[s.first];
  const double to = t.time_s[s.last] - t.window_s[s.last];
  std::vector<double> inner;
  for (std::size_t k = s.first; k <= s.last; ++k)
    if (t.time_s[k] >= from && t.time_s[k] <= to) inner.push_back(x[k]);
  Plateau p;
  if (inner.size() < 3) {
    p.level = *std::max_element(x.begin() + static_cast<std::ptrdiff_t>(s.first),
                                x.begin() + static_cast<std::ptrdiff_t>(s.last) + 1);
    p.sd = fallback_sd;
    return p;
  }
  p.level = median_of(inner);
  p.sd = robust_sd(inner, p.level);
  p.duration_s = to - from;
  p.resolved = true;
  return p;
}

// ---- the midpoint crossing (s.3) ---------------------------------------------------------

/// Time the piecewise-linear trace spends below (or, `above`, at or above) `m` between
/// points a and b: added to t_a it is the crossing time of a monotone ramp, and for a
/// noisy one the crossing averaged over the ramp's recrossings.
double time_on_side(const std::vector<double>& x, const std::vector<double>& time, std::size_t a, std::size_t b,
                    double m, bool above) {
  double total = 0.0;
  for (std::size_t k = a; k < b; ++k) {
    const double x0 = above ? x[k] - m : m - x[k];  // > 0: on the wanted side
    const double x1 = above ? x[k + 1] - m : m - x[k + 1];
    const double dt = time[k + 1] - time[k];
    if (x0 > 0.0 && x1 > 0.0) total += dt;
    else if (x0 > 0.0) total += dt * x0 / (x0 - x1);
    else if (x1 > 0.0) total += dt * x1 / (x1 - x0);
  }
  return total;
}

double window_at(const DavarTrace& t, double time) {
  const auto it = std::lower_bound(t.time_s.begin(), t.time_s.end(), time);
  const auto k = static_cast<std::size_t>(std::min<std::ptrdiff_t>(it - t.time_s.begin(),
                                                                   static_cast<std::ptrdiff_t>(t.time_s.size()) - 1));
  return t.window_s[k];
}

/// One disturbance inside a stretch: the onset zone [onset_from, onset_to] (from the last
/// point below the lower hysteresis level to the first above the upper one), the rest zone
/// likewise; a zone is absent where the trace starts or ends disturbed.
struct Disturbance {
  std::optional<Span> onset_zone;
  std::optional<Span> rest_zone;
  Span extent;
};

std::size_t lowest_in(const std::vector<double>& x, std::size_t from, std::size_t to) {
  return static_cast<std::size_t>(std::min_element(x.begin() + static_cast<std::ptrdiff_t>(from),
                                                   x.begin() + static_cast<std::ptrdiff_t>(to) + 1) -
                                  x.begin());
}

/// Disturbances seeded inside stretch s; their zones may reach out to the points
/// [from, to] between the neighbouring stretches (of n points in all). Where a weak
/// disturbance's lower level lies above the stretch threshold, the gap to the next
/// stretch may never fall below it: the zone then ends at the gap's lowest point; only at
/// the trace's ends is a zone absent.
std::vector<Disturbance> disturbances_in(const std::vector<double>& x, Span s, std::size_t from, std::size_t to,
                                         std::size_t n, double upper, double lower) {
  std::vector<Disturbance> found;
  std::size_t k = s.first;
  while (k <= s.last) {
    if (x[k] < upper) {
      ++k;
      continue;
    }
    Disturbance d;
    std::size_t a = k;
    while (a > from && x[a] >= lower) --a;
    if (x[a] >= lower && from > 0) a = lowest_in(x, from, k);
    if (x[a] < x[k] && (x[a] < lower || from > 0)) d.onset_zone = Span{a, k};
    std::size_t r = k;
    std::size_t last_high = k;
    while (r < to && x[r] >= lower) {
      ++r;
      if (x[r] >= upper) last_high = r;
    }
    if (x[r] >= lower && to + 1 < n) r = lowest_in(x, last_high, to);
    if (x[r] < x[last_high] && (x[r] < lower || to + 1 < n)) d.rest_zone = Span{last_high, r};
    d.extent = {d.onset_zone ? d.onset_zone->first : from, r};
    found.push_back(d);
    k = r + 1;
  }
  return found;
}

struct EdgeContext {
  const DavarTrace* trace = nullptr;
  const std::vector<double>* x = nullptr;
  Level base;
  Plateau plateau;
  double power = 0.5;
  double z = 1.96;
};

/// The edge of one zone: the midpoint crossing, moved by the smear correction
/// W (1/2 - f(c)) (s.3), with the interval of s.4.
DetectedEdge locate(const EdgeContext& c, Span zone, EdgeDirection direction) {
  const DavarTrace& t = *c.trace;
  const std::vector<double>& x = *c.x;
  const double delta = c.plateau.level - c.base.centre;  // log contrast of the value, > 0
  const double m = c.base.centre + 0.5 * delta;
  const bool onset = direction == EdgeDirection::onset;
  const double crossing = t.time_s[zone.first] + time_on_side(x, t.time_s, zone.first, zone.last, m, !onset);
  const double w = window_at(t, crossing);
  // Contrasts are capped at e^690 (~1e300) so that no product below overflows.
  constexpr double kMaxLogContrast = 690.0;
  const double up_contrast = std::exp(std::min(kMaxLogContrast, c.power > 0.0 ? delta / c.power : delta));
  const double contrast = onset ? up_contrast : 1.0 / up_contrast;
  const double f = c.power > 0.0 ? smear_midpoint_fraction(contrast) : 0.5;
  DetectedEdge e;
  e.direction = direction;
  e.contrast = contrast;
  e.time_s = crossing + w * (0.5 - f);

  // s.4: slope of the log ramp at the crossing, p (c - 1) / (W sqrt(c)) for a window
  // average (c the upward contrast); the zone's mean slope otherwise.
  const double zone_time = t.time_s[zone.last] - t.time_s[zone.first];
  const double slope = c.power > 0.0 ? c.power * (up_contrast - 1.0) / (w * std::sqrt(up_contrast))
                                     : std::fabs(x[zone.last] - x[zone.first]) / zone_time;
  // s.4: the scatter of a window that is the fraction f past the step, sd^2 of the log
  // value [(1 - f) s_b^2 + f c^2 s_p^2] / c: the few disturbed samples dominate it when
  // the contrast is large (three times the static scatter at c = 100).
  const double fu = smear_midpoint_fraction(up_contrast);
  const double sb2 = c.base.sd * c.base.sd;
  const double sp2 = c.plateau.sd * c.plateau.sd;
  const double scatter2 = c.power > 0.0 ? (1.0 - fu) * sb2 / up_contrast + fu * up_contrast * sp2
                                        : 0.5 * (sb2 + sp2);
  const double plateau_n = std::max(1.0, c.plateau.duration_s / w);
  const double level2 = 0.25 * kMedianEfficiency *
                        (c.base.sd * c.base.sd / c.base.independent + c.plateau.sd * c.plateau.sd / plateau_n);
  const double step = zone_time / static_cast<double>(std::max<std::size_t>(1, zone.last - zone.first));
  double half = c.z * std::sqrt((scatter2 + level2) / (slope * slope) + step * step / 12.0);
  if (!c.plateau.resolved) half = std::max(half, 0.5 * w);  // s.5: a burst shorter than its window
  e.ci_low_s = e.time_s - half;
  e.ci_high_s = e.time_s + half;
  return e;
}

void add_disturbance(const EdgeContext& c, const Disturbance& d, double min_duration, std::vector<DetectedEdge>& out) {
  std::optional<DetectedEdge> onset, rest;
  if (d.onset_zone) onset = locate(c, *d.onset_zone, EdgeDirection::onset);
  if (d.rest_zone) rest = locate(c, *d.rest_zone, EdgeDirection::rest);
  const DavarTrace& t = *c.trace;
  const double begin = onset ? onset->time_s : t.time_s.front();
  const double end = rest ? rest->time_s : t.time_s.back();
  if (end - begin < min_duration) return;
  if (onset && rest && !(rest->time_s > onset->time_s)) return;  // located inside out: not a disturbance
  if (onset) out.push_back(*onset);
  if (rest) out.push_back(*rest);
}

}  // namespace

double smear_midpoint_fraction(double variance_contrast) {
  GYRONOISE_EXPECTS(variance_contrast > 0.0 && std::isfinite(variance_contrast));
  const double r = std::sqrt(variance_contrast);
  return 1.0 / (1.0 + r);  // = (sqrt(c) - 1) / (c - 1), without the 0 / 0 at c = 1
}

void TraceEdgeOptions::validate() const {
  const auto fail = [](const char* key, double v, const char* rule) {
    throw InputError(rule, {.source = "trace edge options", .key = key, .value = text::number(v)});
  };
  if (!(min_duration_s >= 0.0) || !std::isfinite(min_duration_s))
    fail("min_duration_s", min_duration_s, "must be a finite number >= 0 s");
  if (!(hysteresis == 0.0 || (hysteresis > 0.0 && hysteresis < 0.5)))
    fail("hysteresis", hysteresis, "must be 0 (default) or in (0, 0.5)");
  if (!(confidence > 0.0 && confidence < 1.0)) fail("confidence", confidence, "must be in (0, 1)");
  if (!(level_power >= 0.0 && level_power <= 4.0)) fail("level_power", level_power, "must be in [0, 4]");
}

std::vector<DetectedEdge> detect_edges_on_trace(const DavarTrace& trace, const TraceEdgeOptions& options) {
  options.validate();
  check_trace(trace);
  const std::size_t n = trace.time_s.size();
  std::vector<double> x(n);
  for (std::size_t k = 0; k < n; ++k) x[k] = std::log(trace.value[k]);

  EdgeContext context;
  context.trace = &trace;
  context.x = &x;
  context.base = static_level(x);
  context.power = options.level_power;
  context.base.independent = independent_windows(trace, context.base.points);
  // s.4: the scale is estimated from few independent windows: Student's t quantile.
  const boost::math::students_t t_dist(context.base.independent - 1.0);
  context.z = boost::math::quantile(boost::math::complement(t_dist, 0.5 * (1.0 - options.confidence)));
  const double h = options.hysteresis > 0.0 ? options.hysteresis : kDefaultHysteresis;

  std::vector<DetectedEdge> edges;
  const double sd_bound =
      context.base.sd / std::max(0.5, 1.0 - kMadRelativeError / std::sqrt(context.base.independent));
  const double enter = context.base.centre + kEnterZ * sd_bound;
  const double leave = context.base.centre + kLeaveZ * sd_bound;
  const std::vector<Span> stretches = runs_above(x, 0, n - 1, enter, leave);
  for (std::size_t i = 0; i < stretches.size(); ++i) {
    const Span& stretch = stretches[i];
    const std::size_t from = i > 0 ? stretches[i - 1].last + 1 : 0;
    const std::size_t to = i + 1 < stretches.size() ? stretches[i + 1].first - 1 : n - 1;
    const Plateau outer = plateau_of(x, trace, stretch, context.base.sd);
    const double delta = outer.level - context.base.centre;
    if (!(delta > 0.0)) continue;
    const double upper = context.base.centre + (0.5 + h) * delta;
    const double lower = context.base.centre + (0.5 - h) * delta;
    for (const Disturbance& d : disturbances_in(x, stretch, from, to, n, upper, lower)) {
      context.plateau = plateau_of(x, trace, d.extent, context.base.sd);
      if (!(context.plateau.level > context.base.centre)) continue;
      add_disturbance(context, d, options.min_duration_s, edges);
    }
  }
  std::stable_sort(edges.begin(), edges.end(),
                   [](const DetectedEdge& a, const DetectedEdge& b) { return a.time_s < b.time_s; });
  return edges;
}

}  // namespace gyronoise::analysis
