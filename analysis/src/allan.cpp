// The Allan engine: estimator, noise identification, EDF and interval per tau.
#include "gyronoise/analysis/allan.hpp"

#include <cmath>
#include <optional>
#include <string>

#include "gyronoise/analysis/noise_id.hpp"
#include "gyronoise/core/error.hpp"
#include "gyronoise/core/text.hpp"
#include "noise_identifier.hpp"

namespace gyronoise::analysis {
namespace {

/// Widest alpha range of any estimator (the Hadamard family measures down to -4).
constexpr int kMinAlphaAny = -4;
constexpr int kMaxAlpha = 2;


void check_alpha_in(int alpha, int lo, const std::string& key, const std::string& what) {
  if (alpha < lo || alpha > kMaxAlpha)
    throw InputError("alpha must be an integer in [" + std::to_string(lo) + ", 2]" + what,
                     {.key = key, .value = std::to_string(alpha)});
}

/// The alpha of every averaging factor under a fixed or per-tau policy.
std::vector<int> given_alphas(const NoiseIdPolicy& policy, Estimator e, std::size_t n_taus) {
  const std::string range = " (the range " + std::string(name(e)) + " can measure)";
  if (policy.mode == NoiseIdPolicy::Mode::fixed) {
    check_alpha_in(policy.alpha, traits(e).min_alpha, "noise.alpha", range);
    return std::vector<int>(n_taus, policy.alpha);
  }
  if (policy.alphas.size() != n_taus)
    throw InputError(
        "per-tau noise types need one alpha per averaging factor: the grid has " +
            std::to_string(n_taus),
        {.key = "noise.alphas", .value = std::to_string(policy.alphas.size()) + " alphas"});
  for (int a : policy.alphas) check_alpha_in(a, traits(e).min_alpha, "noise.alphas", range);
  return policy.alphas;
}

/// Stable32's Alpha column: each tau identified alone, the previous alpha as fallback.
std::vector<int> stable32_alphas(std::span<const double> x, std::span<const long> ms, Estimator e) {
  const NoiseIdentifier identifier(x, ms, e);  // one survey of the record for every factor
  std::vector<int> out;
  int previous_alpha = 0;  // white FM until a point is identified (Stable32 carries forward)
  for (std::size_t k = 0; k < ms.size(); ++k)
    out.push_back(previous_alpha = identifier.identify(k, previous_alpha).alpha);
  return out;
}

/// The alpha behind each factor's EDF under the policy.
std::vector<int> noise_types(const NoiseIdPolicy& policy, Estimator e, std::span<const double> x,
                             std::span<const long> ms) {
  switch (policy.mode) {
    case NoiseIdPolicy::Mode::automatic: return identify_alphas_carried(x, ms, e);
    case NoiseIdPolicy::Mode::stable32: return stable32_alphas(x, ms, e);
    case NoiseIdPolicy::Mode::fixed:
    case NoiseIdPolicy::Mode::per_tau: break;
  }
  return given_alphas(policy, e, ms.size());
}

std::string too_few_phase_points(Estimator e, long n) {
  const long needed = minimum_phase_points(e);
  return "too few samples: " + std::string(name(e)) + " needs at least " + std::to_string(needed) +
         " phase points (" + std::to_string(needed - 1) + " rate or " + std::to_string(needed) +
         " angle samples); the phase data has " + std::to_string(n);
}

std::vector<long> grid_or_throw(Estimator e, long n, double tau0, const TauGrid& taus) {
  if (n < minimum_phase_points(e)) throw InputError(too_few_phase_points(e, n));
  std::vector<long> ms = averaging_factors(taus, tau0, e, n);
  if (ms.empty()) throw InputError(too_few_phase_points(e, n));
  return ms;
}

}  // namespace

void AllanOptions::validate() const {
  if (!(confidence > 0.0 && confidence < 1.0))
    throw InputError("the confidence level must lie strictly between 0 and 1 (e.g. 0.683)",
                     {.key = "confidence", .value = text::number(confidence, 10)});
  if (noise.mode == NoiseIdPolicy::Mode::fixed)
    check_alpha_in(noise.alpha, kMinAlphaAny, "noise.alpha", "");
  if (noise.mode == NoiseIdPolicy::Mode::per_tau)
    for (int a : noise.alphas) check_alpha_in(a, kMinAlphaAny, "noise.alphas", "");
  BatchOptions{threads}.validate();
}

AllanCurve allan(Estimator e, std::span<const double> x, double tau0, const AllanOptions& options) {
  options.validate();
  if (!(tau0 > 0.0 && std::isfinite(tau0)))
    throw InputError("the sample interval must be a positive, finite number of seconds",
                     {.key = "tau0", .value = text::number(tau0, 10)});
  const long n = static_cast<long>(x.size());
  const std::vector<long> ms = grid_or_throw(e, n, tau0, options.taus);
  const std::vector<int> alphas = noise_types(options.noise, e, x, ms);

  const std::vector<VarianceEstimate> estimates =
      variances(e, x, tau0, ms, BatchOptions{options.threads});
  AllanCurve curve{.estimator = e, .tau0_s = tau0, .n_phase_points = n};
  curve.points.reserve(ms.size());
  for (std::size_t k = 0; k < ms.size(); ++k) {
    const long m = ms[k];
    const int alpha = alphas[k];
    AllanPoint p;
    p.tau_s = static_cast<double>(m) * tau0;
    p.m = m;
    p.n_terms = estimates[k].n_terms;
    p.deviation = std::sqrt(estimates[k].variance);
    p.alpha = alpha;
    p.edf = edf(e, alpha, m, n, options.edf_model);
    const Interval ci = deviation_interval(p.deviation, p.edf, options.confidence);
    p.ci_low = ci.low;
    p.ci_high = ci.high;
    curve.points.push_back(p);
  }
  return curve;
}

}  // namespace gyronoise::analysis
