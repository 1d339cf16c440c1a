// Penalised segmentation of 60,000 rate samples (10 min at 100 Hz) with three bursts
// (white noise whose standard deviation doubles for 30, 50 and 50 s, the schedule of
// the seed paper's vibration record): segment_record with PELT and with binary
// segmentation at the defaults (blocks of 10 samples, MBIC), against optimal
// partitioning (the O(n^2) recursion PELT prunes) on the same block sequence and cost
// as the in-process reference. Target: under 10 ms per method (issue 11).
//
//   bench_segmentation [--benchmark_repetitions=5]   (5 is the default here)
//
// After the table it prints the medians, the speed-ups, and whether the three
// searches found the same change points (PELT and OP must: PELT is exact).
#include <benchmark/benchmark.h>

#include <boost/random/mersenne_twister.hpp>
#include <boost/random/normal_distribution.hpp>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "gyronoise/analysis/changes.hpp"
#include "segmentation_problem.hpp"
#include "segmentation_search.hpp"

namespace ga = gyronoise::analysis;

namespace {

constexpr long kSamples = 60'000;
constexpr double kTau0 = 0.01;  // s (100 Hz)

/// White noise of 1 unit rms, 2 units on [40, 70), [230, 280) and [460, 510) s.
const std::vector<double>& record() {
  static const std::vector<double> y = [] {
    boost::random::mt19937 gen(20261222u);
    boost::random::normal_distribution<double> normal;
    std::vector<double> v(static_cast<std::size_t>(kSamples));
    for (long i = 0; i < kSamples; ++i) {
      const double t = static_cast<double>(i) * kTau0;
      const bool burst = (t >= 40 && t < 70) || (t >= 230 && t < 280) || (t >= 460 && t < 510);
      v[static_cast<std::size_t>(i)] = (burst ? 2.0 : 1.0) * normal(gen);
    }
    return v;
  }();
  return y;
}

ga::SegmentationOptions options(ga::SegmentationMethod method) {
  ga::SegmentationOptions o;
  o.method = method;
  return o;
}

std::vector<long> g_pelt, g_binseg, g_op;

void BM_Segmentation_Pelt(benchmark::State& state) {
  const auto o = options(ga::SegmentationMethod::pelt);
  for (auto _ : state) {
    auto s = ga::segment_record(record(), kTau0, 0.0, o);
    benchmark::DoNotOptimize(s.edges.data());
    g_pelt = s.change_samples;
  }
}
BENCHMARK(BM_Segmentation_Pelt)->Unit(benchmark::kMillisecond);

/// PELT without the ramp refinement (docs/changes.md "Ramped edges"): the difference
/// to BM_Segmentation_Pelt is what the refinement of the six edges costs.
void BM_Segmentation_PeltAbruptEdges(benchmark::State& state) {
  auto o = options(ga::SegmentationMethod::pelt);
  o.refine_transitions = false;
  for (auto _ : state) {
    auto s = ga::segment_record(record(), kTau0, 0.0, o);
    benchmark::DoNotOptimize(s.edges.data());
  }
}
BENCHMARK(BM_Segmentation_PeltAbruptEdges)->Unit(benchmark::kMillisecond);

void BM_Segmentation_Binseg(benchmark::State& state) {
  const auto o = options(ga::SegmentationMethod::binseg);
  for (auto _ : state) {
    auto s = ga::segment_record(record(), kTau0, 0.0, o);
    benchmark::DoNotOptimize(s.edges.data());
    g_binseg = s.change_samples;
  }
}
BENCHMARK(BM_Segmentation_Binseg)->Unit(benchmark::kMillisecond);

/// The reference: the units and cost prepared as segment_record does, then optimal
/// partitioning (no pruning) over the 6,000 blocks. Edges' intervals are not included.
void BM_Segmentation_OptimalPartitioningReference(benchmark::State& state) {
  const auto o = options(ga::SegmentationMethod::pelt);
  for (auto _ : state) {
    const auto p = ga::detail::prepare_segmentation(record(), o);
    auto part = ga::detail::optimal_partitioning(p.cost, p.units, p.min_segment, p.penalty);
    benchmark::DoNotOptimize(part.changes.data());
    g_op.clear();
    for (long c : part.changes) g_op.push_back(c * p.block);
  }
}
BENCHMARK(BM_Segmentation_OptimalPartitioningReference)->Unit(benchmark::kMillisecond);

class SummaryReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const auto& run : runs) {
      const bool single = run.repetitions <= 1 && run.run_type == Run::RT_Iteration;
      if (single || (run.run_type == Run::RT_Aggregate && run.aggregate_name == "median"))
        seconds[run.run_name.function_name] =
            run.GetAdjustedRealTime() / benchmark::GetTimeUnitMultiplier(run.time_unit);
    }
  }
  std::map<std::string, double> seconds;
};

std::string joined(const std::vector<long>& v) {
  std::string s;
  for (long x : v) s += (s.empty() ? "" : " ") + std::to_string(x);
  return s;
}

void print_summary(const SummaryReporter& r) {
  const auto ms = [&](const char* name) {
    const auto it = r.seconds.find(name);
    return it == r.seconds.end() ? 0.0 : 1e3 * it->second;
  };
  const double pelt = ms("BM_Segmentation_Pelt"), binseg = ms("BM_Segmentation_Binseg"),
               op = ms("BM_Segmentation_OptimalPartitioningReference");
  std::printf("\nSegmentation of %ld samples (6000 blocks of 10), medians:\n", kSamples);
  std::printf("  PELT   %8.3f ms   (target < 10 ms)\n", pelt);
  std::printf("  binseg %8.3f ms\n", binseg);
  std::printf("  OP reference %8.3f ms: PELT %.1fx faster\n", op, pelt > 0 ? op / pelt : 0.0);
  std::printf("  change samples PELT:   %s\n", joined(g_pelt).c_str());
  std::printf("  change samples binseg: %s\n", joined(g_binseg).c_str());
  std::printf("  change samples OP:     %s\n", joined(g_op).c_str());
  std::printf("  PELT equals OP: %s\n", g_pelt == g_op ? "yes" : "NO");
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<char*> args(argv, argv + argc);
  std::string reps = "--benchmark_repetitions=5";
  bool has_reps = false;
  for (int i = 1; i < argc; ++i)
    has_reps |= std::string(argv[i]).starts_with("--benchmark_repetitions");
  if (!has_reps) args.insert(args.begin() + 1, reps.data());
  int n = static_cast<int>(args.size());
  benchmark::Initialize(&n, args.data());
  if (benchmark::ReportUnrecognizedArguments(n, args.data())) return 1;
  SummaryReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  print_summary(reporter);
  benchmark::Shutdown();
  return 0;
}
