// The data rows of a delimited record (record_rows.hpp).
#include "record_rows.hpp"

#include <charconv>
#include <cmath>
#include <system_error>

#include "gyronoise/core/error.hpp"
#include "gyronoise/core/text.hpp"
#include "input_text.hpp"

namespace gyronoise::io::detail {

using text::shown;

bool looks_like_decimal_comma_row(std::string_view text) {
  std::size_t words = 0;
  bool leading_zero = false, all = true;
  for_each_cell(text, kBlanks, [&](std::size_t, std::string_view w) {
    ++words;
    all = all && is_decimal_comma_number(w);
    const std::size_t comma = w.find(',');
    leading_zero = leading_zero || (comma != std::string_view::npos && w.size() > comma + 2 &&
                                    w[comma + 1] == '0' && w[comma + 2] >= '0' && w[comma + 2] <= '9');
  });
  return all && words > 0 && (words > 1 || leading_zero);
}

[[noreturn]] void throw_decimal_comma(std::string_view cell, long line, const std::string& source) {
  throw InputError("the values are written with a decimal comma; read them with --decimal-comma "
                   "(the cells are then separated by ';', tabs or blanks)",
                   {.source = source, .line = line, .value = shown(cell)});
}

namespace {

[[noreturn]] void throw_bad_cell(NumberStatus status, std::string_view cell, const Layout& layout,
                                 std::size_t column, long line, const std::string& source) {
  if (status == NumberStatus::not_a_number && is_decimal_comma_number(cell))
    throw_decimal_comma(cell, line, source);
  std::string rule =
      status == NumberStatus::not_finite
          ? "not a finite number (NaN, infinite and out-of-range values such as 1e999 are not allowed)"
          : (cell.empty() ? "empty cell where a number is expected" : "not a number");
  for (const char other : {';', ',', '\t'})
    if (other != layout.sep && cell.find(other) != std::string_view::npos) {
      rule += "; the values seem separated by " + separator_name(other) + ", and this file is read as separated by " +
              separator_name(layout.sep) + " (a .csv or a first line holding ';' or ',' is read as such; see --format)";
      break;
    }
  throw InputError(rule, {.source = source, .line = line, .key = layout.label(column),
                          .value = shown(cell)});
}

bool has_digit_comma_digit(std::string_view text) {
  const auto digit = [](char c) { return c >= '0' && c <= '9'; };
  for (std::size_t i = 1; i + 1 < text.size(); ++i)
    if (text[i] == ',' && digit(text[i - 1]) && digit(text[i + 1])) return true;
  return false;
}

}  // namespace

bool fast_row(LineCursor& cursor, const RowSpec& spec, double& value, double& time) {
  const char* q = cursor.position();
  const char* const end = cursor.end();
  while (q < end && is_pad(*q, spec.sep)) ++q;
  if (q == end || *q == '#') return false;
  for (std::size_t i = 0; i < spec.count; ++i) {
    while (q < end && is_pad(*q, spec.sep)) ++q;
    if (i == spec.data || i == spec.time) {
      double x = 0.0;
      const auto [ptr, ec] = std::from_chars(q, end, x);
      if (ec != std::errc{} || ptr == q || !std::isfinite(x)) return false;
      q = ptr;
      (i == spec.data ? value : time) = x;
    } else {
      while (q < end && *q != '\n' && *q != '\r' && (spec.sep != kBlanks ? *q != spec.sep : !is_blank(*q))) ++q;
    }
    const bool last = i + 1 == spec.count;
    if (spec.sep != kBlanks) {
      while (q < end && is_pad(*q, spec.sep)) ++q;
      if (!last) {
        if (q == end || *q != spec.sep) return false;
        ++q;
      }
    } else if (!last && (q == end || !is_blank(*q))) {
      return false;
    }
  }
  while (q < end && is_pad(*q, spec.sep)) ++q;
  if (q < end && *q == '\r') ++q;
  if (q < end) {
    if (*q != '\n') return false;
    ++q;
  }
  cursor.advance_line(q);
  return true;
}

void general_row(const Line& line, const Layout& layout, const RowSpec& spec,
                 const std::string& source, double& value, double& time) {
  std::string_view data_cell, time_cell;
  const std::size_t cells = for_each_cell(line.text, spec.sep, [&](std::size_t i, std::string_view c) {
    if (i == spec.data) data_cell = c;
    if (i == spec.time) time_cell = c;
  });
  if (cells != layout.count)
    throw InputError("row has " + std::to_string(cells) + " cell(s), expected " +
                         std::to_string(layout.count) + " as on line " +
                         std::to_string(layout.header_line) +
                         (layout.sep == ',' && cells > layout.count && has_digit_comma_digit(line.text)
                              ? " (if ',' is the decimal separator here, read with --decimal-comma)"
                              : ""),
                     {.source = source, .line = line.number, .value = shown(line.text)});
  if (const auto s = parse_number(data_cell, value); s != NumberStatus::ok)
    throw_bad_cell(s, data_cell, layout, spec.data, line.number, source);
  if (spec.time != kNoColumn) {
    if (const auto s = parse_number(time_cell, time); s != NumberStatus::ok)
      throw_bad_cell(s, time_cell, layout, spec.time, line.number, source);
  }
}

}  // namespace gyronoise::io::detail
