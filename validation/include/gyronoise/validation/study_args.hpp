#pragma once
// The arguments of a Monte Carlo study as the front ends take them (`gyronoise validate`'s
// flags, the Python validate()'s keyword arguments): plain values, strings as typed, each
// front end's bound to these fields as they are and mapped to the static study's options
// (monte_carlo.hpp) by validation_options, to the dynamic study's (dynamic_study.hpp) by
// dynamic_study_options, so that the two front ends cannot drift apart. The one thing a
// front end chooses is how its errors name an argument (ArgumentNaming).
#include <string>
#include <string_view>
#include <vector>

#include "gyronoise/analysis/fit.hpp"
#include "gyronoise/core/error.hpp"
#include "gyronoise/simulator/scenario.hpp"
#include "gyronoise/validation/dynamic_study.hpp"
#include "gyronoise/validation/monte_carlo.hpp"

namespace gyronoise::validation {

/// How a front end names an argument in its errors.
enum class ArgumentNaming {
  option,   ///< the CLI: "--ramp-model", as the ErrorContext's source
  keyword,  ///< Python: "ramp_model", as the ErrorContext's key
};

/// The context naming the argument `keyword` (Python's spelling; the CLI's option is
/// "--" and the keyword with '-' for '_') with `value`.
ErrorContext argument_context(ArgumentNaming naming, std::string_view keyword, std::string value = {});

/// Every argument of a study: those both studies share and the dynamic study's own
/// (DynamicStudyArgs, trials 100 by default as both front ends have it), and the static
/// study's own below, with the front ends' defaults.
struct StudyArgs : DynamicStudyArgs {
  StudyArgs() : DynamicStudyArgs{.trials = 100} {}
  std::string estimator = "oadev";  ///< oadev or adev, the two curves the fit takes
  std::string taus = "octave";      ///< a grid TauGrid::parse reads that the fit takes (check_fit_grid)
  std::string terms = "auto";       ///< ModelTerms::parse
  double confidence = 0.95;         ///< in [kMinConfidence, kMaxConfidence] (analysis/edf.hpp)
  int reweight = 5;                 ///< FitOptions::max_reweight_iterations
  double selection_z = 1.0;
  double misfit_p = 0.01;           ///< FitOptions::misfit_p_value
  std::string ramp_model = "rw-fm";           ///< or "deterministic"
  std::string tau_correlation = "modelled";   ///< or "ignored"
};

/// The fit methods of a static study: "all" (kAllFitMethods) or a comma-separated list of
/// ceres, nlopt, slopes, paper, unweighted. Throws InputError naming the methods argument
/// and the bad item.
std::vector<analysis::FitMethod> fit_methods_of(std::string_view list, ArgumentNaming naming);

/// The static study's options of `args` (the seed: the scenario's when not given),
/// validated (ValidationOptions::validate). Every InputError names the argument at fault
/// as `naming` does, with the value (for a list, the bad item); a rule of the library's
/// options is renamed to its argument (max_reweight_iterations: reweight, misfit_p_value:
/// misfit_p, duration_s: duration).
ValidationOptions validation_options(const StudyArgs& args, const simulator::Scenario& scenario,
                                     ArgumentNaming naming);

}  // namespace gyronoise::validation
