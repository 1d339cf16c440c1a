#pragma once
// Mutation points: where the noise of a record changes (a disturbance starts or ends).
// Two families of detectors, both usable on real records without a truth:
//  * on a DAVAR output (the short-tau deviation, a coefficient track, the adaptive window
//    trace), as the seed paper does: detect_edges_on_trace;
//  * penalised segmentation of the record itself (PELT, Killick et al. 2012; binary
//    segmentation): segment_record.
// The rules, what they assume and how a centred window's smear is corrected: docs/changes.md.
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
/// two segments of min_segment. PELT is exact (equal to optimal partitioning); its
/// work grows with the square of each stationary stretch's length in units, so
/// block = 1 suits short records only (docs/changes.md, "PELT, exact").
Segmentation segment_record(std::span<const double> y, double tau0, double t0_s,
                            const SegmentationOptions& options);

// ---- edges on a DAVAR output ----------------------------------------------------------

struct TraceEdgeOptions {
  double min_duration_s = 0.0;  ///< a disturbed stretch shorter than this is ignored (0 = default)
  double hysteresis = 0.0;      ///< fraction of the log-level contrast (0 = default)
  double confidence = 0.95;
  void validate() const;
};

/// A DAVAR trace: value[k] at time_s[k] (ascending), each from a centred window of
/// window_s[k] seconds (the smear a centred window gives an edge is corrected with it).
struct DavarTrace {
  std::vector<double> time_s;
  std::vector<double> value;     ///< > 0: a deviation, a coefficient, or 1 / window length
  std::vector<double> window_s;
};

std::vector<DetectedEdge> detect_edges_on_trace(const DavarTrace& trace,
                                                const TraceEdgeOptions& options);

}  // namespace gyronoise::analysis
