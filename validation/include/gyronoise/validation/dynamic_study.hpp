#pragma once
// Dynamic validation: the detectors of mutation points (analysis/changes.hpp) and the
// coefficient tracks (analysis/davar_tracks.hpp) run over many simulated records of a
// scenario with bursts or steps, scored against its truth (edge_scoring.hpp). The seed
// paper's Tables 2 and 3 with Monte Carlo errors: docs/dynamic-validation.md, "Running a
// dynamic study".
//
// Trial t simulates the scenario with seed trial_seed(seed, t) (seeds.hpp), as the static
// study does (monte_carlo.hpp), takes the chosen axis's rate in SI, and runs every method:
//  * davar:L (fixed windows of L samples) and davar:adaptive (the PID-DAVAR law,
//    davar_adaptive.hpp): the DAVAR surface at tau0 alone over windows every `step_s`; its
//    overlapping deviation at tau0 against time is the trace detect_edges_on_trace reads
//    (why that trace: docs/dynamic-validation.md, "The trace"); and, when tracks are asked
//    for, a second surface on the octave grid over every `track_step_s`-th window whose
//    coefficient tracks are scored against the truth's piecewise coefficients;
//  * pelt, binseg: penalised segmentation of the rate samples (segment_record).
// Each method's time is measured (steady_clock) and kept apart from the statistics: the
// statistics are the same bits for any thread count (trials write their own slot and are
// aggregated in trial order); the times are not.
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "gyronoise/analysis/changes.hpp"
#include "gyronoise/analysis/davar_adaptive.hpp"
#include "gyronoise/core/coefficients.hpp"
#include "gyronoise/core/error.hpp"
#include "gyronoise/simulator/scenario.hpp"
#include "gyronoise/simulator/truth.hpp"
#include "gyronoise/validation/edge_scoring.hpp"

namespace gyronoise::validation {

/// One detector of a dynamic study.
struct DynamicMethod {
  enum class Kind { davar_fixed, davar_adaptive, pelt, binseg };
  Kind kind = Kind::davar_fixed;
  long window = 1001;  ///< davar_fixed: L, sample intervals (odd, >= kMinWindowLength)
  bool is_davar() const { return kind == Kind::davar_fixed || kind == Kind::davar_adaptive; }
  /// "davar:1001", "davar:adaptive", "pelt", "binseg" (the inverse of parse).
  std::string name() const;
  /// Parses one name; throws InputError (key "methods") naming it and the accepted forms.
  static DynamicMethod parse(std::string_view text);
  bool operator==(const DynamicMethod&) const = default;
};

/// A comma-separated list (text::comma_list), no duplicates; throws InputError (key
/// "methods") naming the bad item.
std::vector<DynamicMethod> parse_dynamic_methods(std::string_view list);
/// "davar:1001,davar:3001,davar:adaptive,pelt", the command.
inline constexpr std::string_view kDefaultDynamicMethods = "davar:1001,davar:3001,davar:adaptive,pelt";

struct DynamicStudyOptions {
  long trials = 20;        ///< in [1, 100000]
  int threads = 1;         ///< in [1, 256]; the statistics are the same for any value
  std::uint64_t seed = 1;  ///< master seed (trial seeds: seeds.hpp)
  std::string axis;        ///< empty = the scenario's first axis
  std::optional<double> duration_s;  ///< overrides the scenario's duration
  std::vector<DynamicMethod> methods = parse_dynamic_methods(kDefaultDynamicMethods);
  /// Time between DAVAR analysis times, s (rounded to samples, >= 1): 0.1 s by default,
  /// the adaptive law's default step (consecutive windows share > 99 % of their samples).
  double step_s = 0.1;
  /// Coefficient tracks of every DAVAR method (tracks cost a weighted fit per window).
  bool tracks = true;
  /// Time between the windows whose tracks are fitted, s (a multiple of step_s after
  /// rounding): 1 s by default; a 10 s window moves 10 % in it, so the time averages of
  /// Table 3 lose nothing, at a tenth of the fits.
  double track_step_s = 1.0;
  std::vector<NoiseTerm> track_terms{NoiseTerm::N, NoiseTerm::B, NoiseTerm::K};
  analysis::TraceEdgeOptions trace{};              ///< the DAVAR methods' edge rule
  analysis::SegmentationOptions segmentation{};    ///< pelt and binseg (method set per item)
  analysis::AdaptiveWindowOptions adaptive{};      ///< davar:adaptive (step set from step_s)
  EdgeScoringOptions scoring{};
  /// Keep each trial's detected edges in the result (results.json "trials").
  bool keep_trials = true;
  /// Keep trial 0's traces (time, value, window) for the pictures.
  bool keep_first_trace = true;
  void validate() const;  ///< throws InputError naming the option and value
};

/// True when a --methods list names detectors of the dynamic study rather than fit
/// methods: an item starting with "davar" or naming a segmentation (pelt, binseg); "all"
/// names none. `where` names the list in an error of its syntax (text::comma_list).
bool names_detectors(std::string_view list, const ErrorContext& where);

/// The methods of a dynamic study as a front end takes them: "all" the defaults
/// (kDefaultDynamicMethods), else a list of detectors (parse_dynamic_methods, whose
/// InputError names the bad item). A list that names no detector (fit methods, which
/// score a stationary scenario) is refused with an InputError naming the list by `where`
/// (the CLI's source "--methods", Python's key "methods") and its text.
std::vector<DynamicMethod> dynamic_methods_of(std::string_view list, const ErrorContext& where);

/// The study's options as the front ends take them (`gyronoise validate`'s flags, the
/// Python validate()'s arguments), each front end's bound to these fields as they are and
/// mapped to DynamicStudyOptions by one function, so the two cannot drift apart. The
/// static study reads the fields it shares (trials to axis, duration_s, keep_trials).
struct DynamicStudyArgs {
  long trials = 20;
  int threads = 1;
  std::optional<std::uint64_t> seed;  ///< empty: the scenario's
  std::string methods = "all";        ///< dynamic_methods_of (the static study: fit methods)
  std::string axis;
  std::optional<double> duration_s;
  double step_s = 0.1;
  double track_step_s = 1.0;
  bool tracks = true;
  bool keep_trials = true;
};

/// The options of `args`, validated (DynamicStudyOptions::validate); `methods_where`
/// names the methods list as dynamic_methods_of does.
DynamicStudyOptions dynamic_study_options(const DynamicStudyArgs& args, const simulator::Scenario& scenario,
                                          const ErrorContext& methods_where);

/// One method in one trial.
struct DynamicMethodTrial {
  bool ok = false;
  std::string error;                        ///< the InputError message when !ok
  std::vector<analysis::DetectedEdge> edges;
  RecordEdgeScore score;
  std::vector<WindowEstimate> windows;      ///< the tracked windows (DAVAR methods, tracks on)
  double seconds = 0.0;                     ///< detection (and tracks) wall time; not a statistic
  double track_seconds = 0.0;               ///< of which the tracks
};

struct DynamicTrialRecord {
  long index = 0;
  std::uint64_t seed = 0;
  std::vector<DynamicMethodTrial> methods;  ///< parallel to DynamicStudyOptions::methods
};

/// Wall times of one method over the trials (not deterministic; reported apart).
struct MethodTiming {
  double mean_s = 0.0;
  double median_s = 0.0;
  double max_s = 0.0;
  double mean_track_s = 0.0;
};

struct DynamicMethodScore {
  DynamicMethod method;
  long trials = 0;
  long failures = 0;          ///< trials in which the method threw an InputError
  std::string first_error;    ///< of the lowest-numbered such trial
  EdgeStudyScore edges;       ///< over the trials that ran
  std::optional<TrackingScore> tracking;  ///< DAVAR methods with tracks
  MethodTiming timing;
};

/// Trial 0's trace of a DAVAR method (for the pictures).
struct FirstTrace {
  std::string method;
  analysis::DavarTrace trace;
  std::vector<analysis::DetectedEdge> edges;
  std::vector<WindowEstimate> windows;
};

struct DynamicStudyResult {
  std::string scenario_name;
  std::string scenario_description;
  std::string generator_version;
  std::string axis_name;
  double sample_rate_hz = 0.0;
  double duration_s = 0.0;
  long samples_per_trial = 0;
  std::vector<ReferenceEdge> reference;  ///< of the axis, in time order
  simulator::AxisTruth truth;            ///< the axis's truth segments
  DynamicStudyOptions options;
  long step_samples = 0;                 ///< step_s in samples
  long track_stride = 0;                 ///< tracked windows: every track_stride-th analysis time
  std::vector<DynamicMethodScore> methods;  ///< in the order of options.methods
  std::vector<DynamicTrialRecord> trials;   ///< in trial order; empty unless keep_trials
  std::vector<FirstTrace> first_traces;     ///< DAVAR methods of trial 0 (keep_first_trace)
  double wall_seconds = 0.0;                ///< the whole study; not a statistic
};

/// True when the scenario has a timeline (a burst or a step): the dynamic study's case.
bool has_timeline(const simulator::Scenario& scenario);

using DynamicProgress = std::function<void(long done, long total)>;

/// Runs the study. Throws InputError for invalid options, an unknown axis, a method that
/// does not fit the record (a window longer than it) or a study whose trials do not fit in
/// the memory available; an InputError of a method in a trial is that method's failure
/// in that trial (counted, the first message kept).
DynamicStudyResult run_dynamic_study(const simulator::Scenario& scenario, const DynamicStudyOptions& options,
                                     const DynamicProgress& progress = {});

}  // namespace gyronoise::validation
