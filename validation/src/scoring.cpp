#include "gyronoise/validation/scoring.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <boost/math/distributions/binomial.hpp>

#include "gyronoise/core/error.hpp"

namespace gyronoise::validation {
namespace {

double median_of(std::vector<double> values) {
  GYRONOISE_EXPECTS(!values.empty());
  const std::size_t mid = values.size() / 2;
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(mid), values.end());
  const double upper = values[mid];
  if (values.size() % 2 == 1) return upper;
  const double lower = *std::max_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(mid));
  return 0.5 * (lower + upper);
}

double mean_of(const std::vector<double>& values) {
  double sum = 0.0;
  for (double v : values) sum += v;  // in trial order: deterministic
  return sum / static_cast<double>(values.size());
}

/// Sample standard deviation (n - 1 denominator); needs >= 2 values.
double sample_sd(const std::vector<double>& values, double mean) {
  double sum = 0.0;
  for (double v : values) sum += (v - mean) * (v - mean);
  return std::sqrt(sum / static_cast<double>(values.size() - 1));
}

void score_point_estimates(const std::vector<double>& values, CoefficientScore& s) {
  const double n = static_cast<double>(values.size());
  const double mean = mean_of(values);
  std::vector<double> squared_errors, relative_errors;
  squared_errors.reserve(values.size());
  relative_errors.reserve(values.size());
  for (double v : values) {
    squared_errors.push_back((v - s.truth) * (v - s.truth));
    relative_errors.push_back(std::fabs(v - s.truth) / s.truth);
  }
  const double mse = mean_of(squared_errors);
  s.mean = mean;
  s.bias = mean - s.truth;
  s.rmse = std::sqrt(mse);
  s.relative_bias = *s.bias / s.truth;
  s.relative_rmse = *s.rmse / s.truth;
  s.median_relative_error = median_of(relative_errors);
  if (values.size() >= 2) {
    const double sd = sample_sd(values, mean);
    s.standard_deviation = sd;
    s.mean_standard_error = sd / std::sqrt(n);
    // Morris, White & Crowther (2019) Table 6: MCSE(MSE) = sd of squared errors / sqrt(n);
    // delta method for the square root: d sqrt(u) = du / (2 sqrt(u)).
    const double mse_se = sample_sd(squared_errors, mse) / std::sqrt(n);
    s.rmse_standard_error = *s.rmse > 0.0 ? mse_se / (2.0 * *s.rmse) : 0.0;
  }
}

void score_intervals(const std::vector<const TermSample*>& with_interval, CoefficientScore& s) {
  s.intervals = static_cast<long>(with_interval.size());
  if (with_interval.empty()) return;
  std::vector<double> widths;
  widths.reserve(with_interval.size());
  for (const TermSample* t : with_interval) {
    const bool covers = t->upper_bound ? s.truth <= t->ci_high : t->ci_low <= s.truth && s.truth <= t->ci_high;
    if (covers) ++s.covered;
    if (t->upper_bound) {
      ++s.bounds;
      if (covers) ++s.bounds_covered;
    }
    widths.push_back((t->ci_high - t->ci_low) / s.truth);
  }
  if (s.bounds > 0) s.bound_coverage = static_cast<double>(s.bounds_covered) / static_cast<double>(s.bounds);
  const double n = static_cast<double>(s.intervals);
  const double p = static_cast<double>(s.covered) / n;
  s.coverage = p;
  s.coverage_standard_error = std::sqrt(p * (1.0 - p) / n);
  const ProportionInterval ci = clopper_pearson(s.covered, s.intervals);
  s.coverage_ci_low = ci.low;
  s.coverage_ci_high = ci.high;
  s.median_relative_interval_width = median_of(std::move(widths));
}

}  // namespace

ProportionInterval clopper_pearson(long successes, long trials, double confidence) {
  GYRONOISE_EXPECTS(trials > 0 && successes >= 0 && successes <= trials);
  GYRONOISE_EXPECTS(confidence > 0.0 && confidence < 1.0);
  using boost::math::binomial_distribution;
  const double tail = 0.5 * (1.0 - confidence);
  const auto n = static_cast<double>(trials);
  const auto k = static_cast<double>(successes);
  return {binomial_distribution<>::find_lower_bound_on_p(n, k, tail),
          binomial_distribution<>::find_upper_bound_on_p(n, k, tail)};
}

void ResolvabilityCriterion::validate() const {
  if (!(max_relative_rmse > 0.0) || !std::isfinite(max_relative_rmse))
    throw InputError("must be a finite number > 0",
                     {.source = "validation options", .key = "max_relative_rmse",
                      .value = std::to_string(max_relative_rmse)});
  if (!(max_failure_fraction >= 0.0 && max_failure_fraction < 1.0))
    throw InputError("must be in [0, 1)", {.source = "validation options", .key = "max_failure_fraction",
                                           .value = std::to_string(max_failure_fraction)});
}

CoefficientScore score_coefficient(NoiseTerm term, double truth, std::span<const TermSample> samples,
                                   const ResolvabilityCriterion& criterion) {
  GYRONOISE_EXPECTS(truth > 0.0 && std::isfinite(truth));
  CoefficientScore s;
  s.term = term;
  s.truth = truth;
  s.trials = static_cast<long>(samples.size());
  std::vector<double> values;
  std::vector<const TermSample*> with_interval;
  for (const TermSample& t : samples) {
    if (!t.estimated || !std::isfinite(t.value)) continue;  // a non-finite value counts as a failure
    values.push_back(t.value);
    if (t.has_interval && std::isfinite(t.ci_low) && std::isfinite(t.ci_high)) with_interval.push_back(&t);
  }
  s.estimates = static_cast<long>(values.size());
  s.failures = s.trials - s.estimates;
  if (!values.empty()) score_point_estimates(values, s);
  score_intervals(with_interval, s);
  const double failure_fraction =
      s.trials > 0 ? static_cast<double>(s.failures) / static_cast<double>(s.trials) : 1.0;
  s.resolved = s.relative_rmse.has_value() && *s.relative_rmse <= criterion.max_relative_rmse &&
               failure_fraction <= criterion.max_failure_fraction;
  return s;
}

}  // namespace gyronoise::validation
