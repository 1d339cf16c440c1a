// The weighted methods (ceres, the default, and nlopt): EDF-weighted least squares of
// the five-term variance model in log-AVAR space, re-weighted until each point's EDF
// follows the fitted model's local noise type; automatic term selection; intervals
// from the sandwich covariance with the taus' correlation.
//
// Objective (docs/theory.md s.4):
//   min_a sum_j w_j (ln s_j - bias_j - ln sum_i a_i basis_i(tau_j))^2,   a_i = c_i^2 >= 0,
//   w_j = 1 / trigamma(nu_j / 2),   bias_j = digamma(nu_j / 2) - ln(nu_j / 2),
// the variance and mean offset of ln of a chi-square estimate with nu_j EDF, so the fit
// is unbiased in ln AVAR and each point counts by its information.
//
// Bounds a >= 0: by active sets, each face solved by Ceres without bounds
// (active_set_ceres below; docs/davar-tracks.md, "Exact optima"), Ceres' own bounded
// solve the fallback.
//
// Covariance of a (the "sandwich"): with G the whitened Jacobian (G_ji = sqrt(w_j)
// basis_i(tau_j) / model_j) and V = W^1/2 Cov(ln s) W^1/2 the covariance of the
// points' ln s_j under the fitted model (fit_correlation.hpp: the exact covariance of
// the estimates of one record for the noise mixture, correlations and variances),
//   Cov(a) = (G^T G)^-1 G^T V G (G^T G)^-1,
// which reduces to the usual (G^T G)^-1 (from ceres::Covariance) when the weights are
// the exact inverse variances of independent points (V = I), and stays right for
// correlated ones (and for weights that are only approximately right, e.g. an EDF of
// the dominant noise type at a crossover) without inverting a near-singular V. The
// same V gives the chi-square's null distribution: E chi2 = tr((I - H) V), H the hat
// matrix, and Satterthwaite's scaled chi-square g chi2_h with g = tr(A^2) / tr(A),
// h = tr(A)^2 / tr(A^2), A = (I - H) V (I - H).
//
// Intervals for c = sqrt(a) at level p, z = Phi^-1((1 + p) / 2): Wald on the reported
// coefficient itself, c -+ z se(c) with se(c) = se(a) / (2 c) (delta method), the lower
// end clipped at 0; a term at the bound a = 0 gets [0, sqrt(z se(a))]. Chosen over Wald
// in a (too short above small estimates) and in ln a (too short below large ones) by
// coverage on synthetic curves and simulated records (tests/analysis/test_fit_statistics.cpp).
//
// Term selection ("auto"): stepwise forward (select_terms below). A term is kept only
// if its squared coefficient is significant, z_i = a_i / se(a_i) >= selection_z
// (se from the interval covariance, so including the taus' correlation); the default
// and why (a missing term biases its neighbours, a spurious one only widens them):
// FitOptions::selection_z and docs/validation.md, "Why z >= 1". Start from the best
// single term; add, of the terms that would be significant, the one that lowers chi2
// most; drop any term that loses its significance; stop when none qualifies. (Backward elimination
// from all five fails on collinear sets: over a short range B + R mimics K, and the
// combination the data do not follow can survive.)
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <string>

#include <boost/math/distributions/chi_squared.hpp>
#include <boost/math/distributions/normal.hpp>

#include "fit_internal.hpp"
#include "fit_selection_adjusted.hpp"
#include "gyronoise/core/error.hpp"
#include "gyronoise/core/text.hpp"
#include "gyronoise/core/noise_model.hpp"

namespace gyronoise::analysis::fit_detail {
namespace {

/// One term set fitted with re-weighting.
struct TermFit {
  std::vector<NoiseTerm> terms;
  PointStatistics stats;
  LogProblem problem;
  Eigen::VectorXd scales;
  Solution solution;
  int iterations = 0;
};

/// The terms at exactly zero in a.
std::vector<int> zero_terms(const Eigen::VectorXd& a) {
  std::vector<int> zeros;
  for (Eigen::Index i = 0; i < a.size(); ++i)
    if (a[i] == 0.0) zeros.push_back(static_cast<int>(i));
  return zeros;
}

/// The bounds a >= 0 by active sets, each face solved by Ceres without bounds: from the
/// terms at zero in `start`, solve the free terms; a term that goes negative joins the
/// zeros (from its last feasible value); at a feasible face optimum, a zero whose
/// gradient says it should grow (Karush-Kuhn-Tucker) is freed; done when neither
/// happens. Ceres' own bounds handling (a projected line search) is most of a bounded
/// solve's cost and can stop short of a bound by ~1e-3 of the cost (docs/davar-tracks.md,
/// "Exact optima"); this finds the optimum to the solver's tolerance. Not converged
/// (the caller falls back to the bounded solve) when a face does not converge or the
/// sets cycle.
Solution active_set_ceres(const LogProblem& problem, const Eigen::VectorXd& start, const Eigen::VectorXd& scales) {
  const auto n = start.size();
  std::vector<int> zeros = zero_terms(start);
  if (zeros.size() == static_cast<std::size_t>(n)) zeros.clear();
  Eigen::VectorXd from = start;
  Solution face;
  for (int pass = 0; pass < 4 * static_cast<int>(n) + 2; ++pass) {
    face = solve_ceres_face(problem, from, scales, zeros);
    const bool negative = (face.a.array() < 0.0).any();
    if (!face.converged && !negative) return face;
    if (negative) {
      for (Eigen::Index i = 0; i < n; ++i)
        if (face.a[i] < 0.0) zeros.push_back(static_cast<int>(i));
      std::sort(zeros.begin(), zeros.end());
      zeros.erase(std::unique(zeros.begin(), zeros.end()), zeros.end());
      if (zeros.size() == static_cast<std::size_t>(n)) break;
      from = face.a.cwiseMax(0.0);
      continue;
    }
    std::vector<int> keep;
    for (int i : zeros)
      if (optimal_at_zero(problem, face.a, {i})) keep.push_back(i);
    if (keep.size() == zeros.size()) return face;
    zeros = std::move(keep);
    from = face.a;
  }
  face.converged = false;
  face.message = "the active sets of the bounds did not settle";
  return face;
}

/// The solver of a method. ceres: the active-set solve above, else (a face that does not
/// converge) Ceres with bounds; when that does not converge either (a hard curve) it
/// restarts from the NLopt global optimum and keeps the better of the two.
Solution solve(const LogProblem& problem, const Eigen::VectorXd& start, const Eigen::VectorXd& scales,
               FitMethod method, std::vector<FitNote>& notes) {
  if (method == FitMethod::nlopt) return solve_nlopt(problem, scales);
  Solution exact = active_set_ceres(problem, start, scales);
  if (exact.converged) return exact;
  Solution s = solve_ceres(problem, start, scales);
  if (s.converged) return s;
  const Solution global = solve_nlopt(problem, scales);
  Solution polished = solve_ceres(problem, global.a, scales);
  notes.push_back({.code = FitNoteCode::solver_restarted, .detail = s.message});
  if (!(polished.cost <= s.cost)) return s;
  return polished;
}

/// The EDFs of a noise type are discrete (equal or not); those of points a deterministic
/// ramp dominates move continuously with the fit (converging linearly, by about 1e-4 a
/// pass), and count as settled within 1e-3: a weight that close is as good as exact
/// beside the EDF's own approximation.
bool same_edf(const PointStatistics& a, const PointStatistics& b) {
  for (std::size_t j = 0; j < a.edf.size(); ++j)
    if (std::fabs(a.edf[j] - b.edf[j]) > 1e-3 * a.edf[j]) return false;
  return true;
}

/// Fits one term set with EDF re-weighting, from `start` (squared coefficients of
/// `terms`) or, when it has no positive entry, from the non-negative linear start, and
/// from the statistics `start_stats` (a neighbouring model's) or the input's.
TermFit fit_terms(const Curve& curve, const std::vector<NoiseTerm>& terms, const FitOptions& options,
                  const Eigen::VectorXd* start_hint, const PointStatistics* start_stats,
                  std::vector<FitNote>& notes) {
  TermFit f;
  f.terms = terms;
  f.stats = start_stats != nullptr ? *start_stats : input_statistics(curve);
  f.problem = make_problem(curve, terms, f.stats);
  f.scales = term_scales(curve, terms);
  Eigen::VectorXd start = (start_hint != nullptr && (start_hint->array() > 0.0).any())
                              ? *start_hint
                              : nonnegative_start(curve, f.problem);
  bool settled = !curve.knows_record();
  for (f.iterations = 1; f.iterations <= options.max_reweight_iterations; ++f.iterations) {
    f.solution = solve(f.problem, start, f.scales, options.method, notes);
    if (!curve.knows_record()) break;
    PointStatistics next = model_statistics(curve, expand(terms, f.solution.a));
    if (same_edf(next, f.stats)) {
      settled = true;
      break;
    }
    if (f.iterations == options.max_reweight_iterations) break;
    f.stats = std::move(next);
    f.problem = make_problem(curve, terms, f.stats);
    start = f.solution.a;
  }
  f.iterations = std::min(f.iterations, options.max_reweight_iterations);
  if (!settled)
    notes.push_back({.code = FitNoteCode::reweight_not_settled, .values = {static_cast<double>(f.iterations)}});
  return f;
}

/// The covariance of a and the fit's chi-square statistics.
struct Uncertainty {
  bool ok = false;
  Eigen::MatrixXd cov;
  double chi2 = 0.0;
  double expected = 0.0;
  double p_value = 1.0;
  double inflation = 1.0;
  bool modelled = false;
};

Eigen::MatrixXd whitened_jacobian(const TermFit& f) {
  const Eigen::VectorXd model = f.problem.basis * f.solution.a;
  Eigen::MatrixXd G = f.problem.basis;
  for (Eigen::Index j = 0; j < G.rows(); ++j) G.row(j) *= f.problem.sqrt_w[j] / model[j];
  return G;
}

Eigen::VectorXd whitened_residuals(const TermFit& f) {
  const Eigen::VectorXd model = f.problem.basis * f.solution.a;
  Eigen::VectorXd r(model.size());
  for (Eigen::Index j = 0; j < r.size(); ++j)
    r[j] = f.problem.sqrt_w[j] * (f.problem.target[j] - std::log(model[j]));
  return r;
}

/// P(X >= chi2) for X ~ g chi2_h (Satterthwaite), with tr A = sum lambda, tr A^2 = sum lambda^2.
double satterthwaite_p(double chi2, double trace_a, double trace_a2) {
  if (!(trace_a > 0.0 && trace_a2 > 0.0)) return 1.0;
  const double g = trace_a2 / trace_a;
  const double h = trace_a * trace_a / trace_a2;
  if (!std::isfinite(chi2 / g) || !std::isfinite(h)) return 0.0;  // a misfit beyond any chi-square's tail
  return boost::math::cdf(boost::math::complement(boost::math::chi_squared(h), chi2 / g));
}

/// (G^T G)^-1 in a-space by Eigen's LDLT (the same matrix ceres::Covariance returns),
/// for the many candidate models of the term selection; false if G^T G is singular
/// (reciprocal condition below 1e-14, Ceres' default threshold).
bool eigen_bread(const Eigen::MatrixXd& G, const Eigen::VectorXd& scales, Eigen::MatrixXd& bread) {
  const Eigen::MatrixXd Gs = G * scales.asDiagonal();
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(Gs.transpose() * Gs);
  const Eigen::VectorXd d = ldlt.vectorD().cwiseAbs();
  if (ldlt.info() != Eigen::Success || !(d.minCoeff() > 1e-14 * d.maxCoeff())) return false;
  bread = scales.asDiagonal() * ldlt.solve(Eigen::MatrixXd::Identity(G.cols(), G.cols())) * scales.asDiagonal();
  return bread.allFinite();
}

enum class Bread { ceres, eigen };

Uncertainty uncertainty(const Curve& curve, const TermFit& f, const FitOptions& options,
                        std::vector<FitNote>& notes, Bread how = Bread::eigen) {
  Uncertainty u;
  const Eigen::MatrixXd G = whitened_jacobian(f);
  const Eigen::VectorXd r = whitened_residuals(f);
  u.chi2 = r.squaredNorm();
  const auto M = G.rows();
  Eigen::MatrixXd bread;
  u.ok = how == Bread::ceres ? ceres_bread(f.problem, f.solution.a, f.scales, bread)
                             : eigen_bread(G, f.scales, bread);
  if (!u.ok) {
    u.expected = static_cast<double>(std::max<Eigen::Index>(0, M - G.cols()));
    return u;
  }
  const Eigen::MatrixXd V = options.tau_correlation == TauCorrelation::modelled
                                ? whitened_covariance(curve, expand(f.terms, f.solution.a), f.stats, u.modelled)
                                : Eigen::MatrixXd();
  const bool independent = V.size() == 0 || !u.modelled;
  // With H = G B G^T (B the bread) and A = (I - H) V (I - H), in n x n products only:
  //   tr A = tr V - tr(B S),  tr A^2 = tr V^2 - 2 tr(B U U^T) + tr(B S B S),
  // U = G^T V, S = U G (the meat). For V = I: tr A = tr A^2 = M - n.
  if (independent) {
    u.cov = bread;
    u.expected = static_cast<double>(M - G.cols());
    if (M > G.cols()) u.p_value = satterthwaite_p(u.chi2, u.expected, u.expected);
  } else {
    const Eigen::MatrixXd U = G.transpose() * V;  // n x M
    const Eigen::MatrixXd S = U * G;               // n x n
    u.cov = bread * S * bread;
    const Eigen::MatrixXd BS = bread * S;
    u.expected = V.trace() - BS.trace();
    const double trace_a2 = V.squaredNorm() - 2.0 * (bread * (U * U.transpose())).trace() + (BS * BS).trace();
    if (M > G.cols()) u.p_value = satterthwaite_p(u.chi2, u.expected, trace_a2);
  }
  if (u.p_value < options.misfit_p_value && u.expected > 0.0) {
    const double factor = u.chi2 / u.expected;
    u.cov *= factor;
    u.inflation = std::sqrt(factor);
    notes.push_back({.code = FitNoteCode::misfit_widened, .values = {u.chi2, u.expected, u.p_value, u.inflation}});
  }
  return u;
}

double z_score(const TermFit& f, const Uncertainty& u, Eigen::Index i) {
  const double se = std::sqrt(std::max(u.cov(i, i), 0.0));
  return se > 0.0 ? f.solution.a[i] / se : std::numeric_limits<double>::infinity();
}

void fill_terms(const TermFit& f, const Uncertainty& u, double confidence, FitResult& result) {
  const double z = boost::math::quantile(boost::math::normal(), 0.5 * (1.0 + confidence));
  for (std::size_t i = 0; i < f.terms.size(); ++i) {
    const auto I = static_cast<Eigen::Index>(i);
    TermEstimate& t = result.terms[static_cast<std::size_t>(f.terms[i])];
    const double a = f.solution.a[I];
    t.fitted = true;
    t.value = std::sqrt(a);
    t.ci_low = t.ci_high = t.value;
    if (!u.ok) continue;
    const double se = std::sqrt(std::max(u.cov(I, I), 0.0));
    t.has_interval = true;
    t.z_score = se > 0.0 ? a / se : 0.0;
    if (a > 0.0) {
      const double se_c = se / (2.0 * t.value);  // delta method: dc/da = 1 / (2 c)
      t.ci_low = std::max(0.0, t.value - z * se_c);
      t.ci_high = t.value + z * se_c;
    } else {  // at the bound: the linear term of c = sqrt(a) is infinite; bound a instead
      t.ci_low = 0.0;
      t.ci_high = std::sqrt(z * se);
    }
  }
}

/// Automatic terms kept between selection_z and 2: the curve supports them, but an
/// interval resting on the selected model is only as good as that model (in the
/// validation studies such terms were often absorbing a dropped neighbour's power, and
/// their two-sided intervals covered in 75-80 % of the trials). They are marked
/// unresolved and get a one-sided upper bound instead (fit_detail::bound_unresolved).
/// Kept because z >= selection_z, such a term's estimate is biased up by that very
/// test; its value becomes the one corrected for it (selection_adjusted_value), the
/// bound staying that of the estimate, which the note keeps (values[2]). With
/// selection_z >= 2 no term is kept below 2 but by the final covariance's rounding:
/// nothing to correct.
void unresolved_terms(FitResult& result, const FitOptions& options, std::vector<FitNote>& notes) {
  for (auto term : kAllTerms) {
    TermEstimate& t = result.terms[static_cast<std::size_t>(term)];
    if (!t.fitted || !t.has_interval || t.z_score >= 2.0) continue;
    bound_unresolved(t, options.confidence);
    FitNote note{.code = FitNoteCode::weakly_supported, .term = term, .values = {t.z_score, options.confidence}};
    if (options.selection_z < 2.0 && t.value > 0.0 && t.z_score > 0.0) {
      note.values.push_back(t.value);
      t.value = selection_adjusted_value(t.value, t.z_score, options.selection_z);
    }
    notes.push_back(std::move(note));
  }
}

/// A term set fitted, with its uncertainty and the notes of that fit alone.
struct Candidate {
  TermFit fit;
  Uncertainty u;
  std::vector<FitNote> notes;
};

Candidate evaluate(const Curve& curve, const std::vector<NoiseTerm>& terms, const FitOptions& options,
                   const Eigen::VectorXd* start, const PointStatistics* start_stats = nullptr) {
  Candidate c;
  c.fit = fit_terms(curve, terms, options, start, start_stats, c.notes);
  c.u = uncertainty(curve, c.fit, options, c.notes);
  return c;
}

/// Index of `term` in a fit's term list.
Eigen::Index index_of(const TermFit& f, NoiseTerm term) {
  return static_cast<Eigen::Index>(std::find(f.terms.begin(), f.terms.end(), term) - f.terms.begin());
}

/// The terms of `current` plus `added`, in order, and a start: the current
/// coefficients and a small share (1e-3 of its scale) of the new term.
std::pair<std::vector<NoiseTerm>, Eigen::VectorXd> extended(const Curve& curve, const Candidate& current,
                                                            NoiseTerm added) {
  std::vector<NoiseTerm> terms = current.fit.terms;
  terms.push_back(added);
  std::sort(terms.begin(), terms.end());
  const Eigen::VectorXd scales = term_scales(curve, terms);
  Eigen::VectorXd start(static_cast<Eigen::Index>(terms.size()));
  for (std::size_t i = 0; i < terms.size(); ++i) {
    const auto I = static_cast<Eigen::Index>(i);
    start[I] = terms[i] == added ? 1e-3 * scales[I] : current.fit.solution.a[index_of(current.fit, terms[i])];
  }
  return {terms, start};
}

/// chi2 of `current` plus `added`, predicted to first order at the current fit and
/// weights (a score test, no solve): with r the whitened residuals, g the whitened
/// derivative of the model's ln AVAR in the new term's a at a = 0 and g_perp its part
/// orthogonal to the current terms' columns G, one Gauss-Newton step lowers chi2 by
/// (g_perp . r)^2 / |g_perp|^2, and not at all when that step would make a negative.
/// Only ranks the candidates; each is then fitted in full in that order.
double screen(const Curve& curve, const Candidate& current, NoiseTerm added) {
  const TermFit& f = current.fit;
  const Eigen::MatrixXd G = whitened_jacobian(f);
  const Eigen::VectorXd r = whitened_residuals(f);
  const Eigen::VectorXd model = f.problem.basis * f.solution.a;
  Eigen::VectorXd g(r.size());
  for (Eigen::Index j = 0; j < g.size(); ++j)
    g[j] = f.problem.sqrt_w[j] * model::basis(added, curve.tau[static_cast<std::size_t>(j)]) / model[j];
  const Eigen::VectorXd g_perp = g - G * G.colPivHouseholderQr().solve(g);
  const double along = g_perp.dot(r);
  const double norm2 = g_perp.squaredNorm();
  const double chi2 = r.squaredNorm();
  if (!(along > 0.0) || !(norm2 > 1e-300)) return chi2;
  return chi2 - along * along / norm2;
}

Candidate with_term(const Curve& curve, const Candidate& current, NoiseTerm added, const FitOptions& options) {
  const auto [terms, start] = extended(curve, current, added);
  return evaluate(curve, terms, options, &start, &current.fit.stats);
}

/// Backward step: while a term other than `keep` has z < selection_z, drop the one
/// whose removal raises chi2 least. Returns the dropped terms.
std::vector<NoiseTerm> prune(const Curve& curve, Candidate& current, NoiseTerm keep,
                             const FitOptions& options, std::vector<FitNote>& notes) {
  std::vector<NoiseTerm> dropped;
  while (current.fit.terms.size() > 1) {
    const auto n = static_cast<Eigen::Index>(current.fit.terms.size());
    std::optional<Candidate> best;
    Eigen::Index drop = -1;
    for (Eigen::Index i = 0; i < n; ++i) {
      if (current.fit.terms[static_cast<std::size_t>(i)] == keep) continue;
      if (current.u.ok && z_score(current.fit, current.u, i) >= options.selection_z) continue;
      std::vector<NoiseTerm> rest = current.fit.terms;
      rest.erase(rest.begin() + i);
      Eigen::VectorXd start(n - 1);
      for (Eigen::Index k = 0, o = 0; k < n; ++k)
        if (k != i) start[o++] = current.fit.solution.a[k];
      Candidate c = evaluate(curve, rest, options, &start, &current.fit.stats);
      if (!best || c.u.chi2 < best->u.chi2) best = std::move(c), drop = i;
    }
    if (!best) break;
    const NoiseTerm term = current.fit.terms[static_cast<std::size_t>(drop)];
    FitNote note{.code = FitNoteCode::term_dropped, .term = term, .other_term = keep};
    if (current.u.ok) note.values = {z_score(current.fit, current.u, drop), options.selection_z};
    notes.push_back(std::move(note));
    dropped.push_back(term);
    current = std::move(*best);
  }
  return dropped;
}

/// Automatic term selection, stepwise forward: start from the single term that fits
/// best (least chi2); then, of the terms not yet in the model, add the one that lowers
/// chi2 most among those significant once added (z >= selection_z, from the interval
/// covariance); after each addition, drop any other term that has become insignificant
/// (prune). Stop when no term qualifies or M - 1 terms are in. Dropped terms are not
/// tried again. (The candidates are ranked by the score test of `screen`.)
Candidate select_terms(const Curve& curve, const FitOptions& options, std::vector<FitNote>& notes) {
  const std::size_t cap = std::min<std::size_t>(kAllTerms.size(), curve.size() - 1);
  // Candidates are ranked by their first-order chi2 (screen: no solve); the full fit
  // (re-weighting, covariance) is run for them in that order until one is significant.
  // A single term has the closed-form fit ln a = sum w (y - b - ln basis) / sum w.
  const PointStatistics input = input_statistics(curve);
  std::vector<std::pair<double, NoiseTerm>> singles;
  for (auto t : kAllTerms) {
    if (!curve.candidate[static_cast<std::size_t>(t)]) continue;
    const LogProblem p = make_problem(curve, {t}, input);
    const Eigen::VectorXd w = p.sqrt_w.cwiseAbs2();
    const Eigen::VectorXd d = p.target - p.basis.col(0).array().log().matrix();
    const double log_a = w.dot(d) / w.sum();
    singles.emplace_back(0.5 * w.dot((d.array() - log_a).square().matrix()), t);
  }
  std::stable_sort(singles.begin(), singles.end());
  Candidate current = evaluate(curve, {singles.front().second}, options, nullptr);
  std::vector<NoiseTerm> excluded;
  while (current.fit.terms.size() < cap) {
    std::vector<std::pair<double, NoiseTerm>> ranked;
    for (auto t : kAllTerms) {
      if (!curve.candidate[static_cast<std::size_t>(t)]) continue;
      const auto& in = current.fit.terms;
      if (std::find(in.begin(), in.end(), t) != in.end()) continue;
      if (std::find(excluded.begin(), excluded.end(), t) != excluded.end()) continue;
      ranked.emplace_back(screen(curve, current, t), t);
    }
    std::stable_sort(ranked.begin(), ranked.end());
    std::optional<Candidate> accepted;
    NoiseTerm added = NoiseTerm::Q;
    for (const auto& [cost, t] : ranked) {
      Candidate c = with_term(curve, current, t, options);
      if (c.u.ok && z_score(c.fit, c.u, index_of(c.fit, t)) >= options.selection_z) {
        accepted = std::move(c);
        added = t;
        break;
      }
    }
    if (!accepted) break;
    current = std::move(*accepted);
    for (NoiseTerm d : prune(curve, current, added, options, notes)) excluded.push_back(d);
  }
  if (current.fit.terms.size() < kAllTerms.size())
    notes.push_back({.code = FitNoteCode::terms_not_supported, .terms = current.fit.terms,
                     .values = {options.selection_z}});
  return current;
}

/// Compares the primary fit with the other solver on the same terms and statistics.
void cross_check(const Curve& curve, const TermFit& primary, const Uncertainty& u,
                 const FitOptions& options, std::vector<FitNote>& notes) {
  const bool primary_is_nlopt = options.method == FitMethod::nlopt;
  const Solution other =
      primary_is_nlopt
          ? solve_ceres(primary.problem, nonnegative_start(curve, primary.problem), primary.scales)
          : solve_nlopt(primary.problem, primary.scales);
  const double z = boost::math::quantile(boost::math::normal(), 0.5 * (1.0 + options.confidence));
  for (std::size_t i = 0; i < primary.terms.size(); ++i) {
    const auto I = static_cast<Eigen::Index>(i);
    const double a = primary.solution.a[I], b = other.a[I];
    const double se = u.ok ? std::sqrt(std::max(u.cov(I, I), 0.0)) : 0.0;
    const bool disagree = u.ok ? std::fabs(a - b) > z * se : std::fabs(a - b) > 1e-3 * std::max(a, b);
    if (disagree)
      notes.push_back({.code = FitNoteCode::solvers_disagree, .term = primary.terms[i], .solver = options.method,
                       .values = {std::sqrt(a), std::sqrt(b), primary.solution.cost, other.cost}});
  }
  if (other.cost < primary.solution.cost * (1.0 - 1e-9) - 1e-12)
    notes.push_back({.code = FitNoteCode::other_solver_lower, .solver = options.method,
                     .values = {other.cost, primary.solution.cost}});
}

}  // namespace

void bound_unresolved(TermEstimate& t, double confidence) {
  const double z_one_sided = boost::math::quantile(boost::math::normal(), confidence);
  // se(c) = se(a) / (2 c) = c / (2 z) with z = a / se(a) (delta method, as fill_terms)
  t.resolved = false;
  t.ci_low = 0.0;
  t.ci_high = t.z_score > 0.0 ? t.value * (1.0 + z_one_sided / (2.0 * t.z_score)) : t.ci_high;
}

namespace {
/// The evaluation of listed terms, cold or from a neighbour's squared coefficients
/// `warm` (fit_internal.hpp) as the solver's start. The re-weighting still starts from
/// the curve's own EDFs, as a cold fit does: at a crossover of two terms the
/// re-weighting can have two fixed points (the point's noise type that of either term,
/// each consistent with its own fit), and starting it from the neighbour's types would
/// pick the neighbour's, a result that depended on the start (docs/davar-tracks.md,
/// "The warm start"). A neighbour without a positive value among the terms starts cold.
Candidate listed_terms(const Curve& curve, const std::vector<NoiseTerm>& terms, const FitOptions& options,
                       const SquaredCoefficients* warm) {
  if (warm == nullptr) return evaluate(curve, terms, options, nullptr);
  Eigen::VectorXd start(static_cast<Eigen::Index>(terms.size()));
  for (std::size_t i = 0; i < terms.size(); ++i)
    start[static_cast<Eigen::Index>(i)] = (*warm)[static_cast<std::size_t>(terms[i])];
  return evaluate(curve, terms, options, &start);
}
}  // namespace

FitResult fit_weighted(const Curve& curve, const FitOptions& options, const SquaredCoefficients* warm) {
  FitResult result;
  std::vector<FitNote> notes;
  const bool automatic = !options.terms.has_value();
  const std::vector<NoiseTerm> terms = automatic ? std::vector<NoiseTerm>{} : requested_terms(options);
  if (!automatic && terms.size() >= curve.size())
    throw InputError("too few taus for the requested terms: " + std::to_string(terms.size()) +
                         " terms need at least " + std::to_string(terms.size() + 1) + " points",
                     {.source = "curve", .key = "points", .value = std::to_string(curve.size())});
  Candidate current = automatic ? select_terms(curve, options, notes)
                                : listed_terms(curve, terms, options, warm);
  // The reported covariance comes from ceres::Covariance (the selection's candidates use
  // the same (G^T G)^-1 from Eigen); its notes are those of the candidate's own fit.
  std::vector<FitNote> same_notes;
  current.u = uncertainty(curve, current.fit, options, same_notes, Bread::ceres);
  for (auto& note : current.notes) notes.push_back(std::move(note));
  const TermFit& f = current.fit;
  const Uncertainty& u = current.u;
  if (!u.ok) notes.push_back({.code = FitNoteCode::no_intervals});
  if (options.method == FitMethod::nlopt || options.cross_check) cross_check(curve, f, u, options, notes);

  fill_terms(f, u, options.confidence, result);
  if (automatic) unresolved_terms(result, options, notes);
  const SquaredCoefficients full = expand(f.terms, f.solution.a);
  const Quality q = quality(curve, full, f.stats);
  result.residuals = q.residuals;
  result.chi2 = u.chi2;
  result.degrees_of_freedom = static_cast<int>(curve.size() - f.terms.size());
  result.chi2_per_dof = result.degrees_of_freedom > 0 ? u.chi2 / result.degrees_of_freedom : 0.0;
  result.chi2_expected = u.expected;
  result.p_value = u.p_value;
  result.interval_inflation = u.inflation;
  result.correlation_modelled = u.modelled;
  result.reweight_iterations = f.iterations;
  result.edf = f.stats.edf;
  result.alpha = f.stats.alpha;
  result.notes = std::move(notes);
  if (!curve.knows_record() && options.tau_correlation == TauCorrelation::modelled)
    result.notes.push_back({.code = FitNoteCode::record_length_unknown});
  return result;
}

}  // namespace gyronoise::analysis::fit_detail
