// The seed paper's method (Zhang et al., Micromachines 2023, 14, 792, section 2.2),
// reproduced as written: the Allan DEVIATION is fitted by ordinary least squares as
//   sigma(tau) ~= sum_{i=-2}^{2} A_i tau^(i/2)                      (its Eq. 9)
// and the coefficients read from its Table 1:
//   Q = A_-2 / sqrt(3),  N = A_-1,  B = 1.505 A_0,  K = sqrt(3) A_1,  R = sqrt(2) A_2.
// (1.505 = 1 / 0.6645, the paper's value.) This model adds deviations, which do not add
// (the variances do), so it is biased wherever two terms overlap; it is kept as the
// paper's baseline. The paper says nothing of negative A_i: such a term is reported as
// not fitted, with a warning (the A_i are not refitted without it, as the paper would
// not). Automatic terms: all five, as in the paper (at most M - 1 on very short curves).
#include <cmath>
#include <numbers>
#include <string>

#include "fit_internal.hpp"
#include "gyronoise/core/error.hpp"

namespace gyronoise::analysis::fit_detail {
namespace {

/// Exponent i of tau^(i/2) for each term, and the Table 1 factor from A_i to the term.
int exponent(NoiseTerm t) { return static_cast<int>(t) - 2; }
double table1_factor(NoiseTerm t) {
  switch (t) {
    case NoiseTerm::Q: return 1.0 / std::sqrt(3.0);
    case NoiseTerm::N: return 1.0;
    case NoiseTerm::B: return 1.505;
    case NoiseTerm::K: return std::sqrt(3.0);
    case NoiseTerm::R: return std::numbers::sqrt2;
  }
  return 1.0;
}

}  // namespace

FitResult fit_paper(const Curve& curve, const FitOptions& options) {
  const std::vector<NoiseTerm> terms = options.terms ? requested_terms(options) : automatic_start(curve);
  if (terms.size() >= curve.size())
    throw InputError("too few taus for the requested terms: " + std::to_string(terms.size()) +
                         " terms need at least " + std::to_string(terms.size() + 1) + " points",
                     {.source = "curve", .key = "points", .value = std::to_string(curve.size())});
  const auto M = static_cast<Eigen::Index>(curve.size());
  const auto n = static_cast<Eigen::Index>(terms.size());
  Eigen::MatrixXd X(M, n);
  Eigen::VectorXd y(M);
  for (Eigen::Index j = 0; j < M; ++j) {
    const double tau = curve.tau[static_cast<std::size_t>(j)];
    y[j] = std::sqrt(curve.avar[static_cast<std::size_t>(j)]);
    for (Eigen::Index i = 0; i < n; ++i)
      X(j, i) = std::pow(tau, 0.5 * exponent(terms[static_cast<std::size_t>(i)]));
  }
  // Ordinary least squares; columns scaled to unit norm only for conditioning (the
  // solution is the same), by a rank-revealing QR.
  const Eigen::VectorXd norms = X.colwise().norm().transpose();
  const Eigen::MatrixXd Xs = X * norms.cwiseInverse().asDiagonal();
  const Eigen::VectorXd A = (Xs.colPivHouseholderQr().solve(y)).cwiseQuotient(norms);

  FitResult result;
  SquaredCoefficients full{};
  int fitted = 0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const NoiseTerm t = terms[static_cast<std::size_t>(i)];
    if (!(A[i] > 0.0) || !std::isfinite(A[i])) {
      result.notes.push_back({.code = FitNoteCode::paper_not_positive, .term = t,
                              .values = {static_cast<double>(exponent(t))}});
      continue;
    }
    TermEstimate& e = result.terms[static_cast<std::size_t>(t)];
    e.fitted = true;
    e.value = e.ci_low = e.ci_high = table1_factor(t) * A[i];
    full[static_cast<std::size_t>(t)] = e.value * e.value;
    ++fitted;
  }
  if (fitted == 0)
    throw InputError("the paper's method found no positive coefficient A_i on this curve",
                     {.source = "curve", .key = "method", .value = "paper"});
  fill_quality(curve, full, fitted, result);
  return result;
}

}  // namespace gyronoise::analysis::fit_detail
