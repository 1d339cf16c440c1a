// PID-DAVAR's window law on the seed's record size: 60,000 rate samples at 100 Hz (600 s)
// with three bursts of three times the noise level at the seed's vibration times (40-70 s,
// 230-280 s, 460-510 s), default options (0.1 s step, 10-30 s windows) for each index.
// Compared in the same process with the direct computation the running sums replace:
// fluctuation_index() (two passes) on every window the law looked at.
//
//   bench_davar_adaptive [--benchmark_repetitions=5]   (5 is the default here)
//
// BM_PidDavar: the whole PID-DAVAR (law, phase and surface with noise types, EDFs and
// intervals on the adaptive windows).
#include <benchmark/benchmark.h>

#include "bench_support.hpp"

#include <boost/random/mersenne_twister.hpp>
#include <boost/random/normal_distribution.hpp>
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <map>
#include <span>
#include <string>
#include <vector>

#include "gyronoise/analysis/davar_adaptive.hpp"
#include "gyronoise/analysis/davar.hpp"
#include "gyronoise/analysis/phase.hpp"
#include "gyronoise/core/units.hpp"

namespace ga = gyronoise::analysis;

namespace {

constexpr long kSamples = 60'000;
constexpr double kTau0 = 0.01;  // s (100 Hz)

const std::vector<double>& rate() {
  static const std::vector<double> y = [] {
    boost::random::mt19937 gen(20230401u);
    boost::random::normal_distribution<double> normal(0.0, 1.0);
    std::vector<double> v(static_cast<std::size_t>(kSamples));
    for (std::size_t i = 0; i < v.size(); ++i) {
      const double t = static_cast<double>(i) * kTau0;
      const bool burst = (t >= 40 && t < 70) || (t >= 230 && t < 280) || (t >= 460 && t < 510);
      v[i] = 0.02 + (burst ? 3.0 : 1.0) * 0.1 * normal(gen);
    }
    return v;
  }();
  return y;
}

ga::AdaptiveWindowOptions options(long index) {
  ga::AdaptiveWindowOptions o;
  o.index = static_cast<ga::FluctuationIndex>(index);
  return o;
}

void BM_PidLaw(benchmark::State& state) {
  const auto o = options(state.range(0));
  for (auto _ : state) {
    auto trace = ga::adaptive_windows(rate(), kTau0, o);
    benchmark::DoNotOptimize(trace.windows.data());
  }
  state.SetLabel(std::string(ga::name(o.index)));
}

/// The reference: the index of every window the law looked at, computed directly.
void BM_DirectIndexPerWindow(benchmark::State& state) {
  const auto o = options(state.range(0));
  const auto trace = ga::adaptive_windows(rate(), kTau0, o);
  const std::span<const double> y(rate());
  for (auto _ : state) {
    double sum = 0.0;
    for (const auto& w : trace.index_windows)
      sum += ga::fluctuation_index(o.index, y.subspan(static_cast<std::size_t>(w.start),
                                                      static_cast<std::size_t>(w.length)),
                                   trace.baseline);
    benchmark::DoNotOptimize(sum);
  }
  state.SetLabel(std::string(ga::name(o.index)));
}

constexpr long kPaper = static_cast<long>(ga::FluctuationIndex::paper);
constexpr long kKurtosis = static_cast<long>(ga::FluctuationIndex::kurtosis);
constexpr long kNoiseRatio = static_cast<long>(ga::FluctuationIndex::noise_ratio);

BENCHMARK(BM_PidLaw)->Arg(kPaper)->Arg(kKurtosis)->Arg(kNoiseRatio)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DirectIndexPerWindow)
    ->Arg(kPaper)->Arg(kKurtosis)->Arg(kNoiseRatio)->Unit(benchmark::kMillisecond);

/// The whole PID-DAVAR: the law, the phase and the surface on the adaptive windows.
void BM_PidDavar(benchmark::State& state) {
  const auto o = options(state.range(0));
  const auto& unit = gyronoise::units::find_unit("rad/s");
  for (auto _ : state) {
    const auto trace = ga::adaptive_windows(rate(), kTau0, o);
    const auto x = ga::phase_from_rate(rate(), kTau0);
    auto surface = ga::davar(x, kTau0, unit, trace.windows, ga::DavarOptions{});
    benchmark::DoNotOptimize(surface.deviations.data());
  }
  state.SetLabel(std::string(ga::name(o.index)));
}
BENCHMARK(BM_PidDavar)->Arg(kKurtosis)->Arg(kNoiseRatio)->Unit(benchmark::kMillisecond);

/// The same with the noise type fixed (white FM, `--noise 0`): what the per-window noise
/// identification costs in the whole.
void BM_PidDavarNoiseFixed(benchmark::State& state) {
  const auto o = options(state.range(0));
  const auto& unit = gyronoise::units::find_unit("rad/s");
  ga::DavarOptions fixed;
  fixed.noise.mode = ga::NoiseIdPolicy::Mode::fixed;
  fixed.noise.alpha = 0;
  for (auto _ : state) {
    const auto trace = ga::adaptive_windows(rate(), kTau0, o);
    const auto x = ga::phase_from_rate(rate(), kTau0);
    auto surface = ga::davar(x, kTau0, unit, trace.windows, fixed);
    benchmark::DoNotOptimize(surface.deviations.data());
  }
  state.SetLabel(std::string(ga::name(o.index)));
}
BENCHMARK(BM_PidDavarNoiseFixed)->Arg(kKurtosis)->Arg(kNoiseRatio)->Unit(benchmark::kMillisecond);

using gyronoise::bench::SummaryReporter;

void print_summary(const SummaryReporter& r) {
  const auto trace = ga::adaptive_windows(rate(), kTau0, options(kNoiseRatio));
  std::printf("\nSummary (medians of CPU time), %ld samples, %zu analysis times (noise-ratio):\n",
              kSamples, trace.windows.size());
  for (const long i : {kPaper, kKurtosis, kNoiseRatio}) {
    const std::string arg = "/" + std::to_string(i);
    const double law = r.cpu("BM_PidLaw" + arg), direct = r.cpu("BM_DirectIndexPerWindow" + arg);
    std::printf("  %-12s law %7.3f ms   direct indices %8.2f ms   speed-up %6.1fx\n",
                std::string(ga::name(static_cast<ga::FluctuationIndex>(i))).c_str(), law * 1e3,
                direct * 1e3, direct / law);
  }
}

/// The running and the direct indices must agree before their times mean anything.
void check_agreement() {
  const std::span<const double> y(rate());
  for (const long i : {kPaper, kKurtosis, kNoiseRatio}) {
    const auto o = options(i);
    const auto trace = ga::adaptive_windows(rate(), kTau0, o);
    double worst = 0.0;
    long updates = 0;  // samples entering or leaving the window: the law's work
    for (std::size_t k = 0; k < trace.index.size(); ++k) {
      const auto& w = trace.index_windows[k];
      if (k > 0) {
        const auto& v = trace.index_windows[k - 1];
        updates += std::labs(w.start - v.start) + std::labs(w.start + w.length - v.start - v.length);
      }
      const double direct = ga::fluctuation_index(
          o.index, y.subspan(static_cast<std::size_t>(w.start), static_cast<std::size_t>(w.length)),
          trace.baseline);
      const double scale = o.index == ga::FluctuationIndex::noise_ratio ? 1.0 : std::fabs(direct);
      worst = std::fmax(worst, std::fabs(trace.index[k] - direct) / scale);
    }
    std::printf("%-12s running vs direct index: max relative difference %.2e over %zu windows"
                " (%ld sample updates)\n",
                std::string(ga::name(o.index)).c_str(), worst, trace.index.size(), updates);
  }
}

}  // namespace

int main(int argc, char** argv) {
  // `bench_davar_adaptive --once [digest]`: one BM_PidDavar run (kurtosis) and nothing
  // else, for an instruction count the load does not change (valgrind --tool=callgrind);
  // with `digest`, a digest of every field of the surface too (to compare two builds).
  if ((argc == 2 || argc == 3) && std::string(argv[1]) == "--once") {
    const auto o = options(kKurtosis);
    const auto trace = ga::adaptive_windows(rate(), kTau0, o);
    const auto x = ga::phase_from_rate(rate(), kTau0);
    const auto surface = ga::davar(x, kTau0, gyronoise::units::find_unit("rad/s"), trace.windows, ga::DavarOptions{});
    std::printf("%zu points, %zu point classes", surface.size(), surface.classes.size());
    if (argc == 3 && std::string(argv[2]) == "digest")
      std::printf(", digest %016llx",
                  static_cast<unsigned long long>(gyronoise::bench::surface_digest(surface)));
    std::printf("\n");
    return 0;
  }
  return gyronoise::bench::run_benchmarks(argc, argv, 5, [] { check_agreement(); }, print_summary);
}
