#pragma once
// Scoring one coefficient's Monte Carlo estimates against the simulator's truth.
//
// Every statistic is computed in trial order from the per-trial samples, so it is
// bit-identical for any thread count. Values are SI (core/coefficients.hpp); the
// relative statistics are dimensionless. A statistic that does not exist for the
// data (no estimate at all, fewer than two, no interval) is std::nullopt, never NaN.
#include <optional>
#include <span>

#include "gyronoise/core/coefficients.hpp"

namespace gyronoise::validation {

/// One trial's outcome for one coefficient.
struct TermSample {
  bool estimated = false;     ///< false: the fit threw, or the method left the term out
  double value = 0.0;         ///< SI; meaningful only when estimated
  bool has_interval = false;  ///< the method gave a confidence interval for the term
  double ci_low = 0.0;        ///< SI
  double ci_high = 0.0;       ///< SI
  /// The fit marked the term unresolved (TermEstimate::resolved false): the interval is
  /// the one-sided upper bound [0, ci_high], which covers when truth <= ci_high.
  bool upper_bound = false;
};

/// When a method is said to resolve a coefficient from records like the simulated
/// one (stated in docs/validation.md and in every report.md): its estimates exist in
/// at least 1 - max_failure_fraction of the trials AND their RMSE is at most
/// max_relative_rmse times the true value. Defaults: failures <= 5 %, RMSE <= 50 %,
/// i.e. the record tells the coefficient to within a factor of about 1.5 in typical
/// trials; a coefficient outside this is reported as unresolved, not as a number.
struct ResolvabilityCriterion {
  double max_relative_rmse = 0.5;       ///< dimensionless, > 0
  double max_failure_fraction = 0.05;   ///< in [0, 1)
  void validate() const;                ///< throws InputError naming the field
};

/// The summary of one coefficient over all trials of one method.
struct CoefficientScore {
  NoiseTerm term = NoiseTerm::N;
  double truth = 0.0;  ///< SI, > 0 (only terms present in the truth are scored)
  long trials = 0;     ///< trials run
  long estimates = 0;  ///< trials with an estimate
  long failures = 0;   ///< trials - estimates (fit threw or term not fitted)

  // Over the trials with an estimate, SI:
  std::optional<double> mean;
  std::optional<double> bias;                 ///< mean - truth
  std::optional<double> standard_deviation;   ///< sample SD (n - 1), needs >= 2 estimates
  std::optional<double> rmse;                 ///< sqrt(mean((estimate - truth)^2))
  /// Monte Carlo standard error of the RMSE: se(MSE) = sd((e - truth)^2) / sqrt(n)
  /// (Morris, White & Crowther, Stat. Med. 38 (2019) 2074, Table 6), carried to the
  /// square root by the delta method, se(RMSE) = se(MSE) / (2 RMSE). Needs >= 2 estimates.
  std::optional<double> rmse_standard_error;
  std::optional<double> mean_standard_error;  ///< sd / sqrt(n)
  // Dimensionless, relative to the truth:
  std::optional<double> relative_bias;
  std::optional<double> relative_rmse;
  std::optional<double> median_relative_error;  ///< median of |estimate - truth| / truth

  // Interval coverage, over the trials whose estimate has an interval:
  long intervals = 0;
  long covered = 0;  ///< trials with ci_low <= truth <= ci_high (a bound: truth <= ci_high)
  long bounds = 0;          ///< of the intervals, one-sided upper bounds (unresolved terms)
  long bounds_covered = 0;  ///< bounds with truth <= ci_high
  std::optional<double> bound_coverage;  ///< bounds_covered / bounds
  std::optional<double> coverage;               ///< covered / intervals
  std::optional<double> coverage_standard_error;  ///< binomial sqrt(p (1 - p) / n)
  /// Clopper-Pearson interval of the true coverage at 95 % (Boost.Math binomial).
  std::optional<double> coverage_ci_low;
  std::optional<double> coverage_ci_high;
  std::optional<double> median_relative_interval_width;  ///< median (ci_high - ci_low) / truth

  bool resolved = false;  ///< by the ResolvabilityCriterion used
};

/// Clopper-Pearson ("exact") two-sided interval of a binomial proportion successes /
/// trials at `confidence` (Boost.Math binomial); 0 <= successes <= trials, trials > 0.
struct ProportionInterval {
  double low = 0.0;
  double high = 1.0;
};
ProportionInterval clopper_pearson(long successes, long trials, double confidence = 0.95);

/// Scores the samples (one per trial, in trial order) of a coefficient whose true
/// value is truth (SI, > 0; else std::logic_error).
CoefficientScore score_coefficient(NoiseTerm term, double truth, std::span<const TermSample> samples,
                                   const ResolvabilityCriterion& criterion = {});

}  // namespace gyronoise::validation
