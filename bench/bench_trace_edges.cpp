// Speed of edge detection on a DAVAR trace (analysis/changes.hpp, detect_edges_on_trace):
// the target (docs/changes-davar.md, "Speed") is under 10 ms for a 60,000-point trace.
// The comparison is a plain reference run in the same process: levels from full sorts and
// each edge found by a brute-force search for the split that misplaces the fewest trace
// points about the midpoint (every candidate against every point of the stretch: O(n^2)
// per stretch), then the same smear correction. The benchmark checks that both find the
// same edges and prints the largest difference.
//
//   build/release/bench/bench_trace_edges --benchmark_counters_tabular=true
//
// The trace is what a short-tau DAVAR of white rate noise is: the square root of the
// centred moving mean of y^2 over 1001 samples of a 100 Hz record, one point per sample,
// with the seed's three bursts (40-70, 230-280, 460-510 s) at a variance contrast of 10.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include <benchmark/benchmark.h>
#include <boost/random/mersenne_twister.hpp>
#include <boost/random/normal_distribution.hpp>

#include "gyronoise/analysis/changes.hpp"

namespace {
using namespace gyronoise;
using analysis::DavarTrace;
using analysis::DetectedEdge;

constexpr double kRate = 100.0;
constexpr long kWindow = 1001;
constexpr long kPoints = 60000;

DavarTrace make_trace() {
  const long n = kPoints + kWindow - 1;
  boost::random::mt19937_64 rng(42);
  boost::random::normal_distribution<double> normal(0.0, 1.0);
  std::vector<double> prefix(static_cast<std::size_t>(n) + 1, 0.0);
  for (long i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) / kRate;
    const bool burst = (t >= 40 && t < 70) || (t >= 230 && t < 280) || (t >= 460 && t < 510);
    const double y = (burst ? std::sqrt(10.0) : 1.0) * normal(rng);
    prefix[static_cast<std::size_t>(i) + 1] = prefix[static_cast<std::size_t>(i)] + y * y;
  }
  DavarTrace trace;
  const long half = (kWindow - 1) / 2;
  for (long c = half; c + half < n; ++c) {
    const auto hi = static_cast<std::size_t>(c + half + 1), lo = static_cast<std::size_t>(c - half);
    trace.time_s.push_back((static_cast<double>(c) + 0.5) / kRate);
    trace.value.push_back(std::sqrt((prefix[hi] - prefix[lo]) / static_cast<double>(kWindow)));
    trace.window_s.push_back(static_cast<double>(kWindow) / kRate);
  }
  return trace;
}

// ---- the plain reference ------------------------------------------------------------------

double sorted_median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

double sorted_quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(std::floor(q * static_cast<double>(v.size() - 1)))];
}

double mad_sd(const std::vector<double>& v, double centre) {
  std::vector<double> d;
  for (double x : v) d.push_back(std::fabs(x - centre));
  return 1.482602218505602 * sorted_median(d);
}

/// The split in [from, to] with the fewest points on the wrong side of m (rising: below
/// before it, above after it), by trying every split against every point.
double brute_force_crossing(const DavarTrace& t, const std::vector<double>& x, std::size_t from, std::size_t to,
                            double m, bool rising) {
  std::size_t best = from;
  long fewest = -1;
  for (std::size_t split = from; split <= to; ++split) {
    long wrong = 0;
    for (std::size_t j = from; j <= to; ++j) {
      const bool high = x[j] >= m;
      if ((j < split) == (rising ? high : !high)) ++wrong;
    }
    if (fewest < 0 || wrong < fewest) fewest = wrong, best = split;
  }
  return best > from ? 0.5 * (t.time_s[best - 1] + t.time_s[best]) : t.time_s[best];
}

std::vector<DetectedEdge> reference_detector(const DavarTrace& t) {
  const std::size_t n = t.value.size();
  std::vector<double> x(n);
  for (std::size_t k = 0; k < n; ++k) x[k] = std::log(t.value[k]);
  const double q25 = sorted_quantile(x, 0.25), q06 = sorted_quantile(x, 0.0625);
  double sd = (q25 - q06) / 0.8596307942, centre = q25 + 0.6744897502 * sd;
  std::vector<double> kept;
  for (int i = 0; i < 20; ++i) {
    kept.clear();
    for (double v : x)
      if (v <= centre + 3.0 * sd) kept.push_back(v);
    centre = sorted_median(kept);
    sd = mad_sd(kept, centre);
  }
  const double independent = std::max(2.0, static_cast<double>(kept.size()) / static_cast<double>(kWindow));
  const double bound = sd / std::max(0.5, 1.0 - 1.166 / std::sqrt(independent));
  std::vector<DetectedEdge> edges;
  std::size_t k = 0;
  while (k < n) {
    if (x[k] < centre + 5.0 * bound) {
      ++k;
      continue;
    }
    std::size_t first = k, last = k;
    while (first > 0 && x[first - 1] >= centre + 2.0 * bound) --first;
    while (last + 1 < n && x[last + 1] >= centre + 2.0 * bound) ++last;
    std::vector<double> inner;
    for (std::size_t j = first; j <= last; ++j)
      if (t.time_s[j] >= t.time_s[first] + t.window_s[first] && t.time_s[j] <= t.time_s[last] - t.window_s[last])
        inner.push_back(x[j]);
    const double delta = sorted_median(inner) - centre;
    const double m = centre + 0.5 * delta;
    const double c = std::exp(2.0 * delta);
    const double shift = t.window_s[first] * (0.5 - 1.0 / (1.0 + std::sqrt(c)));
    const std::size_t mid = (first + last) / 2;
    edges.push_back({.time_s = brute_force_crossing(t, x, first, mid, m, true) + shift});
    edges.push_back({.time_s = brute_force_crossing(t, x, mid, last, m, false) - shift});
    k = last + 1;
  }
  return edges;
}

double largest_difference(const std::vector<DetectedEdge>& a, const std::vector<DetectedEdge>& b) {
  if (a.size() != b.size()) return INFINITY;
  double worst = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) worst = std::max(worst, std::fabs(a[i].time_s - b[i].time_s));
  return worst;
}

const DavarTrace& trace() {
  static const DavarTrace t = make_trace();
  return t;
}

void BM_TraceEdges(benchmark::State& state) {
  const DavarTrace& t = trace();
  std::vector<DetectedEdge> edges;
  for (auto _ : state) {
    edges = analysis::detect_edges_on_trace(t, {});
    benchmark::DoNotOptimize(edges.data());
  }
  state.counters["points"] = static_cast<double>(t.value.size());
  state.counters["edges"] = static_cast<double>(edges.size());
}
BENCHMARK(BM_TraceEdges)->Unit(benchmark::kMillisecond);

void BM_TraceEdgesReference(benchmark::State& state) {
  const DavarTrace& t = trace();
  std::vector<DetectedEdge> edges;
  for (auto _ : state) {
    edges = reference_detector(t);
    benchmark::DoNotOptimize(edges.data());
  }
  const auto fast = analysis::detect_edges_on_trace(t, {});
  state.counters["edges"] = static_cast<double>(edges.size());
  state.counters["max_diff_s"] = largest_difference(fast, edges);
  std::printf("edges: fast %zu, reference %zu; largest difference %.4f s\n", fast.size(), edges.size(),
              largest_difference(fast, edges));
}
BENCHMARK(BM_TraceEdgesReference)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
