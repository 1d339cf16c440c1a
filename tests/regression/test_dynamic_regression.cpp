// Regression guard on the detectors (label slow): a small fixed-seed dynamic study of the
// paper's vibration scenario must keep each method's median absolute edge error and F1
// at 0.5 s within the recorded baseline plus its Monte Carlo error.
//
// Baseline: the command
//   gyronoise validate scenarios/pid_davar_paper_vibration.yaml --trials 20 --seed 11
//     --no-tracks --methods davar:1001,davar:adaptive,pelt
// (docs/dynamic-validation.md), recorded below. The standard errors are the baseline's:
// F1's the study's sd / sqrt(20) (floored at 0.01, one edge in a hundred, since with
// almost every edge found the sample sd understates it); the median's a bootstrap over
// the 20 trials (1000 resamples, a trial's six edges kept together). A check fails only
// beyond 3 standard errors (0.13 % one-sided for a normal statistic): the same seeds
// reproduce the baseline exactly while the simulator's streams are unchanged, so a failure
// is a changed detector, not chance.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "gyronoise/io/scenario_yaml.hpp"
#include "gyronoise/validation/dynamic_study.hpp"

namespace {

using namespace gyronoise;

struct Baseline {
  const char* method;
  double median_abs_error_s;
  double median_se_s;
  double f1_at_half_second;
  double f1_se;
};

constexpr Baseline kBaseline[] = {
    {"davar:1001", 0.1876, 0.0219, 0.967, 0.015},
    {"davar:adaptive", 0.1905, 0.0315, 0.975, 0.014},
    {"pelt", 0.055, 0.0064, 0.992, 0.005},  // re-recorded with the ramp refinement (was 0.100, 0.0308)
};

}  // namespace

TEST(DynamicRegression, EdgeErrorAndF1WithinTheBaseline) {
  const auto path = std::filesystem::path(GYRONOISE_SOURCE_DIR) / "scenarios" / "pid_davar_paper_vibration.yaml";
  const simulator::Scenario scenario = io::read_scenario_file(path);
  validation::DynamicStudyOptions o;
  o.trials = 20;
  o.seed = 11;
  o.threads = 2;
  o.tracks = false;
  o.methods = validation::parse_dynamic_methods("davar:1001,davar:adaptive,pelt");
  const validation::DynamicStudyResult r = validation::run_dynamic_study(scenario, o);
  ASSERT_EQ(r.methods.size(), std::size(kBaseline));
  for (std::size_t j = 0; j < r.methods.size(); ++j) {
    const Baseline& b = kBaseline[j];
    const validation::EdgeStudyScore& s = r.methods[j].edges;
    ASSERT_EQ(r.methods[j].method.name(), b.method);
    EXPECT_EQ(r.methods[j].failures, 0) << b.method;
    ASSERT_TRUE(s.median_abs_error_s) << b.method;
    EXPECT_LE(*s.median_abs_error_s, b.median_abs_error_s + 3.0 * b.median_se_s) << b.method;
    const validation::MarginSummary* half = nullptr;
    for (const auto& m : s.margins)
      if (m.margin_s == 0.5) half = &m;
    ASSERT_TRUE(half != nullptr && half->mean_f1) << b.method;
    EXPECT_GE(*half->mean_f1, b.f1_at_half_second - 3.0 * std::max(b.f1_se, 0.01)) << b.method;
    std::printf("%s: median |error| %.4f s (baseline %.4f), F1 at 0.5 s %.3f (baseline %.3f)\n", b.method,
                *s.median_abs_error_s, b.median_abs_error_s, *half->mean_f1, b.f1_at_half_second);
  }
}
