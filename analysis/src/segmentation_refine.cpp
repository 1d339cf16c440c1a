// The transition model of a change (docs/changes.md, "Ramped edges"): the standard
// deviation is sigma_a before c - w/2, sigma_b after c + w/2 and linear in between, so
// each unit j has expected variance
//   s_j = sa^2 + 2 sa d mean_j(r) + d^2 mean_j(r^2),   d = sb - sa,
// with r the ramp's fraction (0 to 1) averaged over the unit's samples. The -2
// log-likelihood of units with dof k each (Gamma of shape k/2; k = 1 for squared
// samples) is k sum (log s_j + v_j / s_j) up to terms of the data alone.
#include "segmentation_refine.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <vector>

namespace gyronoise::analysis::detail {

namespace {

/// Integrals from -inf to x of the ramp fraction r and of r^2, for a ramp starting at
/// `begin` of width w (a step at begin when w = 0).
struct RampIntegrals {
  double r1 = 0.0, r2 = 0.0;
};

RampIntegrals ramp_integrals(double x, double begin, double w) {
  const double u = x - begin;
  if (u <= 0.0) return {};
  if (u >= w) return {0.5 * w + (u - w), w / 3.0 + (u - w)};
  const double f = u / w;
  return {0.5 * w * f * f, w * f * f * f / 3.0};
}

/// The ramp's fraction r at position x (0 before begin, 1 after begin + w; a step at
/// begin when w = 0).
double ramp_fraction(double x, double begin, double w) {
  if (w <= 0.0) return x > begin ? 1.0 : 0.0;
  return std::clamp((x - begin) / w, 0.0, 1.0);
}

/// Sample n stands for positions [n - 1/2, n + 1/2): unit j covers [j b - 1/2, (j+1) b - 1/2).
struct UnitSpan {
  double from, to;
};
UnitSpan unit_span(long j, long block) {
  return {static_cast<double>(j * block) - 0.5, static_cast<double>((j + 1) * block) - 0.5};
}

class LocalModel {
 public:
  LocalModel(std::span<const double> units, long first, long last, const TransitionSearch& s)
      : units_(units), first_(first), last_(last), s_(s) {
    const auto size = static_cast<std::size_t>(last - first + 1);
    prefix_.assign(size, 0.0);
    log_prefix_.assign(size, 0.0);
    abs_log_prefix_.assign(size, 0.0);
    for (long j = first; j < last; ++j) {
      const auto i = static_cast<std::size_t>(j - first);
      const double v = units[static_cast<std::size_t>(j)];
      prefix_[i + 1] = prefix_[i] + v;
      // An exact zero has no finite bound: the search then evaluates every point.
      bounded_ = bounded_ && v > 0.0;
      const double log_v = bounded_ ? std::log(v) : 0.0;
      log_prefix_[i + 1] = log_prefix_[i] + log_v;
      abs_log_prefix_[i + 1] = abs_log_prefix_[i] + std::abs(log_v);
    }
  }

  /// -2 log-likelihood of the window's units for midpoint c and width w (samples), the
  /// two levels fitted as the means of the units wholly outside the transition;
  /// +inf when either side has fewer than min_units units.
  double cost(double c, double w) const { return cost_below(c, w, kInfinity, nullptr); }

  /// cost(c, w), or +inf without the ramp's sum when a lower bound of it already exceeds
  /// `bound` (then *skipped is set). The bound: each unit of the ramp adds
  /// log s_j + v_j / s_j >= log v_j + 1 (the minimum over s_j, at s_j = v_j), so
  ///   cost >= k [outside terms + sum over the ramp's units of (log v_j + 1)],
  /// an O(1) sum from prefix sums of log v_j. It is taken `margin` lower than computed,
  /// 1e-9 of the magnitudes summed, far above the rounding of either sum, so that a
  /// point is skipped only when its computed cost is surely above `bound` as well.
  double cost_below(double c, double w, double bound, bool* skipped) const {
    const double begin = c - 0.5 * w, end = c + 0.5 * w;
    // Units [first_, left) lie wholly before the ramp, [right, last_) wholly after it.
    const long left = std::clamp(static_cast<long>(std::floor((begin + 0.5) / static_cast<double>(s_.block))), first_, last_);
    const long right = std::clamp(static_cast<long>(std::ceil((end + 0.5) / static_cast<double>(s_.block))), first_, last_);
    if (left - first_ < s_.min_units || last_ - right < s_.min_units) return kInfinity;
    const double a = mean(first_, left), b = mean(right, last_);
    if (!(a > 0.0 && b > 0.0)) return kInfinity;
    const double outside = static_cast<double>(left - first_) * (std::log(a) + 1.0) +
                           static_cast<double>(last_ - right) * (std::log(b) + 1.0);
    if (bounded_ && bound < kInfinity) {
      const double ramp_floor = between(log_prefix_, left, right) + static_cast<double>(right - left);
      const double magnitude = std::abs(outside) + between(abs_log_prefix_, left, right) + static_cast<double>(right - left);
      if (s_.dof * (outside + ramp_floor - 1e-9 * magnitude) > bound ||
          grouped_floor_above(outside, left, right, begin, w, a, b, bound)) {
        *skipped = true;
        return kInfinity;
      }
    }
    return s_.dof * ramp_sum(outside, left, right, begin, w, a, b);
  }

 private:
  static constexpr double kInfinity = std::numeric_limits<double>::infinity();
  static constexpr long kGroupUnits = 2;

  /// The second bound, from the model's own levels: over a group of consecutive units
  /// the model's standard deviation runs monotonically from its value at the group's
  /// first edge to its value at the last, so every s_j of the group lies in [m, M] (the
  /// two squared) and log s_j + v_j / s_j >= log m + v_j / M: the group adds at least
  /// G log m + V / M (V the sum of its v_j, from the prefix sums). One logarithm per
  /// kGroupUnits units; loose only by the spread of the levels within a group, so it
  /// also skips wide ramps whose levels misfit the units.
  bool grouped_floor_above(double outside, long left, long right, double begin, double w, double a, double b,
                           double bound) const {
    const double sa = std::sqrt(a), d = std::sqrt(b) - sa;
    double floor = outside, magnitude = std::abs(outside);
    for (long g0 = left; g0 < right; g0 += kGroupUnits) {
      const long g1 = std::min(right, g0 + kGroupUnits);
      const double first = sa + d * ramp_fraction(unit_span(g0, s_.block).from, begin, w);
      const double last = sa + d * ramp_fraction(unit_span(g1 - 1, s_.block).to, begin, w);
      const double lo = std::min(first, last), hi = std::max(first, last);
      const double term = static_cast<double>(g1 - g0) * std::log(lo * lo) + between(prefix_, g0, g1) / (hi * hi);
      floor += term;
      magnitude += std::abs(term);
    }
    return s_.dof * (floor - 1e-9 * magnitude) > bound;
  }

  /// `total` plus, unit by unit, log s_j + v_j / s_j over units [left, right). A unit's
  /// lower edge is the upper edge of the unit before (the same double), so each edge's
  /// ramp integrals are computed once; the sum is the same as with both per unit.
  double ramp_sum(double total, long left, long right, double begin, double w, double a, double b) const {
    const double sa = std::sqrt(a), d = std::sqrt(b) - sa;
    const double inv_block = 1.0 / static_cast<double>(s_.block);
    RampIntegrals lo = ramp_integrals(unit_span(left, s_.block).from, begin, w);
    for (long j = left; j < right; ++j) {
      const RampIntegrals hi = ramp_integrals(unit_span(j, s_.block).to, begin, w);
      const double m1 = (hi.r1 - lo.r1) * inv_block, m2 = (hi.r2 - lo.r2) * inv_block;
      const double var = std::max(sa * sa + 2.0 * sa * d * m1 + d * d * m2, 1e-300);
      total += std::log(var) + units_[static_cast<std::size_t>(j)] / var;
      lo = hi;
    }
    return total;
  }

  double between(const std::vector<double>& prefix, long a, long b) const {
    return prefix[static_cast<std::size_t>(b - first_)] - prefix[static_cast<std::size_t>(a - first_)];
  }
  double mean(long a, long b) const { return between(prefix_, a, b) / static_cast<double>(b - a); }

  std::span<const double> units_;
  long first_, last_;
  TransitionSearch s_;
  std::vector<double> prefix_;
  std::vector<double> log_prefix_, abs_log_prefix_;  ///< prefix sums of log v_j and of |log v_j|
  bool bounded_ = true;                              ///< every unit > 0
};

/// The grid of midpoints c = origin + i step (|i| <= steps) and widths w = k step
/// (0 <= k <= steps) around PELT's boundary, and the window's model.
struct Grid {
  Grid(std::span<const double> units, long lo, long at, long hi, const TransitionSearch& search)
      : model(units, window_first(lo, at, search), window_last(at, hi, search), search),
        origin(static_cast<double>(at * search.block) - 0.5),  // PELT's boundary
        steps(static_cast<long>(std::floor(search.max_width / search.step))),
        step(search.step) {}
  // The window: the neighbouring changes, but no more than three widths of the widest
  // transition on either side (enough units to fix both levels).
  static long reach(const TransitionSearch& s) {
    return static_cast<long>(std::ceil(3.0 * s.max_width / static_cast<double>(s.block))) + s.min_units;
  }
  static long window_first(long lo, long at, const TransitionSearch& s) { return std::max(lo, at - reach(s)); }
  static long window_last(long at, long hi, const TransitionSearch& s) { return std::min(hi, at + reach(s)); }
  double centre(long i) const { return origin + static_cast<double>(i) * step; }
  double width(long k) const { return static_cast<double>(k) * step; }

  LocalModel model;
  double origin;
  long steps;
  double step;
};

/// The fit from the profile over the midpoints (min over w of the cost at each c) and
/// the best point: the interval is the set of c within `threshold` of the best, widened
/// by half a grid step on each side (the grid resolves the midpoint to one step).
TransitionFit fit_from_profile(const Grid& g, std::span<const double> profile, TransitionFit best, double best_cost,
                               double threshold) {
  if (!std::isfinite(best_cost)) return best;
  double low = best.centre, high = best.centre;
  for (long i = -g.steps; i <= g.steps; ++i) {
    if (profile[static_cast<std::size_t>(i + g.steps)] - best_cost > threshold) continue;
    const double c = g.centre(i);
    low = std::min(low, c);
    high = std::max(high, c);
  }
  best.low = low - 0.5 * g.step;
  best.high = high + 0.5 * g.step;
  return best;
}

std::atomic<long> g_evaluated{0}, g_skipped{0};

}  // namespace

TransitionFit fit_transition_reference(std::span<const double> units, long lo, long at, long hi,
                                       const TransitionSearch& search) {
  const Grid g(units, lo, at, hi, search);
  std::vector<double> profile(static_cast<std::size_t>(2 * g.steps + 1), std::numeric_limits<double>::infinity());
  TransitionFit best{.centre = g.origin, .width = 0.0, .low = g.origin, .high = g.origin};
  double best_cost = std::numeric_limits<double>::infinity();
  for (long i = -g.steps; i <= g.steps; ++i) {
    double& p = profile[static_cast<std::size_t>(i + g.steps)];
    for (long k = 0; k <= g.steps; ++k) {
      const double v = g.model.cost(g.centre(i), g.width(k));
      if (v < p) p = v;
      if (v < best_cost) {
        best_cost = v;
        best.centre = g.centre(i);
        best.width = g.width(k);
      }
    }
  }
  return fit_from_profile(g, profile, best, best_cost, search.threshold);
}

// The same optimum and profile cut as the reference with most of the grid skipped
// (docs/changes.md, "The search's bound"). A point is skipped when its cost's lower bound
// exceeds min(profile(c) so far, best so far + threshold): then it can lower neither its
// midpoint's profile (already below it) nor the best (profile(c) >= best), and where it
// would have been its midpoint's minimum, that minimum lies above best + threshold
// either way, so the midpoint stays outside the interval. The columns go outwards from
// c = origin (PELT's boundary, near the optimum) to make the bound tight early; the best
// is the reference's first minimum in (i, k) order, so ties are broken by that order.
TransitionFit fit_transition(std::span<const double> units, long lo, long at, long hi,
                             const TransitionSearch& search) {
  const Grid g(units, lo, at, hi, search);
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> profile(static_cast<std::size_t>(2 * g.steps + 1), inf);
  TransitionFit best{.centre = g.origin, .width = 0.0, .low = g.origin, .high = g.origin};
  double best_cost = inf;
  long best_i = 0, best_k = 0;
  long evaluated = 0, skipped = 0;
  const auto column = [&](long i) {
    double& p = profile[static_cast<std::size_t>(i + g.steps)];
    for (long k = 0; k <= g.steps; ++k) {
      bool skip = false;
      const double v = g.model.cost_below(g.centre(i), g.width(k), std::min(p, best_cost + search.threshold), &skip);
      ++(skip ? skipped : evaluated);
      if (v < p) p = v;
      const bool earlier = i < best_i || (i == best_i && k < best_k);
      if (v < best_cost || (v == best_cost && std::isfinite(v) && earlier)) {
        best_cost = v;
        best_i = i;
        best_k = k;
      }
    }
  };
  for (long r = 0; r <= g.steps; ++r) {  // outwards from PELT's boundary
    column(r);
    if (r > 0) column(-r);
  }
  if (std::isfinite(best_cost)) {
    best.centre = g.centre(best_i);
    best.width = g.width(best_k);
  }
  g_evaluated.fetch_add(evaluated, std::memory_order_relaxed);
  g_skipped.fetch_add(skipped, std::memory_order_relaxed);
  return fit_from_profile(g, profile, best, best_cost, search.threshold);
}

TransitionSearchStats transition_search_stats() {
  return {.evaluated = g_evaluated.load(std::memory_order_relaxed), .skipped = g_skipped.load(std::memory_order_relaxed)};
}

}  // namespace gyronoise::analysis::detail
