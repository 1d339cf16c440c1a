#pragma once
// Running sums over a window that slides and changes length (PID-DAVAR's indices,
// docs/pid-davar.md "Running sums"). Each sum is compensated (Sum2: as if accumulated in
// twice the working precision), so a term added and later subtracted cancels to within
// eps^2-sized residues instead of leaving eps of the sum behind at every step. The worst-case
// bound after n additions is eps |S| + (n eps)^2 sum |x|: for the 2 * 10^7 additions of a
// 10^7-sample record and a window of 3001 samples, about 3e-14 of the window's sum (measured
// on the indices, conversion included: 2e-13 for the kurtosis, 6e-15 for the noise ratio,
// tests/analysis/test_davar_adaptive.cpp). The power sums are taken about a
// centre close to the window's mean (recentred by the caller when the mean drifts), which
// keeps the conversion to central moments free of cancellation.
#include <array>
#include <span>

#include "double_double.hpp"

namespace gyronoise::analysis::detail {

// CompensatedSum (double_double.hpp): Sum2, whose value().hi is the rounded sum.

/// Sums of (y[i] - centre)^p, p = 1 .. order, over the samples i in [begin, end).
class WindowMoments {
 public:
  /// order 2 (mean, variance) or 4 (and kurtosis).
  WindowMoments(std::span<const double> y, int order);
  /// The window becomes [begin, end): the samples entering are added and those leaving
  /// subtracted, or the window is summed afresh when that is shorter.
  void move_to(long begin, long end);
  /// Sums the current window afresh about `centre`.
  void recentre(double centre);
  long count() const { return end_ - begin_; }
  double centre() const { return centre_; }
  /// Mean of the window minus the centre.
  double mean_offset() const;
  /// Central moment of order 2 or 4 (population: divided by the count).
  double central_moment(int p) const;

 private:
  void add_range(long begin, long end, double sign);
  template <int Order>
  void add_terms(long begin, long end, double sign);
  std::span<const double> y_;
  int order_;
  double centre_ = 0.0;
  long begin_ = 0;
  long end_ = 0;
  /// The four power sums, compensated as CompensatedSum is, laid out as arrays so that
  /// the four independent updates of one sample can share vector instructions.
  std::array<double, 4> sum_{};
  std::array<double, 4> compensation_{};
  double total(int p) const { return sum_[static_cast<std::size_t>(p)] + compensation_[static_cast<std::size_t>(p)]; }
};

/// Sum of (y[i + 1] - y[i])^2 over the differences inside the window [begin, end):
/// i in [begin, end - 1). Bias-free by construction, so no centre is needed.
class WindowDifferenceSquares {
 public:
  explicit WindowDifferenceSquares(std::span<const double> y) : y_(y) {}
  void move_to(long begin, long end);
  long count() const { return end_ - begin_; }  ///< number of differences
  double sum() const { return sum_.value().hi; }

 private:
  void add_range(long begin, long end, double sign);
  std::span<const double> y_;
  long begin_ = 0;  ///< in difference indices
  long end_ = 0;
  CompensatedSum sum_{};
};

}  // namespace gyronoise::analysis::detail
