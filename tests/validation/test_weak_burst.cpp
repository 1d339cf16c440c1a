// The weak-burst scenario (scenarios/weak_burst.yaml: the seed paper's static gyro with
// bursts that raise N alone by 1.5, no sinusoid, of 20, 10 and 5 s) through the dynamic
// study: PELT finds the 20 s burst's edges (docs/dynamic-validation.md, "Weaker
// disturbances").
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "gyronoise/io/scenario_yaml.hpp"
#include "gyronoise/validation/dynamic_study.hpp"

namespace {

using namespace gyronoise;

const validation::DynamicStudyResult& pelt_on_weak_burst() {
  static const validation::DynamicStudyResult r = [] {
    const auto path = std::filesystem::path(GYRONOISE_SOURCE_DIR) / "scenarios" / "weak_burst.yaml";
    validation::DynamicStudyOptions o;
    o.trials = 3;
    o.seed = 1;
    o.threads = 2;
    o.tracks = false;
    o.methods = validation::parse_dynamic_methods("pelt");
    return validation::run_dynamic_study(io::read_scenario_file(path), o);
  }();
  return r;
}

}  // namespace

// Bounds. On 100 trials PELT scores F1 at 1 s of about 1.0 here (the contrast sweep), so
// a mean F1 at 1 s below 0.5 over 3 records means it missed or misplaced half of the six
// edges in each: a broken detector or scenario, not Monte Carlo luck (with 3 trials the
// mean F1 has a standard error up to ~0.1 on a weak detector, so a tighter bound than
// 0.5 could fail by chance; a burst that is not generated gives F1 0). The 20 s burst
// (variance ratio 2.25 over 2000 samples: a log-likelihood gain of hundreds against a
// penalty of tens) must be found in every record, each edge within 1 s of its time.
TEST(WeakBurst, PeltFindsTheTwentySecondBurst) {
  const validation::DynamicStudyResult& r = pelt_on_weak_burst();
  ASSERT_EQ(r.reference.size(), 6u);  // start and end of three bursts
  ASSERT_EQ(r.methods.size(), 1u);
  const validation::EdgeStudyScore& s = r.methods[0].edges;
  EXPECT_EQ(r.methods[0].failures, 0) << r.methods[0].first_error;
  const validation::MarginSummary* one_second = nullptr;
  for (const auto& m : s.margins)
    if (m.margin_s == 1.0) one_second = &m;
  ASSERT_TRUE(one_second != nullptr && one_second->mean_f1);
  EXPECT_GE(*one_second->mean_f1, 0.5);
  for (std::size_t e : {std::size_t{0}, std::size_t{1}}) {  // the 20 s burst: 50 s and 70 s
    const validation::ReferenceEdgeSummary& edge = s.per_edge[e];
    EXPECT_NEAR(edge.reference.time_s, e == 0 ? 50.0 : 70.0, 1e-9);
    EXPECT_EQ(edge.found, 3) << "edge at " << edge.reference.time_s;
    ASSERT_TRUE(edge.mean_error_s) << "edge at " << edge.reference.time_s;
    EXPECT_LT(std::abs(*edge.mean_error_s), 1.0) << "edge at " << edge.reference.time_s;
  }
}
