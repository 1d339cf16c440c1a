#pragma once
// Writers of a `gyronoise changes` run (docs/changes.md, "The changes command"): the
// edges each detector found, the segments between them with the noise coefficients
// fitted on each, and, given a truth, the score of the edges against it.
//
// Times are in s on the record's time axis, counted from the record's first sample
// (time_offset_s is where the analysed stretch starts, --start), so that they line up
// with a truth's. Coefficients are in their conventional units (core/coefficients.hpp);
// every column name and JSON key carries its unit.
//
// table: per method its edges (time, interval, direction, contrast; with a truth the
// matched reference edge, the signed error and whether the interval covers it), its
// segments with N, B, K and their intervals, and with a truth the F1 per margin.
//
// csv, one row per segment of each method (segments in time order):
//   method,segment,start_s,end_s,fit_start_s,fit_end_s,fit_samples,
//   N [deg/sqrt(h)],N_ci_low [deg/sqrt(h)],N_ci_high [deg/sqrt(h)],N_resolved, (B, K alike)
//   fit_ok,chi2_per_dof,edge_time_s,edge_ci_low_s,edge_ci_high_s,edge_direction,edge_contrast
// and, given a truth: reference_s,error_s,covered. The edge cells describe the edge the
// segment starts with (empty for the first segment); a reference cell is empty where that
// edge matched no reference edge. An unresolved coefficient's interval is its one-sided
// bound [0, ci_high] and resolved is 0; the cells of a segment whose fit failed are empty.
//
// json (nlohmann), everything:
//   { "source", "data_column", "samples", "sample_interval_s", "time_offset_s",
//     "edge_confidence", "fit_confidence", "truth": { "source", "axis" } (given a truth),
//     "methods": [ { "method", "penalty" (segmentation), "edges": [ { "time_s", "ci_low_s",
//       "ci_high_s", "direction", "contrast" } ], "segments": [ { "start_s", "end_s",
//       "fit_start_s", "fit_end_s", "fit_samples", "fit_ok", "failure", "chi2_per_dof",
//       "N_deg_per_sqrt_h": { "value", "ci_low", "ci_high", "resolved" }, "B_deg_per_h",
//       "K_deg_per_h_sqrt_h" } ], "score": { "reference_edges", "detected_edges",
//       "duration_s", "matches": [ { "reference_s", "detected_s", "direction", "error_s",
//       "covered" } ], "missed_s": [...], "false_alarms_s": [...], "margins": [
//       { "margin_s", "matched", "missed", "false_alarms", "false_alarms_per_hour",
//         "precision", "recall", "f1" } ] } (given a truth) } ] }
// A value that does not exist (a failed fit's coefficient, F1 without reference edges)
// is null, never NaN.
#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "gyronoise/analysis/changes.hpp"
#include "gyronoise/analysis/fit.hpp"
#include "gyronoise/core/coefficients.hpp"
#include "gyronoise/io/bag_stamps.hpp"
#include "gyronoise/validation/edge_scoring.hpp"

namespace gyronoise::io {

/// The stretch between two edges and the fit of its OADEV curve.
struct ChangesSegment {
  double start_s = 0.0;      ///< the edge it starts at (the record's start for the first)
  double end_s = 0.0;        ///< the next edge (the record's end for the last)
  double fit_start_s = 0.0;  ///< the stretch fitted: the edges' intervals left out
  double fit_end_s = 0.0;
  long fit_samples = 0;
  bool fit_ok = false;
  std::string failure;       ///< the rule the stretch broke when !fit_ok (too short, ...)
  double chi2_per_dof = 0.0;
  std::array<analysis::TermEstimate, 5> terms{};  ///< indexed by NoiseTerm, SI
};

/// One detector's result on the record.
struct ChangesMethodResult {
  std::string method;                     ///< "pelt", "binseg", "davar:1001", "davar:adaptive"
  std::optional<double> penalty;          ///< the segmentation's penalty per change
  std::vector<analysis::DetectedEdge> edges;  ///< in time order
  std::vector<ChangesSegment> segments;   ///< edges.size() + 1, in time order
  std::vector<validation::ReferenceEdge> reference;     ///< given a truth
  std::optional<validation::RecordEdgeScore> score;    ///< given a truth
};

struct ChangesReport {
  std::string source;
  std::string data_column;
  long samples = 0;
  double sample_interval_s = 1.0;
  double time_offset_s = 0.0;
  double edge_confidence = 0.95;
  double fit_confidence = 0.95;
  std::vector<NoiseTerm> terms{NoiseTerm::N, NoiseTerm::B, NoiseTerm::K};
  std::string truth_source;  ///< empty without a truth
  std::string truth_axis;
  std::vector<ChangesMethodResult> methods;

  /// Throws std::logic_error (GYRONOISE_EXPECTS) unless every method has one segment
  /// more than edges, the score is there exactly when a truth is, and every number to
  /// be written is finite.
  void check() const;
};

enum class ChangesOutputFormat { table, csv, json };
std::string_view name(ChangesOutputFormat format);                       ///< "table", "csv", "json"
ChangesOutputFormat parse_changes_output_format(std::string_view text);  ///< throws InputError

std::string changes_table(const ChangesReport& report);
std::string changes_csv(const ChangesReport& report);
std::string changes_json(const ChangesReport& report);
std::string format_changes(const ChangesReport& report, ChangesOutputFormat format);

/// `gyronoise changes` of a bag's axes (docs/bags.md, "Outputs of several axes"): one
/// report per axis (gyro axes: the segments' N, B, K are the gyro's), in one document.
struct AxisChangesReport {
  std::string axis;       ///< "gx", "gy", "gz"
  ChangesReport report;   ///< the single-axis report (data_column = the axis)
};
struct BagChangesReport {
  std::string source;     ///< the bag's path
  std::string format;     ///< "ros1", "ros2-sqlite3", "mcap"
  std::string topic;
  StampReport stamps;     ///< the same for every axis
  std::vector<AxisChangesReport> axes;
};
/// table: a preamble (bag, topic, stamps), then each axis's table under "# ==== axis gx";
/// csv: the single-axis CSV with a first column `axis`; json: { "source", "format",
/// "topic", "stamps", "axes": [ { "axis", "topic", <the single-axis document> } ] }.
std::string format_changes_bag(const BagChangesReport& bag, ChangesOutputFormat format);

}  // namespace gyronoise::io
