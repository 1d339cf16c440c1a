// Regression guard on the estimators: a small fixed-seed Monte Carlo on two shipped
// scenarios must keep every method's RMSE and every interval's coverage within the
// Monte Carlo error of a recorded baseline, so that a change that worsens an
// estimator fails here.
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
// (only less powerful). Per method and coefficient, over the
// trials where both have an estimate, d_t = (new_t - truth)^2 - (base_t - truth)^2.
// A regression is mean(d) > 3 sd(d) / sqrt(n) (a one-sided paired z-test of the MSE,
// 0.13 % false alarms) AND the MSE grew by more than 2 % (so that harmless rounding-level
// changes cannot trip it). Coverage: with b = trials covered by the baseline's interval
// but not by the new one and c the reverse, a regression is b - c > 3 sqrt(b + c)
// (McNemar's statistic, its normal approximation) AND (b - c) / n > 1 %.
//
// Unpaired (a baseline without per-trial estimates, or other seeds): the two Monte Carlo
// estimates are independent; a check fails when the new value is worse by more than 3
// standard errors of the difference:
//   RMSE:     rmse_new - rmse_base > 3 sqrt(se_base^2 + se_new^2), se the delta-method MC
//             standard error of each RMSE (scoring.hpp);
//   coverage: cov_base - cov_new > 3 sqrt(p_b (1 - p_b) / n_b + p_n (1 - p_n) / n_n),
//             p = (covered + 1) / (intervals + 2) (Laplace, so 0 and 1 keep an error).
// In both modes a method may not lose estimates in more trials than the baseline by
// more than 3 binomial sigmas of the difference.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <iostream>
#include <ostream>
#include <string>
#include <vector>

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
  }
}

void check_paired(const io::RecordedValidation& baseline, const ValidationResult& result, std::size_t method_index,
                  const std::string& as_method, NoiseTerm term, const std::string& what, Comparison& out) {
  const double truth = result.truth[term];
  const auto k = static_cast<std::size_t>(term);
  std::vector<double> d;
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
    }
  }
  if (d.size() >= 2) {
    double mean = 0.0;
    for (double v : d) mean += v;
    mean /= static_cast<double>(d.size());
    double ss = 0.0;
    for (double v : d) ss += (v - mean) * (v - mean);
    const double se = std::sqrt(ss / static_cast<double>(d.size() - 1) / static_cast<double>(d.size()));
    if (mean > 3.0 * se && now_mse > 1.02 * base_mse)
      out.regressions.push_back(what + "paired MSE up by " + std::to_string(100.0 * (now_mse / base_mse - 1.0)) +
                                " % (" + std::to_string(mean / se) + " sigma)");
  }
  const long excess = only_base - only_now;
  if (both_intervals > 0 && static_cast<double>(excess) > 3.0 * std::sqrt(static_cast<double>(only_base + only_now)) &&
      static_cast<double>(excess) > 0.01 * static_cast<double>(both_intervals))
    out.regressions.push_back(what + "paired coverage lost in " + std::to_string(only_base) + " trials, gained in " +
                              std::to_string(only_now) + " of " + std::to_string(both_intervals));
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
    if (out.paired)
      check_paired(baseline, result, method_index, as_method, now.term, what, out);
    else
      check_unpaired(*base, now, what, out);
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
  void expect_tripped(const io::RecordedValidation& b, const ValidationResult& r, analysis::FitMethod method) {
    const Comparison c = compare(b, r, method, "ceres");
    EXPECT_FALSE(c.regressions.empty());
    std::cout << "guard (" << (c.paired ? "paired" : "unpaired")
              << ") tripped as expected by: " << ::testing::PrintToString(c.regressions) << "\n";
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

INSTANTIATE_TEST_SUITE_P(ShippedScenarios, Regression,
                         ::testing::Values(Case{"pid_davar_paper_static"}, Case{"tactical_grade"}),
                         [](const auto& test_case) { return std::string(test_case.param.scenario); });
