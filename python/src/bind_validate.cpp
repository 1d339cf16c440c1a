// _validate: `gyronoise validate` in memory (python/gyronoise/__init__.py: validate()).
//
// The scenario is read as simulate reads it (scenario_source.hpp) with the study's memory
// plan; a stationary scenario runs validation::run_validation (the fit methods scored
// against the truth), one with a timeline (bursts, steps) or a list of detectors runs
// validation::run_dynamic_study, as the CLI decides (cli/cmd_validate.cpp). The result
// is the results.json text of the io writers (validation_results_json,
// dynamic_results_json), which the Python side loads.
//
// Progress: after each trial the library calls back (under its lock, from a worker
// thread); the callback takes the GIL only for the call, checks for a pending signal
// (Ctrl-C stops the study) and calls the Python `progress(done, total)` when given. An
// exception raised there stops the study at the next trial and is raised by validate().
#include <optional>
#include <string>

#include <pybind11/stl.h>

#include "bindings.hpp"
#include "gyronoise/core/error.hpp"
#include "gyronoise/core/text.hpp"
#include "gyronoise/io/dynamic_report.hpp"
#include "gyronoise/io/validation_report.hpp"
#include "gyronoise/validation/dynamic_study.hpp"
#include "gyronoise/validation/monte_carlo.hpp"
#include "options.hpp"
#include "scenario_source.hpp"

namespace gyronoise::python {
namespace {

struct StudyArgs {
  /// What both studies take and the dynamic study's own, as the CLI's (cmd_validate.cpp):
  /// mapped by validation::dynamic_study_options.
  validation::DynamicStudyArgs study{.trials = 100};
  std::string estimator = "oadev";
  py::object taus;
  std::string terms = "auto";
  double confidence = 0.95;
  int reweight = 5;
  double selection_z = 1.0;
  double misfit_p = 0.01;
  std::string ramp_model = "rw-fm";
  std::string tau_correlation = "modelled";
};

/// The methods argument in the validation layer's errors: the key.
const ErrorContext kMethodsArgument{.key = "methods"};

std::vector<analysis::FitMethod> fit_methods(const std::string& text) {
  if (text == "all") return {validation::kAllFitMethods.begin(), validation::kAllFitMethods.end()};
  std::vector<analysis::FitMethod> methods;
  for (const std::string& item : text::comma_list(text, {.key = "methods"}, "ceres, nlopt, slopes, paper, unweighted"))
    methods.push_back(analysis::parse_fit_method(item));
  return methods;
}

validation::ValidationOptions static_options(const StudyArgs& a, const simulator::Scenario& scenario) {
  validation::ValidationOptions o;
  o.trials = a.study.trials;
  o.threads = a.study.threads;
  o.seed = a.study.seed.value_or(scenario.seed);
  o.methods = fit_methods(a.study.methods);
  // The two estimators the fit takes (the CLI's --estimator choices).
  o.estimator = analysis::parse_estimator(choice(a.estimator, "estimator", {"oadev", "adev"}));
  o.allan.taus = tau_grid(a.taus);
  check_fit_grid(o.allan.taus);
  o.fit.confidence = a.confidence;
  o.fit.max_reweight_iterations = a.reweight;
  o.fit.selection_z = a.selection_z;
  o.fit.misfit_p_value = a.misfit_p;
  o.fit.ramp_model = analysis::parse_ramp_model(a.ramp_model);
  o.fit.tau_correlation = choice(a.tau_correlation, "tau_correlation", {"modelled", "ignored"}) == "ignored"
                              ? analysis::TauCorrelation::ignored
                              : analysis::TauCorrelation::modelled;
  o.terms = validation::ModelTerms::parse(a.terms);
  o.axis = a.study.axis;
  o.duration_s = a.study.duration_s;
  o.keep_trials = a.study.keep_trials;
  o.validate();
  return o;
}

/// The library's progress callback: the GIL for the call only (see the file comment).
/// `progress` is held by the caller for the whole study: the callback keeps a plain
/// handle, so that copying or destroying it never touches a reference count without the GIL.
validation::ProgressCallback python_progress(const py::object& progress) {
  return [progress = py::handle(progress)](long done, long total) {
    py::gil_scoped_acquire hold;
    if (PyErr_CheckSignals() != 0) throw py::error_already_set();
    if (!progress.is_none()) progress(done, total);
  };
}

std::string validate(const std::string& kind, const std::string& text, const StudyArgs& a, const py::object& progress) {
  if (!progress.is_none() && !PyCallable_Check(progress.ptr()))
    throw InputError("expected a callable progress(done, total) or None", {.key = "progress"});
  io::ScenarioOverrides overrides;
  overrides.duration_s = a.study.duration_s;
  if (a.study.trials < 1 || a.study.trials > 10'000'000)
    throw InputError("must be in [1, 10000000]", {.key = "trials", .value = std::to_string(a.study.trials)});
  if (a.study.threads < 1 || a.study.threads > 256)
    throw InputError("must be in [1, 256]", {.key = "threads", .value = std::to_string(a.study.threads)});
  overrides.memory = validation::trial_memory_plan(a.study.trials, a.study.threads);
  const validation::ProgressCallback callback = python_progress(progress);
  const io::ValidationProvenance provenance{kind == "path" ? text : std::string(), {}};
  const bool named_detectors = validation::names_detectors(a.study.methods, kMethodsArgument);
  // Options that read Python objects (taus) are made before the GIL is released.
  simulator::Scenario scenario;
  {
    py::gil_scoped_release free_interpreter;
    scenario = read_scenario(kind, text, overrides);
  }
  if (validation::has_timeline(scenario) || named_detectors) {
    const validation::DynamicStudyOptions options = validation::dynamic_study_options(a.study, scenario, kMethodsArgument);
    py::gil_scoped_release free_interpreter;
    return io::dynamic_results_json(validation::run_dynamic_study(scenario, options, callback),
                                    {provenance.scenario_file, {}});
  }
  const validation::ValidationOptions options = static_options(a, scenario);
  py::gil_scoped_release free_interpreter;
  return io::validation_results_json(validation::run_validation(scenario, options, callback), provenance);
}

}  // namespace

void bind_validate(py::module_& m) {
  m.def(
      "_validate",
      [](const std::string& kind, const std::string& text, long trials, int threads, const py::object& seed,
         const std::string& methods, std::optional<double> duration_s, const std::string& estimator,
         const py::object& taus, const std::string& terms, const std::string& axis, double confidence, int reweight,
         double selection_z, double misfit_p, const std::string& ramp_model, const std::string& tau_correlation,
         bool keep_trials, double step_s, double track_step_s, bool tracks, const py::object& progress) {
        StudyArgs a;
        a.study.trials = trials;
        a.study.threads = threads;
        a.study.seed = seed_of(seed);
        a.study.methods = methods;
        a.study.duration_s = duration_s;
        a.estimator = estimator;
        a.taus = taus;
        a.terms = terms;
        a.study.axis = axis;
        a.confidence = confidence;
        a.reweight = reweight;
        a.selection_z = selection_z;
        a.misfit_p = misfit_p;
        a.ramp_model = ramp_model;
        a.tau_correlation = tau_correlation;
        a.study.keep_trials = keep_trials;
        a.study.step_s = step_s;
        a.study.track_step_s = track_step_s;
        a.study.tracks = tracks;
        return validate(kind, text, a, progress);
      },
      py::arg("kind"), py::arg("text"), py::arg("trials"), py::arg("threads"), py::arg("seed"), py::arg("methods"),
      py::arg("duration"), py::arg("estimator"), py::arg("taus"), py::arg("terms"), py::arg("axis"),
      py::arg("confidence"), py::arg("reweight"), py::arg("selection_z"), py::arg("misfit_p"), py::arg("ramp_model"),
      py::arg("tau_correlation"), py::arg("keep_trials"), py::arg("step"), py::arg("track_step"), py::arg("tracks"),
      py::arg("progress"),
      "Internal: the results.json text of a Monte Carlo study; see gyronoise.validate.");
}

}  // namespace gyronoise::python
