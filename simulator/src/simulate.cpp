#include "gyronoise/simulator/simulate.hpp"

#include <algorithm>
#include <cstdint>
#include <optional>
#include <string>
#include <unordered_map>
#include <utility>

#include "axis_generator.hpp"
#include "gyronoise/core/error.hpp"
#include "gyronoise/core/system_memory.hpp"
#include "gyronoise/simulator/expected.hpp"
#include "gyronoise/simulator/memory.hpp"
#include "gyronoise/simulator/record_stream.hpp"
#include "gyronoise/simulator/version.hpp"
#include "parallel.hpp"

namespace gyronoise::simulator {
namespace {

/// The scenario as run: the options' overrides applied, then validated.
Scenario effective_scenario(const Scenario& scenario, const SimulateOptions& options) {
  if (options.threads < 1)
    throw InputError("must be >= 1", {.source = "simulate options", .key = "threads", .value = std::to_string(options.threads)});
  Scenario s = scenario;
  if (options.seed) s.seed = *options.seed;
  if (options.duration_s) s.duration_s = *options.duration_s;
  s.validate();
  return s;
}

std::vector<std::string> affected_axes(const Scenario& s, const VibrationBurst& b) {
  if (!b.axes.empty()) return b.axes;
  std::vector<std::string> all;
  for (const AxisSpec& a : s.axes) all.push_back(a.name);
  return all;
}

TruthSegment truth_segment(const Scenario& s, const AxisSpec& spec, const detail::AxisSchedule& schedule,
                           const detail::ScheduleSegment& seg, const std::optional<StreamingFlickerDesign>& streaming) {
  TruthSegment t;
  t.start_s = seg.start_s;
  t.end_s = seg.end_s;
  for (NoiseTerm term : kAllTerms) t.coefficients[term] = seg.levels[static_cast<std::size_t>(term)];
  t.gauss_markov = {seg.levels[detail::kGaussMarkovLevel], spec.gauss_markov.correlation_time};
  t.stationary = seg.stationary;
  t.in_burst = seg.burst >= 0;
  if (t.in_burst) {
    const detail::AxisBurst& b = schedule.bursts()[static_cast<std::size_t>(seg.burst)];
    t.vibration_amplitude = seg.burst_weight * b.vibration.amplitude;
    t.vibration_frequency_hz = b.vibration.frequency_hz;
  }
  if (!seg.stationary) return t;
  ExpectedTerms terms;
  terms.coefficients = t.coefficients;
  terms.gauss_markov = t.gauss_markov;
  terms.quantizer_step = spec.quantizer_step;
  terms.sinusoids = spec.vibration;
  if (t.in_burst) terms.sinusoids.push_back({t.vibration_frequency_hz, t.vibration_amplitude, 0.0});
  const auto samples = static_cast<long>(seg.end - seg.begin);
  if (streaming && t.coefficients.B > 0.0) terms.streaming_flicker = *streaming;
  if (!streaming) terms.kasdin_record = KasdinRecordSpan{static_cast<long>(seg.begin), samples};
  t.expected_adev = expected_adev_octaves(terms, 1.0 / s.sample_rate_hz, samples / 4);
  return t;
}

/// The phase of every (burst, axis) pair, as truth.json lists them: for each burst, one
/// per axis of its `axes` (in that order; all axes in scenario order when empty). Each
/// axis's phases are drawn once (burst_phases), not once per burst.
std::vector<std::vector<double>> burst_phase_table(const Scenario& s, const std::vector<std::vector<std::string>>& axes_of) {
  std::unordered_map<std::string, std::size_t> index;
  for (std::size_t a = 0; a < s.axes.size(); ++a) index.emplace(s.axes[a].name, a);
  // slots[a]: (burst, position in that burst's axis list) for every burst acting on axis a.
  std::vector<std::vector<std::pair<std::size_t, std::size_t>>> slots(s.axes.size());
  std::vector<std::vector<double>> table(s.bursts.size());
  for (std::size_t i = 0; i < s.bursts.size(); ++i) {
    table[i].resize(axes_of[i].size());
    for (std::size_t j = 0; j < axes_of[i].size(); ++j) slots[index.at(axes_of[i][j])].push_back({i, j});
  }
  for (std::size_t a = 0; a < s.axes.size(); ++a) {
    if (slots[a].empty()) continue;
    const std::vector<double> phases = detail::burst_phases(s, a);
    for (const auto& [burst, position] : slots[a]) table[burst][position] = phases[burst];
  }
  return table;
}

Truth truth_of(const Scenario& s) {
  Truth truth;
  truth.scenario_name = s.name;
  truth.generator_version = std::string(generator_version());
  truth.seed = s.seed;
  truth.sample_rate_hz = s.sample_rate_hz;
  truth.duration_s = s.duration_s;
  truth.flicker_method = s.flicker == FlickerMethod::exact ? "exact" : "streaming";
  truth.axis_correlation = s.axis_correlation;
  // One design for every segment (designing it costs an eigendecomposition).
  std::optional<StreamingFlickerDesign> streaming;
  if (s.flicker == FlickerMethod::streaming) streaming = detail::streaming_design_for(s.sample_count());
  for (std::size_t a = 0; a < s.axes.size(); ++a) {
    const AxisSpec& spec = s.axes[a];
    const detail::AxisSchedule schedule(s, a, detail::burst_phases(s, a));
    AxisTruth axis;
    axis.name = spec.name;
    axis.bias = spec.bias;
    axis.quantizer_step = spec.quantizer_step;
    axis.vibration = spec.vibration;
    for (const detail::ScheduleSegment& seg : schedule.segments())
      axis.segments.push_back(truth_segment(s, spec, schedule, seg, streaming));
    truth.axes.push_back(std::move(axis));
  }
  std::vector<std::vector<std::string>> axes_of;
  for (const VibrationBurst& b : s.bursts) axes_of.push_back(affected_axes(s, b));
  std::vector<std::vector<double>> phases = burst_phase_table(s, axes_of);
  for (std::size_t i = 0; i < s.bursts.size(); ++i) {
    const VibrationBurst& b = s.bursts[i];
    TruthBurst tb;
    tb.start_s = b.start_s;
    tb.end_s = b.start_s + b.duration_s;
    tb.frequency_hz = b.vibration.frequency_hz;
    tb.amplitude = b.vibration.amplitude;
    tb.ramp_s = b.ramp_s;
    tb.axes = std::move(axes_of[i]);
    tb.phase_rad = std::move(phases[i]);
    truth.bursts.push_back(std::move(tb));
  }
  return truth;
}

/// Sizes a record's sample vector. Its pages are advised as transparent huge pages
/// before they are first touched (core/system_memory.hpp: with 4 KiB pages, the page
/// faults of a 10^7-sample record cost as much as generating it on this machine).
void allocate_record(std::vector<double>& values, std::size_t n) {
  values.reserve(n);
  system::advise_huge_pages(values.data(), n * sizeof(double));
  values.resize(n);
}

/// Threads for each axis's FFTs when `threads` workers share `axes` axes.
int fft_threads(int threads, std::size_t axes) {
  return std::max(1, threads / static_cast<int>(std::max<std::size_t>(axes, 1)));
}

}  // namespace

Truth make_truth(const Scenario& scenario, const SimulateOptions& options) {
  return truth_of(effective_scenario(scenario, options));
}

SimulationResult simulate(const Scenario& scenario, const SimulateOptions& options) {
  const Scenario s = effective_scenario(scenario, options);
  if (options.check_memory) check_memory(s, MemoryPlan{.threads = options.threads});
  const std::size_t n = s.sample_count();
  SimulationResult result;
  result.axes.resize(s.axes.size());
  const int per_axis = fft_threads(options.threads, s.axes.size());
  // One worker per range of axes; each axis is generated by exactly one worker, from
  // its own streams, so the samples do not depend on the partition.
  detail::parallel_ranges(s.axes.size(), options.threads, [&](std::size_t begin, std::size_t end, std::size_t) {
    for (std::size_t a = begin; a < end; ++a) {
      detail::AxisGenerator generator(s, a, per_axis);
      TimeSeries& ts = result.axes[a];
      allocate_record(ts.values, n);
      generator.fill(ts.values);
      ts.sample_interval_s = 1.0 / s.sample_rate_hz;
      ts.kind = SampleKind::rate;
      ts.name = s.axes[a].name;
    }
  });
  result.truth = truth_of(s);
  return result;
}

// --- RecordStream -------------------------------------------------------------------

struct RecordStream::Impl {
  Scenario scenario;
  int threads = 1;
  std::vector<std::unique_ptr<detail::AxisGenerator>> generators;
  std::vector<std::string> names;
  Truth truth;
  std::size_t position = 0;
};

RecordStream::RecordStream(const Scenario& scenario, const SimulateOptions& options) : impl_(std::make_unique<Impl>()) {
  impl_->scenario = effective_scenario(scenario, options);
  if (options.check_memory) check_memory(impl_->scenario, MemoryPlan{.threads = options.threads, .holds_record = false});
  impl_->threads = options.threads;
  const Scenario& s = impl_->scenario;
  impl_->generators.resize(s.axes.size());
  const int per_axis = fft_threads(options.threads, s.axes.size());
  detail::parallel_ranges(s.axes.size(), options.threads, [&](std::size_t begin, std::size_t end, std::size_t) {
    for (std::size_t a = begin; a < end; ++a) impl_->generators[a] = std::make_unique<detail::AxisGenerator>(s, a, per_axis);
  });
  for (const AxisSpec& a : s.axes) impl_->names.push_back(a.name);
  impl_->truth = truth_of(s);
}

RecordStream::~RecordStream() = default;
RecordStream::RecordStream(RecordStream&&) noexcept = default;
RecordStream& RecordStream::operator=(RecordStream&&) noexcept = default;

std::size_t RecordStream::axis_count() const { return impl_->generators.size(); }
std::size_t RecordStream::sample_count() const { return impl_->scenario.sample_count(); }
std::size_t RecordStream::position() const { return impl_->position; }
double RecordStream::sample_rate_hz() const { return impl_->scenario.sample_rate_hz; }
const std::vector<std::string>& RecordStream::axis_names() const { return impl_->names; }
const Truth& RecordStream::truth() const { return impl_->truth; }

std::size_t RecordStream::next(std::size_t max_samples, std::vector<std::vector<double>>& axes) {
  const std::size_t count = std::min(max_samples, sample_count() - impl_->position);
  axes.resize(axis_count());
  detail::parallel_ranges(axis_count(), impl_->threads, [&](std::size_t begin, std::size_t end, std::size_t) {
    for (std::size_t a = begin; a < end; ++a) {
      axes[a].resize(count);
      impl_->generators[a]->fill(axes[a]);
    }
  });
  impl_->position += count;
  return count;
}

}  // namespace gyronoise::simulator
