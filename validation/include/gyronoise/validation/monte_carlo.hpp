#pragma once
// Monte Carlo validation of the noise-coefficient estimators against simulator truth.
//
// A study runs `trials` independent trials of one scenario. Trial t simulates the
// scenario with seed trial_seed(seed, t) (seeds.hpp), converts the chosen axis to
// phase, computes one Allan-family curve and fits it with every requested method;
// each coefficient of the truth is then scored over the trials (scoring.hpp). The
// result does not depend on the thread count: trials write into their own slot and
// all summaries are formed afterwards in trial order.
//
// Truth: the scenario must be stationary on the validated axis (one truth segment,
// no burst, no step): its segment's five coefficients are the truth (Q including a real
// quantizer's D / sqrt(12), see stationary_truth). Scenarios with
// bursts or steps are rejected with an InputError (validation per segment is not
// supported). Parts of the signal outside the five-term model (Gauss-Markov noise,
// always-on vibration) are allowed but noted in ValidationResult::notes, since the
// estimators then see more than the truth describes.
#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "gyronoise/analysis/allan.hpp"
#include "gyronoise/analysis/fit.hpp"
#include "gyronoise/core/coefficients.hpp"
#include "gyronoise/simulator/memory.hpp"
#include "gyronoise/simulator/scenario.hpp"
#include "gyronoise/simulator/truth.hpp"
#include "gyronoise/validation/scoring.hpp"

namespace gyronoise::validation {

/// Every fit method, in the order reports list them.
inline constexpr std::array kAllFitMethods{analysis::FitMethod::ceres, analysis::FitMethod::nlopt,
                                           analysis::FitMethod::slopes, analysis::FitMethod::paper,
                                           analysis::FitMethod::unweighted};

/// Which terms each method is asked to fit in every trial.
struct ModelTerms {
  enum class Mode {
    automatic,  ///< the fit's own term selection (FitOptions::terms = nullopt): what a user gets
    truth,      ///< exactly the terms present in the truth (an oracle model: isolates the fit)
    list,       ///< the terms in `list`
  };
  Mode mode = Mode::automatic;
  std::vector<NoiseTerm> list;  ///< for list, no duplicates
  /// "auto", "truth" or a comma-separated list such as "N,B,K"; throws InputError.
  static ModelTerms parse(std::string_view text);
  std::string to_string() const;  ///< the inverse of parse
};

struct ValidationOptions {
  long trials = 100;            ///< independent trials, in [1, 10^7]
  int threads = 1;              ///< worker threads, in [1, 256]; the result is the same for any value
  std::uint64_t seed = 1;       ///< master seed of the study (trial seeds: seeds.hpp)
  /// Methods to score, no duplicates. Default: all five.
  std::vector<analysis::FitMethod> methods{kAllFitMethods.begin(), kAllFitMethods.end()};
  analysis::Estimator estimator = analysis::Estimator::oadev;
  /// Tau grid (default octave) and noise identification of the curve. Its confidence
  /// only sets the points' intervals, which the fit does not use.
  analysis::AllanOptions allan{};
  /// Template of every fit: `method` is replaced by each of `methods`, `terms` by
  /// `terms` below. fit.confidence (default 0.95) is the level whose coverage is scored.
  analysis::FitOptions fit{};
  ModelTerms terms{};
  std::string axis;                  ///< axis name; empty = the scenario's first axis
  std::optional<double> duration_s;  ///< overrides the scenario's duration, s
  ResolvabilityCriterion resolvability{};
  bool keep_trials = true;           ///< keep every trial's estimates in the result
  void validate() const;             ///< throws InputError naming the option and value
};

/// One method's outcome in one trial.
struct MethodTrial {
  bool fit_ok = false;
  std::string error;  ///< the InputError message when the fit threw
  std::array<analysis::TermEstimate, 5> terms{};  ///< indexed by NoiseTerm, SI
};

struct TrialRecord {
  long index = 0;
  std::uint64_t seed = 0;
  std::vector<MethodTrial> methods;  ///< parallel to ValidationOptions::methods
};

struct MethodScore {
  analysis::FitMethod method = analysis::FitMethod::ceres;
  long trials = 0;
  long fit_errors = 0;      ///< trials in which fit() threw an InputError
  std::string first_error;  ///< message of the lowest-numbered such trial
  std::vector<CoefficientScore> coefficients;  ///< one per truth term, in NoiseTerm order
  /// Per NoiseTerm absent from the truth: trials in which the method fitted it with a
  /// value > 0 (a spurious term).
  std::array<long, 5> spurious_terms{};
  const CoefficientScore* find(NoiseTerm term) const;  ///< nullptr if not a truth term
};

/// Which method has the lowest RMSE for one truth coefficient, and how a reference
/// method (ceres) compares: the target (docs/validation.md, "Targets: summary") is
/// reference RMSE <= (1 + tolerance) times the lowest, on the coefficients some method
/// resolves.
struct CoefficientRanking {
  NoiseTerm term = NoiseTerm::N;
  bool resolved_by_any = false;
  std::optional<analysis::FitMethod> lowest_rmse_method;  ///< among methods with an RMSE
  std::optional<double> lowest_rmse;                      ///< SI
  std::optional<double> reference_rmse_ratio;             ///< reference RMSE / lowest
  bool reference_within_tolerance = false;
};

struct ValidationResult {
  std::string scenario_name;
  std::string scenario_description;
  std::string generator_version;
  std::string flicker_method;
  std::string axis_name;
  double sample_rate_hz = 0.0;     ///< Hz
  double duration_s = 0.0;         ///< s, as simulated
  long samples_per_trial = 0;
  NoiseCoefficients truth{};       ///< SI
  std::vector<NoiseTerm> truth_terms;  ///< terms with truth > 0, in NoiseTerm order
  std::vector<double> taus_s;      ///< the curve's taus (trial 0), s
  ValidationOptions options;
  std::vector<MethodScore> methods;  ///< in the order of options.methods
  std::vector<TrialRecord> trials;   ///< in trial order; empty unless options.keep_trials
  std::vector<std::string> notes;    ///< what the truth does not describe

  const MethodScore* find(analysis::FitMethod method) const;  ///< nullptr if not scored
};

/// Called after each finished trial with (trials done, total), from worker threads
/// but never concurrently. Keep it cheap (it holds up the trial that called it).
using ProgressCallback = std::function<void(long done, long total)>;

/// The memory a study's trials need at once (simulator/memory.hpp): min(threads, trials)
/// records in flight, each simulated on one thread and then held beside its rate copy
/// and phase (the analysis). run_validation() checks it before the first trial; a
/// caller may check it earlier (the CLI, through the scenario reader, to name the line).
simulator::MemoryPlan trial_memory_plan(long trials, int threads);

/// Runs the study. Throws InputError for invalid options, a non-stationary or
/// otherwise unusable scenario, a study whose trials do not fit in the memory
/// available (trial_memory_plan), or a record too short for the tau grid; an InputError
/// from fit() is not an error of the study but a failure of that method in that trial.
ValidationResult run_validation(const simulator::Scenario& scenario, const ValidationOptions& options,
                                const ProgressCallback& progress = {});

/// The truth coefficients of a stationary axis (its single segment), SI, with the
/// white-angle equivalent D / sqrt(12) of a real quantizer of step D added to Q in
/// variance (the dithered approximation the simulator's expected ADEV also uses). Throws
/// InputError naming the scenario and axis when the axis is unknown or not stationary.
NoiseCoefficients stationary_truth(const simulator::Truth& truth, std::string_view axis_name);

/// Ranks the methods of a result per truth coefficient against `reference`.
std::vector<CoefficientRanking> rank_methods(const ValidationResult& result,
                                             analysis::FitMethod reference = analysis::FitMethod::ceres,
                                             double tolerance = 0.05);

}  // namespace gyronoise::validation
