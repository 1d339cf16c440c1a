// Statistical properties of the weighted fit, by Monte Carlo with fixed seeds:
//  * on synthetic curves with INDEPENDENT chi-square points at the Greenhall-Riley EDF
//    (the model's own assumptions; taus treated as independent, as they are here):
//    unbiasedness of ln c^2, interval coverage, spurious-term rate of the selection;
//  * on simulated RECORDS (white PM + white FM + random-walk FM made with Boost.Random,
//    docs/theory.md s.2), whose Allan points are correlated across taus: coverage with the
//    correlation modelled, and its failure when the correlation is ignored.
// Every tolerance is derived from the number of trials (binomial or normal Monte Carlo
// standard error, 3 sigma; the one design bound, in AutomaticSelectionRates, says so);
// the seeds are fixed and were not chosen.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include <boost/random/chi_squared_distribution.hpp>
#include <boost/random/mersenne_twister.hpp>
#include <boost/random/normal_distribution.hpp>

#include "fit_support.hpp"
#include "gyronoise/analysis/edf.hpp"
#include "gyronoise/analysis/fit.hpp"
#include "gyronoise/core/noise_model.hpp"

using namespace gyronoise;
using namespace gyronoise::analysis;

namespace {

constexpr double kTau0 = 0.01;  // s (100 Hz)

using test::dominant_alpha;

/// An octave-grid OADEV curve of an n-point record whose points are independent
/// scaled chi-squares: s_j = sigma_j^2 X_j / nu_j, X_j ~ chi2(nu_j), nu_j the EDF of the
/// point's true dominant noise type.
FitInput independent_curve(const NoiseCoefficients& c, long n, boost::random::mt19937_64& rng) {
  FitInput in;
  in.n_phase_points = n;
  in.tau0 = kTau0;
  for (long m = 1; m <= (n - 1) / 4; m *= 2) {
    AllanPoint p;
    p.m = m;
    p.tau_s = static_cast<double>(m) * kTau0;
    p.alpha = dominant_alpha(c, p.tau_s);
    p.edf = edf(Estimator::oadev, p.alpha, m, n);
    boost::random::chi_squared_distribution<double> chi2(p.edf);
    p.deviation = std::sqrt(model::avar(c, p.tau_s) * chi2(rng) / p.edf);
    in.points.push_back(p);
  }
  return in;
}

/// A simulated rate record of Q (white angle error), N (white rate) and K (interval-
/// averaged random-walk rate) in rad/s, returned as phase x (n + 1 points, rad).
std::vector<double> simulated_phase(const NoiseCoefficients& c, long n, boost::random::mt19937_64& rng) {
  boost::random::normal_distribution<double> gauss;
  std::vector<double> x(static_cast<std::size_t>(n) + 1, 0.0);
  double walk = 0.0;
  double angle_error = c.Q * gauss(rng);
  const double arw = c.N * std::sqrt(1.0 / kTau0);
  for (long i = 0; i < n; ++i) {
    const double next_walk = walk + c.K * std::sqrt(kTau0) * gauss(rng);
    const double rrw = 0.5 * (walk + next_walk) + c.K * std::sqrt(kTau0 / 12.0) * gauss(rng);
    walk = next_walk;
    const double next_error = c.Q * gauss(rng);
    const double y = arw * gauss(rng) + rrw + (next_error - angle_error) / kTau0;
    angle_error = next_error;
    x[static_cast<std::size_t>(i) + 1] = x[static_cast<std::size_t>(i)] + kTau0 * y;
  }
  return x;
}

/// Overlapping Allan variance, NIST SP 1065 eq. (5.4), written out here as the test's
/// own reference so that this test depends on the fit only.
double oavar(const std::vector<double>& x, long m) {
  const long np = static_cast<long>(x.size());
  double sum = 0.0;
  for (long i = 0; i + 2 * m < np; ++i) {
    const double d = x[static_cast<std::size_t>(i + 2 * m)] - 2.0 * x[static_cast<std::size_t>(i + m)] +
                     x[static_cast<std::size_t>(i)];
    sum += d * d;
  }
  const double tau = static_cast<double>(m) * kTau0;
  return sum / (2.0 * tau * tau * static_cast<double>(np - 2 * m));
}

FitInput record_curve(const NoiseCoefficients& c, long samples, boost::random::mt19937_64& rng) {
  const std::vector<double> x = simulated_phase(c, samples, rng);
  FitInput in;
  in.n_phase_points = static_cast<long>(x.size());
  in.tau0 = kTau0;
  for (long m = 1; m <= in.n_phase_points / 4; m *= 2) {
    AllanPoint p;
    p.m = m;
    p.tau_s = static_cast<double>(m) * kTau0;
    p.n_terms = in.n_phase_points - 2 * m;
    p.deviation = std::sqrt(oavar(x, m));
    p.alpha = dominant_alpha(c, p.tau_s);
    p.edf = edf(Estimator::oadev, p.alpha, m, in.n_phase_points);
    in.points.push_back(p);
  }
  return in;
}

struct Tally {
  long trials = 0;
  long covered = 0;
  double sum_log = 0.0;     // of ln(c_hat^2 / c^2)
  double sum_log2 = 0.0;
  void add(const TermEstimate& e, double truth) {
    ++trials;
    covered += (e.ci_low <= truth && truth <= e.ci_high) ? 1 : 0;
    const double l = 2.0 * std::log(e.value / truth);
    sum_log += l;
    sum_log2 += l * l;
  }
  double coverage() const { return static_cast<double>(covered) / static_cast<double>(trials); }
  double mean_log() const { return sum_log / static_cast<double>(trials); }
  double se_mean_log() const {
    const double n = static_cast<double>(trials);
    const double var = (sum_log2 - sum_log * sum_log / n) / (n - 1.0);
    return std::sqrt(var / n);
  }
};

/// Three binomial standard errors of a coverage estimate from `trials` at level p.
double coverage_tolerance(double p, long trials) {
  return 3.0 * std::sqrt(p * (1.0 - p) / static_cast<double>(trials));
}

FitOptions fixed_terms(std::vector<NoiseTerm> terms, TauCorrelation correlation) {
  FitOptions o;
  o.terms = std::move(terms);
  o.tau_correlation = correlation;
  return o;
}

NoiseCoefficients arw_bias_rrw() {
  NoiseCoefficients c;
  c.N = 1e-4;   // rad/sqrt(s)
  c.B = 1.5e-5; // rad/s
  c.K = 2e-6;   // rad/s^1.5
  return c;
}

}  // namespace

TEST(FitStatistics, IndependentCurvesCoverTheTruth) {
  // 400 curves of N + B + K whose points are independent chi-squares: with the taus
  // (correctly, here) treated as independent, each 95 % interval must cover the truth in
  // 0.95 +- 3 sqrt(0.95 * 0.05 / 400) = 0.95 +- 0.033 of the trials.
  const NoiseCoefficients c = arw_bias_rrw();
  const std::vector terms{NoiseTerm::N, NoiseTerm::B, NoiseTerm::K};
  boost::random::mt19937_64 rng(20240601);
  constexpr long kTrials = 400;
  Tally tally[5];
  for (long t = 0; t < kTrials; ++t) {
    const FitResult r = fit(independent_curve(c, 600001, rng), fixed_terms(terms, TauCorrelation::ignored));
    for (auto term : terms) tally[static_cast<int>(term)].add(r[term], c[term]);
  }
  for (auto term : terms)
    EXPECT_NEAR(tally[static_cast<int>(term)].coverage(), 0.95, coverage_tolerance(0.95, kTrials))
        << symbol(term);
}

TEST(FitStatistics, UnbiasedInLogAvarWhereATermDominates) {
  // Pure ARW: E[ln N_hat^2] = ln N^2 within 3 Monte Carlo standard errors, because each
  // point's log-chi-square bias digamma(nu/2) - ln(nu/2) is removed. The unweighted
  // baseline, which does not remove it, is biased low by more than that (its long-tau
  // points, with few EDF, have mean ln bias down to about -0.3).
  NoiseCoefficients c;
  c.N = 1e-4;
  boost::random::mt19937_64 rng(99);
  constexpr long kTrials = 400;
  Tally weighted, unweighted;
  FitOptions plain = fixed_terms({NoiseTerm::N}, TauCorrelation::ignored);
  plain.method = FitMethod::unweighted;
  for (long t = 0; t < kTrials; ++t) {
    const FitInput in = independent_curve(c, 60001, rng);
    weighted.add(fit(in, fixed_terms({NoiseTerm::N}, TauCorrelation::ignored))[NoiseTerm::N], c.N);
    unweighted.add(fit(in, plain)[NoiseTerm::N], c.N);
  }
  EXPECT_LT(std::fabs(weighted.mean_log()), 3.0 * weighted.se_mean_log());
  EXPECT_LT(unweighted.mean_log(), -3.0 * unweighted.se_mean_log());
  // And the weighted fit is the more precise of the two (it weights by information).
  EXPECT_LT(weighted.se_mean_log(), unweighted.se_mean_log());
}

TEST(FitStatistics, RecordCoverageNeedsTheTauCorrelation) {
  // 400 simulated 328 s records of Q + N + K at 100 Hz, OADEV on the octave grid, whose
  // points are correlated (about 0.5 between white-FM octaves, 0.9 between RW-FM ones).
  // With the correlation modelled (the default) coverage is 0.95 +- 0.033 for every
  // term; treating the points as independent makes the intervals too short, with
  // coverage below 0.95 - 0.033 for N and K.
  NoiseCoefficients c;
  c.Q = 3e-6;   // rad
  c.N = 1e-4;   // rad/sqrt(s)
  c.K = 2e-5;   // rad/s^1.5: crossover with N at 8.7 s
  const std::vector terms{NoiseTerm::Q, NoiseTerm::N, NoiseTerm::K};
  boost::random::mt19937_64 rng(7);
  constexpr long kTrials = 400;
  Tally modelled[5], ignored[5];
  for (long t = 0; t < kTrials; ++t) {
    const FitInput in = record_curve(c, 1L << 15, rng);
    const FitResult rm = fit(in, fixed_terms(terms, TauCorrelation::modelled));
    const FitResult ri = fit(in, fixed_terms(terms, TauCorrelation::ignored));
    EXPECT_TRUE(rm.correlation_modelled);
    for (auto term : terms) {
      modelled[static_cast<int>(term)].add(rm[term], c[term]);
      ignored[static_cast<int>(term)].add(ri[term], c[term]);
    }
  }
  const double tolerance = coverage_tolerance(0.95, kTrials);
  for (auto term : terms)
    EXPECT_NEAR(modelled[static_cast<int>(term)].coverage(), 0.95, tolerance) << symbol(term);
  for (auto term : {NoiseTerm::N, NoiseTerm::K})
    EXPECT_LT(ignored[static_cast<int>(term)].coverage(), 0.95 - tolerance) << symbol(term);
}

TEST(FitStatistics, AutomaticSelectionRates) {
  // Pure ARW curves: an absent term enters only when its z exceeds selection_z, a
  // one-sided test at P(z >= 2) = 2.3 % or P(z >= 1) = 15.9 % (the default). Over four
  // candidates at most 1 - (1 - p)^4 of the curves may show any spurious term: 9 % at
  // z = 2, 50 % at z = 1; with 300 curves the bounds with 3 binomial sigma are
  // 0.09 + 3 sqrt(0.09 * 0.91 / 300) = 0.14 and 0.50 + 3 sqrt(0.25 / 300) = 0.59.
  // ARW + RRW curves with the crossover at 8.7 s (a decade of K-dominated taus, K far
  // above either threshold): K may be missed only when the noise makes R, collinear
  // with K over that decade, fit better; at most 5 % of the curves (a design bound:
  // 1.3 % are seen at z = 2).
  struct Case {
    double selection_z;
    double spurious_bound;
  };
  for (const Case& c : {Case{2.0, 0.14}, Case{1.0, 0.59}}) {
    boost::random::mt19937_64 rng(31);
    constexpr long kTrials = 300;
    NoiseCoefficients arw;
    arw.N = 1e-4;
    NoiseCoefficients arw_rrw = arw;
    arw_rrw.K = 2e-5;
    FitOptions automatic;
    automatic.tau_correlation = TauCorrelation::ignored;
    automatic.selection_z = c.selection_z;
    long spurious = 0, found_k = 0;
    for (long t = 0; t < kTrials; ++t) {
      const FitResult r = fit(independent_curve(arw, 60001, rng), automatic);
      EXPECT_TRUE(r[NoiseTerm::N].fitted);
      bool any = false;
      for (auto term : {NoiseTerm::Q, NoiseTerm::B, NoiseTerm::K, NoiseTerm::R}) any |= r[term].fitted;
      spurious += any ? 1 : 0;
      found_k += fit(independent_curve(arw_rrw, 60001, rng), automatic)[NoiseTerm::K].fitted ? 1 : 0;
    }
    EXPECT_LE(static_cast<double>(spurious) / kTrials, c.spurious_bound) << "selection_z " << c.selection_z;
    EXPECT_GE(static_cast<double>(found_k) / kTrials, 0.95) << "selection_z " << c.selection_z;
  }
}
