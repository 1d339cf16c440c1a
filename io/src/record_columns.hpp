#pragma once
// The columns of a delimited record (record_reader.hpp, "Columns" and "Units"): the
// header's layout, the time and data columns chosen by name or index, and the unit of
// the data column. Private to the io library.
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "delimited_text.hpp"
#include "gyronoise/core/units.hpp"
#include "gyronoise/io/record_reader.hpp"

namespace gyronoise::io::detail {

/// The header of a delimited record: separator, names and cells per row.
struct Layout {
  char sep = ',';
  bool has_header = false;
  std::vector<std::string> names;  // header names (empty without a header)
  std::size_t count = 0;           // cells per row
  long header_line = 0;

  /// A column as messages and reports show it (names made printable, cut to 80 chars).
  std::string label(std::size_t index) const;
  /// The first 20 columns' labels ("t, gx, ... (31 columns)").
  std::string list() const;
};

constexpr std::size_t kNoColumn = std::numeric_limits<std::size_t>::max();

/// The columns whose names make them time columns (time_column_scale).
std::vector<std::size_t> time_like_columns(const Layout& layout);

/// The time column: named by the option, or the one column whose name is a time
/// column's (several: ambiguous, refused); kNoColumn without one or with "none".
std::size_t resolve_time_column(const Layout& layout, const RecordReadOptions& options,
                                const std::vector<std::size_t>& time_like, const std::string& source);

/// The data column: named by the option, else the first column that is neither the
/// time column nor named as one.
std::size_t resolve_data_column(const Layout& layout, const RecordReadOptions& options, std::size_t time,
                                const std::vector<std::size_t>& time_like, const std::string& source);

/// The time column's seconds per unit (1 for a column chosen by index, or none);
/// options.time_unit, when given, instead.
double time_scale_of(const Layout& layout, std::size_t time, const RecordReadOptions& options);

/// Seconds per unit of a time unit's name (s, ms, us, ns, min, h and long spellings), 0
/// when it names none.
double seconds_per_time_unit(std::string_view unit);

/// Whether the time column's unit is stated: by options.time_unit, or by its name
/// ("t_ms", "time [s]"); false for a plain "time" or a column chosen by index.
bool time_unit_stated(const Layout& layout, std::size_t time, const RecordReadOptions& options);

/// The unit --units names, for the record kind --input-kind names: both on the
/// command line, so a wrong one is a UsageError.
units::Unit unit_option(const RecordReadOptions& options);

/// The data column's unit: --units, else the unit its name ends in, else rad/s (rate)
/// or rad (angle); `origin` says which.
units::Unit resolve_unit(const RecordReadOptions& options, const std::string& column_name, bool named_column,
                         const std::string& source, RecordInfo::UnitOrigin& origin);

}  // namespace gyronoise::io::detail
