// Edges on a DAVAR trace (changes.hpp, detect_edges_on_trace; docs/changes-davar.md).
// The synthetic traces are what a short-tau DAVAR of white rate noise is: the square
// root of the centred moving mean of y^2 over a window of L samples, y of unit variance
// at rest and of variance c inside a burst (a variance-like level averaged linearly over
// the window, the model the smear correction rests on).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <vector>

#include <boost/random/mersenne_twister.hpp>
#include <boost/random/normal_distribution.hpp>
#include <gtest/gtest.h>

#include "error_support.hpp"
#include "gyronoise/analysis/changes.hpp"
#include "gyronoise/core/error.hpp"

namespace gyronoise::analysis {
namespace {

using Rng = boost::random::mt19937_64;

struct TraceSetup {
  double fs = 100.0;          ///< samples per s
  double duration_s = 120.0;
  long window = 1001;         ///< samples (10.01 s)
  long step = 10;             ///< samples between trace points
  double on_s = 40.0;         ///< burst start (variance c from here)
  double off_s = 80.0;        ///< burst end (back to 1); > duration_s = never
  double contrast = 4.0;      ///< variance contrast
  bool noise = true;          ///< false: the expected variance instead of y^2
};

/// Variance of sample i (unit at rest, c in the burst).
double variance_at(const TraceSetup& s, long i) {
  const double t = static_cast<double>(i) / s.fs;
  return t >= s.on_s && t < s.off_s ? s.contrast : 1.0;
}

DavarTrace make_trace(const TraceSetup& s, Rng& rng) {
  const long n = static_cast<long>(std::lround(s.duration_s * s.fs));
  boost::random::normal_distribution<double> normal(0.0, 1.0);
  std::vector<double> prefix(static_cast<std::size_t>(n) + 1, 0.0);
  for (long i = 0; i < n; ++i) {
    const double v = variance_at(s, i);
    double sq = v;
    if (s.noise) {
      const double y = std::sqrt(v) * normal(rng);
      sq = y * y;
    }
    prefix[static_cast<std::size_t>(i) + 1] = prefix[static_cast<std::size_t>(i)] + sq;
  }
  DavarTrace trace;
  const long half = (s.window - 1) / 2;
  for (long c = half; c + half < n; c += s.step) {
    const double mean = (prefix[static_cast<std::size_t>(c + half + 1)] - prefix[static_cast<std::size_t>(c - half)]) /
                        static_cast<double>(s.window);
    // Sample i covers [i, i + 1) / fs: the window's centre is (c + 1/2) / fs.
    trace.time_s.push_back((static_cast<double>(c) + 0.5) / s.fs);
    trace.value.push_back(std::sqrt(mean));
    trace.window_s.push_back(static_cast<double>(s.window) / s.fs);
  }
  return trace;
}

TEST(TraceEdges, SmearFractionIsTheLogMidpointOfALinearMixture) {
  for (double c : {1.5, 4.0, 100.0, 0.25}) {
    const double f = smear_midpoint_fraction(c);
    // The mixture 1 + (c - 1) f of the two levels is their geometric mean sqrt(c).
    EXPECT_NEAR(1.0 + (c - 1.0) * f, std::sqrt(c), 1e-12) << c;
    EXPECT_NEAR(smear_midpoint_fraction(1.0 / c), 1.0 - f, 1e-12) << c;
  }
  EXPECT_DOUBLE_EQ(smear_midpoint_fraction(1.0), 0.5);
  EXPECT_NEAR(smear_midpoint_fraction(100.0), 1.0 / 11.0, 1e-15);
}

// Without noise the located edges are the true ones for every contrast, while the raw
// midpoint crossing (level_power 0: no correction) is W (1/2 - f(c)) early at the onset
// and as late at the rest: 4.1 s for c = 100 and a 10 s window.
TEST(TraceEdges, NoiselessBurstEdgesAreExactAfterTheSmearCorrection) {
  Rng rng(1);
  for (double c : {1.5, 4.0, 100.0}) {
    TraceSetup s;
    s.contrast = c;
    s.noise = false;
    const DavarTrace trace = make_trace(s, rng);
    const auto edges = detect_edges_on_trace(trace, {});
    ASSERT_EQ(edges.size(), 2u) << c;
    EXPECT_EQ(edges[0].direction, EdgeDirection::onset);
    EXPECT_EQ(edges[1].direction, EdgeDirection::rest);
    // The trace is sampled every 0.1 s; linear interpolation of the concave log ramp
    // errs by far less than that.
    EXPECT_NEAR(edges[0].time_s, s.on_s, 0.02) << c;
    EXPECT_NEAR(edges[1].time_s, s.off_s, 0.02) << c;
    EXPECT_NEAR(edges[0].contrast, c, 1e-6 * c);
    EXPECT_NEAR(edges[1].contrast, 1.0 / c, 1e-6 / c);

    TraceEdgeOptions raw;
    raw.level_power = 0.0;
    const auto uncorrected = detect_edges_on_trace(trace, raw);
    ASSERT_EQ(uncorrected.size(), 2u);
    const double shift = trace.window_s[0] * (0.5 - smear_midpoint_fraction(c));
    EXPECT_NEAR(uncorrected[0].time_s, s.on_s - shift, 0.02) << c;
    EXPECT_NEAR(uncorrected[1].time_s, s.off_s + shift, 0.02) << c;
  }
}

// With noise: the edge is unbiased (mean error within 4 Monte Carlo standard errors)
// and the 95 % interval covers it. Coverage over 2 x 300 edges has a binomial standard
// error of sqrt(0.95 0.05 / 600) = 0.009; the interval's scatter / slope model is an
// approximation (docs/changes-davar.md s.4), so the band is [0.90, 0.995].
TEST(TraceEdges, NoisyBurstEdgesAreUnbiasedAndCovered) {
  constexpr int kTrials = 300;
  for (double c : {1.5, 4.0, 100.0}) {
    Rng rng(20261222);
    TraceSetup s;
    s.duration_s = 240.0;
    s.on_s = 80.0;
    s.off_s = 160.0;
    s.contrast = c;
    double sum_error = 0.0, sum_error2 = 0.0;
    long edges_seen = 0, covered = 0, records_with_two = 0;
    for (int trial = 0; trial < kTrials; ++trial) {
      const auto edges = detect_edges_on_trace(make_trace(s, rng), {});
      if (edges.size() != 2) continue;
      ++records_with_two;
      const double truth[2] = {s.on_s, s.off_s};
      for (int e = 0; e < 2; ++e) {
        const double err = edges[static_cast<std::size_t>(e)].time_s - truth[e];
        sum_error += err;
        sum_error2 += err * err;
        ++edges_seen;
        if (edges[static_cast<std::size_t>(e)].ci_low_s <= truth[e] && truth[e] <= edges[static_cast<std::size_t>(e)].ci_high_s)
          ++covered;
      }
    }
    // Contrast 1.5 in a 10 s window is near the detection threshold (docs/changes-davar.md
    // s.2: about 1.4 for this record): a few records may miss it, none may split it.
    EXPECT_GE(records_with_two, c < 2.0 ? kTrials - 6 : kTrials) << c;
    const double n = static_cast<double>(edges_seen);
    const double mean = sum_error / n;
    const double sd = std::sqrt(std::max(0.0, sum_error2 / n - mean * mean));
    EXPECT_LT(std::fabs(mean), 4.0 * sd / std::sqrt(n) + 0.01) << "contrast " << c << " sd " << sd;
    const double coverage = static_cast<double>(covered) / n;
    std::printf("contrast %g: %ld records of %d with two edges, mean error %.4f s, sd %.4f s, coverage %.3f\n", c,
                records_with_two, kTrials, mean, sd, coverage);
    EXPECT_GE(coverage, 0.90) << "contrast " << c << " sd " << sd;
    EXPECT_LE(coverage, 0.995) << "contrast " << c << " sd " << sd;
  }
}

// A flat noisy trace (600 s, 10 s windows: about 60 independent windows a record) gives
// no edge: at 5 robust SDs the expected count over 200 records is ~0.004 (Gaussian tail
// 3e-7 per window), so even 3 would be a defect; a 2-SD threshold would give dozens.
TEST(TraceEdges, FlatNoisyTraceHasNoEdges) {
  Rng rng(7);
  TraceSetup s;
  s.duration_s = 600.0;
  s.on_s = s.off_s = 1e9;
  long false_edges = 0;
  for (int trial = 0; trial < 200; ++trial) false_edges += static_cast<long>(detect_edges_on_trace(make_trace(s, rng), {}).size());
  EXPECT_LE(false_edges, 2);
}

TEST(TraceEdges, MinimumDurationDropsAShortDisturbance) {
  Rng rng(3);
  TraceSetup s;
  s.on_s = 40.0;
  s.off_s = 55.0;  // 15 s, longer than the 10 s window: its plateau is resolved
  s.contrast = 4.0;
  s.noise = false;
  const DavarTrace trace = make_trace(s, rng);
  TraceEdgeOptions options;
  options.min_duration_s = 10.0;
  const auto kept = detect_edges_on_trace(trace, options);
  ASSERT_EQ(kept.size(), 2u);
  EXPECT_NEAR(kept[1].time_s - kept[0].time_s, 15.0, 0.05);
  options.min_duration_s = 20.0;
  EXPECT_TRUE(detect_edges_on_trace(trace, options).empty());
}

/// A trace given in log units, piecewise linear through (time, log value) knots.
DavarTrace piecewise_log_trace(const std::vector<std::array<double, 2>>& knots, double dt) {
  DavarTrace trace;
  std::size_t k = 0;
  for (double t = knots.front()[0]; t <= knots.back()[0] + 1e-9; t += dt) {
    while (k + 2 < knots.size() && t > knots[k + 1][0]) ++k;
    const double a = (t - knots[k][0]) / (knots[k + 1][0] - knots[k][0]);
    trace.time_s.push_back(t);
    trace.value.push_back(std::exp(knots[k][1] + a * (knots[k + 1][1] - knots[k][1])));
    trace.window_s.push_back(2.0);
  }
  return trace;
}

// A dip to 30 % of the log contrast inside a plateau: with the default hysteresis
// (leave below 25 %) it is one disturbance, with 0.1 (leave below 40 %) two; the raw
// midpoint crossings (level_power 0) are at the ramps' middles.
TEST(TraceEdges, HysteresisDecidesWhetherADipEndsTheDisturbance) {
  const DavarTrace trace = piecewise_log_trace(
      {{{0.0, 0.0}, {20.0, 0.0}, {22.0, 2.0}, {40.0, 2.0}, {42.0, 0.6}, {44.0, 2.0}, {60.0, 2.0}, {62.0, 0.0}, {90.0, 0.0}}},
      0.05);
  TraceEdgeOptions options;
  options.level_power = 0.0;
  const auto one = detect_edges_on_trace(trace, options);
  ASSERT_EQ(one.size(), 2u);
  EXPECT_NEAR(one[0].time_s, 21.0, 1e-6);
  EXPECT_NEAR(one[1].time_s, 61.0, 1e-6);
  options.hysteresis = 0.1;
  const auto two = detect_edges_on_trace(trace, options);
  ASSERT_EQ(two.size(), 4u);
  EXPECT_EQ(two[1].direction, EdgeDirection::rest);
  EXPECT_EQ(two[2].direction, EdgeDirection::onset);
  // The midpoint 1.0 is crossed at 40 + 2 / 1.4 and 42 + 0.4 / 1.4 * 2 s.
  EXPECT_NEAR(two[1].time_s, 40.0 + 2.0 / 1.4, 1e-6);
  EXPECT_NEAR(two[2].time_s, 42.0 + 0.8 / 1.4, 1e-6);
}

// A permanent rise (a coefficient step) has an onset and no rest; a trace that starts
// disturbed has a rest and no onset.
TEST(TraceEdges, StepsAtTheEndsGiveOneEdge) {
  Rng rng(5);
  TraceSetup up;
  up.on_s = 60.0;
  up.off_s = 1e9;
  up.noise = false;
  const auto rise = detect_edges_on_trace(make_trace(up, rng), {});
  ASSERT_EQ(rise.size(), 1u);
  EXPECT_EQ(rise[0].direction, EdgeDirection::onset);
  EXPECT_NEAR(rise[0].time_s, 60.0, 0.02);
  TraceSetup down = up;
  down.on_s = 0.0;
  down.off_s = 30.0;
  const auto fall = detect_edges_on_trace(make_trace(down, rng), {});
  ASSERT_EQ(fall.size(), 1u);
  EXPECT_EQ(fall[0].direction, EdgeDirection::rest);
  EXPECT_NEAR(fall[0].time_s, 30.0, 0.02);
}

TEST(TraceEdges, RefusesABadTraceOrOptions) {
  Rng rng(9);
  TraceSetup s;
  s.noise = false;
  const DavarTrace good = make_trace(s, rng);
  DavarTrace t = good;
  t.value.pop_back();
  EXPECT_NE(test::input_error_of([&] { detect_edges_on_trace(t, {}); }).find("value"), std::string::npos);
  t = good;
  t.time_s[5] = t.time_s[4];
  EXPECT_NE(test::input_error_of([&] { detect_edges_on_trace(t, {}); }).find("strictly ascending"), std::string::npos);
  t = good;
  t.value[3] = 0.0;
  EXPECT_NE(test::input_error_of([&] { detect_edges_on_trace(t, {}); }).find("> 0"), std::string::npos);
  t = good;
  t.window_s[3] = NAN;
  EXPECT_NE(test::input_error_of([&] { detect_edges_on_trace(t, {}); }).find("window_s"), std::string::npos);
  DavarTrace tiny;
  tiny.time_s = tiny.value = tiny.window_s = {1.0, 2.0, 3.0};
  EXPECT_NE(test::input_error_of([&] { detect_edges_on_trace(tiny, {}); }).find("at least 8"), std::string::npos);
  TraceEdgeOptions o;
  o.hysteresis = 0.5;
  EXPECT_NE(test::input_error_of([&] { o.validate(); }).find("hysteresis"), std::string::npos);
  o = {};
  o.confidence = 1.0;
  EXPECT_NE(test::input_error_of([&] { o.validate(); }).find("confidence"), std::string::npos);
  o = {};
  o.min_duration_s = -1.0;
  EXPECT_NE(test::input_error_of([&] { o.validate(); }).find("min_duration_s"), std::string::npos);
}

}  // namespace
}  // namespace gyronoise::analysis
