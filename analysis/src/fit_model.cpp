// The five-term model in log-AVAR space: per-point statistics, the weighted problem,
// the quality measure shared by every method, and the correlation of the points.
#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <memory>
#include <span>

#include <boost/math/distributions/chi_squared.hpp>
#include <boost/math/special_functions/digamma.hpp>
#include <boost/math/special_functions/trigamma.hpp>

#include "fit_correlation.hpp"
#include "fit_internal.hpp"
#include "gyronoise/analysis/edf.hpp"
#include "gyronoise/core/error.hpp"
#include "gyronoise/core/noise_model.hpp"

namespace gyronoise::analysis::fit_detail {
namespace {

/// Weight and bias of ln(s) for a chi-square estimate with nu degrees of freedom:
/// nu s / sigma^2 ~ chi2(nu) gives E ln s = ln sigma^2 + psi(nu/2) - ln(nu/2) and
/// Var ln s = psi1(nu/2) (docs/theory.md s.4; Boost.Math digamma, trigamma).
void set_weight_and_bias(PointStatistics& s, std::size_t j) {
  const double half = 0.5 * s.edf[j];
  s.weight[j] = 1.0 / boost::math::trigamma(half);
  s.bias[j] = boost::math::digamma(half) - std::log(half);
}

PointStatistics sized(std::size_t n) {
  PointStatistics s;
  s.edf.resize(n);
  s.alpha.resize(n);
  s.weight.resize(n);
  s.bias.resize(n);
  return s;
}

}  // namespace

double Curve::edf_of(int alpha, std::size_t j) const {
  GYRONOISE_EXPECTS(alpha >= -4 && alpha <= 2 && j < size());
  auto& memo = edf_memo_[static_cast<std::size_t>(alpha + 4)];
  if (memo.empty()) memo.assign(size(), 0.0);
  if (memo[j] == 0.0) memo[j] = edf(estimator, alpha, m[j], n_phase_points);
  return memo[j];
}

void Curve::share_edfs(const Curve& other) {
  if (other.estimator == estimator && other.n_phase_points == n_phase_points && other.m == m)
    edf_memo_ = other.edf_memo_;
}

int term_alpha(NoiseTerm term) {
  switch (term) {
    case NoiseTerm::Q: return 2;
    case NoiseTerm::N: return 0;
    case NoiseTerm::B: return -1;
    case NoiseTerm::K: return -2;
    case NoiseTerm::R: return -2;
  }
  return 0;
}

PointStatistics input_statistics(const Curve& curve) {
  PointStatistics s = sized(curve.size());
  for (std::size_t j = 0; j < curve.size(); ++j) {
    s.alpha[j] = curve.input_alpha[j];
    s.edf[j] = curve.input_edf[j] > 0.0 ? curve.input_edf[j] : curve.edf_of(s.alpha[j], j);
    set_weight_and_bias(s, j);
  }
  return s;
}

namespace {
/// The term with the largest share of model `a`'s AVAR at point j.
NoiseTerm dominant_term(const Curve& curve, const SquaredCoefficients& a, std::size_t j) {
  double best = -1.0;
  NoiseTerm dominant = NoiseTerm::N;
  for (auto t : kAllTerms) {
    const double part = a[static_cast<std::size_t>(t)] * model::basis(t, curve.tau[j]);
    if (part > best) {
      best = part;
      dominant = t;
    }
  }
  return dominant;
}
}  // namespace

PointStatistics model_statistics(const Curve& curve, const SquaredCoefficients& a) {
  GYRONOISE_EXPECTS(curve.knows_record());
  PointStatistics s = sized(curve.size());
  std::shared_ptr<const CorrelationTable> table;  // only for deterministic-ramp points
  Eigen::VectorXd model;
  for (std::size_t j = 0; j < curve.size(); ++j) {
    const NoiseTerm dominant = dominant_term(curve, a, j);
    s.alpha[j] = term_alpha(dominant);
    if (curve.deterministic_ramp && dominant == NoiseTerm::R) {
      // A deterministic ramp has no EDF of its own: the point's scatter is that of the
      // noise around it (fit_correlation.hpp), usually far less than RW FM's.
      if (!table) {
        table = correlation_table(curve);
        model = model_avar(curve, a);
      }
      s.edf[j] = table->model_edf(j, scatter_weights(a, curve.tau0, curve.tau.back(), true),
                                  model[static_cast<Eigen::Index>(j)], curve.tau0);
    } else {
      s.edf[j] = curve.edf_of(s.alpha[j], j);
    }
    set_weight_and_bias(s, j);
  }
  return s;
}

Eigen::VectorXd model_avar(const Curve& curve, const SquaredCoefficients& a) {
  Eigen::VectorXd v(static_cast<Eigen::Index>(curve.size()));
  for (std::size_t j = 0; j < curve.size(); ++j) {
    double sum = 0.0;
    for (auto t : kAllTerms) sum += a[static_cast<std::size_t>(t)] * model::basis(t, curve.tau[j]);
    v[static_cast<Eigen::Index>(j)] = sum;
  }
  return v;
}

Quality quality(const Curve& curve, const SquaredCoefficients& a, const PointStatistics& stats) {
  Quality q;
  const Eigen::VectorXd model = model_avar(curve, a);
  for (std::size_t j = 0; j < curve.size(); ++j) {
    const double mj = model[static_cast<Eigen::Index>(j)];
    GYRONOISE_EXPECTS(mj > 0.0);
    const double log_ratio = std::log(curve.avar[j] / mj);
    q.residuals.push_back(log_ratio);
    const double r = log_ratio - stats.bias[j];
    q.chi2 += stats.weight[j] * r * r;
  }
  return q;
}

std::shared_ptr<const CorrelationTable> correlation_table(const Curve& curve) {
  GYRONOISE_EXPECTS(curve.knows_record());
  if (curve.correlation) return curve.correlation;
  return CorrelationTable::cached(curve.estimator, curve.n_phase_points, curve.m, terms_averaged(curve));
}

std::vector<long> terms_averaged(const Curve& curve) {
  std::vector<long> n(curve.size());
  const long N = curve.n_phase_points;
  for (std::size_t j = 0; j < curve.size(); ++j) {
    if (curve.n_terms[j] > 0) {
      n[j] = curve.n_terms[j];
      continue;
    }
    // The estimators' term counts (estimators.hpp, NIST SP 1065 section 5).
    n[j] = std::max(term_count(curve.estimator, N, curve.m[j]), 1L);
  }
  return n;
}

Eigen::MatrixXd whitened_covariance(const Curve& curve, const SquaredCoefficients& a,
                                    const PointStatistics& stats, bool& modelled) {
  const auto M = static_cast<Eigen::Index>(curve.size());
  modelled = curve.knows_record();
  if (!modelled) return Eigen::MatrixXd::Identity(M, M);
  const auto table = correlation_table(curve);
  const auto weights = scatter_weights(a, curve.tau0, curve.tau.back(), curve.deterministic_ramp);
  // The row-major correlation goes straight into V (symmetric: the storage order of
  // the Eigen matrix does not matter) and is scaled in place.
  Eigen::MatrixXd v(M, M);
  table->correlation(weights, std::span<double>(v.data(), static_cast<std::size_t>(M * M)));
  const Eigen::VectorXd model = model_avar(curve, a);
  // sqrt(w_j Var ln s_j), Var ln s_j = trigamma(nu_j / 2) with nu_j the model's own EDF
  // 2 E[s]^2 / Var s of the noise mixture at that point.
  Eigen::VectorXd scale(M);
  for (Eigen::Index j = 0; j < M; ++j) {
    const auto J = static_cast<std::size_t>(j);
    const double nu = table->model_edf(J, weights, model[j], curve.tau0);
    scale[j] = std::sqrt(stats.weight[J] * boost::math::trigamma(0.5 * nu));
  }
  for (Eigen::Index k = 0; k < M; ++k)
    for (Eigen::Index j = 0; j < M; ++j) v(j, k) *= scale[j] * scale[k];
  return v;
}

double LogProblem::cost(const Eigen::VectorXd& a) const {
  const Eigen::VectorXd model = basis * a;
  double sum = 0.0;
  for (Eigen::Index j = 0; j < model.size(); ++j) {
    if (!(model[j] > 0.0)) return std::numeric_limits<double>::infinity();
    const double r = sqrt_w[j] * (target[j] - std::log(model[j]));
    sum += r * r;
  }
  return 0.5 * sum;
}

LogProblem make_problem(const Curve& curve, const std::vector<NoiseTerm>& terms,
                        const PointStatistics& stats) {
  const auto M = static_cast<Eigen::Index>(curve.size());
  const auto n = static_cast<Eigen::Index>(terms.size());
  LogProblem p;
  p.terms = terms;
  p.basis.resize(M, n);
  p.target.resize(M);
  p.sqrt_w.resize(M);
  for (Eigen::Index j = 0; j < M; ++j) {
    const auto J = static_cast<std::size_t>(j);
    for (Eigen::Index i = 0; i < n; ++i)
      p.basis(j, i) = model::basis(terms[static_cast<std::size_t>(i)], curve.tau[J]);
    p.target[j] = std::log(curve.avar[J]) - stats.bias[J];
    p.sqrt_w[j] = std::sqrt(stats.weight[J]);
  }
  return p;
}

Eigen::VectorXd term_scales(const Curve& curve, const std::vector<NoiseTerm>& terms) {
  Eigen::VectorXd s(static_cast<Eigen::Index>(terms.size()));
  for (std::size_t i = 0; i < terms.size(); ++i) {
    double lowest = std::numeric_limits<double>::infinity();
    for (std::size_t j = 0; j < curve.size(); ++j)
      lowest = std::min(lowest, curve.avar[j] / model::basis(terms[i], curve.tau[j]));
    s[static_cast<Eigen::Index>(i)] = lowest;
  }
  return s;
}

Eigen::VectorXd nonnegative_start(const Curve& curve, const LogProblem& problem,
                                  std::size_t max_active) {
  const auto M = problem.basis.rows();
  const auto n = problem.basis.cols();
  const Eigen::VectorXd scales = term_scales(curve, problem.terms);
  // Rows scaled to relative errors, columns to the term scales (conditioning).
  Eigen::MatrixXd A(M, n);
  Eigen::VectorXd b(M);
  for (Eigen::Index j = 0; j < M; ++j) {
    const double s = curve.avar[static_cast<std::size_t>(j)];
    for (Eigen::Index i = 0; i < n; ++i) A(j, i) = problem.sqrt_w[j] * problem.basis(j, i) * scales[i] / s;
    b[j] = problem.sqrt_w[j];
  }
  // Every active set, in order of size then mask; a larger set must lower the cost by a
  // relative 1e-12 to win, so among exact fits the smallest set is kept.
  Eigen::VectorXd best = Eigen::VectorXd::Zero(n);
  double best_cost = std::numeric_limits<double>::infinity();
  for (std::size_t size = 1; size <= std::min<std::size_t>(max_active, static_cast<std::size_t>(n)); ++size) {
    for (unsigned mask = 1; mask < (1u << n); ++mask) {
      if (static_cast<std::size_t>(std::popcount(mask)) != size) continue;
      std::vector<Eigen::Index> active;
      for (Eigen::Index i = 0; i < n; ++i)
        if (mask & (1u << i)) active.push_back(i);
      Eigen::MatrixXd As(M, static_cast<Eigen::Index>(active.size()));
      for (std::size_t k = 0; k < active.size(); ++k) As.col(static_cast<Eigen::Index>(k)) = A.col(active[k]);
      const Eigen::VectorXd x = As.colPivHouseholderQr().solve(b);
      if ((x.array() <= 0.0).any() || !x.allFinite()) continue;
      const double cost = (As * x - b).squaredNorm();
      if (cost < best_cost * (1.0 - 1e-12) - 1e-300) {
        best_cost = cost;
        best.setZero();
        for (std::size_t k = 0; k < active.size(); ++k) best[active[k]] = x[static_cast<Eigen::Index>(k)];
      }
    }
  }
  return best.cwiseProduct(scales);
}

SquaredCoefficients expand(const std::vector<NoiseTerm>& terms, const Eigen::VectorXd& a) {
  SquaredCoefficients full{};
  for (std::size_t i = 0; i < terms.size(); ++i)
    full[static_cast<std::size_t>(terms[i])] = a[static_cast<Eigen::Index>(i)];
  return full;
}

std::vector<NoiseTerm> automatic_start(const Curve& curve) {
  const std::vector<NoiseTerm> all(kAllTerms.begin(), kAllTerms.end());
  const std::size_t cap = curve.size() - 1;
  if (all.size() <= cap) return all;
  // Fewer than six points: the terms of the best non-negative linear fit with at most
  // M - 1 active terms, so that a degree of freedom remains.
  const LogProblem p = make_problem(curve, all, input_statistics(curve));
  const Eigen::VectorXd a = nonnegative_start(curve, p, cap);
  std::vector<NoiseTerm> kept;
  for (std::size_t i = 0; i < all.size(); ++i)
    if (a[static_cast<Eigen::Index>(i)] > 0.0) kept.push_back(all[i]);
  return kept;
}

void fill_quality(const Curve& curve, const SquaredCoefficients& a, int fitted_terms,
                  FitResult& result) {
  const PointStatistics stats = curve.knows_record() ? model_statistics(curve, a) : input_statistics(curve);
  const Quality q = quality(curve, a, stats);
  result.chi2 = q.chi2;
  result.residuals = q.residuals;
  result.degrees_of_freedom = std::max(0, static_cast<int>(curve.size()) - fitted_terms);
  result.chi2_per_dof = result.degrees_of_freedom > 0 ? q.chi2 / result.degrees_of_freedom : 0.0;
  result.chi2_expected = result.degrees_of_freedom;
  // These methods do not model the taus' correlation: their chi2 is referred to
  // chi-square on degrees_of_freedom, as chi2_expected states.
  if (result.degrees_of_freedom > 0 && !std::isfinite(q.chi2))
    result.p_value = 0.0;  // a misfit beyond any chi-square's tail
  else if (result.degrees_of_freedom > 0)
    result.p_value = boost::math::cdf(
        boost::math::complement(boost::math::chi_squared(result.degrees_of_freedom), q.chi2));
  result.edf = stats.edf;
  result.alpha = stats.alpha;
}

}  // namespace gyronoise::analysis::fit_detail
