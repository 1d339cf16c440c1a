// The front ends' study arguments mapped to the static study's options (study_args.hpp).
#include "gyronoise/validation/study_args.hpp"

#include <algorithm>
#include <array>
#include <initializer_list>
#include <string>
#include <utility>

#include "gyronoise/analysis/edf.hpp"
#include "gyronoise/analysis/estimators.hpp"
#include "gyronoise/analysis/tau_grid.hpp"
#include "gyronoise/core/text.hpp"

namespace gyronoise::validation {
namespace {

/// Runs parse(text); an InputError it throws is renamed to the argument, keeping its rule
/// and the value it quoted (a list's bad item), else quoting the text.
template <typename Parse>
auto parsed_as(ArgumentNaming naming, std::string_view keyword, const std::string& text, Parse parse) {
  try {
    return parse(text);
  } catch (const InputError& e) {
    throw InputError(e.rule(), argument_context(naming, keyword, e.context().value.empty() ? text : e.context().value));
  }
}

/// `text` when it is one of `choices`, else InputError naming the argument and the choices.
const std::string& one_of(ArgumentNaming naming, std::string_view keyword, const std::string& text,
                          std::initializer_list<std::string_view> choices) {
  if (std::find(choices.begin(), choices.end(), text) != choices.end()) return text;
  std::string list;
  for (const std::string_view c : choices) list += (list.empty() ? "" : ", ") + std::string(c);
  throw InputError("expected one of " + list, argument_context(naming, keyword, text));
}

/// The library's names of the options an argument sets, where they differ or a library
/// check (ValidationOptions::validate, FitOptions::validate) reports them.
constexpr std::array<std::pair<std::string_view, std::string_view>, 9> kArgumentOfOption{{
    {"trials", "trials"},
    {"threads", "threads"},
    {"methods", "methods"},
    {"terms", "terms"},
    {"duration_s", "duration"},
    {"confidence", "confidence"},
    {"max_reweight_iterations", "reweight"},
    {"selection_z", "selection_z"},
    {"misfit_p_value", "misfit_p"},
}};

/// options.validate(), its InputError renamed to the argument that set the option.
void validate_as_arguments(const ValidationOptions& options, ArgumentNaming naming) {
  try {
    options.validate();
  } catch (const InputError& e) {
    for (const auto& [option, argument] : kArgumentOfOption)
      if (e.context().key == option) throw InputError(e.rule(), argument_context(naming, argument, e.context().value));
    throw;
  }
}

/// The confidence levels every front end's confidence takes (analysis/edf.hpp): the
/// CLI's --confidence rule, which the fit's own check ((0, 1)) is wider than.
void check_confidence(double confidence, ArgumentNaming naming) {
  if (confidence >= analysis::kMinConfidence && confidence <= analysis::kMaxConfidence) return;
  throw InputError("must be in [" + text::number(analysis::kMinConfidence) + ", " +
                       text::number(analysis::kMaxConfidence) + "] (the usable range of confidence levels)",
                   argument_context(naming, "confidence", text::number(confidence)));
}

analysis::TauCorrelation tau_correlation_of(const std::string& text, ArgumentNaming naming) {
  return one_of(naming, "tau_correlation", text, {"modelled", "ignored"}) == "ignored"
             ? analysis::TauCorrelation::ignored
             : analysis::TauCorrelation::modelled;
}

analysis::TauGrid fit_grid_of(const std::string& text, ArgumentNaming naming) {
  const analysis::TauGrid grid = parsed_as(naming, "taus", text, [](const std::string& t) {
    return analysis::TauGrid::parse(t);
  });
  analysis::check_fit_grid(grid, argument_context(naming, "taus"));
  return grid;
}

}  // namespace

ErrorContext argument_context(ArgumentNaming naming, std::string_view keyword, std::string value) {
  if (naming == ArgumentNaming::keyword) return {.key = std::string(keyword), .value = std::move(value)};
  std::string option = "--" + std::string(keyword);
  std::replace(option.begin(), option.end(), '_', '-');
  return {.source = std::move(option), .value = std::move(value)};
}

std::vector<analysis::FitMethod> fit_methods_of(std::string_view list, ArgumentNaming naming) {
  if (list == "all") return {kAllFitMethods.begin(), kAllFitMethods.end()};
  return parsed_as(naming, "methods", std::string(list), [](const std::string& text) {
    std::vector<analysis::FitMethod> methods;
    for (const std::string& item : text::comma_list(text, {}, "ceres, nlopt, slopes, paper, unweighted"))
      methods.push_back(analysis::parse_fit_method(item));
    return methods;
  });
}

ValidationOptions validation_options(const StudyArgs& args, const simulator::Scenario& scenario,
                                     ArgumentNaming naming) {
  ValidationOptions o;
  o.trials = args.trials;
  o.threads = args.threads;
  o.seed = args.seed.value_or(scenario.seed);
  o.methods = fit_methods_of(args.methods, naming);
  o.estimator = analysis::parse_estimator(one_of(naming, "estimator", args.estimator, {"oadev", "adev"}));
  o.allan.taus = fit_grid_of(args.taus, naming);
  check_confidence(args.confidence, naming);
  o.fit.confidence = args.confidence;
  o.fit.max_reweight_iterations = args.reweight;
  o.fit.selection_z = args.selection_z;
  o.fit.misfit_p_value = args.misfit_p;
  o.fit.ramp_model = parsed_as(naming, "ramp_model", args.ramp_model, [](const std::string& t) {
    return analysis::parse_ramp_model(t);
  });
  o.fit.tau_correlation = tau_correlation_of(args.tau_correlation, naming);
  o.terms = parsed_as(naming, "terms", args.terms, [](const std::string& t) { return ModelTerms::parse(t); });
  o.axis = args.axis;
  o.duration_s = args.duration_s;  // the CLI also applies it to the scenario file (its events are checked against it)
  o.keep_trials = args.keep_trials;
  validate_as_arguments(o, naming);
  return o;
}

}  // namespace gyronoise::validation
