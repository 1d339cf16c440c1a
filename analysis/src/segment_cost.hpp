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
// MBIC adds log(n_i) to every segment (changepoint's mbic_* costs). The sample costs
// keep the constant n log(2 pi) so that they equal changepoint's -2 log-likelihood.
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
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
  const double* hi() const { return hi_.data(); }
  const double* lo() const { return lo_.data(); }
  /// Sum of the terms in [a, b).
  double between(long a, long b) const {
    const auto ua = static_cast<std::size_t>(a), ub = static_cast<std::size_t>(b);
    return (hi_[ub] - hi_[ua]) + (lo_[ub] - lo_[ua]);
  }

 private:
  std::vector<double> hi_, lo_;
};

enum class CostModel { variance, mean_variance, block_variance };

/// log(x) for a normal double x > 0, written so that a loop of it vectorises: x =
/// 2^e m with m in [sqrt(2)/2, sqrt(2)), log m = 2 atanh(f), f = (m - 1)/(m + 1),
/// |f| <= 0.1716, by its series to f^23 (the next term < 1e-18), and e log 2 with log 2
/// split in two. Within a few ulps of std::log; the scalar and the vector kernels share
/// it, so that PELT, optimal partitioning and the intervals see the same costs to the bit.
[[gnu::always_inline]] inline double series_log(double x) {
  const auto bits = std::bit_cast<std::uint64_t>(x);
  const std::uint64_t mantissa = bits & 0x000fffffffffffffULL;
  // high = 1 when the mantissa exceeds sqrt(2)'s (0x3ff6a09e667f3bcd): integer only,
  // no branch and no select of floating-point values, so the loop vectorises.
  const std::uint64_t high = (0x6a09e667f3bcdULL - mantissa) >> 63;
  const double m = std::bit_cast<double>(mantissa | ((1023ULL - high) << 52));
  // The exponent (+ high) as a double without an int64 conversion (the 2^52 trick).
  const double e = std::bit_cast<double>(((bits >> 52) + high) | 0x4330000000000000ULL) -
                   (4503599627370496.0 + 1023.0);
  const double f = (m - 1.0) / (m + 1.0);
  const double s = f * f;
  double p = 1.0 / 23.0;
  p = p * s + 1.0 / 21.0;
  p = p * s + 1.0 / 19.0;
  p = p * s + 1.0 / 17.0;
  p = p * s + 1.0 / 15.0;
  p = p * s + 1.0 / 13.0;
  p = p * s + 1.0 / 11.0;
  p = p * s + 1.0 / 9.0;
  p = p * s + 1.0 / 7.0;
  p = p * s + 1.0 / 5.0;
  p = p * s + 1.0 / 3.0;
  p = p * s + 1.0;
  constexpr double ln2_hi = 6.93147180369123816490e-01;  // 0x3fe62e42fee00000
  constexpr double ln2_lo = 1.90821492927058770002e-10;
  return e * ln2_hi + (e * ln2_lo + 2.0 * f * p);
}

/// The constants of one cost: -2 log L = a n (log v + b) [+ log n under MBIC].
struct CostShape {
  CostModel model = CostModel::variance;
  double a = 1.0;
  double b = 1.0;
  double floor = 0.0;  ///< smallest variance (keeps log() finite on exact zeros)
  bool mbic = false;
};

/// The segment's variance at its maximum likelihood (floored): sigma^2 for the sample
/// costs, the mean block variance for blocks. s1, s2: the segment's sums of x and x^2.
[[gnu::always_inline]] inline double segment_level(const CostShape& k, double n, double s1,
                                                   double s2) {
  double v = 0.0;
  if (k.model == CostModel::variance) v = s2 / n;
  if (k.model == CostModel::mean_variance) v = (s2 - s1 * s1 / n) / n;
  if (k.model == CostModel::block_variance) v = s1 / n;
  return std::max(v, k.floor);
}

[[gnu::always_inline]] inline double segment_value(const CostShape& k, double n, double s1,
                                                   double s2) {
  const double cost = k.a * n * (series_log(segment_level(k, n, s1, s2)) + k.b);
  return k.mbic ? cost + series_log(n) : cost;
}

/// The sums of x and x^2 of every prefix.
struct PrefixArrays {
  const double *hi1, *lo1, *hi2, *lo2;
};

/// PELT's candidates as contiguous columns (start, F(start), the prefix sums at the
/// start), appended and compacted as the search goes: the kernel then reads contiguous
/// memory (GCC's generic tuning emits no gathers).
struct CandidateColumns {
  std::vector<double> s, base, hi1, lo1, hi2, lo2;
  std::size_t size() const { return s.size(); }
  void push(const PrefixArrays& p, long start, double f) {
    const auto j = static_cast<std::size_t>(start);
    s.push_back(static_cast<double>(start));
    base.push_back(f);
    hi1.push_back(p.hi1[j]);
    lo1.push_back(p.lo1[j]);
    hi2.push_back(p.hi2[j]);
    lo2.push_back(p.lo2[j]);
  }
  /// Keeps the entries whose flag is set, in order.
  void compact(const std::vector<char>& keep) {
    for (auto* v : {&s, &base, &hi1, &lo1, &hi2, &lo2}) {
      std::size_t kept = 0;
      for (std::size_t i = 0; i < v->size(); ++i)
        if (keep[i]) (*v)[kept++] = (*v)[i];
      v->resize(kept);
    }
  }
};

/// out[k] = base[k] + C(s[k], t) for every candidate: PELT's inner loop, vectorised
/// (SIMD clones), each value bit-identical to F(s) + cost(s, t).
void segment_values_batch(const CostShape& shape, const PrefixArrays& sums,
                          const CandidateColumns& candidates, long t, double* out);

/// The cost of any segment [a, b) of the analysed units in O(1).
class SegmentCosts {
 public:
  /// units: the samples (mean already removed for variance) or the block variances;
  /// dof_per_unit: b - 1 for block variances (ignored otherwise); variance_floor > 0
  /// keeps log() finite on a segment of exact zeros; mbic adds log(n_i).
  SegmentCosts(std::span<const double> units, CostModel model, double dof_per_unit,
               double variance_floor, bool mbic)
      : n_(static_cast<long>(units.size())) {
    shape_.model = model;
    shape_.floor = variance_floor;
    shape_.mbic = mbic;
    if (model == CostModel::block_variance) {
      shape_.a = dof_per_unit;
      shape_.b = 1.0;
    } else {
      shape_.a = 1.0;
      shape_.b = 1.0 + std::log(2.0 * std::numbers::pi);
    }
    const auto x = [&](long i) { return units[static_cast<std::size_t>(i)]; };
    first_ = PrefixSum(n_, x);
    second_ = PrefixSum(n_, [&](long i) { return x(i) * x(i); });
  }

  long size() const { return n_; }
  const CostShape& shape() const { return shape_; }
  PrefixArrays arrays() const {
    return {first_.hi(), first_.lo(), second_.hi(), second_.lo()};
  }

  double level(long a, long b) const {
    return segment_level(shape_, static_cast<double>(b - a), first_.between(a, b),
                         second_.between(a, b));
  }

  /// -2 log-likelihood of [a, b) at its maximum (plus log(b - a) under MBIC).
  double operator()(long a, long b) const {
    return segment_value(shape_, static_cast<double>(b) - static_cast<double>(a),
                         first_.between(a, b), second_.between(a, b));
  }

  /// -2 log-likelihood of [a, b) at its maximum without MBIC's log(b - a): the part of
  /// the cost that is superadditive, C0(a, b) >= C0(a, u) + C0(u, b) for a < u < b (one
  /// variance fitted to the union is no better than two), which PELT's parked bound uses
  /// (segmentation_search.hpp).
  double unpenalised(long a, long b) const {
    CostShape k = shape_;
    k.mbic = false;
    return segment_value(k, static_cast<double>(b) - static_cast<double>(a),
                         first_.between(a, b), second_.between(a, b));
  }

  /// The vector kernel's candidate set (segmentation_search.hpp uses it when a cost
  /// has one): add(s, F(s)), values(t, out) = F(s) + cost(s, t) for each.
  class Candidates {
   public:
    explicit Candidates(const SegmentCosts& c) : costs_(&c) {}
    std::size_t size() const { return columns_.size(); }
    void add(long s, double f) { columns_.push(costs_->arrays(), s, f); }
    void compact(const std::vector<char>& keep) { columns_.compact(keep); }
    void values(long t, std::vector<double>& out) const {
      out.resize(columns_.size());
      segment_values_batch(costs_->shape_, costs_->arrays(), columns_, t, out.data());
    }

   private:
    const SegmentCosts* costs_;
    CandidateColumns columns_;
  };

 private:
  long n_;
  CostShape shape_;
  PrefixSum first_, second_;
};

}  // namespace gyronoise::analysis::detail
