// PELT's parked candidates (analysis/src/segmentation_search.hpp, docs/changes.md
// "Parked candidates"): the inequalities the parked bound rests on hold on random
// segments, and PELT with parking equals optimal partitioning on long records whose
// stationary stretches make it park and wake many candidates (the counters prove that
// the path was taken, so the comparison is not vacuous).
#include <gtest/gtest.h>

#include <boost/random/mersenne_twister.hpp>
#include <boost/random/normal_distribution.hpp>
#include <boost/random/uniform_int_distribution.hpp>
#include <cmath>
#include <vector>

#include "gyronoise/analysis/changes.hpp"
#include "segmentation_problem.hpp"
#include "segmentation_search.hpp"

namespace gyronoise::analysis {
namespace {

/// n samples: stretches of 100-1500 samples, each with its own standard deviation
/// (0.7-1.4, weak contrasts so that some changes are found and some not) and mean.
std::vector<double> stretches(boost::random::mt19937& rng, long n) {
  boost::random::normal_distribution<double> normal;
  boost::random::uniform_int_distribution<long> length(100, 1500);
  boost::random::uniform_int_distribution<int> level(0, 7);
  std::vector<double> y;
  while (static_cast<long>(y.size()) < n) {
    const double sd = 0.7 + 0.1 * level(rng), mean = 0.2 * (level(rng) - 3.5);
    for (long i = length(rng); i > 0 && static_cast<long>(y.size()) < n; --i)
      y.push_back(mean + sd * normal(rng));
  }
  return y;
}

SegmentationOptions options(SegmentCost cost, long block, long min_segment, PenaltyKind penalty,
                            double value = 0.0) {
  SegmentationOptions o;
  o.cost = cost;
  o.block = block;
  o.min_segment = min_segment;
  o.penalty = penalty;
  o.penalty_value = value;
  return o;
}

// C(s, T) >= C(s, u) + C0(u, T) and C0(a, T) >= C0(a, u) + C0(u, T) for a < u < T, on
// every cost model and MBIC (C0 = the cost without log(n_i)): the bound of a parked
// candidate and the move of its anchor. 2000 random triples per model; a rounding
// margin of 1e-9 relative to the costs' size.
TEST(SegmentationParking, BoundInequalitiesHold) {
  boost::random::mt19937 rng(311);
  const auto y = stretches(rng, 4000);
  for (const auto& o : {options(SegmentCost::variance, 1, 2, PenaltyKind::mbic),
                        options(SegmentCost::variance, 10, 2, PenaltyKind::mbic),
                        options(SegmentCost::mean_variance, 1, 2, PenaltyKind::mbic)}) {
    const auto p = detail::prepare_segmentation(y, o);
    boost::random::uniform_int_distribution<long> pick(0, p.units);
    for (int k = 0; k < 2000; ++k) {
      long a = pick(rng), u = pick(rng), t = pick(rng);
      if (a > u) std::swap(a, u);
      if (u > t) std::swap(u, t);
      if (a > u) std::swap(a, u);
      if (u - a < 2 || t - u < 2) continue;  // the mean-variance cost needs 2 units
      const double margin = 1e-9 * (std::abs(p.cost(a, t)) + 1.0);
      EXPECT_GE(p.cost(a, t), p.cost(a, u) + p.cost.unpenalised(u, t) - margin) << a << " " << u << " " << t;
      EXPECT_GE(p.cost.unpenalised(a, t),
                p.cost.unpenalised(a, u) + p.cost.unpenalised(u, t) - margin);
    }
  }
}

// PELT (pruning + parking) against optimal partitioning on 2000-unit records: the same
// change points and cost, over 4 records x 9 configurations (costs, blocks, minimum
// segments, penalties down to a manual 2, which makes the parked bounds tight and the
// wakes frequent).
TEST(SegmentationParking, PeltWithParkingEqualsOptimalPartitioning) {
  boost::random::mt19937 rng(20261222);
  long parked = 0, unparked = 0, with_changes = 0, compared = 0;
  for (int trial = 0; trial < 4; ++trial) {
    const auto y = stretches(rng, 20000);
    for (const auto& o : {options(SegmentCost::variance, 10, 2, PenaltyKind::mbic),
                          options(SegmentCost::variance, 10, 5, PenaltyKind::bic),
                          options(SegmentCost::variance, 10, 1, PenaltyKind::manual, 2.0),
                          options(SegmentCost::variance, 10, 2, PenaltyKind::manual, 8.0),
                          options(SegmentCost::variance, 1, 2, PenaltyKind::mbic),
                          options(SegmentCost::mean_variance, 1, 2, PenaltyKind::mbic),
                          options(SegmentCost::mean_variance, 1, 3, PenaltyKind::manual, 3.0),
                          options(SegmentCost::variance, 20, 2, PenaltyKind::mbic),
                          options(SegmentCost::variance, 20, 3, PenaltyKind::manual, 1.0)}) {
      // Samples runs are cut to 2000 so that every record has 2000 units or fewer.
      const std::vector<double> x(y.begin(), y.begin() + (o.block == 1 ? 2000 : 20000));
      const auto p = detail::prepare_segmentation(x, o);
      detail::PeltStats stats;
      const auto fast = detail::pelt(p.cost, p.units, p.min_segment, p.penalty, p.prune_constant, &stats);
      const auto op = detail::optimal_partitioning(p.cost, p.units, p.min_segment, p.penalty);
      ASSERT_EQ(fast.changes, op.changes) << "trial " << trial << " block " << o.block
                                          << " min_segment " << o.min_segment;
      ASSERT_NEAR(fast.cost, op.cost, 1e-9 * std::abs(op.cost));
      parked += stats.parked;
      unparked += stats.unparked;
      with_changes += op.changes.empty() ? 0 : 1;
      ++compared;
    }
  }
  EXPECT_GT(with_changes, compared / 2);
  EXPECT_GT(parked, 1000);   // the parked path was taken ...
  EXPECT_GT(unparked, 100);  // ... and candidates were woken again
}

}  // namespace
}  // namespace gyronoise::analysis
