#pragma once
// The data rows of a delimited record: one row to its data value and timestamp, by a
// fast single pass or by the general path that checks every rule; and the decimal-
// comma checks (record_reader.hpp, "Separators"). Private to the io library.
#include <cstddef>
#include <string>
#include <string_view>

#include "delimited_text.hpp"
#include "record_columns.hpp"

namespace gyronoise::io::detail {

/// What a row holds for the reader: its separator and cell count, and which cells it reads.
struct RowSpec {
  char sep = ',';
  std::size_t count = 0;  // cells per row
  std::size_t data = kNoColumn;
  std::size_t time = kNoColumn;
  double time_scale = 1.0;  // seconds per unit of the time column
};

/// One ordinary data row parsed in a single pass straight from the buffer: blanks, the
/// needed numbers with from_chars, the separators, the line end. Anything irregular (a
/// comment or blank line, a '+' sign, a bad or non-finite number, a wrong cell count)
/// returns false with the cursor untouched; general_row then reads the line and
/// reports the error, if there is one. Accepts exactly what general_row accepts
/// (minus '+'), so both give the same samples.
bool fast_row(LineCursor& cursor, const RowSpec& spec, double& value, double& time);

/// The general path: one content line, split into cells, every rule checked.
void general_row(const Line& line, const Layout& layout, const RowSpec& spec, const std::string& source,
                 double& value, double& time);

/// A comma-separated row that is really decimal-comma numbers: every blank-separated
/// word is one ("0,0013568", "0,1 0,2"), and either there are several words or a
/// fraction keeps its leading zero ("0,0013568": no writer of integer columns puts a
/// leading zero before digits). "1,5" stays two integer columns.
bool looks_like_decimal_comma_row(std::string_view text);

/// InputError: the values are written with a decimal comma (read with --decimal-comma).
[[noreturn]] void throw_decimal_comma(std::string_view cell, long line, const std::string& source);

}  // namespace gyronoise::io::detail
