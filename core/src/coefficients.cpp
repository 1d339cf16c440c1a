#include "gyronoise/core/coefficients.hpp"

#include <cctype>
#include <string>

#include "gyronoise/core/error.hpp"

namespace gyronoise {
namespace {
struct TermInfo {
  std::string_view symbol, long_name, si_unit, conventional_unit;
  units::Dimension dimension;
};
constexpr std::array<TermInfo, 5> kGyro{{
    {"Q", "quantization", "rad", "arcsec", units::Dimension::angle},
    {"N", "angle random walk", "rad/sqrt(s)", "deg/sqrt(h)", units::Dimension::arw},
    {"B", "bias instability", "rad/s", "deg/h", units::Dimension::rate},
    {"K", "rate random walk", "rad/s^1.5", "deg/h/sqrt(h)", units::Dimension::rrw},
    {"R", "rate ramp", "rad/s^2", "deg/h^2", units::Dimension::ramp},
}};
// The accelerometer's conventional units (docs/units.md, "Accelerometers"): N per
// sqrt(h) and K, R per hour as the gyro's (IEEE Std 952's habit, m/s for deg), B in mg
// as data sheets quote it; Q stays in m/s (no smaller velocity unit in the table).
constexpr std::array<TermInfo, 5> kAccelerometer{{
    {"Q", "velocity quantization", "m/s", "m/s", units::Dimension::velocity},
    {"N", "velocity random walk", "m/s/sqrt(s)", "m/s/sqrt(h)", units::Dimension::velocity_random_walk},
    {"B", "bias instability", "m/s^2", "mg", units::Dimension::acceleration},
    {"K", "acceleration random walk", "m/s^2.5", "m/s/h/sqrt(h)", units::Dimension::acceleration_random_walk},
    {"R", "acceleration ramp", "m/s^3", "m/s/h^2", units::Dimension::acceleration_ramp},
}};
const TermInfo& info(SensorKind kind, NoiseTerm t) {
  return (kind == SensorKind::accelerometer ? kAccelerometer : kGyro)[static_cast<std::size_t>(t)];
}
const TermInfo& info(NoiseTerm t) { return info(SensorKind::gyro, t); }
}  // namespace

std::string_view name(SensorKind kind) { return kind == SensorKind::accelerometer ? "accelerometer" : "gyro"; }

std::optional<SensorKind> sensor_kind(units::Dimension rate_dimension) {
  if (rate_dimension == units::Dimension::rate) return SensorKind::gyro;
  if (rate_dimension == units::Dimension::acceleration) return SensorKind::accelerometer;
  return std::nullopt;
}

units::Dimension rate_dimension(SensorKind kind) {
  return kind == SensorKind::accelerometer ? units::Dimension::acceleration : units::Dimension::rate;
}

std::string_view symbol(NoiseTerm t) { return info(t).symbol; }
std::string_view long_name(NoiseTerm t) { return info(t).long_name; }
std::string_view long_name(SensorKind kind, NoiseTerm t) { return info(kind, t).long_name; }
std::string_view si_unit_symbol(SensorKind kind, NoiseTerm t) { return info(kind, t).si_unit; }
std::string_view conventional_unit_symbol(SensorKind kind, NoiseTerm t) { return info(kind, t).conventional_unit; }
units::Dimension dimension(SensorKind kind, NoiseTerm t) { return info(kind, t).dimension; }
std::string_view si_unit_symbol(NoiseTerm t) { return si_unit_symbol(SensorKind::gyro, t); }
std::string_view conventional_unit_symbol(NoiseTerm t) { return conventional_unit_symbol(SensorKind::gyro, t); }
units::Dimension dimension(NoiseTerm t) { return dimension(SensorKind::gyro, t); }

NoiseTerm parse_noise_term(std::string_view text) {
  if (text.size() == 1) {
    const char c = static_cast<char>(std::toupper(static_cast<unsigned char>(text[0])));
    for (auto t : kAllTerms)
      if (symbol(t)[0] == c) return t;
  }
  throw InputError("not a noise term; expected one of Q, N, B, K, R", {.value = std::string(text)});
}

double to_conventional(SensorKind kind, NoiseTerm t, double value_si) {
  const TermInfo& i = info(kind, t);
  return units::convert(value_si, units::find_unit(i.si_unit, i.dimension),
                        units::find_unit(i.conventional_unit, i.dimension));
}
double from_conventional(SensorKind kind, NoiseTerm t, double v) {
  const TermInfo& i = info(kind, t);
  return units::convert(v, units::find_unit(i.conventional_unit, i.dimension),
                        units::find_unit(i.si_unit, i.dimension));
}
double to_conventional(NoiseTerm t, double value_si) { return to_conventional(SensorKind::gyro, t, value_si); }
double from_conventional(NoiseTerm t, double v) { return from_conventional(SensorKind::gyro, t, v); }

double NoiseCoefficients::operator[](NoiseTerm t) const {
  switch (t) {
    case NoiseTerm::Q: return Q;
    case NoiseTerm::N: return N;
    case NoiseTerm::B: return B;
    case NoiseTerm::K: return K;
    case NoiseTerm::R: return R;
  }
  return 0.0;
}
double& NoiseCoefficients::operator[](NoiseTerm t) {
  switch (t) {
    case NoiseTerm::Q: return Q;
    case NoiseTerm::N: return N;
    case NoiseTerm::B: return B;
    case NoiseTerm::K: return K;
    case NoiseTerm::R: break;
  }
  return R;
}

}  // namespace gyronoise
