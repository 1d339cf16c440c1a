// Speed of the coefficient tracks (target: about 6,000 windows of the seed's record size --
// 60,000 samples at 100 Hz, L = 1001, step 10, octave taus to L / 3 -- with N, B, K by
// ceres in at most 1 s on one core).
//
//   cmake --build build/release --target bench_davar_tracks && build/release/bench/bench_davar_tracks
//
// The surface is built once, the plain way (allan() per window), outside the timing.
// Reference in the same process: each window fitted by plain fit() (cold start, the
// fit's shared table cache, which for one window length always hits). "Variable" gives
// every window a different length of three in turn (the table cache by length);
// "Sweep" 301 distinct lengths, 801 to 1401, each used by ~20 windows (301 tables built).
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include <boost/random/mersenne_twister.hpp>
#include <boost/random/normal_distribution.hpp>

#include "gyronoise/analysis/allan.hpp"
#include "gyronoise/analysis/davar_tracks.hpp"
#include "gyronoise/analysis/fit.hpp"

using namespace gyronoise;
using namespace gyronoise::analysis;

namespace {

constexpr double kTau0 = 0.01;
constexpr long kSamples = 60000;

/// White FM (N = 1e-3 rad/sqrt(s)) with a random walk of rate (K = 1e-4 rad/s^1.5), as
/// phase in rad; fixed seed.
std::vector<double> record_phase() {
  boost::random::mt19937_64 rng(2023);
  boost::random::normal_distribution<double> normal(0.0, 1.0);
  std::vector<double> x(kSamples + 1, 0.0);
  double walk = 0.0;
  for (long i = 0; i < kSamples; ++i) {
    walk += 1e-4 * std::sqrt(kTau0) * normal(rng);
    const double rate = 1e-3 / std::sqrt(kTau0) * normal(rng) + walk;
    x[static_cast<std::size_t>(i) + 1] = x[static_cast<std::size_t>(i)] + rate * kTau0;
  }
  return x;
}

enum class Lengths { fixed, three, sweep };

DavarSurface plain_surface(Lengths lengths_kind) {
  static const std::vector<double> phase = record_phase();
  DavarSurface s;
  s.rate_unit = units::si_unit(units::Dimension::rate);
  s.tau0_s = kTau0;
  s.first_point.push_back(0);
  std::vector<AllanPoint> points;
  const long lengths[] = {1001, 999, 1003};
  long i = 0;
  for (long c = 701; c + 701 < kSamples; c += 10, ++i) {
    const long length = lengths_kind == Lengths::fixed   ? 1001
                        : lengths_kind == Lengths::three ? lengths[i % 3]
                                                         : 801 + 2 * (i % 301);
    const DavarWindow w{.centre = c, .start = c - (length - 1) / 2, .length = length};
    AllanOptions o;
    o.taus.kind = TauGrid::Kind::list;
    for (long m = 1; m <= length / 3; m *= 2) o.taus.taus_s.push_back(static_cast<double>(m) * kTau0);
    const AllanCurve c_curve =
        allan(Estimator::oadev, std::span<const double>(phase.data() + w.start, static_cast<std::size_t>(length + 1)),
              kTau0, *s.rate_unit, o);
    s.windows.push_back(w);
    points.insert(points.end(), c_curve.points.begin(), c_curve.points.end());
    s.first_point.push_back(points.size());
  }
  return DavarSurface::from_points(s.estimator, s.windows, s.first_point, points, s.rate_unit, s.tau0_s);
}

const DavarSurface& fixed_surface() {
  static const DavarSurface s = plain_surface(Lengths::fixed);
  return s;
}
const DavarSurface& variable_surface() {
  static const DavarSurface s = plain_surface(Lengths::three);
  return s;
}
const DavarSurface& sweep_surface() {
  static const DavarSurface s = plain_surface(Lengths::sweep);
  return s;
}

void report(benchmark::State& state, std::size_t windows) {
  state.counters["windows"] = static_cast<double>(windows);
  // Wall time per window (real time, as the benchmarks run; under load the CPU column is
  // the one-core figure).
  state.counters["per_window"] =
      benchmark::Counter(static_cast<double>(windows), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void BM_TracksFixed(benchmark::State& state) {
  const DavarSurface& s = fixed_surface();
  TrackOptions o;
  o.threads = static_cast<int>(state.range(0));
  CoefficientTracks t;
  for (auto _ : state) {
    t = coefficient_tracks(s, o);
    benchmark::DoNotOptimize(t.points.data());
  }
  report(state, s.windows.size());
  state.counters["cache_hit_rate"] = t.cache.hit_rate();
}
BENCHMARK(BM_TracksFixed)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_TracksVariable(benchmark::State& state) {
  const DavarSurface& s = variable_surface();
  CoefficientTracks t;
  for (auto _ : state) {
    t = coefficient_tracks(s, {});
    benchmark::DoNotOptimize(t.points.data());
  }
  report(state, s.windows.size());
  state.counters["cache_hit_rate"] = t.cache.hit_rate();
}
BENCHMARK(BM_TracksVariable)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_TracksSweep(benchmark::State& state) {
  const DavarSurface& s = sweep_surface();
  CoefficientTracks t;
  for (auto _ : state) {
    t = coefficient_tracks(s, {});
    benchmark::DoNotOptimize(t.points.data());
  }
  report(state, s.windows.size());
  state.counters["cache_hit_rate"] = t.cache.hit_rate();
}
BENCHMARK(BM_TracksSweep)->Unit(benchmark::kMillisecond)->UseRealTime();

/// The reference: plain fit() of every window, cold.
void BM_PlainFitPerWindow(benchmark::State& state) {
  const DavarSurface& s = fixed_surface();
  FitOptions o;
  o.terms = std::vector<NoiseTerm>{NoiseTerm::N, NoiseTerm::B, NoiseTerm::K};
  for (auto _ : state) {
    double sum = 0.0;
    for (std::size_t k = 0; k < s.windows.size(); ++k) sum += fit(fit_input(s.curve(k)), o)[NoiseTerm::N].value;
    benchmark::DoNotOptimize(sum);
  }
  report(state, s.windows.size());
}
BENCHMARK(BM_PlainFitPerWindow)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
