// Reader of Allan curve files (see curve_reader.hpp for the format and its rules).
#include "gyronoise/io/curve_reader.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <vector>

#include "gyronoise/analysis/estimators.hpp"
#include "gyronoise/core/coefficients.hpp"
#include "gyronoise/core/error.hpp"
#include "gyronoise/core/text.hpp"
#include "gyronoise/core/units.hpp"

#include "delimited_text.hpp"
#include "input_text.hpp"

namespace gyronoise::io {
namespace {

// The longest record a curve may describe, in samples (n, m and --duration / tau0): far
// beyond any real one, and small enough that record lengths computed from n and m
// (n + 2m, ...) never overflow a long.
constexpr double kMaxRecordSamples = 1e15;

enum class Role { tau, deviation, n, edf, m, alpha, estimator, unit, other };

/// A content line of the curve, split into its cells.
struct Line {
  long number = 0;        // 1-based line in the file
  std::string_view text;  // as written, for messages
  std::vector<std::string> fields;
};

/// The content lines (the delimited-text rules, delimited_text.hpp), split by the
/// separator the first one shows: ';', else ',', else blanks.
std::vector<Line> curve_lines(std::string_view text) {
  const char sep = detail::choose_separator(detail::first_content_line(text), true, false);
  std::vector<Line> out;
  detail::LineCursor cursor(text);
  for (detail::Line line; cursor.next(line);) out.push_back({line.number, line.text, detail::split_cells(line.text, sep)});
  return out;
}

/// A header cell's name, lower case, and its unit ("deviation [deg/h]", "oadev_deg_h").
std::pair<std::string, std::string> name_and_unit(std::string_view header) {
  const detail::HeaderName split = detail::header_name(header);
  return {text::lower(split.base), split.unit_text};
}

Role role_of(const std::string& name) {
  if (name == "tau_s" || name == "tau") return Role::tau;
  if (name == "deviation" || name == "adev" || name == "oadev" || name == "dev" || name == "sigma")
    return Role::deviation;
  if (name == "n") return Role::n;
  if (name == "edf") return Role::edf;
  if (name == "m") return Role::m;
  if (name == "alpha") return Role::alpha;
  if (name == "estimator") return Role::estimator;
  if (name == "unit") return Role::unit;
  return Role::other;
}

struct Header {
  long line = 0;
  std::vector<Role> roles;
  std::string deviation_unit;  // from "deviation [unit]"
  int column(Role r) const {
    for (std::size_t i = 0; i < roles.size(); ++i)
      if (roles[i] == r) return static_cast<int>(i);
    return -1;
  }
};

Header parse_header(const Line& line, const std::string& source) {
  Header h;
  h.line = line.number;
  for (const auto& field : line.fields) {
    const auto [name, unit] = name_and_unit(field);
    const Role r = role_of(name);
    if (r != Role::other && std::find(h.roles.begin(), h.roles.end(), r) != h.roles.end())
      throw InputError("the column appears twice in the header", {source, line.number, text::shown(field), ""});
    if (r == Role::deviation) h.deviation_unit = unit;
    h.roles.push_back(r);
  }
  return h;
}

// A number cell by the delimited-text rule (delimited_text.hpp, parse_number).
double parse_number(const std::string& cell, const std::string& source, long line, const char* key) {
  double v = 0.0;
  const detail::NumberStatus status = detail::parse_number(cell, v);
  if (status == detail::NumberStatus::ok) return v;
  const ErrorContext context{source, line, key, text::shown(cell)};
  if (status == detail::NumberStatus::not_finite)
    throw InputError("not a finite number (NaN, infinite and out-of-range values such as 1e999 are not allowed)",
                     context);
  if (detail::is_decimal_comma_number(cell))
    throw InputError("not a number: a decimal comma; a curve file needs '.' as the decimal separator", context);
  throw InputError("not a number", context);
}

long parse_integer(const std::string& text, const std::string& source, long line, const char* key) {
  long v = 0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, v);
  if (ec != std::errc{} || ptr != end || text.empty())
    throw InputError("not an integer", {source, line, key, text::shown(text)});
  return v;
}

/// One data row as read, before the record facts are resolved.
struct Row {
  long line = 0;
  double tau = 0.0, deviation = 0.0, edf = 0.0;
  long n = 0, m = 0;
  int alpha = 0;
  std::string estimator, unit;
};

Row parse_row(const Line& l, const Header& h, const std::string& source) {
  if (l.fields.size() < h.roles.size())
    throw InputError("the row has " + std::to_string(l.fields.size()) + " fields, the header " +
                         std::to_string(h.roles.size()),
                     {source, l.number, "", ""});
  Row r;
  r.line = l.number;
  auto field = [&](Role role) -> const std::string* {
    const int c = h.column(role);
    return c < 0 ? nullptr : &l.fields[static_cast<std::size_t>(c)];
  };
  r.tau = parse_number(*field(Role::tau), source, l.number, "tau_s");
  if (!(r.tau > 0.0)) throw InputError("tau must be > 0 s", {source, l.number, "tau_s", *field(Role::tau)});
  r.deviation = parse_number(*field(Role::deviation), source, l.number, "deviation");
  if (!(r.deviation > 0.0))
    throw InputError("the deviation must be > 0 (a zero Allan deviation means a constant signal, "
                     "which has no noise to fit)",
                     {source, l.number, "deviation", *field(Role::deviation)});
  if (const auto* f = field(Role::edf)) {
    r.edf = parse_number(*f, source, l.number, "edf");
    // Below 1e-3 trigamma(nu/2) overflows; above 1e15 no record holds the terms.
    if (!(r.edf >= 1e-3 && r.edf <= 1e15))
      throw InputError("edf must be in [1e-3, 1e15]", {source, l.number, "edf", text::shown(*f)});
  }
  if (const auto* f = field(Role::n)) {
    r.n = parse_integer(*f, source, l.number, "n");
    if (r.n < 1 || static_cast<double>(r.n) > kMaxRecordSamples)
      throw InputError("n (terms averaged) must be in [1, 1e15]", {source, l.number, "n", text::shown(*f)});
  }
  if (const auto* f = field(Role::m)) {
    r.m = parse_integer(*f, source, l.number, "m");
    if (r.m < 1 || static_cast<double>(r.m) > kMaxRecordSamples)
      throw InputError("m (averaging factor) must be in [1, 1e15]", {source, l.number, "m", text::shown(*f)});
  }
  if (const auto* f = field(Role::alpha)) {
    const long a = parse_integer(*f, source, l.number, "alpha");
    if (a < -4 || a > 2) throw InputError("alpha must be an integer in -4..2", {source, l.number, "alpha", *f});
    r.alpha = static_cast<int>(a);
  }
  if (const auto* f = field(Role::estimator)) r.estimator = text::lower(*f);
  if (const auto* f = field(Role::unit)) r.unit = *f;
  return r;
}

/// The estimator of the curve and the rows that belong to it.
analysis::Estimator choose_estimator(std::vector<Row>& rows, const CurveReadOptions& o,
                                     const std::string& source) {
  std::vector<std::string> present;
  for (const auto& r : rows)
    if (!r.estimator.empty() && std::find(present.begin(), present.end(), r.estimator) == present.end())
      present.push_back(r.estimator);
  std::string chosen = text::lower(o.estimator);
  if (chosen.empty()) {
    if (present.size() > 1) {
      std::string list;
      for (const auto& p : present) list += (list.empty() ? "" : ", ") + p;
      throw InputError("the file holds several estimators (" + list + "): choose one with --estimator",
                       {source, 0, "estimator", ""});
    }
    chosen = present.empty() ? "oadev" : present.front();
  }
  const analysis::Estimator e = analysis::parse_estimator(chosen);
  if (analysis::is_time_deviation(e))
    throw InputError("TDEV is a time (angle) deviation; the fit needs a rate deviation", {source, 0, "estimator", chosen});
  if (!present.empty()) {
    std::erase_if(rows, [&](const Row& r) { return !r.estimator.empty() && r.estimator != chosen; });
    if (rows.empty())
      throw InputError("no row of the file has this estimator", {source, 0, "estimator", chosen});
  }
  return e;
}

/// A deviation unit: an angular rate (a gyro's curve) or an acceleration (an
/// accelerometer's, docs/units.md); the error of a unit that is neither names the rate
/// units, the usual case.
const units::Unit& angular_rate_or_acceleration(const std::string& symbol) {
  try {
    return units::find_unit(symbol, units::Dimension::rate);
  } catch (const InputError&) {
    const units::Unit* u = nullptr;
    try {
      u = &units::find_unit(symbol, units::Dimension::acceleration);
    } catch (const InputError&) {
    }
    if (u == nullptr) throw;
    return *u;
  }
}

/// The stated deviation unit (option, unit column, header), all of which must agree.
const units::Unit& deviation_unit(const std::vector<Row>& rows, const Header& h, const CurveReadOptions& o,
                                  const std::string& source, std::string& stated) {
  std::vector<std::pair<std::string, ErrorContext>> claims;
  if (!o.unit.empty()) claims.push_back({o.unit, {"--units", 0, "units", o.unit}});
  if (!h.deviation_unit.empty()) claims.push_back({h.deviation_unit, {source, h.line, "deviation", h.deviation_unit}});
  for (const auto& r : rows)
    if (!r.unit.empty()) claims.push_back({r.unit, {source, r.line, "unit", r.unit}});
  if (claims.empty())
    throw InputError("the deviation's unit is not stated: give --units (e.g. deg/h), a unit column, "
                     "or a header such as 'deviation [deg/h]'",
                     {source, h.line, "deviation", ""});
  const units::Unit* unit = nullptr;
  for (const auto& [symbol, context] : claims) {
    const units::Unit* u = nullptr;
    try {
      u = &angular_rate_or_acceleration(symbol);
    } catch (const InputError& e) {
      const std::string rule = e.rule() + " (the fit needs the deviation of a rate record)";
      // --units is the command line's: a unit wrong in itself is a usage error.
      if (context.source == "--units") throw UsageError("--units: value '" + text::shown(symbol) + "': " + rule);
      throw InputError(rule, context);
    }
    if (unit != nullptr && u->symbol != unit->symbol)
      throw InputError("the curve states two different units: " + std::string(unit->symbol) + " and " +
                           std::string(u->symbol),
                       context);
    unit = u;
  }
  stated = claims.front().first;
  return *unit;
}

/// Phase points of the record from the terms averaged at m (inverse of the estimators'
/// counts; non-overlapped ones give a range).
std::pair<long, long> record_length_from_terms(analysis::Estimator e, long n, long m, const std::string& source,
                                               long line) {
  // n and m are at most 1e15 each, so their product can overflow a long: the products
  // are bounded in double first (a record of more than 1e15 samples is refused).
  const double product = (static_cast<double>(n) + 3.0) * static_cast<double>(m);
  if (!analysis::traits(e).difference.overlapping && !(product <= kMaxRecordSamples))
    throw InputError("n and m describe a record of more than 1e15 samples", {source, line, "n", std::to_string(n)});
  switch (e) {
    case analysis::Estimator::oadev: return {n + 2 * m, n + 2 * m};
    case analysis::Estimator::mdev:
    case analysis::Estimator::tdev: return {n + 3 * m - 1, n + 3 * m - 1};
    case analysis::Estimator::ohdev: return {n + 3 * m, n + 3 * m};
    case analysis::Estimator::totdev: return {n + 2, n + 2};
    case analysis::Estimator::adev: return {(n + 1) * m + 1, (n + 2) * m};
    case analysis::Estimator::hdev: return {(n + 2) * m + 1, (n + 3) * m};
  }
  return {0, 0};
}

void resolve_record(std::vector<Row>& rows, const Header& h, const CurveReadOptions& o,
                    const std::string& source, CurveFile& out) {
  analysis::FitInput& in = out.input;
  const bool has_m = h.column(Role::m) >= 0;
  // tau0: the option, else tau / m, else the smallest tau (the curve starts at m = 1).
  double tau0 = o.tau0_s.value_or(0.0);
  bool tau0_assumed = false;
  if (tau0 == 0.0 && has_m) tau0 = rows.front().tau / static_cast<double>(rows.front().m);
  if (tau0 == 0.0) tau0 = rows.front().tau, tau0_assumed = true;
  bool multiples = true;
  for (auto& r : rows) {
    if (!(r.tau / tau0 <= kMaxRecordSamples))
      throw InputError("tau is more than 1e15 samples of tau0 = " + text::number(tau0) + " s",
                       {source, r.line, "tau_s", text::number(r.tau)});
    const long m = r.m > 0 ? r.m : std::lround(r.tau / tau0);
    if (m < 1 || std::fabs(static_cast<double>(m) * tau0 - r.tau) > 1e-6 * r.tau) {
      if (has_m || !tau0_assumed)
        throw InputError("tau is not m * tau0 with tau0 = " + text::number(tau0) + " s", {source, r.line, "tau_s", text::number(r.tau)});
      multiples = false;
      break;
    }
    r.m = m;
  }
  long n_phase = 0;
  if (o.duration_s) {
    const double samples = *o.duration_s / tau0;
    if (!(samples < kMaxRecordSamples))
      throw InputError("the record is longer than " + text::number(kMaxRecordSamples) + " samples of tau0 = " +
                           text::number(tau0) + " s",
                       {"--duration", 0, "duration", text::number(*o.duration_s)});
    n_phase = std::lround(samples) + 1;
  } else if (out.has_n) {
    long low = 0, high = std::numeric_limits<long>::max();
    for (const auto& r : rows) {
      const auto [a, b] = record_length_from_terms(in.estimator, r.n, r.m, source, r.line);
      low = std::max(low, a), high = std::min(high, b);
      if (low > high)
        throw InputError("the n column disagrees with the other rows on the record length", {source, r.line, "n", std::to_string(r.n)});
    }
    n_phase = low + (high - low) / 2;  // the midpoint, without the overflow of low + high
  }
  if (n_phase > 0 && !multiples)
    throw InputError("the taus are not multiples of the smallest; give --tau0 or an m column", {source, h.line, "tau_s", ""});
  if (n_phase == 0 && !out.has_edf)
    throw InputError("the curve cannot be weighted: give an n or edf column, or the record length "
                     "with --duration",
                     {source, h.line, "", ""});
  if (n_phase > 0) {
    in.n_phase_points = n_phase;
    in.tau0 = tau0;
  }
}

}  // namespace

void CurveReadOptions::validate() const {
  if (duration_s && !(std::isfinite(*duration_s) && *duration_s > 0.0))
    throw InputError("must be a positive number of seconds", {"--duration", 0, "duration", text::number(*duration_s)});
  if (tau0_s && !(std::isfinite(*tau0_s) && *tau0_s > 0.0))
    throw InputError("must be a positive number of seconds", {"--tau0", 0, "tau0", text::number(*tau0_s)});
}

bool looks_like_curve(std::string_view text) {
  const std::string_view header = detail::first_content_line(text.substr(0, std::min<std::size_t>(text.size(), 1 << 16)));
  if (header.empty()) return false;
  bool tau = false, deviation = false, curve_only = false;
  for (const auto& f : detail::split_cells(header, detail::choose_separator(header, true, false))) {
    const Role r = role_of(name_and_unit(f).first);
    tau |= r == Role::tau;
    deviation |= r == Role::deviation;
    curve_only |= r == Role::estimator || r == Role::edf || r == Role::alpha;
  }
  // A tau column makes it a curve; a deviation column too when a column only a curve
  // has stands beside it (estimator, edf, alpha). The missing one is then named. A
  // deviation-like name alone ("t,gx,sigma") is a record's column.
  return tau || (deviation && curve_only);
}

CurveFile parse_curve_text(std::string_view text, const std::string& source, const CurveReadOptions& options) {
  options.validate();
  std::string converted;
  text = detail::prepared_text(text, source, converted);
  const auto lines = curve_lines(text);
  if (lines.empty()) throw InputError("the curve file is empty", {source, 0, "", ""});
  const Header header = parse_header(lines.front(), source);
  for (const auto& [role, name] : {std::pair{Role::tau, "tau_s"}, std::pair{Role::deviation, "deviation"}})
    if (header.column(role) < 0)
      throw InputError(std::string("missing column '") + name +
                           "': a curve file's header names a tau_s (or tau) and a deviation (or adev, "
                           "oadev, dev, sigma) column",
                       {source, header.line, "", text::shown(lines.front().text)});
  CurveFile out;
  out.source = source;
  out.has_n = header.column(Role::n) >= 0;
  out.has_edf = header.column(Role::edf) >= 0;
  std::vector<Row> rows;
  for (std::size_t i = 1; i < lines.size(); ++i)
    rows.push_back(parse_row(lines[i], header, source));
  if (rows.empty()) throw InputError("the curve has a header but no rows", {source, header.line, "", ""});
  out.input.estimator = choose_estimator(rows, options, source);
  for (std::size_t i = 1; i < rows.size(); ++i)
    if (!(rows[i].tau > rows[i - 1].tau))
      throw InputError("taus must be strictly increasing", {source, rows[i].line, "tau_s", text::number(rows[i].tau)});
  const units::Unit& unit = deviation_unit(rows, header, options, source, out.unit);
  out.input.sensor = *sensor_kind(unit.dimension);
  resolve_record(rows, header, options, source, out);
  for (const auto& r : rows) {
    analysis::AllanPoint p;
    p.tau_s = r.tau;
    p.m = r.m;
    p.n_terms = r.n;
    p.deviation = units::to_si(r.deviation, unit);
    p.ci_low = p.ci_high = p.deviation;
    p.edf = r.edf;
    p.alpha = r.alpha;
    out.input.points.push_back(p);
  }
  return out;
}

CurveFile read_curve_file(const std::filesystem::path& path, const CurveReadOptions& options) {
  // Bounded like a record: a device or endless pipe stops at the memory available.
  const detail::InputBuffer buffer(path.string(), detail::StreamContent::text);
  // A fit takes at most 1000 points: 16 MiB is a curve of far more rows than that, and
  // bounds the copies the line splitting makes.
  constexpr std::size_t kMaxCurveBytes = std::size_t{16} << 20;
  if (buffer.view().size() > kMaxCurveBytes)
    throw InputError("the curve file holds " + std::to_string(buffer.view().size()) + " bytes, more than the " +
                         std::to_string(kMaxCurveBytes) + " a curve of at most 1000 points can need",
                     {path.string(), 0, "", ""});
  return parse_curve_text(buffer.view(), path.string(), options);
}

}  // namespace gyronoise::io
