#include "gyronoise/io/record_reader.hpp"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <bit>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <exception>
#include <limits>
#include <optional>
#include <system_error>
#include <thread>
#include <vector>

#include "gyronoise/analysis/estimators.hpp"
#include "gyronoise/core/error.hpp"
#include "gyronoise/core/system_memory.hpp"
#include "gyronoise/core/text.hpp"
#include "input_text.hpp"

namespace gyronoise::io {
namespace {

// ---------------------------------------------------------------- small text helpers

bool is_blank(char c) { return c == ' ' || c == '\t'; }

std::string_view trim(std::string_view s) {
  while (!s.empty() && (is_blank(s.front()) || s.front() == '\r')) s.remove_prefix(1);
  while (!s.empty() && (is_blank(s.back()) || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

std::string lowercase(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

std::string format_double(double v) {
  std::array<char, 32> buf{};
  const auto res = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  return std::string(buf.data(), res.ptr);
}

using text::shown;

// A time or step for a message: six significant digits, as a human reads them.
std::string brief(double v) {
  std::array<char, 32> buf{};
  const int n = std::snprintf(buf.data(), buf.size(), "%.6g", v);
  return std::string(buf.data(), static_cast<std::size_t>(n));
}

enum class NumberStatus { ok, not_a_number, not_finite };

// One cell to a double: the whole cell must be a number (an optional leading '+',
// then what std::from_chars accepts); NaN and Inf are recognised to be rejected.
NumberStatus parse_number(std::string_view cell, double& out) {
  const char* first = cell.data();
  const char* last = first + cell.size();
  if (first != last && *first == '+') ++first;
  const auto [ptr, ec] = std::from_chars(first, last, out);
  if (ec == std::errc::result_out_of_range && ptr == last) return NumberStatus::not_finite;
  if (ec != std::errc{} || ptr != last || first == last) return NumberStatus::not_a_number;
  if (!std::isfinite(out)) return NumberStatus::not_finite;
  return NumberStatus::ok;
}

// A sample vector with room for `capacity` values and no element yet. For large
// records its pages are marked for transparent huge pages before first use: on
// virtual machines a 4 KiB page fault can cost ~15 us, so faulting in an 80 MB
// vector page by page took 0.35 s where 2 MiB pages take 0.02 s (measured here).
std::vector<double> sample_vector(std::size_t capacity, const std::string& source) {
  detail::check_memory_for(capacity * sizeof(double),
                           "the " + std::to_string(capacity) + " samples", source);
  std::vector<double> v;
  v.reserve(capacity);
  system::advise_huge_pages(v.data(), capacity * sizeof(double));
  return v;
}

// ---------------------------------------------------------------- format detection

bool ends_with_ci(std::string_view s, std::string_view suffix) {
  return s.size() >= suffix.size() && lowercase(s.substr(s.size() - suffix.size())) == suffix;
}

RecordFormat format_from_name(std::string_view source) {
  if (ends_with_ci(source, ".f64")) return RecordFormat::f64;
  if (ends_with_ci(source, ".csv")) return RecordFormat::csv;
  return RecordFormat::automatic;
}

// ---------------------------------------------------------------- lines and cells

struct Line {
  std::string_view text;  // without the line end
  long number = 0;        // 1-based
};

// Walks the buffer line by line, skipping blank lines and '#' comments.
class LineCursor {
 public:
  explicit LineCursor(std::string_view text) : p_(text.data()), end_(text.data() + text.size()) {
    if (text.size() >= 3 && std::memcmp(p_, "\xEF\xBB\xBF", 3) == 0) p_ += 3;  // UTF-8 BOM
  }
  // The lines of [begin, end), the first of which is line `lines_before` + 1.
  LineCursor(const char* begin, const char* end, long lines_before)
      : p_(begin), end_(end), number_(lines_before) {}

  bool next(Line& line) {
    while (p_ < end_) {
      const char* nl = static_cast<const char*>(std::memchr(p_, '\n', static_cast<std::size_t>(end_ - p_)));
      const char* stop = nl ? nl : end_;
      std::string_view text(p_, static_cast<std::size_t>(stop - p_));
      p_ = nl ? nl + 1 : end_;
      ++number_;
      if (!text.empty() && text.back() == '\r') text.remove_suffix(1);
      std::size_t first = 0;
      while (first < text.size() && is_blank(text[first])) ++first;
      if (first == text.size() || text[first] == '#') continue;
      line = {text, number_};
      return true;
    }
    return false;
  }

  // Raw access for the fast row parser: the unread text, and consuming one line of it.
  const char* position() const { return p_; }
  const char* end() const { return end_; }
  long line_number() const { return number_; }
  void advance_line(const char* next_line) {
    p_ = next_line;
    ++number_;
  }

  // Upper bound of the lines left (to reserve the sample vectors once).
  std::size_t remaining_lines() const {
    std::size_t count = 1;
    for (const char* p = p_; p < end_;) {
      const char* nl = static_cast<const char*>(std::memchr(p, '\n', static_cast<std::size_t>(end_ - p)));
      if (!nl) break;
      ++count;
      p = nl + 1;
    }
    return count;
  }

 private:
  const char* p_;
  const char* end_;
  long number_ = 0;
};

// The separator of a delimited record: a character, or kBlanks for runs of blanks.
constexpr char kBlanks = '\0';

std::string separator_name(char sep) {
  return sep == kBlanks ? "blanks" : sep == '\t' ? "tabs" : std::string("'") + sep + "'";
}

// Padding around a cell: blanks, except the separator itself (a tab-separated file).
bool is_pad(char c, char sep) { return c == ' ' || (c == '\t' && sep != '\t'); }

// Calls f(index, cell) for every cell of a line; returns the number of cells.
// A separator character: the cells between them, blanks around them trimmed;
// kBlanks: runs of non-blanks.
template <class F>
std::size_t for_each_cell(std::string_view line, char sep, F&& f) {
  std::size_t index = 0;
  const char* p = line.data();
  const char* end = p + line.size();
  if (sep != kBlanks) {
    for (;;) {
      const char* at = static_cast<const char*>(std::memchr(p, sep, static_cast<std::size_t>(end - p)));
      const char* stop = at ? at : end;
      f(index++, trim(std::string_view(p, static_cast<std::size_t>(stop - p))));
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

std::vector<std::string> split_cells(std::string_view line, char sep) {
  std::vector<std::string> cells;
  for_each_cell(line, sep, [&](std::size_t, std::string_view cell) {
    if (cell.size() >= 2 && cell.front() == '"' && cell.back() == '"')
      cell = cell.substr(1, cell.size() - 2);
    cells.emplace_back(cell);
  });
  return cells;
}

bool is_numeric(std::string_view cell) {
  double v = 0.0;
  return parse_number(cell, v) != NumberStatus::not_a_number;
}

bool all_numeric(const std::vector<std::string>& cells) {
  return std::all_of(cells.begin(), cells.end(), [](const std::string& c) { return is_numeric(c); });
}

// ---------------------------------------------------------------- decimal commas

using detail::is_decimal_comma_number;

// A comma-separated row that is really decimal-comma numbers: every blank-separated
// word is one ("0,0013568", "0,1 0,2"), and either there are several words or a
// fraction keeps its leading zero ("0,0013568": no writer of integer columns puts a
// leading zero before digits). "1,5" stays two integer columns.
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

// ---------------------------------------------------------------- columns

struct Layout {
  char sep = ',';
  bool has_header = false;
  std::vector<std::string> names;  // header names (empty without a header)
  std::size_t count = 0;           // cells per row
  long header_line = 0;

  // A column as messages and reports show it (names made printable, cut to 80 chars).
  std::string label(std::size_t index) const {
    return has_header ? shown(names[index]) : "column " + std::to_string(index + 1);
  }
  std::string list() const {
    constexpr std::size_t kListed = 20;
    std::string out;
    for (std::size_t i = 0; i < count && i < kListed; ++i) out += (i ? ", " : "") + label(i);
    if (count > kListed) out += ", ... (" + std::to_string(count) + " columns)";
    return out;
  }
};

constexpr std::size_t kNoColumn = std::numeric_limits<std::size_t>::max();

bool all_digits(std::string_view s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
}

std::string column_list(const Layout& layout, const std::vector<std::size_t>& columns) {
  std::string out;
  for (std::size_t i = 0; i < columns.size(); ++i)
    out += (i ? " and " : "") + std::string("'") + layout.label(columns[i]) + "' (column " +
           std::to_string(columns[i] + 1) + ")";
  return out;
}

// A column given by name or 1-based index; `option` names the setting in messages.
std::size_t resolve_column(const Layout& layout, const std::string& spec, const char* option,
                           const std::string& source) {
  if (all_digits(spec)) {
    unsigned long index = 0;
    const auto [ptr, ec] = std::from_chars(spec.data(), spec.data() + spec.size(), index);
    if (ec != std::errc{} || index < 1 || index > layout.count)
      throw InputError("column index out of range: the file has " + std::to_string(layout.count) +
                           " column(s), numbered from 1 (" + layout.list() + ")",
                       {.source = source, .key = option, .value = shown(spec)});
    return index - 1;
  }
  if (!layout.has_header)
    throw InputError("unknown column: the file has no header line, so choose the column by its "
                     "1-based index (1.." + std::to_string(layout.count) + ")",
                     {.source = source, .key = option, .value = shown(spec)});
  std::vector<std::size_t> matches;
  for (std::size_t i = 0; i < layout.count; ++i)
    if (layout.names[i] == spec) matches.push_back(i);
  if (matches.empty())
    throw InputError("unknown column; the columns are: " + layout.list(),
                     {.source = source, .key = option, .value = shown(spec)});
  if (matches.size() > 1)
    throw InputError("ambiguous: the header names " + std::to_string(matches.size()) +
                         " columns so (" + column_list(layout, matches) +
                         "); choose one by its 1-based index",
                     {.source = source, .key = option, .value = shown(spec)});
  return matches.front();
}

// The columns whose names make them time columns (see time_column_scale).
std::vector<std::size_t> time_like_columns(const Layout& layout) {
  std::vector<std::size_t> out;
  if (!layout.has_header) return out;
  for (std::size_t i = 0; i < layout.count; ++i)
    if (time_column_scale(layout.names[i])) out.push_back(i);
  return out;
}

// The time column: named by the option, or the one column whose name is a time
// column's (several: ambiguous, refused). With "none" no column's timestamps are used.
std::size_t resolve_time_column(const Layout& layout, const RecordReadOptions& options,
                                const std::vector<std::size_t>& time_like, const std::string& source) {
  if (options.time_column == "none") return kNoColumn;
  if (!options.time_column.empty())
    return resolve_column(layout, options.time_column, "--time-column", source);
  if (time_like.size() > 1)
    throw InputError("ambiguous time column: " + column_list(layout, time_like) +
                         " are both named as time; choose one with --time-column (or none)",
                     {.source = source, .line = layout.header_line});
  return time_like.empty() ? kNoColumn : time_like.front();
}

// The data column: named by the option, else the first column that is neither the
// time column nor named as one.
std::size_t resolve_data_column(const Layout& layout, const RecordReadOptions& options,
                                std::size_t time, const std::vector<std::size_t>& time_like,
                                const std::string& source) {
  std::size_t data = kNoColumn;
  if (!options.data_column.empty()) {
    data = resolve_column(layout, options.data_column, "--column", source);
  } else if (!layout.has_header && layout.count > 1) {
    throw InputError("the file has " + std::to_string(layout.count) +
                         " columns and no header line: choose the data column by its 1-based "
                         "index (--column), and the time column, if any (--time-column)",
                     {.source = source, .line = layout.header_line});
  } else {
    const auto is_time = [&](std::size_t i) {
      return i == time || std::find(time_like.begin(), time_like.end(), i) != time_like.end();
    };
    for (std::size_t i = 0; i < layout.count && data == kNoColumn; ++i)
      if (!is_time(i)) data = i;
    if (data == kNoColumn)
      throw InputError("the only column is the time column; there is no data column",
                       {.source = source, .key = layout.label(time == kNoColumn ? time_like.front() : time)});
  }
  if (data == time)
    throw InputError("the data column and the time column are the same column",
                     {.source = source, .key = layout.label(data)});
  return data;
}

// ---------------------------------------------------------------- units

std::string_view dimension_text(units::Dimension d) {
  switch (d) {
    case units::Dimension::dimensionless: return "dimensionless";
    case units::Dimension::time: return "time";
    case units::Dimension::angle: return "angle";
    case units::Dimension::rate: return "angular rate";
    default: return "coefficient";
  }
}

std::optional<units::Unit> lookup_unit(std::string_view symbol) {
  try {
    return units::find_unit(symbol);
  } catch (const InputError&) {
    return std::nullopt;
  }
}

// Angle records may name their unit "1" (the data is the phase of dimensionless
// fractional frequency): that phase is in seconds.
units::Unit normalise_for_kind(const units::Unit& unit, SampleKind kind) {
  if (kind == SampleKind::angle && unit.dimension == units::Dimension::dimensionless)
    return units::find_unit("s");
  return unit;
}

bool fits_kind(const units::Unit& unit, SampleKind kind) {
  using units::Dimension;
  if (kind == SampleKind::rate)
    return unit.dimension == Dimension::rate || unit.dimension == Dimension::dimensionless;
  return unit.dimension == Dimension::angle || unit.dimension == Dimension::time;
}

std::string accepted_units(SampleKind kind) {
  return kind == SampleKind::rate
             ? "a rate record takes a rate unit (rad/s, deg/s, deg/h, arcsec/s, urad/s, mrad/s) "
               "or 1 (dimensionless, e.g. fractional frequency)"
             : "an angle record takes an angle unit (rad, deg, arcsec, urad) or s (phase of "
               "fractional-frequency data; 1 means the same)";
}

// The unit --units names, for the record kind --input-kind names: both on the command
// line, so a wrong one is a usage error.
units::Unit unit_option(const RecordReadOptions& options) {
  const units::Unit* unit = nullptr;
  try {
    unit = &units::find_unit(options.unit);
  } catch (const InputError& e) {
    throw UsageError("--units: value '" + shown(options.unit) + "': " + e.rule());
  }
  const units::Unit normalised = normalise_for_kind(*unit, options.kind);
  if (!fits_kind(normalised, options.kind))
    throw UsageError("--units: value '" + shown(options.unit) + "': is a unit of " +
                     std::string(dimension_text(unit->dimension)) + "; " + accepted_units(options.kind) +
                     " (see --input-kind)");
  return normalised;
}

units::Unit resolve_unit(const RecordReadOptions& options, const std::string& column_name,
                         bool named_column, const std::string& source,
                         RecordInfo::UnitOrigin& origin) {
  if (!options.unit.empty()) {  // checked by RecordReadOptions::validate
    origin = RecordInfo::UnitOrigin::option;
    return unit_option(options);
  }
  if (named_column) {
    if (const auto unit = unit_from_column_name(column_name)) {
      const units::Unit normalised = normalise_for_kind(*unit, options.kind);
      if (!fits_kind(normalised, options.kind))
        throw InputError("the column name gives the unit " + std::string(unit->symbol) + " (" +
                             std::string(dimension_text(unit->dimension)) + "), but " +
                             accepted_units(options.kind) +
                             "; set --input-kind, or give the unit with --units",
                         {.source = source, .key = shown(column_name)});
      origin = RecordInfo::UnitOrigin::column_name;
      return normalised;
    }
  }
  origin = RecordInfo::UnitOrigin::default_unit;
  return units::find_unit(options.kind == SampleKind::rate ? "rad/s" : "rad");
}

// ---------------------------------------------------------------- timestamps

// The sample intervals (1 / --rate, or a time column's step) the analysis represents:
// tau0 and the phase tau0 * rate stay far from underflow, and N * tau0 from overflow.
constexpr double kMinSampleInterval = 1e-12;  // 1 THz
constexpr double kMaxSampleInterval = 1e9;    // about 32 years

// Checks a time column as it is read, without storing it: every step must be > 0 and
// uniform. The expected step is the median of the first kWarmupSteps steps (those
// timestamps alone are buffered); a step is uniform when
//   |step - expected| <= tolerance * expected + 8 ulp(max(|t_prev|, |t|)),
// the second term absorbing the rounding of the timestamps themselves. The sample
// interval returned is the mean step (t_last - t_first) / (n - 1), which averages the
// timestamps' rounding.
class TimeChecker {
 public:
  static constexpr std::size_t kWarmupSteps = 1000;

  TimeChecker(std::string column, std::string source, double tolerance)
      : column_(std::move(column)), source_(std::move(source)), tolerance_(tolerance) {
    warmup_.reserve(kWarmupSteps + 1);
  }

  void add(double t, long line) {
    if (count_ == 0) {
      first_ = t;
      first_line_ = line;
    }
    if (count_ > 0) check_increasing(t, line);
    if (!have_expected_) {
      warmup_.push_back({t, line});
      if (warmup_.size() == kWarmupSteps + 1) fix_expected_step();
    } else if (count_ > 0) {
      check_uniform(previous_, previous_line_, t, line);
    }
    ++count_;
    previous_ = t;
    previous_line_ = line;
  }

  bool expected_known() const { return have_expected_; }

  // A checker for the rows that follow this one's in the file, parsed on their own
  // (another thread): same column, rule and expected step, no timestamps yet.
  TimeChecker continuation() const {
    GYRONOISE_EXPECTS(have_expected_);
    TimeChecker next(column_, source_, tolerance_);
    next.expected_ = expected_;
    next.have_expected_ = true;
    return next;
  }

  // Joins the checker of the rows that directly follow: checks the step between this
  // one's last timestamp and next's first, then takes over next's last timestamp.
  void absorb(const TimeChecker& next) {
    if (next.count_ == 0) return;
    if (count_ == 0) {
      *this = next;
      return;
    }
    check_increasing(next.first_, next.first_line_);
    check_uniform(previous_, previous_line_, next.first_, next.first_line_);
    previous_ = next.previous_;
    previous_line_ = next.previous_line_;
    count_ += next.count_;
  }

  double finish() {
    if (count_ < 2)
      throw InputError("a time column needs at least 2 samples to give the sample interval",
                       {.source = source_, .key = column_});
    if (!have_expected_) fix_expected_step();
    return (previous_ - first_) / static_cast<double>(count_ - 1);
  }

 private:
  struct Stamp {
    double t;
    long line;
  };

  void check_increasing(double t, long line) const {
    if (!(t > previous_))
      throw InputError("timestamps must increase: step " + brief(t - previous_) + " s after t = " +
                           brief(previous_) + " s on line " + std::to_string(previous_line_),
                       {.source = source_, .line = line, .key = column_, .value = format_double(t)});
  }

  void fix_expected_step() {
    std::vector<double> steps;
    for (std::size_t i = 1; i < warmup_.size(); ++i) steps.push_back(warmup_[i].t - warmup_[i - 1].t);
    const auto mid = steps.begin() + static_cast<std::ptrdiff_t>(steps.size() / 2);
    std::nth_element(steps.begin(), mid, steps.end());
    expected_ = *mid;
    have_expected_ = true;
    for (std::size_t i = 1; i < warmup_.size(); ++i)
      check_uniform(warmup_[i - 1].t, warmup_[i - 1].line, warmup_[i].t, warmup_[i].line);
    warmup_.clear();
    warmup_.shrink_to_fit();
  }

  void check_uniform(double t_prev, long line_prev, double t, long line) const {
    const double step = t - t_prev;
    const double rounding = 8.0 * std::max(std::abs(t_prev), std::abs(t)) * std::numeric_limits<double>::epsilon();
    if (std::abs(step - expected_) <= tolerance_ * expected_ + rounding) return;
    char rel[32];
    std::snprintf(rel, sizeof rel, "%+.3g%%", 100.0 * (step - expected_) / expected_);
    throw InputError("non-uniform timestamps: step " + brief(step) + " s from line " +
                         std::to_string(line_prev) + " differs from the expected (median) step " +
                         brief(expected_) + " s by " + rel + " (tolerance " +
                         format_double(tolerance_) + " relative)",
                     {.source = source_, .line = line, .key = column_, .value = format_double(t)});
  }

  std::string column_;
  std::string source_;
  double tolerance_;
  std::vector<Stamp> warmup_;
  double expected_ = 0.0;
  bool have_expected_ = false;
  double first_ = 0.0;
  long first_line_ = 0;
  double previous_ = 0.0;
  long previous_line_ = 0;
  std::size_t count_ = 0;
};

// The sample interval from the time column and/or the rate option.
double sample_interval(const RecordReadOptions& options, double from_time, bool has_time,
                       const std::string& source) {
  if (!has_time) {
    if (options.sample_rate_hz <= 0.0)
      throw InputError("no time column and no sample rate: give the sample rate in Hz (--rate)",
                       {.source = source});
    return 1.0 / options.sample_rate_hz;
  }
  if (options.sample_rate_hz > 0.0) {
    const double given = 1.0 / options.sample_rate_hz;
    if (std::abs(from_time - given) > options.time_tolerance * given + 1e-15 * given)
      throw InputError("disagrees with the time column, whose step is " + brief(from_time) +
                           " s (" + brief(1.0 / from_time) +
                           " Hz); drop --rate, or ignore the time column with --time-column none",
                       {.source = "--rate", .value = format_double(options.sample_rate_hz)});
  }
  return from_time;
}

// The estimators' minimums in samples of this kind ("adev 6, oadev 5, ...").
std::string estimator_minimums(SampleKind kind) {
  std::string out;
  for (const auto e : {analysis::Estimator::adev, analysis::Estimator::oadev, analysis::Estimator::mdev,
                       analysis::Estimator::tdev, analysis::Estimator::hdev, analysis::Estimator::ohdev,
                       analysis::Estimator::totdev})
    out += (out.empty() ? "" : ", ") + std::string(analysis::name(e)) + " " +
           std::to_string(analysis::minimum_phase_points(e) - (kind == SampleKind::rate ? 1 : 0));
  return out;
}

// The reader's own minimum (a rate record gives N + 1 phase points, an angle record
// N; the phase needs 3); each estimator's, larger, is checked before it runs.
void check_sample_count(std::size_t n, SampleKind kind, const std::string& source) {
  const bool rate = kind == SampleKind::rate;
  const std::size_t needed = rate ? 2 : 3;
  if (n < needed)
    throw InputError(std::string("too few samples: a ") + (rate ? "rate" : "angle") + " record needs at least " +
                         std::to_string(needed) + " samples (this record has " + std::to_string(n) +
                         "); the estimators need " + estimator_minimums(kind),
                     {.source = source});
}

// A sample interval from a time column must lie in the range --rate has (see
// RecordReadOptions::validate), and the record's duration must be finite.
void check_record_times(double tau0, std::size_t n, const std::string& time_column,
                        const std::string& source) {
  const bool from_column = !time_column.empty();
  if (from_column && !(tau0 >= kMinSampleInterval && tau0 <= kMaxSampleInterval))
    throw InputError("the time column's step " + brief(tau0) + " s is outside [" + brief(kMinSampleInterval) +
                         ", " + brief(kMaxSampleInterval) + "] s, the sample intervals the analysis can represent",
                     {.source = source, .key = time_column});
  if (!std::isfinite(tau0 * static_cast<double>(n)))
    throw InputError("the record's duration, " + std::to_string(n) + " samples of " + brief(tau0) +
                         " s, is not a finite number of seconds",
                     {.source = source, .key = from_column ? time_column : "--rate"});
}

Record assemble(std::vector<double> values, double tau0, const units::Unit& unit,
                const RecordReadOptions& options, RecordInfo info) {
  Record record;
  record.series.values = std::move(values);
  record.series.sample_interval_s = tau0;
  record.series.kind = options.kind;
  record.series.unit = unit;
  record.series.name = info.data_column;
  record.info = std::move(info);
  return record;
}

// ---------------------------------------------------------------- csv and text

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

struct RowSpec {
  char sep = ',';
  std::size_t count = 0;  // cells per row
  std::size_t data = kNoColumn;
  std::size_t time = kNoColumn;
  double time_scale = 1.0;  // seconds per unit of the time column
};

// One ordinary data row parsed in a single pass straight from the buffer: blanks, the
// needed numbers with from_chars, the separators, the line end. Anything irregular (a
// comment or blank line, a '+' sign, a bad or non-finite number, a wrong cell count)
// returns false with the cursor untouched; the general path then reads the line and
// reports the error, if there is one. Accepts exactly what the general path accepts
// (minus '+'), so both give the same samples.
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

bool has_digit_comma_digit(std::string_view text) {
  const auto digit = [](char c) { return c >= '0' && c <= '9'; };
  for (std::size_t i = 1; i + 1 < text.size(); ++i)
    if (text[i] == ',' && digit(text[i - 1]) && digit(text[i + 1])) return true;
  return false;
}

// The general path: one content line, split into cells, every rule checked.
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

// Where parsed rows go: the samples, the time check, the line of the first row.
struct RowSink {
  std::vector<double>* values;
  TimeChecker* clock;  // null without a time column
  long first_line;
};

// Reads up to max_rows rows (all when 0) from the cursor into the sink. A set `stop`
// flag (another chunk failed) ends the work early.
void read_rows(LineCursor& cursor, const Layout& layout, const RowSpec& spec,
               const std::string& source, RowSink& sink, std::size_t max_rows,
               const std::atomic<bool>* stop) {
  Line line;
  for (std::size_t rows = 0; max_rows == 0 || rows < max_rows; ++rows) {
    if (stop && (rows & 0xFFFF) == 0 && stop->load(std::memory_order_relaxed)) return;
    double v = 0.0;
    double t = 0.0;
    long number = 0;
    if (fast_row(cursor, spec, v, t)) {
      number = cursor.line_number();
    } else if (cursor.next(line)) {
      general_row(line, layout, spec, source, v, t);
      number = line.number;
    } else {
      return;
    }
    if (sink.first_line == 0) sink.first_line = number;
    if (sink.clock) sink.clock->add(t * spec.time_scale, number);
    sink.values->push_back(v);
  }
}

// The rows after the first ones. Large inputs are cut at a line end near the middle;
// the second half is parsed by a second thread into its own vector with its own time
// checker (same expected step), then appended. Parsing is exact, so the samples are
// identical to a sequential read; errors are reported as a sequential read would: the
// first half's first, then the step across the cut, then the second half's.
void read_rest(LineCursor& cursor, const Layout& layout, const RowSpec& spec,
               const std::string& source, RowSink& sink, const RecordReadOptions& options) {
  const char* begin = cursor.position();
  const char* end = cursor.end();
  const auto bytes = static_cast<std::size_t>(end - begin);
  const bool split = options.parser_threads != 1 && bytes >= options.parallel_min_bytes &&
                     (!sink.clock || sink.clock->expected_known());
  const char* cut = split ? static_cast<const char*>(std::memchr(begin + bytes / 2, '\n', bytes - bytes / 2)) : nullptr;
  if (!cut || cut + 1 >= end) {
    read_rows(cursor, layout, spec, source, sink, 0, nullptr);
    return;
  }
  ++cut;  // the second half starts at the beginning of a line
  long lines_before_cut = cursor.line_number();
  for (const char* p = begin; (p = static_cast<const char*>(std::memchr(p, '\n', static_cast<std::size_t>(cut - p))));)
    ++lines_before_cut, ++p;

  LineCursor first_half(begin, cut, cursor.line_number());
  LineCursor second_half(cut, end, lines_before_cut);
  std::vector<double> second_values = sample_vector(second_half.remaining_lines() + 1, source);
  std::optional<TimeChecker> second_clock;
  if (sink.clock) second_clock.emplace(sink.clock->continuation());
  RowSink second{&second_values, second_clock ? &*second_clock : nullptr, 0};
  std::atomic<bool> stop{false};
  std::exception_ptr second_error;
  const auto read_second_half = [&] {
    try {
      read_rows(second_half, layout, spec, source, second, 0, &stop);
    } catch (...) {
      second_error = std::current_exception();
    }
  };
  std::optional<std::thread> worker;
  try {
    worker.emplace(read_second_half);
  } catch (const std::system_error&) {
    // No thread to be had (a process or memory limit): the same halves, one after the
    // other, give the same samples.
  }
  try {
    read_rows(first_half, layout, spec, source, sink, 0, nullptr);
  } catch (...) {
    stop = true;
    if (worker) worker->join();
    throw;
  }
  if (worker)
    worker->join();
  else
    read_second_half();
  cursor = second_half;
  if (second_error && second.values->empty()) std::rethrow_exception(second_error);
  if (sink.clock && second_clock) sink.clock->absorb(*second_clock);
  if (second_error) std::rethrow_exception(second_error);
  if (sink.first_line == 0) sink.first_line = second.first_line;
  sink.values->insert(sink.values->end(), second_values.begin(), second_values.end());
}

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

// The first content line, to choose the separator by.
std::string_view first_content_line(std::string_view content) {
  LineCursor cursor(content);
  Line first;
  return cursor.next(first) ? first.text : std::string_view{};
}

// The separator: ';' when the first content line holds one (then ',' may be a decimal
// comma), else ','; failing both, tabs (csv) or blanks (text, or an automatic format).
char choose_separator(std::string_view content, RecordFormat format, bool decimal_comma) {
  if (format == RecordFormat::text) return kBlanks;
  const std::string_view first = first_content_line(content);
  if (first.find(';') != std::string_view::npos) return ';';
  if (!decimal_comma && first.find(',') != std::string_view::npos) return ',';
  if (format == RecordFormat::csv) return first.find('\t') != std::string_view::npos ? '\t' : ',';
  return kBlanks;
}

// The time column's seconds per unit (1 for a column chosen by index).
double time_scale_of(const Layout& layout, std::size_t time) {
  if (time == kNoColumn || !layout.has_header) return 1.0;
  return chosen_time_column_scale(layout.names[time]);
}

Record parse_delimited(std::string_view content, RecordFormat format, const std::string& source,
                       const RecordReadOptions& options) {
  if (content.empty()) throw InputError("no samples: the file is empty", {.source = source});
  detail::check_text_bytes(content, source);
  std::string converted;  // old-Mac line ends or decimal commas rewritten
  if (detail::has_cr_only_line_ends(content)) {
    detail::check_memory_for(content.size(), "the text with its line ends converted", source);
    converted = detail::with_lf_line_ends(content);
    content = converted;
  }
  const char sep = choose_separator(content, format, options.decimal_comma);
  if (options.decimal_comma) {
    if (converted.empty()) {
      detail::check_memory_for(content.size(), "the text with its decimal commas converted", source);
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
  const RowSpec spec{sep, layout.count, data, time, time_scale_of(layout, time)};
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
  const double from_time = clock ? clock->finish() : 0.0;
  const double tau0 = sample_interval(options, from_time, clock.has_value(), source);
  check_record_times(tau0, values.size(), clock ? info.time_column : "", source);
  return assemble(std::move(values), tau0, unit, options, std::move(info));
}

// ---------------------------------------------------------------- f64

void check_f64_options(const RecordReadOptions& options, const std::string& source) {
  if (options.decimal_comma)
    throw UsageError("--decimal-comma applies to text records; " + shown(source) + " is read as raw float64");
  if (!options.data_column.empty() && options.data_column != "1")
    throw InputError("a .f64 file has one column (1) and no names",
                     {.source = source, .key = "--column", .value = options.data_column});
  if (!options.time_column.empty() && options.time_column != "none")
    throw InputError("a .f64 file has no time column: give the sample rate with --rate",
                     {.source = source, .key = "--time-column", .value = options.time_column});
}

void check_f64_size(std::size_t bytes, const std::string& source) {
  if (bytes == 0) throw InputError("no samples: the file is empty", {.source = source});
  if (bytes % sizeof(double) != 0)
    throw InputError("size " + std::to_string(bytes) +
                         " bytes is not a whole number of float64 samples (8 bytes each)",
                     {.source = source});
}

// Raw samples are little-endian; swap on a big-endian host, then reject NaN and Inf.
void finish_f64_samples(std::vector<double>& values, const std::string& source) {
  if constexpr (std::endian::native == std::endian::big) {
    for (double& v : values) {
      std::uint64_t bits = std::bit_cast<std::uint64_t>(v);
      bits = __builtin_bswap64(bits);
      v = std::bit_cast<double>(bits);
    }
  }
  for (std::size_t i = 0; i < values.size(); ++i)
    if (!std::isfinite(values[i]))
      throw InputError("not a finite number (NaN and infinite values are not allowed)",
                       {.source = source,
                        .key = "sample " + std::to_string(i + 1) + " (byte offset " +
                               std::to_string(i * sizeof(double)) + ")",
                        .value = format_double(values[i])});
}

Record finish_f64(std::vector<double> values, const std::string& source,
                  const RecordReadOptions& options) {
  finish_f64_samples(values, source);
  check_sample_count(values.size(), options.kind, source);
  RecordInfo info{.source = source, .format = RecordFormat::f64, .data_column = "column 1"};
  const units::Unit unit = resolve_unit(options, "", false, source, info.unit_origin);
  const double tau0 = sample_interval(options, 0.0, false, source);
  check_record_times(tau0, values.size(), "", source);
  return assemble(std::move(values), tau0, unit, options, std::move(info));
}

Record parse_f64(std::string_view bytes, const std::string& source, const RecordReadOptions& options) {
  check_f64_options(options, source);
  check_f64_size(bytes.size(), source);
  detail::check_binary_bytes(bytes, source);
  const std::size_t n = bytes.size() / sizeof(double);
  std::vector<double> values = sample_vector(n, source);
  values.resize(n);
  std::memcpy(values.data(), bytes.data(), bytes.size());
  return finish_f64(std::move(values), source, options);
}

// A regular .f64 file goes straight into the sample vector with one read().
Record read_f64_file(const std::string& path, const RecordReadOptions& options) {
  check_f64_options(options, path);
  long long size = -1;
  detail::FileDescriptor file = detail::open_input(path, size);
  if (size < 0) {
    const detail::StreamBytes bytes = detail::read_stream(file.get(), path, detail::StreamContent::binary);
    return parse_f64(bytes.view(), path, options);
  }
  check_f64_size(static_cast<std::size_t>(size), path);
  const std::size_t n = static_cast<std::size_t>(size) / sizeof(double);
  std::vector<double> values = sample_vector(n, path);
  values.resize(n);
  detail::read_exactly(file.get(), reinterpret_cast<char*>(values.data()), static_cast<std::size_t>(size), path);
  detail::check_binary_bytes(std::string_view(reinterpret_cast<const char*>(values.data()), static_cast<std::size_t>(size)), path);
  return finish_f64(std::move(values), path, options);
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
    throw UsageError("--rate: value '" + brief(sample_rate_hz) + "': the sample rate must be a number of Hz in [" +
                     brief(1.0 / kMaxSampleInterval) + ", " + brief(1.0 / kMinSampleInterval) +
                     "] (sample intervals of 1e-12 s to 1e9 s)");
  if (parser_threads < 0 || parser_threads > 2)
    throw UsageError("parser_threads: value '" + std::to_string(parser_threads) +
                     "': parser threads must be 0 (automatic), 1 or 2");
  if (!(time_tolerance > 0.0 && time_tolerance < 1.0))
    throw UsageError("--time-tolerance: value '" + brief(time_tolerance) +
                     "': the relative time tolerance must be in (0, 1)");
  if (!unit.empty()) unit_option(*this);
}

std::optional<units::Unit> unit_from_column_name(std::string_view column_name) {
  std::string_view name = trim(column_name);
  // "name [unit]" or "name (unit)", brackets matched from the end: "x (deg/sqrt(h))".
  for (const auto& [open, close] : {std::pair{'[', ']'}, std::pair{'(', ')'}}) {
    if (name.empty() || name.back() != close) continue;
    int depth = 0;
    for (std::size_t i = name.size(); i-- > 0;) {
      if (name[i] == close) ++depth;
      if (name[i] == open && --depth == 0) {
        if (auto unit = lookup_unit(trim(name.substr(i + 1, name.size() - i - 2)))) return unit;
        break;
      }
    }
  }
  const std::size_t last = name.rfind('_');
  if (last == std::string_view::npos) return std::nullopt;
  const std::size_t before = last == 0 ? std::string_view::npos : name.rfind('_', last - 1);
  if (before != std::string_view::npos) {
    std::string two(name.substr(before + 1));
    two[last - before - 1] = '/';
    if (auto unit = lookup_unit(two)) return unit;
  } else if (last > 0) {
    std::string two(name);
    two[last] = '/';
    if (auto unit = lookup_unit(two)) return unit;
  }
  return lookup_unit(name.substr(last + 1));
}

namespace {

// Seconds per unit of a time unit's name, or 0 when it names none.
double seconds_per(std::string_view unit) {
  const std::string u = lowercase(trim(unit));
  const auto any = [&](std::initializer_list<std::string_view> names) {
    return std::find(names.begin(), names.end(), u) != names.end();
  };
  if (any({"s", "sec", "secs", "second", "seconds"})) return 1.0;
  if (any({"ms", "msec", "millis", "millisecond", "milliseconds"})) return 1e-3;
  if (any({"us", "usec", "micros", "microsecond", "microseconds", "\xC2\xB5s", "\xCE\xBCs"})) return 1e-6;  // µs, μs
  if (any({"ns", "nsec", "nanos", "nanosecond", "nanoseconds"})) return 1e-9;
  if (any({"min", "mins", "minute", "minutes"})) return 60.0;
  if (any({"h", "hr", "hrs", "hour", "hours"})) return 3600.0;
  return 0.0;
}

bool is_time_base(std::string_view base) {
  return base == "t" || base == "time" || base == "timestamp" || base == "stamp";
}

}  // namespace

std::optional<double> time_column_scale(std::string_view column_name) {
  std::string base = lowercase(trim(column_name));
  // "time [ms]", "time (ms)"
  if (const auto bracket = base.find_first_of("[("); bracket != std::string::npos) {
    const char close = base[bracket] == '[' ? ']' : ')';
    const std::string base_part(trim(std::string_view(base).substr(0, bracket)));
    if (!is_time_base(base_part) && !base_part.starts_with("time")) return std::nullopt;
    if (base.back() != close) return std::nullopt;
    const std::string_view unit = std::string_view(base).substr(bracket + 1, base.size() - bracket - 2);
    const double scale = seconds_per(unit);
    if (scale > 0.0) return scale;
    // "time [deg]": a quantity's unit, so the column is data, not time. A unit that is
    // neither ("time (UTC)", "time [days]") would be misread either as seconds or, left
    // out, as the data: refused.
    if (unit_from_column_name(column_name)) return std::nullopt;
    throw InputError("a time column with a unit that is not a time unit (s, ms, us, ns, min, h): give "
                       "--time-column none with --rate, or name the unit",
                       {.key = text::shown(column_name), .value = text::shown(unit)});
  }
  // "t_ms", "timestamp_ns", "stamp_us", "time_s"
  if (const auto last = base.rfind('_'); last != std::string::npos) {
    const double scale = seconds_per(std::string_view(base).substr(last + 1));
    const std::string_view prefix = std::string_view(base).substr(0, last);
    if (scale > 0.0 && (is_time_base(prefix) || prefix.starts_with("time"))) return scale;
  }
  if (is_time_base(base) || base.starts_with("time")) return 1.0;
  return std::nullopt;
}

bool is_time_column_name(std::string_view column_name) { return time_column_scale(column_name).has_value(); }

double chosen_time_column_scale(std::string_view column_name) {
  if (const auto scale = time_column_scale(column_name)) return *scale;
  const std::string base = lowercase(trim(column_name));
  if (const auto last = base.rfind('_'); last != std::string::npos)
    if (const double scale = seconds_per(std::string_view(base).substr(last + 1)); scale > 0.0) return scale;
  return 1.0;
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
