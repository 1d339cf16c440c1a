// Penalised segmentation (analysis/changes.hpp, docs/changes.md "Segmentation"):
// PELT equals optimal partitioning, which equals the exhaustive search; the R package
// changepoint's published examples give the same change points and costs; false
// alarms on white noise, power on a small variance change and interval coverage are
// measured with fixed seeds; bad options are InputErrors.
#include <gtest/gtest.h>

#include <boost/random/mersenne_twister.hpp>
#include <boost/random/normal_distribution.hpp>
#include <boost/random/uniform_int_distribution.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "gyronoise/analysis/changes.hpp"
#include "gyronoise/core/error.hpp"
#include "r_rng.hpp"
#include "segmentation_problem.hpp"
#include "segmentation_search.hpp"

namespace gyronoise::analysis {
namespace {

using test::RRandom;

// ---- data ----------------------------------------------------------------------------

/// Gaussian samples with piecewise standard deviations: sd[k] from start[k] on.
std::vector<double> piecewise_white(boost::random::mt19937& rng, long n,
                                    const std::vector<long>& start, const std::vector<double>& sd) {
  boost::random::normal_distribution<double> normal;
  std::vector<double> y(static_cast<std::size_t>(n));
  std::size_t k = 0;
  for (long i = 0; i < n; ++i) {
    while (k + 1 < start.size() && i >= start[k + 1]) ++k;
    y[static_cast<std::size_t>(i)] = sd[k] * normal(rng);
  }
  return y;
}

SegmentationOptions samples_options(SegmentCost cost, PenaltyKind penalty, double value = 0.0) {
  SegmentationOptions o;
  o.cost = cost;
  o.penalty = penalty;
  o.penalty_value = value;
  o.block = 1;
  return o;
}

std::vector<long> changes_of(std::span<const double> y, const SegmentationOptions& o) {
  return segment_record(y, 1.0, 0.0, o).change_samples;
}

// ---- R's random numbers, the changepoint examples' data ------------------------------

TEST(SegmentationExamples, RRandomReproducesRnorm) {
  // R: set.seed(1); rnorm(5) and set.seed(10); rnorm(1), as R prints them (7 digits).
  RRandom r1(1);
  std::vector<double> x;
  r1.rnorm(x, 5, 0.0, 1.0);
  const double expected[] = {-0.6264538, 0.1836433, -0.8356286, 1.5952808, 0.3295078};
  for (int i = 0; i < 5; ++i) EXPECT_NEAR(x[static_cast<std::size_t>(i)], expected[i], 5e-8) << i;
  RRandom r10(10);
  std::vector<double> z;
  r10.rnorm(z, 1, 0.0, 1.0);
  EXPECT_NEAR(z[0], 0.01874617, 5e-9);
}

/// x = c(rnorm(50,0,1), rnorm(50,0,10), rnorm(50,0,5), rnorm(50,0,1)) after set.seed(seed).
std::vector<double> changepoint_variance_example(std::uint32_t seed) {
  RRandom r(seed);
  std::vector<double> x;
  for (double sd : {1.0, 10.0, 5.0, 1.0}) r.rnorm(x, 50, 0.0, sd);
  return x;
}

/// x = c(rnorm(50,0,1), rnorm(50,5,3), rnorm(50,10,1), rnorm(50,3,10)) after set.seed(1).
std::vector<double> changepoint_meanvar_example() {
  RRandom r(1);
  std::vector<double> x;
  r.rnorm(x, 50, 0.0, 1.0);
  r.rnorm(x, 50, 5.0, 3.0);
  r.rnorm(x, 50, 10.0, 1.0);
  r.rnorm(x, 50, 3.0, 10.0);
  return x;
}

/// changepoint's "Asymptotic" penalty (R/penalty_decision.R) for var.norm / meanvar.norm.
double changepoint_asymptotic_penalty(double alpha, double n, bool meanvar) {
  const double lln = std::log(std::log(n));
  const double alogn = std::sqrt(2.0 * lln);
  const double blogn = meanvar ? 2.0 * lln + std::log(lln)
                               : 2.0 * lln + std::log(lln) / 2.0 - std::lgamma(0.5);
  const double inner = std::log(std::pow(1.0 - alpha + std::exp(-2.0 * std::exp(blogn)), -0.5));
  const double root = -std::log(inner) / alogn + blogn / alogn;
  return root * root;
}

// test-examples.R 'var1': set.seed(1); x = c(rnorm(100,0,1), rnorm(100,0,10));
// cpts(cpt.var(x)) == 100 (PELT, MBIC, minseglen 2, the record's mean removed).
TEST(SegmentationExamples, ChangepointCptVarDefaultMbic) {
  RRandom r(1);
  std::vector<double> x;
  r.rnorm(x, 100, 0.0, 1.0);
  r.rnorm(x, 100, 0.0, 10.0);
  EXPECT_EQ(changes_of(x, samples_options(SegmentCost::variance, PenaltyKind::mbic)),
            (std::vector<long>{100}));
}

// 'meanvar1': set.seed(1); z = c(rnorm(100,0,1), rnorm(100,2,10)); cpt.meanvar(z) -> 100.
TEST(SegmentationExamples, ChangepointCptMeanvarDefaultMbic) {
  RRandom r(1);
  std::vector<double> z;
  r.rnorm(z, 100, 0.0, 1.0);
  r.rnorm(z, 100, 2.0, 10.0);
  EXPECT_EQ(changes_of(z, samples_options(SegmentCost::mean_variance, PenaltyKind::mbic)),
            (std::vector<long>{100}));
}

// 'var5' / 'var6': cpt.var(x, penalty = "CROPS", method = "PELT") on the seed-1 example
// lists the optimal segmentation between consecutive penalty transition points. Each
// row is checked at the geometric middle of its penalty range (a manual penalty).
TEST(SegmentationExamples, ChangepointCptVarCropsSegmentations) {
  const auto x = changepoint_variance_example(1);
  const double transitions[] = {5.298317, 5.548538, 6.149305, 7.083099,
                                26.592259, 142.417161, 145.146279, 529.831737};
  const std::vector<std::vector<long>> rows = {
      {50, 77, 79, 99, 114, 133, 150}, {50, 99, 114, 133, 150}, {50, 99, 140, 150},
      {50, 99, 150}, {50, 150}, {50}, {}};
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const double pen = std::sqrt(transitions[k] * transitions[k + 1]);
    EXPECT_EQ(changes_of(x, samples_options(SegmentCost::variance, PenaltyKind::manual, pen)), rows[k])
        << "penalty " << pen;
  }
}

// 'class3': logLik(out, ncpts = 3) = 925.8085, the -2 log-likelihood of the segmentation
// 50, 99, 150; our cost is that plus 3 penalties. 'logLik1': BinSeg at 2 log(n) finds it.
TEST(SegmentationExamples, ChangepointCptVarLikelihood) {
  const auto x = changepoint_variance_example(1);
  const double pen = 10.0;  // inside the 3-change range [7.08, 26.6]
  auto o = samples_options(SegmentCost::variance, PenaltyKind::manual, pen);
  const auto s = segment_record(x, 1.0, 0.0, o);
  ASSERT_EQ(s.change_samples, (std::vector<long>{50, 99, 150}));
  EXPECT_NEAR(s.cost - 3 * pen, 925.8085, 1e-4);
  o.method = SegmentationMethod::binseg;
  o.penalty_value = 2.0 * std::log(200.0);
  const auto b = segment_record(x, 1.0, 0.0, o);
  EXPECT_EQ(b.change_samples, (std::vector<long>{50, 99, 150}));
  EXPECT_NEAR(b.cost - 3 * o.penalty_value, 925.8085, 1e-4);
}

// 'var8': set.seed(10), the first row; cpt.var(z, "Asymptotic", 0.01, "PELT") -> 50,100,149.
TEST(SegmentationExamples, ChangepointCptVarAsymptoticPenalty) {
  const auto x = changepoint_variance_example(10);
  const double pen = changepoint_asymptotic_penalty(0.01, 200.0, false);
  EXPECT_EQ(changes_of(x, samples_options(SegmentCost::variance, PenaltyKind::manual, pen)),
            (std::vector<long>{50, 100, 149}));
}

// 'crops3' / 'crops4': cpt.meanvar(x, penalty = "CROPS", method = "PELT").
TEST(SegmentationExamples, ChangepointCptMeanvarCropsSegmentations) {
  const auto x = changepoint_meanvar_example();
  const double transitions[] = {10.59663, 10.68431, 11.31088, 11.38307,
                                119.78669, 191.42622, 529.83174};
  const std::vector<std::vector<long>> rows = {{15, 17, 22, 44, 46, 50, 100, 133, 151},
                                               {15, 17, 22, 50, 100, 133, 151},
                                               {50, 100, 133, 151},
                                               {50, 100, 150},
                                               {50},
                                               {}};
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const double pen = std::sqrt(transitions[k] * transitions[k + 1]);
    EXPECT_EQ(changes_of(x, samples_options(SegmentCost::mean_variance, PenaltyKind::manual, pen)),
              rows[k])
        << "penalty " << pen;
  }
}

// 'meanvar6': cpt.meanvar(z, "Asymptotic", 0.01, "PELT") on the first row -> 50, 100, 150.
TEST(SegmentationExamples, ChangepointCptMeanvarAsymptoticPenalty) {
  const auto x = changepoint_meanvar_example();
  const double pen = changepoint_asymptotic_penalty(0.01, 200.0, true);
  EXPECT_EQ(changes_of(x, samples_options(SegmentCost::mean_variance, PenaltyKind::manual, pen)),
            (std::vector<long>{50, 100, 150}));
}


// ---- exactness: PELT = optimal partitioning = exhaustive search ------------------------

struct Case {
  SegmentCost cost;
  PenaltyKind penalty;
  long block;
  long min_segment;
};

/// All the search configurations the exactness tests run.
std::vector<Case> exactness_cases() {
  std::vector<Case> cases;
  for (PenaltyKind pen : {PenaltyKind::bic, PenaltyKind::mbic, PenaltyKind::manual}) {
    for (long m : {1L, 2L, 3L, 7L}) {
      cases.push_back({SegmentCost::variance, pen, 1, m});
      cases.push_back({SegmentCost::variance, pen, 5, m});
      if (m >= 2) cases.push_back({SegmentCost::mean_variance, pen, 1, m});
    }
  }
  return cases;
}

SegmentationOptions options_of(const Case& c, double manual_value) {
  SegmentationOptions o;
  o.cost = c.cost;
  o.penalty = c.penalty;
  o.penalty_value = manual_value;
  o.block = c.block;
  o.min_segment = c.min_segment;
  return o;
}

/// A random record: 0-6 changes at random places, standard deviations from 0.5 to 3,
/// and a mean that moves too (so that the mean-and-variance cost has work).
std::vector<double> random_record(boost::random::mt19937& rng, long n) {
  boost::random::uniform_int_distribution<long> place(1, n - 1), count(0, 6), level(0, 5);
  boost::random::normal_distribution<double> normal;
  std::vector<long> starts{0};
  for (long k = count(rng); k > 0; --k) starts.push_back(place(rng));
  std::sort(starts.begin(), starts.end());
  std::vector<double> y(static_cast<std::size_t>(n));
  std::size_t seg = 0;
  double sd = 1.0, mean = 0.0;
  for (long i = 0; i < n; ++i) {
    while (seg < starts.size() && i >= starts[seg]) {
      sd = 0.5 * static_cast<double>(1 + level(rng));
      mean = 0.3 * static_cast<double>(level(rng));
      ++seg;
    }
    y[static_cast<std::size_t>(i)] = mean + sd * normal(rng);
  }
  return y;
}

// Killick et al.'s Theorem 3.1 made concrete: PELT's pruning never removes the optimum.
// 30 random records x 33 configurations; the change points must be identical and the
// costs equal to 1e-9 relative (the same sums in the same order, so in fact equal).
TEST(SegmentationExact, PeltEqualsOptimalPartitioning) {
  boost::random::mt19937 rng(20261222);
  long compared = 0, with_changes = 0;
  for (int trial = 0; trial < 30; ++trial) {
    const auto y = random_record(rng, 600);
    for (const Case& c : exactness_cases()) {
      const auto p = detail::prepare_segmentation(y, options_of(c, 4.0 + trial % 5));
      const auto fast = detail::pelt(p.cost, p.units, p.min_segment, p.penalty, p.prune_constant);
      const auto op = detail::optimal_partitioning(p.cost, p.units, p.min_segment, p.penalty);
      ASSERT_EQ(fast.changes, op.changes) << "trial " << trial << " block " << c.block
                                          << " min_segment " << c.min_segment;
      ASSERT_NEAR(fast.cost, op.cost, 1e-9 * std::abs(op.cost));
      ++compared;
      with_changes += op.changes.empty() ? 0 : 1;
    }
  }
  EXPECT_GT(with_changes, compared / 2);  // the comparisons were not all "no change"
}

/// The best partition by trying every subset of change positions (2^(n-1)).
detail::Partition exhaustive(const detail::SegmentCosts& cost, long n, long min_segment,
                             double beta) {
  detail::Partition best{{}, std::numeric_limits<double>::infinity()};
  for (unsigned long mask = 0; mask < (1UL << (n - 1)); ++mask) {
    std::vector<long> changes;
    for (long i = 1; i < n; ++i)
      if (mask & (1UL << (i - 1))) changes.push_back(i);
    long a = 0;
    double total = 0.0;
    bool ok = true;
    for (long s : changes) {
      ok = ok && s - a >= min_segment;
      total += cost(a, s) + beta;
      a = s;
    }
    ok = ok && n - a >= min_segment;
    total += cost(a, n);
    if (ok && total < best.cost) best = {changes, total};
  }
  return best;
}

// Optimal partitioning itself against the exhaustive search, on 14 units.
TEST(SegmentationExact, OptimalPartitioningEqualsExhaustiveSearch) {
  boost::random::mt19937 rng(7);
  for (int trial = 0; trial < 40; ++trial) {
    const auto y = random_record(rng, 14);
    for (long m : {1L, 2L, 3L}) {
      SegmentationOptions o = samples_options(SegmentCost::variance, PenaltyKind::manual, 1.0 + trial % 4);
      o.min_segment = m;
      const auto p = detail::prepare_segmentation(y, o);
      const auto op = detail::optimal_partitioning(p.cost, p.units, p.min_segment, p.penalty);
      const auto all = exhaustive(p.cost, p.units, p.min_segment, p.penalty);
      ASSERT_EQ(op.changes, all.changes) << "trial " << trial << " min_segment " << m;
      ASSERT_NEAR(op.cost, all.cost, 1e-9 * std::abs(all.cost));
    }
  }
}

// Binary segmentation is greedy: never better than the optimum, and equal to it on well
// separated changes (the changepoint example above is one; here a random one).
TEST(SegmentationExact, BinarySegmentationNeverBeatsTheOptimum) {
  boost::random::mt19937 rng(11);
  for (int trial = 0; trial < 30; ++trial) {
    const auto y = random_record(rng, 500);
    const auto p = detail::prepare_segmentation(y, samples_options(SegmentCost::variance, PenaltyKind::bic));
    const auto greedy = detail::binary_segmentation(p.cost, p.units, p.min_segment, p.penalty, 0);
    const auto op = detail::optimal_partitioning(p.cost, p.units, p.min_segment, p.penalty);
    EXPECT_GE(greedy.cost, op.cost - 1e-9 * std::abs(op.cost)) << trial;
  }
  const auto y = piecewise_white(rng, 3000, {0, 1000, 2000}, {1.0, 2.0, 1.0});
  auto o = samples_options(SegmentCost::variance, PenaltyKind::mbic);
  const auto pelt = segment_record(y, 1.0, 0.0, o);
  o.method = SegmentationMethod::binseg;
  EXPECT_EQ(segment_record(y, 1.0, 0.0, o).change_samples, pelt.change_samples);
  o.max_changes = 1;
  EXPECT_EQ(segment_record(y, 1.0, 0.0, o).change_samples.size(), 1U);
}


// ---- statistics: false alarms, power, coverage ------------------------------------------

/// A sd-step record at 100 Hz: white noise of unit sd, `factor` x sd on [on, off) s.
std::vector<double> burst_record(boost::random::mt19937& rng, double duration_s, double on_s,
                                 double off_s, double sd_factor) {
  const auto at = [](double t) { return static_cast<long>(std::lround(t * 100.0)); };
  return piecewise_white(rng, at(duration_s), {0, at(on_s), at(off_s)}, {1.0, sd_factor, 1.0});
}

// White noise, 50 records of 10 min at 100 Hz, the defaults (blocks of 10, MBIC). The
// issue's target is at most 0.1 false alarms per hour: over 8.3 h that is a Poisson
// count of mean 0.83, which exceeds 3 with probability 0.011; so more than 3 false
// changes here says the rate is above the target. (Recorded: 0, also over 100 records.)
TEST(SegmentationStatistics, FewFalseAlarmsOnWhiteNoiseAtMbic) {
  boost::random::mt19937 rng(3);
  long false_changes = 0;
  for (int trial = 0; trial < 50; ++trial) {
    const auto y = piecewise_white(rng, 60000, {0}, {1.0});
    false_changes += static_cast<long>(segment_record(y, 0.01, 0.0, SegmentationOptions{}).edges.size());
  }
  EXPECT_LE(false_changes, 3);
}

/// Trials (of 50) in which exactly the two edges of a burst [25, 35) s in 60 s are found,
/// each within 1 s, the first an onset and the second a return to rest.
int bursts_found(boost::random::mt19937& rng, double sd_factor, SegmentationMethod method) {
  SegmentationOptions o;
  o.method = method;
  int found = 0;
  for (int trial = 0; trial < 50; ++trial) {
    const auto s = segment_record(burst_record(rng, 60.0, 25.0, 35.0, sd_factor), 0.01, 0.0, o);
    found += s.edges.size() == 2 && std::abs(s.edges[0].time_s - 25.0) < 1.0 &&
             std::abs(s.edges[1].time_s - 35.0) < 1.0 &&
             s.edges[0].direction == EdgeDirection::onset &&
             s.edges[1].direction == EdgeDirection::rest;
  }
  return found;
}

// A burst of 10 s that raises the noise density N by 1.5 (variance x 2.25) is found in
// every trial by PELT (recorded 50/50; >= 47 allows a 6 % miss rate, 3 binomial
// standard errors of 50 trials at p = 0.99). Binary segmentation, greedy, recorded
// 42/50: its first split of the whole record can land over 1 s off an edge, and the
// split of the rest then adds a third change next to it (p ~ 0.84, standard error 2.6
// trials: >= 34). A variance x 1.5 (N x 1.22) is near the limit of a 60 s record:
// PELT recorded 35/50 (p ~ 0.7, standard error 3.2 trials); >= 25 guards it at 3
// standard errors.
TEST(SegmentationStatistics, TenSecondBurstOfSmallContrastFound) {
  boost::random::mt19937 rng(5);
  EXPECT_GE(bursts_found(rng, 1.5, SegmentationMethod::pelt), 47);
  EXPECT_GE(bursts_found(rng, 1.5, SegmentationMethod::binseg), 34);
  EXPECT_GE(bursts_found(rng, std::sqrt(1.5), SegmentationMethod::pelt), 25);
}

// Coverage of the 95 % likelihood-ratio interval (docs/changes.md, "Intervals") for one
// variance change at a random place of a 20 s record (100 Hz), by ratio and block. The
// threshold -2 log(1 - sqrt(0.95)) = 7.35 is the Brownian limit of small changes;
// discrete steps make the interval conservative. Recorded coverages are in
// docs/changes.md (300 trials each, a binomial standard error of 0.013 at 0.95); each
// must lie in [0.90, 0.995], the 90-98 % target widened by 1 standard error
// above, and the interval must be narrow: under 3 s on average for the weakest change,
// under 0.5 s for x 4.
TEST(SegmentationStatistics, IntervalCoverage) {
  boost::random::mt19937 rng(9);
  boost::random::uniform_int_distribution<long> place(500, 1500);
  for (long block : {10L, 1L}) {
    for (double ratio : {1.5, 2.0, 4.0}) {
      SegmentationOptions o;
      o.block = block;
      int single = 0, covered = 0;
      double width = 0.0;
      for (int trial = 0; trial < 300; ++trial) {
        const long c = place(rng);
        const auto s = segment_record(piecewise_white(rng, 2000, {0, c}, {1.0, std::sqrt(ratio)}),
                                      0.01, 0.0, o);
        if (s.edges.size() != 1) continue;
        ++single;
        const auto& e = s.edges[0];
        const double truth = static_cast<double>(c) * 0.01;
        covered += e.ci_low_s <= truth && truth <= e.ci_high_s;
        width += e.ci_high_s - e.ci_low_s;
        EXPECT_TRUE(e.ci_low_s <= e.time_s && e.time_s <= e.ci_high_s);
        EXPECT_EQ(e.direction, EdgeDirection::onset);
      }
      std::printf("block %ld ratio %g: %d single, coverage %.3f, mean width %.2f s\n", block,
                  ratio, single, static_cast<double>(covered) / single, width / single);
      ASSERT_GE(single, ratio < 2.0 ? 200 : 290) << "block " << block << " ratio " << ratio;
      const double coverage = static_cast<double>(covered) / single;
      EXPECT_GE(coverage, 0.90) << "block " << block << " ratio " << ratio;
      EXPECT_LE(coverage, 0.995) << "block " << block << " ratio " << ratio;
      EXPECT_LT(width / single, ratio < 2.0 ? 3.0 : (ratio < 4.0 ? 1.5 : 0.5))
          << "block " << block << " ratio " << ratio;
    }
  }
}

// White noise whose standard deviation ramps linearly from 1 to sd_after over `ramp`
// samples centred on sample `centre` (the reference edge: the ramp's midpoint).
std::vector<double> ramped_white(boost::random::mt19937& rng, long n, double centre, double ramp,
                                 double sd_after) {
  boost::random::normal_distribution<double> normal;
  std::vector<double> y(static_cast<std::size_t>(n));
  for (long i = 0; i < n; ++i) {
    const double r = ramp > 0.0 ? std::clamp((static_cast<double>(i) - centre) / ramp + 0.5, 0.0, 1.0)
                                : (static_cast<double>(i) >= centre ? 1.0 : 0.0);
    y[static_cast<std::size_t>(i)] = (1.0 + (sd_after - 1.0) * r) * normal(rng);
  }
  return y;
}

// Coverage of the 95 % intervals on one change ramped over 1 s (100 samples), variance
// ratios 4 and 10 (the vibration scenario's bursts raise the variance about tenfold), in
// 20 s records at 100 Hz, 200 trials per cell. The binomial standard error at 0.95 is
// 0.015, so a correct interval lies in [0.90, 0.99] (3 standard errors) but for a
// 1-in-300 chance. The abrupt model's interval on the same records covers far less
// (measured 0.72 and 0.26): the test fails if the refinement is switched off. At ratio
// 10 PELT splits the ramp into two changes in a quarter of the records (recorded 144 of
// 200 single; docs/changes.md "Ramped edges"), which are not scored here.
TEST(SegmentationStatistics, RampedEdgeCoverage) {
  boost::random::mt19937 rng(17);
  boost::random::uniform_int_distribution<long> place(600, 1400);
  for (double ratio : {4.0, 10.0}) {
    SegmentationOptions abrupt;
    abrupt.refine_transitions = false;
    int single = 0, covered = 0, covered_abrupt = 0;
    double error = 0.0;
    for (int trial = 0; trial < 200; ++trial) {
      const double centre = static_cast<double>(place(rng)) + 0.5;
      const auto y = ramped_white(rng, 2000, centre, 100.0, std::sqrt(ratio));
      const auto s = segment_record(y, 0.01, 0.0, SegmentationOptions{});
      const auto a = segment_record(y, 0.01, 0.0, abrupt);
      if (s.edges.size() != 1 || a.edges.size() != 1) continue;
      ++single;
      const double truth = centre * 0.01;
      covered += s.edges[0].ci_low_s <= truth && truth <= s.edges[0].ci_high_s;
      covered_abrupt += a.edges[0].ci_low_s <= truth && truth <= a.edges[0].ci_high_s;
      error += std::abs(s.edges[0].time_s - truth);
    }
    const double coverage = static_cast<double>(covered) / single;
    std::printf("ramp 1 s, ratio %g: %d single, coverage %.3f (abrupt model %.3f), mean abs error %.3f s\n",
                ratio, single, coverage, static_cast<double>(covered_abrupt) / single, error / single);
    ASSERT_GE(single, ratio < 5.0 ? 190 : 120) << "ratio " << ratio;
    EXPECT_GE(coverage, 0.90) << "ratio " << ratio;
    EXPECT_LE(coverage, 0.99) << "ratio " << ratio;
    EXPECT_LT(static_cast<double>(covered_abrupt) / single, 0.80) << "ratio " << ratio;
  }
}

// Times, direction and contrast on the record's own time axis.
TEST(SegmentationStatistics, EdgesOnTheRecordTimeAxis) {
  boost::random::mt19937 rng(13);
  const auto y = piecewise_white(rng, 6000, {0, 2000, 4000}, {1.0, 3.0, 1.0});
  const auto s = segment_record(y, 0.01, 100.0, SegmentationOptions{});
  ASSERT_EQ(s.edges.size(), 2U);
  EXPECT_NEAR(s.edges[0].time_s, 120.0, 0.1);
  EXPECT_NEAR(s.edges[1].time_s, 140.0, 0.1);
  // The refined edge is the transition's midpoint near the boundary found; without the
  // refinement the edge is the boundary itself (first sample of the new segment).
  EXPECT_NEAR(s.edges[0].time_s, 100.0 + 0.01 * static_cast<double>(s.change_samples[0]), 0.1);
  SegmentationOptions abrupt;
  abrupt.refine_transitions = false;
  const auto b = segment_record(y, 0.01, 100.0, abrupt);
  ASSERT_EQ(b.edges.size(), 2U);
  EXPECT_DOUBLE_EQ(b.edges[0].time_s, 100.0 + 0.01 * static_cast<double>(b.change_samples[0]));
  EXPECT_EQ(s.edges[0].direction, EdgeDirection::onset);
  EXPECT_EQ(s.edges[1].direction, EdgeDirection::rest);
  // Variance ratio 9; the estimate's relative error is about sqrt(2/dof) ~ 5 %.
  EXPECT_NEAR(s.edges[0].contrast, 9.0, 1.5);
  EXPECT_NEAR(s.edges[1].contrast, 1.0 / 9.0, 0.02);
  EXPECT_EQ(name(EdgeDirection::onset), "onset");
  EXPECT_EQ(name(EdgeDirection::rest), "rest");
  EXPECT_DOUBLE_EQ(s.penalty, 3.0 * std::log(600.0));  // MBIC on 600 blocks, p = 1
}

// The blocks' own means absorb a slow random walk of the rate (rate random walk, a
// wandering bias): 20 records of 10 min whose mean wanders by many sigma (step sd
// 0.05 sigma per sample: 3.9 sigma after 1 min, 12 sigma after 10), and no change is
// found. The first minute of the same records on the samples with one mean removed (the
// known-mean cost) shows the walk as variance changes in most records, which shows
// that the walk is strong enough to matter (recorded 20 of 20; >= 15 guards it).
TEST(SegmentationStatistics, BlocksIgnoreASlowRandomWalk) {
  boost::random::mt19937 rng(23);
  boost::random::normal_distribution<double> normal;
  int with_blocks = 0, with_samples = 0;
  for (int trial = 0; trial < 20; ++trial) {
    auto y = piecewise_white(rng, 60000, {0}, {1.0});
    double walk = 0.0;
    for (double& v : y) v += (walk += 0.05 * normal(rng));
    with_blocks += !segment_record(y, 0.01, 0.0, SegmentationOptions{}).edges.empty();
    std::vector<double> head(y.begin(), y.begin() + 6000);  // 1 min: block = 1 is quadratic
    with_samples += !changes_of(head, samples_options(SegmentCost::variance, PenaltyKind::mbic)).empty();
  }
  std::printf("random walk: %d of 20 with blocks, %d of 20 on samples\n", with_blocks, with_samples);
  EXPECT_EQ(with_blocks, 0);
  EXPECT_GE(with_samples, 15);
}

// series_log, the logarithm every cost uses, against std::log over 600 decades.
TEST(SegmentationExact, SeriesLogMatchesStdLog) {
  double worst = 0.0;
  for (double x = 1e-300; x < 1e300; x *= 1.0137) {
    const double err = std::abs(detail::series_log(x) - std::log(x));
    worst = std::max(worst, err / std::max(std::abs(std::log(x)), 1.0));
  }
  for (double x = 0.5; x < 2.0; x += 1e-5) {  // near 1, where log x -> 0: absolute error
    worst = std::max(worst, std::abs(detail::series_log(x) - std::log(x)));
  }
  EXPECT_LT(worst, 4.0 * std::numeric_limits<double>::epsilon());
}

// ---- bad input --------------------------------------------------------------------------

/// Runs f, which must throw InputError naming `key`.
template <class F>
void expect_input_error(F f, const std::string& key) {
  try {
    f();
    ADD_FAILURE() << "no InputError for " << key;
  } catch (const InputError& e) {
    EXPECT_EQ(e.context().key, key) << e.what();
  }
}

TEST(SegmentationErrors, BadOptionsAndRecordsAreInputErrors) {
  boost::random::mt19937 rng(17);
  const auto y = piecewise_white(rng, 100, {0}, {1.0});
  const auto run = [&](SegmentationOptions o) { return [o, &y] { segment_record(y, 0.01, 0.0, o); }; };
  SegmentationOptions o = samples_options(SegmentCost::variance, PenaltyKind::manual, 0.0);
  expect_input_error(run(o), "penalty_value");
  o.penalty_value = -1.0;
  expect_input_error(run(o), "penalty_value");
  o.penalty_value = std::numeric_limits<double>::infinity();
  expect_input_error(run(o), "penalty_value");
  o = samples_options(SegmentCost::variance, PenaltyKind::mbic);
  o.min_segment = 51;  // two segments of 51 samples need 102
  expect_input_error(run(o), "samples");
  o.min_segment = -1;
  expect_input_error(run(o), "min_segment");
  o = SegmentationOptions{};  // blocks of 10: 10 units, min_segment 6 needs 12
  o.min_segment = 6;
  expect_input_error(run(o), "samples");
  o = SegmentationOptions{};
  o.block = -2;
  expect_input_error(run(o), "block");
  o = samples_options(SegmentCost::mean_variance, PenaltyKind::bic);
  o.block = 10;
  expect_input_error(run(o), "block");
  o.block = 1;
  o.min_segment = 1;
  expect_input_error(run(o), "min_segment");
  o = SegmentationOptions{};
  o.confidence = 1.0;
  expect_input_error(run(o), "confidence");
  o = SegmentationOptions{};
  o.max_changes = 3;  // PELT has no such limit
  expect_input_error(run(o), "max_changes");
  o.method = SegmentationMethod::binseg;
  o.max_changes = -1;
  expect_input_error(run(o), "max_changes");

  auto bad = y;
  bad[42] = std::numeric_limits<double>::quiet_NaN();
  expect_input_error([&] { segment_record(bad, 0.01, 0.0, SegmentationOptions{}); }, "sample 42");
  const std::vector<double> constant(1000, 0.25);
  expect_input_error([&] { segment_record(constant, 0.01, 0.0, SegmentationOptions{}); }, "samples");
  expect_input_error([&] { segment_record(y, 0.0, 0.0, SegmentationOptions{}); }, "tau0");
  expect_input_error([&] { segment_record(y, 0.01, std::nan(""), SegmentationOptions{}); }, "t0");
}

// A record of exact zeros inside: the variance floor keeps every cost finite.
TEST(SegmentationErrors, ExactZerosGiveFiniteCosts) {
  boost::random::mt19937 rng(19);
  auto y = piecewise_white(rng, 3000, {0}, {1.0});
  std::fill(y.begin() + 1000, y.begin() + 1500, 0.0);
  for (long block : {1L, 10L}) {
    SegmentationOptions o;
    o.block = block;
    const auto s = segment_record(y, 0.01, 0.0, o);
    EXPECT_TRUE(std::isfinite(s.cost));
    EXPECT_GE(s.edges.size(), 2U);
    for (const auto& e : s.edges) EXPECT_TRUE(std::isfinite(e.contrast) && e.contrast > 0.0);
  }
}

}  // namespace
}  // namespace gyronoise::analysis
