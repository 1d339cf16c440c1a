// Simulator benchmarks (the requirements of docs/performance.md, "Simulator", in brackets):
//  * white + RRW + ramp + quantization, one core           [>= 50 M samples/s]
//  * exact (Kasdin) flicker, 10^7 samples                   [<= 1.5 s; allantools ~6.9 s]
//    with, in the same process, the textbook 2N zero-padded method on Eigen's FFT
//  * streaming flicker                                      [>= 20 M samples/s]
//  * peak memory: exact path                                [<= ~3x the output]
//                 streaming path                            [constant]
//
// Run: build/<dir>/bench/bench_simulator --benchmark_counters_tabular=true
// Rates are per CPU second of the calling thread (robust on a shared machine); the
// flicker benchmarks also report wall seconds ("wall_s"). Memory is measured in a
// forked child (its VmHWM above its RSS at the fork), so benchmarks do not pollute
// each other.
#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <fstream>
#include <string>

#include <sys/wait.h>
#include <unistd.h>

#include "fft.hpp"
#include "flicker.hpp"
#include "gyronoise/simulator/record_stream.hpp"
#include "gyronoise/simulator/simulate.hpp"

using namespace gyronoise;
using namespace gyronoise::simulator;

namespace {

Scenario one_axis(std::size_t samples) {
  Scenario s;
  s.sample_rate_hz = 100;
  s.duration_s = static_cast<double>(samples) / 100.0;
  s.axes = {AxisSpec{}};
  return s;
}

/// The required mix: white rate noise (N), RRW (K), ramp (R) and quantization: the
/// real quantizer on the angle, plus (with_white_angle) the white-angle Q model.
Scenario white_rrw_ramp_quantization(std::size_t samples, bool with_white_angle) {
  Scenario s = one_axis(samples);
  s.axes[0].coefficients.N = 1e-4;
  s.axes[0].coefficients.K = 1e-5;
  s.axes[0].coefficients.R = 1e-7;
  if (with_white_angle) s.axes[0].coefficients.Q = 1e-6;
  s.axes[0].quantizer_step = 1e-6;
  return s;
}

double process_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

long status_kib(const char* key) {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind(key, 0) == 0) return std::stol(line.substr(std::strlen(key)));
  return -1;
}

/// Runs work() in a forked child; returns its peak RSS above its RSS at the start, bytes.
template <class Work>
double peak_extra_bytes(Work work) {
  int fds[2];
  if (pipe(fds) != 0) return -1;
  const pid_t pid = fork();
  if (pid == 0) {
    close(fds[0]);
    const long before = status_kib("VmRSS:");
    work();
    const long peak = status_kib("VmHWM:");
    const double extra = 1024.0 * static_cast<double>(peak - before);
    if (write(fds[1], &extra, sizeof extra) != static_cast<ssize_t>(sizeof extra)) _exit(1);
    _exit(0);
  }
  close(fds[1]);
  double extra = -1;
  if (read(fds[0], &extra, sizeof extra) != static_cast<ssize_t>(sizeof extra)) extra = -1;
  close(fds[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  return extra;
}

}  // namespace

// The whole simulate() call (generation, the output vector, the truth), one thread.
static void BM_WhiteRrwRampQuantization(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const Scenario s = white_rrw_ramp_quantization(n, state.range(1) != 0);
  for (auto _ : state) {
    const auto r = simulate(s);
    benchmark::DoNotOptimize(r.axes[0].values.data());
  }
  state.counters["Msamples_per_s"] =
      benchmark::Counter(static_cast<double>(n) * 1e-6, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_WhiteRrwRampQuantization)
    ->ArgNames({"samples", "white_angle_Q"})
    ->Args({10000000, 0})
    ->Args({10000000, 1})
    ->Unit(benchmark::kMillisecond);

// The generators alone, chunk by chunk into a reused buffer (no record-sized allocation).
static void BM_WhiteRrwRampQuantizationStream(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const Scenario s = white_rrw_ramp_quantization(n, state.range(1) != 0);
  std::vector<std::vector<double>> chunk;
  for (auto _ : state) {
    RecordStream stream(s);
    while (stream.next(1 << 16, chunk) > 0) benchmark::DoNotOptimize(chunk[0].data());
  }
  state.counters["Msamples_per_s"] =
      benchmark::Counter(static_cast<double>(n) * 1e-6, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_WhiteRrwRampQuantizationStream)
    ->ArgNames({"samples", "white_angle_Q"})
    ->Args({10000000, 0})
    ->Args({10000000, 1})
    ->Unit(benchmark::kMillisecond);

// Exact Kasdin flicker of n samples (white input drawn inside), `threads` threads.
static void BM_ExactFlicker(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const int threads = static_cast<int>(state.range(1));
  double wall = 0, cpu = 0;
  for (auto _ : state) {
    NormalSource white(1, 0, StreamTerm::flicker);
    const auto w0 = std::chrono::steady_clock::now();
    const double c0 = process_cpu_seconds();
    const ExactFlicker f(n, white, threads);
    cpu += process_cpu_seconds() - c0;
    wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
    benchmark::DoNotOptimize(f.samples().data());
  }
  const auto it = static_cast<double>(state.iterations());
  state.counters["wall_s"] = wall / it;
  state.counters["cpu_s"] = cpu / it;
}
BENCHMARK(BM_ExactFlicker)
    ->ArgNames({"samples", "threads"})
    ->Args({10000000, 1})
    ->Args({10000000, 2})
    ->Iterations(3)
    ->Unit(benchmark::kMillisecond);

// The reference in the same process: the textbook 2N zero-padded convolution with
// Eigen's FFT (allantools' algorithm with numpy's FFT replaced by Eigen's).
static void BM_ExactFlickerTextbookReference(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  std::vector<double> w(n), h(n);
  NormalSource(1, 0, StreamTerm::flicker).fill(w);
  kasdin_taps(h);
  double wall = 0;
  for (auto _ : state) {
    const auto w0 = std::chrono::steady_clock::now();
    const auto y = causal_convolution_reference(w, h);
    wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
    benchmark::DoNotOptimize(y.data());
  }
  state.counters["wall_s"] = wall / static_cast<double>(state.iterations());
}
BENCHMARK(BM_ExactFlickerTextbookReference)->Arg(10000000)->Iterations(1)->Unit(benchmark::kMillisecond);

static void BM_StreamingFlicker(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  StreamingFlickerOptions o;
  o.max_m = static_cast<long>(n);
  const auto design = design_streaming_flicker(o);
  std::vector<double> chunk(1 << 16);
  for (auto _ : state) {
    StreamingFlicker g(design, NormalSource(1, 0, StreamTerm::flicker));
    for (std::size_t done = 0; done < n; done += chunk.size()) g.generate(chunk);
    benchmark::DoNotOptimize(chunk.data());
  }
  state.counters["sections"] = static_cast<double>(design.poles.size());
  state.counters["Msamples_per_s"] =
      benchmark::Counter(static_cast<double>(n) * 1e-6, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_StreamingFlicker)->Arg(10000000)->Unit(benchmark::kMillisecond);

// Peak memory of simulate() with exact flicker (B only), in units of the output size.
static void BM_ExactPathPeakMemory(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  Scenario s = one_axis(n);
  s.axes[0].coefficients.B = 1e-4;
  double extra = 0;
  for (auto _ : state) extra = peak_extra_bytes([&] { benchmark::DoNotOptimize(simulate(s).axes[0].values.data()); });
  state.counters["peak_MB"] = extra / 1e6;
  state.counters["x_output"] = extra / (8.0 * static_cast<double>(n));
}
BENCHMARK(BM_ExactPathPeakMemory)->Arg(10000000)->Iterations(1)->Unit(benchmark::kMillisecond);

// Peak memory of a streaming-flicker record produced chunk by chunk: constant in n.
static void BM_StreamingPathPeakMemory(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  Scenario s = white_rrw_ramp_quantization(n, true);
  s.axes[0].coefficients.B = 1e-4;
  s.flicker = FlickerMethod::streaming;
  double extra = 0;
  for (auto _ : state)
    extra = peak_extra_bytes([&] {
      RecordStream stream(s);
      std::vector<std::vector<double>> chunk;
      while (stream.next(1 << 16, chunk) > 0) benchmark::DoNotOptimize(chunk[0].data());
    });
  state.counters["peak_MB"] = extra / 1e6;
}
BENCHMARK(BM_StreamingPathPeakMemory)->Arg(1000000)->Arg(10000000)->Arg(100000000)->Iterations(1)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
