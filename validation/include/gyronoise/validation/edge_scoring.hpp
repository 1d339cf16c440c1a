#pragma once
// Scoring detected edges (mutation points) and coefficient tracks against a simulation's
// known truth. The reference edges, the matching rule and every score are stated in
// docs/dynamic-validation.md, "Reference edges and scoring".
//
// Plain structs in, plain structs out: no files. Every statistic is computed in the
// order of its inputs (trials in trial order), so it is bit-identical for any thread
// count; a statistic that does not exist for the data is std::nullopt, never NaN.
#include <array>
#include <cstddef>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "gyronoise/analysis/changes.hpp"
#include "gyronoise/analysis/davar.hpp"
#include "gyronoise/analysis/davar_tracks.hpp"
#include "gyronoise/core/coefficients.hpp"
#include "gyronoise/simulator/scenario.hpp"
#include "gyronoise/simulator/truth.hpp"
#include "gyronoise/validation/scoring.hpp"

namespace gyronoise::validation {

// ---- reference edges -------------------------------------------------------------------

enum class EdgeEvent { burst, step };

/// A scripted change, at the time it is half done.
struct ReferenceEdge {
  double time_s = 0.0;
  analysis::EdgeDirection direction = analysis::EdgeDirection::onset;
  EdgeEvent event = EdgeEvent::burst;
  std::size_t event_index = 0;  ///< in Scenario::bursts or Scenario::steps
  double ramp_s = 0.0;          ///< the change runs over [time_s - ramp_s / 2, time_s + ramp_s / 2]
};

/// The reference edges of `axis` (an axis name of the scenario), in time order: a burst's
/// start + ramp / 2 (onset) and its end - ramp / 2 (rest); a step's time + ramp / 2, an
/// onset when the levels it changes rise on balance (the sum of log(new / old) over them,
/// a level from or to zero counting as a rise or a fall), a rest when they fall; a step
/// that changes no level has no edge. Throws InputError (key "axis") for an unknown axis.
std::vector<ReferenceEdge> reference_edges(const simulator::Scenario& scenario, std::string_view axis);

// ---- one record ------------------------------------------------------------------------

/// A detected edge matched to a reference edge (same direction, |error| <= margin).
struct EdgeMatch {
  std::size_t detected = 0;   ///< index in the detected edges
  std::size_t reference = 0;  ///< index in the reference edges
  double error_s = 0.0;       ///< detected - reference (signed)
  bool has_interval = false;  ///< the detector gave an interval (ci_high > ci_low)
  bool covered = false;       ///< ci_low <= reference <= ci_high
};

struct EdgeMatching {
  std::vector<EdgeMatch> matches;          ///< in reference order
  std::vector<std::size_t> missed;         ///< reference edges left unmatched
  std::vector<std::size_t> false_alarms;   ///< detected edges left unmatched
};

/// One-to-one matching of detected to reference edges of the same direction within
/// margin_s: the most matches, and among those the least total absolute error (exact,
/// by dynamic programming over the edges in time order: on a line an optimal matching
/// never crosses). margin_s >= 0 (else std::logic_error).
EdgeMatching match_edges(std::span<const analysis::DetectedEdge> detected,
                         std::span<const ReferenceEdge> reference, double margin_s);

struct EdgeScoringOptions {
  std::vector<double> margins_s{0.1, 0.2, 0.5, 1.0, 2.0};  ///< F1 at each, ascending, > 0
  double error_margin_s = 2.0;  ///< the matching the per-edge errors and coverage come from
  void validate() const;        ///< throws InputError naming the field
};

/// Counts at one margin. precision = matched / detected, recall = matched / reference,
/// F1 = 2 matched / (detected + reference); each nullopt where its denominator is 0, and
/// F1 also without reference edges (a static scenario is scored by false alarms per hour).
struct MarginScore {
  double margin_s = 0.0;
  long matched = 0;
  long missed = 0;
  long false_alarms = 0;
  double false_alarms_per_hour = 0.0;
  std::optional<double> precision;
  std::optional<double> recall;
  std::optional<double> f1;
};

struct RecordEdgeScore {
  double duration_s = 0.0;
  long reference_edges = 0;
  long detected_edges = 0;
  std::vector<MarginScore> margins;  ///< one per options.margins_s
  EdgeMatching matching;             ///< at options.error_margin_s
  std::vector<double> detected_time_s;  ///< the detected edges' times (matching indexes them)
};

/// Scores one record of duration_s (> 0) s.
RecordEdgeScore score_record_edges(std::span<const analysis::DetectedEdge> detected,
                                   std::span<const ReferenceEdge> reference, double duration_s,
                                   const EdgeScoringOptions& options = {});

// ---- over trials ---------------------------------------------------------------------

/// One row of the seed's Table 2 layout: a reference edge and where it was found.
struct ReferenceEdgeSummary {
  ReferenceEdge reference;
  long trials = 0;
  long found = 0;                        ///< trials where it was matched
  std::optional<double> mean_time_s;     ///< of the matched detections
  std::optional<double> sd_time_s;       ///< their spread (n - 1), >= 2 found
  std::optional<double> mean_error_s;
  std::optional<double> median_abs_error_s;
};

struct MarginSummary {
  double margin_s = 0.0;
  long trials_with_f1 = 0;
  std::optional<double> mean_f1;
  /// Monte Carlo standard error of mean_f1: sd / sqrt(n) over the trials (>= 2 trials).
  std::optional<double> f1_standard_error;
  std::optional<double> mean_precision;
  std::optional<double> mean_recall;
  long false_alarms = 0;
  double false_alarms_per_hour = 0.0;
};

struct EdgeStudyScore {
  long trials = 0;
  double hours = 0.0;  ///< total record time
  std::vector<ReferenceEdgeSummary> per_edge;  ///< in reference order
  std::vector<MarginSummary> margins;
  // Over every matched edge of every trial (error margin):
  long matched = 0;
  std::optional<double> median_abs_error_s;
  std::optional<double> mean_signed_error_s;
  long intervals = 0;
  long covered = 0;
  std::optional<double> coverage;
  std::optional<double> coverage_ci_low;   ///< Clopper-Pearson, 95 %
  std::optional<double> coverage_ci_high;
  // Unmatched detections at the error margin:
  long false_alarms = 0;
  double false_alarms_per_hour = 0.0;
  /// Exact (Garwood) 95 % upper bound of the false-alarm rate per hour: chi2_0.975(2k + 2) /
  /// (2 hours), meaningful with no false alarm at all (3.69 / hours).
  double false_alarms_per_hour_upper = 0.0;
};

/// Aggregates the records of one method over trials (in trial order); every record was
/// scored against `reference` with the same options.
EdgeStudyScore aggregate_edge_scores(std::span<const ReferenceEdge> reference,
                                     std::span<const RecordEdgeScore> records);

// ---- coefficient tracks ----------------------------------------------------------------

/// One window's coefficient estimates: centre time, length, and per term (indexed by
/// NoiseTerm) the estimate with its interval and resolved flag (TermSample, SI).
struct WindowEstimate {
  double time_s = 0.0;
  double window_s = 0.0;
  std::array<TermSample, 5> terms{};
};

/// The windows of a DAVAR surface with their track points (one per window, in order),
/// as WindowEstimates: the time is the middle of the window's actual span (phase points
/// [start, start + length] at t0_s + i tau0, so a shifted window near an end is placed
/// where it lies), the length L tau0; a term is estimated where the window's fit is ok
/// and the term fitted, with its interval, and is a one-sided bound where unresolved.
/// Sizes must agree (else std::logic_error).
std::vector<WindowEstimate> window_estimates(const analysis::DavarSurface& surface,
                                             const analysis::CoefficientTracks& tracks, double t0_s = 0.0);

enum class WindowClass {
  static_stretch,  ///< wholly outside every burst and edge
  burst,           ///< wholly inside a burst (between its edges' ramps)
  straddling,      ///< its span [t - W/2, t + W/2] meets an edge's ramp (or contains an abrupt edge)
};
std::string_view name(WindowClass c);  ///< "static", "burst", "straddling"

/// One term's windows of one class against the truth. The truth of a window is the
/// truth segment's coefficient at its centre; for a straddling window, the root mean
/// square of the segments' coefficients over its span (a variance-like level averages
/// linearly over a window).
struct TrackTermScore {
  NoiseTerm term = NoiseTerm::N;
  WindowClass where = WindowClass::static_stretch;
  long windows = 0;
  long estimates = 0;    ///< windows with an estimate of the term
  long unresolved = 0;   ///< of those, marked unresolved (one-sided bounds)
  std::optional<double> mean_estimate;  ///< the time average (windows are evenly spaced)
  std::optional<double> mean_truth;
  std::optional<double> bias;            ///< mean (estimate - truth)
  std::optional<double> rmse;
  std::optional<double> relative_bias;   ///< mean (estimate / truth - 1); truths > 0
  std::optional<double> relative_rmse;
  long intervals = 0;
  long covered = 0;  ///< ci_low <= truth <= ci_high (a bound: truth <= ci_high)
  std::optional<double> coverage;
  std::optional<double> coverage_ci_low;  ///< Clopper-Pearson, 95 %
  std::optional<double> coverage_ci_high;
};

struct TrackingScore {
  long static_windows = 0;
  long burst_windows = 0;
  long straddling_windows = 0;
  std::vector<TrackTermScore> scores;  ///< per term of `terms`, per class (static, burst, straddling)
};

/// The class of a window against the reference edges and the bursts of the truth.
WindowClass classify_window(double time_s, double window_s, std::span<const ReferenceEdge> edges,
                            const simulator::AxisTruth& truth);

/// Scores the windows (of one trial or many, concatenated: the truth is the scenario's)
/// of the listed terms against `truth` (the axis's truth segments).
TrackingScore score_tracks(std::span<const WindowEstimate> windows, const simulator::AxisTruth& truth,
                           std::span<const ReferenceEdge> edges, std::span<const NoiseTerm> terms);

}  // namespace gyronoise::validation
