#pragma once
// The delimited-text layer both text readers share (records, record_reader.cpp; Allan
// curves, curve_reader.cpp), so that they follow one set of rules:
//  * lines: '\n' or '\r\n' ends (old-Mac '\r' converted first, prepared_text), a UTF-8
//    byte-order mark skipped; blank lines and lines whose first non-blank character is
//    '#' skipped anywhere;
//  * separator: ';' when the first content line holds one, else ',', else tabs (a
//    .csv) or runs of blanks (choose_separator);
//  * cells: trimmed of blanks (spaces; tabs too unless they separate); a header cell
//    wholly in double quotes is read without them (split_cells);
//  * header names: a unit at the end, "name [unit]", "name (unit)", "name_rad_s",
//    "name_dps" (header_name).
// Private to the io library.
#include <cstddef>
#include <cstring>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "gyronoise/core/units.hpp"

namespace gyronoise::io::detail {

inline bool is_blank(char c) { return c == ' ' || c == '\t'; }

/// `s` without blanks and '\r' at either end.
std::string_view trim_cell(std::string_view s);

/// The content, checked as text (input_text.hpp: encoding, compression, binary bytes),
/// with old-Mac line ends turned into '\n' in `storage` (checked against the memory
/// first) when it has them.
std::string_view prepared_text(std::string_view content, const std::string& source, std::string& storage);

struct Line {
  std::string_view text;  // without the line end
  long number = 0;        // 1-based
};

/// Walks a buffer line by line, skipping blank lines and '#' comments.
class LineCursor {
 public:
  explicit LineCursor(std::string_view text);
  /// The lines of [begin, end), the first of which is line `lines_before` + 1.
  LineCursor(const char* begin, const char* end, long lines_before)
      : p_(begin), end_(end), number_(lines_before) {}

  /// The next content line; false at the end.
  bool next(Line& line);

  // Raw access for the record's fast row parser: the unread text, and consuming one line.
  const char* position() const { return p_; }
  const char* end() const { return end_; }
  long line_number() const { return number_; }
  void advance_line(const char* next_line) {
    p_ = next_line;
    ++number_;
  }

  /// Upper bound of the lines left (to reserve the sample vectors once).
  std::size_t remaining_lines() const;

 private:
  const char* p_;
  const char* end_;
  long number_ = 0;
};

/// The first content line of the text (empty when there is none).
std::string_view first_content_line(std::string_view content);

/// The separator of delimited text: a character, or kBlanks for runs of blanks.
constexpr char kBlanks = '\0';

/// ';' when `first_line` holds one, else ',' (unless ',' is a decimal comma), else
/// '\t' when tabs are wanted (`tabs_before_blanks`, a .csv) and present, else kBlanks.
char choose_separator(std::string_view first_line, bool comma_allowed, bool tabs_before_blanks);

/// "blanks", "tabs" or "';'", for messages.
std::string separator_name(char sep);

/// Padding around a cell: blanks, except the separator itself (a tab-separated file).
inline bool is_pad(char c, char sep) { return c == ' ' || (c == '\t' && sep != '\t'); }

/// Calls f(index, cell) for every cell of a line; returns the number of cells. A
/// separator character: the cells between them, blanks around them trimmed; kBlanks:
/// runs of non-blanks.
template <class F>
std::size_t for_each_cell(std::string_view line, char sep, F&& f) {
  std::size_t index = 0;
  const char* p = line.data();
  const char* end = p + line.size();
  if (sep != kBlanks) {
    for (;;) {
      const char* at = static_cast<const char*>(std::memchr(p, sep, static_cast<std::size_t>(end - p)));
      const char* stop = at ? at : end;
      f(index++, trim_cell(std::string_view(p, static_cast<std::size_t>(stop - p))));
      if (!at) return index;
      p = at + 1;
    }
  }
  while (p < end) {
    while (p < end && is_blank(*p)) ++p;
    if (p == end) break;
    const char* start = p;
    while (p < end && !is_blank(*p)) ++p;
    f(index++, std::string_view(start, static_cast<std::size_t>(p - start)));
  }
  return index;
}

/// The cells of a line as strings, a cell wholly in double quotes without them (the
/// header names of a spreadsheet's export, a curve's estimator and unit cells).
std::vector<std::string> split_cells(std::string_view line, char sep);

enum class NumberStatus { ok, not_a_number, not_finite };

/// One cell to a double: the whole cell must be a number (an optional leading '+',
/// then what std::from_chars accepts), possibly in one pair of double quotes; NaN, Inf
/// and out-of-range values (1e999) are recognised to be refused as not finite.
NumberStatus parse_number(std::string_view cell, double& out);

/// A header name split from the unit written at its end.
struct HeaderName {
  std::string base;                 ///< the name without its unit, trimmed ("gyro", "tau")
  std::string unit_text;            ///< the unit as written, '_' read as '/' ("deg/h"); empty: none
  std::optional<units::Unit> unit;  ///< the unit, when core/units.hpp knows it
};

/// Splits "name [unit]" or "name (unit)" holding a known unit (brackets matched from
/// the end: "x (deg/sqrt(h))"); else, when the tokens name a known unit, the last two
/// '_'-separated tokens joined by '/' ("x_rad_s" -> rad/s) or the last token ("x_dps"
/// -> deg/s, "tau_s" -> s); else a bracketed unit that is not known ("x [furlong]":
/// unit_text set, no unit); else the whole name, no unit.
HeaderName header_name(std::string_view name);

/// The unit a symbol or alias of core/units.hpp names, if any.
std::optional<units::Unit> lookup_unit(std::string_view symbol);

}  // namespace gyronoise::io::detail
