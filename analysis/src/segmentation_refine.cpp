// The transition model of a change (docs/changes.md, "Ramped edges"): the standard
// deviation is sigma_a before c - w/2, sigma_b after c + w/2 and linear in between, so
// each unit j has expected variance
//   s_j = sa^2 + 2 sa d mean_j(r) + d^2 mean_j(r^2),   d = sb - sa,
// with r the ramp's fraction (0 to 1) averaged over the unit's samples. The -2
// log-likelihood of units with dof k each (Gamma of shape k/2; k = 1 for squared
// samples) is k sum (log s_j + v_j / s_j) up to terms of the data alone.
#include "segmentation_refine.hpp"

#include <algorithm>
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
    prefix_.assign(static_cast<std::size_t>(last - first + 1), 0.0);
    for (long j = first; j < last; ++j)
      prefix_[static_cast<std::size_t>(j - first + 1)] =
          prefix_[static_cast<std::size_t>(j - first)] + units[static_cast<std::size_t>(j)];
  }

  /// -2 log-likelihood of the window's units for midpoint c and width w (samples), the
  /// two levels fitted as the means of the units wholly outside the transition;
  /// +inf when either side has fewer than min_units units.
  double cost(double c, double w) const {
    const double begin = c - 0.5 * w, end = c + 0.5 * w;
    // Units [first_, left) lie wholly before the ramp, [right, last_) wholly after it.
    const long left = std::clamp(static_cast<long>(std::floor((begin + 0.5) / static_cast<double>(s_.block))), first_, last_);
    const long right = std::clamp(static_cast<long>(std::ceil((end + 0.5) / static_cast<double>(s_.block))), first_, last_);
    if (left - first_ < s_.min_units || last_ - right < s_.min_units) return kInfinity;
    const double a = mean(first_, left), b = mean(right, last_);
    if (!(a > 0.0 && b > 0.0)) return kInfinity;
    double total = static_cast<double>(left - first_) * (std::log(a) + 1.0) +
                   static_cast<double>(last_ - right) * (std::log(b) + 1.0);
    const double sa = std::sqrt(a), d = std::sqrt(b) - sa;
    const double inv_block = 1.0 / static_cast<double>(s_.block);
    for (long j = left; j < right; ++j) {
      const UnitSpan span = unit_span(j, s_.block);
      const RampIntegrals hi = ramp_integrals(span.to, begin, w), lo = ramp_integrals(span.from, begin, w);
      const double m1 = (hi.r1 - lo.r1) * inv_block, m2 = (hi.r2 - lo.r2) * inv_block;
      const double var = std::max(sa * sa + 2.0 * sa * d * m1 + d * d * m2, 1e-300);
      total += std::log(var) + units_[static_cast<std::size_t>(j)] / var;
    }
    return s_.dof * total;
  }

 private:
  static constexpr double kInfinity = std::numeric_limits<double>::infinity();
  double mean(long a, long b) const {
    return (prefix_[static_cast<std::size_t>(b - first_)] - prefix_[static_cast<std::size_t>(a - first_)]) /
           static_cast<double>(b - a);
  }
  std::span<const double> units_;
  long first_, last_;
  TransitionSearch s_;
  std::vector<double> prefix_;
};

}  // namespace

TransitionFit fit_transition(std::span<const double> units, long lo, long at, long hi,
                             const TransitionSearch& search) {
  // The window: the neighbouring changes, but no more than three widths of the widest
  // transition on either side (enough units to fix both levels).
  const long reach = static_cast<long>(std::ceil(3.0 * search.max_width / static_cast<double>(search.block))) + search.min_units;
  const long first = std::max(lo, at - reach), last = std::min(hi, at + reach);
  const LocalModel model(units, first, last, search);
  const double origin = static_cast<double>(at * search.block) - 0.5;  // PELT's boundary
  const long steps = static_cast<long>(std::floor(search.max_width / search.step));
  std::vector<double> profile(static_cast<std::size_t>(2 * steps + 1), std::numeric_limits<double>::infinity());
  TransitionFit best{.centre = origin, .width = 0.0, .low = origin, .high = origin};
  double best_cost = std::numeric_limits<double>::infinity();
  for (long i = -steps; i <= steps; ++i) {
    const double c = origin + static_cast<double>(i) * search.step;
    double& p = profile[static_cast<std::size_t>(i + steps)];
    for (long k = 0; k <= steps; ++k) {
      const double w = static_cast<double>(k) * search.step;
      const double v = model.cost(c, w);
      if (v < p) p = v;
      if (v < best_cost) {
        best_cost = v;
        best.centre = c;
        best.width = w;
      }
    }
  }
  if (!std::isfinite(best_cost)) return best;
  double low = best.centre, high = best.centre;
  for (long i = -steps; i <= steps; ++i) {
    if (profile[static_cast<std::size_t>(i + steps)] - best_cost > search.threshold) continue;
    const double c = origin + static_cast<double>(i) * search.step;
    low = std::min(low, c);
    high = std::max(high, c);
  }
  // The grid resolves the midpoint to one step: half a step more on each side.
  best.low = low - 0.5 * search.step;
  best.high = high + 0.5 * search.step;
  return best;
}

}  // namespace gyronoise::analysis::detail
