// simulate(), make_truth() and RecordStream: determinism, stream independence, axis
// correlation, aliasing, event envelopes and the truth they write.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstring>
#include <numbers>

#include "gyronoise/core/error.hpp"
#include "gyronoise/simulator/expected.hpp"
#include "generators.hpp"
#include "gyronoise/simulator/record_stream.hpp"
#include "gyronoise/simulator/simulate.hpp"
#include "gyronoise/simulator/version.hpp"

using namespace gyronoise;
using namespace gyronoise::simulator;

namespace {

/// Three axes with every term, a burst with ramps on two axes, a ramped step on one.
Scenario rich_scenario(FlickerMethod flicker = FlickerMethod::exact) {
  Scenario s;
  s.name = "rich";
  s.sample_rate_hz = 200;
  s.duration_s = 150;
  s.seed = 424242;
  s.flicker = flicker;
  s.axis_correlation = 0.3;
  s.axes.resize(3);
  const char* names[] = {"x", "y", "z"};
  for (std::size_t a = 0; a < 3; ++a) {
    s.axes[a].name = names[a];
    s.axes[a].coefficients = {1e-6, 1e-4, 3e-5, 1e-5, 1e-7};
    s.axes[a].gauss_markov = {1e-4, 0.5};
    s.axes[a].bias = 0.001 * static_cast<double>(a + 1);
  }
  s.axes[1].quantizer_step = 1e-6;
  s.axes[2].vibration.push_back({13.0, 1e-4, 0.3});
  VibrationBurst b;
  b.start_s = 40;
  b.duration_s = 30;
  b.ramp_s = 2;
  b.vibration = {65.0, 5e-3, 0.0};
  b.noise.terms[1] = {Change::Mode::factor, 2.0};
  b.axes = {"x", "z"};
  s.bursts.push_back(b);
  CoefficientStep st;
  st.time_s = 100;
  st.ramp_s = 10;
  st.change.terms[2] = {Change::Mode::absolute, 6e-5};
  st.axes = {"y"};
  s.steps.push_back(st);
  return s;
}

bool bytes_equal(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

Scenario single_term(double n = 0, double k = 0, double b = 0) {
  Scenario s;
  s.sample_rate_hz = 100;
  s.duration_s = 50;
  s.seed = 99;
  s.axes = {AxisSpec{}};
  s.axes[0].coefficients.N = n;
  s.axes[0].coefficients.K = k;
  s.axes[0].coefficients.B = b;
  return s;
}

}  // namespace

TEST(Simulate, TwoRunsAreByteIdentical) {
  for (FlickerMethod f : {FlickerMethod::exact, FlickerMethod::streaming}) {
    const auto a = simulate(rich_scenario(f)), b = simulate(rich_scenario(f));
    ASSERT_EQ(a.axes.size(), 3u);
    for (std::size_t i = 0; i < 3; ++i) EXPECT_TRUE(bytes_equal(a.axes[i].values, b.axes[i].values)) << i;
  }
}

TEST(Simulate, ThreadCountDoesNotChangeOutput) {
  for (FlickerMethod f : {FlickerMethod::exact, FlickerMethod::streaming}) {
    SimulateOptions one, two, three;
    one.threads = 1;
    two.threads = 2;
    three.threads = 3;
    const auto a = simulate(rich_scenario(f), one), b = simulate(rich_scenario(f), two),
               c = simulate(rich_scenario(f), three);
    for (std::size_t i = 0; i < 3; ++i) {
      EXPECT_TRUE(bytes_equal(a.axes[i].values, b.axes[i].values)) << i;
      EXPECT_TRUE(bytes_equal(a.axes[i].values, c.axes[i].values)) << i;
    }
  }
  // A long single axis: the exact flicker's four-step FFT runs on 2 threads.
  Scenario s = single_term(0, 0, 1e-4);
  s.duration_s = 3000;  // 300000 samples: M = 150000 > the single-FFT limit
  SimulateOptions one, two;
  two.threads = 2;
  EXPECT_TRUE(bytes_equal(simulate(s, one).axes[0].values, simulate(s, two).axes[0].values));
}

TEST(Simulate, SeedChangesEverything) {
  SimulateOptions o;
  o.seed = 1;
  const auto a = simulate(rich_scenario(), o);
  o.seed = 2;
  const auto b = simulate(rich_scenario(), o);
  EXPECT_NE(a.axes[0].values[1000], b.axes[0].values[1000]);
  EXPECT_EQ(a.truth.seed, 1u);
  EXPECT_EQ(b.truth.seed, 2u);
}

// Each term has its own stream: the record of N + K + B is, sample by sample, exactly the
// sum of the records of N alone, K alone and B alone (the terms are added in a fixed
// order starting from 0, so the floating-point sums agree bit for bit here).
TEST(Simulate, AddingATermLeavesTheOtherTermsSamplesUnchanged) {
  const auto n = simulate(single_term(1e-4)).axes[0].values;
  const auto k = simulate(single_term(0, 1e-5)).axes[0].values;
  const auto nk = simulate(single_term(1e-4, 1e-5)).axes[0].values;
  for (std::size_t i = 0; i < n.size(); ++i) ASSERT_EQ(nk[i], n[i] + k[i]) << i;
  const auto b = simulate(single_term(0, 0, 2e-5)).axes[0].values;
  const auto bn = simulate(single_term(1e-4, 0, 2e-5)).axes[0].values;
  for (std::size_t i = 0; i < n.size(); ++i) ASSERT_EQ(bn[i], b[i] + n[i]) << i;
  // Adding an axis leaves the first axis unchanged too.
  Scenario two = single_term(1e-4);
  two.axes.push_back(two.axes[0]);
  two.axes[1].name = "second";
  EXPECT_TRUE(bytes_equal(simulate(two).axes[0].values, n));
}

// The sample correlation of two axes' white noise over n = 5000 samples is within
// 4 (1 - rho^2) / sqrt(n) (4 standard errors) of the requested rho; flicker and RRW are
// checked through their increments (the processes themselves are not stationary).
TEST(Simulate, AxisCorrelationIsTheRequestedOne) {
  for (double rho : {0.0, 0.5, 0.9}) {
    Scenario s = single_term(1e-4, 0, 0);
    s.axes.push_back(s.axes[0]);
    s.axes[1].name = "y";
    s.axis_correlation = rho;
    const auto r = simulate(s);
    const auto& x = r.axes[0].values;
    const auto& y = r.axes[1].values;
    double sx = 0, sy = 0, sxx = 0, syy = 0, sxy = 0;
    const double n = static_cast<double>(x.size());
    for (std::size_t i = 0; i < x.size(); ++i) {
      sx += x[i]; sy += y[i]; sxx += x[i] * x[i]; syy += y[i] * y[i]; sxy += x[i] * y[i];
    }
    const double c = (sxy / n - sx * sy / n / n) / std::sqrt((sxx / n - sx * sx / n / n) * (syy / n - sy * sy / n / n));
    EXPECT_NEAR(c, rho, 4.0 * (1.0 - rho * rho) / std::sqrt(n)) << "rho=" << rho;
    EXPECT_EQ(r.truth.axis_correlation, rho);
  }
  // Flicker (exact and streaming) and RRW: correlation of the first differences.
  for (FlickerMethod f : {FlickerMethod::exact, FlickerMethod::streaming}) {
    Scenario s = single_term(0, 1e-5, 1e-4);
    s.flicker = f;
    s.duration_s = 200;
    s.axes.push_back(s.axes[0]);
    s.axes[1].name = "y";
    s.axis_correlation = 0.7;
    const auto r = simulate(s);
    double sxy = 0, sxx = 0, syy = 0;
    const auto& x = r.axes[0].values;
    const auto& y = r.axes[1].values;
    for (std::size_t i = 1; i < x.size(); ++i) {
      const double dx = x[i] - x[i - 1], dy = y[i] - y[i - 1];
      sxy += dx * dy; sxx += dx * dx; syy += dy * dy;
    }
    const double n = static_cast<double>(x.size() - 1);
    // Bartlett: Var(r) ~ (1 - rho^2)^2 sum_k rho_d(k)^2 / n for two series with the same
    // autocorrelation rho_d; for these increments sum_k rho_d(k)^2 <= 1.25 (flicker:
    // rho_d(k) = 1 / (1 - 4k^2); RRW: rho_d(1) = 1/4).
    EXPECT_NEAR(sxy / std::sqrt(sxx * syy), 0.7, 4.0 * (1.0 - 0.49) * std::sqrt(1.25 / n));
  }
}

// docs/theory.md s.2: a 65 Hz sinusoid sampled at 100 Hz appears at 35 Hz. The periodogram
// of 1000 samples (0.1 Hz bins) peaks in the 35 Hz bin and nowhere near 65 Hz (which is
// above the Nyquist frequency and cannot appear).
TEST(Simulate, AliasedVibrationAppearsAt35Hz) {
  Scenario s;
  s.sample_rate_hz = 100;
  s.duration_s = 10;
  s.axes = {AxisSpec{}};
  s.axes[0].coefficients.N = 1e-5;  // a little noise under the tone
  s.axes[0].vibration.push_back({65.0, 1e-2, 0.7});
  const auto y = simulate(s).axes[0].values;
  const std::size_t n = y.size();
  std::size_t best = 0;
  double best_power = 0.0, total = 0.0;
  for (std::size_t k = 1; k <= n / 2; ++k) {
    std::complex<double> acc = 0.0;
    for (std::size_t j = 0; j < n; ++j)
      acc += y[j] * std::polar(1.0, -2.0 * std::numbers::pi * static_cast<double>(k * j % n) / static_cast<double>(n));
    const double power = std::norm(acc);
    total += power;
    if (power > best_power) {
      best_power = power;
      best = k;
    }
  }
  EXPECT_DOUBLE_EQ(static_cast<double>(best) * s.sample_rate_hz / static_cast<double>(n), 35.0);
  EXPECT_GT(best_power / total, 0.99);  // the tone holds the power
  // And the truth's expected ADEV is that of a 35 Hz tone (aliasing built in).
  const auto truth = make_truth(s);
  const auto& curve = truth.axes[0].segments[0].expected_adev;
  ASSERT_FALSE(curve.empty());
  ExpectedTerms at35;
  at35.coefficients.N = 1e-5;
  at35.sinusoids.push_back({35.0, 1e-2, 0.0});
  EXPECT_NEAR(curve[1].adev, std::sqrt(expected_avar(at35, 2, 0.01)), 1e-15);
}

TEST(MakeTruth, SegmentsBurstsAndExpectedCurves) {
  const Scenario s = rich_scenario();
  const Truth t = make_truth(s);
  EXPECT_EQ(t.scenario_name, "rich");
  EXPECT_EQ(t.generator_version, std::string(generator_version()));
  EXPECT_EQ(t.seed, s.seed);
  EXPECT_EQ(t.flicker_method, "exact");
  ASSERT_EQ(t.axes.size(), 3u);
  ASSERT_EQ(t.bursts.size(), 1u);
  EXPECT_EQ(t.bursts[0].start_s, 40.0);
  EXPECT_EQ(t.bursts[0].end_s, 70.0);
  EXPECT_EQ(t.bursts[0].frequency_hz, 65.0);
  EXPECT_EQ(t.bursts[0].axes, (std::vector<std::string>{"x", "z"}));
  ASSERT_EQ(t.bursts[0].phase_rad.size(), 2u);
  EXPECT_NE(t.bursts[0].phase_rad[0], t.bursts[0].phase_rad[1]);  // drawn per axis

  // Axis x: [0,40) static, [40,42) ramp in, [42,68) burst, [68,70) ramp out, [70,150).
  const auto& x = t.axes[0].segments;
  ASSERT_EQ(x.size(), 5u);
  const double edges[] = {0, 40, 42, 68, 70, 150};
  const bool stationary[] = {true, false, true, false, true};
  for (std::size_t i = 0; i < 5; ++i) {
    EXPECT_EQ(x[i].start_s, edges[i]);
    EXPECT_EQ(x[i].end_s, edges[i + 1]);
    EXPECT_EQ(x[i].stationary, stationary[i]);
    EXPECT_EQ(x[i].in_burst, i >= 1 && i <= 3);
    EXPECT_EQ(x[i].expected_adev.empty(), !stationary[i]);
  }
  EXPECT_EQ(x[0].coefficients.N, 1e-4);
  EXPECT_EQ(x[2].coefficients.N, 2e-4);
  EXPECT_EQ(x[2].vibration_amplitude, 5e-3);
  EXPECT_EQ(x[2].vibration_frequency_hz, 65.0);
  EXPECT_EQ(x[0].vibration_amplitude, 0.0);
  // Expected curve of the burst segment: all terms + the 65 Hz tone, up to 26 s / 4.
  ExpectedTerms terms;
  terms.coefficients = x[2].coefficients;
  terms.gauss_markov = x[2].gauss_markov;
  terms.sinusoids.push_back({65.0, 5e-3, 0.0});
  terms.kasdin_record = KasdinRecordSpan{42 * 200, 26 * 200};  // exact flicker, from rest at t = 0
  const auto& curve = x[2].expected_adev;
  EXPECT_EQ(curve.back().m, 1024);  // 26 s * 200 Hz / 4 = 1300
  for (const auto& p : curve) EXPECT_DOUBLE_EQ(p.adev, std::sqrt(expected_avar(terms, p.m, 1.0 / 200)));

  // Axis y: no burst; the ramped step of B at 100 s over 10 s.
  const auto& y = t.axes[1].segments;
  ASSERT_EQ(y.size(), 3u);
  EXPECT_EQ(y[1].start_s, 100.0);
  EXPECT_FALSE(y[1].stationary);
  EXPECT_EQ(y[2].coefficients.B, 6e-5);
  EXPECT_EQ(t.axes[1].quantizer_step, 1e-6);
  // The quantizer's D^2/12 is in y's curve, z's always-on tone in z's.
  ExpectedTerms y0;
  y0.coefficients = y[0].coefficients;
  y0.gauss_markov = y[0].gauss_markov;
  y0.quantizer_step = 1e-6;
  y0.kasdin_record = KasdinRecordSpan{0, 100 * 200};
  EXPECT_DOUBLE_EQ(y[0].expected_adev[0].adev, std::sqrt(expected_avar(y0, 1, 1.0 / 200)));
  EXPECT_EQ(t.axes[2].vibration.size(), 1u);
}

TEST(MakeTruth, StreamingTruthIsTheFilterExactCurve) {
  const Truth t = make_truth(rich_scenario(FlickerMethod::streaming));
  EXPECT_EQ(t.flicker_method, "streaming");
  const auto& seg = t.axes[0].segments[0];
  const auto exact = make_truth(rich_scenario(FlickerMethod::exact)).axes[0].segments[0];
  // Same coefficients; the curves differ only by the streaming filter's documented
  // departure from the stationary Kasdin form, and the exact generator's start from
  // rest (it lowers the exact curve, by < 0.4 % in ADEV up to N/8: expected.hpp).
  ExpectedTerms stationary;
  stationary.coefficients = seg.coefficients;
  stationary.gauss_markov = seg.gauss_markov;
  ASSERT_EQ(seg.expected_adev.size(), exact.expected_adev.size());
  for (std::size_t i = 0; i < seg.expected_adev.size(); ++i) {
    const auto& p = seg.expected_adev[i];
    const double form = std::sqrt(expected_avar(stationary, p.m, 1.0 / 200));
    EXPECT_NEAR(p.adev / form, 1.0, 2e-4) << "m=" << p.m;
    EXPECT_LE(exact.expected_adev[i].adev, form) << "m=" << p.m;
    EXPECT_GT(exact.expected_adev[i].adev / form, 0.996) << "m=" << p.m;
  }
}

// The burst envelope: the white noise doubles inside the burst's flat part, ramps at the
// edges, and the burst's tone is there only between its edges.
TEST(Simulate, BurstScalesNoiseOnlyInsideItsEdges) {
  Scenario s;
  s.sample_rate_hz = 100;
  s.duration_s = 100;
  s.axes = {AxisSpec{}};
  s.axes[0].coefficients.N = 1e-3;
  VibrationBurst b;
  b.start_s = 30;
  b.duration_s = 40;
  b.ramp_s = 5;
  b.noise.terms[1] = {Change::Mode::factor, 3.0};
  s.bursts.push_back(b);
  const auto y = simulate(s).axes[0].values;
  auto rms = [&](double t0, double t1) {
    double acc = 0;
    std::size_t n = 0;
    for (auto i = static_cast<std::size_t>(t0 * 100); i < static_cast<std::size_t>(t1 * 100); ++i, ++n) acc += y[i] * y[i];
    return std::sqrt(acc / static_cast<double>(n));
  };
  const double base = 1e-3 * std::sqrt(100.0);
  // 1500-3000 samples each: the RMS is within 5 % (>= 3.8 standard errors of sqrt(1/(2n))).
  EXPECT_NEAR(rms(0, 30) / base, 1.0, 0.05);
  EXPECT_NEAR(rms(35, 65) / base, 3.0, 0.15);
  EXPECT_NEAR(rms(70, 100) / base, 1.0, 0.05);
  EXPECT_GT(rms(31, 34) / base, 1.3);  // inside the ramp: in between
  EXPECT_LT(rms(31, 34) / base, 2.7);
}

TEST(RecordStream, ChunksGiveTheSimulateSamples) {
  for (FlickerMethod f : {FlickerMethod::exact, FlickerMethod::streaming}) {
    const Scenario s = rich_scenario(f);
    const auto whole = simulate(s);
    SimulateOptions o;
    o.threads = 2;
    RecordStream stream(s, o);
    EXPECT_EQ(stream.axis_count(), 3u);
    EXPECT_EQ(stream.sample_count(), s.sample_count());
    std::vector<std::vector<double>> got(3), chunk;
    std::size_t sizes[] = {1, 7, 4096, 5000, 12345};
    std::size_t i = 0, produced;
    while ((produced = stream.next(sizes[i++ % 5], chunk)) > 0)
      for (std::size_t a = 0; a < 3; ++a) got[a].insert(got[a].end(), chunk[a].begin(), chunk[a].end());
    EXPECT_EQ(stream.position(), s.sample_count());
    for (std::size_t a = 0; a < 3; ++a) EXPECT_TRUE(bytes_equal(got[a], whole.axes[a].values)) << a;
    EXPECT_EQ(stream.truth().axes[0].segments.size(), whole.truth.axes[0].segments.size());
  }
}

TEST(Simulate, OptionsOverrideAndAreChecked) {
  Scenario s = single_term(1e-4);
  SimulateOptions o;
  o.duration_s = 2.5;
  const auto r = simulate(s, o);
  EXPECT_EQ(r.axes[0].values.size(), 250u);
  EXPECT_EQ(r.truth.duration_s, 2.5);
  EXPECT_EQ(r.axes[0].sample_interval_s, 0.01);
  EXPECT_EQ(r.axes[0].name, "x");
  o.threads = 0;
  EXPECT_THROW(simulate(s, o), InputError);
  // An override that puts an event outside the record is the scenario's error.
  s.bursts.push_back({});
  s.bursts[0].start_s = 10;
  s.bursts[0].duration_s = 1;
  o.threads = 1;
  o.duration_s = 5;
  try {
    simulate(s, o);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.context().key, "bursts[0].start_s");
  }
}

// The rate ramp is a closed form per run of equal R (r[n] = r[o] + R tau0 (n - o)), so
// its samples do not depend on how the record is cut into blocks, nor on whether a
// block's R comes as a constant or per sample; where R changes the rate continues
// (r[n + 1] = r[n] + R[n] tau0), as the running sum it replaces did, to rounding.
TEST(RateRampGenerator, SameSamplesForAnyBlockingAndContinuousAtSlopeChanges) {
  const double rate_hz = 100.0, tau0 = 1.0 / rate_hz;
  const std::size_t n = 3000;
  std::vector<double> slope(n, 2e-6);
  for (std::size_t i = 1000; i < 1500; ++i) slope[i] = 2e-6 + 1e-9 * static_cast<double>(i - 1000);  // a smooth change
  for (std::size_t i = 1500; i < n; ++i) slope[i] = -3e-6;                                          // a step
  std::vector<double> whole(n, 0.0);
  RateRamp(rate_hz).add(whole, {slope.data(), 0.0});
  // Blocks of assorted sizes; inside the constant runs handed over as constants.
  std::vector<double> cut(n, 0.0);
  RateRamp ramp(rate_hz);
  const std::size_t sizes[] = {1, 7, 333, 64, 1000};
  for (std::size_t at = 0, k = 0; at < n; ++k) {
    const std::size_t len = std::min(sizes[k % 5], n - at);
    const std::span<double> part(cut.data() + at, len);
    const bool constant = std::all_of(slope.begin() + at, slope.begin() + at + len,
                                      [&](double r) { return r == slope[at]; });
    if (constant)
      ramp.add(part, CoefficientBlock::fixed(slope[at]));
    else
      ramp.add(part, {slope.data() + at, 0.0});
    at += len;
  }
  EXPECT_EQ(std::memcmp(whole.data(), cut.data(), n * sizeof(double)), 0);
  // The running sum, to rounding.
  double r = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    EXPECT_NEAR(whole[i], r, 1e-12 * (std::fabs(r) + 1e-6)) << i;
    r += slope[i] * tau0;
  }
}
