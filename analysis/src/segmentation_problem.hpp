#pragma once
// A record made ready for the segmentation searches: the analysed units, their cost,
// the penalty and the options in effect (docs/changes.md). segment_record builds one;
// tests and the benchmark build one to run the reference search on the same input.
#include <span>
#include <vector>

#include "gyronoise/analysis/changes.hpp"
#include "segment_cost.hpp"

namespace gyronoise::analysis::detail {

/// Defaults of SegmentationOptions (docs/changes.md, "Defaults").
inline constexpr long kDefaultBlock = 10;       ///< samples per block, cost = variance
inline constexpr long kDefaultMinSegment = 2;   ///< analysed units (changepoint's minseglen)

struct SegmentationProblem {
  long block = 1;        ///< samples per unit
  long min_segment = 2;  ///< in units
  long units = 0;        ///< n of the penalties
  double penalty = 0.0;  ///< beta per change
  double prune_constant = 0.0;
  SegmentCosts cost;
  /// Variance-like value of each unit (block variances, or squared centred samples for
  /// the variance cost): the transition refinement's data; empty for mean_variance.
  std::vector<double> unit_levels;
};

long effective_block(const SegmentationOptions& options);
long effective_min_segment(const SegmentationOptions& options);
/// Parameters a change adds for the cost (changepoint's diffparam).
int parameters_per_change(SegmentCost cost);
/// The penalty per change for n units: BIC (p + 1) log n, MBIC (p + 2) log n.
double penalty_per_change(const SegmentationOptions& options, long n_units);

/// Validates the options and the record (finite, not constant, long enough) and builds
/// the units. Throws InputError.
SegmentationProblem prepare_segmentation(std::span<const double> y,
                                         const SegmentationOptions& options);

/// The threshold of the change's likelihood-ratio interval at `confidence`:
/// -2 log(1 - sqrt(confidence)) (docs/changes.md, "Intervals").
double interval_threshold(double confidence);
/// The threshold of the transition midpoint's profile interval (docs/changes.md,
/// "Ramped edges").
double transition_threshold(double confidence);

}  // namespace gyronoise::analysis::detail
