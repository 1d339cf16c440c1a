#pragma once
// Readers of gyro records (rate or angle samples, uniformly spaced in time).
//
// Formats
//  * csv   comma-separated, normally with a header line naming the columns.
//  * text  whitespace-separated (spaces or tabs), one or more numeric columns; a first
//          line that is not all numbers is taken as a header. Stable32-style
//          single-column phase or frequency files are this format.
//  * f64   raw little-endian IEEE-754 float64, one sample after another, no header.
// In csv and text, blank lines and lines whose first non-blank character is '#' are
// skipped anywhere; '\r\n' and old-Mac '\r' line ends and a UTF-8 byte-order mark are
// accepted. Text that is not UTF-8 is refused with what it is and what to do: UTF-16
// or UTF-32 ("convert to UTF-8"), gzip/xz/bzip2/zstd/zip ("decompress it first"),
// other binary data (the offset of its first NUL or control byte).
// RecordFormat::automatic picks f64 for a ".f64" name, csv for ".csv" or when the
// first content line holds a ',' or ';', and text otherwise (standard input: by content).
//
// Separators (csv): ';' when the first content line holds one, else ','; a .csv with
// neither but tabs is tab-separated. Decimal commas ("0,0013") are read only with
// RecordReadOptions::decimal_comma (the cells are then separated by ';', tabs or
// blanks); without it a file written so is refused, naming the line and the option:
// a cell that holds a decimal-comma number, or a comma-separated first row whose
// words all are ("0,0013568": a leading zero after the comma, or several words).
//
// Columns (csv, text) are chosen by name (exact, as in the header) or by 1-based
// index, as gnuplot and cut count them.
//  * Time column: by default the one header name that time_column_scale() accepts:
//    t, time, timestamp or stamp, optionally with a time unit ("t_ms", "time_us",
//    "timestamp_ns", "time [s]", "time (ms)"; s, ms, us, ns, min, h), or any name
//    starting with "time" (seconds); case-insensitive. Its values are converted to
//    seconds; they must increase, and be uniform (see RecordReadOptions::time_tolerance);
//    it is checked while reading and not kept. Two such names (t_s,time,rate) are
//    ambiguous: refused, naming both, unless --time-column chooses.
//  * Data column: by default the first column that is neither the time column nor
//    named as one. A name given twice in the header is refused when chosen by name.
//  * A file of several columns without a header needs an explicit data column:
//    with no names, a time column cannot be told from a data column.
//
// Units of the data column (see unit_from_column_name): an explicit unit wins; else a
// unit named at the end of the column name ("rate_x_rad_s" -> rad/s,
// "gyro [deg/h]" -> deg/h); else rad/s for rate records and rad for angle records.
//
// Exit codes (the project's rule, applied by the CLI): a command-line value wrong in
// itself is usage (UsageError, 2); what only the file shows (content, a column it
// lacks, its size against the memory) is input (InputError, 1); anything else is a bug.
// Every rule broken throws InputError naming the source, the line (csv/text) or the
// sample and byte offset (f64), the column and the value (made printable: non-printable
// bytes as \xNN, cut to 80 characters). An option value wrong in itself (--rate outside
// [1e-9, 1e12] Hz, --time-tolerance, an unknown --units or one of another kind than
// --input-kind, --decimal-comma on f64) throws UsageError. The
// result never holds a NaN or an infinity; its duration N * tau0 is finite.
//
// Sizes are checked before allocating: the sample vector (8 bytes per line or sample)
// must fit in the memory available (MemAvailable and ulimit -v), and a stream (pipe,
// device such as /dev/zero) is read to at most half of it; text streams holding binary
// data stop after their first 64 KiB.
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

#include "gyronoise/core/time_series.hpp"
#include "gyronoise/core/units.hpp"

namespace gyronoise::io {

enum class RecordFormat { automatic, csv, text, f64 };

/// "auto", "csv", "text", "f64".
std::string_view name(RecordFormat format);
/// Parses the names above; throws InputError naming the value and the choices.
RecordFormat parse_record_format(std::string_view text);

struct RecordReadOptions {
  RecordFormat format = RecordFormat::automatic;
  /// Data column: a header name or a 1-based index. Empty: the first non-time column
  /// (or the only column). f64 has one column and accepts only "" or "1".
  std::string data_column;
  /// Time column (seconds): a header name, a 1-based index, "none" to ignore its
  /// timestamps (a column detected by its name is still not the default data column),
  /// or empty to detect one by its name (see the file comment).
  std::string time_column;
  /// Unit of the time column's values: s, ms, us, ns, min or h (with their long
  /// spellings), overriding the unit its name states. Empty: from the name ("t_ms",
  /// "time [ns]"), else seconds; a column that states no unit and holds values past 1e11
  /// (over 3,000 years in seconds, such as ROS's nanoseconds since 1970) is refused.
  std::string time_unit;
  /// Sample rate, Hz, in [1e-9, 1e12] (a sample interval of 1e-12 s to 1e9 s; a time
  /// column's step must lie there too). 0: taken from the time column, which is then
  /// required. When both are present they must agree within time_tolerance.
  double sample_rate_hz = 0.0;
  /// The numbers are written with a decimal comma ("0,0013"): every ',' is read as '.',
  /// and cells are separated by ';' (when the first line holds one), tabs or blanks.
  bool decimal_comma = false;
  /// rate: angular rate (or fractional frequency); angle: integrated angle (phase).
  SampleKind kind = SampleKind::rate;
  /// Unit of the data column (a symbol of core/units.hpp). Rate records: a rate unit
  /// (rad/s, deg/s, deg/h, ...) or "1" for dimensionless data such as fractional
  /// frequency. Angle records: an angle unit (rad, deg, arcsec, urad), or "s" for the
  /// phase of fractional-frequency data ("1" is accepted as the same). Empty: from the
  /// column name, else rad/s (rate) or rad (angle).
  std::string unit;
  /// Largest accepted relative deviation of a time step from the expected step, the
  /// median of the first 1000 steps. A step dt from t_prev to t is uniform when
  ///   |dt - expected| <= time_tolerance * expected + 8 ulp(max(|t_prev|, |t|))
  /// (the second term absorbs the rounding of the timestamps themselves). Every step
  /// must also be > 0. The sample interval is then the mean step. Default 1e-6.
  double time_tolerance = 1e-6;

  /// Parser threads for large csv/text records: 0 (default) or 2 splits the rows after
  /// the first 1001 over two threads when at least parallel_min_bytes of text remain;
  /// 1 reads sequentially. Parsing is exact, so the samples and the errors reported
  /// are the same either way.
  int parser_threads = 0;
  /// See parser_threads; default 16 MiB (about 500,000 rows of the simulator's CSV).
  std::size_t parallel_min_bytes = std::size_t{16} << 20;

  /// Throws UsageError naming the option and the value if one is out of range.
  void validate() const;
};

/// What was read, for reports and error messages.
struct RecordInfo {
  enum class UnitOrigin { option, column_name, default_unit };
  std::string source;          ///< file name, "-" for standard input
  RecordFormat format = RecordFormat::automatic;  ///< the format actually read
  std::string data_column;     ///< header name, or "column N" without a header
  std::string time_column;     ///< as data_column; empty when no time column was used
  UnitOrigin unit_origin = UnitOrigin::default_unit;
  long first_data_line = 0;    ///< 1-based line of the first sample (0 for f64)
};

struct Record {
  TimeSeries series;  ///< values in series.unit, sample interval in s
  RecordInfo info;
};

/// Reads a record from a file, or from standard input when path is "-".
/// Text formats are parsed from one whole-file buffer (mmap) with std::from_chars;
/// f64 is read with one read() straight into the sample vector.
Record read_record(const std::string& path, const RecordReadOptions& options);

/// Parses a record held in memory (e.g. standard input already read, or a test
/// string). `source` names it in error messages and, when options.format is
/// automatic, picks the format by its extension as read_record does.
Record parse_record(std::string_view content, const std::string& source,
                    const RecordReadOptions& options);

/// The unit named at the end of a column name, if any: "name [unit]" or "name (unit)",
/// else the last two '_'-separated tokens joined by '/' ("x_rad_s" -> rad/s,
/// "x_deg_h" -> deg/h), else the last token ("x_dps" -> deg/s, "x_rad" -> rad).
/// Only symbols and aliases of core/units.hpp count.
std::optional<units::Unit> unit_from_column_name(std::string_view column_name);

/// Seconds per unit of a column so named when the name is a time column's (see the
/// file comment): "t" 1, "t_ms" 1e-3, "timestamp_ns" 1e-9, "time (ms)" 1e-3; else nullopt.
std::optional<double> time_column_scale(std::string_view column_name);

/// Seconds per unit of a column chosen as the time column (by --time-column or by its
/// name): its time-column unit (time_column_scale), else the unit its name ends in
/// ("elapsed_ms" -> 1e-3), else 1 (seconds).
double chosen_time_column_scale(std::string_view column_name);

/// True for the names taken as a time column by default (time_column_scale has a value).
bool is_time_column_name(std::string_view column_name);

}  // namespace gyronoise::io
