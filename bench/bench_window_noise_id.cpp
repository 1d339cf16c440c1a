// The noise type of every DAVAR point (analysis/src/window_noise_id.hpp) on the seed
// paper's record size: 60,000 samples at 100 Hz, fixed windows L = 1001 and 3001 at every
// sample (step 1), octave factors to floor(L / 3), the default (automatic) policy, OADEV.
// The fast path (running sums over the record) against the reference (each window's
// phase handed to identify_alphas_carried) in the same process; the reference also at
// step 10 (its time x 10 estimates step 1); the fast path at step 10 too, which
// separates its per-sample sweeps from its per-window work. Their alphas are compared
// point by point.
//
//   bench_window_noise_id [--benchmark_repetitions=5]
#include <benchmark/benchmark.h>

#include <boost/random/mersenne_twister.hpp>
#include <boost/random/normal_distribution.hpp>
#include <cstdio>
#include <vector>

#include "gyronoise/analysis/davar.hpp"
#include "gyronoise/analysis/noise_id.hpp"
#include "window_noise_id.hpp"

namespace ga = gyronoise::analysis;

namespace {

constexpr long kSamples = 60'000;

/// A MEMS-like rate record as phase (tau0 = 1 unit): white rate noise (angle random
/// walk), a random walk of the rate (rate random walk), white angle noise
/// (quantisation) and a bias, fixed seed.
const std::vector<double>& phase() {
  static const std::vector<double> x = [] {
    boost::random::mt19937 gen(20261222u);
    boost::random::normal_distribution<double> normal(0.0, 1.0);
    std::vector<double> out(kSamples + 1, 0.0);
    double rate_walk = 0.0, angle = 0.0;
    for (long i = 0; i < kSamples; ++i) {
      rate_walk += 2e-3 * normal(gen);
      angle += 5.0 + normal(gen) + rate_walk;
      out[static_cast<std::size_t>(i) + 1] = angle + 0.3 * normal(gen);
    }
    return out;
  }();
  return x;
}

struct Layout {
  std::vector<ga::DavarWindow> windows;
  std::vector<long> ms;
  std::vector<std::size_t> first_point{0};
};

Layout layout(long length, long step) {
  Layout l;
  for (long m = 1; m <= length / 3; m *= 2) l.ms.push_back(m);
  for (long s = 0; s + length <= kSamples; s += step) {
    l.windows.push_back({s + length / 2, s, length});
    l.first_point.push_back(l.first_point.back() + l.ms.size());
  }
  return l;
}

void BM_Fast(benchmark::State& state) {
  const Layout l = layout(state.range(0), state.range(1));
  for (auto _ : state) {
    auto a = ga::detail::window_alphas(phase(), l.windows, l.ms, l.first_point, ga::Estimator::oadev, {}, 1);
    benchmark::DoNotOptimize(a.data());
  }
  state.counters["windows"] = static_cast<double>(l.windows.size());
  state.counters["points"] = static_cast<double>(l.first_point.back());
}

void BM_Reference(benchmark::State& state) {
  const Layout l = layout(state.range(0), state.range(1));
  for (auto _ : state) {
    auto a = ga::detail::window_alphas_reference(phase(), l.windows, l.ms, l.first_point, ga::Estimator::oadev, {});
    benchmark::DoNotOptimize(a.data());
  }
  state.counters["windows"] = static_cast<double>(l.windows.size());
}

/// Fast against reference on every point of the step-1 surfaces (the comparison the
/// tests make, here on the benchmark's own record).
void compare() {
  for (long length : {1001L, 3001L}) {
    const Layout l = layout(length, 1);
    const auto fast = ga::detail::window_alphas(phase(), l.windows, l.ms, l.first_point, ga::Estimator::oadev, {}, 1);
    const auto reference =
        ga::detail::window_alphas_reference(phase(), l.windows, l.ms, l.first_point, ga::Estimator::oadev, {});
    long differing = 0;
    for (std::size_t k = 0; k < fast.size(); ++k) differing += fast[k] != reference[k];
    std::printf("L = %ld, step 1: %zu windows, %zu points, %ld differ between fast and reference\n", length,
                l.windows.size(), fast.size(), differing);
  }
}

}  // namespace

BENCHMARK(BM_Fast)->Args({1001, 1})->Args({3001, 1})->Args({1001, 10})->Args({3001, 10})
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Reference)->Args({1001, 10})->Args({3001, 10})->Args({1001, 1})->Args({3001, 1})
    ->Unit(benchmark::kMillisecond)->Iterations(1);

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  compare();
  return 0;
}
