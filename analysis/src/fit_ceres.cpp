// The weighted log-AVAR problem solved with Ceres (Levenberg-Marquardt with bounds, or
// on one face of the bounds: the active-set solve of fit_weighted.cpp), the face's
// optimality test, and the covariance from ceres::Covariance.
#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

#include <ceres/ceres.h>

#include "fit_internal.hpp"
#include "gyronoise/core/error.hpp"

namespace gyronoise::analysis::fit_detail {
namespace {

/// r_j = sqrt(w_j) (t_j - ln sum_i B_ji s_i x_i), parameters x_i = a_i / s_i >= 0 (the
/// scales s_i make the x_i of order one whatever the units). Analytic Jacobian
/// dr_j/dx_i = -sqrt(w_j) B_ji s_i / model_j.
class LogAvarResiduals final : public ceres::CostFunction {
 public:
  LogAvarResiduals(const LogProblem& problem, const Eigen::VectorXd& scales)
      : problem_(problem), scales_(scales) {
    set_num_residuals(static_cast<int>(problem.basis.rows()));
    mutable_parameter_block_sizes()->push_back(static_cast<int>(problem.basis.cols()));
  }

  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    const double* x = parameters[0];
    const auto M = problem_.basis.rows();
    const auto n = problem_.basis.cols();
    for (Eigen::Index j = 0; j < M; ++j) {
      double model = 0.0;
      for (Eigen::Index i = 0; i < n; ++i) model += problem_.basis(j, i) * scales_[i] * x[i];
      if (!(model > 0.0) || !std::isfinite(model)) return false;  // Ceres rejects the step
      residuals[j] = problem_.sqrt_w[j] * (problem_.target[j] - std::log(model));
      if (jacobians != nullptr && jacobians[0] != nullptr)
        for (Eigen::Index i = 0; i < n; ++i)
          jacobians[0][j * n + i] = -problem_.sqrt_w[j] * problem_.basis(j, i) * scales_[i] / model;
    }
    return true;
  }

 private:
  const LogProblem& problem_;
  const Eigen::VectorXd& scales_;
};

/// A problem over x (owned by the caller), bounded below by 0.
std::unique_ptr<ceres::Problem> build(const LogProblem& problem, const Eigen::VectorXd& scales,
                                      std::vector<double>& x) {
  auto p = std::make_unique<ceres::Problem>();
  p->AddResidualBlock(new LogAvarResiduals(problem, scales), nullptr, x.data());
  for (std::size_t i = 0; i < x.size(); ++i) p->SetParameterLowerBound(x.data(), static_cast<int>(i), 0.0);
  return p;
}

}  // namespace

namespace {

ceres::Solver::Options solver_options() {
  ceres::Solver::Options options;
  options.minimizer_type = ceres::TRUST_REGION;
  options.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  options.linear_solver_type = ceres::DENSE_QR;
  options.max_num_iterations = 200;
  options.function_tolerance = 1e-13;
  options.gradient_tolerance = 1e-13;
  options.parameter_tolerance = 1e-11;
  options.num_threads = 1;
  options.logging_type = ceres::SILENT;
  options.minimizer_progress_to_stdout = false;
  return options;
}

Solution solved(const LogProblem& problem, const Eigen::VectorXd& scales, const std::vector<double>& x,
                const ceres::Solver::Summary& summary) {
  const auto n = problem.basis.cols();
  Solution s;
  s.a.resize(n);
  for (Eigen::Index i = 0; i < n; ++i) s.a[i] = x[static_cast<std::size_t>(i)] * scales[i];
  s.cost = problem.cost(s.a);
  s.converged = summary.termination_type == ceres::CONVERGENCE && std::isfinite(s.cost);
  if (!s.converged) s.message = summary.message;
  return s;
}

}  // namespace

Solution solve_ceres(const LogProblem& problem, const Eigen::VectorXd& start, const Eigen::VectorXd& scales) {
  const auto n = problem.basis.cols();
  std::vector<double> x(static_cast<std::size_t>(n));
  // Start slightly inside the bounds: a term at exactly zero has to be pushed off by the
  // trust region, which it does, but an interior start avoids needless boundary steps.
  for (Eigen::Index i = 0; i < n; ++i) x[static_cast<std::size_t>(i)] = std::max(start[i] / scales[i], 1e-4);
  auto p = build(problem, scales, x);
  ceres::Solver::Summary summary;
  ceres::Solve(solver_options(), p.get(), &summary);
  return solved(problem, scales, x, summary);
}

Solution solve_ceres_face(const LogProblem& problem, const Eigen::VectorXd& start, const Eigen::VectorXd& scales,
                          const std::vector<int>& at_zero) {
  const auto n = problem.basis.cols();
  GYRONOISE_EXPECTS(static_cast<Eigen::Index>(at_zero.size()) < n);
  std::vector<double> x(static_cast<std::size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i) x[static_cast<std::size_t>(i)] = std::max(start[i] / scales[i], 1e-4);
  for (int i : at_zero) x[static_cast<std::size_t>(i)] = 0.0;
  ceres::Problem p;
  p.AddResidualBlock(new LogAvarResiduals(problem, scales), nullptr, x.data());
  if (!at_zero.empty()) p.SetManifold(x.data(), new ceres::SubsetManifold(static_cast<int>(n), at_zero));
  ceres::Solver::Summary summary;
  ceres::Solve(solver_options(), &p, &summary);
  Solution s = solved(problem, scales, x, summary);
  if ((s.a.array() < 0.0).any()) {  // left the feasible set: not a point of this problem
    s.converged = false;
    s.message = "the unbounded face solve left a >= 0";
  }
  return s;
}

bool optimal_at_zero(const LogProblem& problem, const Eigen::VectorXd& a, const std::vector<int>& at_zero) {
  // d(0.5 sum r^2)/da_i = -sum_j sqrt(w_j) r_j B_ji / model_j; at a_i = 0 the bound is
  // active at an optimum only if this is >= 0 (raising a_i would not lower the cost).
  // Tolerance: rounding of the sum relative to its largest term.
  const Eigen::VectorXd model = problem.basis * a;
  for (int i : at_zero) {
    double gradient = 0.0, largest = 0.0;
    for (Eigen::Index j = 0; j < model.size(); ++j) {
      const double r = problem.sqrt_w[j] * (problem.target[j] - std::log(model[j]));
      const double term = -problem.sqrt_w[j] * r * problem.basis(j, i) / model[j];
      gradient += term;
      largest = std::max(largest, std::fabs(term));
    }
    if (gradient < -1e-9 * largest) return false;
  }
  return true;
}

bool ceres_bread(const LogProblem& problem, const Eigen::VectorXd& a, const Eigen::VectorXd& scales,
                 Eigen::MatrixXd& bread) {
  const auto n = problem.basis.cols();
  std::vector<double> x(static_cast<std::size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i) x[static_cast<std::size_t>(i)] = a[i] / scales[i];
  auto p = build(problem, scales, x);
  ceres::Covariance::Options options;
  options.algorithm_type = ceres::DENSE_SVD;  // reports rank deficiency instead of guessing
  options.num_threads = 1;
  ceres::Covariance covariance(options);
  std::vector<std::pair<const double*, const double*>> blocks{{x.data(), x.data()}};
  if (!covariance.Compute(blocks, p.get())) return false;
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> cx(n, n);
  if (!covariance.GetCovarianceBlock(x.data(), x.data(), cx.data())) return false;
  // (J_x^T J_x)^-1 with J_x = J_a diag(s): back to a-space.
  bread = scales.asDiagonal() * cx * scales.asDiagonal();
  return bread.allFinite();
}

}  // namespace gyronoise::analysis::fit_detail
