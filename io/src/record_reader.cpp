// The record reader's orchestration (record_reader.hpp): the format chosen, the text
// prepared, the header and columns resolved, the rows read, the times checked. Each
// concern has its own private file: delimited_text (lines, cells, header units),
// record_columns (column choice and units), record_rows (one row, decimal commas),
// parallel_parse (the rows on two threads), timestamps, record_samples, record_f64.
#include "gyronoise/io/record_reader.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <vector>

#include "delimited_text.hpp"
#include "gyronoise/core/error.hpp"
#include "gyronoise/core/system_memory.hpp"
#include "gyronoise/core/text.hpp"
#include "input_text.hpp"
#include "parallel_parse.hpp"
#include "record_columns.hpp"
#include "record_f64.hpp"
#include "record_rows.hpp"
#include "record_samples.hpp"
#include "timestamps.hpp"

namespace gyronoise::io {

using namespace detail;  // the reader's own private pieces, listed above

namespace {

// ---------------------------------------------------------------- format detection

bool ends_with_ci(std::string_view s, std::string_view suffix) {
  return s.size() >= suffix.size() && text::lower(s.substr(s.size() - suffix.size())) == suffix;
}

RecordFormat format_from_name(std::string_view source) {
  if (ends_with_ci(source, ".f64")) return RecordFormat::f64;
  if (ends_with_ci(source, ".csv")) return RecordFormat::csv;
  return RecordFormat::automatic;
}

bool is_numeric(std::string_view cell) {
  double v = 0.0;
  return parse_number(cell, v) != NumberStatus::not_a_number;
}

bool all_numeric(const std::vector<std::string>& cells) {
  return std::all_of(cells.begin(), cells.end(), [](const std::string& c) { return is_numeric(c); });
}

// ---------------------------------------------------------------- header

Layout read_layout(LineCursor& cursor, Line& first, char sep, const RecordReadOptions& options,
                   const std::string& source, bool& first_is_data) {
  if (!cursor.next(first))
    throw InputError("no samples: the file holds only blank lines or '#' comments",
                     {.source = source});
  Layout layout;
  layout.sep = sep;
  layout.header_line = first.number;
  std::vector<std::string> cells = split_cells(first.text, sep);
  layout.count = cells.size();
  layout.has_header = !all_numeric(cells);
  if (!options.decimal_comma && sep == ',' && looks_like_decimal_comma_row(first.text))
    throw_decimal_comma(first.text, first.number, source);
  // "0;0,0013": numbers with decimal commas, not a header.
  if (layout.has_header && !options.decimal_comma) {
    const bool numbers = std::all_of(cells.begin(), cells.end(), [](const std::string& c) {
      return is_numeric(c) || is_decimal_comma_number(c);
    });
    if (numbers) throw_decimal_comma(first.text, first.number, source);
  }
  first_is_data = !layout.has_header;
  if (layout.has_header) layout.names = std::move(cells);
  return layout;
}

// Refuses a comma-separated file whose first data row is decimal-comma numbers read
// as integer columns ("0,0013568" would be the columns 0 and 13568).
void check_not_decimal_comma(const LineCursor& rows, const Layout& layout, const std::string& source) {
  if (layout.sep != ',') return;
  LineCursor peek = rows;
  Line row;
  if (peek.next(row) && looks_like_decimal_comma_row(row.text))
    throw_decimal_comma(row.text, row.number, source);
}

// The separator: ';' when the first content line holds one (then ',' may be a decimal
// comma), else ','; failing both, tabs (csv) or blanks (text, or an automatic format).
char record_separator(std::string_view content, RecordFormat format, bool decimal_comma) {
  if (format == RecordFormat::text) return kBlanks;
  return choose_separator(first_content_line(content), !decimal_comma, format == RecordFormat::csv);
}

// A time column that states no unit is read in seconds; values past 1e11 s (3,000
// years) are no seconds: most likely ms, us or ns since 1970 (ROS writes ns). Refused,
// with the unit the magnitude suggests, rather than read as a sample interval of years.
void check_plausible_seconds(const TimeChecker& clock, const std::string& column, const std::string& source) {
  const double t = std::fabs(clock.first_time());
  if (t <= 1e11) return;
  const char* guess = t >= 1e17 ? "ns" : t >= 1e14 ? "us" : "ms";
  throw InputError("the time column states no unit, and its first value would be " +
                       text::number(t / 3.15576e7, 3) + " years in seconds: it looks like " +
                       std::string(guess) + " since 1970; give --time-unit " + guess +
                       " (or name the column's unit, e.g. 'time_" + guess + "')",
                   {.source = source, .line = clock.first_line(), .key = text::shown(column),
                    .value = text::number(clock.first_time())});
}

Record parse_delimited(std::string_view content, RecordFormat format, const std::string& source,
                       const RecordReadOptions& options) {
  if (content.empty()) throw InputError("no samples: the file is empty", {.source = source});
  std::string converted;  // old-Mac line ends or decimal commas rewritten
  content = prepared_text(content, source, converted);
  const char sep = record_separator(content, format, options.decimal_comma);
  if (options.decimal_comma) {
    if (converted.empty()) {
      check_memory_for(content.size(), "the text with its decimal commas converted", source);
      converted = std::string(content);
    }
    std::replace(converted.begin(), converted.end(), ',', '.');
    content = converted;
  }
  LineCursor cursor(content);
  const LineCursor at_start = cursor;
  Line line;
  bool first_is_data = false;
  const Layout layout = read_layout(cursor, line, sep, options, source, first_is_data);
  if (first_is_data) cursor = at_start;  // no header: the first line is a row
  if (!options.decimal_comma) check_not_decimal_comma(cursor, layout, source);
  const std::vector<std::size_t> time_like = time_like_columns(layout);
  const std::size_t time = resolve_time_column(layout, options, time_like, source);
  const std::size_t data = resolve_data_column(layout, options, time, time_like, source);

  RecordInfo info{.source = source, .format = sep == kBlanks ? RecordFormat::text : RecordFormat::csv,
                  .data_column = layout.label(data),
                  .time_column = time == kNoColumn ? "" : layout.label(time)};
  const units::Unit unit =
      resolve_unit(options, layout.has_header ? layout.names[data] : "", layout.has_header, source,
                   info.unit_origin);

  std::vector<double> values = sample_vector(cursor.remaining_lines() + 1, source);
  std::optional<TimeChecker> clock;
  if (time != kNoColumn) clock.emplace(info.time_column, source, options.time_tolerance);
  const RowSpec spec{sep, layout.count, data, time, time_scale_of(layout, time, options)};
  RowSink sink{&values, clock ? &*clock : nullptr, 0};
  // The first rows alone (they fix the expected time step), then the rest, split over
  // two threads when it is large.
  read_rows(cursor, layout, spec, source, sink, TimeChecker::kWarmupSteps + 1, nullptr);
  if (cursor.position() < cursor.end()) read_rest(cursor, layout, spec, source, sink, options);
  info.first_data_line = sink.first_line;
  if (values.empty())
    throw InputError("no samples: the header on line " + std::to_string(layout.header_line) +
                         " is followed by no data rows",
                     {.source = source});
  check_sample_count(values.size(), options.kind, source);
  if (clock && !time_unit_stated(layout, time, options)) check_plausible_seconds(*clock, info.time_column, source);
  const double from_time = clock ? clock->finish() : 0.0;
  const double tau0 = sample_interval(options, from_time, clock.has_value(), source);
  check_record_times(tau0, values.size(), clock ? info.time_column : "", source);
  return assemble(std::move(values), tau0, unit, options, std::move(info));
}

RecordFormat effective_format(const RecordReadOptions& options, const std::string& source) {
  if (options.format != RecordFormat::automatic) return options.format;
  return format_from_name(source);
}

}  // namespace

// ---------------------------------------------------------------- public interface

std::string_view name(RecordFormat format) {
  switch (format) {
    case RecordFormat::automatic: return "auto";
    case RecordFormat::csv: return "csv";
    case RecordFormat::text: return "text";
    case RecordFormat::f64: return "f64";
  }
  return "?";
}

RecordFormat parse_record_format(std::string_view text) {
  for (auto f : {RecordFormat::automatic, RecordFormat::csv, RecordFormat::text, RecordFormat::f64})
    if (text == name(f)) return f;
  throw InputError("unknown record format; choose auto, csv, text or f64",
                   {.key = "--format", .value = std::string(text)});
}

void RecordReadOptions::validate() const {
  // Option values alone are usage errors (exit 2), whatever the file holds.
  const bool rate_ok = sample_rate_hz == 0.0 || (sample_rate_hz >= 1.0 / kMaxSampleInterval &&
                                                 sample_rate_hz <= 1.0 / kMinSampleInterval);
  if (!rate_ok)
    throw UsageError("--rate: value '" + text::number(sample_rate_hz, 6) + "': the sample rate must be a number of Hz in [" +
                     text::number(1.0 / kMaxSampleInterval, 6) + ", " + text::number(1.0 / kMinSampleInterval, 6) +
                     "] (sample intervals of 1e-12 s to 1e9 s)");
  if (parser_threads < 0 || parser_threads > 2)
    throw UsageError("parser_threads: value '" + std::to_string(parser_threads) +
                     "': parser threads must be 0 (automatic), 1 or 2");
  if (!(time_tolerance > 0.0 && time_tolerance < 1.0))
    throw UsageError("--time-tolerance: value '" + text::number(time_tolerance, 6) +
                     "': the relative time tolerance must be in (0, 1)");
  if (!unit.empty()) unit_option(*this);
  if (!time_unit.empty() && seconds_per_time_unit(time_unit) <= 0.0)
    throw UsageError("--time-unit: value '" + text::shown(time_unit) +
                     "': not a time unit; choose s, ms, us, ns, min or h");
}

Record parse_record(std::string_view content, const std::string& source,
                    const RecordReadOptions& options) {
  options.validate();
  switch (effective_format(options, source)) {
    case RecordFormat::f64: return parse_f64(content, source, options);
    case RecordFormat::csv:
    case RecordFormat::text:
    case RecordFormat::automatic: break;
  }
  return parse_delimited(content, effective_format(options, source), source, options);
}

Record read_record(const std::string& path, const RecordReadOptions& options) {
  options.validate();
  if (effective_format(options, path) == RecordFormat::f64) return read_f64_file(path, options);
  const detail::InputBuffer buffer(path, detail::StreamContent::text);
  return parse_record(buffer.view(), path, options);
}

}  // namespace gyronoise::io
