// Scoring detected edges and coefficient tracks against the truth (edge_scoring.hpp):
// reference edges from a scenario, one-to-one matching, F1 and false-alarm arithmetic on
// hand-made cases, the study aggregation, and the window classes of the tracking score.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <numbers>
#include <vector>

#include "error_support.hpp"
#include "gyronoise/analysis/changes.hpp"
#include "gyronoise/core/error.hpp"
#include "gyronoise/core/units.hpp"
#include "gyronoise/simulator/simulate.hpp"
#include "gyronoise/validation/edge_scoring.hpp"

using namespace gyronoise;
using namespace gyronoise::validation;
using analysis::DetectedEdge;
using analysis::EdgeDirection;

namespace {

DetectedEdge detected(double t, EdgeDirection d, double half = 0.0) {
  return {.time_s = t, .ci_low_s = t - half, .ci_high_s = t + half, .direction = d, .contrast = 1.0};
}

ReferenceEdge reference(double t, EdgeDirection d) { return {.time_s = t, .direction = d}; }

simulator::Change factor(double f) { return {.mode = simulator::Change::Mode::factor, .value = f}; }

simulator::Scenario two_axis_scenario() {
  simulator::Scenario s;
  s.duration_s = 300.0;
  s.axes = {simulator::AxisSpec{}, simulator::AxisSpec{}};
  s.axes[0].name = "x";
  s.axes[1].name = "y";
  s.axes[0].coefficients.N = s.axes[1].coefficients.N = 1e-3;
  simulator::VibrationBurst ramped;
  ramped.start_s = 40.0;
  ramped.duration_s = 30.0;
  ramped.ramp_s = 2.0;
  ramped.noise.terms[static_cast<std::size_t>(NoiseTerm::N)] = factor(3.0);
  simulator::VibrationBurst only_y = ramped;
  only_y.start_s = 200.0;
  only_y.ramp_s = 0.0;
  only_y.axes = {"y"};
  s.bursts = {ramped, only_y};
  simulator::CoefficientStep up;
  up.time_s = 100.0;
  up.ramp_s = 4.0;
  up.change.terms[static_cast<std::size_t>(NoiseTerm::N)] = factor(2.0);
  simulator::CoefficientStep down;  // abrupt: N to a quarter of the level the step up left
  down.time_s = 150.0;
  down.change.terms[static_cast<std::size_t>(NoiseTerm::N)] = factor(0.25);
  s.steps = {down, up};  // out of time order on purpose
  return s;
}

}  // namespace

TEST(EdgeScoring, ReferenceEdgesOfARampedBurstAndSteps) {
  const simulator::Scenario s = two_axis_scenario();
  const auto x = reference_edges(s, "x");
  ASSERT_EQ(x.size(), 4u);
  // The burst's edges are half-way through its ramps: 40 + 1 and 70 - 1.
  EXPECT_DOUBLE_EQ(x[0].time_s, 41.0);
  EXPECT_EQ(x[0].direction, EdgeDirection::onset);
  EXPECT_EQ(x[0].event, EdgeEvent::burst);
  EXPECT_DOUBLE_EQ(x[1].time_s, 69.0);
  EXPECT_EQ(x[1].direction, EdgeDirection::rest);
  // The ramped step up: 100 + 4 / 2, onset; the abrupt step down at its time, rest.
  EXPECT_DOUBLE_EQ(x[2].time_s, 102.0);
  EXPECT_EQ(x[2].direction, EdgeDirection::onset);
  EXPECT_EQ(x[2].event, EdgeEvent::step);
  EXPECT_EQ(x[2].event_index, 1u);
  EXPECT_DOUBLE_EQ(x[2].ramp_s, 4.0);
  EXPECT_DOUBLE_EQ(x[3].time_s, 150.0);
  EXPECT_EQ(x[3].direction, EdgeDirection::rest);
  // The second burst acts on y only, abruptly: its edges are its start and end.
  const auto y = reference_edges(s, "y");
  ASSERT_EQ(y.size(), 6u);
  EXPECT_DOUBLE_EQ(y[4].time_s, 200.0);
  EXPECT_DOUBLE_EQ(y[5].time_s, 230.0);
  EXPECT_NE(test::input_error_of([&] { reference_edges(s, "z"); }).find("axis"), std::string::npos);
}

TEST(EdgeScoring, AStepThatChangesNothingHasNoEdge) {
  simulator::Scenario s = two_axis_scenario();
  s.bursts.clear();
  s.steps.resize(1);
  s.steps[0].change.terms[static_cast<std::size_t>(NoiseTerm::N)] = factor(1.0);
  EXPECT_TRUE(reference_edges(s, "x").empty());
  // A term appearing from zero is a rise.
  s.steps[0].change.terms[static_cast<std::size_t>(NoiseTerm::B)] = {.mode = simulator::Change::Mode::absolute,
                                                                      .value = 1e-5};
  const auto e = reference_edges(s, "x");
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(e[0].direction, EdgeDirection::onset);
}

// Two detections near one true edge: one match (the closer) and one false alarm.
TEST(EdgeScoring, MatchingIsOneToOne) {
  const std::vector<ReferenceEdge> ref{reference(10.0, EdgeDirection::onset)};
  const std::vector<DetectedEdge> det{detected(10.3, EdgeDirection::onset), detected(9.9, EdgeDirection::onset)};
  const EdgeMatching m = match_edges(det, ref, 0.5);
  ASSERT_EQ(m.matches.size(), 1u);
  EXPECT_EQ(m.matches[0].detected, 1u);
  EXPECT_NEAR(m.matches[0].error_s, -0.1, 1e-12);
  ASSERT_EQ(m.false_alarms.size(), 1u);
  EXPECT_EQ(m.false_alarms[0], 0u);
  EXPECT_TRUE(m.missed.empty());
}

// A rest detected where an onset happened is no match: a miss and a false alarm.
TEST(EdgeScoring, MatchingRequiresTheSameDirection) {
  const std::vector<ReferenceEdge> ref{reference(10.0, EdgeDirection::onset)};
  const std::vector<DetectedEdge> det{detected(10.0, EdgeDirection::rest)};
  const EdgeMatching m = match_edges(det, ref, 1.0);
  EXPECT_TRUE(m.matches.empty());
  EXPECT_EQ(m.missed.size(), 1u);
  EXPECT_EQ(m.false_alarms.size(), 1u);
}

// Nearest-first would pair 10.9 with 11 (0.1 s) and leave 11.8 too far from 10: one
// match. The optimal matching pairs 10.9 with 10 and 11.8 with 11: two.
TEST(EdgeScoring, MatchingIsOptimalNotGreedy) {
  const std::vector<ReferenceEdge> ref{reference(10.0, EdgeDirection::onset), reference(11.0, EdgeDirection::onset)};
  const std::vector<DetectedEdge> det{detected(11.8, EdgeDirection::onset), detected(10.9, EdgeDirection::onset)};
  const EdgeMatching m = match_edges(det, ref, 1.0);
  ASSERT_EQ(m.matches.size(), 2u);
  EXPECT_EQ(m.matches[0].reference, 0u);
  EXPECT_EQ(m.matches[0].detected, 1u);
  EXPECT_NEAR(m.matches[0].error_s, 0.9, 1e-12);
  EXPECT_EQ(m.matches[1].detected, 0u);
  EXPECT_NEAR(m.matches[1].error_s, 0.8, 1e-12);
}

// 4 true edges, 5 detections: at 0.1 s one match, at 0.5 s three, at 2 s four.
TEST(EdgeScoring, PrecisionRecallAndF1ByMargin) {
  const std::vector<ReferenceEdge> ref{reference(10.0, EdgeDirection::onset), reference(20.0, EdgeDirection::rest),
                                       reference(30.0, EdgeDirection::onset), reference(40.0, EdgeDirection::rest)};
  const std::vector<DetectedEdge> det{detected(10.05, EdgeDirection::onset), detected(20.3, EdgeDirection::rest),
                                      detected(29.6, EdgeDirection::onset), detected(41.5, EdgeDirection::rest),
                                      detected(70.0, EdgeDirection::onset)};
  const RecordEdgeScore s = score_record_edges(det, ref, 1800.0);
  ASSERT_EQ(s.margins.size(), 5u);
  const MarginScore& m01 = s.margins[0];
  EXPECT_DOUBLE_EQ(m01.margin_s, 0.1);
  EXPECT_EQ(m01.matched, 1);
  EXPECT_EQ(m01.missed, 3);
  EXPECT_EQ(m01.false_alarms, 4);
  EXPECT_DOUBLE_EQ(*m01.precision, 0.2);
  EXPECT_DOUBLE_EQ(*m01.recall, 0.25);
  EXPECT_DOUBLE_EQ(*m01.f1, 2.0 / 9.0);
  const MarginScore& m05 = s.margins[2];
  EXPECT_EQ(m05.matched, 3);
  EXPECT_DOUBLE_EQ(*m05.f1, 6.0 / 9.0);
  const MarginScore& m2 = s.margins[4];
  EXPECT_EQ(m2.matched, 4);
  EXPECT_EQ(m2.false_alarms, 1);
  EXPECT_DOUBLE_EQ(m2.false_alarms_per_hour, 2.0);  // one in half an hour
  EXPECT_DOUBLE_EQ(*m2.precision, 0.8);
  EXPECT_DOUBLE_EQ(*m2.recall, 1.0);
  EXPECT_DOUBLE_EQ(*m2.f1, 8.0 / 9.0);
  // The per-edge errors come from the error margin (2 s).
  ASSERT_EQ(s.matching.matches.size(), 4u);
  EXPECT_NEAR(s.matching.matches[3].error_s, 1.5, 1e-12);
}

// A static scenario: no reference edge, F1 undefined, false alarms per hour alone.
TEST(EdgeScoring, StaticRecordsScoreFalseAlarmsPerHour) {
  const std::vector<DetectedEdge> det{detected(100.0, EdgeDirection::onset), detected(130.0, EdgeDirection::rest),
                                      detected(500.0, EdgeDirection::onset)};
  const RecordEdgeScore one = score_record_edges(det, {}, 1800.0);
  EXPECT_FALSE(one.margins[0].f1.has_value());
  EXPECT_FALSE(one.margins[0].recall.has_value());
  EXPECT_DOUBLE_EQ(*one.margins[0].precision, 0.0);
  EXPECT_DOUBLE_EQ(one.margins[0].false_alarms_per_hour, 6.0);
  const RecordEdgeScore none = score_record_edges({}, {}, 1800.0);
  const std::vector<RecordEdgeScore> records{one, none, none, none};
  const EdgeStudyScore s = aggregate_edge_scores({}, records);
  EXPECT_DOUBLE_EQ(s.hours, 2.0);
  EXPECT_EQ(s.false_alarms, 3);
  EXPECT_DOUBLE_EQ(s.false_alarms_per_hour, 1.5);
  // Garwood: chi2_0.975(8) / 2 = 8.7673 for k = 3, over 2 hours.
  EXPECT_NEAR(s.false_alarms_per_hour_upper, 17.5345 / 2.0 / 2.0, 1e-3);
  const EdgeStudyScore quiet = aggregate_edge_scores({}, std::vector<RecordEdgeScore>{none});
  EXPECT_NEAR(quiet.false_alarms_per_hour_upper, 3.6889 / 0.5, 1e-3);  // no alarm: 3.69 / hours
  EXPECT_FALSE(s.margins[0].mean_f1.has_value());
}

// Three trials of a one-burst record: the Table 2 row per edge, the F1 mean and its
// Monte Carlo standard error, the coverage and its Clopper-Pearson interval.
TEST(EdgeScoring, AggregationOverTrials) {
  const std::vector<ReferenceEdge> ref{reference(40.0, EdgeDirection::onset), reference(70.0, EdgeDirection::rest)};
  const std::vector<std::vector<DetectedEdge>> trials{
      {detected(40.2, EdgeDirection::onset, 0.3), detected(69.0, EdgeDirection::rest, 0.5)},
      {detected(39.9, EdgeDirection::onset, 0.3), detected(70.4, EdgeDirection::rest, 0.5)},
      {detected(40.5, EdgeDirection::onset, 0.3)}};
  std::vector<RecordEdgeScore> records;
  for (const auto& t : trials) records.push_back(score_record_edges(t, ref, 600.0));
  const EdgeStudyScore s = aggregate_edge_scores(ref, records);
  EXPECT_EQ(s.trials, 3);
  ASSERT_EQ(s.per_edge.size(), 2u);
  const ReferenceEdgeSummary& on = s.per_edge[0];
  EXPECT_EQ(on.found, 3);
  EXPECT_NEAR(*on.mean_time_s, (40.2 + 39.9 + 40.5) / 3.0, 1e-12);
  EXPECT_NEAR(*on.sd_time_s, 0.3, 1e-12);  // deviations 0, -0.3, +0.3 about 40.2
  EXPECT_NEAR(*on.median_abs_error_s, 0.2, 1e-12);
  const ReferenceEdgeSummary& off = s.per_edge[1];
  EXPECT_EQ(off.found, 2);
  EXPECT_NEAR(*off.mean_error_s, -0.3, 1e-12);
  // Matched |errors| 0.2, 1.0, 0.1, 0.4, 0.5: median 0.4.
  EXPECT_EQ(s.matched, 5);
  EXPECT_NEAR(*s.median_abs_error_s, 0.4, 1e-12);
  // Covered: 0.2 <= 0.3 yes, 1.0 <= 0.5 no, 0.1 yes, 0.4 <= 0.5 yes, 0.5 <= 0.3 no.
  EXPECT_EQ(s.intervals, 5);
  EXPECT_EQ(s.covered, 3);
  const ProportionInterval cp = clopper_pearson(3, 5);
  EXPECT_DOUBLE_EQ(*s.coverage_ci_low, cp.low);
  EXPECT_NEAR(cp.low, 0.1466, 1e-4);  // the tabulated exact 95 % interval of 3 / 5
  EXPECT_NEAR(cp.high, 0.9473, 1e-4);
  // At 2 s: F1 = 1, 1, 2/3; mean 8/9, sd 0.19245, se = sd / sqrt(3).
  const MarginSummary& m2 = s.margins[4];
  EXPECT_NEAR(*m2.mean_f1, 8.0 / 9.0, 1e-12);
  EXPECT_NEAR(*m2.f1_standard_error, std::sqrt(1.0 / 27.0) / std::sqrt(3.0), 1e-12);
}

namespace {

simulator::TruthSegment segment(double from, double to, double n, bool burst) {
  simulator::TruthSegment s;
  s.start_s = from;
  s.end_s = to;
  s.coefficients.N = n;
  s.in_burst = burst;
  return s;
}

WindowEstimate window(double t, double n, double lo, double hi, bool bound = false) {
  WindowEstimate w;
  w.time_s = t;
  w.window_s = 10.0;
  w.terms[static_cast<std::size_t>(NoiseTerm::N)] = {
      .estimated = true, .value = n, .has_interval = true, .ci_low = lo, .ci_high = hi, .upper_bound = bound};
  return w;
}

}  // namespace

// A burst from 40 to 70 s doubling N (abrupt); 10 s windows at 20 (static), 36 (its span
// [31, 41] holds the onset: straddling), 55 (burst) and 74 ([69, 79]: straddling).
TEST(EdgeScoring, TrackingClassesWindowsAndStraddlingTruth) {
  simulator::AxisTruth truth;
  truth.segments = {segment(0, 40, 1.0, false), segment(40, 70, 2.0, true), segment(70, 100, 1.0, false)};
  const std::vector<ReferenceEdge> edges{reference(40.0, EdgeDirection::onset), reference(70.0, EdgeDirection::rest)};
  EXPECT_EQ(classify_window(20, 10, edges, truth), WindowClass::static_stretch);
  EXPECT_EQ(classify_window(36, 10, edges, truth), WindowClass::straddling);
  EXPECT_EQ(classify_window(55, 10, edges, truth), WindowClass::burst);
  EXPECT_EQ(classify_window(74, 10, edges, truth), WindowClass::straddling);
  EXPECT_EQ(classify_window(76, 10, edges, truth), WindowClass::static_stretch);  // [71, 81]
  // A ramp widens the edge: a 4 s ramp about 70 reaches [68, 72].
  std::vector<ReferenceEdge> ramped = edges;
  ramped[1].ramp_s = 4.0;
  EXPECT_EQ(classify_window(76, 10, ramped, truth), WindowClass::straddling);

  const std::vector<WindowEstimate> windows{window(20, 1.1, 0.9, 1.3), window(25, 0.9, 0.8, 0.95),
                                            window(55, 2.0, 0.0, 2.5, true), window(36, 1.5, 1.0, 2.0),
                                            window(74, 1.0, 0.5, 1.2)};
  const std::vector<NoiseTerm> terms{NoiseTerm::N};
  const TrackingScore s = score_tracks(windows, truth, edges, terms);
  EXPECT_EQ(s.static_windows, 2);
  EXPECT_EQ(s.burst_windows, 1);
  EXPECT_EQ(s.straddling_windows, 2);
  ASSERT_EQ(s.scores.size(), 3u);
  const TrackTermScore& st = s.scores[0];
  EXPECT_EQ(st.where, WindowClass::static_stretch);
  EXPECT_NEAR(*st.bias, 0.0, 1e-12);
  EXPECT_NEAR(*st.rmse, 0.1, 1e-12);
  EXPECT_EQ(st.covered, 1);  // [0.8, 0.95] misses 1
  const TrackTermScore& bu = s.scores[1];
  EXPECT_EQ(bu.unresolved, 1);
  EXPECT_EQ(bu.covered, 1);  // a bound covers when truth <= its upper end
  EXPECT_NEAR(*bu.relative_bias, 0.0, 1e-12);
  const TrackTermScore& sd = s.scores[2];
  // Window at 36: 9 s of N = 1 and 1 s of N = 2: rms sqrt(13 / 10); at 74: sqrt(1.3) too
  // (1 s of 2, 9 s of 1).
  EXPECT_NEAR(*sd.mean_truth, std::sqrt(1.3), 1e-12);
  EXPECT_NEAR(*sd.mean_estimate, 1.25, 1e-12);
}

// ---- end to end: simulated records, a short-tau deviation trace, detection, scoring ----

namespace {

/// The seed's vibration experiment as scenarios/pid_davar_paper_vibration.yaml has it.
simulator::Scenario paper_vibration() {
  simulator::Scenario s;
  s.sample_rate_hz = 100.0;
  s.duration_s = 600.0;
  s.axes[0].coefficients.N = units::arw_from_deg_per_sqrt_h(1.72);
  s.axes[0].coefficients.B = units::bias_from_deg_per_h(18.89);
  s.axes[0].coefficients.K = units::rrw_from_deg_per_h_sqrt_h(102.28);
  const double amplitude = 1.0 * std::numbers::pi / 180.0;  // 1 deg/s
  for (auto [start, duration, f] : {std::array{40.0, 30.0, 60.0}, {230.0, 50.0, 65.0}, {460.0, 50.0, 70.0}}) {
    simulator::VibrationBurst b;
    b.start_s = start;
    b.duration_s = duration;
    b.vibration = {.frequency_hz = f, .amplitude = amplitude};
    b.ramp_s = 1.0;
    for (NoiseTerm t : {NoiseTerm::N, NoiseTerm::B, NoiseTerm::K}) b.noise.terms[static_cast<std::size_t>(t)] = factor(2.0);
    s.bursts.push_back(b);
  }
  return s;
}

/// The overlapping Allan deviation at tau0 over centred windows of `window` samples, one
/// point every `step` samples: AVAR(tau0) = mean((y[i+1] - y[i])^2) / 2 over the window.
analysis::DavarTrace short_tau_trace(const std::vector<double>& y, double tau0, long window, long step) {
  std::vector<double> prefix(y.size(), 0.0);
  for (std::size_t i = 1; i < y.size(); ++i) prefix[i] = prefix[i - 1] + 0.5 * (y[i] - y[i - 1]) * (y[i] - y[i - 1]);
  analysis::DavarTrace trace;
  const auto n = static_cast<long>(y.size());
  const long half = (window - 1) / 2;
  for (long c = half; c + half + 1 < n; c += step) {
    const auto lo = static_cast<std::size_t>(c - half), hi = static_cast<std::size_t>(c + half);
    trace.time_s.push_back((static_cast<double>(c) + 0.5) * tau0);
    trace.value.push_back(std::sqrt((prefix[hi + 1] - prefix[lo + 1]) / static_cast<double>(window)));
    trace.window_s.push_back(static_cast<double>(window) * tau0);
  }
  return trace;
}

}  // namespace

// Ten simulated records of the paper's vibration scenario, L = 1001: every burst edge is
// found, none in between, and the located edges are within a fraction of a second
// although the raw midpoint crossing is 2.9 s off (contrast ~15 at tau0). Measured
// (docs/changes-davar.md s.5): median |error| 0.150 s, F1 at 0.5 s 0.967 +- 0.022. The
// bound 0.3 s is twice that median: per-edge SDs are 0.1-0.3 s, so the median of 60
// absolute errors scatters by about 0.03 s.
TEST(EdgeScoring, EndToEndOnThePaperVibrationScenario) {
  const simulator::Scenario scenario = paper_vibration();
  const auto reference = reference_edges(scenario, "x");
  ASSERT_EQ(reference.size(), 6u);
  std::vector<RecordEdgeScore> records;
  for (std::uint64_t trial = 0; trial < 10; ++trial) {
    simulator::SimulateOptions o;
    o.seed = 1000 + trial;
    const auto sim = simulator::simulate(scenario, o);
    const auto trace = short_tau_trace(sim.axes[0].values, sim.axes[0].sample_interval_s, 1001, 10);
    records.push_back(score_record_edges(analysis::detect_edges_on_trace(trace, {}), reference, scenario.duration_s));
  }
  const EdgeStudyScore s = aggregate_edge_scores(reference, records);
  for (const MarginSummary& m : s.margins)
    std::printf("margin %.1f s: mean F1 %.3f (se %.3f)\n", m.margin_s, *m.mean_f1, m.f1_standard_error.value_or(0.0));
  for (const ReferenceEdgeSummary& e : s.per_edge)
    std::printf("edge %.1f s: found %ld, mean %.3f s, sd %.3f s\n", e.reference.time_s, e.found, *e.mean_time_s,
                e.sd_time_s.value_or(0.0));
  std::printf("median |error| %.3f s, mean error %.3f s, coverage %ld / %ld, false alarms %ld\n", *s.median_abs_error_s,
              *s.mean_signed_error_s, s.covered, s.intervals, s.false_alarms);
  EXPECT_EQ(s.matched, 60);
  EXPECT_EQ(s.false_alarms, 0);
  EXPECT_DOUBLE_EQ(*s.margins[4].mean_f1, 1.0);
  EXPECT_LT(*s.median_abs_error_s, 0.3);
}

// Surface windows and track points become WindowEstimates: the span's middle, L tau0, and
// each term as fitted (unresolved: a bound; a failed window: nothing estimated).
TEST(EdgeScoring, WindowEstimatesFromASurfaceAndItsTracks) {
  analysis::DavarSurface surface;
  surface.tau0_s = 0.01;
  surface.windows = {{.centre = 500, .start = 0, .length = 1001}, {.centre = 600, .start = 100, .length = 1001}};
  analysis::CoefficientTracks tracks;
  tracks.points.resize(2);
  analysis::TermEstimate& n = tracks.points[0].terms[static_cast<std::size_t>(NoiseTerm::N)];
  n = {.term = NoiseTerm::N, .fitted = true, .value = 2e-4, .ci_low = 0.0, .ci_high = 3e-4, .has_interval = true,
       .resolved = false};
  tracks.points[1].terms[static_cast<std::size_t>(NoiseTerm::N)] = n;
  tracks.points[1].ok = false;
  const auto w = window_estimates(surface, tracks, 10.0);
  ASSERT_EQ(w.size(), 2u);
  EXPECT_NEAR(w[0].time_s, 10.0 + 5.005, 1e-12);
  EXPECT_NEAR(w[1].time_s, 10.0 + 6.005, 1e-12);
  EXPECT_NEAR(w[0].window_s, 10.01, 1e-12);
  const TermSample& s0 = w[0].terms[static_cast<std::size_t>(NoiseTerm::N)];
  EXPECT_TRUE(s0.estimated);
  EXPECT_TRUE(s0.upper_bound);
  EXPECT_DOUBLE_EQ(s0.ci_high, 3e-4);
  EXPECT_FALSE(w[0].terms[static_cast<std::size_t>(NoiseTerm::B)].estimated);  // not fitted
  EXPECT_FALSE(w[1].terms[static_cast<std::size_t>(NoiseTerm::N)].estimated);  // the window failed
}

// The paper's static gyro (no burst), 30 records of 600 s with L = 1001: no false alarm.
// The stretch threshold (5 SDs of the scale's upper bound) expects ~3e-7 per independent
// window, 60 windows a record: ~5e-4 in all, so a single false alarm would be a defect.
// Five hours without one bound the rate by Garwood's 3.69 / 5 = 0.74 per hour.
TEST(EdgeScoring, EndToEndStaticRecordsHaveNoFalseAlarm) {
  simulator::Scenario scenario = paper_vibration();
  scenario.bursts.clear();
  std::vector<RecordEdgeScore> records;
  for (std::uint64_t trial = 0; trial < 30; ++trial) {
    simulator::SimulateOptions o;
    o.seed = 5000 + trial;
    const auto sim = simulator::simulate(scenario, o);
    const auto trace = short_tau_trace(sim.axes[0].values, sim.axes[0].sample_interval_s, 1001, 10);
    records.push_back(score_record_edges(analysis::detect_edges_on_trace(trace, {}), {}, scenario.duration_s));
  }
  const EdgeStudyScore s = aggregate_edge_scores({}, records);
  EXPECT_DOUBLE_EQ(s.hours, 5.0);
  EXPECT_EQ(s.false_alarms, 0);
  EXPECT_NEAR(s.false_alarms_per_hour_upper, 3.6889 / 5.0, 1e-3);
}
