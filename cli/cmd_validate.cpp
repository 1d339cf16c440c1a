// gyronoise validate: Monte Carlo scoring of the estimators against simulator truth.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <iostream>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>
#include <string>

#include "command.hpp"
#include "dynamic_html.hpp"
#include "seed_option.hpp"
#include "gyronoise/core/error.hpp"
#include "gyronoise/io/scenario_yaml.hpp"
#include "gyronoise/io/dynamic_report.hpp"
#include "gyronoise/io/validation_report.hpp"
#include "gyronoise/validation/dynamic_study.hpp"
#include "gyronoise/validation/monte_carlo.hpp"
#include "gyronoise/validation/study_args.hpp"
#include "gyronoise/core/text.hpp"
#include "option_checks.hpp"

namespace gyronoise::cli {
namespace {

struct ValidateArgs {
  std::string scenario_file;
  /// Every argument of both studies, bound to the options as they are and mapped by
  /// validation::validation_options (static) or dynamic_study_options (dynamic), as the
  /// Python module's are.
  validation::StudyArgs study;
  std::string out_dir;
  bool no_progress = false;
  bool no_html = false;  // the dynamic study (docs/dynamic-validation.md)
};

/// This command's arguments in the validation layer's errors: options ("--ramp-model").
constexpr validation::ArgumentNaming kNaming = validation::ArgumentNaming::option;

/// A one-line progress bar on stderr, redrawn at most ten times a second. Only used
/// when stderr is a terminal, so files and CI logs never see it.
class ProgressBar {
 public:
  void update(long done, long total) {
    const auto now = Clock::now();
    if (done < total && now - last_draw_ < std::chrono::milliseconds(100)) return;
    last_draw_ = now;
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    const double eta = done > 0 ? elapsed * static_cast<double>(total - done) / static_cast<double>(done) : 0.0;
    constexpr int kWidth = 30;
    const auto filled = static_cast<int>(kWidth * done / total);
    std::string bar(static_cast<std::size_t>(filled), '#');
    bar.append(static_cast<std::size_t>(kWidth - filled), '.');
    std::fprintf(stderr, "\rvalidate [%s] %ld/%ld trials, %.1f s, ETA %.1f s ", bar.c_str(), done, total, elapsed,
                 eta);
    if (done == total) std::fputc('\n', stderr);
    std::fflush(stderr);
  }

 private:
  using Clock = std::chrono::steady_clock;
  Clock::time_point start_ = Clock::now();
  Clock::time_point last_draw_{};
};

/// The --methods list in the validation layer's errors: the option.
const ErrorContext kMethodsOption = validation::argument_context(kNaming, "methods");

/// True when the list names detectors of the dynamic study (validation::names_detectors).
bool is_dynamic_method_list(const std::string& text) { return validation::names_detectors(text, kMethodsOption); }

/// --methods: a list of fit methods (static study) or of detectors (dynamic study).
void check_methods(const std::string& text) {
  if (is_dynamic_method_list(text)) {
    try {
      validation::parse_dynamic_methods(text);
    } catch (const InputError& e) {
      throw InputError(e.rule(), validation::argument_context(kNaming, "methods", e.context().value));
    }
  } else {
    validation::fit_methods_of(text, kNaming);
  }
}

validation::ValidationOptions make_options(const ValidateArgs& a, const simulator::Scenario& scenario) {
  return validation::validation_options(a.study, scenario, kNaming);
}

std::string command_line(const ValidateArgs& a, const validation::ValidationOptions& o) {
  std::ostringstream cmd;
  cmd << "gyronoise validate " << a.scenario_file << " --trials " << o.trials << " --threads " << o.threads
      << " --seed " << o.seed << " --methods " << a.study.methods;
  if (a.study.duration_s) cmd << " --duration " << *a.study.duration_s;
  if (a.study.estimator != "oadev") cmd << " --estimator " << a.study.estimator;
  if (a.study.taus != "octave") cmd << " --taus " << a.study.taus;
  if (a.study.terms != "auto") cmd << " --terms " << a.study.terms;
  if (!a.study.axis.empty()) cmd << " --axis " << a.study.axis;
  if (a.study.confidence != 0.95) cmd << " --confidence " << a.study.confidence;
  if (a.study.reweight != 5) cmd << " --reweight " << a.study.reweight;
  if (a.study.selection_z != 1.0) cmd << " --selection-z " << a.study.selection_z;
  if (a.study.misfit_p != 0.01) cmd << " --misfit-p " << a.study.misfit_p;
  if (a.study.ramp_model != "rw-fm") cmd << " --ramp-model " << a.study.ramp_model;
  if (a.study.tau_correlation != "modelled") cmd << " --tau-correlation " << a.study.tau_correlation;
  if (!a.out_dir.empty()) cmd << " --out " << a.out_dir;
  return cmd.str();
}

validation::DynamicStudyOptions make_dynamic_options(const ValidateArgs& a, const simulator::Scenario& scenario) {
  return validation::dynamic_study_options(a.study, scenario, kMethodsOption);
}

std::string dynamic_command_line(const ValidateArgs& a, const validation::DynamicStudyOptions& o) {
  std::ostringstream cmd;
  std::string methods;
  for (const auto& m : o.methods) methods += (methods.empty() ? "" : ",") + m.name();
  cmd << "gyronoise validate " << a.scenario_file << " --trials " << o.trials << " --threads " << o.threads
      << " --seed " << o.seed << " --methods " << methods;
  if (a.study.duration_s) cmd << " --duration " << text::number(*a.study.duration_s);
  if (!a.study.axis.empty()) cmd << " --axis " << a.study.axis;
  if (a.study.step_s != 0.1) cmd << " --step " << text::number(a.study.step_s);
  if (a.study.track_step_s != 1.0) cmd << " --track-step " << text::number(a.study.track_step_s);
  if (!a.study.tracks) cmd << " --no-tracks";
  if (!a.out_dir.empty()) cmd << " --out " << a.out_dir;
  return cmd.str();
}

validation::ProgressCallback progress_callback(const ValidateArgs& a, std::unique_ptr<ProgressBar>& bar) {
  if (a.no_progress || isatty(STDERR_FILENO) == 0) return {};
  bar = std::make_unique<ProgressBar>();
  return [&bar](long done, long total) { bar->update(done, total); };
}

/// A scenario with a timeline (or detectors asked for): the dynamic study.
int run_dynamic_validate(const ValidateArgs& a, const simulator::Scenario& scenario) {
  const validation::DynamicStudyOptions options = make_dynamic_options(a, scenario);
  if (!a.out_dir.empty()) {  // before the first trial
    io::check_dynamic_outputs(a.out_dir);
    if (!a.no_html) check_dynamic_html(a.out_dir);
  }
  std::unique_ptr<ProgressBar> bar;
  const validation::ProgressCallback progress = progress_callback(a, bar);
  const validation::DynamicStudyResult result = validation::run_dynamic_study(scenario, options, progress);
  const io::DynamicProvenance provenance{a.scenario_file, dynamic_command_line(a, options)};
  std::cout << "# gyronoise validate (dynamic): " << result.scenario_name << ", " << options.trials << " trials\n\n"
            << io::dynamic_summary_markdown(result);
  if (!a.out_dir.empty()) {
    io::write_dynamic_outputs(a.out_dir, result, provenance);
    if (!a.no_html) write_dynamic_html(a.out_dir, scenario, result, io::dynamic_report_markdown(result, provenance));
  }
  std::string wrote;
  if (!a.out_dir.empty())
    wrote = std::string("; wrote results.json, timing.json, report.md") + (a.no_html ? "" : ", report.html") + " in " +
            a.out_dir;
  std::fprintf(stderr, "gyronoise validate: %ld trials in %s s on %d thread(s)%s\n", options.trials,
               text::fixed(result.wall_seconds, 2).c_str(), options.threads, wrote.c_str());
  return 0;
}

int run_validate(const ValidateArgs& a) {
  io::ScenarioOverrides overrides;
  overrides.duration_s = a.study.duration_s;
  overrides.memory = validation::trial_memory_plan(a.study.trials, a.study.threads);
  const simulator::Scenario scenario = io::read_scenario_file(a.scenario_file, overrides);
  if (validation::has_timeline(scenario) || is_dynamic_method_list(a.study.methods)) return run_dynamic_validate(a, scenario);
  const validation::ValidationOptions options = make_options(a, scenario);
  if (!a.out_dir.empty()) io::check_validation_outputs(a.out_dir);  // before the first trial

  std::unique_ptr<ProgressBar> bar;
  validation::ProgressCallback progress;
  if (!a.no_progress && isatty(STDERR_FILENO) != 0) {
    bar = std::make_unique<ProgressBar>();
    progress = [&bar](long done, long total) { bar->update(done, total); };
  }
  const auto start = std::chrono::steady_clock::now();
  const validation::ValidationResult result = validation::run_validation(scenario, options, progress);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  const io::ValidationProvenance provenance{a.scenario_file, command_line(a, options)};
  std::cout << "# gyronoise validate: " << result.scenario_name << ", " << options.trials << " trials\n\n"
            << io::validation_summary_markdown(result);
  if (!a.out_dir.empty()) io::write_validation_outputs(a.out_dir, result, provenance);
  std::fprintf(stderr, "gyronoise validate: %ld trials in %.2f s on %d thread(s)%s%s\n", options.trials, seconds,
               options.threads, a.out_dir.empty() ? "" : "; wrote results.json and report.md in ",
               a.out_dir.c_str());
  return 0;
}

const Registrar kRegistrar{CommandSpec{
    "validate",
    "Monte Carlo validation: simulate a scenario N times, fit each method, score against the truth",
    60,
    [](CLI::App& sub) -> std::function<int()> {
      auto args = std::make_shared<ValidateArgs>();
      sub.add_option("scenario", args->scenario_file, "Scenario file (YAML, scenarios/*.yaml); one with bursts or steps runs the dynamic study")
          ->required()
          ->check(non_empty(Default::none));
      const double kUnbounded = std::numeric_limits<double>::infinity();
      sub.add_option("--trials,-n", args->study.trials, "Independent trials (default 100)")->check(integer_in(1, 10'000'000));
      sub.add_option("--threads,-j", args->study.threads,
                     "Worker threads (default 1); the results are identical for any value")
          ->check(integer_in(1, 256));
      sub.add_option("--seed", args->study.seed, "Master seed of the study (default: the scenario's seed)")
          ->check(seed_rule());
      sub.add_option("--methods", args->study.methods,
                     "Comma-separated fit methods: ceres, nlopt, slopes, paper, unweighted, or all (default); for a "
                     "scenario with bursts or steps, detectors: davar:L (L odd), davar:adaptive, pelt, binseg "
                     "(default davar:1001,davar:3001,davar:adaptive,pelt)")
          ->check(parsed_by([](const std::string& t) { check_methods(t); }, "LIST"));
      sub.add_option("--out,-o", args->out_dir, "Directory for results.json and report.md")
          ->check(non_empty());
      sub.add_option("--duration", args->study.duration_s, "Record length in s (default: the scenario's)")
          ->check(real_in(0.0, kUnbounded, End::open));
      sub.add_option("--estimator", args->study.estimator,
                     "Allan-family estimator of the curve: oadev (default) or adev, the two the fit takes")
          ->check(CLI::IsMember({"oadev", "adev"}));
      sub.add_option("--taus", args->study.taus, "Tau grid: octave (default), decade, all, log:K (K <= 100), or a list in s (at most 1000)")
          ->check(fit_tau_grid());
      sub.add_option("--terms", args->study.terms,
                     "Model terms: auto (the fit selects, default), truth (the truth's terms), or e.g. N,B,K")
          ->check(parsed_by([](const std::string& t) { validation::ModelTerms::parse(t); }, "auto|truth|LIST"));
      sub.add_option("--axis", args->study.axis, "Axis to validate (default: the first)")->check(non_empty());
      sub.add_option("--confidence", args->study.confidence, "Level of the coefficient intervals (default 0.95)")
          ->check(confidence_level());
      sub.add_option("--reweight", args->study.reweight, "EDF re-weighting passes of ceres and nlopt (default 5)")
          ->check(integer_in(1, 100));
      sub.add_option("--tau-correlation", args->study.tau_correlation,
                     "ceres, nlopt intervals: modelled (default) or ignored (points taken as independent)")
          ->check(CLI::IsMember({"modelled", "ignored"}));
      sub.add_option("--ramp-model", args->study.ramp_model,
                     "ceres, nlopt: a rate ramp's scatter in a curve's fit, rw-fm (default, conservative) or "
                     "deterministic; each trial's R comes from its record's trend, whose curve fit carries "
                     "no R, so this changes a study only for curves of fewer than 5 taus")
          ->check(CLI::IsMember({"rw-fm", "deterministic"}));
      sub.add_option("--misfit-p", args->study.misfit_p,
                     "ceres, nlopt: widen the intervals by sqrt(chi2 / E chi2) when the fit's p-value is "
                     "below this (default 0.01; 0 = never)")
          ->check(real_in(0.0, 1.0, End::closed, End::open));
      sub.add_option("--selection-z", args->study.selection_z,
                     "Automatic terms (ceres, nlopt): the z = a / se(a) a term needs to be kept (default 1)")
          ->check(real_in(0.0, kUnbounded, End::open));
      sub.add_option("--step", args->study.step_s,
                     "Dynamic study: seconds between DAVAR analysis times (default 0.1)")
          ->check(real_in(0.0, 3600.0, End::open, End::closed));
      sub.add_option("--track-step", args->study.track_step_s,
                     "Dynamic study: seconds between the windows whose N, B, K tracks are fitted (default 1)")
          ->check(real_in(0.0, 3600.0, End::open, End::closed));
      sub.add_flag_callback("--no-tracks", [args] { args->study.tracks = false; },
                            "Dynamic study: edges only, no coefficient tracks");
      sub.add_flag("--no-html", args->no_html, "Dynamic study: no report.html (its pictures need gnuplot)");
      sub.add_flag_callback("--no-trials", [args] { args->study.keep_trials = false; },
                            "Leave the per-trial estimates out of results.json");
      sub.add_flag("--no-progress", args->no_progress, "Never show the progress bar (shown only on a terminal)");
      return [args] { return run_validate(*args); };
    }}};

}  // namespace
}  // namespace gyronoise::cli
