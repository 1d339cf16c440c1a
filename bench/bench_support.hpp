#pragma once
// What the benchmark programs share: a reporter that keeps one figure per benchmark for
// the summary a program prints after the runs (the median with --benchmark_repetitions,
// else the single run), and the main() that sets a default repetition count.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <functional>
#include <map>
#include <string>
#include <vector>

namespace gyronoise::bench {

/// Console output plus the real and CPU time (s) of every benchmark, by its full name.
class SummaryReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const auto& run : runs) {
      const bool single = run.repetitions <= 1 && run.run_type == Run::RT_Iteration;
      if (single || (run.run_type == Run::RT_Aggregate && run.aggregate_name == "median")) {
        const double unit = benchmark::GetTimeUnitMultiplier(run.time_unit);
        seconds[run.run_name.str()] = run.GetAdjustedRealTime() / unit;
        cpu_seconds[run.run_name.str()] = run.GetAdjustedCPUTime() / unit;
      }
    }
  }
  /// Real / CPU time of the benchmark `name` in s; NaN when it did not run (filtered out).
  double get(const std::string& name) const { return find(seconds, name); }
  double cpu(const std::string& name) const { return find(cpu_seconds, name); }
  std::map<std::string, double> seconds, cpu_seconds;

 private:
  static double find(const std::map<std::string, double>& m, const std::string& name) {
    const auto it = m.find(name);
    return it == m.end() ? NAN : it->second;
  }
};

/// A 64-bit FNV-1a digest of a surface's every field (the bytes of each value, padding
/// left out), printed by the `--once` modes: two builds whose digests agree wrote the
/// same surface bit for bit.
template <class Surface>
std::uint64_t surface_digest(const Surface& s) {
  std::uint64_t h = 1469598103934665603ULL;
  auto mix = [&](const auto& v) {
    unsigned char bytes[sizeof v];
    std::memcpy(bytes, &v, sizeof v);
    for (const unsigned char b : bytes) h = (h ^ b) * 1099511628211ULL;
  };
  for (const auto& p : s.all_points()) {
    mix(p.tau_s), mix(p.m), mix(p.n_terms), mix(p.deviation), mix(p.ci_low), mix(p.ci_high);
    mix(p.edf), mix(p.alpha);
  }
  return h;
}

/// main() of a benchmark program: --benchmark_repetitions defaults to `repetitions`
/// (0: Google Benchmark's own default), `before` runs after the arguments are read (the
/// programs check their engine against the reference there), `summary` after the runs.
inline int run_benchmarks(int argc, char** argv, int repetitions, const std::function<void()>& before,
                          const std::function<void(const SummaryReporter&)>& summary) {
  std::vector<char*> args(argv, argv + argc);
  std::string reps = "--benchmark_repetitions=" + std::to_string(repetitions);
  bool has_reps = false;
  for (int i = 1; i < argc; ++i) has_reps |= std::string(argv[i]).starts_with("--benchmark_repetitions");
  if (!has_reps && repetitions > 0) args.insert(args.begin() + 1, reps.data());
  int n = static_cast<int>(args.size());
  benchmark::Initialize(&n, args.data());
  if (benchmark::ReportUnrecognizedArguments(n, args.data())) return 1;
  if (before) before();
  SummaryReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  if (summary) summary(reporter);
  benchmark::Shutdown();
  return 0;
}

}  // namespace gyronoise::bench
