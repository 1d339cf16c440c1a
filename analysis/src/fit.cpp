// The fit interface: method names, options, input checks and dispatch.
#include "gyronoise/analysis/fit.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "fit_correlation.hpp"
#include "fit_internal.hpp"
#include "gyronoise/core/error.hpp"
#include "gyronoise/core/text.hpp"

namespace gyronoise::analysis {
namespace {

constexpr std::array kMethodNames{std::pair{FitMethod::ceres, "ceres"},
                                  std::pair{FitMethod::nlopt, "nlopt"},
                                  std::pair{FitMethod::slopes, "slopes"},
                                  std::pair{FitMethod::paper, "paper"},
                                  std::pair{FitMethod::unweighted, "unweighted"}};

ErrorContext point_context(std::size_t index, const char* key, double value) {
  return {.source = "curve", .line = static_cast<long>(index) + 1, .key = key, .value = text::number(value, 10)};
}

}  // namespace

std::string_view name(FitMethod m) {
  for (const auto& [method, text] : kMethodNames)
    if (method == m) return text;
  return "?";
}

FitMethod parse_fit_method(std::string_view text) {
  for (const auto& [method, name_text] : kMethodNames)
    if (text == name_text) return method;
  throw InputError("unknown fit method; expected one of ceres, nlopt, slopes, paper, unweighted",
                   {.key = "method", .value = std::string(text)});
}

std::string_view name(RampModel r) { return r == RampModel::deterministic ? "deterministic" : "rw-fm"; }

RampModel parse_ramp_model(std::string_view text) {
  if (text == "rw-fm") return RampModel::random_walk_equivalent;
  if (text == "deterministic") return RampModel::deterministic;
  throw InputError("unknown ramp model; expected rw-fm or deterministic", {.key = "ramp_model", .value = std::string(text)});
}

void check_fit_grid(const TauGrid& grid, const ErrorContext& where) {
  const bool too_dense = grid.kind == TauGrid::Kind::per_decade && grid.points_per_decade > kMaxFitPointsPerDecade;
  const bool too_many = grid.taus_s.size() > kMaxFitPoints;
  if (!too_dense && !too_many) return;
  ErrorContext named = where;
  named.value = too_dense ? "log:" + std::to_string(grid.points_per_decade) : std::to_string(grid.taus_s.size()) + " taus";
  throw InputError("a fit takes at most log:" + std::to_string(kMaxFitPointsPerDecade) + " or a list of " +
                       std::to_string(kMaxFitPoints) +
                       " taus (neighbouring taus are correlated: a denser grid adds no information but costs "
                       "O(M^2) time and memory)",
                   named);
}

void FitOptions::validate() const {
  if (!(confidence > 0.0 && confidence < 1.0))
    throw InputError("must lie strictly between 0 and 1", {.key = "confidence", .value = text::number(confidence, 10)});
  if (max_reweight_iterations < 1 || max_reweight_iterations > 100)
    throw InputError("must be in [1, 100]", {.key = "max_reweight_iterations",
                                             .value = std::to_string(max_reweight_iterations)});
  if (!(selection_z > 0.0 && std::isfinite(selection_z)))
    throw InputError("must be a positive number", {.key = "selection_z", .value = text::number(selection_z, 10)});
  if (!(misfit_p_value >= 0.0 && misfit_p_value < 1.0))
    throw InputError("must be in [0, 1)", {.key = "misfit_p_value", .value = text::number(misfit_p_value, 10)});
  if (terms) {
    if (terms->empty()) throw InputError("at least one term must be fitted", {.key = "terms"});
    for (std::size_t i = 0; i < terms->size(); ++i)
      for (std::size_t j = i + 1; j < terms->size(); ++j)
        if ((*terms)[i] == (*terms)[j])
          throw InputError("a term is listed twice", {.key = "terms", .value = std::string(symbol((*terms)[i]))});
  }
}

NoiseCoefficients FitResult::coefficients() const {
  NoiseCoefficients c;
  for (auto t : kAllTerms) c[t] = terms[static_cast<std::size_t>(t)].fitted ? terms[static_cast<std::size_t>(t)].value : 0.0;
  return c;
}

namespace fit_detail {
namespace {

void check_point(const AllanPoint& p, std::size_t i, bool knows_record) {
  if (!std::isfinite(p.tau_s) || p.tau_s <= 0.0)
    throw InputError("tau must be a positive finite number of seconds", point_context(i, "tau_s", p.tau_s));
  if (!std::isfinite(p.deviation))
    throw InputError("the Allan deviation is not a finite number", point_context(i, "deviation", p.deviation));
  if (p.deviation <= 0.0)
    throw InputError("the Allan deviation must be > 0 at every tau (zero means a constant signal "
                     "or a curve of zeros, which has no noise to fit)",
                     point_context(i, "deviation", p.deviation));
  if (!std::isfinite(p.edf) || p.edf < 0.0 || (p.edf == 0.0 && !knows_record))
    throw InputError("the equivalent degrees of freedom must be a finite number > 0 (or the "
                     "record length must be known so that it can be computed)",
                     point_context(i, "edf", p.edf));
}

/// The averaging factor of point i, from its m or from tau / tau0, checked against both.
long averaging_factor(const AllanPoint& p, std::size_t i, double tau0) {
  long m = p.m;
  if (m <= 0) m = std::lround(p.tau_s / tau0);
  if (m < 1 || std::fabs(static_cast<double>(m) * tau0 - p.tau_s) > 1e-6 * p.tau_s)
    throw InputError("tau is not a multiple m * tau0 of the sample interval tau0 = " + text::number(tau0, 10) + " s",
                     point_context(i, "tau_s", p.tau_s));
  return m;
}

}  // namespace

Curve validated_curve(const FitInput& input) {
  const auto& pts = input.points;
  if (pts.size() < 2)
    throw InputError("too few taus: a fit needs at least 2 points of the Allan curve",
                     {.source = "curve", .key = "points", .value = std::to_string(pts.size())});
  if (pts.size() > kMaxFitPoints)
    throw InputError("too many taus: a fit takes at most " + std::to_string(kMaxFitPoints) +
                         " points (the taus' correlation costs O(M^2); neighbouring taus this dense add no "
                         "information)",
                     {.source = "curve", .key = "points", .value = std::to_string(pts.size())});
  const bool all_zero =
      std::all_of(pts.begin(), pts.end(), [](const AllanPoint& p) { return p.deviation == 0.0; });
  if (all_zero)
    throw InputError("the Allan curve is all zeros (a constant signal): there is no noise to fit",
                     {.source = "curve", .key = "deviation", .value = "0"});
  if (input.n_phase_points < 0 || !std::isfinite(input.tau0) || input.tau0 < 0.0 ||
      ((input.n_phase_points > 0) != (input.tau0 > 0.0)))
    throw InputError("record facts must be both known (N > 0 and tau0 > 0) or both unknown (0)",
                     {.source = "curve", .key = "n_phase_points/tau0",
                      .value = std::to_string(input.n_phase_points) + "/" + text::number(input.tau0, 10)});
  if (input.estimator != Estimator::adev && input.estimator != Estimator::oadev)
    throw InputError("the five-term model is that of the Allan variance: fit an adev or oadev curve "
                     "(the other estimators have other expectations for the same noise)",
                     {.source = "curve", .key = "estimator", .value = std::string(name(input.estimator))});
  Curve c;
  c.estimator = input.estimator;
  c.n_phase_points = input.n_phase_points;
  c.tau0 = input.tau0;
  const bool record = c.knows_record();
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const AllanPoint& p = pts[i];
    check_point(p, i, record);
    if (i > 0 && !(p.tau_s > pts[i - 1].tau_s))
      throw InputError("taus must be strictly increasing", point_context(i, "tau_s", p.tau_s));
    long m = p.m;
    if (record) {
      m = averaging_factor(p, i, c.tau0);
      if (traits(c.estimator).difference.order * m + 1 > c.n_phase_points)
        throw InputError("tau is too long for the record of " + std::to_string(c.n_phase_points) +
                             " phase points", point_context(i, "tau_s", p.tau_s));
    }
    c.tau.push_back(p.tau_s);
    c.avar.push_back(p.deviation * p.deviation);
    c.m.push_back(m);
    c.n_terms.push_back(p.n_terms);
    c.input_edf.push_back(p.edf);
    c.input_alpha.push_back(std::clamp(p.alpha, -2, 2));
  }
  return c;
}

std::vector<NoiseTerm> requested_terms(const FitOptions& options) {
  if (options.terms) {
    std::vector<NoiseTerm> t = *options.terms;
    std::sort(t.begin(), t.end());
    return t;
  }
  return {kAllTerms.begin(), kAllTerms.end()};
}

}  // namespace fit_detail

PointScatterModel point_scatter_model(const FitInput& input, const NoiseCoefficients& c, RampModel ramp) {
  const fit_detail::Curve curve = fit_detail::validated_curve(input);
  if (!curve.knows_record())
    throw InputError("the scatter model needs the record length and sample interval",
                     {.source = "curve", .key = "n_phase_points/tau0", .value = "0"});
  const auto table = fit_detail::correlation_table(curve);
  fit_detail::SquaredCoefficients a{};
  for (auto t : kAllTerms) {
    if (!(std::isfinite(c[t]) && c[t] >= 0.0))
      throw InputError("coefficients must be finite and >= 0", {.key = std::string(symbol(t)), .value = text::number(c[t], 10)});
    a[static_cast<std::size_t>(t)] = c[t] * c[t];
  }
  if (std::all_of(a.begin(), a.end(), [](double v) { return v == 0.0; }))
    throw InputError("at least one coefficient must be > 0", {.key = "coefficients", .value = "0"});
  const auto weights =
      fit_detail::scatter_weights(a, curve.tau0, curve.tau.back(), ramp == RampModel::deterministic);
  PointScatterModel out;
  out.correlation.resize(curve.size() * curve.size());
  table->correlation(weights, out.correlation);
  const Eigen::VectorXd model = fit_detail::model_avar(curve, a);
  for (std::size_t j = 0; j < curve.size(); ++j)
    out.edf.push_back(table->model_edf(j, weights, model[static_cast<Eigen::Index>(j)], curve.tau0));
  return out;
}

FitResult fit(const FitInput& input, const FitOptions& options) {
  return fit_detail::fit_curve(input, options, std::nullopt);
}

FitResult fit_detail::fit_curve(const FitInput& input, const FitOptions& options, std::optional<NoiseTerm> excluded) {
  return fit_prepared(prepared_curve(input, options, excluded), options);
}

fit_detail::Curve fit_detail::prepared_curve(const FitInput& input, const FitOptions& options,
                                             std::optional<NoiseTerm> excluded) {
  options.validate();
  Curve curve = validated_curve(input);
  curve.deterministic_ramp = options.ramp_model == RampModel::deterministic;
  if (excluded) curve.candidate[static_cast<std::size_t>(*excluded)] = false;
  return curve;
}

FitResult fit_detail::fit_prepared(const Curve& curve, const FitOptions& options, const SquaredCoefficients* warm) {
  FitResult result;
  switch (options.method) {
    case FitMethod::ceres:
    case FitMethod::nlopt: result = fit_weighted(curve, options, warm); break;
    case FitMethod::unweighted: result = fit_unweighted(curve, options); break;
    case FitMethod::slopes: result = fit_slopes(curve, options); break;
    case FitMethod::paper: result = fit_paper(curve, options); break;
  }
  result.method = options.method;
  result.confidence = options.confidence;
  for (auto t : kAllTerms) result.terms[static_cast<std::size_t>(t)].term = t;
  return result;
}

}  // namespace gyronoise::analysis
