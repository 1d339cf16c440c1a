// fit_record: the rate ramp from the record's least-squares trend, its standard error
// from the noise model (analysis/src/fit_record.cpp), and the decision to keep R.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <numbers>
#include <vector>

#include <boost/math/quadrature/gauss_kronrod.hpp>
#include <boost/random/mersenne_twister.hpp>
#include <boost/random/normal_distribution.hpp>

#include "gyronoise/analysis/allan.hpp"
#include "gyronoise/analysis/fit.hpp"
#include "gyronoise/analysis/phase.hpp"

using namespace gyronoise;
using namespace gyronoise::analysis;

namespace {

/// Least-squares slope weights w_i = (t_i - tbar) / Sxx of n rate samples at tau0.
std::vector<double> slope_weights(long n, double tau0) {
  const double tbar = 0.5 * static_cast<double>(n - 1) * tau0;
  double sxx = 0.0;
  for (long i = 0; i < n; ++i) sxx += std::pow(static_cast<double>(i) * tau0 - tbar, 2);
  std::vector<double> w(static_cast<std::size_t>(n));
  for (long i = 0; i < n; ++i) w[static_cast<std::size_t>(i)] = (static_cast<double>(i) * tau0 - tbar) / sxx;
  return w;
}

struct Record {
  std::vector<double> phase;
  FitInput input;
};

/// White rate noise N, rate random walk K (point-sampled) and a ramp R t, as phase with
/// its octave OADEV curve (the fit's usual input).
Record make_record(double n_coef, double k_coef, double ramp, long n, double tau0, unsigned seed) {
  boost::random::mt19937_64 rng(seed);
  boost::random::normal_distribution<double> normal;
  std::vector<double> rate(static_cast<std::size_t>(n));
  double walk = 0.0;
  for (long i = 0; i < n; ++i) {
    walk += k_coef * std::sqrt(tau0) * normal(rng);
    rate[static_cast<std::size_t>(i)] =
        n_coef / std::sqrt(tau0) * normal(rng) + walk + ramp * static_cast<double>(i) * tau0;
  }
  Record r;
  r.phase = phase_from_rate(rate, tau0);
  const AllanCurve curve = allan(Estimator::oadev, r.phase, tau0, {});
  r.input.points = curve.points;
  r.input.estimator = Estimator::oadev;
  r.input.n_phase_points = static_cast<long>(r.phase.size());
  r.input.tau0 = tau0;
  return r;
}

bool has_note(const FitResult& r, FitNoteCode code) {
  for (const auto& n : r.notes)
    if (n.code == code) return true;
  return false;
}

}  // namespace

TEST(FitRecord, SlopeVarianceOfWhiteAndAngleNoiseIsTheDirectSum) {
  // Independent check of the closed forms: sum w_i^2 N^2 / tau0 for white rate noise;
  // for white angle noise of variance Q^2 the weights on the phase points are the
  // differences of the w_i over tau0, summed here directly.
  const long n = 5000;
  const double tau0 = 0.01;
  const std::vector<double> w = slope_weights(n, tau0);
  double sum_w2 = 0.0, sum_c2 = 0.0;
  for (long j = 0; j <= n; ++j) {
    const double before = j >= 1 ? w[static_cast<std::size_t>(j - 1)] : 0.0;
    const double after = j < n ? w[static_cast<std::size_t>(j)] : 0.0;
    sum_c2 += std::pow((before - after) / tau0, 2);
    if (j < n) sum_w2 += after * after;
  }
  NoiseCoefficients white;
  white.N = 3e-4;
  EXPECT_NEAR(rate_slope_variance(white, n, tau0) / (white.N * white.N / tau0 * sum_w2), 1.0, 1e-9);
  NoiseCoefficients angle;
  angle.Q = 2e-5;
  EXPECT_NEAR(rate_slope_variance(angle, n, tau0) / (angle.Q * angle.Q * sum_c2), 1.0, 1e-9);
}

TEST(FitRecord, SlopeVarianceOfARandomWalkIsTheMinCovarianceSum) {
  // Var = K^2 tau0 sum_k (sum_{i>=k} w_i)^2 for a walk point-sampled at i tau0 (covariance
  // K^2 tau0 min(i, j)); the closed form 1.2 K^2 / T is its continuous limit, O(1/n) away.
  const long n = 20000;
  const double tau0 = 0.01;
  const std::vector<double> w = slope_weights(n, tau0);
  double tail = 0.0, sum = 0.0;
  for (long k = n - 1; k >= 0; --k) {
    tail += w[static_cast<std::size_t>(k)];
    sum += tail * tail;
  }
  NoiseCoefficients c;
  c.K = 1e-5;
  EXPECT_NEAR(rate_slope_variance(c, n, tau0) / (c.K * c.K * tau0 * sum), 1.0, 5.0 / static_cast<double>(n) * 10.0);
}

TEST(FitRecord, FlickerSlopeVarianceIsTheSpectralIntegral) {
  // 36 B^2 / (pi T^2) int_0^inf (x cos x - sin x)^2 / x^5 dx: the integral computed here
  // by Gauss-Kronrod over [0, 200] plus its tail int cos^2 / x^3 ~ 1 / (4 * 200^2).
  const double integral =
      boost::math::quadrature::gauss_kronrod<double, 61>::integrate(
          [](double x) {
            if (x < 1e-3) return x / 9.0;  // (x cos x - sin x) ~ -x^3 / 3
            const double g = x * std::cos(x) - std::sin(x);
            return g * g / std::pow(x, 5);
          },
          0.0, 200.0, 15, 1e-12) +
      1.0 / (4.0 * 200.0 * 200.0);
  EXPECT_NEAR(integral, 0.25, 1e-5);
  const long n = 100000;
  const double tau0 = 0.01, T = static_cast<double>(n) * tau0;
  NoiseCoefficients c;
  c.B = 4e-5;
  EXPECT_NEAR(rate_slope_variance(c, n, tau0) / (36.0 * c.B * c.B * integral / (std::numbers::pi * T * T)), 1.0, 1e-4);
}

TEST(FitRecord, ARampAboveARandomWalkIsResolvedFromTheTrend) {
  // White noise, a random walk (above N from sqrt(3) N / K = 17 s) and a ramp that
  // dominates it at the longest taus (the crossover 2 K^2 / (3 R^2) = 0.67 s is far below
  // T / 4): R from the trend, its interval covering the truth, and K no longer inflated
  // by the ramp. Fixed seed; the record's |slope| / se is about R T^0.5 / (1.1 K) = 29.
  const double N = 1e-3, K = 1e-4, R = 1e-4;
  const Record rec = make_record(N, K, R, 100000, 0.01, 7);
  const FitResult r = fit_record(rec.input, rec.phase);
  ASSERT_TRUE(r[NoiseTerm::R].fitted);
  EXPECT_TRUE(has_note(r, FitNoteCode::ramp_from_record));
  EXPECT_LE(r[NoiseTerm::R].ci_low, R);
  EXPECT_GE(r[NoiseTerm::R].ci_high, R);
  EXPECT_GT(r[NoiseTerm::R].z_score, 2.0);
  ASSERT_TRUE(r[NoiseTerm::K].fitted);
  // The ramp no longer moves K: fit_record's K on the ramped record is within 25 % of K
  // fitted on the curve of the same noise without the ramp (same seed, same draws; that
  // K is itself 0.54 of the truth on this one record, inside its interval), while the
  // curve of the ramped record alone gives a K several times larger.
  const Record plain = make_record(N, K, 0.0, 100000, 0.01, 7);
  const double k_plain = fit(plain.input)[NoiseTerm::K].value;
  EXPECT_NEAR(r[NoiseTerm::K].value / k_plain, 1.0, 0.25);
  EXPECT_GT(fit(rec.input)[NoiseTerm::K].value, 2.0 * k_plain);
}

TEST(FitRecord, NoRampNoR) {
  // The same noise without a ramp: the trend is not significant (|slope| / se below
  // 2 selection_z happens with probability 95.4 %; fixed seed), R is left out and said so.
  const Record rec = make_record(1e-3, 1e-4, 0.0, 100000, 0.01, 7);
  const FitResult r = fit_record(rec.input, rec.phase);
  EXPECT_FALSE(r[NoiseTerm::R].fitted);
  EXPECT_TRUE(has_note(r, FitNoteCode::ramp_not_resolved));
}

TEST(FitRecord, OtherMethodsAndTermListsWithoutRAreTheCurveFit) {
  const Record rec = make_record(1e-3, 1e-5, 1e-5, 20000, 0.01, 3);
  for (FitMethod m : {FitMethod::slopes, FitMethod::unweighted}) {
    FitOptions o;
    o.method = m;
    const FitResult a = fit_record(rec.input, rec.phase, o), b = fit(rec.input, o);
    for (auto t : kAllTerms) EXPECT_EQ(a[t].value, b[t].value) << name(m) << " " << symbol(t);
  }
  FitOptions listed;
  listed.terms = {NoiseTerm::N, NoiseTerm::K};
  const FitResult a = fit_record(rec.input, rec.phase, listed), b = fit(rec.input, listed);
  for (auto t : kAllTerms) EXPECT_EQ(a[t].value, b[t].value) << symbol(t);
}

namespace {

/// A fitted term of value c whose squared coefficient a = c^2 has z = a / se(a), with
/// the interval fill_terms gives it at 95 %: c +- q se(a) / (2 c).
TermEstimate fitted_term(NoiseTerm term, double c, double z) {
  const double q = 1.959963984540054;
  TermEstimate t;
  t.term = term;
  t.fitted = t.has_interval = true;
  t.value = c;
  t.z_score = z;
  const double se_c = c * c / z / (2.0 * c);
  t.ci_low = c - q * se_c;
  t.ci_high = c + q * se_c;
  return t;
}

}  // namespace

TEST(FitRecord, SlopeDegreesOfFreedomOfOneUncertainTermAreTwiceItsZSquared) {
  // One term: V = v a, Var(V) = v^2 se(a)^2, so Satterthwaite's 2 V^2 / Var(V) = 2 z^2
  // whatever the term's weight v in the slope's variance; a term with z < 1 counts as
  // uncertain by its own size (se(a) capped at a), i.e. nu = 2.
  const long n = 720000;
  const double tau0 = 0.01;
  for (const auto& [term, c] : {std::pair{NoiseTerm::K, 1e-4}, std::pair{NoiseTerm::N, 1e-3},
                                std::pair{NoiseTerm::B, 3e-5}}) {
    for (const auto& [z, nu] : {std::pair{0.5, 2.0}, std::pair{1.0, 2.0}, std::pair{2.0, 8.0},
                                std::pair{10.0, 200.0}}) {
      FitResult model;
      model.terms[static_cast<std::size_t>(term)] = fitted_term(term, c, z);
      EXPECT_NEAR(rate_slope_degrees_of_freedom(model, n, tau0) / nu, 1.0, 1e-9) << symbol(term) << " z " << z;
    }
  }
}

TEST(FitRecord, TwoEqualUncertainSharesOfTheSlopeVarianceDoubleItsDegreesOfFreedom) {
  // N and K chosen to give the slope the same variance v a each, both with z: V = 2 v a,
  // Var(V) = 2 (v a / z)^2, so nu = 4 z^2: independent errors average out.
  const long n = 720000;
  const double tau0 = 0.01;
  NoiseCoefficients unit_k;
  unit_k.K = 1.0;
  const double share = rate_slope_variance(NoiseCoefficients{.N = 1e-3}, n, tau0);
  const double k = std::sqrt(share / rate_slope_variance(unit_k, n, tau0));
  for (double z : {1.5, 3.0, 6.0}) {
    FitResult model;
    model.terms[static_cast<std::size_t>(NoiseTerm::N)] = fitted_term(NoiseTerm::N, 1e-3, z);
    model.terms[static_cast<std::size_t>(NoiseTerm::K)] = fitted_term(NoiseTerm::K, k, z);
    EXPECT_NEAR(rate_slope_degrees_of_freedom(model, n, tau0) / (4.0 * z * z), 1.0, 1e-9) << z;
  }
}

TEST(FitRecord, SlopeDegreesOfFreedomAreInfiniteWithoutUncertainTerms) {
  FitResult model;
  TermEstimate t = fitted_term(NoiseTerm::K, 1e-4, 2.0);
  t.has_interval = false;
  model.terms[static_cast<std::size_t>(NoiseTerm::K)] = t;
  EXPECT_TRUE(std::isinf(rate_slope_degrees_of_freedom(model, 1000, 0.01)));
  EXPECT_TRUE(std::isinf(rate_slope_degrees_of_freedom(FitResult{}, 1000, 0.01)));
}

TEST(FitRecord, ATermFittedAtZeroLeavesTheSlopeDegreesOfFreedomAlone) {
  // K estimated at 0 with an upper bound (an absent random walk): its a is bounded at
  // 0 and adds nothing to V, so neither to Var(V) (the cap min(se(a), a)).
  const long n = 720000;
  const double tau0 = 0.01;
  FitResult model;
  model.terms[static_cast<std::size_t>(NoiseTerm::N)] = fitted_term(NoiseTerm::N, 1e-3, 3.0);
  const double alone = rate_slope_degrees_of_freedom(model, n, tau0);
  EXPECT_NEAR(alone, 18.0, 1e-9);
  TermEstimate k;
  k.term = NoiseTerm::K;
  k.fitted = k.has_interval = true;
  k.ci_high = 1e-5;  // sqrt(q se(a)) at a = 0
  model.terms[static_cast<std::size_t>(NoiseTerm::K)] = k;
  EXPECT_EQ(rate_slope_degrees_of_freedom(model, n, tau0), alone);
}

TEST(FitRecord, TheRampIntervalUsesStudentsTForItsEstimatedStandardError) {
  // The record of ARampAboveARandomWalkIsResolvedFromTheTrend: its K comes from a
  // 1000 s record, so se(b) has finite degrees of freedom and R's half-width is t_nu se
  // with t_nu above the normal 1.96 (se = |b| / (2 z_score), z_score = |b| / (2 se)).
  const Record rec = make_record(1e-3, 1e-4, 1e-4, 100000, 0.01, 7);
  const FitResult r = fit_record(rec.input, rec.phase);
  const TermEstimate& ramp = r[NoiseTerm::R];
  ASSERT_TRUE(ramp.fitted && ramp.has_interval && ramp.resolved);
  const double se = ramp.value / (2.0 * ramp.z_score);
  const double quantile = (ramp.ci_high - ramp.value) / se;
  EXPECT_GT(quantile, 1.959963984540054 * 1.001);
  EXPECT_LT(quantile, 12.71);  // t_1's 97.5 % quantile: nu >= 1 here
}

TEST(FitRecord, TheNullModelTakesAWeakTermAtItsOneSidedBound) {
  // K with z = a / se(a) < 1 enters the keep test's variance at a + z_p se(a) (z_p =
  // 1.645 at 95 %) and adds no degrees-of-freedom term; an N with z >= 1 enters at its
  // estimate with Satterthwaite's 2 z^2 (the only uncertain term). Independent of the
  // code: v a for each term from rate_slope_variance at the coefficient itself.
  const long n = 720000;
  const double tau0 = 0.01;
  const double z_p = 1.6448536269514722;
  FitResult model;
  model.terms[static_cast<std::size_t>(NoiseTerm::N)] = fitted_term(NoiseTerm::N, 1e-3, 3.0);
  const double c_k = 2e-5, z_k = 0.4;
  model.terms[static_cast<std::size_t>(NoiseTerm::K)] = fitted_term(NoiseTerm::K, c_k, z_k);
  const double v_n = rate_slope_variance(NoiseCoefficients{.N = 1e-3}, n, tau0);
  NoiseCoefficients k_only;
  k_only.K = c_k;
  const double v_k = rate_slope_variance(k_only, n, tau0);  // v a_K
  const SlopeNullModel null = rate_slope_null_model(model, n, tau0);
  EXPECT_NEAR(null.variance / (v_n + v_k * (1.0 + z_p / z_k)), 1.0, 1e-9);
  // Satterthwaite over N alone: 2 V^2 / (v_n / 3)^2.
  EXPECT_NEAR(null.degrees_of_freedom / (2.0 * null.variance * null.variance / std::pow(v_n / 3.0, 2)), 1.0, 1e-9);
  // The interval's variance is the estimate's, below the null's.
  EXPECT_LT(rate_slope_variance(model.coefficients(), n, tau0), null.variance);
}

TEST(FitRecord, TheNullModelOfResolvedTermsIsTheEstimate) {
  // Every term with z >= 1: the null model is the fitted one, its degrees of freedom
  // those of the interval.
  const long n = 720000;
  const double tau0 = 0.01;
  FitResult model;
  model.terms[static_cast<std::size_t>(NoiseTerm::N)] = fitted_term(NoiseTerm::N, 1e-3, 3.0);
  model.terms[static_cast<std::size_t>(NoiseTerm::K)] = fitted_term(NoiseTerm::K, 1e-5, 1.5);
  const SlopeNullModel null = rate_slope_null_model(model, n, tau0);
  EXPECT_NEAR(null.variance / rate_slope_variance(model.coefficients(), n, tau0), 1.0, 1e-12);
  EXPECT_NEAR(null.degrees_of_freedom / rate_slope_degrees_of_freedom(model, n, tau0), 1.0, 1e-12);
}

TEST(FitRecord, ARandomWalkFittedAtZeroStillCountsInTheNullModel) {
  // K at a = 0 with its upper end sqrt(q se(a)) (q = 1.96, fill_terms): the estimate
  // says no walk, the null model takes z_p se(a) of one.
  const long n = 720000;
  const double tau0 = 0.01;
  FitResult model;
  TermEstimate k;
  k.term = NoiseTerm::K;
  k.fitted = k.has_interval = true;
  k.ci_high = 1e-5;
  model.terms[static_cast<std::size_t>(NoiseTerm::K)] = k;
  NoiseCoefficients unit;
  unit.K = 1.0;
  const double se_a = k.ci_high * k.ci_high / 1.959963984540054;
  const SlopeNullModel null = rate_slope_null_model(model, n, tau0);
  EXPECT_NEAR(null.variance / (rate_slope_variance(unit, n, tau0) * 1.6448536269514722 * se_a), 1.0, 1e-9);
  EXPECT_TRUE(std::isinf(null.degrees_of_freedom));
  EXPECT_EQ(rate_slope_variance(model.coefficients(), n, tau0), 0.0);
}

TEST(FitRecord, SpuriousRampRateIsAtMostTheSelectionsStatedRate) {
  // No ramp: white rate noise and a random walk that is nearly all of the slope's
  // variance but that a 1000 s record fixes only roughly, its K often fitted at or near
  // 0 (the consumer_rrw_2h situation, small). The keep test's size is at most
  // 2 (1 - Phi(2)) = 4.55 % at the default selection_z (fit_record.cpp, the null
  // model). Over 300 independent records (fixed seeds) a rule exactly at that rate
  // exceeds its binomial 95 % upper limit, rate + 1.645 sqrt(rate (1 - rate) / 300) =
  // 19.6 records, with probability 5 %; the null model measured 5/300 here (1.7 %: the
  // chance of 20 or more is below 1e-6). The estimate plugged in (the rule before the
  // null model) measured 20/300 on these records, and fails.
  constexpr int kRecords = 300;
  const double stated = 2.0 * (1.0 - 0.9772498680518208);
  int kept = 0;
  for (int i = 0; i < kRecords; ++i) {
    const Record rec = make_record(1e-3, 2.5e-5, 0.0, 100000, 0.01, 1000u + static_cast<unsigned>(i));
    if (fit_record(rec.input, rec.phase)[NoiseTerm::R].fitted) ++kept;
  }
  const double limit = stated + 1.645 * std::sqrt(stated * (1.0 - stated) / kRecords);
  std::cout << "spurious R in " << kept << " of " << kRecords << " records (limit " << limit * kRecords << ")\n";
  EXPECT_LE(static_cast<double>(kept) / kRecords, limit);
}
