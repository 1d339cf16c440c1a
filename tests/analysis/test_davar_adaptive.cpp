// PID-DAVAR's window law and fluctuation indices (davar_adaptive.hpp, docs/pid-davar.md):
// the running indices against the direct two-pass computation (also on 10^7 samples with
// an offset of 10^6 noise levels), the kurtosis of Gaussian noise, the invariance of the
// noise ratio, the law replayed from its own trace, the bounds and parity of every window
// for random gains on adversarial signals, the response to a noise burst, the placement
// at the ends and the option errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <boost/random/uniform_real_distribution.hpp>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "analysis/noise_support.hpp"
#include "gyronoise/analysis/davar_adaptive.hpp"
#include "gyronoise/core/error.hpp"

namespace ga = gyronoise::analysis;
namespace gt = gyronoise::test;

namespace {

constexpr double kTau0 = 0.01;  // 100 Hz, the seed's rate
constexpr std::array<ga::FluctuationIndex, 3> kAllIndices{
    ga::FluctuationIndex::paper, ga::FluctuationIndex::kurtosis, ga::FluctuationIndex::noise_ratio};

/// Unit white noise with its level multiplied by `gain` over samples [from, to).
std::vector<double> white_with_burst(long n, long from, long to, double gain, std::uint64_t seed) {
  gt::Rng rng(seed);
  std::vector<double> y = gt::white(n, rng);
  for (long i = from; i < to; ++i) y[static_cast<std::size_t>(i)] *= gain;
  return y;
}

std::span<const double> samples_of(const std::vector<double>& y, const ga::DavarWindow& w) {
  return std::span<const double>(y).subspan(static_cast<std::size_t>(w.start),
                                            static_cast<std::size_t>(w.length));
}

/// Largest relative difference between the running indices and the direct computation on
/// every `stride`-th window of the trace.
double worst_relative_error(const std::vector<double>& y, const ga::AdaptiveTrace& trace,
                            std::size_t stride) {
  double worst = 0.0;
  for (std::size_t k = 0; k < trace.index.size(); k += stride) {
    const double direct = ga::fluctuation_index(trace.options.index,
                                                samples_of(y, trace.index_windows[k]), trace.baseline);
    // noise_ratio is a logarithm near 0: its absolute error is the ratio's relative error.
    const double scale = trace.options.index == ga::FluctuationIndex::noise_ratio
                             ? 1.0
                             : std::max(std::fabs(direct), 1e-300);
    worst = std::max(worst, std::fabs(trace.index[k] - direct) / scale);
  }
  return worst;
}

ga::AdaptiveWindowOptions with_index(ga::FluctuationIndex i) {
  ga::AdaptiveWindowOptions o;
  o.index = i;
  return o;
}

/// The InputError key thrown by f, or "" when nothing is thrown.
template <class F>
std::string error_key(F f) {
  try {
    f();
  } catch (const gyronoise::InputError& e) {
    EXPECT_FALSE(e.context().value.empty()) << e.what();
    return e.context().key;
  }
  return "";
}

}  // namespace

// ---- indices --------------------------------------------------------------------------

// The running sums are compensated and recentred on a drifting mean (window_moments.hpp):
// their error stays near eps times the conditioning (about (1 + 4^2)^2 for the kurtosis),
// so 1e-11 leaves two orders of magnitude to the 1e-9 the design promises.
TEST(DavarAdaptiveIndex, RunningEqualsDirectOnBurstRecord) {
  const auto y = white_with_burst(60'000, 25'000, 35'000, 3.0, 101);
  for (const auto i : kAllIndices) {
    const auto trace = ga::adaptive_windows(y, kTau0, with_index(i));
    ASSERT_GT(trace.index.size(), 5000u);
    EXPECT_LT(worst_relative_error(y, trace, 1), 1e-11) << ga::name(i);
  }
}

// 10^7 samples (a day at about 100 Hz) on a bias of 10^6 noise levels and a drift of 10^3
// over the record: the sums survive 10^6 steps of adding and subtracting, and the
// recentring keeps the large mean out of the central moments.
TEST(DavarAdaptiveIndex, RunningEqualsDirectOnLongOffsetRecord) {
  constexpr long n = 10'000'000;
  gt::Rng rng(202);
  std::vector<double> y = gt::white(n, rng);
  for (long i = 0; i < n; ++i) y[static_cast<std::size_t>(i)] += 1e6 + 1e-4 * static_cast<double>(i);
  for (const auto i : kAllIndices) {
    ga::AdaptiveWindowOptions o = with_index(i);
    o.step = 100;
    const auto trace = ga::adaptive_windows(y, kTau0, o);
    ASSERT_GT(trace.index.size(), 90'000u);
    EXPECT_LT(worst_relative_error(y, trace, 97), 1e-11) << ga::name(i);
  }
}

// The sample kurtosis of n Gaussian samples has standard error sqrt(24 / n); with a fixed
// seed, 3 standard errors (a 0.3 % band edge for a fresh seed) is a bound that can fail.
TEST(DavarAdaptiveIndex, KurtosisOfGaussianNoiseIsThree) {
  gt::Rng rng(303);
  for (const long n : {2'001L, 30'001L, 1'000'001L}) {
    const auto y = gt::white(n, rng);
    const double k = ga::fluctuation_index(ga::FluctuationIndex::kurtosis, y);
    EXPECT_NEAR(k, 3.0, 3.0 * std::sqrt(24.0 / static_cast<double>(n))) << n;
  }
}

// A sinusoid over whole periods has kurtosis exactly 3/2: vibration LOWERS the kurtosis,
// which is why the law is driven by |kurtosis - 3| (docs/pid-davar.md, "Kurtosis").
TEST(DavarAdaptiveIndex, SinusoidKurtosisIsOneAndAHalf) {
  std::vector<double> y(4000);
  for (std::size_t i = 0; i < y.size(); ++i)
    y[i] = 5.0 + 2.0 * std::sin(2.0 * std::numbers::pi * 0.35 * static_cast<double>(i) + 0.3);
  EXPECT_NEAR(ga::fluctuation_index(ga::FluctuationIndex::kurtosis, y), 1.5, 1e-12);
}

// ln(AVAR / baseline) takes a^2 out of both and the differences take out b: the indices
// agree to rounding (the affine map itself rounds each sample by eps |b|, about 1e-15 of
// the noise here) and the law, fed the same indices, chooses the same windows.
TEST(DavarAdaptiveIndex, NoiseRatioInvariantToBiasAndScale) {
  const auto y = white_with_burst(30'000, 12'000, 15'000, 3.0, 404);
  std::vector<double> z(y.size());
  for (std::size_t i = 0; i < y.size(); ++i) z[i] = -3.7 * y[i] + 25.0;
  const auto a = ga::adaptive_windows(y, kTau0, with_index(ga::FluctuationIndex::noise_ratio));
  const auto b = ga::adaptive_windows(z, kTau0, with_index(ga::FluctuationIndex::noise_ratio));
  ASSERT_EQ(a.index.size(), b.index.size());
  for (std::size_t k = 0; k < a.index.size(); ++k) ASSERT_NEAR(a.index[k], b.index[k], 1e-12) << k;
  EXPECT_EQ(a.windows, b.windows);
  // The printed Eq. 26 is not invariant: the same map moves it by far more than rounding.
  const auto w = samples_of(y, a.index_windows[0]);
  const auto wz = samples_of(z, a.index_windows[0]);
  EXPECT_GT(std::fabs(ga::fluctuation_index(ga::FluctuationIndex::paper, w) -
                      ga::fluctuation_index(ga::FluctuationIndex::paper, wz)),
            1.0);
}

// ---- the law --------------------------------------------------------------------------

// Replays Eq. 25 from the trace's own indices, written out independently: e(k), the
// increment with e(-1) = e(-2) = 0, the clamped state, the nearest odd length; and the
// order of operations (the index on L_{k-1}, the DAVAR window of L_k).
TEST(DavarAdaptiveLaw, ReplaysEquation25) {
  const auto y = white_with_burst(40'000, 15'000, 20'000, 3.0, 505);
  for (const auto i : kAllIndices) {
    ga::AdaptiveWindowOptions o = with_index(i);
    o.gains = ga::PidGains{.kp = 150.0, .ki = 30.0, .kd = 40.0};
    o.set_point = i == ga::FluctuationIndex::paper ? 0.9 : 0.1;
    const auto trace = ga::adaptive_windows(y, kTau0, o);
    const auto& r = trace.options;
    double u = static_cast<double>(*r.initial_length), e1 = 0.0, e2 = 0.0;
    long previous = *r.initial_length;
    for (std::size_t k = 0; k < trace.index.size(); ++k) {
      const long centre = trace.windows[k].centre;
      const long fits = 2 * (39'999 - centre) + 1;  // the longest window centred there (end)
      ASSERT_EQ(trace.index_windows[k].length, std::min(previous, fits)) << k;
      const double x = trace.index[k];
      const double e = i == ga::FluctuationIndex::kurtosis ? std::fabs(x - 3.0) - 0.1
                                                           : x - *r.set_point;
      const double du = 150.0 * (e - e1) + 30.0 * e + 40.0 * (e - 2.0 * e1 + e2);
      e2 = e1;
      e1 = e;
      u = std::min(std::max(u - du, static_cast<double>(*r.min_length)),
                   static_cast<double>(*r.max_length));
      const long expected = 2 * std::lround(std::floor((u - 1.0) / 2.0 + 0.5)) + 1;
      ASSERT_EQ(trace.windows[k].length, std::min(expected, fits)) << ga::name(i) << " step " << k;
      previous = expected;
    }
  }
}

// Every window odd, within its bounds and within the record, for gains drawn over twelve
// decades with either sign (up to 1e300: increments that overflow) on signals built to
// provoke the law: steps of level, a sinusoid, spikes, a constant-free ramp, bursts.
TEST(DavarAdaptiveLaw, WindowOddAndWithinBoundsForAnyGains) {
  gt::Rng rng(606);
  boost::random::uniform_real_distribution<double> unit(0.0, 1.0);
  const long n = 12'000;
  std::vector<std::vector<double>> signals;
  signals.push_back(white_with_burst(n, 3000, 6000, 20.0, 1));
  {
    auto y = white_with_burst(n, 0, 0, 1.0, 2);
    for (long i = n / 2; i < n; ++i) y[static_cast<std::size_t>(i)] += 500.0;  // a step of level
    signals.push_back(y);
  }
  {
    auto y = white_with_burst(n, 0, n, 0.1, 3);
    for (long i = 2000; i < 9000; ++i)
      y[static_cast<std::size_t>(i)] += 50.0 * std::sin(0.7 * static_cast<double>(i));
    signals.push_back(y);
  }
  {
    auto y = white_with_burst(n, 0, 0, 1.0, 4);
    for (long i = 0; i < n; i += 997) y[static_cast<std::size_t>(i)] += 1e4;  // spikes
    signals.push_back(y);
  }
  {
    auto y = white_with_burst(n, 0, n, 1e-3, 5);
    for (long i = 0; i < n; ++i) y[static_cast<std::size_t>(i)] += 1e3 * static_cast<double>(i);
    signals.push_back(y);
  }
  for (int trial = 0; trial < 60; ++trial) {
    const auto& y = signals[static_cast<std::size_t>(trial) % signals.size()];
    auto gain = [&] {
      const double magnitude = trial % 10 == 9 ? 1e300 : std::pow(10.0, -6.0 + 12.0 * unit(rng));
      return unit(rng) < 0.5 ? -magnitude : magnitude;
    };
    ga::AdaptiveWindowOptions o = with_index(kAllIndices[static_cast<std::size_t>(trial) % 3]);
    o.gains = ga::PidGains{.kp = gain(), .ki = gain(), .kd = gain()};
    const long lo = 2 * static_cast<long>(1 + 400 * unit(rng)) + 1;
    const long hi = lo + 2 * static_cast<long>(2000 * unit(rng));
    o.min_length = lo;
    o.max_length = hi;
    o.initial_length = lo + 2 * static_cast<long>(static_cast<double>((hi - lo) / 2) * unit(rng));
    o.step = 1 + static_cast<long>(50 * unit(rng));
    o.placement = trial % 2 == 0 ? ga::WindowPlacement::inside : ga::WindowPlacement::shifted;
    const auto trace = ga::adaptive_windows(y, kTau0, o);
    ASSERT_FALSE(trace.windows.empty());
    for (std::size_t k = 0; k < trace.windows.size(); ++k) {
      for (const auto& w : {trace.windows[k], trace.index_windows[k]}) {
        ASSERT_EQ(w.length % 2, 1) << trial << " " << k;
        ASSERT_GE(w.length, lo) << trial << " " << k;
        ASSERT_LE(w.length, hi) << trial << " " << k;
        ASSERT_GE(w.start, 0);
        ASSERT_LE(w.start + w.length, n);
      }
      ASSERT_TRUE(std::isfinite(trace.index[k]));
    }
  }
}

// A burst tripling the noise level over 50..70 s of a 140 s white-noise record, under the
// default law of each index. Before the burst (30 s: the 30 s window ends at 45 s) the
// window is at its longest; noise_ratio holds it short inside the burst (60 s), kurtosis
// at the burst's edge (45 s: a window straddling two noise levels is a scale mixture,
// kurtosis up to 8 here; inside the burst it is Gaussian again); well after it (120 s) the
// window is long again. The margins are wide: 500 samples against swings of 2000 and
// increments of a few samples per step in the hand-chosen defaults (pid_defaults.hpp).
TEST(DavarAdaptiveLaw, ShortensAtBurstAndLengthensAfter) {
  const auto record = white_with_burst(14'000, 5'000, 7'000, 3.0, 707);
  struct Case {
    ga::FluctuationIndex index;
    double during_s;
  };
  for (const Case c : {Case{ga::FluctuationIndex::noise_ratio, 60.0},
                       Case{ga::FluctuationIndex::kurtosis, 45.0}}) {
    const auto trace = ga::adaptive_windows(record, kTau0, with_index(c.index));
    auto length_at = [&](double t) {
      const long centre = std::lround(t / kTau0);
      for (const auto& w : trace.windows)
        if (w.centre >= centre) return w.length;
      return trace.windows.back().length;
    };
    const long before = length_at(30.0), during = length_at(c.during_s), after = length_at(120.0);
    SCOPED_TRACE(std::string(ga::name(c.index)) + ": before " + std::to_string(before) +
                 ", during " + std::to_string(during) + ", after " + std::to_string(after));
    EXPECT_EQ(before, *trace.options.max_length);
    EXPECT_LT(during, before - 500);
    EXPECT_GT(after, during + 500);
  }
}

// A shaker's vibration: a sinusoid of three noise levels at 40 Hz (the seed's 60 Hz aliased
// at 100 Hz) over 50..80 s. It LOWERS the kurtosis (about 2.0 here, from 3: the sinusoid
// alone has 1.5), so the paper's reading "larger kurtosis, shorter window" would lengthen
// the window through the vibration; the departure |kurtosis - 3| shortens it, as does the
// noise ratio (the sinusoid adds A^2 (1 - cos(0.8 pi)) / 2 to AVAR(tau0)).
TEST(DavarAdaptiveLaw, VibrationShortensTheWindow) {
  auto y = white_with_burst(14'000, 0, 0, 1.0, 717);
  for (long i = 5'000; i < 8'000; ++i)
    y[static_cast<std::size_t>(i)] += 3.0 * std::sin(2.0 * std::numbers::pi * 0.4 * static_cast<double>(i));
  for (const auto i : {ga::FluctuationIndex::kurtosis, ga::FluctuationIndex::noise_ratio}) {
    const auto trace = ga::adaptive_windows(y, kTau0, with_index(i));
    long shortest = trace.windows.front().length;
    double lowest_kurtosis = 3.0;
    for (std::size_t k = 0; k < trace.windows.size(); ++k) {
      const auto& w = trace.windows[k];
      if (w.centre < 5'500 || w.centre > 7'500) continue;  // the vibration's middle
      shortest = std::min(shortest, w.length);
      lowest_kurtosis = std::min(lowest_kurtosis, trace.index[k]);
    }
    EXPECT_EQ(trace.windows.front().length, *trace.options.max_length) << ga::name(i);
    EXPECT_EQ(shortest, *trace.options.min_length) << ga::name(i);
    if (i == ga::FluctuationIndex::kurtosis) {
      EXPECT_LT(lowest_kurtosis, 2.5);
    }
  }
}

// ---- placement ------------------------------------------------------------------------

TEST(DavarAdaptivePlacement, InsideStartsAtHalfL0AndClampsAtTheEnd) {
  const long n = 20'000;
  const auto y = white_with_burst(n, 0, 0, 1.0, 808);
  ga::AdaptiveWindowOptions o;
  o.gains = ga::PidGains{.kp = 0.0, .ki = 0.0, .kd = 0.0};  // a fixed window of L0
  o.min_length = 1001;
  o.initial_length = o.max_length = 3001;
  o.step = 7;
  const auto trace = ga::adaptive_windows(y, kTau0, o);
  EXPECT_EQ(trace.windows.front().centre, 1500);
  const long last = trace.windows.back().centre;
  EXPECT_LE(last + 500, n - 1);  // a shortest window still fits the last time
  EXPECT_GT(last + 7 + 500, n - 1);  // and the next time would not
  for (const auto& w : trace.windows) {
    EXPECT_EQ(w.start, w.centre - (w.length - 1) / 2);  // centred
    EXPECT_LE(w.start + w.length, n);
    EXPECT_EQ(w.length, std::min<long>(3001, 2 * (n - 1 - w.centre) + 1));
  }
}

TEST(DavarAdaptivePlacement, ShiftedCoversTheRecordWithWindowsMovedInwards) {
  const long n = 20'000;
  const auto y = white_with_burst(n, 0, 0, 1.0, 909);
  ga::AdaptiveWindowOptions o;
  o.gains = ga::PidGains{};
  o.initial_length = o.max_length = 3001;
  o.min_length = 1001;
  o.step = 10;
  o.placement = ga::WindowPlacement::shifted;
  const auto trace = ga::adaptive_windows(y, kTau0, o);
  EXPECT_EQ(trace.windows.front().centre, 0);
  EXPECT_EQ(trace.windows.back().centre, 19'990);
  for (const auto& w : trace.windows) {
    EXPECT_EQ(w.length, 3001);
    EXPECT_EQ(w.start, std::clamp(w.centre - 1500, 0L, n - 3001));
  }
}

// ---- defaults and option errors -------------------------------------------------------

TEST(DavarAdaptiveOptions, DefaultsScaleWithTheRate) {
  const auto at100 = ga::resolved({}, 60'000, 0.01);
  EXPECT_EQ(*at100.min_length, 1001);
  EXPECT_EQ(*at100.max_length, 3001);
  EXPECT_EQ(*at100.initial_length, 3001);
  EXPECT_EQ(*at100.step, 10);
  const auto at200 = ga::resolved({}, 60'000, 0.005);
  EXPECT_EQ(*at200.min_length, 2001);
  EXPECT_EQ(*at200.max_length, 6001);
  EXPECT_EQ(*at200.step, 20);
  ga::AdaptiveWindowOptions given;
  given.initial_length = 5001;  // beyond the default bound: the bound widens
  EXPECT_EQ(*ga::resolved(given, 60'000, 0.01).max_length, 5001);
  const auto short_record = ga::resolved({}, 2'000, 0.01);  // bounds cut to the record
  EXPECT_EQ(*short_record.max_length, 1999);
  EXPECT_EQ(*short_record.min_length, 1001);
}

TEST(DavarAdaptiveOptions, ErrorsNameTheOption) {
  auto check = [](ga::AdaptiveWindowOptions o) { o.validate(); };
  ga::AdaptiveWindowOptions o;
  o.gains = ga::PidGains{.kp = 1.0, .ki = std::nan(""), .kd = 0.0};
  EXPECT_EQ(error_key([&] { check(o); }), "gains");
  o = {};
  o.gains = ga::PidGains{.kp = INFINITY};
  EXPECT_EQ(error_key([&] { check(o); }), "gains");
  o = {};
  o.set_point = -INFINITY;
  EXPECT_EQ(error_key([&] { check(o); }), "set_point");
  o = {};
  o.min_length = 1000;
  EXPECT_EQ(error_key([&] { check(o); }), "window_bounds");
  o = {};
  o.max_length = 1;
  EXPECT_EQ(error_key([&] { check(o); }), "window_bounds");
  o = {};
  o.min_length = 3001;
  o.max_length = 1001;
  EXPECT_EQ(error_key([&] { check(o); }), "window_bounds");
  o = {};
  o.min_length = 1001;
  o.max_length = 3001;
  o.initial_length = 4001;
  EXPECT_EQ(error_key([&] { check(o); }), "initial_length");
  o.initial_length = 2000;
  EXPECT_EQ(error_key([&] { check(o); }), "initial_length");
  o = {};
  o.step = 0;
  EXPECT_EQ(error_key([&] { check(o); }), "step");
  o = {};
  EXPECT_EQ(error_key([&] { check(o); }), "");
  // A step longer than the record: one analysis time, no overflow.
  ga::AdaptiveWindowOptions huge_step;
  huge_step.step = std::numeric_limits<long>::max();
  EXPECT_EQ(ga::adaptive_windows(white_with_burst(5'000, 0, 0, 1.0, 1), kTau0, huge_step).windows.size(), 1u);
  EXPECT_EQ(error_key([] { (void)ga::parse_fluctuation_index("variance"); }), "index");
  EXPECT_EQ(ga::parse_fluctuation_index(" Noise_Ratio "), ga::FluctuationIndex::noise_ratio);
  for (const auto i : kAllIndices) EXPECT_EQ(ga::parse_fluctuation_index(ga::name(i)), i);
}

// The gains' text (the one home of `davar --pid` and Python's pid string): three finite
// decimal numbers; each error names the caller's key and the part of the text at fault.
TEST(DavarAdaptiveGains, TextIsThreeFiniteNumbers) {
  const gyronoise::ErrorContext where{.key = "--pid"};
  const ga::PidGains g = ga::parse_pid_gains(" 20, 4e2 ,-0.5", where);
  EXPECT_EQ(g.kp, 20.0);
  EXPECT_EQ(g.ki, 400.0);
  EXPECT_EQ(g.kd, -0.5);
  struct Case {
    const char* text;
    const char* value;  // what the error quotes
    const char* rule;
  };
  for (const Case& c : {Case{"1,2", "1,2", "give three gains"}, Case{"1,2,3,4", "1,2,3,4", "give three gains"},
                        Case{"1,x,2", "x", "not a number"}, Case{"1,2,3s", "3s", "not a number"},
                        Case{"+1,2,3", "+1", "not a number"}, Case{"1,nan,2", "nan", "not a finite number"},
                        Case{"1,2,-inf", "-inf", "not a finite number"}, Case{"1,2,1e999", "1e999", "not a finite number"},
                        Case{"1,,2", "1,,2", "empty"}}) {
    try {
      (void)ga::parse_pid_gains(c.text, where);
      ADD_FAILURE() << c.text << " was accepted";
    } catch (const gyronoise::InputError& e) {
      EXPECT_EQ(e.context().key, "--pid") << c.text;
      EXPECT_EQ(e.context().value, c.value) << c.text;
      EXPECT_NE(e.rule().find(c.rule), std::string::npos) << c.text << ": " << e.rule();
    }
  }
  EXPECT_EQ(ga::parse_pid_gain("-2.5e-3", {.key = "pid"}), -2.5e-3);
  EXPECT_THROW((void)ga::parse_pid_gain("", {.key = "pid"}), gyronoise::InputError);
  EXPECT_NO_THROW(ga::check_pid_gain(-1e300, {.key = "pid"}));
  EXPECT_EQ(error_key([] { ga::check_pid_gain(std::nan(""), {.key = "pid"}); }), "pid");
  EXPECT_EQ(error_key([] { ga::check_pid_gain(INFINITY, {.key = "pid"}); }), "pid");
}

// The law in words (the outputs' "rule", one text for the CLI and Python).
TEST(DavarAdaptiveGains, TheLawInWords) {
  ga::AdaptiveWindowOptions o;
  o.index = ga::FluctuationIndex::kurtosis;
  o.gains = ga::PidGains{.kp = 20.0, .ki = 400.0, .kd = 0.5};
  o.set_point = 0.3;
  o.initial_length = 2001;
  o.min_length = 1001;
  o.max_length = 3001;
  EXPECT_EQ(ga::describe_law(o),
            "adaptive (PID-DAVAR, index kurtosis, gains 20, 400, 0.5, set-point 0.3, L0 2001, bounds 1001 .. 3001 "
            "samples)");
}

TEST(DavarAdaptiveOptions, RecordErrors) {
  const auto y = white_with_burst(2'000, 0, 0, 1.0, 1010);
  ga::AdaptiveWindowOptions o;
  o.initial_length = 2001;
  EXPECT_EQ(error_key([&] { (void)ga::adaptive_windows(y, kTau0, o); }), "initial_length");
  o = {};
  o.max_length = 2001;
  EXPECT_EQ(error_key([&] { (void)ga::adaptive_windows(y, kTau0, o); }), "window_bounds");
  EXPECT_EQ(error_key([&] { (void)ga::adaptive_windows(y, 0.0, {}); }), "tau0");
  // A constant stretch: kurtosis and noise_ratio are undefined there, paper is not.
  std::vector<double> flat(20'000, 7.25);
  for (std::size_t i = 0; i < 4'000; ++i) flat[i] += y[i % y.size()];
  EXPECT_EQ(error_key([&] {
              (void)ga::adaptive_windows(flat, kTau0, with_index(ga::FluctuationIndex::kurtosis));
            }),
            "samples");
  EXPECT_EQ(error_key([&] {
              (void)ga::adaptive_windows(flat, kTau0, with_index(ga::FluctuationIndex::noise_ratio));
            }),
            "samples");  // most blocks constant: no baseline
  EXPECT_EQ(error_key([&] {
              (void)ga::adaptive_windows(flat, kTau0, with_index(ga::FluctuationIndex::paper));
            }),
            "");
  // Non-finite samples, and samples whose powers overflow: refused, never a NaN index.
  auto bad = white_with_burst(20'000, 0, 0, 1.0, 1111);
  bad[12'345] = std::nan("");
  for (const auto i : kAllIndices)
    EXPECT_EQ(error_key([&] { (void)ga::adaptive_windows(bad, kTau0, with_index(i)); }), "samples");
  auto huge = white_with_burst(20'000, 0, 20'000, 1e100, 1112);
  EXPECT_EQ(error_key([&] {
              (void)ga::adaptive_windows(huge, kTau0, with_index(ga::FluctuationIndex::kurtosis));
            }),
            "samples");
  EXPECT_EQ(error_key([&] { (void)ga::fluctuation_index(ga::FluctuationIndex::kurtosis, huge); }),
            "samples");
  EXPECT_EQ(error_key([&] {
              (void)ga::fluctuation_index(ga::FluctuationIndex::noise_ratio, huge, 0.0);
            }),
            "baseline");
  // Scale-free: the noise ratio of the same huge record is fine (its squares fit).
  EXPECT_NO_THROW((void)ga::adaptive_windows(huge, kTau0, {}));
}
