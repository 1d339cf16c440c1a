#pragma once
// Mutation points: where the noise of a record changes (a disturbance starts or ends).
// Two families of detectors, both usable on real records without a truth:
//  * on a DAVAR output (the short-tau deviation, a coefficient track, the adaptive window
//    trace), as the seed paper does: detect_edges_on_trace;
//  * penalised segmentation of the record itself (PELT, Killick et al. 2012; binary
//    segmentation): segment_record.
// The rules, what they assume and how a centred window's smear is corrected: docs/changes.md
// (segmentation) and docs/changes-davar.md (edges on a DAVAR output).
#include <span>
#include <string_view>
#include <vector>

namespace gyronoise::analysis {

enum class EdgeDirection {
  onset,   ///< the start of a disturbance: the noise level rises
  rest,    ///< the return to rest: the noise level falls
};
std::string_view name(EdgeDirection d);  ///< "onset", "rest"

/// One detected change, times in s on the record's time axis.
struct DetectedEdge {
  double time_s = 0.0;
  double ci_low_s = 0.0;   ///< interval at the detector's confidence (ci_low <= time <= ci_high)
  double ci_high_s = 0.0;
  EdgeDirection direction = EdgeDirection::onset;
  double contrast = 1.0;   ///< ratio of the levels after / before (variance-like, > 0)
};

// ---- penalised segmentation ---------------------------------------------------------

enum class SegmentationMethod { pelt, binseg };
enum class SegmentCost {
  variance,       ///< Gaussian change in variance, known (zero or removed) mean
  mean_variance,  ///< Gaussian change in mean and variance
};
enum class PenaltyKind { bic, mbic, manual };

struct SegmentationOptions {
  SegmentationMethod method = SegmentationMethod::pelt;
  SegmentCost cost = SegmentCost::variance;
  PenaltyKind penalty = PenaltyKind::mbic;  ///< bic: (p+1) log n; mbic: (p+2) log n + log n_i
  double penalty_value = 0.0;   ///< for manual: the penalty per change, > 0 (else ignored)
  long min_segment = 0;         ///< in analysed units (blocks or samples); 0 = default (2)
  /// Samples per block of short-block variances the cost runs on (1 = the samples
  /// themselves); 0 = default: 10 for the variance cost, 1 for mean_variance (which
  /// runs on samples only). docs/changes.md, "The analysed units".
  long block = 0;
  double confidence = 0.95;     ///< of each edge's interval
  int max_changes = 0;          ///< binseg only: at most this many (0 = penalty alone)
  /// Refine each change with a transition model (two levels joined by a ramp of unknown
  /// width in [0, max_transition_s], linear in the standard deviation): the edge is the
  /// ramp's midpoint and the interval the midpoint's profile (docs/changes.md, "Ramped
  /// edges"). Variance cost only; false = the abrupt change's boundary and profile.
  bool refine_transitions = true;
  double max_transition_s = 3.0;  ///< the widest transition tried, s, > 0
  void validate() const;        ///< throws InputError naming the option
};

struct Segmentation {
  std::vector<long> change_samples;  ///< sample indices where a new segment starts, ascending
  std::vector<DetectedEdge> edges;   ///< one per change, times from t0 + i tau0
  double penalty = 0.0;              ///< the penalty used per change
  /// The penalised cost of the partition found: sum of the segments' -2 log-likelihoods
  /// + penalty per change (on samples exactly changepoint's; on blocks up to a constant
  /// of the data alone, docs/changes.md "Costs").
  double cost = 0.0;
};

/// Segments rate samples y (tau0 s apart, the first at t0_s). Throws InputError for
/// invalid options, a non-finite sample, a constant record, or a record too short for
/// two segments of min_segment. PELT is exact (equal to optimal partitioning); where no
/// change prunes its candidates (a stationary stretch) the ones far above the minimum
/// are parked under a lower bound and woken only when it nears the minimum, which keeps
/// the work near linear on the records measured (docs/changes.md, "PELT, exact" and
/// "Parked candidates"); block = 1 on long records is untimed.
Segmentation segment_record(std::span<const double> y, double tau0, double t0_s,
                            const SegmentationOptions& options);

/// The samples per analysed unit the options give (`block`, its default filled in: 10 for
/// the variance cost, 1 for mean_variance), e.g. to turn a minimum segment in seconds
/// into units.
long segmentation_block(const SegmentationOptions& options);

// ---- edges on a DAVAR output ----------------------------------------------------------

struct TraceEdgeOptions {
  /// A disturbance whose located duration (rest edge - onset edge) is shorter than this
  /// is ignored, both its edges dropped; 0 = none (the threshold alone decides).
  double min_duration_s = 0.0;
  /// Half the hysteresis band around the midpoint, as a fraction of the stretch's log
  /// contrast: the trace enters a disturbance above the midpoint + hysteresis and leaves
  /// it below the midpoint - hysteresis; in (0, 0.5), or 0 = default (0.25).
  double hysteresis = 0.0;
  double confidence = 0.95;     ///< of each edge's interval, two-sided, in (0, 1)
  /// How the trace's value relates to the window-averaged variance-like level v of the
  /// samples in its window: value ~ v^level_power. 0.5 for a deviation or a white-noise
  /// coefficient (N), 1 for a variance; 0 = the value is not such an average (the
  /// adaptive window trace): the edge is taken where the trace crosses the midpoint,
  /// with no contrast correction. The smear correction: docs/changes-davar.md, s.3.
  double level_power = 0.5;
  void validate() const;        ///< throws InputError naming the option
};

/// A DAVAR trace: value[k] at time_s[k] (ascending), each from a centred window of
/// window_s[k] seconds (the smear a centred window gives an edge is corrected with it).
struct DavarTrace {
  std::vector<double> time_s;
  std::vector<double> value;     ///< > 0: a deviation, a coefficient, or 1 / window length
  std::vector<double> window_s;
};

/// The fraction of a centred window that must lie past a step of variance contrast c
/// (the level after / before, > 0) for the log of the window-averaged level to be at
/// the midpoint of its two plateaus: (sqrt(c) - 1) / (c - 1) = 1 / (1 + sqrt(c)); 1/2
/// at c = 1. Symmetric: f(1/c) = 1 - f(c). docs/changes-davar.md, s.3.
double smear_midpoint_fraction(double variance_contrast);

/// Edges of the disturbed stretches of a trace (a disturbance raises the value), in
/// time order, each with its interval at options.confidence and its direction. The
/// rule, what it assumes and the interval: docs/changes-davar.md. Throws InputError
/// (key "time_s", "value" or "window_s") for a trace of unequal sizes, fewer than 8
/// points, times not finite and strictly ascending, or a value or window not finite
/// and > 0; and for invalid options.
std::vector<DetectedEdge> detect_edges_on_trace(const DavarTrace& trace,
                                                const TraceEdgeOptions& options);

}  // namespace gyronoise::analysis
