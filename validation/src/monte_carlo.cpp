#include "gyronoise/validation/monte_carlo.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <mutex>
#include <thread>

#include "gyronoise/analysis/phase.hpp"
#include "gyronoise/core/error.hpp"
#include "gyronoise/simulator/simulate.hpp"
#include "gyronoise/validation/seeds.hpp"
#include "gyronoise/core/text.hpp"
#include "scenario_axis.hpp"
#include "trial_pool.hpp"

namespace gyronoise::validation {
namespace {

constexpr const char* kOptionsSource = "validation options";

InputError option_error(const std::string& key, const std::string& value, const std::string& rule) {
  return InputError(rule, {.source = kOptionsSource, .key = key, .value = value});
}

template <typename T>
bool has_duplicates(std::vector<T> values) {
  std::sort(values.begin(), values.end());
  return std::adjacent_find(values.begin(), values.end()) != values.end();
}

std::string join_terms(const std::vector<NoiseTerm>& terms) {
  std::string text;
  for (NoiseTerm t : terms) {
    if (!text.empty()) text += ',';
    text += symbol(t);
  }
  return text;
}

// ---- the trial -------------------------------------------------------------------

/// What every trial of a study shares (read-only while the workers run).
struct StudyPlan {
  const simulator::Scenario& scenario;
  const ValidationOptions& options;
  std::size_t axis_index = 0;
  std::optional<std::vector<NoiseTerm>> fit_terms;  ///< nullopt: the fit's automatic selection
};

std::vector<double> rate_in_si(const TimeSeries& series) {
  GYRONOISE_EXPECTS(series.kind == SampleKind::rate);
  std::vector<double> rate = series.values;
  if (series.unit.to_si != 1.0)
    for (double& v : rate) v *= series.unit.to_si;
  return rate;
}

/// The fit of one trial, with the record at hand (analysis::fit_record: the ramp from its trend).
MethodTrial fit_one(const analysis::FitInput& input, std::span<const double> phase,
                    const analysis::FitOptions& fit_options) {
  MethodTrial outcome;
  try {
    const analysis::FitResult fitted = analysis::fit_record(input, phase, fit_options);
    outcome.fit_ok = true;
    outcome.terms = fitted.terms;
  } catch (const InputError& e) {
    // Documented degenerate-input failures of fit() count against the method; any
    // other exception is a bug and stops the study.
    outcome.error = e.what();
  }
  return outcome;
}

/// Simulates, analyses and fits trial t. taus_out (if given) receives the curve's taus.
TrialRecord run_trial(const StudyPlan& plan, long t, std::vector<double>* taus_out) {
  const ValidationOptions& options = plan.options;
  TrialRecord record;
  record.index = t;
  record.seed = trial_seed(options.seed, static_cast<std::size_t>(t));

  simulator::SimulateOptions simulate_options;
  simulate_options.seed = record.seed;
  simulate_options.duration_s = options.duration_s;
  simulate_options.threads = 1;  // the study parallelises over trials
  simulate_options.check_memory = false;  // checked once for all trials (run_validation)
  const simulator::SimulationResult simulated = simulator::simulate(plan.scenario, simulate_options);
  const TimeSeries& series = simulated.axes.at(plan.axis_index);
  const double tau0 = series.sample_interval_s;
  // The phase of the rate in SI (as every trial of the baselines was computed), so the
  // curve is in rad/s.
  const std::vector<double> phase = analysis::phase_from_rate(rate_in_si(series), tau0);
  const analysis::AllanCurve curve =
      analysis::allan(options.estimator, phase, tau0, units::si_unit(units::Dimension::rate), options.allan);
  if (taus_out != nullptr)
    for (const auto& p : curve.points) taus_out->push_back(p.tau_s);

  const analysis::FitInput input = analysis::fit_input(curve);
  for (analysis::FitMethod method : options.methods) {
    analysis::FitOptions fit_options = options.fit;
    fit_options.method = method;
    fit_options.terms = plan.fit_terms;
    record.methods.push_back(fit_one(input, phase, fit_options));
  }
  return record;
}

/// Runs every trial on `threads` workers (trial_pool.hpp): the records are the same
/// whatever the thread count and the scheduling.
std::vector<TrialRecord> run_trials(const StudyPlan& plan, const ProgressCallback& progress,
                                    std::vector<double>& taus) {
  return detail::run_trials_in_slots<TrialRecord>(
      plan.options.trials, plan.options.threads,
      [&](long t) { return run_trial(plan, t, t == 0 ? &taus : nullptr); }, progress);
}

// ---- the summaries ---------------------------------------------------------------

MethodScore score_method(const ValidationResult& result, const std::vector<TrialRecord>& records,
                         std::size_t method_index) {
  MethodScore score;
  score.method = result.options.methods[method_index];
  score.trials = static_cast<long>(records.size());
  for (const TrialRecord& record : records) {
    const MethodTrial& outcome = record.methods[method_index];
    if (outcome.fit_ok) continue;
    if (score.fit_errors++ == 0) score.first_error = outcome.error;
  }
  for (NoiseTerm term : result.truth_terms) {
    std::vector<TermSample> samples;
    samples.reserve(records.size());
    for (const TrialRecord& record : records) {
      const MethodTrial& outcome = record.methods[method_index];
      const analysis::TermEstimate& e = outcome.terms[static_cast<std::size_t>(term)];
      samples.push_back({.estimated = outcome.fit_ok && e.fitted,
                         .value = e.value,
                         .has_interval = e.has_interval,
                         .ci_low = e.ci_low,
                         .ci_high = e.ci_high,
                         .upper_bound = !e.resolved});
    }
    score.coefficients.push_back(
        score_coefficient(term, result.truth[term], samples, result.options.resolvability));
  }
  for (NoiseTerm term : kAllTerms) {
    if (result.truth[term] > 0.0) continue;
    for (const TrialRecord& record : records) {
      const MethodTrial& outcome = record.methods[method_index];
      const analysis::TermEstimate& e = outcome.terms[static_cast<std::size_t>(term)];
      if (outcome.fit_ok && e.fitted && e.value > 0.0) ++score.spurious_terms[static_cast<std::size_t>(term)];
    }
  }
  return score;
}

// ---- the scenario ----------------------------------------------------------------


std::vector<std::string> model_notes(const simulator::AxisSpec& axis) {
  std::vector<std::string> notes;
  if (axis.gauss_markov.sigma > 0.0)
    notes.push_back("axis '" + axis.name +
                    "' has first-order Gauss-Markov noise, which the five-term truth does not "
                    "describe: the estimates absorb it");
  if (!axis.vibration.empty())
    notes.push_back("axis '" + axis.name +
                    "' has always-on vibration, which the five-term truth does not describe");
  if (axis.quantizer_step > 0.0)
    notes.push_back("axis '" + axis.name +
                    "' has a real quantizer of step D on the integrated angle: the truth's Q includes its "
                    "white-angle equivalent D / sqrt(12) (the dithered approximation)");
  return notes;
}

std::optional<std::vector<NoiseTerm>> fit_terms_for(const ModelTerms& terms,
                                                    const std::vector<NoiseTerm>& truth_terms) {
  switch (terms.mode) {
    case ModelTerms::Mode::automatic: return std::nullopt;
    case ModelTerms::Mode::truth: return truth_terms;
    case ModelTerms::Mode::list: return terms.list;
  }
  return std::nullopt;
}

}  // namespace

// ---- public ----------------------------------------------------------------------

ModelTerms ModelTerms::parse(std::string_view text) {
  ModelTerms terms;
  if (text == "auto" || text == "automatic") return terms;
  if (text == "truth") {
    terms.mode = Mode::truth;
    return terms;
  }
  terms.mode = Mode::list;
  for (const std::string& item : text::comma_list(text, {.source = kOptionsSource, .key = "terms"}, "Q, N, B, K, R")) {
    try {
      terms.list.push_back(parse_noise_term(item));
    } catch (const InputError&) {
      throw InputError("expected 'auto', 'truth' or a comma-separated list of Q, N, B, K, R",
                       {.source = kOptionsSource, .key = "terms", .value = std::string(text)});
    }
  }
  if (has_duplicates(terms.list))
    throw InputError("a term is listed twice", {.source = kOptionsSource, .key = "terms", .value = std::string(text)});
  return terms;
}

std::string ModelTerms::to_string() const {
  switch (mode) {
    case Mode::automatic: return "auto";
    case Mode::truth: return "truth";
    case Mode::list: return join_terms(list);
  }
  return "auto";
}

void ValidationOptions::validate() const {
  if (trials < 1 || trials > 10'000'000)
    throw option_error("trials", std::to_string(trials), "must be in [1, 10000000]");
  if (threads < 1 || threads > 256) throw option_error("threads", std::to_string(threads), "must be in [1, 256]");
  if (methods.empty()) throw option_error("methods", "", "at least one fit method is needed");
  if (has_duplicates(methods)) throw option_error("methods", "", "a method is listed twice");
  if (terms.mode == ModelTerms::Mode::list && (terms.list.empty() || has_duplicates(terms.list)))
    throw option_error("terms", terms.to_string(), "the term list must be non-empty without duplicates");
  if (duration_s && !(std::isfinite(*duration_s) && *duration_s > 0.0))
    throw option_error("duration_s", text::number(*duration_s, 6), "must be a finite number of seconds > 0");
  allan.validate();
  fit.validate();
  resolvability.validate();
}

const CoefficientScore* MethodScore::find(NoiseTerm term) const {
  for (const auto& c : coefficients)
    if (c.term == term) return &c;
  return nullptr;
}

const MethodScore* ValidationResult::find(analysis::FitMethod method) const {
  for (const auto& m : methods)
    if (m.method == method) return &m;
  return nullptr;
}

NoiseCoefficients stationary_truth(const simulator::Truth& truth, std::string_view axis_name) {
  for (const simulator::AxisTruth& axis : truth.axes) {
    if (axis.name != axis_name) continue;
    const bool stationary = axis.segments.size() == 1 && axis.segments.front().stationary &&
                            !axis.segments.front().in_burst;
    if (!stationary)
      throw InputError("validation needs a stationary axis (one truth segment, no burst, no step); this "
                       "axis has " + std::to_string(axis.segments.size()) +
                       " segment(s). Validation per segment is not supported",
                       {.source = "scenario '" + truth.scenario_name + "'", .key = "axes", .value = axis.name});
    NoiseCoefficients coefficients = axis.segments.front().coefficients;
    // A real quantizer of step D on the integrated angle acts as white angle noise with
    // Q^2 = D^2 / 12 when the signal dithers it (Widrow's quantization theorem;
    // docs/theory.md s.2; the simulator's expected ADEV uses the same equivalent), and
    // independent terms add in variance.
    const double quantizer_q2 = axis.quantizer_step * axis.quantizer_step / 12.0;
    coefficients.Q = std::sqrt(coefficients.Q * coefficients.Q + quantizer_q2);
    return coefficients;
  }
  throw InputError("no such axis in the truth", {.source = "scenario '" + truth.scenario_name + "'",
                                                 .key = "axes", .value = std::string(axis_name)});
}

simulator::MemoryPlan trial_memory_plan(long trials, int threads) {
  simulator::MemoryPlan plan;
  plan.threads = 1;
  plan.concurrent_runs = static_cast<std::size_t>(std::clamp<long>(std::min<long>(trials, threads), 1, 256));
  plan.after_bytes_per_sample = 3 * sizeof(double);  // the rate in SI, the phase, a margin for the estimator
  return plan;
}

ValidationResult run_validation(const simulator::Scenario& scenario, const ValidationOptions& options,
                                const ProgressCallback& progress) {
  options.validate();
  scenario.validate();
  {
    simulator::Scenario as_run = scenario;
    if (options.duration_s) as_run.duration_s = *options.duration_s;
    as_run.validate();
    simulator::check_memory(as_run, trial_memory_plan(options.trials, options.threads));
  }
  const std::size_t axis_index = detail::find_axis(scenario, options.axis, kOptionsSource);
  simulator::SimulateOptions truth_options;
  truth_options.duration_s = options.duration_s;
  const simulator::Truth truth = simulator::make_truth(scenario, truth_options);

  ValidationResult result;
  result.options = options;
  result.scenario_name = scenario.name;
  result.scenario_description = scenario.description;
  result.generator_version = truth.generator_version;
  result.flicker_method = truth.flicker_method;
  result.axis_name = scenario.axes[axis_index].name;
  result.sample_rate_hz = truth.sample_rate_hz;
  result.duration_s = truth.duration_s;
  result.samples_per_trial = static_cast<long>(std::llround(truth.duration_s * truth.sample_rate_hz));
  result.truth = stationary_truth(truth, result.axis_name);
  for (NoiseTerm term : kAllTerms)
    if (result.truth[term] > 0.0) result.truth_terms.push_back(term);
  if (result.truth_terms.empty())
    throw InputError("the axis has no noise term with a coefficient > 0: nothing to validate",
                     {.source = "scenario '" + scenario.name + "'", .key = "axes", .value = result.axis_name});
  result.notes = model_notes(scenario.axes[axis_index]);

  const StudyPlan plan{scenario, options, axis_index, fit_terms_for(options.terms, result.truth_terms)};
  std::vector<TrialRecord> records = run_trials(plan, progress, result.taus_s);
  for (std::size_t j = 0; j < options.methods.size(); ++j)
    result.methods.push_back(score_method(result, records, j));
  if (options.keep_trials) result.trials = std::move(records);
  return result;
}

std::vector<CoefficientRanking> rank_methods(const ValidationResult& result, analysis::FitMethod reference,
                                             double tolerance) {
  const double max_failures = result.options.resolvability.max_failure_fraction;
  std::vector<CoefficientRanking> rankings;
  for (NoiseTerm term : result.truth_terms) {
    CoefficientRanking r;
    r.term = term;
    std::optional<double> reference_rmse;
    bool reference_fails_too_often = false;
    for (const MethodScore& method : result.methods) {
      const CoefficientScore* s = method.find(term);
      if (s == nullptr || !s->rmse) continue;
      r.resolved_by_any = r.resolved_by_any || s->resolved;
      // A method that fails more often than the criterion allows is not a fair
      // competitor: its RMSE covers only the trials it managed.
      const double failure_fraction = static_cast<double>(s->failures) / static_cast<double>(s->trials);
      if (method.method == reference) {
        reference_rmse = s->rmse;
        reference_fails_too_often = failure_fraction > max_failures;
      }
      if (failure_fraction > max_failures) continue;
      if (!r.lowest_rmse || *s->rmse < *r.lowest_rmse) {
        r.lowest_rmse = s->rmse;
        r.lowest_rmse_method = method.method;
      }
    }
    if (reference_rmse && r.lowest_rmse && *r.lowest_rmse > 0.0) {
      r.reference_rmse_ratio = *reference_rmse / *r.lowest_rmse;
      r.reference_within_tolerance = !reference_fails_too_often && *r.reference_rmse_ratio <= 1.0 + tolerance;
    }
    rankings.push_back(r);
  }
  return rankings;
}

}  // namespace gyronoise::validation
