#include "gyronoise/validation/dynamic_study.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <mutex>
#include <thread>

#include "gyronoise/analysis/davar.hpp"
#include "gyronoise/analysis/davar_tracks.hpp"
#include "gyronoise/analysis/phase.hpp"
#include "gyronoise/core/error.hpp"
#include "gyronoise/core/text.hpp"
#include "gyronoise/simulator/memory.hpp"
#include "gyronoise/simulator/simulate.hpp"
#include "gyronoise/validation/monte_carlo.hpp"
#include "gyronoise/validation/seeds.hpp"
#include "scenario_axis.hpp"
#include "trial_pool.hpp"

namespace gyronoise::validation {
namespace {

constexpr const char* kOptionsSource = "dynamic study options";
constexpr const char* kMethodForms = "davar:L (L odd, e.g. davar:1001), davar:adaptive, pelt, binseg";

InputError option_error(const std::string& key, const std::string& value, const std::string& rule) {
  return InputError(rule, {.source = kOptionsSource, .key = key, .value = value});
}

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

std::vector<double> rate_in_si(const TimeSeries& series) {
  GYRONOISE_EXPECTS(series.kind == SampleKind::rate);
  std::vector<double> rate = series.values;
  if (series.unit.to_si != 1.0)
    for (double& v : rate) v *= series.unit.to_si;
  return rate;
}

// ---- what every trial shares -----------------------------------------------------

struct StudyPlan {
  const simulator::Scenario& scenario;
  const DynamicStudyOptions& options;
  std::size_t axis_index = 0;
  const std::vector<ReferenceEdge>& reference;
  double duration_s = 0.0;
  long step_samples = 1;
  long track_stride = 10;
};

/// One record's rate (SI) and phase.
struct TrialRecordData {
  std::vector<double> rate;
  std::vector<double> phase;
  double tau0 = 0.0;
};

// ---- DAVAR methods -----------------------------------------------------------------

/// The trace of a DAVAR method: the overlapping deviation at tau0 of each window, at the
/// middle of the window's span (t = (start + L / 2) tau0, as window_estimates places it),
/// with the window's length. docs/dynamic-validation.md, "The trace".
analysis::DavarTrace short_tau_trace(const TrialRecordData& data, std::span<const analysis::DavarWindow> windows) {
  analysis::DavarOptions o;
  o.estimator = analysis::Estimator::oadev;
  o.taus.kind = analysis::TauGrid::Kind::list;
  o.taus.taus_s = {data.tau0};
  const analysis::DavarSurface surface =
      analysis::davar(data.phase, data.tau0, units::si_unit(units::Dimension::rate), windows, o);
  analysis::DavarTrace trace;
  trace.time_s.reserve(windows.size());
  trace.value.reserve(windows.size());
  trace.window_s.reserve(windows.size());
  for (std::size_t k = 0; k < surface.windows.size(); ++k) {
    const analysis::DavarWindow& w = surface.windows[k];
    GYRONOISE_EXPECTS(surface.count(k) > 0);
    trace.time_s.push_back((static_cast<double>(w.start) + 0.5 * static_cast<double>(w.length)) * data.tau0);
    trace.value.push_back(surface.deviation(k, 0));
    trace.window_s.push_back(static_cast<double>(w.length) * data.tau0);
  }
  return trace;
}

/// The tracks of every stride-th window (the octave grid; the fit of davar_tracks.hpp).
std::vector<WindowEstimate> tracked_windows(const TrialRecordData& data, std::span<const analysis::DavarWindow> windows,
                                            long stride, const std::vector<NoiseTerm>& terms) {
  std::vector<analysis::DavarWindow> chosen;
  for (std::size_t k = 0; k < windows.size(); k += static_cast<std::size_t>(stride)) chosen.push_back(windows[k]);
  analysis::DavarOptions o;  // octave grid, stopping at L / 3 (the seed's Eq. 14)
  const analysis::DavarSurface surface =
      analysis::davar(data.phase, data.tau0, units::si_unit(units::Dimension::rate), chosen, o);
  analysis::TrackOptions t;
  t.terms = terms;
  const analysis::CoefficientTracks tracks = analysis::coefficient_tracks(surface, t);
  return window_estimates(surface, tracks, 0.0);
}

std::vector<analysis::DavarWindow> davar_windows(const StudyPlan& plan, const DynamicMethod& method,
                                                 const TrialRecordData& data) {
  const auto n = static_cast<long>(data.rate.size());
  if (method.kind == DynamicMethod::Kind::davar_fixed)
    return analysis::fixed_windows(n, method.window, plan.step_samples, analysis::WindowPlacement::inside);
  analysis::AdaptiveWindowOptions a = plan.options.adaptive;
  a.step = plan.step_samples;
  return analysis::adaptive_windows(data.rate, data.tau0, a).windows;
}

struct MethodOutput {
  DynamicMethodTrial trial;
  analysis::DavarTrace trace;  ///< DAVAR methods
};

MethodOutput run_davar_method(const StudyPlan& plan, const DynamicMethod& method, const TrialRecordData& data) {
  MethodOutput out;
  const std::vector<analysis::DavarWindow> windows = davar_windows(plan, method, data);
  out.trace = short_tau_trace(data, windows);
  out.trial.edges = analysis::detect_edges_on_trace(out.trace, plan.options.trace);
  if (plan.options.tracks) {
    const auto start = Clock::now();
    out.trial.windows = tracked_windows(data, windows, plan.track_stride, plan.options.track_terms);
    out.trial.track_seconds = seconds_since(start);
  }
  return out;
}

MethodOutput run_segmentation(const StudyPlan& plan, const DynamicMethod& method, const TrialRecordData& data) {
  analysis::SegmentationOptions s = plan.options.segmentation;
  s.method = method.kind == DynamicMethod::Kind::pelt ? analysis::SegmentationMethod::pelt
                                                      : analysis::SegmentationMethod::binseg;
  MethodOutput out;
  out.trial.edges = analysis::segment_record(data.rate, data.tau0, 0.0, s).edges;
  return out;
}

MethodOutput run_method(const StudyPlan& plan, const DynamicMethod& method, const TrialRecordData& data) {
  const auto start = Clock::now();
  MethodOutput out;
  try {
    out = method.is_davar() ? run_davar_method(plan, method, data) : run_segmentation(plan, method, data);
    out.trial.ok = true;
    out.trial.score = score_record_edges(out.trial.edges, plan.reference, plan.duration_s, plan.options.scoring);
  } catch (const InputError& e) {
    // A detector refusing this record (too few trace points, a window that does not
    // vary) counts against the method; any other exception is a defect and stops the study.
    out = MethodOutput{};
    out.trial.error = e.what();
  }
  out.trial.seconds = seconds_since(start);
  return out;
}

DynamicTrialRecord run_trial(const StudyPlan& plan, long t, std::vector<FirstTrace>* first) {
  DynamicTrialRecord record;
  record.index = t;
  record.seed = trial_seed(plan.options.seed, static_cast<std::size_t>(t));
  simulator::SimulateOptions so;
  so.seed = record.seed;
  so.duration_s = plan.options.duration_s;
  so.threads = 1;              // the study parallelises over trials
  so.check_memory = false;     // checked once for all trials
  const simulator::SimulationResult simulated = simulator::simulate(plan.scenario, so);
  const TimeSeries& series = simulated.axes.at(plan.axis_index);
  TrialRecordData data;
  data.tau0 = series.sample_interval_s;
  data.rate = rate_in_si(series);
  data.phase = analysis::phase_from_rate(data.rate, data.tau0);
  for (const DynamicMethod& method : plan.options.methods) {
    MethodOutput out = run_method(plan, method, data);
    if (first != nullptr && method.is_davar() && out.trial.ok)
      first->push_back({method.name(), std::move(out.trace), out.trial.edges, out.trial.windows});
    record.methods.push_back(std::move(out.trial));
  }
  return record;
}

/// Each trial writes its own slot (trial_pool.hpp): the records do not depend on the thread count.
std::vector<DynamicTrialRecord> run_trials(const StudyPlan& plan, const DynamicProgress& progress,
                                           std::vector<FirstTrace>& first) {
  return detail::run_trials_in_slots<DynamicTrialRecord>(
      plan.options.trials, plan.options.threads,
      [&](long t) { return run_trial(plan, t, t == 0 && plan.options.keep_first_trace ? &first : nullptr); },
      progress);
}

// ---- the summaries ---------------------------------------------------------------

MethodTiming timing_of(const std::vector<DynamicTrialRecord>& records, std::size_t j) {
  MethodTiming timing;
  std::vector<double> times;
  double track_sum = 0.0;
  for (const DynamicTrialRecord& r : records) {
    times.push_back(r.methods[j].seconds);
    track_sum += r.methods[j].track_seconds;
  }
  if (times.empty()) return timing;
  double sum = 0.0;
  for (double s : times) sum += s;
  timing.mean_s = sum / static_cast<double>(times.size());
  timing.mean_track_s = track_sum / static_cast<double>(times.size());
  timing.max_s = *std::max_element(times.begin(), times.end());
  std::sort(times.begin(), times.end());
  const std::size_t h = times.size() / 2;
  timing.median_s = times.size() % 2 == 1 ? times[h] : 0.5 * (times[h - 1] + times[h]);
  return timing;
}

DynamicMethodScore score_method(const StudyPlan& plan, const simulator::AxisTruth& truth,
                                const std::vector<DynamicTrialRecord>& records, std::size_t j) {
  DynamicMethodScore score;
  score.method = plan.options.methods[j];
  score.trials = static_cast<long>(records.size());
  std::vector<RecordEdgeScore> scored;
  std::vector<WindowEstimate> windows;
  for (const DynamicTrialRecord& r : records) {  // trial order
    const DynamicMethodTrial& m = r.methods[j];
    if (!m.ok) {
      if (score.failures++ == 0) score.first_error = m.error;
      continue;
    }
    scored.push_back(m.score);
    windows.insert(windows.end(), m.windows.begin(), m.windows.end());
  }
  score.edges = aggregate_edge_scores(plan.reference, scored);
  if (score.method.is_davar() && plan.options.tracks && !windows.empty())
    score.tracking = score_tracks(windows, truth, plan.reference, plan.options.track_terms);
  score.timing = timing_of(records, j);
  return score;
}


long samples_of(double seconds, double tau0) { return std::max<long>(1, std::lround(seconds / tau0)); }

/// A fixed window longer than the record is the user's error, named before any trial.
void check_windows_fit(const DynamicStudyOptions& options, long n_samples) {
  for (const DynamicMethod& m : options.methods)
    if (m.kind == DynamicMethod::Kind::davar_fixed && m.window > n_samples)
      throw option_error("methods", m.name(),
                         "the window is longer than the record (" + std::to_string(n_samples) + " samples)");
}

}  // namespace

// ---- public ----------------------------------------------------------------------

std::string DynamicMethod::name() const {
  switch (kind) {
    case Kind::davar_fixed: return "davar:" + std::to_string(window);
    case Kind::davar_adaptive: return "davar:adaptive";
    case Kind::pelt: return "pelt";
    case Kind::binseg: return "binseg";
  }
  return "pelt";
}

DynamicMethod DynamicMethod::parse(std::string_view text) {
  const std::string t = text::lower(text::trim(text));
  DynamicMethod m;
  if (t == "pelt") {
    m.kind = Kind::pelt;
    return m;
  }
  if (t == "binseg") {
    m.kind = Kind::binseg;
    return m;
  }
  if (t == "davar:adaptive") {
    m.kind = Kind::davar_adaptive;
    return m;
  }
  const std::string rule = std::string("expected one of ") + kMethodForms;
  if (t.rfind("davar:", 0) != 0) throw option_error("methods", std::string(text), rule);
  const std::string digits = t.substr(6);
  if (digits.empty() || digits.size() > 9 || !std::all_of(digits.begin(), digits.end(), [](char c) {
        return c >= '0' && c <= '9';
      }))
    throw option_error("methods", std::string(text), rule);
  m.kind = Kind::davar_fixed;
  m.window = std::stol(digits);
  if (m.window < analysis::kMinWindowLength || m.window % 2 == 0)
    throw option_error("methods", std::string(text),
                       "a fixed window is an odd number of samples >= " + std::to_string(analysis::kMinWindowLength));
  return m;
}

std::vector<DynamicMethod> parse_dynamic_methods(std::string_view list) {
  std::vector<DynamicMethod> methods;
  for (const std::string& item : text::comma_list(list, {.source = kOptionsSource, .key = "methods"}, kMethodForms)) {
    const DynamicMethod m = DynamicMethod::parse(item);
    if (std::find(methods.begin(), methods.end(), m) != methods.end())
      throw option_error("methods", item, "a method is listed twice");
    methods.push_back(m);
  }
  return methods;
}

bool names_detectors(std::string_view list, const ErrorContext& where) {
  for (const std::string& item : text::comma_list(list, where)) {
    const std::string lower = text::lower(item);
    if (lower.rfind("davar", 0) == 0 || lower == "pelt" || lower == "binseg") return true;
  }
  return false;
}

std::vector<DynamicMethod> dynamic_methods_of(std::string_view list, const ErrorContext& where) {
  if (list == "all") return parse_dynamic_methods(kDefaultDynamicMethods);
  if (!names_detectors(list, where)) {
    ErrorContext refused = where;
    refused.value = std::string(list);
    throw InputError("a scenario with bursts or steps is validated by detectors: davar:L, davar:adaptive, pelt, "
                     "binseg (fit methods score a stationary scenario)",
                     refused);
  }
  return parse_dynamic_methods(list);
}

DynamicStudyOptions dynamic_study_options(const DynamicStudyArgs& args, const simulator::Scenario& scenario,
                                          const ErrorContext& methods_where) {
  DynamicStudyOptions o;
  o.trials = args.trials;
  o.threads = args.threads;
  o.seed = args.seed.value_or(scenario.seed);
  o.methods = dynamic_methods_of(args.methods, methods_where);
  o.axis = args.axis;
  o.duration_s = args.duration_s;
  o.step_s = args.step_s;
  o.track_step_s = args.track_step_s;
  o.tracks = args.tracks;
  o.keep_trials = args.keep_trials;
  o.validate();
  return o;
}

void DynamicStudyOptions::validate() const {
  if (trials < 1 || trials > 100'000) throw option_error("trials", std::to_string(trials), "must be in [1, 100000]");
  if (threads < 1 || threads > 256) throw option_error("threads", std::to_string(threads), "must be in [1, 256]");
  if (methods.empty()) throw option_error("methods", "", "at least one method is needed");
  for (std::size_t i = 0; i < methods.size(); ++i)
    for (std::size_t k = i + 1; k < methods.size(); ++k)
      if (methods[i] == methods[k]) throw option_error("methods", methods[i].name(), "a method is listed twice");
  if (!(std::isfinite(step_s) && step_s > 0.0 && step_s <= 3600.0))
    throw option_error("step_s", text::number(step_s), "must be a finite number of seconds in (0, 3600]");
  if (!(std::isfinite(track_step_s) && track_step_s > 0.0 && track_step_s <= 3600.0))
    throw option_error("track_step_s", text::number(track_step_s), "must be a finite number of seconds in (0, 3600]");
  if (tracks && track_terms.empty()) throw option_error("track_terms", "", "at least one term is needed");
  if (duration_s && !(std::isfinite(*duration_s) && *duration_s > 0.0))
    throw option_error("duration_s", text::number(*duration_s), "must be a finite number of seconds > 0");
  trace.validate();
  segmentation.validate();
  adaptive.validate();
  scoring.validate();
}

bool has_timeline(const simulator::Scenario& scenario) { return !scenario.bursts.empty() || !scenario.steps.empty(); }

DynamicStudyResult run_dynamic_study(const simulator::Scenario& scenario, const DynamicStudyOptions& options,
                                     const DynamicProgress& progress) {
  const auto wall_start = Clock::now();
  options.validate();
  simulator::Scenario as_run = scenario;
  if (options.duration_s) as_run.duration_s = *options.duration_s;
  as_run.validate();
  simulator::check_memory(as_run, trial_memory_plan(options.trials, options.threads));
  const std::size_t axis_index = detail::find_axis(as_run, options.axis, kOptionsSource);

  DynamicStudyResult result;
  result.options = options;
  result.scenario_name = as_run.name;
  result.scenario_description = as_run.description;
  result.axis_name = as_run.axes[axis_index].name;
  simulator::SimulateOptions truth_options;
  const simulator::Truth truth = simulator::make_truth(as_run, truth_options);
  result.generator_version = truth.generator_version;
  result.sample_rate_hz = truth.sample_rate_hz;
  result.duration_s = truth.duration_s;
  result.samples_per_trial = std::lround(truth.duration_s * truth.sample_rate_hz);
  for (const simulator::AxisTruth& a : truth.axes)
    if (a.name == result.axis_name) result.truth = a;
  result.reference = reference_edges(as_run, result.axis_name);

  const double tau0 = 1.0 / truth.sample_rate_hz;
  check_windows_fit(options, result.samples_per_trial);
  result.step_samples = samples_of(options.step_s, tau0);
  result.track_stride = std::max<long>(1, std::lround(options.track_step_s / (static_cast<double>(result.step_samples) * tau0)));

  const StudyPlan plan{as_run, options, axis_index, result.reference, result.duration_s, result.step_samples,
                       result.track_stride};
  std::vector<DynamicTrialRecord> records = run_trials(plan, progress, result.first_traces);
  for (std::size_t j = 0; j < options.methods.size(); ++j)
    result.methods.push_back(score_method(plan, result.truth, records, j));
  if (options.keep_trials) result.trials = std::move(records);
  result.wall_seconds = seconds_since(wall_start);
  return result;
}

}  // namespace gyronoise::validation
