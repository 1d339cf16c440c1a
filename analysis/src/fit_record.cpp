// The fit with the record at hand (fit_record): the rate ramp R from the record's
// least-squares rate trend, the other terms from the Allan curve of the detrended record.
//
// Why: at the last taus of a curve a ramp (AVAR R^2 tau^2 / 2) and a rate random walk
// (K^2 tau / 3) are both rising lines the curve cannot tell apart, and the fit took the
// ramp for a random walk. In the record a ramp is a trend of the rate, a random walk is
// not, and the least-squares slope of the rate has a variance the noise model predicts.
//
// The slope: rate y_i = (x_{i+1} - x_i) / tau0 at t_i = i tau0, i = 0..n-1,
//   b = sum w_i y_i,  w_i = (t_i - tbar) / Sxx,  Sxx = tau0^2 n (n^2 - 1) / 12.
// Its variance for each term (T = n tau0; sum w_i = 0, sum w_i t_i = 1):
//   N (white rate, variance N^2 / tau0 per sample):   N^2 / (tau0 Sxx), exact;
//   Q (white angle of variance Q^2): the weights on x are -1 / Sxx inside and -+w_end /
//     tau0 at the ends, so Q^2 ((n - 1) / Sxx^2 + 2 w_end^2 / tau0^2), exact;
//   K (rate random walk, Var = K^2 t): int int w(s) w(t) K^2 min(s, t) = K^2 int S(u)^2 du
//     with S(u) = int_u^T w = 6 u (T - u) / T^3, i.e. 1.2 K^2 / T (continuous weights;
//     the interval averaging the generator applies changes it by O(1/n));
//   B (flicker, one-sided PSD h_{-1} / f with h_{-1} = B^2 / pi, AVAR (2 ln 2 / pi) B^2,
//     docs/theory.md s.1): int_0^inf (B^2 / pi f) |W(f)|^2 df with |W|^2 =
//     (36 / T^2) (x cos x - sin x)^2 / x^4, x = pi f T, i.e. (36 B^2 / (pi T^2)) I with
//     I = int_0^inf (x cos x - sin x)^2 / x^5 dx = 1/4 (tests/analysis/test_fit_record.cpp
//     computes it): 9 B^2 / (pi T^2). That is the stationary-increment flicker of an
//     infinite past; a record whose flicker starts with it (the simulator's Kasdin
//     filter from zero) has less low-frequency power, so this is an upper bound there.
// The terms are independent, so the variances add.
//
// se(b) is estimated: V = se(b)^2 rests on the record's own N, B, K, and K's square is
// uncertain by about its own size on a 2 h record. b / se(b) is then Student's t with
// Satterthwaite's nu = 2 V^2 / Var(V) degrees of freedom (rate_slope_degrees_of_freedom),
// not normal: R's interval is b +- t_nu se(b). With the normal quantile the intervals
// covered in 87.8 % where 95 % was asked, and P(|t_4| < 1.96) = 0.88 (docs/validation.md).
//
// Decision (automatic terms): R is kept when its squared slope passes the selection's
// own test, z = a / se(a) >= selection_z with a = b^2, se(a) = 2 |b| se(b), i.e.
// |b| / se(b) >= 2 selection_z for a known se(b), and |b| / se_0(b) >= the t quantile
// at Phi(2 selection_z) for the estimated one, se_0 and its degrees of freedom those of
// the null model (rate_slope_null_model): a term the curve does not fix (z < 1: a
// random walk fitted at or near 0 although a 2 h record has one) enters at its
// one-sided upper bound, the least favourable noise the fit allows, not at its
// estimate. The test's size then stays at or below 2 (1 - Phi(2 selection_z)) (4.6 % at
// the default z = 1; measured 2.2 % on consumer_rrw_2h, not guaranteed), below the 16 %
// at which an absent term enters the curve's selection.
// (Plugging the estimate in let R in on 7.5 % of consumer_rrw_2h's records, half of
// them with K fitted at 0: docs/validation.md, "The keep test's null model".)
// se(b) comes from the fit of
// the detrended record's curve, with the power the detrending took from the noise put
// back (restored below) and iterated with the fit: with a ramp, the curve as given
// would have lent the ramp to K and inflated se(b).
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include <boost/math/distributions/normal.hpp>
#include <boost/math/distributions/students_t.hpp>

#include "fit_internal.hpp"
#include "gyronoise/core/error.hpp"

namespace gyronoise::analysis {
namespace {

constexpr int kRestorePasses = 8;  ///< most fits of the restored curve (restored below)

/// The least-squares slope of the rate, rad/s^2, from the phase (tau0 cancels in
/// sum (t_i - tbar) y_i = sum (i - ibar) (x_{i+1} - x_i)).
double rate_slope(std::span<const double> phase, double tau0) {
  const auto n = static_cast<long double>(phase.size() - 1);
  const long double ibar = (n - 1.0L) / 2.0L;
  long double sum = 0.0L;
  for (std::size_t i = 0; i + 1 < phase.size(); ++i)
    sum += (static_cast<long double>(i) - ibar) * (static_cast<long double>(phase[i + 1]) - phase[i]);
  const long double sxx = static_cast<long double>(tau0) * tau0 * n * (n * n - 1.0L) / 12.0L;
  return static_cast<double>(sum / sxx);
}

/// The phase of the rate less the trend b (t - tbar): x'_i = x_i - b tau0^2 sum_{k<i} (k - ibar)
/// = x_i - b tau0^2 i (i - 1 - 2 ibar) / 2.
std::vector<double> detrended(std::span<const double> phase, double tau0, double slope) {
  const double n = static_cast<double>(phase.size() - 1);
  const double ibar = (n - 1.0) / 2.0;
  std::vector<double> out(phase.begin(), phase.end());
  for (std::size_t i = 0; i < out.size(); ++i) {
    const double id = static_cast<double>(i);
    out[i] -= slope * tau0 * tau0 * 0.5 * id * (id - 1.0 - 2.0 * ibar);
  }
  return out;
}

/// Whether `terms` (nullopt: automatic) asks for R.
bool asks_for_ramp(const FitOptions& options) {
  if (!options.terms) return true;
  return std::find(options.terms->begin(), options.terms->end(), NoiseTerm::R) != options.terms->end();
}

/// The curve of the detrended record at the input's averaging factors.
FitInput detrended_input(const FitInput& input, std::span<const double> phase, double slope) {
  AllanOptions o;
  o.taus.kind = TauGrid::Kind::list;
  for (const auto& p : input.points) o.taus.taus_s.push_back(static_cast<double>(p.m) * input.tau0);
  const std::vector<double> x = detrended(phase, input.tau0, slope);
  AllanCurve curve = allan(input.estimator, x, input.tau0, o);
  FitInput out = input;
  GYRONOISE_EXPECTS(curve.points.size() == input.points.size());
  for (std::size_t j = 0; j < curve.points.size(); ++j) {
    GYRONOISE_EXPECTS(curve.points[j].m == input.points[j].m);
    out.points[j].deviation = curve.points[j].deviation;
    out.points[j].ci_low = curve.points[j].ci_low;
    out.points[j].ci_high = curve.points[j].ci_high;
  }
  return out;
}

/// The detrended curve with the power the trend removed from the noise put back: the
/// first difference of two tau-averages of the detrended rate is that of the rate less
/// b tau, so E AVAR_detrended(tau) = AVAR(tau) - tau^2 Var(b) / 2 (exact for white rate
/// noise, where Cov(b, difference) = tau Var(b); a first-order statement otherwise).
/// Without it the random walk loses a third of its power at T / 5 (Var(b) tau^2 / 2
/// against K^2 tau / 3 is 1.8 tau / T) and the selection drops K.
FitInput restored(const FitInput& detrended, double slope_variance) {
  FitInput out = detrended;
  for (auto& p : out.points)
    p.deviation = std::sqrt(p.deviation * p.deviation + 0.5 * slope_variance * p.tau_s * p.tau_s);
  return out;
}

/// se(a) of a fitted term's squared coefficient a = c^2, read back from its interval
/// (fill_terms in fit_weighted.cpp: c +- q se(a) / (2 c), or sqrt(q se(a)) at a = 0).
double squared_coefficient_se(const TermEstimate& t, double q) {
  if (!t.fitted || !t.has_interval) return 0.0;
  if (t.value > 0.0) return 2.0 * t.value * (t.ci_high - t.value) / q;
  return t.ci_high * t.ci_high / q;
}

/// The quantile of b / se(b) at probability p: Student's t with nu degrees of freedom.
double slope_quantile(double p, double nu) {
  // Past 10^6 degrees of freedom t is the normal to 1e-6, and Boost's t quantile
  // overflows for the huge nu of a term known almost exactly.
  constexpr double kNormalBeyond = 1e6;
  if (!(nu < kNormalBeyond)) return boost::math::quantile(boost::math::normal(), p);
  return boost::math::quantile(boost::math::students_t(nu), p);
}

/// Satterthwaite's nu = 2 V^2 / Var(V), infinite when nothing is uncertain (Var(V) = 0)
/// or there is no noise at all (V = 0: se(b) = 0, no interval to widen).
double satterthwaite(double variance, double variance_of_variance) {
  if (!(variance_of_variance > 0.0) || !(variance > 0.0)) return std::numeric_limits<double>::infinity();
  return 2.0 * variance * variance / variance_of_variance;
}

/// The slope's variance per unit a of `term` (rate_slope_variance is linear in a = c^2).
double unit_slope_variance(NoiseTerm term, long rate_samples, double tau0) {
  NoiseCoefficients unit;
  unit[term] = 1.0;
  return rate_slope_variance(unit, rate_samples, tau0);
}

constexpr NoiseTerm kSlopeTerms[] = {NoiseTerm::Q, NoiseTerm::N, NoiseTerm::B, NoiseTerm::K};

}  // namespace

double rate_slope_variance(const NoiseCoefficients& c, long rate_samples, double tau0) {
  const double n = static_cast<double>(rate_samples);
  const double T = n * tau0;
  const double sxx = tau0 * tau0 * n * (n * n - 1.0) / 12.0;
  const double w_end = tau0 * 0.5 * (n - 1.0) / sxx;
  const double white = c.N * c.N / (tau0 * sxx);
  const double angle = c.Q * c.Q * ((n - 1.0) / (sxx * sxx) + 2.0 * w_end * w_end / (tau0 * tau0));
  const double walk = 1.2 * c.K * c.K / T;
  const double flicker = 9.0 * c.B * c.B / (std::numbers::pi * T * T);
  return white + angle + walk + flicker;
}

namespace {

/// f(v_j, c_j, se(a_j)) for each fitted term j of the slope's variance: its unit variance
/// v_j (unit_slope_variance), its coefficient c_j and the standard error of a_j = c_j^2 at
/// the model's confidence (squared_coefficient_se).
template <class F>
void for_each_slope_term(const FitResult& model, long rate_samples, double tau0, const F& f) {
  const double q = boost::math::quantile(boost::math::normal(), 0.5 * (1.0 + model.confidence));
  for (NoiseTerm term : kSlopeTerms) {
    const TermEstimate& t = model.terms[static_cast<std::size_t>(term)];
    if (!t.fitted) continue;
    f(unit_slope_variance(term, rate_samples, tau0), t.value, squared_coefficient_se(t, q));
  }
}

}  // namespace

/// The slope's variance V = sum_j v_j a_j (rate_slope_variance is linear in each a_j =
/// c_j^2) rests on one record's a_j, and a 2 h record leaves K's a uncertain by about its
/// own size. Satterthwaite's rule gives V's effective degrees of freedom,
/// nu = 2 V^2 / Var(V) with Var(V) = sum_j (v_j min(se(a_j), a_j))^2, and b / se(b) is then
/// Student's t with nu degrees of freedom, not normal. The a_j's covariance is left out:
/// B's and K's estimates are negatively correlated, so that Var(V) is an upper bound and
/// nu a lower one (intervals that err wide). Infinite when no term is uncertain.
/// This is R's interval (an estimate at the estimate); the keep test uses
/// rate_slope_null_model.
double rate_slope_degrees_of_freedom(const FitResult& model, long rate_samples, double tau0) {
  double variance = 0.0;
  double variance_of_variance = 0.0;
  for_each_slope_term(model, rate_samples, tau0, [&](double v, double c, double se) {
    variance += v * c * c;
    // A term with z < 1 (an absent K fitted near 0) counts as uncertain by its own size:
    // its a is bounded at 0, so a symmetric se(a) above a overstates how low V can be,
    // and without the cap an absent K made nu < 2 and dropped R on rate_ramp
    // (docs/validation.md).
    const double spread = v * std::min(se, c * c);
    variance_of_variance += spread * spread;
  });
  return satterthwaite(variance, variance_of_variance);
}

/// The keep test's question is whether the slope could be noise, and an a_j the curve
/// does not fix (z_j = a_j / se(a_j) < 1) does not say how much noise there is: a 2 h
/// record with a random walk fitted K at exactly 0 in 10 % of consumer_rrw_2h's trials,
/// where the walk is 84 % of the slope's variance. Such a term enters at its one-sided
/// upper bound a_j + z_p se(a_j), z_p = Phi^-1(confidence) (the Wald bound on a_j, which
/// V is linear in; the fit reports such a term as a bound too), as a known value; the
/// others at their estimates, with Satterthwaite's degrees of freedom from their se(a_j).
/// The test then holds its level for every weak a_j below its bound (the supremum over
/// the nuisance's confidence set, the idea of Berger & Boos, JASA 89 (1994) 1012,
/// without their added gamma: the size is measured, docs/validation.md).
SlopeNullModel rate_slope_null_model(const FitResult& model, long rate_samples, double tau0) {
  const double z_bound = boost::math::quantile(boost::math::normal(), model.confidence);
  double variance = 0.0;
  double variance_of_variance = 0.0;
  for_each_slope_term(model, rate_samples, tau0, [&](double v, double c, double se) {
    const double a = c * c;
    if (se > a) {
      variance += v * (a + z_bound * se);
      return;
    }
    variance += v * a;
    variance_of_variance += (v * se) * (v * se);
  });
  return {.variance = variance, .degrees_of_freedom = satterthwaite(variance, variance_of_variance)};
}

FitResult fit_record(const FitInput& input, std::span<const double> phase, const FitOptions& options) {
  const bool weighted = options.method == FitMethod::ceres || options.method == FitMethod::nlopt;
  // A curve of fewer than five points cannot hold the noise model N, B, K and a spare point.
  if (!weighted || !asks_for_ramp(options) || (options.terms && options.terms->size() == 1) ||
      input.points.size() < 5)
    return fit(input, options);
  options.validate();
  GYRONOISE_EXPECTS(input.n_phase_points == static_cast<long>(phase.size()) && phase.size() >= 3);
  GYRONOISE_EXPECTS(input.tau0 > 0.0 && std::isfinite(input.tau0));
  const double slope = rate_slope(phase, input.tau0);

  FitOptions without_ramp = options;
  if (options.terms) {
    without_ramp.terms->erase(std::remove(without_ramp.terms->begin(), without_ramp.terms->end(), NoiseTerm::R),
                              without_ramp.terms->end());
  }
  // The noise model and the slope's variance depend on each other (restored): a fixed
  // point, approached from above, from the curve as given (whose K holds any ramp, so
  // its variance is too large; each pass keeps about 1.8 tau / T of the excess), to 1 %.
  // From below, from the detrended curve, a K the detrending had hidden could not
  // come back.
  // The slope's variance is that of the noise model N, B, K fitted as such, not of the
  // automatic selection's terms: a random walk the selection leaves out as unresolved
  // is still there, and without it se(b) came out too small (docs/validation.md).
  const long samples = static_cast<long>(phase.size()) - 1;
  const FitResult as_given = fit_detail::fit_curve(input, without_ramp, NoiseTerm::R);
  FitOptions noise_model = without_ramp;
  if (!options.terms) noise_model.terms = std::vector<NoiseTerm>{NoiseTerm::N, NoiseTerm::B, NoiseTerm::K};
  const FitInput detrended_curve = detrended_input(input, phase, slope);
  FitResult model = fit_detail::fit_curve(input, noise_model, NoiseTerm::R);
  double variance = rate_slope_variance(model.coefficients(), samples, input.tau0);
  for (int pass = 0; pass < kRestorePasses; ++pass) {
    model = fit_detail::fit_curve(restored(detrended_curve, variance), noise_model, NoiseTerm::R);
    const double next = rate_slope_variance(model.coefficients(), samples, input.tau0);
    const bool settled = std::fabs(next - variance) <= 0.01 * variance;
    variance = next;
    if (settled) break;
  }
  const double nu = rate_slope_degrees_of_freedom(model, samples, input.tau0);
  const double se = std::sqrt(variance);
  const double z = se > 0.0 ? std::fabs(slope) / se : 0.0;
  // The selection's test at its stated rate: the t quantile where the normal one is 2 z,
  // against the null model's se (its weak terms at their bounds).
  const SlopeNullModel null = rate_slope_null_model(model, samples, input.tau0);
  const double se_null = std::sqrt(null.variance);
  const double z_null = se_null > 0.0 ? std::fabs(slope) / se_null : 0.0;
  const double needed = slope_quantile(boost::math::cdf(boost::math::normal(), 2.0 * options.selection_z),
                                       null.degrees_of_freedom);
  if (!options.terms && !(z_null >= needed)) {
    FitResult r = as_given;
    r.notes.push_back({.code = FitNoteCode::ramp_not_resolved, .values = {z_null, needed}});
    return r;
  }
  FitResult detrended_fit = fit_detail::fit_curve(restored(detrended_curve, variance), without_ramp, NoiseTerm::R);
  TermEstimate& ramp = detrended_fit.terms[static_cast<std::size_t>(NoiseTerm::R)];
  const double q = slope_quantile(0.5 * (1.0 + options.confidence), nu);
  ramp.term = NoiseTerm::R;
  ramp.fitted = true;
  ramp.value = std::fabs(slope);
  ramp.has_interval = se > 0.0;
  ramp.ci_low = std::max(0.0, ramp.value - q * se);
  ramp.ci_high = ramp.value + q * se;
  ramp.z_score = 0.5 * z;  // a / se(a) for a = b^2: b^2 / (2 |b| se)
  detrended_fit.notes.push_back({.code = FitNoteCode::ramp_from_record, .term = NoiseTerm::R, .values = {z}});
  if (!options.terms && ramp.z_score < 2.0) {
    fit_detail::bound_unresolved(ramp, options.confidence);
    detrended_fit.notes.push_back({.code = FitNoteCode::weakly_supported, .term = NoiseTerm::R,
                                   .values = {ramp.z_score, options.confidence}});
  }
  return detrended_fit;
}

}  // namespace gyronoise::analysis
