// The DAVAR engine (analysis/davar.hpp, docs/davar.md) on the seed paper's record size,
// 60,000 rate samples at 100 Hz, fixed windows L = 1001 and 3001, every sample an
// analysis time (step 1), octave taus to floor(L / 3): the fast engine (surface with term
// counts, noise types, EDF and intervals), the same with the noise type fixed (the noise
// identification's share), and in the same process the references: the allantools-style
// per-window OADEV (each window cut out, one full pass per tau, no EDF) at step 10 and
// step 1, and davar_reference (each window through allan()) at step 10. Then 10^7 samples,
// L = 60,001, step 100: time and peak memory (getrusage) relative to the record's bytes.
//
//   bench_davar                               (all; the step-1 references take seconds)
//   bench_davar --benchmark_filter=Fast       (the fast engine only)
//
// The 10^7 benchmark is registered first so that the process's peak resident size after
// it is its own (the later ones use far less).
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <boost/random/mersenne_twister.hpp>
#include <boost/random/normal_distribution.hpp>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "gyronoise/analysis/davar.hpp"
#include "gyronoise/analysis/phase.hpp"
#include "gyronoise/core/units.hpp"

namespace ga = gyronoise::analysis;

namespace {

constexpr double kTau0 = 0.01;  // s (100 Hz)
constexpr long kSeedSamples = 60'000;
constexpr long kLongSamples = 10'000'000;

/// Phase of white rate noise (0.1 rad/s rms) on a 0.02 rad/s bias, fixed seed.
std::vector<double> phase_of(long n, unsigned seed) {
  boost::random::mt19937 gen(seed);
  boost::random::normal_distribution<double> normal(0.02, 0.1);
  std::vector<double> x(static_cast<std::size_t>(n) + 1, 0.0);
  for (std::size_t i = 1; i < x.size(); ++i) x[i] = x[i - 1] + normal(gen) * kTau0;
  return x;
}

const std::vector<double>& seed_phase() {
  static const std::vector<double> x = phase_of(kSeedSamples, 20240611u);
  return x;
}

const gyronoise::units::Unit& rad_s() { return gyronoise::units::find_unit("rad/s"); }

ga::DavarOptions options_with(bool identify_noise) {
  ga::DavarOptions o;
  if (!identify_noise) o.noise = {.mode = ga::NoiseIdPolicy::Mode::fixed, .alpha = 0};
  return o;
}

long peak_rss_bytes() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss * 1024L;
}

std::map<std::string, double> g_memory;  // figures for the summary

// ---- 10^7 samples -------------------------------------------------------------------

void BM_Fast_1e7_L60001_Step100(benchmark::State& state) {
  const long before_phase = peak_rss_bytes();
  const std::vector<double> x = phase_of(kLongSamples, 7u);
  const long with_phase = peak_rss_bytes();
  const auto windows = ga::fixed_windows(kLongSamples, 60'001, 100, ga::WindowPlacement::inside);
  const ga::DavarOptions o = options_with(false);
  std::size_t points = 0;
  for (auto _ : state) {
    const ga::DavarSurface s = ga::davar(x, kTau0, rad_s(), windows, o);
    points = s.points.size();
    benchmark::DoNotOptimize(s.points.data());
  }
  const double record_bytes = 8.0 * static_cast<double>(kLongSamples);
  g_memory["peak_rss_over_record"] = static_cast<double>(peak_rss_bytes()) / record_bytes;
  g_memory["engine_over_record"] =
      static_cast<double>(peak_rss_bytes() - with_phase) / record_bytes;
  g_memory["phase_over_record"] = static_cast<double>(with_phase - before_phase) / record_bytes;
  g_memory["windows"] = static_cast<double>(windows.size());
  g_memory["points"] = static_cast<double>(points);
  state.counters["windows"] = static_cast<double>(windows.size());
  state.counters["points"] = static_cast<double>(points);
}
BENCHMARK(BM_Fast_1e7_L60001_Step100)->Unit(benchmark::kMillisecond)->Iterations(3)->UseRealTime();

// ---- 60,000 samples, step 1 ----------------------------------------------------------

/// range(0) = L, range(1) = 1 identifies the noise per window and tau (the default), 0
/// fixes alpha = 0.
void BM_Fast_60k(benchmark::State& state) {
  const auto windows =
      ga::fixed_windows(kSeedSamples, state.range(0), 1, ga::WindowPlacement::inside);
  const ga::DavarOptions o = options_with(state.range(1) == 1);
  for (auto _ : state) {
    const ga::DavarSurface s = ga::davar(seed_phase(), kTau0, rad_s(), windows, o);
    benchmark::DoNotOptimize(s.points.data());
  }
  state.counters["windows"] = static_cast<double>(windows.size());
}
BENCHMARK(BM_Fast_60k)
    ->ArgsProduct({{1001, 3001}, {0, 1}})
    ->ArgNames({"L", "noise_id"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

/// allantools-style: each window cut out and its OADEV computed at every octave tau by
/// one full pass (one running sum), as a per-window loop over allantools.oadev does.
double per_window_oadev(const std::vector<double>& x, const ga::DavarWindow& w) {
  double total = 0.0;
  const std::vector<double> cut(x.begin() + w.start, x.begin() + w.start + w.length + 1);
  const long n = static_cast<long>(cut.size());
  for (long m = 1; m <= w.length / 3; m *= 2) {
    double sum = 0.0;
    for (long i = 0; i + 2 * m < n; ++i) {
      const double d = cut[static_cast<std::size_t>(i + 2 * m)] -
                       2.0 * cut[static_cast<std::size_t>(i + m)] + cut[static_cast<std::size_t>(i)];
      sum += d * d;
    }
    const double tau = static_cast<double>(m) * kTau0;
    total += std::sqrt(sum / (2.0 * tau * tau * static_cast<double>(n - 2 * m)));
  }
  return total;
}

/// range(0) = L, range(1) = step.
void BM_Reference_PerWindowOadev_60k(benchmark::State& state) {
  const auto windows = ga::fixed_windows(kSeedSamples, state.range(0), state.range(1),
                                         ga::WindowPlacement::inside);
  for (auto _ : state) {
    double total = 0.0;
    for (const auto& w : windows) total += per_window_oadev(seed_phase(), w);
    benchmark::DoNotOptimize(total);
  }
}
BENCHMARK(BM_Reference_PerWindowOadev_60k)
    ->ArgsProduct({{1001, 3001}, {10, 1}})
    ->ArgNames({"L", "step"})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->UseRealTime();

/// davar_reference (each window through allan(): the same surface as the fast engine).
void BM_Reference_DavarReference_60k(benchmark::State& state) {
  const auto windows = ga::fixed_windows(kSeedSamples, state.range(0), state.range(1),
                                         ga::WindowPlacement::inside);
  const ga::DavarOptions o = options_with(false);
  for (auto _ : state) {
    const ga::DavarSurface s = ga::davar_reference(seed_phase(), kTau0, rad_s(), windows, o);
    benchmark::DoNotOptimize(s.points.data());
  }
}
BENCHMARK(BM_Reference_DavarReference_60k)
    ->ArgsProduct({{1001, 3001}, {10}})
    ->ArgNames({"L", "step"})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->UseRealTime();

/// Console output plus the real time (s) of every benchmark.
class SummaryReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const auto& run : runs)
      if (run.run_type == Run::RT_Iteration)
        seconds[run.run_name.str()] =
            run.GetAdjustedRealTime() / benchmark::GetTimeUnitMultiplier(run.time_unit);
  }
  double get(const std::string& name) const {
    const auto it = seconds.find(name);
    return it == seconds.end() ? NAN : it->second;
  }
  std::map<std::string, double> seconds;
};

void print_summary(const SummaryReporter& r) {
  std::printf("\nSummary, %ld rate samples at 100 Hz, step 1, octave taus to floor(L/3):\n",
              kSeedSamples);
  for (const long length : {1001L, 3001L}) {
    const std::string l = std::to_string(length);
    const double fixed = r.get("BM_Fast_60k/L:" + l + "/noise_id:0/real_time");
    const double identified = r.get("BM_Fast_60k/L:" + l + "/noise_id:1/real_time");
    const double ref1 = r.get("BM_Reference_PerWindowOadev_60k/L:" + l + "/step:1/iterations:1/real_time");
    const double ref10 = r.get("BM_Reference_PerWindowOadev_60k/L:" + l + "/step:10/iterations:1/real_time");
    const double davar_ref10 =
        r.get("BM_Reference_DavarReference_60k/L:" + l + "/step:10/iterations:1/real_time");
    std::printf("  L = %s: fast %.2f ms (noise fixed), %.1f ms (noise identified per window)\n",
                l.c_str(), fixed * 1e3, identified * 1e3);
    std::printf("          per-window OADEV reference: step 1 %.2f s (%.0fx the fast engine), "
                "step 10 %.3f s; davar_reference step 10 %.3f s\n",
                ref1, ref1 / fixed, ref10, davar_ref10);
  }
  const double t7 = r.get("BM_Fast_1e7_L60001_Step100/iterations:3/real_time");
  std::printf("  10^7 samples, L = 60001, step 100 (%.0f windows, %.0f points): %.3f s\n",
              g_memory["windows"], g_memory["points"], t7);
  std::printf("    peak RSS %.2fx the record's bytes (phase %.2fx, engine and surface %.2fx)\n",
              g_memory["peak_rss_over_record"], g_memory["phase_over_record"],
              g_memory["engine_over_record"]);
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  SummaryReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  print_summary(reporter);
  benchmark::Shutdown();
  return 0;
}
