// Speed of the noise-coefficient fit (targets: one ceres fit of a 100-point curve in at
// most 2 ms; 1000 trials of the 600 s, 100 Hz static scenario -- simulate, OADEV, ceres
// fit -- in at most 30 s on 2 cores).
//
//   cmake --build build/release --target bench_fit && build/release/bench/bench_fit
//
// "Warm" fits find the correlation tables of their (N, taus) in the fit's cache (the
// usual case: every trial of a Monte Carlo study, every fixed-length DAVAR window);
// "Cold" ones change N each iteration so that the tables are rebuilt each time. The
// unweighted method is the in-process reference (no weights, no intervals).
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include <boost/random/chi_squared_distribution.hpp>
#include <boost/random/mersenne_twister.hpp>

#include "gyronoise/analysis/allan.hpp"
#include "gyronoise/analysis/edf.hpp"
#include "gyronoise/analysis/fit.hpp"
#include "gyronoise/analysis/phase.hpp"
#include "gyronoise/core/noise_model.hpp"
#include "gyronoise/simulator/simulate.hpp"

using namespace gyronoise;
using namespace gyronoise::analysis;

namespace {

NoiseCoefficients mems() {
  NoiseCoefficients c;
  c.N = from_conventional(NoiseTerm::N, 0.3);
  c.B = from_conventional(NoiseTerm::B, 4.0);
  c.K = from_conventional(NoiseTerm::K, 40.0);
  return c;
}

/// `points` distinct averaging factors, geometric from 1 to (n - 1) / 4.
std::vector<long> averaging_factors(long n, int points) {
  std::vector<long> m;
  const double top = static_cast<double>((n - 1) / 4);
  for (int i = 0; i < points; ++i) {
    const long v = std::lround(std::pow(top, static_cast<double>(i) / (points - 1)));
    m.push_back(m.empty() ? v : std::max(v, m.back() + 1));
  }
  return m;
}

/// A noisy OADEV curve of the MEMS gyro at the given m of an n-point, 100 Hz record:
/// each point a scaled chi-square at its Greenhall-Riley EDF (fixed seed).
FitInput curve(long n, const std::vector<long>& ms) {
  const NoiseCoefficients c = mems();
  boost::random::mt19937_64 rng(12345);
  FitInput in;
  in.n_phase_points = n;
  in.tau0 = 0.01;
  for (long m : ms) {
    AllanPoint p;
    p.m = m;
    p.tau_s = 0.01 * static_cast<double>(m);
    p.alpha = 0;
    p.edf = edf(Estimator::oadev, 0, m, n);
    boost::random::chi_squared_distribution<double> chi2(p.edf);
    p.deviation = std::sqrt(model::avar(c, p.tau_s) * chi2(rng) / p.edf);
    in.points.push_back(p);
  }
  return in;
}

FitOptions options(FitMethod method, bool automatic) {
  FitOptions o;
  o.method = method;
  if (!automatic) o.terms = std::vector{NoiseTerm::N, NoiseTerm::B, NoiseTerm::K};
  return o;
}

void run_warm(benchmark::State& state, long n, int points, FitMethod method, bool automatic) {
  const FitInput in = curve(n, averaging_factors(n, points));
  const FitOptions o = options(method, automatic);
  benchmark::DoNotOptimize(fit(in, o));  // fills the correlation cache
  for (auto _ : state) benchmark::DoNotOptimize(fit(in, o));
  state.counters["points"] = static_cast<double>(in.points.size());
}

void run_cold(benchmark::State& state, long n, int points) {
  FitInput in = curve(n, averaging_factors(n, points));
  const FitOptions o = options(FitMethod::ceres, false);
  // Counted across runs and repetitions, so that no iteration meets a cached table (the
  // cache holds 32).
  static long shift = 0;
  for (auto _ : state) {
    in.n_phase_points = n + (++shift % 1000);  // a new (N, taus): tables rebuilt
    benchmark::DoNotOptimize(fit(in, o));
  }
  state.counters["points"] = static_cast<double>(in.points.size());
}

void BM_Ceres100PointsWarm(benchmark::State& s) { run_warm(s, 6000001, 100, FitMethod::ceres, false); }
void BM_Ceres100PointsWarmAutoTerms(benchmark::State& s) { run_warm(s, 6000001, 100, FitMethod::ceres, true); }
void BM_Ceres100PointsCold(benchmark::State& s) { run_cold(s, 6000001, 100); }
void BM_Unweighted100Points(benchmark::State& s) { run_warm(s, 6000001, 100, FitMethod::unweighted, false); }
void BM_CeresOctaveWarm(benchmark::State& s) { run_warm(s, 60001, 14, FitMethod::ceres, false); }
void BM_CeresOctaveWarmAutoTerms(benchmark::State& s) { run_warm(s, 60001, 14, FitMethod::ceres, true); }
void BM_CeresOctaveCold(benchmark::State& s) { run_cold(s, 60001, 14); }
void BM_UnweightedOctave(benchmark::State& s) { run_warm(s, 60001, 14, FitMethod::unweighted, false); }

/// One trial of the static scenario: simulate 600 s at 100 Hz, OADEV on the octave grid,
/// ceres fit with automatic terms (what the validation does per trial and method).
void BM_StaticScenarioTrial(benchmark::State& state) {
  simulator::Scenario scenario;
  scenario.sample_rate_hz = 100.0;
  scenario.duration_s = 600.0;
  scenario.axes[0].coefficients = mems();
  std::uint64_t seed = 1;
  for (auto _ : state) {
    simulator::SimulateOptions so;
    so.seed = seed++;
    const auto sim = simulator::simulate(scenario, so);
    const TimeSeries& axis = sim.axes[0];
    const auto x = phase_from_rate(axis.values, axis.sample_interval_s);
    const FitInput in = fit_input(allan(Estimator::oadev, x, axis.sample_interval_s, axis.rate_unit(), AllanOptions{}));
    benchmark::DoNotOptimize(fit(in, FitOptions{}));
  }
}

}  // namespace

BENCHMARK(BM_Ceres100PointsWarm)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Ceres100PointsWarmAutoTerms)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Ceres100PointsCold)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Unweighted100Points)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CeresOctaveWarm)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CeresOctaveWarmAutoTerms)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CeresOctaveCold)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_UnweightedOctave)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_StaticScenarioTrial)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
