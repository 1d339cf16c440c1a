// Scoring of one coefficient's Monte Carlo samples: hand-computed cases and the
// statistical behaviour of the Monte Carlo standard errors.
#include <gtest/gtest.h>

#include <boost/random/mersenne_twister.hpp>
#include <boost/random/normal_distribution.hpp>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "gyronoise/core/error.hpp"
#include "gyronoise/validation/scoring.hpp"

using namespace gyronoise;
using namespace gyronoise::validation;

namespace {
TermSample estimate(double v) { return {.estimated = true, .value = v}; }
TermSample with_interval(double v, double lo, double hi) {
  return {.estimated = true, .value = v, .has_interval = true, .ci_low = lo, .ci_high = hi};
}
}  // namespace

TEST(Scoring, HandComputedStatistics) {
  // truth 1; estimates 0.8, 1.0, 1.3, 1.1 and one failed trial.
  const std::vector<TermSample> samples{with_interval(0.8, 0.7, 0.95), with_interval(1.0, 0.9, 1.1),
                                        with_interval(1.3, 0.95, 1.4), estimate(1.1), TermSample{}};
  const CoefficientScore s = score_coefficient(NoiseTerm::N, 1.0, samples);
  EXPECT_EQ(s.trials, 5);
  EXPECT_EQ(s.estimates, 4);
  EXPECT_EQ(s.failures, 1);
  EXPECT_DOUBLE_EQ(*s.mean, 1.05);
  EXPECT_NEAR(*s.bias, 0.05, 1e-15);
  EXPECT_NEAR(*s.relative_bias, 0.05, 1e-15);
  // squared errors .04, 0, .09, .01 -> MSE .035
  EXPECT_NEAR(*s.rmse, std::sqrt(0.035), 1e-15);
  EXPECT_NEAR(*s.relative_rmse, std::sqrt(0.035), 1e-15);
  // |errors| .2, 0, .3, .1 -> median of an even count = (.1 + .2) / 2
  EXPECT_NEAR(*s.median_relative_error, 0.15, 1e-15);
  // deviations from the mean -.25, -.05, .25, .05 -> SD sqrt(.13 / 3)
  EXPECT_NEAR(*s.standard_deviation, std::sqrt(0.13 / 3.0), 1e-15);
  EXPECT_NEAR(*s.mean_standard_error, std::sqrt(0.13 / 3.0) / 2.0, 1e-15);
  // squared errors minus MSE: .005, -.035, .055, -.025 -> sum of squares .0049;
  // se(MSE) = sqrt(.0049 / 3) / 2, se(RMSE) = se(MSE) / (2 RMSE).
  EXPECT_NEAR(*s.rmse_standard_error, std::sqrt(0.0049 / 3.0) / 2.0 / (2.0 * std::sqrt(0.035)), 1e-14);
  // Intervals: [.7,.95] misses 1, [.9,1.1] and [.95,1.4] cover it.
  EXPECT_EQ(s.intervals, 3);
  EXPECT_EQ(s.covered, 2);
  EXPECT_NEAR(*s.coverage, 2.0 / 3.0, 1e-15);
  EXPECT_NEAR(*s.coverage_standard_error, std::sqrt(2.0 / 9.0 / 3.0), 1e-15);
  // Clopper-Pearson 95 % for 2 of 3: R's binom.test(2, 3) gives 0.09429932, 0.99159624.
  EXPECT_NEAR(*s.coverage_ci_low, 0.09429932, 1e-7);
  EXPECT_NEAR(*s.coverage_ci_high, 0.99159624, 1e-7);
  // widths .25, .2, .45 -> median .25
  EXPECT_NEAR(*s.median_relative_interval_width, 0.25, 1e-15);
  // 20 % failures > 5 %: not resolved although the RMSE is 19 %.
  EXPECT_FALSE(s.resolved);
  EXPECT_TRUE(score_coefficient(NoiseTerm::N, 1.0, samples, {.max_relative_rmse = 0.5, .max_failure_fraction = 0.25})
                  .resolved);
  EXPECT_FALSE(score_coefficient(NoiseTerm::N, 1.0, samples, {.max_relative_rmse = 0.1, .max_failure_fraction = 0.25})
                   .resolved);
}

TEST(Scoring, NoEstimateGivesNoStatisticRatherThanNaN) {
  const std::vector<TermSample> samples(3);
  const CoefficientScore s = score_coefficient(NoiseTerm::K, 2.0, samples);
  EXPECT_EQ(s.failures, 3);
  EXPECT_FALSE(s.mean || s.bias || s.rmse || s.coverage || s.median_relative_error);
  EXPECT_FALSE(s.resolved);
  // One estimate: a mean and an RMSE, but no SD and no standard errors.
  const std::vector<TermSample> one{estimate(3.0)};
  const CoefficientScore t = score_coefficient(NoiseTerm::K, 2.0, one);
  EXPECT_DOUBLE_EQ(*t.rmse, 1.0);
  EXPECT_FALSE(t.standard_deviation || t.rmse_standard_error);
}

TEST(Scoring, NonFiniteEstimateCountsAsFailure) {
  const std::vector<TermSample> samples{estimate(1.0), estimate(std::nan(""))};
  const CoefficientScore s = score_coefficient(NoiseTerm::B, 1.0, samples);
  EXPECT_EQ(s.estimates, 1);
  EXPECT_EQ(s.failures, 1);
}

TEST(Scoring, TruthMustBePositive) {
  const std::vector<TermSample> samples{estimate(1.0)};
  EXPECT_THROW(score_coefficient(NoiseTerm::B, 0.0, samples), std::logic_error);
}

TEST(Scoring, CriterionIsValidated) {
  EXPECT_THROW((ResolvabilityCriterion{.max_relative_rmse = 0.0}.validate()), InputError);
  EXPECT_THROW((ResolvabilityCriterion{.max_failure_fraction = 1.0}.validate()), InputError);
  EXPECT_NO_THROW(ResolvabilityCriterion{}.validate());
}

// Gaussian estimates value = truth + sd z with nominal 95 % intervals value +- 1.96 sd:
// the RMSE tends to sd, its standard error to sd / sqrt(2 n) (the SE of a normal SD),
// and the coverage to 0.95. Tolerances are three times the standard error of each
// quantity for this n (derivations inline); seed fixed.
TEST(Scoring, StatisticsOfGaussianEstimatesMatchTheory) {
  constexpr int n = 10000;
  constexpr double truth = 1.0, sd = 0.1;
  boost::random::mt19937_64 rng(20240611);
  boost::random::normal_distribution<double> z;
  std::vector<TermSample> samples;
  for (int i = 0; i < n; ++i) {
    const double v = truth + sd * z(rng);
    samples.push_back(with_interval(v, v - 1.959964 * sd, v + 1.959964 * sd));
  }
  const CoefficientScore s = score_coefficient(NoiseTerm::N, truth, samples);
  const double se_rmse_theory = sd / std::sqrt(2.0 * n);
  // RMSE: its own standard error is se_rmse_theory.
  EXPECT_NEAR(*s.rmse, sd, 3.0 * se_rmse_theory);
  // The estimated se(RMSE) has relative SD sqrt((kappa - 1) / (4 n)) with kappa = 15 the
  // kurtosis of a chi-square(1) squared error: 1.9 % at n = 10^4.
  EXPECT_NEAR(*s.rmse_standard_error / se_rmse_theory, 1.0, 3.0 * std::sqrt(14.0 / (4.0 * n)));
  // Bias: SE sd / sqrt(n).
  EXPECT_NEAR(*s.bias, 0.0, 3.0 * sd / std::sqrt(n));
  // Coverage: binomial SE sqrt(.95 .05 / n).
  EXPECT_NEAR(*s.coverage, 0.95, 3.0 * std::sqrt(0.95 * 0.05 / n));
  EXPECT_LT(*s.coverage_ci_low, *s.coverage);
  EXPECT_GT(*s.coverage_ci_high, *s.coverage);
  // Median of |error| / truth: 0.67449 sd (the normal's quartile). A sample median's SE is
  // 1 / (2 f(m) sqrt(n)) with f(m) = 2 phi(0.67449) / sd the density of |error| there.
  const double density = 2.0 * std::exp(-0.5 * 0.67449 * 0.67449) / std::sqrt(2.0 * std::numbers::pi) / sd;
  EXPECT_NEAR(*s.median_relative_error, 0.67449 * sd, 3.0 / (2.0 * density * std::sqrt(n)));
  EXPECT_TRUE(s.resolved);
}

TEST(Scoring, AnUpperBoundCoversWhenTheTruthIsBelowIt) {
  // Unresolved terms carry the one-sided bound [0, ci_high] (analysis/fit.hpp): covered
  // when truth <= ci_high, whatever ci_low says; counted apart as bounds too.
  auto bound = [](double v, double hi) {
    TermSample t = with_interval(v, 0.9 * v, hi);  // a ci_low above the truth must not matter
    t.upper_bound = true;
    return t;
  };
  const std::vector<TermSample> samples{bound(3.0, 4.0), bound(0.5, 0.9), with_interval(1.0, 0.9, 1.1),
                                        with_interval(2.0, 1.5, 2.5)};
  const CoefficientScore s = score_coefficient(NoiseTerm::K, 1.0, samples);
  EXPECT_EQ(s.intervals, 4);
  EXPECT_EQ(s.covered, 2);  // the first bound and the first interval
  EXPECT_EQ(s.bounds, 2);
  EXPECT_EQ(s.bounds_covered, 1);
  ASSERT_TRUE(s.bound_coverage);
  EXPECT_DOUBLE_EQ(*s.bound_coverage, 0.5);
}
