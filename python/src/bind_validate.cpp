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
#include "gyronoise/validation/study_args.hpp"
#include "options.hpp"
#include "scenario_source.hpp"

namespace gyronoise::python {
namespace {

/// The module's arguments in the validation layer's errors: keywords ("ramp_model").
constexpr validation::ArgumentNaming kNaming = validation::ArgumentNaming::keyword;

/// The methods argument in the validation layer's errors: the key.
const ErrorContext kMethodsArgument = validation::argument_context(kNaming, "methods");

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

std::string validate(const std::string& kind, const std::string& text, const validation::StudyArgs& a,
                     const py::object& progress) {
  if (!progress.is_none() && !PyCallable_Check(progress.ptr()))
    throw InputError("expected a callable progress(done, total) or None", {.key = "progress"});
  io::ScenarioOverrides overrides;
  overrides.duration_s = a.duration_s;
  if (a.trials < 1 || a.trials > 10'000'000)
    throw InputError("must be in [1, 10000000]", {.key = "trials", .value = std::to_string(a.trials)});
  if (a.threads < 1 || a.threads > 256)
    throw InputError("must be in [1, 256]", {.key = "threads", .value = std::to_string(a.threads)});
  overrides.memory = validation::trial_memory_plan(a.trials, a.threads);
  const validation::ProgressCallback callback = python_progress(progress);
  const io::ValidationProvenance provenance{kind == "path" ? text : std::string(), {}};
  const bool named_detectors = validation::names_detectors(a.methods, kMethodsArgument);
  simulator::Scenario scenario;
  {
    py::gil_scoped_release free_interpreter;
    scenario = read_scenario(kind, text, overrides);
  }
  if (validation::has_timeline(scenario) || named_detectors) {
    const validation::DynamicStudyOptions options = validation::dynamic_study_options(a, scenario, kMethodsArgument);
    py::gil_scoped_release free_interpreter;
    return io::dynamic_results_json(validation::run_dynamic_study(scenario, options, callback),
                                    {provenance.scenario_file, {}});
  }
  const validation::ValidationOptions options = validation::validation_options(a, scenario, kNaming);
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
        validation::StudyArgs a;  // mapped as the CLI's (cmd_validate.cpp): validation_options
        a.trials = trials;
        a.threads = threads;
        a.seed = seed_of(seed);
        a.methods = methods;
        a.duration_s = duration_s;
        a.estimator = estimator;
        a.taus = tau_grid_text(taus);  // a grid name, or the listed taus written exactly
        a.terms = terms;
        a.axis = axis;
        a.confidence = confidence;
        a.reweight = reweight;
        a.selection_z = selection_z;
        a.misfit_p = misfit_p;
        a.ramp_model = ramp_model;
        a.tau_correlation = tau_correlation;
        a.keep_trials = keep_trials;
        a.step_s = step_s;
        a.track_step_s = track_step_s;
        a.tracks = tracks;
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
