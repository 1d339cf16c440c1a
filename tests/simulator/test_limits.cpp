// The simulator within limits: every value and count bounded (limits.hpp), the memory a
// run needs computed before it allocates (memory.hpp), and the cost of the timeline
// linear in its events.
#include <gtest/gtest.h>
#include <sys/resource.h>

#include <cmath>
#include <cstdint>
#include <fstream>
#include <functional>
#include <limits>
#include <string>

#include "gyronoise/core/error.hpp"
#include "gyronoise/simulator/limits.hpp"
#include "gyronoise/simulator/memory.hpp"
#include "gyronoise/simulator/record_stream.hpp"
#include "gyronoise/simulator/simulate.hpp"

using namespace gyronoise;
using namespace gyronoise::simulator;

namespace {

Scenario base() {
  Scenario s;
  s.name = "limits";
  s.sample_rate_hz = 100;
  s.duration_s = 100;
  s.axes.resize(1);
  s.axes[0].name = "x";
  s.axes[0].coefficients.N = 1e-4;
  return s;
}

VibrationBurst burst(double start, double duration) {
  VibrationBurst b;
  b.start_s = start;
  b.duration_s = duration;
  b.vibration = {10.0, 1e-3, 0.0};
  return b;
}

CoefficientStep factor_step(double time, NoiseTerm term, double factor) {
  CoefficientStep st;
  st.time_s = time;
  st.change.terms[static_cast<std::size_t>(term)] = {Change::Mode::factor, factor};
  return st;
}

struct LimitCase {
  const char* name;
  std::function<void(Scenario&)> edit;
  std::string key;   ///< the key validate() must name ("" = the scenario is valid)
  std::string rule;  ///< a part of the rule it must state
};

std::ostream& operator<<(std::ostream& out, const LimitCase& c) { return out << c.name; }

class ScenarioLimits : public ::testing::TestWithParam<LimitCase> {};

TEST_P(ScenarioLimits, RefusedNamingTheKeyAndTheBound) {
  const LimitCase& c = GetParam();
  Scenario s = base();
  c.edit(s);
  if (c.key.empty()) {
    EXPECT_NO_THROW(s.validate());
    return;
  }
  try {
    s.validate();
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.context().key, c.key) << e.what();
    EXPECT_NE(std::string(e.what()).find(c.rule), std::string::npos) << e.what();
  }
}

const double kHuge = 1e300;

INSTANTIATE_TEST_SUITE_P(
    Bounds, ScenarioLimits,
    ::testing::Values(
        LimitCase{"SampleRate", [](Scenario& s) { s.sample_rate_hz = 1e12; }, "sample_rate_hz", "at most 1e9 Hz"},
        LimitCase{"Duration", [](Scenario& s) { s.duration_s = kHuge; }, "duration_s", "at most 1e10 s"},
        LimitCase{"SampleCount", [](Scenario& s) { s.sample_rate_hz = 1e9; s.duration_s = 1e4; }, "duration_s",
                  "more than the 1e12"},
        LimitCase{"B", [](Scenario& s) { s.axes[0].coefficients.B = kHuge; }, "axes[0].coefficients.B",
                  "at most 1e6 rad/s (2.1e11 deg/h)"},
        LimitCase{"N", [](Scenario& s) { s.axes[0].coefficients.N = kHuge; }, "axes[0].coefficients.N",
                  "at most 1e6 rad/sqrt(s)"},
        LimitCase{"Q", [](Scenario& s) { s.axes[0].coefficients.Q = kHuge; }, "axes[0].coefficients.Q", "at most 1e6 rad"},
        LimitCase{"K", [](Scenario& s) { s.axes[0].coefficients.K = kHuge; }, "axes[0].coefficients.K", "at most 1e6"},
        LimitCase{"R", [](Scenario& s) { s.axes[0].coefficients.R = kHuge; }, "axes[0].coefficients.R", "at most 1e6"},
        LimitCase{"Bias", [](Scenario& s) { s.axes[0].bias = -kHuge; }, "axes[0].bias", "in magnitude"},
        LimitCase{"GaussMarkovSigma", [](Scenario& s) { s.axes[0].gauss_markov = {kHuge, 1.0}; },
                  "axes[0].gauss_markov.sigma", "at most 1e6 rad/s"},
        LimitCase{"CorrelationTime", [](Scenario& s) { s.axes[0].gauss_markov = {1e-3, kHuge}; },
                  "axes[0].gauss_markov.correlation_time", "at most 1e12 s"},
        LimitCase{"QuantizerHuge", [](Scenario& s) { s.axes[0].quantizer_step = kHuge; }, "axes[0].quantizer_step",
                  "at most 1e6 rad"},
        LimitCase{"QuantizerTiny", [](Scenario& s) { s.axes[0].quantizer_step = 1e-300; }, "axes[0].quantizer_step",
                  "at least 1e-15 rad"},
        LimitCase{"VibrationAmplitude", [](Scenario& s) { s.axes[0].vibration.push_back({10, kHuge, 0}); },
                  "axes[0].vibration[0].amplitude", "at most 1e6 rad/s"},
        LimitCase{"VibrationFrequency", [](Scenario& s) { s.axes[0].vibration.push_back({kHuge, 1e-3, 0}); },
                  "axes[0].vibration[0].frequency_hz", "at most 1e12 Hz"},
        LimitCase{"VibrationPhase", [](Scenario& s) { s.axes[0].vibration.push_back({10, 1e-3, kHuge}); },
                  "axes[0].vibration[0].phase_rad", "in magnitude"},
        LimitCase{"BurstAmplitude",
                  [](Scenario& s) {
                    s.bursts.push_back(burst(10, 10));
                    s.bursts[0].vibration.amplitude = kHuge;
                  },
                  "bursts[0].vibration.amplitude", "at most 1e6 rad/s"},
        LimitCase{"BurstStartHuge", [](Scenario& s) { s.bursts.push_back(burst(kHuge, 10)); }, "bursts[0].start_s",
                  "at most 1e10 s"},
        LimitCase{"Factor", [](Scenario& s) { s.steps.push_back(factor_step(10, NoiseTerm::N, kHuge)); },
                  "steps[0].change.N", "at most 1e6 (dimensionless)"},
        LimitCase{"AbsoluteLevel",
                  [](Scenario& s) {
                    s.steps.push_back(factor_step(10, NoiseTerm::B, 1.0));
                    s.steps[0].change.terms[2] = {Change::Mode::absolute, kHuge};
                  },
                  "steps[0].change.B", "at most 1e6 rad/s"},
        LimitCase{"FactorsCompose",  // each factor is allowed, their product is not
                  [](Scenario& s) {
                    s.steps.push_back(factor_step(10, NoiseTerm::N, 1e6));
                    s.steps.push_back(factor_step(20, NoiseTerm::N, 1e6));
                  },
                  "steps[1].change.N", "after this step the level"},
        LimitCase{"StepsComposeInTimeOrder",  // listed out of order: the later step in time is named
                  [](Scenario& s) {
                    s.steps.push_back(factor_step(20, NoiseTerm::N, 1e6));
                    s.steps.push_back(factor_step(10, NoiseTerm::N, 1e6));
                  },
                  "steps[0].change.N", "after this step the level"},
        LimitCase{"BurstFactorOnAStepLevel",
                  [](Scenario& s) {
                    s.steps.push_back(factor_step(10, NoiseTerm::N, 1e6));
                    s.bursts.push_back(burst(50, 10));
                    s.bursts[0].noise.terms[1] = {Change::Mode::factor, 1e6};
                  },
                  "bursts[0].noise.N", "during this burst"},
        LimitCase{"GaussMarkovChange",
                  [](Scenario& s) {
                    s.axes[0].gauss_markov = {1.0, 1.0};
                    s.bursts.push_back(burst(10, 10));
                    s.bursts[0].noise.gauss_markov_sigma = {Change::Mode::factor, 1e7};
                  },
                  "bursts[0].noise.gauss_markov_sigma", "at most 1e6"},
        LimitCase{"TooManyAxes",
                  [](Scenario& s) {
                    s.axes.resize(1'000'000);
                    for (std::size_t i = 0; i < s.axes.size(); ++i) s.axes[i].name = "a" + std::to_string(i);
                  },
                  "axes", "at most 1024 axes"},
        LimitCase{"TooManyVibrations", [](Scenario& s) { s.axes[0].vibration.assign(1001, {10, 1e-3, 0}); },
                  "axes[0].vibration", "at most 1000"},
        LimitCase{"TooManyEvents",
                  [](Scenario& s) {
                    s.duration_s = 1e6;
                    for (int i = 0; i <= 100'000; ++i) s.steps.push_back(factor_step(i, NoiseTerm::N, 1.0));
                  },
                  "timeline", "at most 100000 events"},
        LimitCase{"TooManyAxisEvents",  // 300 events x 1000 axes
                  [](Scenario& s) {
                    s.axes.resize(1000);
                    for (std::size_t i = 0; i < s.axes.size(); ++i) s.axes[i].name = "a" + std::to_string(i);
                    for (int i = 0; i < 300; ++i) s.steps.push_back(factor_step(i * 0.3, NoiseTerm::N, 1.0));
                  },
                  "timeline", "at most 200000"},
        LimitCase{"AxisListedTwice",
                  [](Scenario& s) {
                    s.bursts.push_back(burst(10, 10));
                    s.bursts[0].axes = {"x", "x"};
                  },
                  "bursts[0].axes[1]", "listed twice"},
        LimitCase{"NameTraversal", [](Scenario& s) { s.name = "../../escaped"; }, "name", "single file-name component"},
        LimitCase{"NameAbsolute", [](Scenario& s) { s.name = "/tmp/x"; }, "name", "'/'"},
        LimitCase{"NameDotDot", [](Scenario& s) { s.name = ".."; }, "name", "'.' or '..'"},
        LimitCase{"NameBackslash", [](Scenario& s) { s.name = "a\\b"; }, "name", "'\\'"},
        LimitCase{"NameControl", [](Scenario& s) { s.name = "a\tb"; }, "name", "printable"},
        LimitCase{"NameLong", [](Scenario& s) { s.name = std::string(129, 'n'); }, "name", "longer than 128"},
        // Valid edges: at the bounds, aliasing frequencies, zero-length ramps, touching events.
        LimitCase{"AtTheBounds",
                  [](Scenario& s) {
                    s.axes[0].coefficients = {1e6, 1e6, 1e6, 1e6, 1e6};
                    s.axes[0].bias = -1e6;
                    s.axes[0].quantizer_step = 1e-15;
                  },
                  "", ""},
        LimitCase{"FrequencyAtAndAboveNyquist",
                  [](Scenario& s) {
                    s.axes[0].vibration = {{50, 1e-3, 0}, {100, 1e-3, 0}, {165, 1e-3, 0}, {1e12, 1e-3, 0}};
                  },
                  "", ""},
        LimitCase{"TouchingBurstsAndSimultaneousSteps",
                  [](Scenario& s) {
                    s.bursts = {burst(10, 10), burst(20, 80)};
                    s.steps = {factor_step(5, NoiseTerm::N, 2.0), factor_step(5, NoiseTerm::N, 3.0)};
                  },
                  "", ""}),
    [](const ::testing::TestParamInfo<LimitCase>& p) { return std::string(p.param.name); });

/// The largest |sample| and whether every sample is finite.
bool all_finite(const SimulationResult& r) {
  for (const TimeSeries& a : r.axes)
    for (double v : a.values)
      if (!std::isfinite(v)) return false;
  for (const AxisTruth& a : r.truth.axes)
    for (const TruthSegment& seg : a.segments)
      for (const ExpectedAdev& e : seg.expected_adev)
        if (!std::isfinite(e.adev) || !(e.adev >= 0.0)) return false;
  return true;
}

}  // namespace

// The bounds keep everything finite: every term at its bound, at the highest sample
// rate, aliased vibrations, a quantizer at its finest step.
TEST(ScenarioBounds, EveryTermAtItsBoundGivesFiniteSamplesAndTruth) {
  for (FlickerMethod flicker : {FlickerMethod::exact, FlickerMethod::streaming}) {
    Scenario s = base();
    s.flicker = flicker;
    s.sample_rate_hz = limits::kMaxSampleRateHz;
    s.duration_s = 1e-5;  // 10^4 samples
    AxisSpec& a = s.axes[0];
    a.coefficients = {limits::kMaxAngle, limits::kMaxAngleRandomWalk, limits::kMaxRate, limits::kMaxRateRandomWalk,
                      limits::kMaxRateRamp};
    a.gauss_markov = {limits::kMaxRate, limits::kMaxCorrelationTimeS};
    a.bias = limits::kMaxRate;
    a.quantizer_step = limits::kMinQuantizerStep;
    a.vibration = {{limits::kMaxFrequencyHz, limits::kMaxRate, limits::kMaxPhaseRad}, {5e8, limits::kMaxRate, 0}};
    ASSERT_NO_THROW(s.validate());
    EXPECT_TRUE(all_finite(simulate(s))) << (flicker == FlickerMethod::exact ? "exact" : "streaming");
  }
  // The longest record at the lowest rate it allows, ramp and random walk at their bounds.
  Scenario s = base();
  s.sample_rate_hz = 1e-6;
  s.duration_s = limits::kMaxDurationS;  // 10^4 samples of 10^6 s
  s.axes[0].coefficients = {0, limits::kMaxAngleRandomWalk, 0, limits::kMaxRateRandomWalk, limits::kMaxRateRamp};
  ASSERT_NO_THROW(s.validate());
  EXPECT_TRUE(all_finite(simulate(s)));
}

TEST(MemoryNeed, GrowsWithTheRecordTheAxesAndTheExactFlicker) {
  Scenario s = base();
  s.sample_rate_hz = 1000;
  s.duration_s = 1e6;  // 10^9 samples
  const MemoryNeed white = memory_needed(s, {});
  EXPECT_EQ(white.samples, 1'000'000'000u);
  EXPECT_GE(white.bytes, 8'000'000'000u);
  EXPECT_LT(white.bytes, 8'100'000'000u);

  s.axes[0].coefficients.B = 1e-5;  // exact flicker: three FFT buffers of ~n/2 complex values
  const MemoryNeed exact = memory_needed(s, {});
  EXPECT_GE(exact.bytes, white.bytes + 24'000'000'000u);
  EXPECT_LT(exact.bytes, white.bytes + 25'000'000'000u);
  s.flicker = FlickerMethod::streaming;
  EXPECT_LT(memory_needed(s, {}).bytes, white.bytes + 1'000'000u);

  s.axes.push_back(s.axes[0]);
  s.axes[1].name = "y";
  EXPECT_GE(memory_needed(s, {}).bytes, 2 * white.bytes);
  MemoryPlan trials;
  trials.concurrent_runs = 4;
  trials.after_bytes_per_sample = 24;
  EXPECT_GE(memory_needed(s, trials).bytes, 4 * (2 * white.bytes + 24'000'000'000u));
  MemoryPlan stream;  // RecordStream holds no record
  stream.holds_record = false;
  EXPECT_LT(memory_needed(s, stream).bytes, 1'000'000u);
}

TEST(MemoryNeed, SaturatesInsteadOfOverflowing) {
  Scenario s = base();
  s.sample_rate_hz = 1e9;
  s.duration_s = 1e10;  // 10^19 samples (validate() refuses it; the need must not wrap)
  s.axes.resize(1024);
  EXPECT_EQ(memory_needed(s, {}).bytes, std::numeric_limits<std::uint64_t>::max());
}

TEST(CheckMemory, RefusesNamingDurationTheCountAndBothSizes) {
  Scenario s = base();
  s.duration_s = 1e4;  // 10^6 samples
  EXPECT_NO_THROW(check_memory(s, {}, AvailableMemory{std::uint64_t{1} << 40, "test"}));
  try {
    check_memory(s, {}, AvailableMemory{1'000'000, "a test limit"});
    FAIL() << "accepted";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_EQ(e.context().key, "duration_s");
    EXPECT_NE(what.find("1000000 samples"), std::string::npos) << what;
    EXPECT_NE(what.find("8.") , std::string::npos) << what;            // ~8.0e6 bytes needed
    EXPECT_NE(what.find("1e+06 bytes"), std::string::npos) << what;    // available
    EXPECT_NE(what.find("a test limit"), std::string::npos) << what;
  }
}

TEST(AvailableMemory, SeesTheAddressSpaceLimit) {
  const AvailableMemory unlimited = available_memory();
  EXPECT_GT(unlimited.bytes, 0u);
  rlimit saved{};
  ASSERT_EQ(::getrlimit(RLIMIT_AS, &saved), 0);
  std::uint64_t vm_kib = 0;
  std::ifstream status("/proc/self/status");
  for (std::string line; std::getline(status, line);)
    if (line.rfind("VmSize:", 0) == 0) vm_kib = std::stoull(line.substr(7));
  ASSERT_GT(vm_kib, 0u);
  rlimit lowered = saved;
  lowered.rlim_cur = vm_kib * 1024 + (std::uint64_t{256} << 20);  // 256 MiB of room
  if (saved.rlim_max != RLIM_INFINITY && lowered.rlim_cur > saved.rlim_max) GTEST_SKIP() << "hard limit too low";
  ASSERT_EQ(::setrlimit(RLIMIT_AS, &lowered), 0);
  const AvailableMemory limited = available_memory();
  ::setrlimit(RLIMIT_AS, &saved);
  EXPECT_LE(limited.bytes, std::uint64_t{256} << 20);
  EXPECT_GT(limited.bytes, std::uint64_t{200} << 20);
  EXPECT_NE(limited.limited_by.find("RLIMIT_AS"), std::string::npos) << limited.limited_by;
}

TEST(CheckMemory, SimulateAndRecordStreamRefuseBeforeAllocating) {
  Scenario s = base();
  s.sample_rate_hz = 1e6;
  s.duration_s = 1e6;  // 10^12 samples: 8 TB
  EXPECT_THROW(simulate(s), InputError);
  s.axes[0].coefficients.B = 1e-5;  // RecordStream holds the exact flicker: still too large
  EXPECT_THROW(RecordStream stream(s), InputError);
}

// The timeline's cost is linear (n log n) in its events: 50,000 steps and 25,000
// bursts took minutes when each segment rescanned every event (the quadratic form).
TEST(TimelineCost, TensOfThousandsOfEventsTakeWellUnderSeconds) {
  Scenario s = base();
  s.duration_s = 100'000;
  s.sample_rate_hz = 1;
  for (int i = 0; i < 50'000; ++i) {
    CoefficientStep st = factor_step(2.0 * i, NoiseTerm::N, i % 2 ? 2.0 : 0.5);
    st.ramp_s = i % 3 == 0 ? 1.0 : 0.0;
    s.steps.push_back(st);
  }
  for (int i = 0; i < 25'000; ++i) {
    VibrationBurst b = burst(4.0 * i + 1.5, 1.0);
    b.ramp_s = 0.25;
    s.bursts.push_back(b);
  }
  // ~1 s here; the former quadratic timeline needed > 10 minutes, which ctest's TIMEOUT
  // (tests/CMakeLists.txt) turns into a failure.
  const SimulationResult r = simulate(s);
  EXPECT_GT(r.truth.axes[0].segments.size(), 150'000u);
  EXPECT_TRUE(all_finite(r));
}
