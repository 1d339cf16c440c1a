#include "options.hpp"

#include <charconv>
#include <cstdio>

#include "gyronoise/analysis/fit.hpp"
#include "gyronoise/analysis/phase.hpp"
#include "gyronoise/core/error.hpp"
#include "gyronoise/core/text.hpp"

namespace gyronoise::python {
namespace {

/// The CLI's --rate range (cli/record_options.hpp, kMaxRateHz): past 1 GHz tau0^2 nears
/// the smallest normal double in the variance formulas.
constexpr double kMaxRateHz = 1e9;

const units::Unit& sample_unit(const std::string& symbol, SampleKind kind) {
  if (symbol.empty()) return units::find_unit(kind == SampleKind::rate ? "rad/s" : "rad");
  const units::Unit* unit = nullptr;
  try {
    unit = &units::find_unit(symbol);
  } catch (const InputError& e) {
    throw InputError(e.rule(), {.key = "units", .value = symbol});
  }
  using units::Dimension;
  // "1" for angle data is the phase of dimensionless data, in s (io/record_reader.hpp).
  if (kind == SampleKind::angle && unit->dimension == Dimension::dimensionless) return units::find_unit("s");
  const bool fits = kind == SampleKind::rate
                        ? unit->dimension == Dimension::rate || unit->dimension == Dimension::dimensionless
                        : unit->dimension == Dimension::angle || unit->dimension == Dimension::time;
  if (!fits)
    throw InputError(kind == SampleKind::rate
                         ? "input_kind='rate' takes a rate unit (rad/s, deg/s, deg/h, ...) or 1 (dimensionless)"
                         : "input_kind='angle' takes an angle unit (rad, deg, arcsec, urad) or s (phase of "
                           "dimensionless data; 1 means the same)",
                     {.key = "units", .value = symbol});
  return *unit;
}

std::string text_of(const py::handle& value, const std::string& key) {
  if (!py::isinstance<py::str>(value)) throw InputError("expected a string", {.key = key, .value = std::string(py::repr(value))});
  return value.cast<std::string>();
}

}  // namespace

const units::Unit& ArrayRecord::rate_unit() const {
  return kind == SampleKind::rate ? unit : units::rate_unit_of_angle(unit);
}

ArrayRecord array_record(const py::handle& data, double rate_hz, const std::string& input_kind,
                         const std::string& units) {
  if (!(rate_hz > 0.0 && rate_hz <= kMaxRateHz))
    throw InputError("must be in (0, " + text::number(kMaxRateHz) + "] Hz", {.key = "rate", .value = text::number(rate_hz)});
  ArrayRecord r;
  r.kind = choice(input_kind, "input_kind", {"rate", "angle"}) == "angle" ? SampleKind::angle : SampleKind::rate;
  r.unit = sample_unit(units, r.kind);
  r.tau0_s = 1.0 / rate_hz;
  r.samples = samples_from(data, "data");
  return r;
}

std::vector<double> record_phase(const ArrayRecord& record) {
  analysis::check_record_varies(record.samples.values, record.kind, "array", "data");
  return record.kind == SampleKind::rate ? analysis::phase_from_rate(record.samples.values, record.tau0_s)
                                         : analysis::phase_from_angle(record.samples.values);
}

void check_length(analysis::Estimator e, const ArrayRecord& record) {
  TimeSeries shape;  // check_record_length reads only the kind and the size
  shape.kind = record.kind;
  const long needed = analysis::minimum_phase_points(e) - (record.kind == SampleKind::rate ? 1 : 0);
  if (static_cast<long>(record.samples.values.size()) >= needed) return;
  shape.values.resize(record.samples.values.size());
  analysis::check_record_length(e, shape, "array");
}

std::string tau_grid_text(const py::handle& taus) {
  if (py::isinstance<py::str>(taus)) return taus.cast<std::string>();
  const Samples listed = samples_from(taus, "taus");
  std::string text;
  for (const double tau : listed.values) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.17g", tau);
    if (!text.empty()) text += ',';
    text += buffer;
  }
  return text;
}

analysis::TauGrid tau_grid(const py::handle& taus) { return analysis::TauGrid::parse(tau_grid_text(taus)); }

analysis::NoiseIdPolicy noise_id(const py::handle& value) {
  analysis::NoiseIdPolicy policy;
  if (py::isinstance<py::str>(value)) {
    const std::string text = value.cast<std::string>();
    if (text == "auto") return policy;
    if (text == "stable32") {
      policy.mode = analysis::NoiseIdPolicy::Mode::stable32;
      return policy;
    }
    int alpha = 0;
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), alpha);
    if (ec != std::errc{} || end != text.data() + text.size() || alpha < -4 || alpha > 2)
      throw InputError("expected 'auto', 'stable32' or an integer alpha in -4..2", {.key = "noise_id", .value = text});
    policy.mode = analysis::NoiseIdPolicy::Mode::fixed;
    policy.alpha = alpha;
    return policy;
  }
  if (!py::isinstance<py::int_>(value) || py::isinstance<py::bool_>(value))
    throw InputError("expected 'auto', 'stable32' or an integer alpha in -4..2",
                     {.key = "noise_id", .value = std::string(py::repr(value))});
  const long alpha = value.cast<long>();
  if (alpha < -4 || alpha > 2)
    throw InputError("expected an integer alpha in -4..2", {.key = "noise_id", .value = std::to_string(alpha)});
  policy.mode = analysis::NoiseIdPolicy::Mode::fixed;
  policy.alpha = static_cast<int>(alpha);
  return policy;
}

analysis::EdfModel edf_model(const std::string& text) {
  return choice(text, "edf_model", {"sampled", "stable32"}) == "stable32" ? analysis::EdfModel::stable32
                                                                         : analysis::EdfModel::sampled_phase;
}

std::vector<analysis::Estimator> estimators(const py::handle& value) {
  if (py::isinstance<py::str>(value)) return analysis::parse_estimators(value.cast<std::string>());
  std::string list;
  for (const py::handle item : py::iter(value)) {
    if (!list.empty()) list += ',';
    list += text_of(item, "estimators");
  }
  return analysis::parse_estimators(list);
}

analysis::AllanOptions allan_options(const py::handle& taus, double confidence, const py::handle& noise,
                                     const std::string& edf, int threads) {
  analysis::AllanOptions o;
  o.taus = tau_grid(taus);
  o.confidence = confidence;
  o.noise = noise_id(noise);
  o.edf_model = edf_model(edf);
  o.threads = threads;
  o.validate();
  return o;
}

std::string choice(const std::string& value, const std::string& key, const std::vector<std::string>& choices) {
  for (const auto& c : choices)
    if (value == c) return value;
  std::string list;
  for (const auto& c : choices) list += (list.empty() ? "" : ", ") + c;
  throw InputError("expected one of " + list, {.key = key, .value = value});
}

}  // namespace gyronoise::python
