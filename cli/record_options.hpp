#pragma once
// The record-input options shared by the sub-commands that analyse a record
// (`gyronoise allan`, `gyronoise fit`): the positional FILE ("-" = standard input),
// --format, --rate, --column, --time-column, --decimal-comma, --time-tolerance,
// --input-kind, --units, and --output-units. Parsing rules live in io/record_reader.hpp; this file
// maps options to them, loads the record with its phase (LoadedRecord) and resolves the
// units results are reported in.
//
// Result units. Estimates come out in the record's own units: deviations in its rate
// unit (the sample unit of a rate record, the angle unit per second of an angle
// record) and TDEV in its angle unit (the integrated unit: rad for rad/s, deg for
// deg/h, s for dimensionless data). --output-units names another rate unit of the
// same dimension (deg/h for a rad/s record, say); TDEV then goes to the angle unit
// that rate unit integrates to (units::angle_unit_of_rate: deg/h -> deg, urad/s -> urad;
// rad when there is none, e.g. mrad/s; s for 1).
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "gyronoise/analysis/allan.hpp"
#include "gyronoise/core/error.hpp"
#include "gyronoise/core/time_series.hpp"
#include "gyronoise/core/units.hpp"
#include "gyronoise/io/bag_stamps.hpp"
#include "gyronoise/io/imu_bag.hpp"
#include "gyronoise/io/record_reader.hpp"

namespace gyronoise::cli {

/// Values of the record options as typed; defaults as documented in --help.
struct RecordOptions {
  std::string path;                ///< FILE, or "-" for standard input
  std::string format = "auto";     ///< auto, csv, text, f64
  double rate_hz = 0.0;            ///< --rate, Hz; 0 = from the time column
  std::string column;              ///< --column: name or 1-based index; "" = first non-time column
  std::string time_column;         ///< --time-column: name, index, "none"; "" = detect by name
  std::string time_unit;           ///< --time-unit: s, ms, us, ns, min, h; "" = from the column name
  bool decimal_comma = false;      ///< --decimal-comma: ',' is the decimal separator
  double time_tolerance = 1e-6;    ///< --time-tolerance, relative to the median step
  std::string input_kind = "rate"; ///< rate or angle
  std::string units;               ///< --units; "" = from the column name, else rad/s or rad
  std::string output_units;        ///< --output-units; "" = the record's own units
  std::optional<double> start_s;   ///< --start: first sample analysed, s from the record's start
  std::optional<double> end_s;     ///< --end: end of the analysed stretch, s; none = the record's end
  // Bags (ROS 1 .bag, ROS 2 .db3 / .mcap or bag directory; io/imu_bag.hpp, docs/bags.md):
  std::string topic;               ///< --topic: sensor_msgs/Imu topic; "" = the only one
  std::string axis;                ///< --axis: gx|gy|gz|ax|ay|az|gyro|accel|all; "" = gyro (the three angular rates)
  std::string bag_time;            ///< --time: header (header.stamp) or receive (the bag's record time); "" = header

  /// True when --topic, --axis or --time was given (they apply to bags only).
  bool bag_options_given() const { return !topic.empty() || !axis.empty() || !bag_time.empty(); }

  /// The reader options these values stand for (throws InputError on a bad value).
  io::RecordReadOptions read_options() const;
};

/// The sample rate the CLI accepts, Hz: (0, kMaxRateHz]. Past 1 GHz tau0^2 nears the
/// smallest normal double in the variance formulas, and no gyro samples that fast.
inline constexpr double kMaxRateHz = 1e9;

/// Adds FILE and the record options to a sub-command, bound to `options`. Each value
/// is checked as typed (cli/option_checks.hpp): a value outside its option's range is a
/// usage error (exit 2).
void add_record_options(CLI::App& app, RecordOptions& options);

/// The rules between record options that need no file (exit 2, UsageError): --end
/// after --start. Called by each action before it opens the record.
void check_record_options(const RecordOptions& options);

/// A record read for analysis, with everything an analysing command needs from it: the
/// one record-loading path of allan and fit (and of every command that analyses a record).
struct LoadedRecord {
  io::Record record;          ///< the samples as read, cut to --start / --end
  std::vector<double> phase;  ///< analysis::record_phase of them
  /// Index in the file's record of the first sample kept (--start), so that the time of
  /// sample i of the stretch is (first_sample + i) * tau0 from the record's first sample.
  std::size_t first_sample = 0;
  /// Runs estimator e over the record's phase (analysis::allan with its rate unit); a rule
  /// broken there (too short for the estimator or for a listed tau) names the file.
  analysis::AllanCurve curve(analysis::Estimator e, const analysis::AllanOptions& options) const;
  /// Runs `work` (about this record, e.g. a check of the grid); an InputError that names
  /// no file gets this record's name and "[estimator, N samples]" added.
  template <class Work>
  auto about(analysis::Estimator e, Work&& work) const {
    try {
      return work();
    } catch (const InputError& error) {
      rethrow_naming_record(error, e);
    }
  }
  const std::string& source() const { return record.info.source; }
  const TimeSeries& series() const { return record.series; }

 private:
  [[noreturn]] void rethrow_naming_record(const InputError& error, analysis::Estimator e) const;
};

/// Reads the record the options describe and its phase (InputError on any bad input,
/// a constant record included; UsageError when the reader finds --units unfit for
/// --input-kind, which needs no file either).
LoadedRecord load_record(const RecordOptions& options);

/// One analysed stream of what FILE holds: a CSV / text / f64 record is one stream
/// (axis empty); a bag gives one per axis asked with --axis, in gx gy gz ax ay az order.
struct LoadedAxis {
  std::string axis;            ///< "gx" ... "az"; empty for a record that is not a bag
  std::string topic;           ///< the bag's topic; empty for a record that is not a bag
  bool accelerometer = false;  ///< ax, ay, az: values in m/s^2 (the fit's N/B/K are VRW, B, ARW of acceleration)
  LoadedRecord record;
  /// A bag's storage format ("ros1", "ros2-sqlite3", "mcap") and the analysis of its
  /// stamps (the rate, jitter, gaps and the stretch analysed; io/bag_stamps.hpp); the
  /// same for every axis of one bag. Empty / nullopt for a record that is not a bag.
  std::string bag_format;
  std::optional<io::StampReport> stamps;
};

/// The axes --axis names, in gx gy gz ax ay az order: one axis, gyro (gx gy gz), accel
/// (ax ay az) or all; "" is gyro. Throws UsageError for any other value.
std::vector<io::ImuAxis> parse_axes(const std::string& text);

/// Reads FILE as a bag when its content is one (io::detect_bag_format), else as a record
/// (load_record). The bag's stamps are analysed (rate, jitter, gaps; docs/bags.md states
/// the rule for gaps and reordered messages) and each axis becomes a LoadedRecord.
/// --topic, --axis and --time on a record that is not a bag are a usage error, and so
/// are the options of text records on a bag (--column, --time-column, --time-unit,
/// --rate, --units, --input-kind angle, --decimal-comma, --format other than auto).
/// One line per bag on standard error states its stamps (StampReport::summary), and a
/// warning when header stamps were all zero and the receive times were used instead.
std::vector<LoadedAxis> load_axes(const RecordOptions& options);

/// Units results are reported in, and the factors from the record's own units.
struct ResultUnits {
  units::Unit rate;           ///< deviations and other rate-like results
  units::Unit angle;          ///< TDEV and other integrated (angle-like) results
  double rate_factor = 1.0;   ///< result_in_rate_unit = factor * value_in_record_rate_unit
  double angle_factor = 1.0;  ///< result_in_angle_unit = factor * value_in_record_angle_unit
};

/// Resolves --output-units (empty: the record's own units) for a record read with the
/// given unit and kind. Throws InputError naming --output-units if the unit is unknown
/// or of another dimension than the record's results.
ResultUnits result_units(const TimeSeries& record, const std::string& output_units);

}  // namespace gyronoise::cli
