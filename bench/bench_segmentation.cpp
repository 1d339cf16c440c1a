// Penalised segmentation of 60,000 rate samples (10 min at 100 Hz) at the defaults
// (blocks of 10 samples, MBIC): segment_record with PELT and with binary segmentation,
// against optimal partitioning (the O(n^2) recursion PELT prunes) on the same block
// sequence and cost as the in-process reference. Target: under 10 ms per method
// (issue 11). Two records:
//  * vibration-like: white noise whose standard deviation doubles for 30, 50 and 50 s
//    (the schedule of the seed paper's vibration record);
//  * static: the seed paper's gyro at rest (N = 1.72 deg/sqrt(h), B = 18.89 deg/h,
//    K = 102.28 deg/h/sqrt(h), in deg/s): white + flicker (a sum of five first-order
//    Markov processes, time constants 0.1-1000 s, a rough 1/f) + random walk. No change:
//    PELT's plain pruning removes nothing there, the worst case of the search.
//
//   bench_segmentation [--benchmark_repetitions=5]   (5 is the default here)
//
// After the table it prints the medians, the speed-ups, and whether the searches found
// the same change points (PELT and OP must: PELT is exact). RefineEdges times the ramp
// refinement of PELT's changes alone (the bounded grid search of segment_record) against
// RefineEdgesReference, the plain search over every grid point, on the same changes; the
// two must give the same fits bit for bit (printed).
#include <benchmark/benchmark.h>

#include "bench_support.hpp"

#include <boost/random/mersenne_twister.hpp>
#include <boost/random/normal_distribution.hpp>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "gyronoise/analysis/changes.hpp"
#include "segmentation_problem.hpp"
#include "segmentation_refine.hpp"
#include "segmentation_search.hpp"

namespace ga = gyronoise::analysis;

namespace {

constexpr long kSamples = 60'000;
constexpr double kTau0 = 0.01;  // s (100 Hz)

/// White noise of 1 unit rms, 2 units on [40, 70), [230, 280) and [460, 510) s.
const std::vector<double>& vibration_record() {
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

/// The seed's gyro at rest in deg/s: white of N / sqrt(tau0) per sample, flicker of
/// about B (five Markov processes of equal variance whose sum has variance B^2), and a
/// random walk of K sqrt(tau0) per step.
const std::vector<double>& static_record() {
  static const std::vector<double> y = [] {
    boost::random::mt19937 gen(20230792u);
    boost::random::normal_distribution<double> normal;
    const double n_white = 1.72 / 60.0, b_flicker = 18.89 / 3600.0, k_walk = 102.28 / 3600.0 / 60.0;
    const double white = n_white / std::sqrt(kTau0), walk_step = k_walk * std::sqrt(kTau0);
    constexpr int kMarkov = 5;
    double markov[kMarkov] = {}, rho[kMarkov], drive[kMarkov];
    for (int j = 0; j < kMarkov; ++j) {
      rho[j] = std::exp(-kTau0 / (0.1 * std::pow(10.0, j)));
      drive[j] = b_flicker / std::sqrt(kMarkov) * std::sqrt(1.0 - rho[j] * rho[j]);
    }
    double walk = 0.0;
    std::vector<double> v(static_cast<std::size_t>(kSamples));
    for (auto& x : v) {
      double flicker = 0.0;
      for (int j = 0; j < kMarkov; ++j) flicker += markov[j] = rho[j] * markov[j] + drive[j] * normal(gen);
      walk += walk_step * normal(gen);
      x = white * normal(gen) + flicker + walk;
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

std::map<std::string, std::vector<long>> g_changes;  // per benchmark name

using Record = const std::vector<double>& (*)();

/// refine = false: PELT without the ramp refinement of each edge (docs/changes.md "Ramped
/// edges"); the difference to the default is what refining the edges costs.
void run_method(benchmark::State& state, const std::string& name, Record record,
                ga::SegmentationMethod method, bool refine = true) {
  auto o = options(method);
  o.refine_transitions = refine;
  for (auto _ : state) {
    auto s = ga::segment_record(record(), kTau0, 0.0, o);
    benchmark::DoNotOptimize(s.edges.data());
    g_changes[name] = s.change_samples;
  }
}

/// The reference: the units and cost prepared as segment_record does, then optimal
/// partitioning (no pruning) over the 6,000 blocks. Edges' intervals are not included.
void run_reference(benchmark::State& state, const std::string& name, Record record) {
  const auto o = options(ga::SegmentationMethod::pelt);
  for (auto _ : state) {
    const auto p = ga::detail::prepare_segmentation(record(), o);
    auto part = ga::detail::optimal_partitioning(p.cost, p.units, p.min_segment, p.penalty);
    benchmark::DoNotOptimize(part.changes.data());
    std::vector<long> c;
    for (long x : part.changes) c.push_back(x * p.block);
    g_changes[name] = c;
  }
}

/// The transition search segment_record uses at the defaults (docs/changes.md "Ramped
/// edges"): 3 s widest ramp at 100 Hz, a grid step of 5 samples, the 95 % cut.
ga::detail::TransitionSearch default_search(const ga::detail::SegmentationProblem& p) {
  return {.block = p.block, .dof = static_cast<double>(p.block - 1), .min_units = p.min_segment,
          .max_width = 300.0, .step = 5.0, .threshold = -2.0 * std::log1p(-0.95)};
}

using Refiner = ga::detail::TransitionFit (*)(std::span<const double>, long, long, long,
                                              const ga::detail::TransitionSearch&);
std::map<std::string, std::vector<double>> g_fits;  // per benchmark name: centre, width, low, high

/// The refinement of each of PELT's changes (found once, outside the timing).
void run_refinement(benchmark::State& state, const std::string& name, Record record, Refiner refine) {
  const auto p = ga::detail::prepare_segmentation(record(), options(ga::SegmentationMethod::pelt));
  const auto part = ga::detail::pelt(p.cost, p.units, p.min_segment, p.penalty, p.prune_constant);
  const auto search = default_search(p);
  for (auto _ : state) {
    std::vector<double> fits;
    for (std::size_t k = 0; k < part.changes.size(); ++k) {
      const long lo = k == 0 ? 0 : part.changes[k - 1], at = part.changes[k];
      const long hi = k + 1 == part.changes.size() ? p.units : part.changes[k + 1];
      const auto f = refine(p.unit_levels, lo, at, hi, search);
      fits.insert(fits.end(), {f.centre, f.width, f.low, f.high});
    }
    benchmark::DoNotOptimize(fits.data());
    g_fits[name] = fits;
  }
}

void register_benchmarks() {
  for (const auto& entry : {std::pair<std::string, Record>{"vibration", vibration_record},
                            std::pair<std::string, Record>{"static", static_record}}) {
    const std::string& label = entry.first;
    const Record record = entry.second;  // a plain variable: lambdas capture it everywhere
    const std::string pelt = "Pelt/" + label, binseg = "Binseg/" + label,
                      op = "OptimalPartitioningReference/" + label,
                      abrupt = "PeltAbruptEdges/" + label;
    benchmark::RegisterBenchmark(pelt.c_str(), [=](benchmark::State& st) {
      run_method(st, pelt, record, ga::SegmentationMethod::pelt);
    })->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(abrupt.c_str(), [=](benchmark::State& st) {
      run_method(st, abrupt, record, ga::SegmentationMethod::pelt, false);
    })->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(binseg.c_str(), [=](benchmark::State& st) {
      run_method(st, binseg, record, ga::SegmentationMethod::binseg);
    })->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(op.c_str(), [=](benchmark::State& st) {
      run_reference(st, op, record);
    })->Unit(benchmark::kMillisecond);
  }
  benchmark::RegisterBenchmark("RefineEdges/vibration", [](benchmark::State& st) {
    run_refinement(st, "RefineEdges/vibration", vibration_record, ga::detail::fit_transition);
  })->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("RefineEdgesReference/vibration", [](benchmark::State& st) {
    run_refinement(st, "RefineEdgesReference/vibration", vibration_record, ga::detail::fit_transition_reference);
  })->Unit(benchmark::kMillisecond);
}

using gyronoise::bench::SummaryReporter;

std::string joined(const std::vector<long>& v) {
  std::string s;
  for (long x : v) s += (s.empty() ? "" : " ") + std::to_string(x);
  return s;
}

void print_summary(const SummaryReporter& r) {
  const auto ms = [&](const std::string& name) {
    const auto it = r.seconds.find(name);
    return it == r.seconds.end() ? 0.0 : 1e3 * it->second;
  };
  const auto cpu_ms = [&](const std::string& name) { return 1e3 * r.cpu(name); };
  std::printf("\nSegmentation of %ld samples (6000 blocks of 10), medians:\n", kSamples);
  for (const auto& [rec, record] : {std::pair<const char*, Record>{"vibration", vibration_record},
                                    std::pair<const char*, Record>{"static", static_record}}) {
    const std::string pelt = std::string("Pelt/") + rec, binseg = std::string("Binseg/") + rec,
                      op = std::string("OptimalPartitioningReference/") + rec;
    std::printf(" %s record:\n", rec);
    std::printf("  PELT   %8.3f ms wall, %8.3f ms CPU   (target < 10 ms)\n", ms(pelt), cpu_ms(pelt));
    std::printf("  binseg %8.3f ms wall, %8.3f ms CPU\n", ms(binseg), cpu_ms(binseg));
    std::printf("  OP reference %8.3f ms: PELT %.1fx faster\n", ms(op),
                ms(pelt) > 0 ? ms(op) / ms(pelt) : 0.0);
    std::printf("  change samples PELT:   %s\n", joined(g_changes[pelt]).c_str());
    std::printf("  change samples binseg: %s\n", joined(g_changes[binseg]).c_str());
    std::printf("  change samples OP:     %s\n", joined(g_changes[op]).c_str());
    std::printf("  PELT equals OP: %s\n", g_changes[pelt] == g_changes[op] ? "yes" : "NO");
    const auto p = ga::detail::prepare_segmentation(record(), options(ga::SegmentationMethod::pelt));
    ga::detail::PeltStats st;
    ga::detail::pelt(p.cost, p.units, p.min_segment, p.penalty, p.prune_constant, &st);
    const double op_evaluations = 0.5 * static_cast<double>(p.units) * static_cast<double>(p.units);
    std::printf("  PELT cost evaluations %ld (OP about %.0f), parked %ld, unparked %ld\n",
                st.evaluations, op_evaluations, st.parked, st.unparked);
  }
  const double fast = ms("RefineEdges/vibration"), plain = ms("RefineEdgesReference/vibration");
  if (fast > 0 && plain > 0) {
    const auto stats = ga::detail::transition_search_stats();
    std::printf(" ramp refinement of PELT's changes (vibration record):\n");
    std::printf("  bounded grid search %8.3f ms wall (%.3f CPU), plain search (reference) %8.3f ms wall (%.3f CPU): "
                "%.1fx faster in CPU\n", fast, cpu_ms("RefineEdges/vibration"), plain, cpu_ms("RefineEdgesReference/vibration"),
                cpu_ms("RefineEdges/vibration") > 0 ? cpu_ms("RefineEdgesReference/vibration") / cpu_ms("RefineEdges/vibration") : 0.0);
    std::printf("  same fits bit for bit: %s; grid points evaluated %ld, skipped %ld (all runs)\n",
                g_fits["RefineEdges/vibration"] == g_fits["RefineEdgesReference/vibration"] ? "yes" : "NO",
                stats.evaluated, stats.skipped);
    std::printf("  edges (s): ");
    const auto& f = g_fits["RefineEdges/vibration"];
    for (std::size_t i = 0; i + 3 < f.size(); i += 4)
      std::printf("%.2f [%.2f, %.2f]%s", f[i] * kTau0, f[i + 2] * kTau0, f[i + 3] * kTau0, i + 4 < f.size() ? ", " : "\n");
  }
}

}  // namespace

int main(int argc, char** argv) {
  register_benchmarks();
  return gyronoise::bench::run_benchmarks(argc, argv, 5, {}, print_summary);
}
