// Regression guard on the estimators: a small fixed-seed Monte Carlo on two shipped
// scenarios must keep every method's RMSE, every interval's coverage and every
// interval's width within the Monte Carlo error of a recorded baseline, in both
// directions where both are defects: a change that worsens an estimator, makes its
// intervals too narrow (coverage lost, or narrower without better estimates) or too
// wide (coverage gained, or wider) fails here.
//
// Baseline: tests/data/validation_baseline/<scenario>/results.json, each the
// results.json (with per-trial estimates) of the `gyronoise validate` command listed in
// tests/data/validation_baseline/README.md. Re-run it only to accept a deliberate
// change, and say so in the commit.
//
// Two comparisons, chosen by what the baseline recorded:
//
// Paired (the baseline has its per-trial estimates under the same trial seeds): while the
// simulator's streams are unchanged every trial sees the very record the baseline saw,
// which makes the comparison far more sensitive than two independent Monte Carlo runs;
// if the streams changed, the pairs are independent and the tests below stay valid
// (only less powerful). Per method and coefficient, over the trials where both have an
// estimate:
//   MSE:      d_t = (new_t - truth)^2 - (base_t - truth)^2; a regression is
//             mean(d) > 3 sd(d) / sqrt(n) (a one-sided paired z-test of the MSE, 0.13 %
//             false alarms) AND the MSE grew by more than 2 % (so that harmless
//             rounding-level changes cannot trip it).
//   coverage: with b = trials covered by the baseline's interval but not by the new one
//             and c the reverse, |b - c| > 3 sqrt(b + c) (McNemar's statistic, its normal
//             approximation, two-sided: 0.27 % false alarms) AND |b - c| / n > 1 %. b > c
//             is coverage lost (intervals too short), c > b coverage gained (too wide).
//   width:    w_t = ln(width_new_t / width_base_t) over the trials where both have an
//             interval of positive width; wider is mean(w) > 3 sd(w) / sqrt(n) AND the
//             geometric mean ratio above 1.02; narrower is mean(w) < -3 sd(w) / sqrt(n)
//             AND the ratio below 1 / 1.02 while the MSE did not fall significantly
//             (mean(d) > -3 sd(d) / sqrt(n)): shorter intervals around estimates that are
//             no better are over-confident. Width is what a coverage count of 100
//             trials cannot see: intervals 10 % too wide move a 95 % coverage to 96.9 %,
//             two trials in a hundred, while their paired widths differ in every trial.
//
// Unpaired (other seeds): the two Monte Carlo estimates are independent; a check fails
// when the new value is off by more than 3 standard errors of the difference:
//   RMSE:     rmse_new - rmse_base > 3 sqrt(se_base^2 + se_new^2), se the delta-method MC
//             standard error of each RMSE (scoring.hpp);
//   coverage: |cov_base - cov_new| > 3 sqrt(p_b (1 - p_b) / n_b + p_n (1 - p_n) / n_n),
//             p = (covered + 1) / (intervals + 2) (Laplace, so 0 and 1 keep an error);
//   width:    the mean of ln(width / truth) over each run's trials, wider when the
//             difference exceeds 3 sqrt(se_b^2 + se_n^2) and ln 1.02 (narrower only
//             shows through coverage here, the MSE having no paired error).
// In both modes a method may not lose estimates in more trials than the baseline by
// more than 3 binomial sigmas of the difference.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <ostream>
#include <string>
#include <vector>

#include <boost/math/distributions/normal.hpp>

#include "gyronoise/io/scenario_yaml.hpp"
#include "gyronoise/io/validation_report.hpp"
#include "gyronoise/validation/monte_carlo.hpp"

using namespace gyronoise;
using namespace gyronoise::validation;

namespace {

const std::filesystem::path kSource = GYRONOISE_SOURCE_DIR;
const std::filesystem::path kData = GYRONOISE_TEST_DATA_DIR;

double laplace_variance(long successes, long n) {
  const double p = (static_cast<double>(successes) + 1.0) / (static_cast<double>(n) + 2.0);
  return p * (1.0 - p) / static_cast<double>(n);
}

bool same_records(const io::RecordedValidation& baseline, const ValidationResult& result) {
  if (baseline.trial_records.size() != result.trials.size()) return false;
  for (std::size_t t = 0; t < baseline.trial_records.size(); ++t)
    if (baseline.trial_records[t].seed != result.trials[t].seed) return false;
  return true;
}

/// Mean of a sample and its Monte Carlo standard error sd / sqrt(n) (n >= 2).
struct MeanSe {
  double mean = 0.0;
  double se = 0.0;
};
MeanSe mean_se(const std::vector<double>& v) {
  double mean = 0.0;
  for (double x : v) mean += x;
  mean /= static_cast<double>(v.size());
  double ss = 0.0;
  for (double x : v) ss += (x - mean) * (x - mean);
  return {mean, std::sqrt(ss / static_cast<double>(v.size() - 1) / static_cast<double>(v.size()))};
}

/// A width ratio beyond this (either way) is more than rounding-level drift.
constexpr double kWidthFloor = 1.02;

struct Comparison {
  std::vector<std::string> regressions;  ///< empty: no regression
  bool paired = false;
};

void check_failures(const io::RecordedCoefficient& base, const CoefficientScore& now, const std::string& what,
                    Comparison& out) {
  const long base_failures = base.trials - base.estimates;
  const double sigma = std::sqrt(laplace_variance(base_failures, base.trials) + laplace_variance(now.failures, now.trials));
  const double base_rate = static_cast<double>(base_failures) / static_cast<double>(base.trials);
  const double now_rate = static_cast<double>(now.failures) / static_cast<double>(now.trials);
  if (now_rate - base_rate > 3.0 * sigma)
    out.regressions.push_back(what + "failures " + std::to_string(now_rate) + " vs " + std::to_string(base_rate));
}

void check_unpaired(const io::RecordedCoefficient& base, const CoefficientScore& now, const std::string& what,
                    Comparison& out) {
  if (base.rmse && base.rmse_standard_error && now.rmse && now.rmse_standard_error) {
    const double tolerance = 3.0 * std::hypot(*base.rmse_standard_error, *now.rmse_standard_error);
    if (*now.rmse - *base.rmse > tolerance)
      out.regressions.push_back(what + "RMSE " + std::to_string(*now.rmse) + " > " + std::to_string(*base.rmse) +
                                " + " + std::to_string(tolerance));
  }
  if (base.coverage && now.coverage) {
    const double sigma =
        std::sqrt(laplace_variance(base.covered, base.intervals) + laplace_variance(now.covered, now.intervals));
    if (*base.coverage - *now.coverage > 3.0 * sigma)
      out.regressions.push_back(what + "coverage " + std::to_string(*now.coverage) + " < " +
                                std::to_string(*base.coverage) + " - " + std::to_string(3.0 * sigma));
    if (*now.coverage - *base.coverage > 3.0 * sigma)
      out.regressions.push_back(what + "coverage " + std::to_string(*now.coverage) + " > " +
                                std::to_string(*base.coverage) + " + " + std::to_string(3.0 * sigma) +
                                " (intervals too wide)");
  }
}

/// ln(width / truth) of every interval of positive width in the baseline's trials
/// (base_method) or the new run's (method_index).
std::vector<double> baseline_log_widths(const io::RecordedValidation& baseline, const std::string& base_method,
                                        std::size_t k, double truth) {
  std::vector<double> w;
  for (const io::RecordedTrial& trial : baseline.trial_records)
    if (const auto* e = trial.find(base_method); e != nullptr && (*e)[k].estimated && (*e)[k].has_interval &&
                                                 (*e)[k].ci_high > (*e)[k].ci_low)
      w.push_back(std::log(((*e)[k].ci_high - (*e)[k].ci_low) / truth));
  return w;
}
std::vector<double> log_widths(const ValidationResult& result, std::size_t method_index, std::size_t k,
                               double truth) {
  std::vector<double> w;
  for (const TrialRecord& trial : result.trials) {
    const MethodTrial& m = trial.methods[method_index];
    const analysis::TermEstimate& e = m.terms[k];
    if (m.fit_ok && e.fitted && e.has_interval && e.ci_high > e.ci_low)
      w.push_back(std::log((e.ci_high - e.ci_low) / truth));
  }
  return w;
}

void check_unpaired_width(const io::RecordedValidation& baseline, const ValidationResult& result,
                          std::size_t method_index, const std::string& as_method, NoiseTerm term,
                          const std::string& what, Comparison& out) {
  const double truth = result.truth[term];
  const auto k = static_cast<std::size_t>(term);
  const std::vector<double> wb = baseline_log_widths(baseline, as_method, k, truth);
  const std::vector<double> wn = log_widths(result, method_index, k, truth);
  if (wb.size() < 2 || wn.size() < 2) return;
  const MeanSe b = mean_se(wb), n = mean_se(wn);
  const double diff = n.mean - b.mean;
  if (diff > 3.0 * std::hypot(b.se, n.se) && diff > std::log(kWidthFloor))
    out.regressions.push_back(what + "intervals wider by " + std::to_string(100.0 * (std::exp(diff) - 1.0)) +
                              " % (geometric mean, unpaired)");
}

void check_paired(const io::RecordedValidation& baseline, const ValidationResult& result, std::size_t method_index,
                  const std::string& as_method, NoiseTerm term, const std::string& what, Comparison& out) {
  const double truth = result.truth[term];
  const auto k = static_cast<std::size_t>(term);
  std::vector<double> d, w;
  double base_mse = 0.0, now_mse = 0.0;
  long only_base = 0, only_now = 0, both_intervals = 0;
  for (std::size_t t = 0; t < result.trials.size(); ++t) {
    const auto* base_trial = baseline.trial_records[t].find(as_method);
    if (base_trial == nullptr) continue;
    const io::RecordedEstimate& b = (*base_trial)[k];
    const MethodTrial& n = result.trials[t].methods[method_index];
    const analysis::TermEstimate& e = n.terms[k];
    if (!b.estimated || !n.fit_ok || !e.fitted) continue;
    const double eb = (b.value - truth) * (b.value - truth), en = (e.value - truth) * (e.value - truth);
    d.push_back(en - eb);
    base_mse += eb;
    now_mse += en;
    if (b.has_interval && e.has_interval) {
      ++both_intervals;
      const bool covered_base = b.ci_low <= truth && truth <= b.ci_high;
      const bool covered_now = e.ci_low <= truth && truth <= e.ci_high;
      only_base += covered_base && !covered_now;
      only_now += covered_now && !covered_base;
      if (b.ci_high > b.ci_low && e.ci_high > e.ci_low)
        w.push_back(std::log((e.ci_high - e.ci_low) / (b.ci_high - b.ci_low)));
    }
  }
  bool mse_fell = false;
  if (d.size() >= 2) {
    const MeanSe m = mean_se(d);
    mse_fell = m.mean < -3.0 * m.se;
    if (m.mean > 3.0 * m.se && now_mse > 1.02 * base_mse)
      out.regressions.push_back(what + "paired MSE up by " + std::to_string(100.0 * (now_mse / base_mse - 1.0)) +
                                " % (" + std::to_string(m.mean / m.se) + " sigma)");
  }
  const long excess = only_base - only_now;
  const bool coverage_changed =
      both_intervals > 0 &&
      static_cast<double>(std::labs(excess)) > 3.0 * std::sqrt(static_cast<double>(only_base + only_now)) &&
      static_cast<double>(std::labs(excess)) > 0.01 * static_cast<double>(both_intervals);
  if (coverage_changed)
    out.regressions.push_back(what + "paired coverage " + (excess > 0 ? "lost" : "gained (intervals too wide)") +
                              ": lost in " + std::to_string(only_base) + " trials, gained in " +
                              std::to_string(only_now) + " of " + std::to_string(both_intervals));
  if (w.size() >= 2) {
    const MeanSe m = mean_se(w);
    const double ratio = std::exp(m.mean);
    // A zero se (every width scaled alike) makes any shift beyond the floor significant.
    if (m.mean > 3.0 * m.se && ratio > kWidthFloor)
      out.regressions.push_back(what + "paired intervals wider by " + std::to_string(100.0 * (ratio - 1.0)) +
                                " % (geometric mean of " + std::to_string(w.size()) + " trials)");
    if (m.mean < -3.0 * m.se && ratio < 1.0 / kWidthFloor && !mse_fell)
      out.regressions.push_back(what + "paired intervals narrower by " + std::to_string(100.0 * (1.0 - ratio)) +
                                " % with estimates no better (geometric mean of " + std::to_string(w.size()) +
                                " trials)");
  }
}

/// Compares method `method` of `result` with method `as_method` of the baseline.
Comparison compare(const io::RecordedValidation& baseline, const ValidationResult& result,
                   analysis::FitMethod method, const std::string& as_method) {
  Comparison out;
  out.paired = same_records(baseline, result);
  std::size_t method_index = 0;
  while (method_index < result.methods.size() && result.methods[method_index].method != method) ++method_index;
  if (method_index == result.methods.size()) return {{"method not run"}, out.paired};
  for (const CoefficientScore& now : result.methods[method_index].coefficients) {
    const std::string what = as_method + " " + std::string(symbol(now.term)) + ": ";
    const io::RecordedCoefficient* base = baseline.find(as_method, now.term);
    if (base == nullptr) {
      out.regressions.push_back(what + "not in the baseline");
      continue;
    }
    check_failures(*base, now, what, out);
    if (out.paired) {
      check_paired(baseline, result, method_index, as_method, now.term, what, out);
    } else {
      check_unpaired(*base, now, what, out);
      check_unpaired_width(baseline, result, method_index, as_method, now.term, what, out);
    }
  }
  return out;
}

struct Case {
  const char* scenario;  ///< file stem in scenarios/ and directory in validation_baseline/
};
void PrintTo(const Case& c, std::ostream* os) { *os << c.scenario; }  // readable test names in ctest

class Regression : public ::testing::TestWithParam<Case> {
 protected:
  io::RecordedValidation baseline() const {
    return io::read_validation_results(kData / "validation_baseline" / GetParam().scenario / "results.json");
  }
  simulator::Scenario scenario() const {
    return io::read_scenario_file(kSource / "scenarios" / (std::string(GetParam().scenario) + ".yaml"));
  }
  /// The study of the baseline, re-run with the baseline's recorded options.
  static ValidationOptions options(const io::RecordedValidation& b) {
    ValidationOptions o;
    o.trials = b.trials;
    o.seed = b.seed;
    o.threads = 2;
    o.methods.clear();
    for (const auto& m : b.methods) o.methods.push_back(analysis::parse_fit_method(m));
    o.terms = ModelTerms::parse(b.terms);
    o.estimator = analysis::parse_estimator(b.estimator);
    o.duration_s = b.duration_override_s;
    o.allan.taus = analysis::TauGrid::parse(b.tau_grid);
    o.fit.confidence = b.confidence;
    o.fit.max_reweight_iterations = b.max_reweight_iterations;
    o.fit.selection_z = b.selection_z;
    o.fit.ramp_model = analysis::parse_ramp_model(b.ramp_model);
    o.fit.misfit_p_value = b.misfit_p_value;
    o.fit.tau_correlation = b.tau_correlation_modelled ? analysis::TauCorrelation::modelled
                                                       : analysis::TauCorrelation::ignored;
    return o;
  }
  /// The guard must trip; with `by` given, one of its findings must say it.
  void expect_tripped(const io::RecordedValidation& b, const ValidationResult& r, analysis::FitMethod method,
                      const std::string& by = "") {
    const Comparison c = compare(b, r, method, "ceres");
    EXPECT_FALSE(c.regressions.empty());
    if (!by.empty()) {
      EXPECT_TRUE(std::any_of(c.regressions.begin(), c.regressions.end(),
                              [&](const std::string& f) { return f.find(by) != std::string::npos; }))
          << "no finding says '" << by << "': " << ::testing::PrintToString(c.regressions);
    }
    std::cout << "guard (" << (c.paired ? "paired" : "unpaired")
              << ") tripped as expected by: " << ::testing::PrintToString(c.regressions) << "\n";
  }
  /// ceres with its intervals `factor` times as wide as the baseline's: the level whose
  /// Wald half-width is `factor` times the baseline's, 2 Phi(factor z) - 1 with
  /// z = Phi^-1((1 + confidence) / 2). The estimates are unchanged (the selection's z
  /// and the misfit test do not depend on the level); a term at zero, whose bound
  /// goes as sqrt(z), widens by sqrt(factor).
  ValidationResult run_with_scaled_intervals(const io::RecordedValidation& b, double factor) const {
    ValidationOptions o = options(b);
    o.methods = {analysis::FitMethod::ceres};
    const boost::math::normal normal;
    const double z = boost::math::quantile(normal, 0.5 + 0.5 * b.confidence);
    o.fit.confidence = 2.0 * boost::math::cdf(normal, factor * z) - 1.0;
    return run_validation(scenario(), o);
  }
};

}  // namespace

TEST_P(Regression, EveryMethodStaysWithinTheBaselineMonteCarloError) {
  const io::RecordedValidation b = baseline();
  const simulator::Scenario s = scenario();
  ASSERT_EQ(b.scenario_name, s.name) << "baseline recorded for another scenario";
  ASSERT_FALSE(b.trial_records.empty()) << "baseline written without its trials (--no-trials)";
  const ValidationResult r = run_validation(s, options(b));
  ASSERT_DOUBLE_EQ(r.duration_s, b.duration_s) << "baseline recorded with another duration";
  for (const MethodScore& m : r.methods) {
    const Comparison c = compare(b, r, m.method, std::string(analysis::name(m.method)));
    EXPECT_TRUE(c.regressions.empty()) << (c.paired ? "paired: " : "unpaired: ")
                                       << ::testing::PrintToString(c.regressions);
  }
}

// The guard can fail. (1) The unweighted log-AVAR fit (the common ROS tools' baseline)
// scored against the ceres baseline must trip it: worse RMSE of N.
TEST_P(Regression, AWorsePointEstimatorTripsTheGuard) {
  const io::RecordedValidation b = baseline();
  ValidationOptions o = options(b);
  o.methods = {analysis::FitMethod::unweighted};
  expect_tripped(b, run_validation(scenario(), o), analysis::FitMethod::unweighted);
}

// (2) ceres with over-confident intervals against the ceres baseline must trip it:
// lost coverage. Over-confident: the taus' correlation ignored, no misfit inflation,
// and the former selection at z >= 2, which drops unresolved neighbours whose power
// then narrows N's interval (tactical_grade at 600 s: N coverage 54 % against the
// baseline's 75 %; the first two alone give 69 %, within the 100-trial error there).
TEST_P(Regression, OverConfidentIntervalsTripTheGuard) {
  const io::RecordedValidation b = baseline();
  ValidationOptions o = options(b);
  o.methods = {analysis::FitMethod::ceres};
  o.fit.tau_correlation = analysis::TauCorrelation::ignored;
  o.fit.misfit_p_value = 0.0;
  o.fit.selection_z = 2.0;
  expect_tripped(b, run_validation(scenario(), o), analysis::FitMethod::ceres);
}

// (3) and (4): intervals 10 % too wide or too narrow around the same estimates. At 100
// trials a coverage count cannot see either (95 % becomes 96.9 % or 92.2 %, two or
// three trials); the paired widths see every trial.
TEST_P(Regression, TooWideIntervalsTripTheGuard) {
  const io::RecordedValidation b = baseline();
  expect_tripped(b, run_with_scaled_intervals(b, 1.1), analysis::FitMethod::ceres, "intervals wider");
}

TEST_P(Regression, TooNarrowIntervalsTripTheGuard) {
  const io::RecordedValidation b = baseline();
  expect_tripped(b, run_with_scaled_intervals(b, 0.9), analysis::FitMethod::ceres, "intervals narrower");
}

INSTANTIATE_TEST_SUITE_P(ShippedScenarios, Regression,
                         ::testing::Values(Case{"pid_davar_paper_static"}, Case{"tactical_grade"}),
                         [](const auto& test_case) { return std::string(test_case.param.scenario); });
