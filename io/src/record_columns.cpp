// The columns and the unit of a delimited record (record_columns.hpp).
#include "record_columns.hpp"

#include <algorithm>
#include <charconv>
#include <initializer_list>
#include <system_error>

#include "gyronoise/core/error.hpp"
#include "gyronoise/core/text.hpp"

namespace gyronoise::io {

// ---------------------------------------------------------------- names (public)

std::optional<units::Unit> unit_from_column_name(std::string_view column_name) {
  return detail::header_name(column_name).unit;
}

namespace {

// Seconds per unit of a time unit's name, or 0 when it names none.
double seconds_per(std::string_view unit) {
  const std::string u = text::lower(detail::trim_cell(unit));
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
  // "%time": the first column of `rostopic echo -p` (nanoseconds since 1970, stated by no
  // unit: the reader asks for --time-unit ns).
  return base == "t" || base == "time" || base == "timestamp" || base == "stamp" || base == "%time";
}

}  // namespace

std::optional<double> time_column_scale(std::string_view column_name) {
  std::string base = text::lower(detail::trim_cell(column_name));
  // "time [ms]", "time (ms)"
  if (const auto bracket = base.find_first_of("[("); bracket != std::string::npos) {
    const char close = base[bracket] == '[' ? ']' : ')';
    const std::string base_part(detail::trim_cell(std::string_view(base).substr(0, bracket)));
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
  const std::string base = text::lower(detail::trim_cell(column_name));
  if (const auto last = base.rfind('_'); last != std::string::npos)
    if (const double scale = seconds_per(std::string_view(base).substr(last + 1)); scale > 0.0) return scale;
  return 1.0;
}

namespace detail {
namespace {

using text::shown;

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

std::string_view dimension_text(units::Dimension d) {
  switch (d) {
    case units::Dimension::dimensionless: return "dimensionless";
    case units::Dimension::time: return "time";
    case units::Dimension::angle: return "angle";
    case units::Dimension::rate: return "angular rate";
    case units::Dimension::acceleration: return "acceleration";
    case units::Dimension::velocity: return "velocity";
    default: return "coefficient";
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
  // An accelerometer's record is rate-like too: acceleration integrates to velocity as
  // an angular rate to angle (docs/units.md, "Accelerometers").
  if (kind == SampleKind::rate) return units::is_sensor_rate(unit.dimension) || unit.dimension == Dimension::dimensionless;
  return unit.dimension == Dimension::angle || unit.dimension == Dimension::time || unit.dimension == Dimension::velocity;
}

std::string accepted_units(SampleKind kind) {
  return kind == SampleKind::rate
             ? "a rate record takes a rate unit (rad/s, deg/s, deg/h, arcsec/s, urad/s, mrad/s), an "
               "acceleration (m/s^2, g, mg, ug, m/s/h) or 1 (dimensionless, e.g. fractional frequency)"
             : "an angle record takes an angle unit (rad, deg, arcsec, urad), a velocity (m/s) or s (phase of "
               "fractional-frequency data; 1 means the same)";
}

}  // namespace

std::string Layout::label(std::size_t index) const {
  return has_header ? text::shown(names[index]) : "column " + std::to_string(index + 1);
}

std::string Layout::list() const {
  constexpr std::size_t kListed = 20;
  std::string out;
  for (std::size_t i = 0; i < count && i < kListed; ++i) out += (i ? ", " : "") + label(i);
  if (count > kListed) out += ", ... (" + std::to_string(count) + " columns)";
  return out;
}

std::vector<std::size_t> time_like_columns(const Layout& layout) {
  std::vector<std::size_t> out;
  if (!layout.has_header) return out;
  for (std::size_t i = 0; i < layout.count; ++i)
    if (time_column_scale(layout.names[i])) out.push_back(i);
  return out;
}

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

double time_scale_of(const Layout& layout, std::size_t time, const RecordReadOptions& options) {
  if (!options.time_unit.empty()) return seconds_per(options.time_unit);  // checked by validate()
  if (time == kNoColumn || !layout.has_header) return 1.0;
  return chosen_time_column_scale(layout.names[time]);
}

double seconds_per_time_unit(std::string_view unit) { return seconds_per(unit); }

bool time_unit_stated(const Layout& layout, std::size_t time, const RecordReadOptions& options) {
  if (!options.time_unit.empty()) return true;
  if (time == kNoColumn || !layout.has_header) return false;
  const std::string base = text::lower(detail::trim_cell(layout.names[time]));
  if (base.find_first_of("[(") != std::string::npos) return true;  // a bracket: a unit or refused
  const std::size_t last = base.rfind('_');
  return last != std::string::npos && seconds_per(std::string_view(base).substr(last + 1)) > 0.0;
}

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
    // A bracket that names no known unit ("x [furlong]") is refused, not read as rad/s:
    // the header says the data have a unit, and a silent default would be wrong by an
    // unknown factor.
    const detail::HeaderName header = detail::header_name(column_name);
    if (!header.unit && !header.unit_text.empty())
      throw InputError("the column name gives the unit '" + shown(header.unit_text) +
                           "', which is not a known unit; give the unit with --units (e.g. --units deg/h)",
                       {.source = source, .key = shown(column_name), .value = header.unit_text});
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

}  // namespace detail
}  // namespace gyronoise::io
