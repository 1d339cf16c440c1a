#pragma once
// Segment costs of the penalised segmentation (docs/changes.md, "Costs"): each a
// Gaussian -2 log-likelihood of one segment with its parameters at their maximum, in
// O(1) from prefix sums. Internal to analysis; tests and the benchmark include it.
//
//  * variance (known mean; the record's mean removed once, as changepoint's cpt.var
//    does when no mean is given): n (log(2 pi S/n) + 1), S = sum of squares.
//  * mean_variance: n (log(2 pi sigma^2) + 1), sigma^2 = (S2 - S1^2/n) / n
//    (changepoint's cpt.meanvar Normal; ruptures' "normal" up to constants).
//  * block variances: the units are blocks of b samples, each block's variance v_j
//    about its own mean, v_j ~ sigma^2 chi^2_{b-1}/(b-1), a Gamma of shape (b-1)/2.
//    Maximised over sigma^2 the Gamma -2 log-likelihood of a segment of m blocks is
//    (b-1) m (log vbar + 1) plus terms of the data alone (the same for every
//    partition, dropped).
// MBIC adds log(n_i) to every segment (changepoint's mbic_* costs).
#include <algorithm>
#include <cmath>
#include <numbers>
#include <span>
#include <vector>

namespace gyronoise::analysis::detail {

/// Prefix sums kept as an unevaluated pair hi + lo (Knuth's two-sum), so that a
/// segment's sum is exact to about one rounding of its own size, not of the record's.
class PrefixSum {
 public:
  PrefixSum() = default;
  template <class Term>
  PrefixSum(long n, const Term& term) : hi_(static_cast<std::size_t>(n + 1)), lo_(hi_.size()) {
    double hi = 0.0, lo = 0.0;
    for (long i = 0; i < n; ++i) {
      const double x = term(i);
      const double s = hi + x;
      const double bp = s - hi;
      lo += (hi - (s - bp)) + (x - bp);
      hi = s;
      hi_[static_cast<std::size_t>(i + 1)] = hi;
      lo_[static_cast<std::size_t>(i + 1)] = lo;
    }
  }
  /// Sum of the terms in [a, b).
  double between(long a, long b) const {
    const auto ua = static_cast<std::size_t>(a), ub = static_cast<std::size_t>(b);
    return (hi_[ub] - hi_[ua]) + (lo_[ub] - lo_[ua]);
  }

 private:
  std::vector<double> hi_, lo_;
};

enum class CostModel { variance, mean_variance, block_variance };

/// The cost of any segment [a, b) of the analysed units in O(1).
class SegmentCosts {
 public:
  /// units: the samples (mean already removed for variance) or the block variances;
  /// dof_per_unit: b - 1 for block variances (ignored otherwise); variance_floor > 0
  /// keeps log() finite on a segment of exact zeros; mbic adds log(n_i).
  SegmentCosts(std::span<const double> units, CostModel model, double dof_per_unit,
               double variance_floor, bool mbic)
      : n_(static_cast<long>(units.size())), model_(model), dof_(dof_per_unit),
        floor_(variance_floor), mbic_(mbic) {
    if (model == CostModel::mean_variance)
      first_ = PrefixSum(n_, [&](long i) { return units[static_cast<std::size_t>(i)]; });
    if (model == CostModel::block_variance) {
      first_ = PrefixSum(n_, [&](long i) { return units[static_cast<std::size_t>(i)]; });
    } else {
      second_ = PrefixSum(n_, [&](long i) {
        const double x = units[static_cast<std::size_t>(i)];
        return x * x;
      });
    }
  }

  long size() const { return n_; }

  /// The segment's variance at its maximum likelihood (floored), in the units' scale:
  /// sigma^2 for the sample costs, the mean block variance for blocks.
  double level(long a, long b) const {
    const double n = static_cast<double>(b - a);
    double v = 0.0;
    switch (model_) {
      case CostModel::variance: v = second_.between(a, b) / n; break;
      case CostModel::mean_variance: {
        const double s1 = first_.between(a, b);
        v = (second_.between(a, b) - s1 * s1 / n) / n;
        break;
      }
      case CostModel::block_variance: v = first_.between(a, b) / n; break;
    }
    return std::max(v, floor_);
  }

  /// -2 log-likelihood of [a, b) at its maximum (plus log(b - a) under MBIC).
  double operator()(long a, long b) const {
    const double n = static_cast<double>(b - a);
    const double v = level(a, b);
    double cost = model_ == CostModel::block_variance
                      ? dof_ * n * (std::log(v) + 1.0)
                      : n * (std::log(2.0 * std::numbers::pi * v) + 1.0);
    if (mbic_) cost += std::log(n);
    return cost;
  }

 private:
  long n_;
  CostModel model_;
  double dof_;
  double floor_;
  bool mbic_;
  PrefixSum first_, second_;
};

}  // namespace gyronoise::analysis::detail
