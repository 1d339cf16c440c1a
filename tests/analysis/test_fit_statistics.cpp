// Statistical properties of the weighted fit, by Monte Carlo with fixed seeds:
//  * on synthetic curves with INDEPENDENT chi-square points at the Greenhall-Riley EDF
//    (the model's own assumptions; taus treated as independent, as they are here):
//    unbiasedness of ln c^2, interval coverage, spurious-term rate of the selection;
//  * on simulated RECORDS (white PM + white FM + random-walk FM made with Boost.Random,
//    docs/theory.md s.2), whose Allan points are correlated across taus: coverage with the
//    correlation modelled, and its failure when the correlation is ignored.
// Every tolerance is derived from the number of trials (binomial or normal Monte Carlo
// standard error, 3 sigma; the one design bound, in AutomaticSelectionFindsAResolvedTerm,
// says so), and the coverage tests' trial counts are chosen so that
// intervals 10 % too wide or too narrow fail them (sees_width_error below); the
// spurious-term rates are compared with a recorded baseline of a larger, independent
// run within the Monte Carlo error of both. The seeds are fixed and were not chosen.
//
// What comes from the code under test: the synthetic curves' truth is model::avar (core)
// and their points' EDF analysis::edf, which the fit itself uses again: a wrong EDF
// would shape the curves and the fit alike and go unseen in the synthetic-curve tests.
// The independent checks: ModelAvarIsTheFiveTermSum states the model here, and the
// record tests compute their curves from simulated samples with this file's own OAVAR
// (the EDF's own check against Stable32's tables is tests/analysis/test_edf.cpp).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <string>
#include <vector>

#include <boost/math/distributions/normal.hpp>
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

/// Whether [value - f (value - low), value + f (high - value)] covers the truth: the
/// interval made f times as wide around its estimate.
bool covers(const TermEstimate& e, double truth, double f) {
  return e.value - f * (e.value - e.ci_low) <= truth && truth <= e.value + f * (e.ci_high - e.value);
}

/// The width errors the coverage tests must be able to see: intervals 10 % too narrow
/// and 10 % too wide.
constexpr double kNarrow = 0.9, kWide = 1.1;

struct Tally {
  long trials = 0;
  long covered = 0;
  long covered_narrow = 0;  // by the interval made kNarrow times as wide
  long covered_wide = 0;    // kWide times as wide
  double sum_log = 0.0;     // of ln(c_hat^2 / c^2)
  double sum_log2 = 0.0;
  void add(const TermEstimate& e, double truth) {
    ++trials;
    covered += covers(e, truth, 1.0) ? 1 : 0;
    covered_narrow += covers(e, truth, kNarrow) ? 1 : 0;
    covered_wide += covers(e, truth, kWide) ? 1 : 0;
    const double l = 2.0 * std::log(e.value / truth);
    sum_log += l;
    sum_log2 += l * l;
  }
  double rate(long count) const { return static_cast<double>(count) / static_cast<double>(trials); }
  double coverage() const { return rate(covered); }
  double mean_log() const { return sum_log / static_cast<double>(trials); }
  double se_mean_log() const {
    const double n = static_cast<double>(trials);
    const double var = (sum_log2 - sum_log * sum_log / n) / (n - 1.0);
    return std::sqrt(var / n);
  }
};

double binomial_sigma(double p, long trials) { return std::sqrt(p * (1.0 - p) / static_cast<double>(trials)); }

/// Three binomial standard errors of a coverage estimate from `trials` at level p.
double coverage_tolerance(double p, long trials) { return 3.0 * binomial_sigma(p, trials); }

/// Coverage of a level-p Wald interval of a normal estimate made f times as wide:
/// 2 Phi(f z) - 1, z = Phi^-1((1 + p) / 2). At p = 0.95: 0.922 for f = 0.9, 0.969 for 1.1.
double scaled_wald_coverage(double p, double f) {
  const boost::math::normal normal;
  return 2.0 * boost::math::cdf(normal, f * boost::math::quantile(normal, 0.5 + 0.5 * p)) - 1.0;
}

/// Whether a coverage test at p +- coverage_tolerance(p, trials) sees intervals f times
/// as wide as they should be: their coverage lies beyond the tolerance by two of its own
/// binomial sigmas, so the test fails in at least 97.7 % of such runs. For p = 0.95 and
/// f = 1.1 this needs 2801 trials; f = 0.9, 1839.
bool sees_width_error(double p, double f, long trials) {
  const double shifted = scaled_wald_coverage(p, f);
  return std::fabs(shifted - p) >= coverage_tolerance(p, trials) + 2.0 * binomial_sigma(shifted, trials);
}

/// The coverage test of one term's tally at level p, and the proof that it has power:
/// the same intervals made 10 % narrower or wider must fail it.
void expect_coverage(const Tally& t, double p, const std::string& what) {
  const double tolerance = coverage_tolerance(p, t.trials);
  EXPECT_NEAR(t.coverage(), p, tolerance) << what;
  EXPECT_LT(t.rate(t.covered_narrow), p - tolerance) << what << ": 10 % narrower intervals would pass";
  EXPECT_GT(t.rate(t.covered_wide), p + tolerance) << what << ": 10 % wider intervals would pass";
  std::cout << what << ": coverage " << t.coverage() << " +- " << tolerance << " (" << t.trials
            << " trials); 10 % narrower " << t.rate(t.covered_narrow) << ", 10 % wider " << t.rate(t.covered_wide)
            << "\n";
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

TEST(FitStatistics, ModelAvarIsTheFiveTermSum) {
  // The synthetic curves' truth, stated here independently of core/noise_model.cpp:
  // 3 Q^2 / tau^2 + N^2 / tau + (2 ln 2 / pi) B^2 + K^2 tau / 3 + R^2 tau^2 / 2.
  NoiseCoefficients c = arw_bias_rrw();
  c.Q = 3e-6;
  c.R = 1e-7;
  for (double tau : {0.01, 0.3, 7.0, 150.0, 2000.0}) {
    const double expected = 3.0 * c.Q * c.Q / (tau * tau) + c.N * c.N / tau +
                            2.0 * std::log(2.0) / M_PI * c.B * c.B + c.K * c.K * tau / 3.0 +
                            c.R * c.R * tau * tau / 2.0;
    EXPECT_NEAR(model::avar(c, tau) / expected, 1.0, 1e-14) << "tau " << tau;
  }
}

TEST(FitStatistics, TheCoverageTestsCanSeeATenPercentWidthError) {
  // The design of the trial counts below (sees_width_error): a coverage test at
  // +-3 binomial sigma fails intervals 10 % too wide or too narrow in >= 97.7 % of runs.
  EXPECT_TRUE(sees_width_error(0.95, kWide, 3000));
  EXPECT_TRUE(sees_width_error(0.95, kNarrow, 3000));
  EXPECT_FALSE(sees_width_error(0.95, kWide, 400));  // the former count could not
}

TEST(FitStatistics, IndependentCurvesCoverTheTruth) {
  // 3000 curves of N + B + K whose points are independent chi-squares: with the taus
  // (correctly, here) treated as independent, each 95 % interval must cover the truth in
  // 0.95 +- 3 sqrt(0.95 * 0.05 / 3000) = 0.95 +- 0.012 of the trials, and the same
  // intervals made 10 % narrower or wider must not (expect_coverage).
  const NoiseCoefficients c = arw_bias_rrw();
  const std::vector terms{NoiseTerm::N, NoiseTerm::B, NoiseTerm::K};
  boost::random::mt19937_64 rng(20240601);
  constexpr long kTrials = 3000;
  Tally tally[5];
  for (long t = 0; t < kTrials; ++t) {
    const FitResult r = fit(independent_curve(c, 600001, rng), fixed_terms(terms, TauCorrelation::ignored));
    for (auto term : terms) tally[static_cast<int>(term)].add(r[term], c[term]);
  }
  for (auto term : terms) expect_coverage(tally[static_cast<int>(term)], 0.95, std::string(symbol(term)));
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
  // kRecordTrials simulated 328 s records of Q + N + K at 100 Hz, OADEV on the octave
  // grid, whose points are correlated (about 0.5 between white-FM octaves, 0.9 between
  // RW-FM ones). With the correlation modelled (the default) coverage is
  // 0.95 +- 3 binomial sigmas for every term, and 10 % narrower or wider intervals
  // would fail that (expect_coverage); treating the points as independent makes the
  // intervals too short, with coverage below 0.95 - 3 sigmas for N and K. The measured
  // coverages are printed (README, "Correlated taus", quotes them).
  NoiseCoefficients c;
  c.Q = 3e-6;   // rad
  c.N = 1e-4;   // rad/sqrt(s)
  c.K = 2e-5;   // rad/s^1.5: crossover with N at 8.7 s
  const std::vector terms{NoiseTerm::Q, NoiseTerm::N, NoiseTerm::K};
  boost::random::mt19937_64 rng(7);
  constexpr long kRecordTrials = 3000;
  ASSERT_TRUE(sees_width_error(0.95, kWide, kRecordTrials) && sees_width_error(0.95, kNarrow, kRecordTrials));
  Tally modelled[5], ignored[5];
  for (long t = 0; t < kRecordTrials; ++t) {
    const FitInput in = record_curve(c, 1L << 15, rng);
    const FitResult rm = fit(in, fixed_terms(terms, TauCorrelation::modelled));
    const FitResult ri = fit(in, fixed_terms(terms, TauCorrelation::ignored));
    EXPECT_TRUE(rm.correlation_modelled);
    for (auto term : terms) {
      modelled[static_cast<int>(term)].add(rm[term], c[term]);
      ignored[static_cast<int>(term)].add(ri[term], c[term]);
    }
  }
  const double tolerance = coverage_tolerance(0.95, kRecordTrials);
  for (auto term : terms) expect_coverage(modelled[static_cast<int>(term)], 0.95, "modelled " + std::string(symbol(term)));
  for (auto term : terms)
    std::cout << "ignored " << symbol(term) << ": coverage " << ignored[static_cast<int>(term)].coverage() << "\n";
  for (auto term : {NoiseTerm::N, NoiseTerm::K})
    EXPECT_LT(ignored[static_cast<int>(term)].coverage(), 0.95 - tolerance) << symbol(term);
}

namespace {

/// The automatic selection (taus' correlation ignored, as the points are independent)
/// on `curves` pure-ARW curves from `seed`: curves with any spurious term, and how
/// often each candidate entered.
struct SpuriousCount {
  long curves = 0;
  long any = 0;
  std::array<long, 5> per_term{};
  double rate() const { return static_cast<double>(any) / static_cast<double>(curves); }
  double rate(NoiseTerm t) const {
    return static_cast<double>(per_term[static_cast<std::size_t>(t)]) / static_cast<double>(curves);
  }
};

FitOptions automatic(double selection_z) {
  FitOptions o;
  o.tau_correlation = TauCorrelation::ignored;
  o.selection_z = selection_z;
  return o;
}

SpuriousCount spurious_terms(double selection_z, long curves, std::uint64_t seed) {
  boost::random::mt19937_64 rng(seed);
  NoiseCoefficients arw;
  arw.N = 1e-4;
  SpuriousCount n;
  for (long t = 0; t < curves; ++t) {
    const FitResult r = fit(independent_curve(arw, 60001, rng), automatic(selection_z));
    EXPECT_TRUE(r[NoiseTerm::N].fitted);
    bool any = false;
    for (auto term : {NoiseTerm::Q, NoiseTerm::B, NoiseTerm::K, NoiseTerm::R}) {
      n.per_term[static_cast<std::size_t>(term)] += r[term].fitted ? 1 : 0;
      any |= r[term].fitted;
    }
    ++n.curves;
    n.any += any ? 1 : 0;
  }
  return n;
}

/// The spurious-term rates recorded by DISABLED_RecordTheSpuriousTermBaseline (below):
/// 6000 curves per threshold from seed 310, a run independent of the test's own (seed 31).
/// test_curves: the test's own run, enough to see the rate doubled (see the test).
struct SpuriousBaseline {
  double selection_z;
  long curves;
  long any;
  long test_curves;
};
constexpr SpuriousBaseline kSpuriousBaseline[] = {{2.0, 6000, 176, 2000}, {1.0, 6000, 1845, 500}};  // 2.9 %, 30.8 %

}  // namespace

TEST(FitStatistics, DISABLED_RecordTheSpuriousTermBaseline) {
  // Prints kSpuriousBaseline's counts. Run (about 15 s in Release):
  //   build/release/tests/test_analysis --gtest_also_run_disabled_tests
  //       --gtest_filter='FitStatistics.DISABLED_RecordTheSpuriousTermBaseline'
  for (double z : {2.0, 1.0}) {
    const SpuriousCount n = spurious_terms(z, 6000, 310);
    std::cout << "{" << z << ", " << n.curves << ", " << n.any << "},  // rate " << n.rate() << "; Q "
              << n.rate(NoiseTerm::Q) << ", B " << n.rate(NoiseTerm::B) << ", K " << n.rate(NoiseTerm::K) << ", R "
              << n.rate(NoiseTerm::R) << "\n";
  }
}

TEST(FitStatistics, SpuriousTermRateMatchesItsBaseline) {
  // Pure-ARW curves: the share of fits with any spurious term must match the recorded
  // baseline within 3 standard errors of the difference of two independent binomial
  // estimates, sqrt(p (1 - p) (1 / n_baseline + 1 / n)): two-sided, so a selection that
  // keeps too many spurious terms fails, and one that has stopped adding terms too.
  // 2000 curves are enough to see the rate doubled at z = 2 (2.9 % -> 5.8 %), 500 at
  // z = 1 (checked below with the power rule of sees_width_error: the doubled rate lies
  // beyond the tolerance by two of its own sigmas).
  // Independent of the baseline: each candidate enters at most at the rate of a
  // one-sided test of a = 0, P(z_a >= selection_z) = Phi(-selection_z) for a Gaussian
  // z, plus 3 binomial sigmas (they are fewer: a candidate must also lower chi2 most).
  for (const SpuriousBaseline& b : kSpuriousBaseline) {
    const long curves = b.test_curves;
    const SpuriousCount n = spurious_terms(b.selection_z, curves, 31);
    const double pb = static_cast<double>(b.any) / static_cast<double>(b.curves);
    const auto sigma = [&](double p) {
      return std::sqrt(p * (1.0 - p) * (1.0 / static_cast<double>(b.curves) + 1.0 / static_cast<double>(curves)));
    };
    EXPECT_NEAR(n.rate(), pb, 3.0 * sigma(pb)) << "selection_z " << b.selection_z;
    EXPECT_GE(pb, 3.0 * sigma(pb) + 2.0 * sigma(2.0 * pb)) << "cannot see a doubled rate at z " << b.selection_z;
    const double one_sided = boost::math::cdf(boost::math::complement(boost::math::normal(), b.selection_z));
    for (auto term : {NoiseTerm::Q, NoiseTerm::B, NoiseTerm::K, NoiseTerm::R})
      EXPECT_LE(n.rate(term), one_sided + 3.0 * binomial_sigma(one_sided, curves))
          << symbol(term) << " at selection_z " << b.selection_z;
    std::cout << "selection_z " << b.selection_z << ": spurious " << n.rate() << " (baseline " << pb << " +- "
              << 3.0 * sigma(pb) << "); Q " << n.rate(NoiseTerm::Q) << ", B " << n.rate(NoiseTerm::B) << ", K "
              << n.rate(NoiseTerm::K) << ", R " << n.rate(NoiseTerm::R) << " (one-sided test " << one_sided << ")\n";
  }
}

TEST(FitStatistics, AutomaticSelectionFindsAResolvedTerm) {
  // ARW + RRW curves with the crossover at 8.7 s (a decade of K-dominated taus, K far
  // above either threshold): K may be missed only when the noise makes R, collinear
  // with K over that decade, fit better; at most 5 % of the curves (a design bound:
  // 1.3 % are seen at z = 2).
  for (double z : {2.0, 1.0}) {
    boost::random::mt19937_64 rng(31);
    constexpr long kTrials = 300;
    NoiseCoefficients arw_rrw;
    arw_rrw.N = 1e-4;
    arw_rrw.K = 2e-5;
    long found_k = 0;
    for (long t = 0; t < kTrials; ++t)
      found_k += fit(independent_curve(arw_rrw, 60001, rng), automatic(z))[NoiseTerm::K].fitted ? 1 : 0;
    EXPECT_GE(static_cast<double>(found_k) / kTrials, 0.95) << "selection_z " << z;
  }
}
