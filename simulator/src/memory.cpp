#include "gyronoise/simulator/memory.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <optional>
#include <sstream>
#include <string_view>

#include "gyronoise/core/error.hpp"
#include "gyronoise/core/text.hpp"
#include "fft.hpp"

namespace gyronoise::simulator {
namespace {

// Bytes per sample of one axis: the record itself (a double), and the exact flicker's
// peak, three buffers of M complex values with M >= n / 2 (fft.hpp, CausalConvolver).
constexpr long double kRecordBytesPerSample = 8.0L;
// Upper bounds of the small parts, measured with generous margins: one axis's
// generator (streams, six per-sample coefficient buffers of a 4096-sample block, the
// streaming flicker's design), one truth segment with its expected ADEV curve (up to
// 40 octaves) and its share of truth.json as it is built, and a worker thread (8 MiB
// of stack and the 64 MiB of address space glibc reserves for a thread's arena).
constexpr long double kGeneratorBytesPerAxis = 256.0L * 1024;
constexpr long double kTruthBytesPerSegment = 16.0L * 1024;
constexpr long double kBytesPerThread = 72.0L * 1024 * 1024;

bool uses_flicker(const Scenario& s, const AxisSpec& axis) {
  if (axis.coefficients.B > 0.0) return true;
  auto sets_b = [](const CoefficientChange& c) { return c.terms[static_cast<std::size_t>(NoiseTerm::B)].mode == Change::Mode::absolute; };
  return std::any_of(s.bursts.begin(), s.bursts.end(), [&](const VibrationBurst& b) { return sets_b(b.noise); }) ||
         std::any_of(s.steps.begin(), s.steps.end(), [&](const CoefficientStep& st) { return sets_b(st.change); });
}

/// Bytes of the exact flicker's FFT buffers at their peak, for one axis of n samples.
long double exact_flicker_bytes(std::size_t n) {
  const FftShape shape = choose_fft_shape((n + 1) / 2);
  return 3.0L * 16.0L * static_cast<long double>(shape.m);
}

std::uint64_t saturate(long double bytes) {
  return bytes >= 18446744073709551615.0L ? UINT64_MAX : static_cast<std::uint64_t>(bytes);
}

}  // namespace

MemoryNeed memory_needed(const Scenario& s, const MemoryPlan& plan) {
  const std::size_t n = s.sample_count();
  const auto samples = static_cast<long double>(n);
  const auto axes = static_cast<long double>(s.axes.size());
  // Axes generated at once by one run, and whether any of them draws exact flicker.
  const auto workers = static_cast<long double>(
      std::clamp<std::size_t>(static_cast<std::size_t>(std::max(plan.threads, 1)), 1, s.axes.size()));
  std::size_t flicker_axes = 0;
  if (s.flicker == FlickerMethod::exact)
    for (const AxisSpec& a : s.axes) flicker_axes += uses_flicker(s, a) ? 1 : 0;

  long double records = plan.holds_record ? kRecordBytesPerSample * samples * axes : 0.0L;
  long double generation = 0.0L;  // transient, while the axes are generated
  if (flicker_axes > 0) {
    const long double per_axis = exact_flicker_bytes(n);
    // RecordStream keeps each axis's flicker (a third of the peak) until the end.
    generation = plan.holds_record ? std::min(workers, static_cast<long double>(flicker_axes)) * per_axis
                                   : static_cast<long double>(flicker_axes) * per_axis / 3.0L + 2.0L * per_axis / 3.0L;
  }
  const long double after =
      static_cast<long double>(plan.after_bytes_per_sample) * samples + static_cast<long double>(plan.after_bytes);
  std::size_t segments = 0;
  for (const VibrationBurst& b : s.bursts) segments += 4 * (b.axes.empty() ? s.axes.size() : b.axes.size());
  for (const CoefficientStep& st : s.steps) segments += 2 * (st.axes.empty() ? s.axes.size() : st.axes.size());
  segments += s.axes.size();
  const long double fixed = kGeneratorBytesPerAxis * axes + kTruthBytesPerSegment * static_cast<long double>(segments);
  const long double per_run = records + std::max(generation, after) + fixed;
  const auto runs = static_cast<long double>(std::max<std::size_t>(plan.concurrent_runs, 1));
  const long double threads = runs * static_cast<long double>(std::max(plan.threads, 1)) - 1.0L;

  MemoryNeed need;
  need.samples = n;
  need.bytes = saturate(runs * per_run + threads * kBytesPerThread);
  std::ostringstream parts;
  if (runs > 1) parts << plan.concurrent_runs << " runs at once, each ";
  if (plan.holds_record) {
    parts << s.axes.size() << " axis(es) x 8 bytes per sample";
    if (flicker_axes > 0) parts << ", exact flicker ~24 bytes per sample for " << static_cast<std::size_t>(std::min(workers, static_cast<long double>(flicker_axes))) << " axis(es) at once";
  } else {
    parts << s.axes.size() << " axis(es) generated in blocks";
    if (flicker_axes > 0) parts << ", exact flicker of " << flicker_axes << " axis(es) held whole, 8 bytes per sample each, ~16 more while computed";
  }
  if (plan.after_bytes_per_sample > 0) parts << ", " << plan.after_bytes_per_sample << " bytes per sample for the output or analysis";
  need.breakdown = parts.str();
  return need;
}

namespace {

[[noreturn]] void refuse(const Scenario& s, const MemoryNeed& need, const AvailableMemory& available,
                         const std::string& note) {
  throw InputError("a record of " + std::to_string(need.samples) + " samples per axis (duration_s x sample_rate_hz = " +
                       text::number(s.sample_rate_hz) + " Hz) needs " + text::bytes(need.bytes) + " of memory (" +
                       need.breakdown + ") but " + text::bytes(available.bytes) + " are available (limited by " +
                       available.limited_by + ")" + note + "; shorten duration_s or lower sample_rate_hz",
                   {.key = "duration_s", .value = text::number(s.duration_s)});
}

/// The axes whose exact flicker is generated over the whole record, e.g. "x, y".
std::string exact_flicker_axes(const Scenario& s) {
  std::string names;
  if (s.flicker != FlickerMethod::exact) return names;
  for (const AxisSpec& a : s.axes)
    if (uses_flicker(s, a)) names += (names.empty() ? "" : ", ") + a.name;
  return names;
}

}  // namespace

void check_memory(const Scenario& s, const MemoryPlan& plan, const AvailableMemory& available) {
  const MemoryNeed need = memory_needed(s, plan);
  if (need.bytes > available.bytes) refuse(s, need, available, "");
}

RecordHolding choose_record_holding(const Scenario& s, const MemoryPlan& whole, const MemoryPlan& blocks,
                                    const AvailableMemory& available) {
  GYRONOISE_EXPECTS(!blocks.holds_record);
  if (memory_needed(s, whole).bytes <= available.bytes) return RecordHolding::whole;
  const MemoryNeed need = memory_needed(s, blocks);
  if (need.bytes <= available.bytes) return RecordHolding::blocks;
  const std::string axes = exact_flicker_axes(s);
  if (axes.empty()) refuse(s, need, available, ", even generated in blocks and written as it is generated");
  Scenario streaming = s;
  streaming.flicker = FlickerMethod::streaming;
  refuse(s, need, available,
         ", even generated in blocks: the exact flicker generator (flicker: exact, axis " + axes +
             ") computes each axis's whole 1/f sequence at once by FFT; `flicker: streaming` (a bank of "
             "Gauss-Markov processes) would generate it in blocks and need " +
             text::bytes(memory_needed(streaming, blocks).bytes));
}

void check_memory(const Scenario& s, const MemoryPlan& plan) { check_memory(s, plan, available_memory()); }

}  // namespace gyronoise::simulator
