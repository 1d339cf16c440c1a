// Overlapping ADEV at octave taus for 1e7 rate samples held in memory: gyronoise's
// cache-blocked batch (analysis::variances) against a straightforward reference (the
// numpy algorithm of allantools: cumulative sum, then one full second-difference pass
// per tau), and against the machine's memory read bandwidth measured in the same run.
//
//   bench_allan [--benchmark_repetitions=5]   (5 is the default here)
//
// After the Google Benchmark table it prints a summary (medians over repetitions):
// the times, the speed-up, and the pipeline's effective bandwidth (bytes it must
// touch / time) as a fraction of the read bandwidth.
#include <benchmark/benchmark.h>

#include "bench_support.hpp"

#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "bench_white_rate.hpp"
#include "gyronoise/analysis/allan.hpp"
#include "gyronoise/analysis/estimators.hpp"
#include "gyronoise/analysis/phase.hpp"
#include "gyronoise/analysis/tau_grid.hpp"

namespace ga = gyronoise::analysis;

namespace {

constexpr std::size_t kSamples = gyronoise::bench::kWhiteRateSamples;
constexpr double kTau0 = gyronoise::bench::kWhiteRateTau0;

/// White rate noise (bench_white_rate.hpp), fixed seed.
const std::vector<double>& rate() { return gyronoise::bench::white_rate(); }

std::vector<long> octave_factors() {
  ga::TauGrid grid;
  grid.kind = ga::TauGrid::Kind::octave;
  return ga::averaging_factors(grid, kTau0,
                               ga::max_averaging_factor(ga::Estimator::oadev, kSamples + 1));
}

/// Bytes the pipeline cannot avoid: read y twice (mean, then running sum), write x,
/// read x once (the blocked pass reuses each chunk for every tau from cache).
constexpr double kPipelineBytes = 8.0 * (2.0 * kSamples + 2.0 * (kSamples + 1));
constexpr double kEstimatorBytes = 8.0 * (kSamples + 1);

// ---- gyronoise ---------------------------------------------------------------------

void BM_OadevOctave_Gyronoise(benchmark::State& state) {
  const auto& y = rate();
  const auto ms = octave_factors();
  ga::BatchOptions options;
  options.threads = static_cast<int>(state.range(0));
  for (auto _ : state) {
    const auto x = ga::phase_from_rate(y, kTau0);
    auto result = ga::variances(ga::Estimator::oadev, x, kTau0, ms, options);
    benchmark::DoNotOptimize(result.data());
  }
  state.counters["taus"] = static_cast<double>(ms.size());
  state.counters["eff_bw"] =
      benchmark::Counter(kPipelineBytes, benchmark::Counter::kIsIterationInvariantRate,
                         benchmark::Counter::kIs1024);
}

void BM_PhaseFromRate(benchmark::State& state) {
  const auto& y = rate();
  for (auto _ : state) {
    auto x = ga::phase_from_rate(y, kTau0);
    benchmark::DoNotOptimize(x.data());
  }
}

void BM_OadevBatchOnPhase(benchmark::State& state) {
  const auto x = ga::phase_from_rate(rate(), kTau0);
  const auto ms = octave_factors();
  ga::BatchOptions options;
  options.threads = static_cast<int>(state.range(0));
  for (auto _ : state) {
    auto result = ga::variances(ga::Estimator::oadev, x, kTau0, ms, options);
    benchmark::DoNotOptimize(result.data());
  }
  state.counters["eff_bw"] =
      benchmark::Counter(kEstimatorBytes, benchmark::Counter::kIsIterationInvariantRate,
                         benchmark::Counter::kIs1024);
}

/// The Allan engine on the phase (estimates, alpha, EDF and interval at every octave
/// tau): range(0) = 1 identifies the noise at every tau (the default), 0 fixes alpha = 0.
/// The difference of the two is the cost of the automatic noise identification.
void BM_AllanEngine(benchmark::State& state) {
  const auto x = ga::phase_from_rate(rate(), kTau0);
  ga::AllanOptions options;
  if (state.range(0) == 0) {
    options.noise.mode = ga::NoiseIdPolicy::Mode::fixed;
    options.noise.alpha = 0;
  }
  for (auto _ : state) {
    auto curve = ga::allan(ga::Estimator::oadev, x, kTau0, options);
    benchmark::DoNotOptimize(curve.points.data());
  }
}

// ---- reference: allantools' algorithm in plain C++ ----------------------------------

/// phase = [0, cumsum(y) tau0] (no mean removal), then per tau one full pass
/// sum (x[i+2m] - 2 x[i+m] + x[i])^2 / (2 tau^2 (N - 2m)) with one accumulator.
std::vector<double> reference_oadev(const std::vector<double>& y, const std::vector<long>& ms) {
  std::vector<double> x(y.size() + 1);
  x[0] = 0.0;
  for (std::size_t i = 0; i < y.size(); ++i) x[i + 1] = x[i] + y[i] * kTau0;
  std::vector<double> out;
  const std::size_t n = x.size();
  for (const long m : ms) {
    const auto mu = static_cast<std::size_t>(m);
    double sum = 0.0;
    for (std::size_t i = 0; i + 2 * mu < n; ++i) {
      const double d = x[i + 2 * mu] - 2.0 * x[i + mu] + x[i];
      sum += d * d;
    }
    const double tau = static_cast<double>(m) * kTau0;
    out.push_back(sum / (2.0 * tau * tau * static_cast<double>(n - 2 * mu)));
  }
  return out;
}

void BM_OadevOctave_Reference(benchmark::State& state) {
  const auto& y = rate();
  const auto ms = octave_factors();
  for (auto _ : state) {
    auto result = reference_oadev(y, ms);
    benchmark::DoNotOptimize(result.data());
  }
}

// ---- memory bandwidth: STREAM-like read kernel ------------------------------------

constexpr std::size_t kStreamDoubles = 12'500'000;  // 100 MB, far beyond any cache

void BM_MemoryReadBandwidth(benchmark::State& state) {
  const std::vector<double> a(kStreamDoubles, 1.0);
  for (auto _ : state) {
    double acc[8] = {};
    for (std::size_t i = 0; i + 8 <= a.size(); i += 8)
      for (int l = 0; l < 8; ++l) acc[l] += a[i + static_cast<std::size_t>(l)];
    double total = 0.0;
    for (const double v : acc) total += v;
    benchmark::DoNotOptimize(total);
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) *
                          static_cast<std::int64_t>(kStreamDoubles * sizeof(double)));
}

BENCHMARK(BM_MemoryReadBandwidth)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_PhaseFromRate)->Unit(benchmark::kMillisecond)->UseRealTime();
// Process CPU time (all threads) besides wall time: on a shared machine the CPU time
// shows the work done when the wall time is inflated by waiting for a core.
BENCHMARK(BM_OadevBatchOnPhase)
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime();
BENCHMARK(BM_OadevOctave_Gyronoise)
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime();
BENCHMARK(BM_OadevOctave_Reference)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_AllanEngine)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->UseRealTime();

using gyronoise::bench::SummaryReporter;

void print_summary(const SummaryReporter& r) {
  const std::string read_name = "BM_MemoryReadBandwidth/real_time";
  const double read_bw = 8.0 * kStreamDoubles / r.get(read_name);
  const auto line = [&](const char* label, const std::string& name, double bytes) {
    const double t = r.get(name);
    std::printf("  %-36s %8.1f ms wall, %8.1f ms CPU", label, t * 1e3, r.cpu(name) * 1e3);
    if (bytes > 0.0)
      std::printf("  (%.2f GB/s effective = %.0f %% of read bw)", bytes / t / 1e9,
                  100.0 * bytes / t / read_bw);
    std::printf("\n");
  };
  std::printf("\nSummary (medians), %zu rate samples, %zu octave taus:\n", kSamples,
              octave_factors().size());
  std::printf("  memory read bandwidth (STREAM-like read of 100 MB): %.2f GB/s\n", read_bw / 1e9);
  line("phase_from_rate", "BM_PhaseFromRate/real_time", 0.0);
  line("oadev batch on phase, 1 thread", "BM_OadevBatchOnPhase/1/process_time/real_time", kEstimatorBytes);
  line("oadev batch on phase, 2 threads", "BM_OadevBatchOnPhase/2/process_time/real_time", kEstimatorBytes);
  line("rate -> octave OADEV, 1 thread", "BM_OadevOctave_Gyronoise/1/process_time/real_time", kPipelineBytes);
  line("rate -> octave OADEV, 2 threads", "BM_OadevOctave_Gyronoise/2/process_time/real_time", kPipelineBytes);
  line("reference (cumsum + per-tau pass)", "BM_OadevOctave_Reference/real_time", 0.0);
  const double ref = r.get("BM_OadevOctave_Reference/real_time");
  std::printf("  speed-up over the reference (wall): %.1fx with 1 thread, %.1fx with 2\n",
              ref / r.get("BM_OadevOctave_Gyronoise/1/process_time/real_time"),
              ref / r.get("BM_OadevOctave_Gyronoise/2/process_time/real_time"));
}

/// The two implementations must agree before their times mean anything.
void check_agreement() {
  const auto ms = octave_factors();
  const auto x = ga::phase_from_rate(rate(), kTau0);
  const auto ours = ga::variances(ga::Estimator::oadev, x, kTau0, ms);
  const auto ref = reference_oadev(rate(), ms);
  double worst = 0.0;
  for (std::size_t k = 0; k < ms.size(); ++k)
    worst = std::fmax(worst, std::fabs(ours[k].variance / ref[k] - 1.0));
  std::printf("gyronoise vs reference: max relative difference %.2e over %zu taus\n", worst,
              ms.size());
}

}  // namespace

int main(int argc, char** argv) {
  return gyronoise::bench::run_benchmarks(argc, argv, 5, [] { check_agreement(); }, print_summary);
}
