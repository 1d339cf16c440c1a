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
//   bench_davar --benchmark_filter='Fast|Floor' --benchmark_repetitions=5
//                                             (the fast engine only, medians)
//   valgrind --tool=callgrind bench_davar --once 1001 1
//                                             (one surface: L, noise identified 1 / fixed 0)
//
// The 10^7 benchmark is registered first so that the process's peak resident size after
// it is its own (the later ones use far less).
#include <cstdint>
#include <benchmark/benchmark.h>

#include "bench_support.hpp"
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
#include "gyronoise/core/system_memory.hpp"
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
    points = s.size();
    benchmark::DoNotOptimize(s.deviations.data());
  }
  state.counters["windows"] = static_cast<double>(windows.size());
  state.counters["points"] = static_cast<double>(points);
  if (g_memory.count("peak_rss_over_record") != 0) return;  // a repetition: the peak is the first's
  const double record_bytes = 8.0 * static_cast<double>(kLongSamples);
  g_memory["peak_rss_over_record"] = static_cast<double>(peak_rss_bytes()) / record_bytes;
  g_memory["engine_over_record"] =
      static_cast<double>(peak_rss_bytes() - with_phase) / record_bytes;
  g_memory["phase_over_record"] = static_cast<double>(with_phase - before_phase) / record_bytes;
  g_memory["windows"] = static_cast<double>(windows.size());
  g_memory["points"] = static_cast<double>(points);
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
    benchmark::DoNotOptimize(s.deviations.data());
  }
  state.counters["windows"] = static_cast<double>(windows.size());
}
BENCHMARK(BM_Fast_60k)
    ->ArgsProduct({{1001, 3001}, {0, 1}})
    ->ArgNames({"L", "noise_id"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

/// Variable windows, one length per analysis time (as the adaptive window law makes
/// them): every sample an analysis time, the length a random odd number in [1001, 3001]
/// (fixed seed), inside placement; the same engine as for fixed windows, so it should
/// cost what a fixed window of the mean length costs.
void BM_Fast_60k_VariableWindows(benchmark::State& state) {
  boost::random::mt19937 gen(99u);
  std::vector<ga::DavarWindow> windows;
  for (long c = 1500; c < kSeedSamples - 1500; ++c) {
    const long length = 1001 + 2 * static_cast<long>(gen() % 1001);
    windows.push_back(ga::place_window(kSeedSamples, c, length, ga::WindowPlacement::inside));
  }
  const ga::DavarOptions o = options_with(false);
  for (auto _ : state) {
    const ga::DavarSurface s = ga::davar(seed_phase(), kTau0, rad_s(), windows, o);
    benchmark::DoNotOptimize(s.deviations.data());
  }
  state.counters["windows"] = static_cast<double>(windows.size());
}
BENCHMARK(BM_Fast_60k_VariableWindows)->Unit(benchmark::kMillisecond)->UseRealTime();

/// The floor of any engine returning this surface: its two arrays (a deviation and a
/// class index per cell, davar.hpp) allocated as the engine allocates them (aligned huge
/// pages, not zero-filled) and written once in order, nothing computed.
void BM_SurfaceWriteFloor_60k(benchmark::State& state) {
  const auto windows =
      ga::fixed_windows(kSeedSamples, state.range(0), 1, ga::WindowPlacement::inside);
  const std::size_t taus = static_cast<std::size_t>(std::log2(state.range(0) / 3)) + 1;
  const std::size_t n = windows.size() * taus;
  for (auto _ : state) {
    std::vector<double, gyronoise::system::HugePageAllocator<double>> deviations;
    std::vector<std::uint32_t, gyronoise::system::HugePageAllocator<std::uint32_t>> classes;
    deviations.resize(n);
    classes.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      deviations[i] = static_cast<double>(i);
      classes[i] = static_cast<std::uint32_t>(i % taus);
    }
    benchmark::DoNotOptimize(deviations.data());
    benchmark::DoNotOptimize(classes.data());
  }
  state.counters["points"] = static_cast<double>(n);
}
BENCHMARK(BM_SurfaceWriteFloor_60k)
    ->Arg(1001)
    ->Arg(3001)
    ->ArgName("L")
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
    benchmark::DoNotOptimize(s.deviations.data());
  }
}
BENCHMARK(BM_Reference_DavarReference_60k)
    ->ArgsProduct({{1001, 3001}, {10}})
    ->ArgNames({"L", "step"})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->UseRealTime();

using gyronoise::bench::SummaryReporter;

void print_summary(const SummaryReporter& r) {
  std::printf("\nSummary (wall / CPU of the main thread; on a loaded machine the CPU time is the"
              " work),\n%ld rate samples at 100 Hz, step 1, octave taus to floor(L/3):\n",
              kSeedSamples);
  const auto both = [&](const std::string& name) {
    static char text[64];
    std::snprintf(text, sizeof text, "%.1f / %.1f ms", r.get(name) * 1e3, r.cpu(name) * 1e3);
    return std::string(text);
  };
  for (const long length : {1001L, 3001L}) {
    const std::string l = std::to_string(length);
    const std::string fixed = "BM_Fast_60k/L:" + l + "/noise_id:0/real_time";
    const std::string identified = "BM_Fast_60k/L:" + l + "/noise_id:1/real_time";
    const std::string floor = "BM_SurfaceWriteFloor_60k/L:" + l + "/real_time";
    const std::string ref1 = "BM_Reference_PerWindowOadev_60k/L:" + l + "/step:1/iterations:1/real_time";
    const std::string ref10 = "BM_Reference_PerWindowOadev_60k/L:" + l + "/step:10/iterations:1/real_time";
    const std::string dref10 = "BM_Reference_DavarReference_60k/L:" + l + "/step:10/iterations:1/real_time";
    std::printf("  L = %s: fast, noise fixed %s; noise identified per window %s\n", l.c_str(),
                both(fixed).c_str(), both(identified).c_str());
    std::printf("    writing the surface alone (no computation) %s\n", both(floor).c_str());
    std::printf("    per-window OADEV reference: step 1 %s (CPU %.0fx the fast engine's), step 10 %s\n",
                both(ref1).c_str(), r.cpu(ref1) / r.cpu(fixed), both(ref10).c_str());
    std::printf("    davar_reference (allan() per window, noise fixed), step 10: %s\n",
                both(dref10).c_str());
  }
  const std::string variable = "BM_Fast_60k_VariableWindows/real_time";
  std::printf("  variable windows, L random odd in [1001, 3001], one per sample: %s\n",
              both(variable).c_str());
  const std::string long_run = "BM_Fast_1e7_L60001_Step100/iterations:3/real_time";
  std::printf("  10^7 samples, L = 60001, step 100 (%.0f windows, %.0f points): %s\n",
              g_memory["windows"], g_memory["points"], both(long_run).c_str());
  std::printf("    peak RSS %.2fx the record's bytes (phase %.2fx, engine and surface %.2fx)\n",
              g_memory["peak_rss_over_record"], g_memory["phase_over_record"],
              g_memory["engine_over_record"]);
}


/// `bench_davar --once L 0|1 [digest]`: one surface of BM_Fast_60k (L, noise fixed 0 or
/// identified 1) and nothing else, for an instruction count that the machine's load does
/// not change: `valgrind --tool=callgrind build/release/bench/bench_davar --once 1001 1`.
/// With `digest`, also a digest of every field of the surface (for comparing two builds;
/// it costs about 130 M instructions, so the counts are taken without it).
int run_once(long length, bool identify, bool digest) {
  const auto windows = ga::fixed_windows(kSeedSamples, length, 1, ga::WindowPlacement::inside);
  const ga::DavarSurface s = ga::davar(seed_phase(), kTau0, rad_s(), windows, options_with(identify));
  std::printf("%zu points", s.size());
  if (digest)
    std::printf(", digest %016llx", static_cast<unsigned long long>(gyronoise::bench::surface_digest(s)));
  std::printf("\n");
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if ((argc == 4 || argc == 5) && std::string(argv[1]) == "--once")
    return run_once(std::stol(argv[2]), std::string(argv[3]) == "1",
                    argc == 5 && std::string(argv[4]) == "digest");
  return gyronoise::bench::run_benchmarks(argc, argv, 0, {}, print_summary);
}
