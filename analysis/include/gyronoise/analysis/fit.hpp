#pragma once
// Noise-coefficient estimation from an Allan curve: one interface, several methods,
// used by the CLI (`gyronoise fit`) and by validation's Monte Carlo alike.
//
// The model is the five-term Allan variance (core/noise_model.hpp), so the curve must be
// an ADEV or OADEV one (other estimators have other expectations: InputError).
//
// ceres (default) and nlopt: weighted least squares in log-AVAR space,
//   min sum_j w_j (ln s_j - b_j - ln sum_i c_i^2 basis_i(tau_j))^2,  c_i^2 >= 0,
// w_j = 1 / trigamma(nu_j / 2), b_j = digamma(nu_j / 2) - ln(nu_j / 2) (the variance and
// mean of ln of a chi-square estimate), nu_j re-computed (analysis::edf) for the noise
// type of the fitted model's dominant term at tau_j until the types settle (when the
// record facts are known). Intervals: Wald on each coefficient from the sandwich
// covariance (G^T G)^-1 G^T V G (G^T G)^-1, V the modelled covariance of the points'
// ln s_j within one record (their strong correlation across taus included; see
// point_scatter_model). Details and sources: analysis/src/fit_weighted.cpp.
// slopes: IEEE Std 952 read-off (analysis/src/fit_slopes.cpp); paper: the seed paper's
// Eq. (9) and Table 1 (fit_paper.cpp); unweighted: the ROS tools' baseline
// (fit_unweighted.cpp). These three give no intervals.
#include <array>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "gyronoise/analysis/allan.hpp"
#include "gyronoise/core/coefficients.hpp"
#include "gyronoise/core/error.hpp"

namespace gyronoise::analysis {

enum class FitMethod {
  ceres,       ///< EDF-weighted LSQ of the variance sum in log-AVAR space (default)
  nlopt,       ///< the same objective, global / derivative-free search (NLopt)
  slopes,      ///< IEEE Std 952 read-off of asymptote lines
  paper,       ///< the seed paper's Eq. (9) / Table 1: deviation as sum A_i tau^(i/2)
  unweighted,  ///< unweighted LSQ of log AVAR (the common ROS tools' baseline)
};
std::string_view name(FitMethod m);
FitMethod parse_fit_method(std::string_view text);  ///< throws InputError

/// The curve to fit, in SI. Points need tau_s, m, deviation (rad/s, or m/s^2 for an
/// accelerometer) and edf (> 0); the record facts let the fit recompute each point's EDF
/// for the model's local noise type. Made from an Allan curve by fit_input(), which
/// converts its unit. The fit itself never looks at `sensor`: the model is the same in
/// SI for both kinds; the reports use it for the coefficients' units.
struct FitInput {
  std::vector<AllanPoint> points;
  Estimator estimator = Estimator::oadev;
  long n_phase_points = 0;     ///< N of the record (0: unknown, EDFs taken as given)
  double tau0 = 0.0;           ///< s (0: unknown)
  SensorKind sensor = SensorKind::gyro;  ///< whose coefficients (core/coefficients.hpp)
};

/// The fit input of a curve from allan(): its points in SI (rad/s for an angular rate,
/// m/s^2 for an acceleration; in_unit), its estimator, record facts and sensor kind.
/// Throws InputError (source "curve", key "unit") when the curve's unit is unknown
/// (allan() was not told the record's rate unit) or neither an angular rate nor an
/// acceleration (dimensionless data has no gyro or accelerometer coefficients).
FitInput fit_input(const AllanCurve& curve);

/// How the correlation between the taus of one record enters the intervals.
enum class TauCorrelation {
  modelled,  ///< sandwich covariance with the model's correlation of the points (default)
  ignored,   ///< points treated as independent (only honest for independent curves)
};

/// What the scatter model (the weights of ramp-dominated points, the intervals) takes
/// a rate ramp to be. An Allan curve alone cannot tell a deterministic ramp from a
/// random walk at its last taus, so the default is the conservative one.
enum class RampModel {
  /// the ramp's variance estimates scatter like RW FM noise with the ramp's Allan
  /// variance at the longest tau (K_eq^2 = 1.5 R^2 tau_max): wide R intervals, and a
  /// random walk is not mistaken for a precise ramp (default)
  random_walk_equivalent,
  /// a deterministic R t (a trend in the record): its points scatter only as the noise
  /// around it does, far less; R is resolved on shorter records, but a random walk at
  /// the last taus can pass for a ramp (docs/validation.md)
  deterministic,
};

struct FitOptions {
  FitMethod method = FitMethod::ceres;
  /// Terms to fit; nullopt = automatic selection (a term the data cannot support is
  /// dropped; the criterion is documented in the implementation and the README).
  std::optional<std::vector<NoiseTerm>> terms;
  double confidence = 0.95;          ///< of the coefficient intervals, in (0, 1)
  int max_reweight_iterations = 5;   ///< EDF re-weighting passes (ceres, nlopt), in [1, 100]

  /// Automatic selection (ceres, nlopt), stepwise forward: from the best single term,
  /// add the term that lowers chi2 most among those whose z = a / se(a) (a its squared
  /// coefficient, se from the interval covariance) would reach this; drop a term whose
  /// z falls below it. Must be > 0. The default 1.0 keeps a term when the curve fixes
  /// its coefficient c = sqrt(a) to +-50 % (se(c) / c = 1 / (2 z)), the threshold at
  /// which validation calls a coefficient resolved; it leans to keeping a term, because
  /// a term left out biases its neighbours while a spurious one only widens their
  /// intervals. Why 1 and what it costs, measured: docs/validation.md, "Why z >= 1".
  /// (slopes, paper, unweighted: a term is dropped when it has no slope region or
  /// comes out negative / at zero.)
  double selection_z = 1.0;
  TauCorrelation tau_correlation = TauCorrelation::modelled;
  /// Weighted methods: when the chi-square of the fit is improbable under the model
  /// (p-value below this, with the taus' correlation taken into account), intervals
  /// are widened by sqrt(chi2 / E[chi2]) and a warning says so. In [0, 1); 0 = never.
  double misfit_p_value = 0.01;
  /// ceres only: also run the NLopt global search and warn when the two disagree.
  bool cross_check = false;
  RampModel ramp_model = RampModel::random_walk_equivalent;

  void validate() const;             ///< throws InputError naming the option
};

struct TermEstimate {
  NoiseTerm term = NoiseTerm::N;
  bool fitted = false;      ///< false: the term was not part of the model
  double value = 0.0;       ///< SI (see core/coefficients.hpp for units)
  double ci_low = 0.0;      ///< SI; equal to value when the method gives no interval
  double ci_high = 0.0;
  bool has_interval = false;
  /// Weighted methods: significance of the term, a / se(a) for its squared
  /// coefficient a (0 when not fitted or the method gives no interval).
  double z_score = 0.0;
  /// false: an automatic term kept with z_score < 2 (FitNoteCode::weakly_supported),
  /// which the record does not resolve. Its interval is then the one-sided bound
  /// [0, ci_high]: ci_low = 0 and ci_high the upper bound at FitResult::confidence
  /// (c + z_p se(c) of the estimate c, z_p the one-sided normal quantile), and value is
  /// the estimate corrected for the selection that kept it (biased up by it otherwise;
  /// docs/validation.md, "An unresolved term's value: corrected for its selection"),
  /// the estimate itself in the weakly_supported note's values[2]. The ramp R of
  /// fit_record, kept by its own test, keeps its estimate.
  bool resolved = true;
};

/// What a fit noticed about its own result: a typed code, the facts it quotes, and
/// one function (message) that turns them into the prose the outputs print.
enum class FitNoteCode {
  solver_restarted,       ///< ceres did not converge from its start; restarted from NLopt's optimum (detail: solver report)
  solver_not_converged,   ///< unweighted: ceres did not converge (detail: solver report)
  reweight_not_settled,   ///< EDF re-weighting still changing after values[0] passes
  misfit_widened,         ///< chi2 improbable: values = {chi2, expected chi2, p, factor}; intervals widened
  no_intervals,           ///< the fitted terms are not separable: no intervals
  solvers_disagree,       ///< ceres and nlopt disagree on `term`: values = {mine, theirs, my cost, their cost}
  other_solver_lower,     ///< the cross-check solver found a lower objective: values = {theirs, mine}
  term_dropped,           ///< selection dropped `term` (values = {z, selection_z}, or none: singular) once `other_term` was added
  terms_not_supported,    ///< automatic selection kept `terms`, the others below values[0] = selection_z
  weakly_supported,       ///< automatic `term` kept with z = values[0] < 2: unresolved, one-sided bound at values[1]; values[2] (if given) its estimate before the selection's correction
  record_length_unknown,  ///< N or tau0 unknown: the taus' correlation not modelled
  term_at_zero,           ///< unweighted: `term` ends at zero, not fitted
  no_slope_region,        ///< slopes: no part of the curve has `term`'s slope
  readoff_extrapolated,   ///< slopes: `term`'s read-off tau values[0] (s) outside its slope region
  no_minimum,             ///< slopes: the curve has no minimum inside its tau range (B not fitted)
  paper_not_positive,     ///< paper: `term`'s A_i of Eq. (9) is not positive (values[0] = i)
  ramp_from_record,       ///< fit_record: R from the record's rate trend, |slope| / se = values[0]; N, B, K from the detrended record
  ramp_not_resolved,      ///< fit_record: the rate trend's |slope| / se = values[0] < values[1]: no R
};
std::string_view name(FitNoteCode c);  ///< snake_case, as above (the JSON "code")

struct FitNote {
  FitNoteCode code = FitNoteCode::no_intervals;
  std::optional<NoiseTerm> term;        ///< the term the note is about
  std::optional<NoiseTerm> other_term;  ///< term_dropped: the term whose addition dropped it
  std::vector<NoiseTerm> terms;         ///< terms_not_supported: the terms kept
  FitMethod solver = FitMethod::ceres;  ///< solvers_disagree, other_solver_lower: the primary solver
  std::vector<double> values;           ///< the numbers the message quotes (per code, above)
  std::string detail;                   ///< a solver's own report, where the code has one
};
/// The note's prose, as the table and JSON print it.
std::string message(const FitNote& note);

struct FitResult {
  FitMethod method = FitMethod::ceres;
  std::array<TermEstimate, 5> terms{};  ///< indexed by NoiseTerm
  double chi2_per_dof = 0.0;            ///< weighted residual sum / degrees of freedom
  int degrees_of_freedom = 0;
  std::vector<double> residuals;        ///< per point, ln(measured/model AVAR)
  std::vector<FitNote> notes;           ///< what happened on the way (typed; message() gives the prose)
  double confidence = 0.95;             ///< level of the intervals (two-sided; a bound's one-sided level)
  /// sum of squared weighted residuals of ln AVAR (EDF weights 1/trigamma(nu/2), less
  /// the log-chi-square bias), the same for every method so that they compare.
  double chi2 = 0.0;
  /// Expected chi2 under the model: degrees_of_freedom for independent points, the
  /// trace tr((I - H) V) when the points' covariance V is modelled (weighted methods).
  double chi2_expected = 0.0;
  /// P(chi2 at least this large | model): for ceres and nlopt Satterthwaite's scaled
  /// chi-square when the correlation is modelled, else (and for slopes, paper,
  /// unweighted, which take the points as independent) chi-square on
  /// degrees_of_freedom. 1 when there are no degrees of freedom (no test: the output
  /// says "none").
  double p_value = 1.0;
  double interval_inflation = 1.0;  ///< factor applied to the interval standard errors
  bool correlation_modelled = false;  ///< the intervals include the taus' correlation
  int reweight_iterations = 0;        ///< EDF re-weighting passes run
  std::vector<double> edf;            ///< per point, the EDF used for the weights
  std::vector<int> alpha;             ///< per point, the noise type behind that EDF

  NoiseCoefficients coefficients() const;  ///< fitted values, 0 for unfitted terms
  const TermEstimate& operator[](NoiseTerm t) const { return terms[static_cast<std::size_t>(t)]; }
};

/// The most points a fit takes. The weighted methods' tau-correlation tables cost
/// about 112 M^2 bytes and some 10 us per pair of points (measured on 10^6 samples:
/// 1000 listed taus take 10 s and 128 MB; log:1000, 3500 points, took 117 s and
/// 1.2 GB), and past a few tens of points per decade neighbouring taus are so
/// correlated that they add no information. kMaxFitPointsPerDecade is the densest log:K grid the
/// CLI accepts for a fit; it keeps a record of up to 10^9 samples below kMaxFitPoints.
inline constexpr std::size_t kMaxFitPoints = 1000;
inline constexpr int kMaxFitPointsPerDecade = 100;

/// The grids a fit takes (`fit --taus`, `validate --taus`, Python's taus of fit() and
/// validate()): log:K with K <= kMaxFitPointsPerDecade, at most kMaxFitPoints listed
/// taus. Throws InputError naming `where` with the grid ("log:200", "1500 taus").
void check_fit_grid(const TauGrid& grid, const ErrorContext& where);

/// Fits the curve. Throws InputError for degenerate input (too few points, a zero
/// or non-finite deviation, all-zero curve, more than kMaxFitPoints points) rather than
/// returning nonsense.
FitResult fit(const FitInput& input, const FitOptions& options = {});

/// fit() with the record itself at hand: `phase` is the record's phase (rad, SI,
/// input.n_phase_points points at input.tau0, as allan() took it). The weighted methods
/// (ceres, nlopt) then estimate the rate ramp R from the record, not from the curve (an
/// Allan curve cannot tell a ramp from a random walk at its last taus, the record can):
/// R is the least-squares slope of the rate, its standard error the one the noise
/// model predicts for that slope (analysis/src/fit_record.cpp: exact for white rate and
/// angle noise and the random walk, an upper bound for flicker), from N, B, K fitted
/// as such on the Allan curve of the detrended record (same taus; the power the
/// detrending removed put back, iterated to a fixed point). Automatic selection keeps R
/// when its squared slope is significant as the curve's terms must be (|slope| / se >=
/// 2 selection_z, i.e. z = a / se(a) >= selection_z, with se estimated: se and the
/// Student t quantile of rate_slope_null_model at that normal level; R's interval uses
/// rate_slope_variance with the t of rate_slope_degrees_of_freedom), and N, B, K then come from the
/// detrended curve; otherwise R is left out and the others are fitted on the curve as
/// given, without R. Terms listed in options.terms that include R: R from the slope,
/// the others from the detrended curve. The other methods, or terms without R: fit().
/// Throws InputError as fit() does; a phase of another length than n_phase_points is
/// a programmer error.
FitResult fit_record(const FitInput& input, std::span<const double> phase, const FitOptions& options = {});

/// The variance (rad^2/s^4) of the least-squares slope of `rate_samples` rate samples at
/// tau0 under noise c (SI; Q, N, K exact, B an upper bound; R and the rest ignored):
/// the standard error fit_record gives its R (derivation: analysis/src/fit_record.cpp).
double rate_slope_variance(const NoiseCoefficients& c, long rate_samples, double tau0);

/// The effective degrees of freedom (Satterthwaite) of rate_slope_variance evaluated at
/// a fitted noise model: 2 V^2 / Var(V), V linear in each fitted a = c^2 and Var(V) from
/// the terms' se(a) (read back from their intervals at model.confidence; covariances
/// left out). fit_record takes R's interval and its keep test from Student's t with
/// these degrees of freedom. Infinite when no fitted term has an uncertain a.
double rate_slope_degrees_of_freedom(const FitResult& model, long rate_samples, double tau0);

/// The slope's variance (rad^2/s^4) that fit_record's keep test for R holds the slope
/// against, with its degrees of freedom: rate_slope_variance at the fitted model, except
/// that a fitted term the curve does not fix (a = c^2 with se(a) > a, i.e. z < 1) enters
/// at its one-sided upper bound a + z_p se(a), z_p = Phi^-1(model.confidence), counted
/// as known; Satterthwaite's degrees of freedom from the other terms' se(a) (infinite
/// when none is uncertain). R's interval keeps rate_slope_variance and
/// rate_slope_degrees_of_freedom (derivation: analysis/src/fit_record.cpp).
struct SlopeNullModel {
  double variance = 0.0;
  double degrees_of_freedom = 0.0;
};
SlopeNullModel rate_slope_null_model(const FitResult& model, long rate_samples, double tau0);

/// The model of the points' joint scatter that the weighted fits' intervals rest on,
/// for a record of input.n_phase_points phase points at input.tau0 (both required) and
/// noise with coefficients c (SI; rate ramp is approximated, see the implementation):
/// the correlation of the variance estimates at the input's taus (row-major M x M,
/// unit diagonal) and each point's EDF 2 E[s]^2 / Var(s), both for the Gaussian noise
/// mixture exactly (overlapping ADEV; non-overlapped ADEV with a lattice approximation
/// off the diagonal). Throws InputError as fit() does for a bad curve.
struct PointScatterModel {
  std::vector<double> correlation;
  std::vector<double> edf;
};
PointScatterModel point_scatter_model(const FitInput& input, const NoiseCoefficients& c,
                                      RampModel ramp = RampModel::random_walk_equivalent);
std::string_view name(RampModel r);
RampModel parse_ramp_model(std::string_view text);  ///< "rw-fm" or "deterministic"; throws InputError

}  // namespace gyronoise::analysis
