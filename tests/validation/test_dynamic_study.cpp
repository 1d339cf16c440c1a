// The dynamic study (validation/dynamic_study.hpp): the detectors and tracks over
// simulated records with bursts, scored against the truth; deterministic for any
// thread count; a static scenario gives false alarms only.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <numbers>

#include "gyronoise/core/error.hpp"
#include "gyronoise/core/units.hpp"
#include "gyronoise/io/dynamic_report.hpp"
#include "gyronoise/validation/dynamic_study.hpp"

namespace {

using namespace gyronoise;
using validation::DynamicMethod;
using validation::DynamicStudyOptions;
using validation::DynamicStudyResult;

simulator::Change factor_of(double f) { return {.mode = simulator::Change::Mode::factor, .value = f}; }

/// The paper's vibration scenario (scenarios/pid_davar_paper_vibration.yaml: its gyro, 1 deg/s
/// shaker bursts ramped over 1 s, N, B, K doubled) shortened to 160 s with two bursts
/// (30-50 s and 90-120 s), each longer than a 10 s window.
simulator::Scenario short_vibration() {
  simulator::Scenario s;
  s.name = "short_vibration";
  s.sample_rate_hz = 100.0;
  s.duration_s = 160.0;
  s.axes[0].coefficients.N = units::arw_from_deg_per_sqrt_h(1.72);
  s.axes[0].coefficients.B = units::bias_from_deg_per_h(18.89);
  s.axes[0].coefficients.K = units::rrw_from_deg_per_h_sqrt_h(102.28);
  const double amplitude = 1.0 * std::numbers::pi / 180.0;
  for (auto [start, duration, f] : {std::array{30.0, 20.0, 60.0}, {90.0, 30.0, 65.0}}) {
    simulator::VibrationBurst b;
    b.start_s = start;
    b.duration_s = duration;
    b.vibration = {.frequency_hz = f, .amplitude = amplitude};
    b.ramp_s = 1.0;
    for (NoiseTerm t : {NoiseTerm::N, NoiseTerm::B, NoiseTerm::K}) b.noise.terms[static_cast<std::size_t>(t)] = factor_of(2.0);
    s.bursts.push_back(b);
  }
  return s;
}

DynamicStudyOptions short_options(int threads) {
  DynamicStudyOptions o;
  o.trials = 3;
  o.threads = threads;
  o.seed = 77;
  o.methods = validation::parse_dynamic_methods("davar:1001,davar:adaptive,pelt");
  o.track_step_s = 2.0;
  return o;
}

const DynamicStudyResult& one_thread_study() {
  static const DynamicStudyResult r = validation::run_dynamic_study(short_vibration(), short_options(1));
  return r;
}

}  // namespace

TEST(DynamicStudyMethods, ParseAndName) {
  const auto m = validation::parse_dynamic_methods("davar:1001, davar:adaptive,PELT,binseg");
  ASSERT_EQ(m.size(), 4u);
  EXPECT_EQ(m[0].kind, DynamicMethod::Kind::davar_fixed);
  EXPECT_EQ(m[0].window, 1001);
  EXPECT_EQ(m[0].name(), "davar:1001");
  EXPECT_EQ(m[1].name(), "davar:adaptive");
  EXPECT_EQ(m[2].name(), "pelt");
  EXPECT_EQ(m[3].name(), "binseg");
  for (const char* bad : {"davar:1000", "davar:", "davar:x1", "kalman", "davar:3", "pelt,pelt", "davar:1001,"}) {
    try {
      validation::parse_dynamic_methods(bad);
      ADD_FAILURE() << bad << " was accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.context().key, "methods") << bad;
    }
  }
}

// The front ends' mapping (dynamic_study_options): "all" is the default detectors, a list
// of fit methods is refused naming the list where the front end says (the CLI's option,
// Python's key), a bad detector is parse_dynamic_methods's error, the options validated.
TEST(DynamicStudyMethods, TheFrontEndsMappingRefusesFitMethods) {
  const ErrorContext option{.source = "--methods"};
  validation::DynamicStudyArgs args;
  args.trials = 3;
  args.step_s = 0.2;
  args.tracks = false;
  simulator::Scenario scenario = short_vibration();
  scenario.seed = 23;
  EXPECT_EQ(validation::dynamic_study_options(args, scenario, option).seed, 23u);  // no seed: the scenario's
  args.seed = 17;
  const DynamicStudyOptions o = validation::dynamic_study_options(args, scenario, option);
  EXPECT_EQ(o.methods, validation::parse_dynamic_methods(validation::kDefaultDynamicMethods));
  EXPECT_EQ(o.trials, 3);
  EXPECT_EQ(o.seed, 17u);
  EXPECT_EQ(o.step_s, 0.2);
  EXPECT_FALSE(o.tracks);
  EXPECT_TRUE(validation::names_detectors("ceres, PELT", option));
  EXPECT_TRUE(validation::names_detectors("davar:1001", option));
  EXPECT_FALSE(validation::names_detectors("ceres,slopes", option));
  EXPECT_FALSE(validation::names_detectors("all", option));
  for (const ErrorContext& where : {option, ErrorContext{.key = "methods"}}) {
    args.methods = "ceres,slopes";
    try {
      validation::dynamic_study_options(args, scenario, where);
      ADD_FAILURE() << "a list of fit methods was accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.context().source, where.source);
      EXPECT_EQ(e.context().key, where.key);
      EXPECT_EQ(e.context().value, "ceres,slopes");
      EXPECT_NE(e.rule().find("validated by detectors: davar:L, davar:adaptive, pelt, binseg"), std::string::npos)
          << e.what();
    }
  }
  args.methods = "pelt,davar:1000";
  EXPECT_THROW(validation::dynamic_study_options(args, scenario, option), InputError);
  args.methods = "pelt, davar:3001";
  EXPECT_EQ(validation::dynamic_study_options(args, scenario, option).methods.size(), 2u);
  args.trials = 0;  // the options are validated
  EXPECT_THROW(validation::dynamic_study_options(args, scenario, option), InputError);
  EXPECT_THROW(validation::names_detectors("pelt,,binseg", option), InputError);
}

// Three trials of the short vibration scenario: every method runs in every trial; the
// 10 s window and PELT find the four edges. Measured with the same trace on the full
// scenario (docs/changes-davar.md s.5): all edges found, median |error| 0.15 s; so a
// 2 s error margin and a median below 1 s leave room for three trials' scatter (per-edge
// SDs 0.1-0.3 s) without letting a misplaced detector pass.
TEST(DynamicStudy, ShortVibrationStudyMatchesTheEdges) {
  const DynamicStudyResult& r = one_thread_study();
  ASSERT_EQ(r.reference.size(), 4u);
  ASSERT_EQ(r.methods.size(), 3u);
  for (const auto& m : r.methods) {
    EXPECT_EQ(m.failures, 0) << m.method.name() << ": " << m.first_error;
    EXPECT_EQ(m.edges.trials, 3);
    EXPECT_GT(m.timing.mean_s, 0.0) << m.method.name();  // the time is reported
  }
  for (std::size_t j : {std::size_t{0}, std::size_t{2}}) {  // davar:1001, pelt
    const auto& s = r.methods[j].edges;
    EXPECT_GE(s.matched, 11) << r.methods[j].method.name();  // of 12
    ASSERT_TRUE(s.median_abs_error_s) << r.methods[j].method.name();
    EXPECT_LT(*s.median_abs_error_s, 1.0) << r.methods[j].method.name();
  }
  EXPECT_GE(r.methods[1].edges.matched, 8);  // the adaptive windows: most edges
  ASSERT_EQ(r.trials.size(), 3u);
  for (const auto& t : r.trials)
    for (const auto& m : t.methods) EXPECT_GT(m.seconds, 0.0);
  EXPECT_FALSE(r.methods[2].tracking);  // no tracks for a segmentation
}

// Tracks of the 10 s window against the truth: N is resolved in every window (1000
// samples give N to about 1/sqrt(2 x 1000) = 2 % per window), so the time average over
// ~150 static windows is within 10 % of the truth, and the burst windows' N is about
// twice the static one (the scripted factor), B and K being unresolved in 10 s.
TEST(DynamicStudy, TracksAreScoredAgainstThePiecewiseTruth) {
  const DynamicStudyResult& r = one_thread_study();
  ASSERT_TRUE(r.methods[0].tracking);
  const auto& t = *r.methods[0].tracking;
  EXPECT_GT(t.static_windows, 0);
  EXPECT_GT(t.burst_windows, 0);
  EXPECT_GT(t.straddling_windows, 0);
  const validation::TrackTermScore* static_n = nullptr;
  const validation::TrackTermScore* burst_n = nullptr;
  for (const auto& s : t.scores) {
    if (s.term != NoiseTerm::N) continue;
    if (s.where == validation::WindowClass::static_stretch) static_n = &s;
    if (s.where == validation::WindowClass::burst) burst_n = &s;
  }
  ASSERT_NE(static_n, nullptr);
  ASSERT_NE(burst_n, nullptr);
  ASSERT_TRUE(static_n->relative_bias && burst_n->mean_truth && static_n->mean_truth);
  EXPECT_LT(std::abs(*static_n->relative_bias), 0.1);
  EXPECT_NEAR(*burst_n->mean_truth / *static_n->mean_truth, 2.0, 1e-9);
}

// Same seed, same bytes of results.json, on one thread or two.
TEST(DynamicStudy, DeterministicAcrossThreadCounts) {
  const DynamicStudyResult two = validation::run_dynamic_study(short_vibration(), short_options(2));
  EXPECT_EQ(io::dynamic_results_json(one_thread_study()), io::dynamic_results_json(two));
}

// A scenario without a timeline through the dynamic path: no reference edge, so F1 is
// undefined and the score is false alarms per hour alone. The trace rule expects ~5e-4
// false alarms per 600 s record (docs/changes-davar.md, EndToEndStaticRecordsHaveNoFalseAlarm),
// and PELT's MBIC penalty grows with log n: on two 160 s records either is a defect.
TEST(DynamicStudy, StaticScenarioGivesFalseAlarmsOnly) {
  simulator::Scenario s = short_vibration();
  s.bursts.clear();
  DynamicStudyOptions o = short_options(1);
  o.trials = 2;
  o.tracks = false;
  const DynamicStudyResult r = validation::run_dynamic_study(s, o);
  EXPECT_TRUE(r.reference.empty());
  for (const auto& m : r.methods) {
    EXPECT_EQ(m.failures, 0) << m.method.name() << ": " << m.first_error;
    EXPECT_EQ(m.edges.matched, 0);
    for (const auto& margin : m.edges.margins) EXPECT_FALSE(margin.mean_f1);
    EXPECT_GT(m.edges.false_alarms_per_hour_upper, 0.0);
    if (m.method.kind != DynamicMethod::Kind::davar_adaptive) {
      EXPECT_EQ(m.edges.false_alarms, 0) << m.method.name();
    }
  }
}

TEST(DynamicStudy, BadOptionsAreNamed) {
  DynamicStudyOptions o = short_options(1);
  o.methods = validation::parse_dynamic_methods("davar:20001");
  try {
    validation::run_dynamic_study(short_vibration(), o);
    ADD_FAILURE() << "a window longer than the record was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.context().key, "methods");
  }
  o = short_options(1);
  o.step_s = 0.0;
  EXPECT_THROW(o.validate(), InputError);
}
