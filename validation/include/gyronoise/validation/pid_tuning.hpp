#pragma once
// Tuning the PID-DAVAR window law (analysis/davar_adaptive.hpp) against the simulator's
// truth: docs/pid-tuning.md states the objective, the optimiser and its bounds.
//
// Objective. At each analysis time t_k the law picks a window; the window's overlapping
// Allan variance at each of the objective's octave taus m tau0 (m = 1, 2, 4, ... up to
// max_factor) is compared with the truth's expected Allan variance at that tau of the
// coefficients in force at t_k (simulator/expected.hpp: white noise, flicker, random
// walk, Gauss-Markov, quantizer and the burst's sinusoid, the schedule's ramps followed):
//     e_km = ln(AVAR_window(m tau0)) - ln(AVAR_truth(t_k, m tau0)).
// The objective is the mean of e_km^2 over the taus and the analysis times of a record,
// averaged over the training records (several seeds of each training scenario): the
// mean squared log error of the DAVAR surface the windows give. A long window has small
// statistical error (E e^2 ~ 2 / EDF, for white noise at m = 1 about 3 / L) but straddles
// the edges of a burst for long; a short one follows the edges but is noisy: the squared
// log error prices both in one unit, with no ad-hoc penalty (docs/pid-tuning.md s.2).
//
// Records are simulated once (simulate_training_set) and every evaluation reuses them;
// the result is identical for any thread count (each record's score in its own slot,
// summed in record order) and the optimiser is deterministic (DIRECT-L, then BOBYQA).
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "gyronoise/analysis/davar.hpp"
#include "gyronoise/analysis/davar_adaptive.hpp"
#include "gyronoise/simulator/scenario.hpp"
#include "gyronoise/simulator/truth.hpp"

namespace gyronoise::validation {

/// One training record, simulated once and reused by every evaluation.
struct TuningRecord {
  std::string scenario;              ///< the scenario's name
  std::uint64_t seed = 0;            ///< the simulation's seed
  double tau0 = 0.0;                 ///< sample interval, s
  std::vector<double> samples;       ///< rate samples, rad/s
  std::vector<long> factors;         ///< the objective's averaging factors m (octaves from 1)
  /// truth_avar[f][n]: the truth's expected AVAR at factors[f] tau0 at sample n's time, (rad/s)^2.
  std::vector<std::vector<double>> truth_avar;
  /// avar_prefix[f][i] = sum_{j < i} d_j^2 / (2 m^2), d_j = sum of y over [j + m, j + 2m)
  /// minus the sum over [j, j + m), m = factors[f]: a window's overlapping AVAR at m tau0
  /// in O(1) (sizes samples - 2m + 2; compensated sums of the mean-removed samples,
  /// docs/pid-tuning.md s.2).
  std::vector<std::vector<double>> avar_prefix;
};

/// The octave factors 1, 2, 4, ... <= max_factor (max_factor >= 1).
std::vector<long> octave_factors(long max_factor);

/// A record from its samples and per-factor, per-sample truth (truth[f] the same size as
/// samples, every value finite and > 0; samples >= 2 max factor + 1). Throws InputError
/// naming the rule broken.
TuningRecord make_tuning_record(std::string scenario, std::uint64_t seed, double tau0, std::vector<double> samples,
                                std::vector<long> factors, std::vector<std::vector<double>> truth_avar);

/// The truth's expected AVAR at m tau0 at every sample n (time n tau0) of one axis:
/// each stationary segment's terms once; in a ramping segment the coefficients and the
/// burst's amplitude interpolated linearly, as the simulator's schedule ramps them.
std::vector<double> truth_avar_at(const simulator::AxisTruth& axis, double sample_rate_hz, std::size_t samples,
                                  long m);

struct TrainingSetOptions {
  long trials = 3;               ///< records per scenario, in [1, 1000]
  std::uint64_t seed = 20261222; ///< master seed: record t of scenario s uses trial_seed(seed, s * trials + t)
  int threads = 1;               ///< in [1, 256]; the records do not depend on it
  /// The objective's largest averaging factor (octaves 1, 2, 4, ... up to it), in
  /// [1, 4096]; every window scored must hold 3 times it (the DAVAR grid's floor(L / 3)).
  long max_factor = 256;
  void validate() const;         ///< throws InputError naming "trials", "threads" or "max_factor"
};

/// Simulates the first axis of every scenario `trials` times (scenario order, then trial).
std::vector<TuningRecord> simulate_training_set(std::span<const simulator::Scenario> scenarios,
                                                const TrainingSetOptions& options);

/// Squared log errors of a record's windows: their sum over windows and factors, and counts.
struct WindowScore {
  double sum_squared_log_error = 0.0;
  long windows = 0;
  long terms = 0;       ///< windows x factors
  double mean() const;  ///< sum / terms (0 for none)
};

/// Scores windows (DavarWindow: phase points [start, start + length], analysis time at
/// sample `centre`) on one record, every factor of the record at every window. A window
/// outside the record is a programmer error; one shorter than 3 times the largest factor,
/// or whose AVAR is 0 (constant samples), throws InputError.
WindowScore score_windows(const TuningRecord& record, std::span<const analysis::DavarWindow> windows);

/// What a window law gives for one record's samples.
using WindowLaw = std::function<std::vector<analysis::DavarWindow>(std::span<const double> samples, double tau0)>;

/// The baseline of a fixed window of window_s seconds (the odd sample count nearest
/// window_s / tau0, at least 3) centred every step_s seconds (at least one sample) where
/// it lies wholly in the record. Throws InputError (key "fixed") for a non-finite or
/// non-positive duration, or a window longer than a record.
WindowLaw fixed_window_law(double window_s, double step_s = 0.1);

/// The objective: mean over records of each record's mean squared log error.
double tuning_objective(std::span<const TuningRecord> records, const WindowLaw& law, int threads = 1);

/// One coordinate of the search: the optimiser works on log10(value) when log_scale.
struct SearchParameter {
  std::string name;
  double lower = 0.0;   ///< bounds of the value (not of its log)
  double upper = 0.0;
  double start = 0.0;   ///< the first point of the local stage's start (the defaults)
  bool log_scale = true;
};

struct SearchResult {
  std::vector<double> values;  ///< the best point found, in parameter units
  double objective = 0.0;
  long evaluations = 0;
};

/// Bounded deterministic minimisation with a fixed budget: NLopt's GN_DIRECT_L over half
/// of it, then LN_BOBYQA from the better of DIRECT's best and `start` over the rest.
/// Throws InputError for an empty parameter list, bounds not finite or not ordered, a
/// log-scale bound <= 0, a start outside its bounds or a budget < 2 * (parameters + 2).
SearchResult minimise_bounded(const std::function<double(std::span<const double>)>& objective,
                              std::span<const SearchParameter> parameters, long max_evaluations);

struct PidTuningOptions {
  analysis::FluctuationIndex index = analysis::FluctuationIndex::noise_ratio;
  long max_evaluations = 240;  ///< objective evaluations in all, in [16, 100000]
  /// Also search the set-point (bounds: docs/pid-tuning.md s.3); it helps every index.
  bool tune_set_point = true;
  int threads = 1;             ///< in [1, 256]; the result is identical for any value
  /// The law's other choices (bounds, L0, step, placement); gains and set-point are the
  /// searched ones, started from hand_chosen_start(index).
  analysis::AdaptiveWindowOptions base{};
  void validate() const;       ///< throws InputError naming the option
};

struct PidTuningResult {
  analysis::FluctuationIndex index = analysis::FluctuationIndex::noise_ratio;
  analysis::PidGains start_gains{};     ///< the hand-chosen start (hand_chosen_start)
  double start_set_point = 0.0;
  analysis::PidGains gains{};           ///< the tuned values
  double set_point = 0.0;
  double objective_start = 0.0;         ///< the objective of the start
  double objective_tuned = 0.0;
  long evaluations = 0;
  std::vector<SearchParameter> parameters;  ///< the searched coordinates and their bounds
};

/// Where the search of an index starts and is centred: the hand-chosen values that
/// docs/pid-davar.md argued for before any tuning (kp, ki, kd, set-point). Fixed here, not
/// read from the shipped defaults, so that the tuning does not depend on what it shipped
/// and re-running it reproduces analysis/src/pid_defaults.hpp.
struct PidStart {
  analysis::PidGains gains{};
  double set_point = 0.0;
};
PidStart hand_chosen_start(analysis::FluctuationIndex index);

/// The search space of an index: kp, ki, kd on log scales, two decades below and two above
/// (paper: four) a reference gain (the hand-chosen start, or its kp for a gain starting at
/// 0), and the set-point when asked (docs/pid-tuning.md s.3).
std::vector<SearchParameter> pid_search_space(const PidTuningOptions& options);

/// The law with the given gains and set-point over `base` (adaptive_windows).
WindowLaw pid_window_law(analysis::AdaptiveWindowOptions base);

/// Tunes the gains (and set-point) of one index on the records.
PidTuningResult tune_pid(std::span<const TuningRecord> records, const PidTuningOptions& options);

/// The C++ block of analysis/src/pid_defaults.hpp for tuned results (one per index), the
/// numbers with `digits` significant digits (text::number(v, digits)).
std::string pid_defaults_block(std::span<const PidTuningResult> results, int digits = 6);

}  // namespace gyronoise::validation
