#pragma once
// Internals shared by the fit methods (analysis/src/fit*.cpp). Not installed.
#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "gyronoise/analysis/fit.hpp"

namespace gyronoise::analysis::fit_detail {

class CorrelationTable;

/// The input curve, checked, in SI, ascending in tau.
struct Curve {
  std::vector<double> tau;        ///< s
  std::vector<double> avar;       ///< (rad/s)^2, > 0
  std::vector<long> m;            ///< averaging factors (0 where unknown)
  std::vector<long> n_terms;      ///< terms averaged (0 where unknown)
  std::vector<double> input_edf;  ///< as given, > 0
  std::vector<int> input_alpha;   ///< as given
  Estimator estimator = Estimator::oadev;
  long n_phase_points = 0;        ///< 0: unknown
  double tau0 = 0.0;              ///< s, 0: unknown
  bool deterministic_ramp = false;  ///< FitOptions::ramp_model == deterministic
  /// Terms the automatic selection may choose (fit_record takes R from the record's
  /// trend, not from the curve).
  std::array<bool, 5> candidate{true, true, true, true, true};
  /// The tau-correlation table of this curve when the caller holds it (the coefficient
  /// tracks' cache by window length, davar_tracks.cpp); null: CorrelationTable::cached.
  std::shared_ptr<const CorrelationTable> correlation;

  std::size_t size() const { return tau.size(); }
  /// The record facts needed to recompute each point's EDF (N, tau0, every m).
  bool knows_record() const { return n_phase_points > 0 && tau0 > 0.0; }
  /// analysis::edf(estimator, alpha, m[j], N), computed once per (alpha, point): the
  /// re-weighting and the term selection ask for the same values many times.
  double edf_of(int alpha, std::size_t j) const;
  /// Takes over the EDFs `other` has computed when they are this curve's too (same
  /// estimator, N and averaging factors: the EDF depends on nothing else), as for the
  /// consecutive windows of one length of a DAVAR track. Changes no value, only speed.
  void share_edfs(const Curve& other);

 private:
  mutable std::array<std::vector<double>, 7> edf_memo_;  ///< by alpha + 4, per point (0: not yet)
};

/// Checks the input (InputError naming the point and the rule) and converts it.
Curve validated_curve(const FitInput& input);

/// The curve's tau-correlation table: curve.correlation when set, else the shared
/// cache's (CorrelationTable::cached). Requires curve.knows_record().
std::shared_ptr<const CorrelationTable> correlation_table(const Curve& curve);

/// Squared coefficients c_i^2 in NoiseTerm order (SI); the model is linear in them.
using SquaredCoefficients = std::array<double, 5>;

/// Noise type alpha (S_y ~ f^alpha) whose EDF a point dominated by `term` has:
/// Q -> +2 (white PM), N -> 0 (white FM), B -> -1 (flicker FM), K -> -2 (random-walk
/// FM), R -> -2 (treated as random-walk FM: the Allan family has no EDF below -2).
int term_alpha(NoiseTerm term);

/// Per-point statistics of ln(sigma_hat^2): EDF nu, weight 1/trigamma(nu/2) and the
/// mean bias digamma(nu/2) - ln(nu/2) of the log of a scaled chi-square (docs/theory.md s.4).
struct PointStatistics {
  std::vector<double> edf;
  std::vector<int> alpha;
  std::vector<double> weight;
  std::vector<double> bias;
};

/// Statistics from the input EDFs and alphas.
PointStatistics input_statistics(const Curve& curve);
/// Statistics with each point's EDF recomputed (analysis::edf) for the noise type of
/// the model's dominant term there (with a deterministic ramp dominant: the scatter
/// model's EDF). Requires curve.knows_record().
PointStatistics model_statistics(const Curve& curve, const SquaredCoefficients& a);
/// Model AVAR sum_i a_i basis_i(tau) at each point.
Eigen::VectorXd model_avar(const Curve& curve, const SquaredCoefficients& a);

/// Weighted chi2 of a coefficient set against the curve (same for every method):
/// residual_j = sqrt(w_j) (ln s_j - ln model_j - bias_j). Also ln(s_j / model_j).
struct Quality {
  double chi2 = 0.0;
  std::vector<double> residuals;
};
Quality quality(const Curve& curve, const SquaredCoefficients& a, const PointStatistics& stats);

/// V = W^1/2 Cov(ln s) W^1/2, the covariance of the points' ln AVAR estimates under
/// model `a` (fit_correlation.hpp: the exact mixture, diagonal trigamma(nu_model / 2)),
/// scaled by the fit's weights W; the identity when the record facts are unknown (the
/// weights then being the only statement of the variances). Sets `modelled`.
Eigen::MatrixXd whitened_covariance(const Curve& curve, const SquaredCoefficients& a,
                                    const PointStatistics& stats, bool& modelled);

/// Number of terms averaged at each point (from the input, else the estimator's
/// formula for N phase points: see estimators.hpp).
std::vector<long> terms_averaged(const Curve& curve);

/// One weighted problem in log-AVAR space for a fixed term set and fixed statistics:
///   r_j = sqrt(w_j) (y_j - bias_j - ln sum_i a_i B_ji),  a_i >= 0.
struct LogProblem {
  std::vector<NoiseTerm> terms;
  Eigen::MatrixXd basis;   ///< M x n, basis_i(tau_j)
  Eigen::VectorXd target;  ///< y_j - bias_j, y = ln s
  Eigen::VectorXd sqrt_w;  ///< sqrt of the weights
  double cost(const Eigen::VectorXd& a) const;  ///< 0.5 sum r^2; +inf if a model <= 0
};
LogProblem make_problem(const Curve& curve, const std::vector<NoiseTerm>& terms,
                        const PointStatistics& stats);

/// Largest value each term's a_i can take without exceeding the curve anywhere
/// (min_j s_j / B_ji): the natural scale of a_i.
Eigen::VectorXd term_scales(const Curve& curve, const std::vector<NoiseTerm>& terms);

/// Non-negative weighted linear least squares in variance space with relative errors,
/// min sum_j w_j ((s_j - sum_i a_i B_ji) / s_j)^2, a >= 0, by enumerating the active
/// sets (n <= 5) of at most max_active terms: the starting point of the non-linear fits.
Eigen::VectorXd nonnegative_start(const Curve& curve, const LogProblem& problem,
                                  std::size_t max_active = 5);

struct Solution {
  Eigen::VectorXd a;       ///< squared coefficients of problem.terms, >= 0
  double cost = 0.0;       ///< 0.5 sum r^2
  bool converged = false;
  std::string message;     ///< solver report when not converged
};

/// Levenberg-Marquardt (Ceres) with bounds a >= 0, from `start`.
Solution solve_ceres(const LogProblem& problem, const Eigen::VectorXd& start,
                     const Eigen::VectorXd& scales);
/// Ceres on the face a_i = 0 for i in at_zero (held constant), the other terms free and
/// unbounded (the bounds' projected line search is most of a bounded solve's cost, and
/// where it stalls at a bound the face solve finishes the job); not converged when it
/// ends outside a >= 0. Requires at_zero.size() < terms (none: the unbounded problem).
Solution solve_ceres_face(const LogProblem& problem, const Eigen::VectorXd& start, const Eigen::VectorXd& scales,
                          const std::vector<int>& at_zero);
/// The Karush-Kuhn-Tucker condition of the bounds at_zero at a: no term at zero could
/// lower the cost by growing (gradient >= 0 to rounding).
bool optimal_at_zero(const LogProblem& problem, const Eigen::VectorXd& a, const std::vector<int>& at_zero);
/// NLopt: global DIRECT-L over ln a in a box around the scales, then BOBYQA polish.
Solution solve_nlopt(const LogProblem& problem, const Eigen::VectorXd& scales);

/// (G^T G)^-1 of the whitened Jacobian G_ji = sqrt(w_j) B_ji / model_j in a-space,
/// computed with ceres::Covariance; false if G is rank-deficient.
bool ceres_bread(const LogProblem& problem, const Eigen::VectorXd& a, const Eigen::VectorXd& scales,
                 Eigen::MatrixXd& bread);

/// Expands squared coefficients of a term subset to all five (0 elsewhere).
SquaredCoefficients expand(const std::vector<NoiseTerm>& terms, const Eigen::VectorXd& a);

/// fit() with `excluded` (if any) left out of the automatic selection's candidates.
FitResult fit_curve(const FitInput& input, const FitOptions& options, std::optional<NoiseTerm> excluded);

/// Marks an automatic term that the record does not resolve (z_score < 2) and turns its
/// interval into the one-sided upper bound [0, c + z_p se(c)] at `confidence`
/// (z_p = Phi^-1(confidence)) of its estimate c (its value is left to the caller).
void bound_unresolved(TermEstimate& t, double confidence);

/// fit_curve's first half: options validated, the input checked and converted, the
/// ramp model and the excluded candidate set (InputError as fit()).
Curve prepared_curve(const FitInput& input, const FitOptions& options, std::optional<NoiseTerm> excluded);
/// fit_curve's second half: the method on a prepared curve; `warm` as fit_weighted's.
FitResult fit_prepared(const Curve& curve, const FitOptions& options, const SquaredCoefficients* warm = nullptr);

/// Methods.
/// ceres, nlopt. `warm` (listed terms only; ignored by the automatic selection): the
/// squared coefficients of a neighbouring curve's fit (a DAVAR window's neighbour), the
/// solver's start (the re-weighting starts from the curve's own EDFs, as cold: so the
/// result is the cold fit's to the solver's tolerance, reached in fewer iterations).
FitResult fit_weighted(const Curve& curve, const FitOptions& options, const SquaredCoefficients* warm = nullptr);
FitResult fit_unweighted(const Curve& curve, const FitOptions& options);
FitResult fit_slopes(const Curve& curve, const FitOptions& options);
FitResult fit_paper(const Curve& curve, const FitOptions& options);

/// Fills quality fields of a result of a method without its own weights (slopes,
/// paper, unweighted) from EDF weights at the fitted model.
void fill_quality(const Curve& curve, const SquaredCoefficients& a, int fitted_terms,
                  FitResult& result);

/// The terms the unweighted and paper methods fit when none are given: all five, or,
/// on a curve of fewer than six points, those of the best non-negative linear fit with
/// at most M - 1 terms.
std::vector<NoiseTerm> automatic_start(const Curve& curve);

/// Requested terms or all five for automatic selection.
std::vector<NoiseTerm> requested_terms(const FitOptions& options);

}  // namespace gyronoise::analysis::fit_detail
