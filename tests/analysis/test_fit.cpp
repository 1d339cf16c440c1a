// The fit methods on exact model curves: recovery, each method's defining formula,
// term selection, non-negativity, EDF re-weighting and degenerate input.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

#include <boost/math/special_functions/digamma.hpp>
#include <boost/random/chi_squared_distribution.hpp>
#include <boost/random/mersenne_twister.hpp>

#include "fit_support.hpp"
#include "gyronoise/analysis/edf.hpp"
#include "gyronoise/analysis/fit.hpp"
#include "gyronoise/core/error.hpp"
#include "gyronoise/core/noise_model.hpp"

using namespace gyronoise;
using namespace gyronoise::analysis;

namespace {

using test::dominant_alpha;

/// Mean of ln(s / sigma^2) for a chi-square estimate s with nu EDF (docs/theory.md s.4).
double log_bias(double nu) { return boost::math::digamma(nu / 2.0) - std::log(nu / 2.0); }

/// The model curve of c on an octave grid of an N-point record (OADEV), each point with
/// the Greenhall-Riley EDF of its dominant noise type. With log_mean, each AVAR is the
/// mean of ln of its estimate, sigma^2 exp(bias(nu)): what the bias-corrected weighted
/// fit models, so that it must return c exactly. Without, the AVAR itself (for the
/// methods that do not correct the log bias).
FitInput model_curve(const NoiseCoefficients& c, bool log_mean, long n = 60001, double tau0 = 0.01,
                     RampModel ramp = RampModel::random_walk_equivalent) {
  FitInput in;
  in.n_phase_points = n;
  in.tau0 = tau0;
  for (long m = 1; 2 * m + 1 <= n && m <= (n - 1) / 4; m *= 2) {
    AllanPoint p;
    p.m = m;
    p.tau_s = static_cast<double>(m) * tau0;
    p.alpha = dominant_alpha(c, p.tau_s);
    p.edf = edf(Estimator::oadev, p.alpha, m, n);
    p.deviation = model::adev(c, p.tau_s);
    in.points.push_back(p);
  }
  // With a deterministic ramp, where it dominates the EDF is the noise's scatter around
  // it (the scatter model's, as the fit computes it), not a noise type's.
  if (c.R > 0.0 && ramp == RampModel::deterministic) {
    const PointScatterModel scatter = point_scatter_model(in, c, ramp);
    for (std::size_t j = 0; j < in.points.size(); ++j) {
      const double tau = in.points[j].tau_s;
      bool ramp_dominates = true;
      for (auto t : {NoiseTerm::Q, NoiseTerm::N, NoiseTerm::B, NoiseTerm::K})
        ramp_dominates = ramp_dominates && c.R * c.R * model::basis(NoiseTerm::R, tau) > c[t] * c[t] * model::basis(t, tau);
      if (ramp_dominates) in.points[j].edf = scatter.edf[j];
    }
  }
  for (auto& p : in.points)
    p.deviation = model::adev(c, p.tau_s) * (log_mean ? std::exp(0.5 * log_bias(p.edf)) : 1.0);
  return in;
}
FitInput log_mean_curve(const NoiseCoefficients& c, long n = 60001) { return model_curve(c, true, n); }
FitInput exact_curve(const NoiseCoefficients& c, long n = 60001) { return model_curve(c, false, n); }

FitOptions with_terms(FitMethod method, std::vector<NoiseTerm> terms) {
  FitOptions o;
  o.method = method;
  o.terms = std::move(terms);
  return o;
}

// A MEMS-like gyro (the seed paper's Table 3 order of magnitude, scaled so that all three
// terms show on a 600 s, 100 Hz record).
NoiseCoefficients mems() {
  NoiseCoefficients c;
  c.N = from_conventional(NoiseTerm::N, 0.3);    // deg/sqrt(h)
  c.B = from_conventional(NoiseTerm::B, 4.0);    // deg/h
  c.K = from_conventional(NoiseTerm::K, 40.0);   // deg/h/sqrt(h)
  return c;
}

}  // namespace

TEST(FitMethodNames, RoundTripAndRejectUnknown) {
  for (auto m : {FitMethod::ceres, FitMethod::nlopt, FitMethod::slopes, FitMethod::paper,
                 FitMethod::unweighted})
    EXPECT_EQ(parse_fit_method(name(m)), m);
  EXPECT_THROW(parse_fit_method("lsq"), InputError);
}

TEST(FitOptions, ValidateNamesTheOption) {
  FitOptions o;
  o.confidence = 1.0;
  try {
    o.validate();
    FAIL() << "confidence 1 accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.context().key, "confidence");
  }
  o = {};
  o.terms = std::vector{NoiseTerm::N, NoiseTerm::N};
  EXPECT_THROW(o.validate(), InputError);
  o = {};
  o.terms = std::vector<NoiseTerm>{};
  EXPECT_THROW(o.validate(), InputError);
  o = {};
  o.max_reweight_iterations = 0;
  EXPECT_THROW(o.validate(), InputError);
}

TEST(FitCeres, RecoversExactModelCurve) {
  // The log-mean curve has chi2 = 0 at the truth; the fit must find it to solver precision.
  const NoiseCoefficients c = mems();
  const FitInput in = log_mean_curve(c);
  const FitResult r = fit(in, with_terms(FitMethod::ceres, {NoiseTerm::N, NoiseTerm::B, NoiseTerm::K}));
  for (auto t : {NoiseTerm::N, NoiseTerm::B, NoiseTerm::K}) {
    ASSERT_TRUE(r[t].fitted) << symbol(t);
    EXPECT_NEAR(r[t].value / c[t], 1.0, 1e-6) << symbol(t);
    EXPECT_TRUE(r[t].has_interval);
    EXPECT_LT(r[t].ci_low, r[t].value);
    EXPECT_GT(r[t].ci_high, r[t].value);
  }
  EXPECT_FALSE(r[NoiseTerm::Q].fitted);
  EXPECT_FALSE(r[NoiseTerm::R].fitted);
  // The raw residuals ln(measured/model) are the log biases; chi2 is 0.
  ASSERT_EQ(r.residuals.size(), in.points.size());
  for (std::size_t j = 0; j < in.points.size(); ++j)
    EXPECT_NEAR(r.residuals[j], log_bias(in.points[j].edf), 1e-6);
  EXPECT_LT(r.chi2, 1e-10);
  EXPECT_TRUE(r.correlation_modelled);
}

TEST(FitCeres, RecoversAllFiveTerms) {
  NoiseCoefficients c = mems();
  c.Q = 2e-6;   // rad: white angle noise dominating the first taus
  c.R = 1e-8;   // rad/s^2: ramp showing at the longest taus of a 6000 s record
  const FitResult r = fit(log_mean_curve(c, 600001), with_terms(FitMethod::ceres, {kAllTerms.begin(), kAllTerms.end()}));
  for (auto t : kAllTerms) EXPECT_NEAR(r[t].value / c[t], 1.0, 1e-6) << symbol(t);
}

TEST(FitCeres, AutomaticSelectionKeepsOnlySupportedTerms) {
  NoiseCoefficients arw;
  arw.N = 1e-4;
  const FitResult only_n = fit(log_mean_curve(arw));  // default options: ceres, automatic terms
  EXPECT_TRUE(only_n[NoiseTerm::N].fitted);
  EXPECT_NEAR(only_n[NoiseTerm::N].value / arw.N, 1.0, 1e-6);
  for (auto t : {NoiseTerm::Q, NoiseTerm::B, NoiseTerm::K, NoiseTerm::R})
    EXPECT_FALSE(only_n[t].fitted) << "a pure-ARW curve produced " << symbol(t);

  NoiseCoefficients arw_rrw = arw;
  arw_rrw.K = 2e-5;  // crossover sqrt(3) N / K = 8.7 s, inside the 0.01..82 s curve
  const FitResult both = fit(log_mean_curve(arw_rrw));
  EXPECT_TRUE(both[NoiseTerm::N].fitted);
  EXPECT_TRUE(both[NoiseTerm::K].fitted);
  EXPECT_NEAR(both[NoiseTerm::K].value / arw_rrw.K, 1.0, 1e-6);
  EXPECT_FALSE(both[NoiseTerm::B].fitted);
  EXPECT_FALSE(both[NoiseTerm::Q].fitted);
}

TEST(FitCeres, DeterministicRampHasTheNoisesScatter) {
  // ARW, bias instability and a ramp that takes over at the last octaves of a 2 h record
  // (the shipped rate_ramp gyro), fitted with RampModel::deterministic. The points the
  // ramp dominates carry the EDF of the noise's scatter around the ramp
  // (fit_correlation.hpp), far above RW FM's; with RW FM's log bias R would come out
  // 11 % low. R, not K, is selected; its interval is narrower than with the default.
  NoiseCoefficients c;
  c.N = from_conventional(NoiseTerm::N, 0.5);
  c.B = from_conventional(NoiseTerm::B, 10.0);
  c.R = from_conventional(NoiseTerm::R, 60.0);
  FitOptions deterministic;
  deterministic.ramp_model = RampModel::deterministic;
  const FitInput in = model_curve(c, true, 720001, 0.01, RampModel::deterministic);
  const FitResult r = fit(in, deterministic);
  FitOptions conservative;
  conservative.terms = std::vector{NoiseTerm::N, NoiseTerm::B, NoiseTerm::R};
  deterministic.terms = conservative.terms;
  const double width = fit(in, deterministic)[NoiseTerm::R].ci_high - fit(in, deterministic)[NoiseTerm::R].ci_low;
  const auto wide = fit(log_mean_curve(c, 720001), conservative)[NoiseTerm::R];
  EXPECT_LT(width, 0.75 * (wide.ci_high - wide.ci_low));
  ASSERT_TRUE(r[NoiseTerm::R].fitted);
  EXPECT_NEAR(r[NoiseTerm::R].value / c.R, 1.0, 1e-4);
  EXPECT_FALSE(r[NoiseTerm::K].fitted);
  for (auto t : {NoiseTerm::N, NoiseTerm::B}) EXPECT_NEAR(r[t].value / c[t], 1.0, 1e-4) << symbol(t);
}

TEST(FitCeres, WeaklySupportedTermsAreSaidSo) {
  // The seed paper's gyro on a 600 s record: N is fixed to a fraction of a percent, B and
  // K are not. Every automatic term kept with z < 2 gets a warning naming it; no other.
  NoiseCoefficients c;
  c.N = from_conventional(NoiseTerm::N, 1.72);
  c.B = from_conventional(NoiseTerm::B, 18.89);
  c.K = from_conventional(NoiseTerm::K, 102.28);
  const FitResult r = fit(log_mean_curve(c));
  bool some_weak = false;
  for (auto t : kAllTerms) {
    if (!r[t].fitted) continue;
    bool warned = false;
    double estimate = 0.0;  // before the selection's correction: the note's values[2]
    for (const auto& n : r.notes) {
      if (n.code != FitNoteCode::weakly_supported || n.term != t) continue;
      warned = true;
      ASSERT_EQ(n.values.size(), 3u) << symbol(t);
      estimate = n.values[2];
      EXPECT_NE(message(n).find("corrected for the selection that kept it"), std::string::npos) << message(n);
    }
    EXPECT_EQ(warned, r[t].z_score < 2.0) << symbol(t) << " z " << r[t].z_score;
    EXPECT_EQ(r[t].resolved, !warned) << symbol(t);
    if (!r[t].resolved) {
      // the one-sided bound [0, c (1 + z_p / (2 z))] of the estimate c, z_p = Phi^-1(0.95)
      // = 1.6449 (fit.hpp); the value is c corrected for the selection: 4.4-9.2 % below c
      // for z in [1, 2) at selection_z = 1 (SelectionAdjusted.ShrinksTheEstimateAndGrowsWithIt
      // prints the ratios), so within (0.9, 1) of it
      EXPECT_EQ(r[t].ci_low, 0.0) << symbol(t);
      EXPECT_NEAR(r[t].ci_high / (estimate * (1.0 + 1.6448536269514722 / (2.0 * r[t].z_score))), 1.0, 1e-12);
      EXPECT_LT(r[t].value, estimate) << symbol(t);
      EXPECT_GT(r[t].value, 0.9 * estimate) << symbol(t);
    }
    some_weak |= warned;
  }
  EXPECT_GT(r[NoiseTerm::N].z_score, 2.0);
  EXPECT_TRUE(some_weak) << "B or K should be weak at 600 s";
}

TEST(FitCeres, CoefficientsStayNonNegative) {
  // Pure ARW asked for N, B, K: B and K must end at (not below) zero, with intervals
  // starting at zero.
  NoiseCoefficients arw;
  arw.N = 1e-4;
  const FitResult r = fit(log_mean_curve(arw), with_terms(FitMethod::ceres, {NoiseTerm::N, NoiseTerm::B, NoiseTerm::K}));
  for (auto t : {NoiseTerm::B, NoiseTerm::K}) {
    EXPECT_GE(r[t].value, 0.0);
    EXPECT_LT(r[t].value, 1e-3 * std::sqrt(arw.N * arw.N / 150.0 / model::basis(t, 150.0)));
    EXPECT_EQ(r[t].ci_low, 0.0);
    EXPECT_GT(r[t].ci_high, r[t].value);
  }
  EXPECT_NEAR(r[NoiseTerm::N].value / arw.N, 1.0, 1e-6);
}

TEST(FitCeres, EdfFollowsTheFittedModelsNoiseType) {
  NoiseCoefficients c;
  c.N = 1e-4;
  c.K = 3e-6;
  FitInput in = log_mean_curve(c);
  for (auto& p : in.points) p.alpha = 0, p.edf = edf(Estimator::oadev, 0, p.m, in.n_phase_points);  // wrong at long taus
  const FitResult r = fit(in, with_terms(FitMethod::ceres, {NoiseTerm::N, NoiseTerm::K}));
  ASSERT_EQ(r.alpha.size(), in.points.size());
  for (std::size_t j = 0; j < in.points.size(); ++j) {
    const int expected = dominant_alpha(c, in.points[j].tau_s);
    EXPECT_EQ(r.alpha[j], expected) << "tau " << in.points[j].tau_s;
    EXPECT_DOUBLE_EQ(r.edf[j], edf(Estimator::oadev, expected, in.points[j].m, in.n_phase_points));
  }
  EXPECT_GE(r.reweight_iterations, 2);
}

TEST(FitNlopt, AgreesWithCeresOnAnExactCurve) {
  const NoiseCoefficients c = mems();
  const FitResult r = fit(log_mean_curve(c), with_terms(FitMethod::nlopt, {NoiseTerm::N, NoiseTerm::B, NoiseTerm::K}));
  for (auto t : {NoiseTerm::N, NoiseTerm::B, NoiseTerm::K}) EXPECT_NEAR(r[t].value / c[t], 1.0, 1e-5) << symbol(t);
  for (const auto& n : r.notes) EXPECT_NE(n.code, FitNoteCode::solvers_disagree) << message(n);
}

TEST(FitNlopt, CrossCheckAgreesOnANoisyCurve) {
  // One noisy curve (independent chi-square points, fixed seed): the global search and
  // Levenberg-Marquardt minimise the same objective, so their coefficients agree far
  // inside the intervals and neither warns; the nlopt method runs its own automatic
  // selection to the same terms.
  const NoiseCoefficients c = mems();
  FitInput in = log_mean_curve(c);
  boost::random::mt19937_64 rng(5);
  for (auto& p : in.points) {
    boost::random::chi_squared_distribution<double> chi2(p.edf);
    p.deviation = model::adev(c, p.tau_s) * std::sqrt(chi2(rng) / p.edf);
  }
  FitOptions checked;
  checked.cross_check = true;
  const FitResult ceres = fit(in, checked);
  FitOptions global;
  global.method = FitMethod::nlopt;
  const FitResult nlopt = fit(in, global);
  for (const auto* r : {&ceres, &nlopt})
    for (const auto& n : r->notes) {
      EXPECT_NE(n.code, FitNoteCode::solvers_disagree) << message(n);
      EXPECT_NE(n.code, FitNoteCode::other_solver_lower) << message(n);
    }
  for (auto t : kAllTerms) {
    ASSERT_EQ(ceres[t].fitted, nlopt[t].fitted) << symbol(t);
    if (!ceres[t].fitted) continue;
    const double half_width = 0.5 * (ceres[t].ci_high - ceres[t].ci_low);
    EXPECT_NEAR(nlopt[t].value, ceres[t].value, 1e-3 * half_width) << symbol(t);
  }
}

TEST(FitUnweighted, RecoversExactCurveWithoutInterval) {
  const NoiseCoefficients c = mems();
  const FitResult r = fit(exact_curve(c), with_terms(FitMethod::unweighted, {NoiseTerm::N, NoiseTerm::B, NoiseTerm::K}));
  for (auto t : {NoiseTerm::N, NoiseTerm::B, NoiseTerm::K}) {
    EXPECT_NEAR(r[t].value / c[t], 1.0, 1e-6) << symbol(t);
    EXPECT_FALSE(r[t].has_interval);
  }
}

TEST(FitPaper, FaithfulToTable1OnASumOfDeviations) {
  // sigma(tau) = sum A_i tau^(i/2) exactly (the paper's Eq. 9 model): OLS recovers the A_i
  // and Table 1 maps them: Q = A_-2/sqrt3, N = A_-1, B = 1.505 A_0, K = sqrt3 A_1, R = sqrt2 A_2.
  const double A[5] = {2e-4, 1e-3, 5e-5, 2e-6, 1e-8};
  FitInput in;
  for (double tau = 0.01; tau < 2000.0; tau *= 2.0) {
    AllanPoint p;
    p.tau_s = tau;
    for (int i = 0; i < 5; ++i) p.deviation += A[i] * std::pow(tau, 0.5 * (i - 2));
    p.edf = 10.0;
    in.points.push_back(p);
  }
  FitOptions o;
  o.method = FitMethod::paper;
  const FitResult r = fit(in, o);
  const double factor[5] = {1.0 / std::sqrt(3.0), 1.0, 1.505, std::sqrt(3.0), std::numbers::sqrt2};
  for (auto t : kAllTerms) {
    const int i = static_cast<int>(t);
    ASSERT_TRUE(r[t].fitted) << symbol(t);
    EXPECT_NEAR(r[t].value / (factor[i] * A[i]), 1.0, 1e-7) << symbol(t);
  }
}

TEST(FitPaper, PureArwIsExact) {
  NoiseCoefficients arw;
  arw.N = 1e-4;
  const FitResult r = fit(exact_curve(arw), with_terms(FitMethod::paper, {NoiseTerm::N}));
  EXPECT_NEAR(r[NoiseTerm::N].value / arw.N, 1.0, 1e-9);
}

TEST(FitSlopes, ReadsTheCurveAtTheIeeeTaus) {
  // N + K with the crossover at 8.7 s: tau = 1 s lies in the -1/2 region, so N is the
  // curve itself at 1 s, interpolated in log-log between the octave points 0.64 and
  // 1.28 s (including the textbook's K contamination), and K comes from the +1/2 line
  // extrapolated back to 3 s.
  NoiseCoefficients c;
  c.N = 1e-4;
  c.K = 2e-5;
  const FitResult r = fit(exact_curve(c), with_terms(FitMethod::slopes, {NoiseTerm::N, NoiseTerm::K}));
  const double x0 = std::log(0.64), x1 = std::log(1.28);
  const double y0 = std::log(model::adev(c, 0.64)), y1 = std::log(model::adev(c, 1.28));
  const double read = std::exp(y0 + (y1 - y0) * (0.0 - x0) / (x1 - x0));
  EXPECT_NEAR(r[NoiseTerm::N].value / read, 1.0, 1e-12);
  EXPECT_GT(r[NoiseTerm::N].value, c.N);
  EXPECT_FALSE(r[NoiseTerm::N].has_interval);
  ASSERT_TRUE(r[NoiseTerm::K].fitted);
  EXPECT_GT(r[NoiseTerm::K].value, c.K);         // the N tail lifts the +1/2 line
  EXPECT_LT(r[NoiseTerm::K].value, 1.5 * c.K);
  bool warned = false;
  for (const auto& n : r.notes) warned |= n.code == FitNoteCode::readoff_extrapolated;
  EXPECT_TRUE(warned);
}

TEST(FitSlopes, BiasInstabilityIsTheFloorOver0664) {
  const NoiseCoefficients c = mems();
  const FitInput in = exact_curve(c);
  double floor = std::numeric_limits<double>::infinity();
  for (const auto& p : in.points) floor = std::min(floor, p.deviation);
  FitOptions o;
  o.method = FitMethod::slopes;
  const FitResult r = fit(in, o);
  ASSERT_TRUE(r[NoiseTerm::B].fitted);
  EXPECT_DOUBLE_EQ(r[NoiseTerm::B].value, floor / model::bias_instability_factor());
  EXPECT_GT(r[NoiseTerm::B].value, c.B);  // the textbook's known bias on an N + B + K curve
}

TEST(FitSlopes, PureArwGivesNoFloor) {
  NoiseCoefficients arw;
  arw.N = 1e-4;
  FitOptions o;
  o.method = FitMethod::slopes;
  const FitResult r = fit(exact_curve(arw), o);
  EXPECT_NEAR(r[NoiseTerm::N].value / arw.N, 1.0, 1e-9);
  EXPECT_FALSE(r[NoiseTerm::B].fitted);
  EXPECT_FALSE(r[NoiseTerm::K].fitted);
}

TEST(FitDegenerate, ClearInputErrors) {
  NoiseCoefficients arw;
  arw.N = 1e-4;
  const FitInput good = exact_curve(arw);
  for (auto method : {FitMethod::ceres, FitMethod::nlopt, FitMethod::slopes, FitMethod::paper,
                      FitMethod::unweighted}) {
    FitOptions o;
    o.method = method;
    SCOPED_TRACE(std::string(name(method)));
    FitInput one = good;
    one.points.resize(1);
    EXPECT_THROW(fit(one, o), InputError);  // too few taus
    FitInput zeros = good;
    for (auto& p : zeros.points) p.deviation = 0.0;
    EXPECT_THROW(fit(zeros, o), InputError);  // a constant signal: all-zero curve
    FitInput one_zero = good;
    one_zero.points[3].deviation = 0.0;
    EXPECT_THROW(fit(one_zero, o), InputError);
    FitInput nan = good;
    nan.points[2].deviation = std::numeric_limits<double>::quiet_NaN();
    EXPECT_THROW(fit(nan, o), InputError);
    FitInput nan_tau = good;
    nan_tau.points[2].tau_s = std::numeric_limits<double>::quiet_NaN();
    EXPECT_THROW(fit(nan_tau, o), InputError);
    FitInput unsorted = good;
    std::swap(unsorted.points[1], unsorted.points[2]);
    EXPECT_THROW(fit(unsorted, o), InputError);
    FitInput no_edf = good;
    no_edf.n_phase_points = 0;
    no_edf.tau0 = 0.0;
    no_edf.points[0].edf = 0.0;
    EXPECT_THROW(fit(no_edf, o), InputError);
    FitInput half_record = good;
    half_record.tau0 = 0.0;
    EXPECT_THROW(fit(half_record, o), InputError);
  }
  FitInput three = good;
  three.points.resize(3);
  EXPECT_THROW(fit(three, with_terms(FitMethod::ceres, {NoiseTerm::Q, NoiseTerm::N, NoiseTerm::B})), InputError);
  try {
    FitInput zero = good;
    zero.points[4].deviation = 0.0;
    fit(zero);
  } catch (const InputError& e) {
    EXPECT_EQ(e.context().line, 5);  // names the point
    EXPECT_EQ(e.context().key, "deviation");
  }
}

TEST(FitDegenerate, TwoPointsFitOneTerm) {
  NoiseCoefficients arw;
  arw.N = 1e-4;
  FitInput in = log_mean_curve(arw);
  in.points.resize(2);
  const FitResult r = fit(in);
  EXPECT_TRUE(r[NoiseTerm::N].fitted);
  EXPECT_EQ(r.degrees_of_freedom, 1);
  EXPECT_NEAR(r[NoiseTerm::N].value / arw.N, 1.0, 1e-6);
}

TEST(FitResult, CoefficientsHoldOnlyFittedTerms) {
  NoiseCoefficients arw;
  arw.N = 1e-4;
  const FitResult r = fit(log_mean_curve(arw));
  const NoiseCoefficients c = r.coefficients();
  EXPECT_NEAR(c.N, arw.N, 1e-6 * arw.N);
  EXPECT_EQ(c.B, 0.0);
  EXPECT_EQ(c.K, 0.0);
}
