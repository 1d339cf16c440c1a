#pragma once
// Writers of Allan-family results (analysis::AllanCurve) as a human table, CSV or JSON.
//
// Every number is written as it is held (already in the report's units); every column
// and field names its unit. The writers refuse a non-finite number (a programmer
// error: the Allan engine never returns one) rather than print "nan".
//
// JSON (nlohmann-json), one entry per estimator, in the order of the report:
//   { "source": "...", "data_column": "...", "input_kind": "rate"|"angle",
//     "input_unit": "rad/s", "samples": 1000, "sample_interval_s": 0.01,
//     "confidence": 0.683, "noise_id": "auto"|"fixed",  ["alpha": 0,]
//     "estimators": { "oadev": { "title": "...", "unit": "rad/s",
//        "points": [ { "tau_s", "m", "n", "deviation", "ci_low", "ci_high",
//                      "edf", "alpha" }, ... ] }, ... } }
// deviation, ci_low and ci_high are in the estimator's "unit"; tau_s in s; n is the
// number of terms averaged (Stable32's "#"); alpha the power-law noise type used for
// the EDF. Doubles are written with the shortest round-trip representation.
//
// CSV: a header line, then one row per (estimator, tau):
//   estimator,unit,tau_s,m,n,deviation,ci_low,ci_high,edf,alpha
#include <string>
#include <string_view>
#include <vector>

#include "gyronoise/analysis/allan.hpp"
#include "gyronoise/core/time_series.hpp"
#include "gyronoise/io/bag_stamps.hpp"

namespace gyronoise::io {

/// One curve with the unit its deviations are expressed in.
struct ReportedCurve {
  analysis::AllanCurve curve;  ///< deviation, ci_low, ci_high in `unit`
  std::string unit;            ///< e.g. "rad/s", "deg/h", "1"; TDEV: an angle or time unit
};

/// Everything a report states about one analysis run.
struct AllanReport {
  std::string source;                  ///< record file name, "-" for standard input
  std::string data_column;             ///< column analysed
  SampleKind input_kind = SampleKind::rate;
  std::string input_unit;              ///< unit of the record's samples
  long samples = 0;                    ///< samples in the record
  double sample_interval_s = 1.0;      ///< tau0, s
  double confidence = 0.683;           ///< two-sided probability of [ci_low, ci_high]
  /// how each tau's alpha was chosen (per_tau is the library's, not the CLI's)
  analysis::NoiseIdPolicy::Mode noise_id = analysis::NoiseIdPolicy::Mode::automatic;
  int fixed_alpha = 0;                 ///< the alpha used everywhere when noise_id is fixed
  std::vector<ReportedCurve> curves;   ///< one per estimator, in the order asked for
};

enum class AllanOutputFormat { table, csv, json };

/// "table", "csv", "json".
std::string_view name(AllanOutputFormat format);
/// Parses the names above; throws InputError naming the value and the choices.
AllanOutputFormat parse_allan_output_format(std::string_view text);

/// Fixed-width text: a comment block describing the run, then one block per estimator
/// whose column headers carry the unit, e.g. "deviation [rad/s]". Five significant
/// digits, as Stable32 prints.
std::string format_allan_table(const AllanReport& report);
/// CSV as described in the file comment, full precision.
std::string format_allan_csv(const AllanReport& report);
/// JSON as described in the file comment, pretty-printed with two-space indent.
std::string format_allan_json(const AllanReport& report);
/// Dispatch by format.
std::string format_allan(const AllanReport& report, AllanOutputFormat format);

// ---- Bags (docs/bags.md "Outputs"): one report per axis of one topic.
struct AxisAllanReport {
  std::string axis;     ///< "gx" ... "az"
  AllanReport report;   ///< the single-axis report (data_column = the axis)
};
struct BagAllanReport {
  std::string source;   ///< the bag's path
  std::string format;   ///< "ros1", "ros2-sqlite3", "mcap"
  std::string topic;
  StampReport stamps;   ///< the same for every axis
  std::vector<AxisAllanReport> axes;
};
/// JSON: { "source", "format", "topic", "stamps": {...} (bag_stamps_json.hpp's form),
///         "axes": [ { "axis": "gx", "topic": ..., <the single-axis document> }, ... ] }
/// CSV: the single-axis CSV with a first column `axis`. Table: a preamble naming the
/// bag, its topic and stamps, then each axis's table under "# ==== axis gx".
std::string format_allan_bag(const BagAllanReport& bag, AllanOutputFormat format);

}  // namespace gyronoise::io
