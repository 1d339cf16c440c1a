// Speed of the Monte Carlo validation: the target (docs/validation.md, "Speed") is 1000 trials of the 600 s,
// 100 Hz static scenario (simulate, OADEV octave, ceres fit) in at most 30 s on the
// 2-core machine. Each benchmark reports trials/s; 1000 / (trials/s) is the figure to
// compare with 30 s. The stage benchmarks show where a trial's time goes.
//
//   build/release/bench/bench_validation --benchmark_counters_tabular=true
//
// The scenario is the seed paper's static gyro as in scenarios/pid_davar_paper_static.yaml
// (N = 1.72 deg/sqrt(h), B = 18.89 deg/h, K = 102.28 deg/h^1.5, 100 Hz, 600 s), built
// here so that the benchmark does not depend on the working directory.
#include <benchmark/benchmark.h>

#include "gyronoise/analysis/allan.hpp"
#include "gyronoise/analysis/fit.hpp"
#include "gyronoise/analysis/phase.hpp"
#include "gyronoise/core/units.hpp"
#include "gyronoise/simulator/simulate.hpp"
#include "gyronoise/validation/monte_carlo.hpp"

namespace {
using namespace gyronoise;

simulator::Scenario paper_static() {
  simulator::Scenario s;
  s.name = "pid_davar_paper_static";
  s.sample_rate_hz = 100.0;
  s.duration_s = 600.0;
  s.seed = 1;
  s.axes[0].coefficients.N = units::arw_from_deg_per_sqrt_h(1.72);
  s.axes[0].coefficients.B = units::bias_from_deg_per_h(18.89);
  s.axes[0].coefficients.K = units::rrw_from_deg_per_h_sqrt_h(102.28);
  return s;
}

void BM_ValidationCeres(benchmark::State& state) {
  const auto scenario = paper_static();
  validation::ValidationOptions options;
  options.trials = 40;
  options.threads = static_cast<int>(state.range(0));
  options.methods = {analysis::FitMethod::ceres};
  options.keep_trials = false;
  for (auto _ : state) {
    options.seed += 1;  // fresh trials each iteration
    benchmark::DoNotOptimize(validation::run_validation(scenario, options));
  }
  state.counters["trials"] = benchmark::Counter(static_cast<double>(options.trials * state.iterations()),
                                                benchmark::Counter::kIsRate);
}
BENCHMARK(BM_ValidationCeres)->Arg(1)->Arg(2)->ArgName("threads")->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_StageSimulate(benchmark::State& state) {
  const auto scenario = paper_static();
  std::uint64_t seed = 1;
  for (auto _ : state) {
    simulator::SimulateOptions o;
    o.seed = ++seed;
    benchmark::DoNotOptimize(simulator::simulate(scenario, o));
  }
}
BENCHMARK(BM_StageSimulate)->Unit(benchmark::kMillisecond);

void BM_StageOadevOctave(benchmark::State& state) {
  const auto sim = simulator::simulate(paper_static());
  const double tau0 = sim.axes[0].sample_interval_s;
  for (auto _ : state) {
    const auto x = analysis::phase_from_rate(sim.axes[0].values, tau0);
    benchmark::DoNotOptimize(analysis::allan(analysis::Estimator::oadev, x, tau0, {}));
  }
}
BENCHMARK(BM_StageOadevOctave)->Unit(benchmark::kMillisecond);

void BM_StageFit(benchmark::State& state) {
  const auto sim = simulator::simulate(paper_static());
  const double tau0 = sim.axes[0].sample_interval_s;
  const auto x = analysis::phase_from_rate(sim.axes[0].values, tau0);
  const analysis::FitInput input =
      analysis::fit_input(analysis::allan(analysis::Estimator::oadev, x, tau0, sim.axes[0].rate_unit(), {}));
  analysis::FitOptions options;
  options.method = static_cast<analysis::FitMethod>(state.range(0));
  for (auto _ : state) benchmark::DoNotOptimize(analysis::fit(input, options));
  state.SetLabel(std::string(analysis::name(options.method)));
}
BENCHMARK(BM_StageFit)->DenseRange(0, 4)->ArgName("method")->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
