// The baseline of the common ROS tools (e.g. imu_utils, allan_variance_ros): the same
// five-term variance model fitted by UNWEIGHTED least squares of ln AVAR, with no EDF
// weights, no bias correction of ln of a chi-square, and no interval. Non-negativity as
// for ceres (bounds on c^2). Automatic terms: all five are fitted and a term that ends at
// zero is reported as not fitted.
#include <cmath>

#include "fit_internal.hpp"
#include "gyronoise/core/error.hpp"
#include "gyronoise/core/noise_model.hpp"

namespace gyronoise::analysis::fit_detail {

FitResult fit_unweighted(const Curve& curve, const FitOptions& options) {
  const bool automatic = !options.terms.has_value();
  const std::vector<NoiseTerm> terms = automatic ? automatic_start(curve) : requested_terms(options);
  if (terms.size() >= curve.size())
    throw InputError("too few taus for the requested terms: " + std::to_string(terms.size()) +
                         " terms need at least " + std::to_string(terms.size() + 1) + " points",
                     {.source = "curve", .key = "points", .value = std::to_string(curve.size())});
  LogProblem problem;
  problem.terms = terms;
  const auto M = static_cast<Eigen::Index>(curve.size());
  problem.basis.resize(M, static_cast<Eigen::Index>(terms.size()));
  problem.target.resize(M);
  problem.sqrt_w = Eigen::VectorXd::Ones(M);
  for (Eigen::Index j = 0; j < M; ++j) {
    for (std::size_t i = 0; i < terms.size(); ++i)
      problem.basis(j, static_cast<Eigen::Index>(i)) =
          model::basis(terms[i], curve.tau[static_cast<std::size_t>(j)]);
    problem.target[j] = std::log(curve.avar[static_cast<std::size_t>(j)]);
  }
  const Eigen::VectorXd scales = term_scales(curve, terms);
  const Solution s = solve_ceres(problem, nonnegative_start(curve, problem), scales);

  FitResult result;
  if (!s.converged) result.notes.push_back({.code = FitNoteCode::solver_not_converged, .detail = s.message});
  int fitted = 0;
  Eigen::VectorXd a = s.a;
  for (std::size_t i = 0; i < terms.size(); ++i) {
    const auto I = static_cast<Eigen::Index>(i);
    if (automatic && a[I] <= 1e-12 * scales[I]) {
      a[I] = 0.0;
      result.notes.push_back({.code = FitNoteCode::term_at_zero, .term = terms[i]});
      continue;
    }
    TermEstimate& t = result.terms[static_cast<std::size_t>(terms[i])];
    t.fitted = true;
    t.value = t.ci_low = t.ci_high = std::sqrt(a[I]);
    ++fitted;
  }
  fill_quality(curve, expand(terms, a), fitted, result);
  return result;
}

}  // namespace gyronoise::analysis::fit_detail
