#pragma once
// Local refinement of a change found by the segmentation: two noise levels joined by a
// transition of unknown width w >= 0, linear in the standard deviation; the edge is the
// transition's midpoint and its interval comes from the profile likelihood over the
// midpoint with the width profiled out (docs/changes.md, "Ramped edges").
#include <span>

namespace gyronoise::analysis::detail {

struct TransitionSearch {
  long block = 1;          ///< samples per analysed unit
  double dof = 1.0;        ///< degrees of freedom per unit (b - 1 for block variances, 1 for samples)
  long min_units = 2;      ///< units each level needs outside the transition
  double max_width = 0.0;  ///< largest transition tried, in samples
  double step = 1.0;       ///< grid step of the midpoint and the width, in samples
  double threshold = 0.0;  ///< -2 log-likelihood-ratio cut of the interval
};

struct TransitionFit {
  double centre = 0.0;  ///< the transition's midpoint, in samples from the record's start
  double width = 0.0;   ///< its fitted width, in samples
  double low = 0.0;     ///< the interval of the midpoint, in samples
  double high = 0.0;
};

/// units: variance-like values (block variances, or squared centred samples), each with
/// expectation the model's variance averaged over its samples. Fits the change between
/// units [lo, at) and [at, hi) with midpoints within max_width of sample at * block.
/// The grid is searched with exact lower bounds that skip the (midpoint, width)
/// points which can change neither the optimum nor any midpoint's side of the interval
/// cut (docs/changes.md, "Ramped edges", "The search's bound"): the result is
/// fit_transition_reference's, bit for bit.
TransitionFit fit_transition(std::span<const double> units, long lo, long at, long hi,
                             const TransitionSearch& search);

/// Every point of the grid evaluated (the plain search; the tests' and the benchmark's
/// reference).
TransitionFit fit_transition_reference(std::span<const double> units, long lo, long at, long hi,
                                       const TransitionSearch& search);

/// How many grid points fit_transition evaluated in full and skipped by the bound, over
/// every call of the process so far (the benchmark prints them).
struct TransitionSearchStats {
  long evaluated = 0;
  long skipped = 0;
};
TransitionSearchStats transition_search_stats();

}  // namespace gyronoise::analysis::detail
