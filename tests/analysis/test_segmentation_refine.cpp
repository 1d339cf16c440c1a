// The ramp refinement's search (analysis/src/segmentation_refine.hpp): the bounded grid
// search gives the plain search's fit bit for bit (midpoint, width and interval) on
// windows of every kind the segmentation hands it: block variances (dof 9) and squared
// samples (dof 1), weak and strong changes, rises and falls, abrupt and ramped, exact
// zeros (where the bound is off), neighbouring changes near and far. And the bound does
// skip much of the grid, which is the point of it (docs/changes.md, "The search's bound").
#include <gtest/gtest.h>

#include <boost/random/chi_squared_distribution.hpp>
#include <boost/random/mersenne_twister.hpp>
#include <boost/random/uniform_real_distribution.hpp>
#include <cmath>
#include <vector>

#include "segmentation_refine.hpp"

namespace {

namespace gd = gyronoise::analysis::detail;

struct Case {
  long block;      ///< samples per unit
  double ratio;    ///< variance after / before
  double ramp;     ///< the true transition's width, samples
  long units;      ///< units in the window
};

/// Units of a change at the middle of the window: each unit's variance-like value is
/// its level (the standard deviation linear over the ramp, averaged per unit) times a
/// chi-square of dof degrees of freedom over dof.
std::vector<double> units_of(const Case& c, boost::random::mt19937& gen) {
  const double dof = c.block > 1 ? static_cast<double>(c.block - 1) : 1.0;
  boost::random::chi_squared_distribution<double> chi2(dof);
  const double centre = 0.5 * static_cast<double>(c.units * c.block);
  std::vector<double> v(static_cast<std::size_t>(c.units));
  for (long j = 0; j < c.units; ++j) {
    double level = 0.0;
    for (long s = 0; s < c.block; ++s) {
      const double x = static_cast<double>(j * c.block + s);
      const double r = c.ramp > 0 ? std::clamp((x - centre) / c.ramp + 0.5, 0.0, 1.0) : (x >= centre ? 1.0 : 0.0);
      const double sd = 1.0 + (std::sqrt(c.ratio) - 1.0) * r;
      level += sd * sd / static_cast<double>(c.block);
    }
    v[static_cast<std::size_t>(j)] = level * chi2(gen) / dof;
  }
  return v;
}

gd::TransitionSearch search_for(long block, double max_width) {
  return {.block = block,
          .dof = block > 1 ? static_cast<double>(block - 1) : 1.0,
          .min_units = 2,
          .max_width = max_width,
          .step = std::max(1.0, std::round(max_width / 60.0)),
          .threshold = -2.0 * std::log1p(-0.95)};
}

void expect_same(const gd::TransitionFit& fast, const gd::TransitionFit& plain) {
  EXPECT_EQ(fast.centre, plain.centre);
  EXPECT_EQ(fast.width, plain.width);
  EXPECT_EQ(fast.low, plain.low);
  EXPECT_EQ(fast.high, plain.high);
}

TEST(RefineTransition, BoundedSearchEqualsThePlainSearch) {
  boost::random::mt19937 gen(20261222u);
  boost::random::uniform_real_distribution<double> jitter(-1.0, 1.0);
  const gd::TransitionSearchStats before = gd::transition_search_stats();
  int cases = 0;
  for (long block : {10L, 1L})
    for (double ratio : {1.3, 2.0, 4.0, 10.0, 1 / 4.0, 1 / 1.5})
      for (double ramp : {0.0, 50.0, 100.0, 250.0})
        for (int trial = 0; trial < 4; ++trial) {
          const double max_width = block > 1 ? 300.0 : 60.0;
          const long units = (block > 1 ? 240 : 600) + trial * 7;
          const Case c{block, ratio, block > 1 ? ramp : ramp / 5.0, units};
          const std::vector<double> v = units_of(c, gen);
          // PELT's boundary near the change, off by a few units; neighbours at the ends
          // or closer than the window's reach.
          const long at = units / 2 + std::lround(3.0 * jitter(gen));
          const long lo = trial % 2 == 0 ? 0 : at - units / 6, hi = trial % 2 == 0 ? units : at + units / 5;
          const gd::TransitionSearch s = search_for(block, max_width);
          SCOPED_TRACE(::testing::Message() << "block " << block << " ratio " << ratio << " ramp " << ramp
                                            << " trial " << trial);
          expect_same(gd::fit_transition(v, lo, at, hi, s), gd::fit_transition_reference(v, lo, at, hi, s));
          ++cases;
        }
  const gd::TransitionSearchStats after = gd::transition_search_stats();
  const long evaluated = after.evaluated - before.evaluated, skipped = after.skipped - before.skipped;
  // The bounds' purpose: much of the grid is skipped, mostly its dearest points (wide
  // ramps far from the optimum): 58 % of the points here (weak changes leave more near
  // the optimum), 87 % on the benchmark's record. Below 40 % would mean the bounds have
  // gone loose.
  EXPECT_GT(static_cast<double>(skipped), 0.4 * static_cast<double>(evaluated + skipped))
      << cases << " windows, " << evaluated << " evaluated, " << skipped << " skipped";
}

TEST(RefineTransition, ExactZerosTurnTheBoundOff) {
  boost::random::mt19937 gen(7u);
  std::vector<double> v = units_of({10, 4.0, 100.0, 200}, gen);
  for (long j = 20; j < 30; ++j) v[static_cast<std::size_t>(j)] = 0.0;  // a stretch of exact zeros
  const gd::TransitionSearch s = search_for(10, 300.0);
  const gd::TransitionSearchStats before = gd::transition_search_stats();
  expect_same(gd::fit_transition(v, 0, 100, 200, s), gd::fit_transition_reference(v, 0, 100, 200, s));
  EXPECT_EQ(gd::transition_search_stats().skipped, before.skipped);
}

}  // namespace
