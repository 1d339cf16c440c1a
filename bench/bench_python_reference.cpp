// The C++ side of bench/python_vs_cpp.py: the work the Python module's allan() and
// simulate() do, called from C++, so that the script can time both in one run and
// print the module's overhead (README.md "Python module", docs/performance.md "Python
// module"). Run alone it prints the Google Benchmark table:
//
//   bench_python_reference [--benchmark_filter=...] [--benchmark_format=json]
//
// BM_AllanOadevOctave: 1e7 white rate samples in memory (bench_white_rate.hpp, the
// record bench_allan times), then what gyronoise.allan(y, rate=100) runs: the variation
// check, the phase, and the Allan engine (estimates, noise identification, EDF and
// intervals) for OADEV at octave taus, one thread.
// BM_DeviationsOadevOctave: what gyronoise.deviations(y, rate=100) runs on the same
// samples: the variation check, the phase, the octave factors and the cache-blocked batch
// (analysis::variances), no noise identification or intervals.
// BM_SimulatePaper: what gyronoise.simulate("scenarios/pid_davar_paper_static.yaml")
// runs: the scenario file read, the 600 s record simulated, the truth as JSON text.
// The scenario is read relative to the working directory (run it from the source tree,
// as the script does), or from the path in GYRONOISE_BENCH_SCENARIO.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <string>
#include <vector>

#include "bench_white_rate.hpp"
#include "gyronoise/analysis/allan.hpp"
#include "gyronoise/analysis/estimators.hpp"
#include "gyronoise/analysis/phase.hpp"
#include "gyronoise/analysis/tau_grid.hpp"
#include "gyronoise/core/units.hpp"
#include "gyronoise/io/scenario_yaml.hpp"
#include "gyronoise/io/truth_json.hpp"
#include "gyronoise/simulator/simulate.hpp"

namespace ga = gyronoise::analysis;

namespace {

constexpr double kTau0 = gyronoise::bench::kWhiteRateTau0;

/// White rate noise (bench_white_rate.hpp), fixed seed.
const std::vector<double>& rate() { return gyronoise::bench::white_rate(); }

void BM_AllanOadevOctave(benchmark::State& state) {
  const auto& y = rate();
  const ga::AllanOptions options;  // octave, 0.683, automatic noise id, one thread
  const auto& unit = gyronoise::units::find_unit("rad/s");
  for (auto _ : state) {
    ga::check_record_varies(y, gyronoise::SampleKind::rate, "array", "data");
    const auto x = ga::phase_from_rate(y, kTau0);
    auto curve = ga::allan(ga::Estimator::oadev, x, kTau0, unit, options);
    benchmark::DoNotOptimize(curve.points.data());
  }
}

void BM_DeviationsOadevOctave(benchmark::State& state) {
  const auto& y = rate();
  ga::TauGrid octave;
  for (auto _ : state) {
    ga::check_record_varies(y, gyronoise::SampleKind::rate, "array", "data");
    const auto x = ga::phase_from_rate(y, kTau0);
    const auto ms = ga::averaging_factors(octave, kTau0, ga::Estimator::oadev, static_cast<long>(x.size()));
    auto estimates = ga::variances(ga::Estimator::oadev, x, kTau0, ms);
    benchmark::DoNotOptimize(estimates.data());
  }
}

void BM_SimulatePaper(benchmark::State& state) {
  const char* chosen = std::getenv("GYRONOISE_BENCH_SCENARIO");
  const std::string path = chosen ? chosen : "scenarios/pid_davar_paper_static.yaml";
  for (auto _ : state) {
    const auto scenario = gyronoise::io::read_scenario_file(path);
    auto run = gyronoise::simulator::simulate(scenario);
    auto truth = gyronoise::io::truth_to_json(run.truth);
    benchmark::DoNotOptimize(run.axes.data());
    benchmark::DoNotOptimize(truth.data());
  }
}

}  // namespace

BENCHMARK(BM_AllanOadevOctave)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_DeviationsOadevOctave)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_SimulatePaper)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_MAIN();
