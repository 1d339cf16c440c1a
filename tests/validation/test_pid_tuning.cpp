// The PID tuning's objective, truth and search (docs/pid-tuning.md).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <vector>

#include "gyronoise/core/error.hpp"
#include "gyronoise/core/units.hpp"
#include "gyronoise/io/scenario_yaml.hpp"
#include "gyronoise/simulator/simulate.hpp"
#include "gyronoise/validation/pid_tuning.hpp"

using namespace gyronoise;
using namespace gyronoise::validation;
using analysis::DavarWindow;

namespace {

/// Windows of `length` samples every `step` samples whose analysis time lags their
/// centre by `lag` samples (lag 0: centred).
std::vector<DavarWindow> lagging_windows(long n, long length, long step, long lag) {
  std::vector<DavarWindow> w;
  for (long start = 0; start + length <= n; start += step) {
    const long centre = start + (length - 1) / 2 + lag;
    if (centre < n) w.push_back({centre, start, length});
  }
  return w;
}

/// y = +-a alternately: every (y[j+1] - y[j])^2 / 2 is exactly 2 a^2, the truth set to
/// it; `a` jumps from a1 to a2 at sample n0. A window inside one regime has no error.
TuningRecord two_regime_record(long n, long n0, double a1, double a2) {
  std::vector<double> y(static_cast<std::size_t>(n)), truth(y.size());
  for (long j = 0; j < n; ++j) {
    const double a = j < n0 ? a1 : a2;
    y[static_cast<std::size_t>(j)] = (j % 2 == 0 ? a : -a);
    truth[static_cast<std::size_t>(j)] = 2.0 * a * a;
  }
  return make_tuning_record("two regimes", 0, 0.01, y, {1}, {truth});
}

simulator::Scenario white_noise_scenario(double n_deg_sqrt_h) {
  simulator::Scenario s;
  s.name = "white";
  s.sample_rate_hz = 100.0;
  s.duration_s = 600.0;
  s.axes[0].coefficients.N = units::arw_from_deg_per_sqrt_h(n_deg_sqrt_h);
  return s;
}

}  // namespace

TEST(PidTuningObjective, ZeroInsideARegimeAndGrowsWithWindowLengthAndLag) {
  const TuningRecord r = two_regime_record(20000, 10000, 1.0, 3.0);
  // Windows wholly inside one regime: the estimate equals the truth up to rounding.
  std::vector<DavarWindow> inside;
  for (long c = 200; c < 9700; c += 37) inside.push_back({c, c - 50, 101});
  for (long c = 10300; c < 19700; c += 37) inside.push_back({c, c - 50, 101});
  EXPECT_LT(score_windows(r, inside).mean(), 1e-25);
  // Every sample an analysis time: the longer the window, the longer it straddles the
  // edge (the error there is up to ln 9 squared), so the objective grows with L.
  double previous = 0.0;
  for (long length : {11L, 51L, 201L, 801L}) {
    const double value = score_windows(r, lagging_windows(20000, length, 1, 0)).mean();
    EXPECT_GT(value, previous * 1.5) << length;
    previous = value;
  }
  // A window that lags its analysis time by more than its half length is wholly in the
  // old regime for lag - 50 samples after the edge (error ln 9): the objective grows
  // with the lag. (A lag below the half length only moves the mixed windows in time.)
  previous = score_windows(r, lagging_windows(20000, 101, 1, 0)).mean();
  for (long lag : {100L, 300L, 1000L}) {
    const double value = score_windows(r, lagging_windows(20000, 101, 1, lag)).mean();
    EXPECT_GT(value, previous * 1.5) << lag;
    previous = value;
  }
}

// White rate noise, non-overlapping windows of L samples: the L - 1 first differences
// d have lag-1 correlation -1/2, so their squares have lag-1 correlation 1/4 and the
// window's AVAR has relative variance (2 / (L - 1)) (1 + 2/4) = 3 / (L - 1); the squared
// log error then averages 3 / (L - 1) (to O(1/L^2)). 20 records x 59 windows: e^2 is
// about (3/(L-1)) chi2_1, relative standard error of the mean sqrt(2 / 1180) = 4.1 %;
// the 15 % tolerance is 3.6 standard errors.
TEST(PidTuningObjective, WhiteNoiseMatchesTheStatisticalErrorOfTheWindow) {
  const std::vector<simulator::Scenario> scenarios{white_noise_scenario(1.72)};
  const std::vector<TuningRecord> records = simulate_training_set(scenarios, {.trials = 20, .seed = 7, .threads = 2, .max_factor = 1});
  ASSERT_EQ(records.size(), 20u);
  const double n_si = scenarios[0].axes[0].coefficients.N;
  EXPECT_NEAR(records[0].truth_avar[0][123], n_si * n_si / 0.01, 1e-12 * n_si * n_si / 0.01);
  constexpr long kLength = 1001;
  const WindowLaw fixed = [](std::span<const double> y, double) {
    return lagging_windows(static_cast<long>(y.size()), kLength, kLength, 0);
  };
  const double value = tuning_objective(records, fixed, 1);
  EXPECT_NEAR(value, 3.0 / (kLength - 1), 0.15 * 3.0 / (kLength - 1));
}

// The prefix sums give each window's overlapping AVAR at m tau0 (NIST SP 1065 eq. 5.4
// over the window's phase) to 1e-11 relative, also on samples with a large bias (the
// mean is removed before summing): checked against a direct sum in long double.
TEST(PidTuningObjective, WindowAvarEqualsADirectComputation) {
  simulator::Scenario s = white_noise_scenario(1.72);
  s.axes[0].bias = 1000.0;  // rad/s, about 1e5 times the white noise per sample
  s.duration_s = 200.0;
  const std::vector<simulator::Scenario> scenarios{s};
  const TuningRecord r = simulate_training_set(scenarios, {.trials = 1, .seed = 3, .max_factor = 16})[0];
  ASSERT_EQ(r.factors, (std::vector<long>{1, 2, 4, 8, 16}));
  for (const DavarWindow w : {DavarWindow{600, 100, 1001}, DavarWindow{15000, 14000, 2001}, DavarWindow{19950, 19901, 99}}) {
    for (std::size_t f = 0; f < r.factors.size(); ++f) {
      const long m = r.factors[f];
      long double sum = 0.0L;
      for (long j = w.start; j + 2 * m <= w.start + w.length; ++j) {
        long double d = 0.0L;
        for (long i = j; i < j + m; ++i) d += static_cast<long double>(r.samples[static_cast<std::size_t>(i + m)]) - r.samples[static_cast<std::size_t>(i)];
        sum += d * d / (2.0L * m * m);
      }
      const auto direct = static_cast<double>(sum / static_cast<long double>(w.length - 2 * m + 1));
      const auto first = static_cast<std::size_t>(w.start), end = static_cast<std::size_t>(w.start + w.length - 2 * m + 1);
      const double fast = (r.avar_prefix[f][end] - r.avar_prefix[f][first]) / static_cast<double>(end - first);
      EXPECT_NEAR(fast, direct, 1e-11 * direct) << m << " at " << w.start;
    }
  }
}

TEST(PidTuningTruth, FollowsABurstAndItsRamp) {
  simulator::Scenario s = white_noise_scenario(1.72);
  simulator::VibrationBurst b;
  b.start_s = 100.0;
  b.duration_s = 50.0;
  b.ramp_s = 2.0;
  b.vibration = {60.0, units::to_si(1.0, units::find_unit("deg/s")), 0.0};
  b.noise.terms[static_cast<std::size_t>(NoiseTerm::N)] = {simulator::Change::Mode::factor, 2.0};
  s.bursts.push_back(b);
  const simulator::Truth truth = simulator::make_truth(s);
  const std::vector<double> avar = truth_avar_at(truth.axes[0], 100.0, s.sample_count(), 1);
  const double n0 = s.axes[0].coefficients.N, a = b.vibration.amplitude, tau0 = 0.01;
  const double sine = std::sin(std::numbers::pi * 60.0 * tau0);
  auto expected = [&](double n_factor, double a_factor) {
    return std::pow(n_factor * n0, 2) / tau0 + std::pow(a_factor * a * sine, 2);
  };
  EXPECT_NEAR(avar[5000], expected(1.0, 0.0), 1e-12 * avar[5000]);     // 50 s: before
  EXPECT_NEAR(avar[10100], expected(1.5, 0.5), 1e-12 * avar[10100]);   // 101 s: half way up the ramp
  EXPECT_NEAR(avar[12000], expected(2.0, 1.0), 1e-12 * avar[12000]);   // 120 s: in the burst
  EXPECT_NEAR(avar[14850], expected(1.75, 0.75), 1e-12 * avar[14850]); // 148.5 s: a quarter down
  EXPECT_NEAR(avar[20000], expected(1.0, 0.0), 1e-12 * avar[20000]);   // 200 s: after
}

namespace {
/// A toy window law of one parameter: window length L = 2 round(h) + 1 everywhere.
WindowLaw toy_law(double half) {
  return [half](std::span<const double> y, double) {
    const long length = 2 * std::lround(half) + 1;
    return lagging_windows(static_cast<long>(y.size()), length, 7, 0);
  };
}
}  // namespace

TEST(PidTuningSearch, DeterministicForAnyThreadCountAndFindsTheMinimum) {
  // A quadratic in log10 of two parameters, minimum at (3, 0.02).
  auto bowl = [](std::span<const double> v) {
    return std::pow(std::log10(v[0] / 3.0), 2) + 2.0 * std::pow(std::log10(v[1] / 0.02), 2);
  };
  const std::vector<SearchParameter> space{{"a", 0.01, 100.0, 1.0, true}, {"b", 1e-4, 1.0, 0.5, true}};
  const SearchResult first = minimise_bounded(bowl, space, 120);
  const SearchResult second = minimise_bounded(bowl, space, 120);
  EXPECT_EQ(first.values, second.values);
  EXPECT_EQ(first.objective, second.objective);
  EXPECT_LE(first.evaluations, 120);
  EXPECT_NEAR(std::log10(first.values[0] / 3.0), 0.0, 1e-3);
  EXPECT_NEAR(std::log10(first.values[1] / 0.02), 0.0, 1e-3);

  // The objective over records on 1 and 2 threads: the same search, bit for bit.
  simulator::Scenario s = white_noise_scenario(1.72);
  s.duration_s = 120.0;
  s.steps.push_back({60.0, 0.0, {}, {}});
  s.steps[0].change.terms[static_cast<std::size_t>(NoiseTerm::N)] = {simulator::Change::Mode::factor, 3.0};
  const std::vector<simulator::Scenario> scenarios{s};
  const std::vector<TuningRecord> records = simulate_training_set(scenarios, {.trials = 3, .seed = 11, .max_factor = 4});
  const std::vector<SearchParameter> half{{"half", 6.0, 2000.0, 100.0, true}};
  SearchResult by_threads[2];
  for (int threads : {1, 2})
    by_threads[threads - 1] = minimise_bounded(
        [&](std::span<const double> v) { return tuning_objective(records, toy_law(v[0]), threads); }, half, 40);
  EXPECT_EQ(by_threads[0].values, by_threads[1].values);
  EXPECT_EQ(by_threads[0].objective, by_threads[1].objective);
  // Not at a bound: the step's lag and the window's noise balance inside.
  EXPECT_GT(by_threads[0].values[0], 8.0);
  EXPECT_LT(by_threads[0].values[0], 1500.0);
  EXPECT_LE(by_threads[0].objective, tuning_objective(records, toy_law(100.0), 1));
}

TEST(PidTuningSearch, RefusesBadInput) {
  auto flat = [](std::span<const double>) { return 0.0; };
  const std::vector<SearchParameter> reversed{{"a", 2.0, 1.0, 1.5, true}};
  EXPECT_THROW(minimise_bounded(flat, reversed, 50), InputError);
  const std::vector<SearchParameter> nonpositive{{"a", 0.0, 1.0, 0.5, true}};
  EXPECT_THROW(minimise_bounded(flat, nonpositive, 50), InputError);
  const std::vector<SearchParameter> outside{{"a", 1.0, 2.0, 3.0, false}};
  EXPECT_THROW(minimise_bounded(flat, outside, 50), InputError);
  const std::vector<SearchParameter> fine{{"a", 1.0, 2.0, 1.5, false}};
  EXPECT_THROW(minimise_bounded(flat, fine, 3), InputError);
  EXPECT_THROW(make_tuning_record("r", 0, 0.01, {1.0, 2.0, 3.0}, {1}, {{1.0, 1.0}}), InputError);
  EXPECT_THROW(make_tuning_record("r", 0, 0.01, {1.0, 2.0, 3.0}, {1}, {{1.0, 0.0, 1.0}}), InputError);
  EXPECT_THROW(make_tuning_record("r", 0, 0.0, {1.0, 2.0, 3.0}, {1}, {{1.0, 1.0, 1.0}}), InputError);
  EXPECT_THROW(make_tuning_record("r", 0, 0.01, {1.0, 2.0, 3.0}, {2}, {{1.0, 1.0, 1.0}}), InputError);  // 2m + 1 > 3
  EXPECT_THROW(make_tuning_record("r", 0, 0.01, {1.0, 2.0, 3.0}, {1, 2}, {{1.0, 1.0, 1.0}}), InputError);
  const TuningRecord constant = make_tuning_record("r", 0, 0.01, {1.0, 1.0, 1.0, 1.0}, {1}, {{1.0, 1.0, 1.0, 1.0}});
  const std::vector<DavarWindow> w{{1, 0, 3}};
  EXPECT_THROW(score_windows(constant, w), InputError);
  const TuningRecord two = make_tuning_record("r", 0, 0.01, {1.0, 2.0, 4.0, 3.0, 5.0}, {1, 2},
                                              {{1.0, 1.0, 1.0, 1.0, 1.0}, {1.0, 1.0, 1.0, 1.0, 1.0}});
  const std::vector<DavarWindow> short_window{{2, 0, 5}};  // 5 < 3 x 2
  EXPECT_THROW(score_windows(two, short_window), InputError);
  EXPECT_THROW(simulate_training_set({}, {}), InputError);
  EXPECT_THROW(TrainingSetOptions{.trials = 0}.validate(), InputError);
}

// The real law (analysis::adaptive_windows) under the search: the same result twice and
// on 1 or 2 threads, and never worse than the hand-chosen start.
TEST(PidTuningSearch, TunePidIsTheSameTwiceAndForAnyThreadCount) {
  const std::vector<simulator::Scenario> scenarios{io::read_scenario_file(
      std::filesystem::path(GYRONOISE_SOURCE_DIR) / "scenarios" / "training" / "seed_gyro_short_bursts.yaml")};
  const std::vector<TuningRecord> records = simulate_training_set(scenarios, {.trials = 1, .seed = 5, .max_factor = 32});
  PidTuningOptions o;
  o.index = analysis::FluctuationIndex::kurtosis;
  o.max_evaluations = 30;
  PidTuningResult runs[3];
  for (int k = 0; k < 3; ++k) {
    o.threads = k == 1 ? 2 : 1;
    runs[k] = tune_pid(records, o);
  }
  for (int k = 1; k < 3; ++k) {
    EXPECT_EQ(runs[k].gains.kp, runs[0].gains.kp);
    EXPECT_EQ(runs[k].gains.ki, runs[0].gains.ki);
    EXPECT_EQ(runs[k].gains.kd, runs[0].gains.kd);
    EXPECT_EQ(runs[k].set_point, runs[0].set_point);
    EXPECT_EQ(runs[k].objective_tuned, runs[0].objective_tuned);
    EXPECT_EQ(runs[k].evaluations, runs[0].evaluations);
  }
  EXPECT_LE(runs[0].objective_tuned, runs[0].objective_start);
  EXPECT_LE(runs[0].evaluations, 31);  // the budget and the start's own evaluation
  EXPECT_EQ(runs[0].parameters.size(), 4u);
}

// The training scenarios say they are for training only and share no name and no burst
// or step time with a scored scenario (scenarios/*.yaml): the tuned gains are scored on
// schedules they were not fitted to.
TEST(PidTuningTruth, TrainingScenariosAreNotScoredOnes) {
  namespace fs = std::filesystem;
  const fs::path root = fs::path(GYRONOISE_SOURCE_DIR) / "scenarios";
  std::vector<simulator::Scenario> scored, training;
  for (const auto& e : fs::directory_iterator(root))
    if (e.path().extension() == ".yaml") scored.push_back(io::read_scenario_file(e.path()));
  for (const auto& e : fs::directory_iterator(root / "training"))
    if (e.path().extension() == ".yaml") training.push_back(io::read_scenario_file(e.path()));
  ASSERT_GE(training.size(), 3u);
  auto event_times = [](const simulator::Scenario& s) {
    std::vector<double> t;
    for (const auto& b : s.bursts) t.push_back(b.start_s);
    for (const auto& st : s.steps) t.push_back(st.time_s);
    return t;
  };
  for (const simulator::Scenario& t : training) {
    EXPECT_EQ(t.description.rfind("TRAINING ONLY", 0), 0u) << t.name;
    EXPECT_FALSE(event_times(t).empty()) << t.name;
    for (const simulator::Scenario& s : scored) {
      EXPECT_NE(t.name, s.name);
      for (double a : event_times(t))
        for (double b : event_times(s)) EXPECT_NE(a, b) << t.name << " and " << s.name;
    }
  }
}
