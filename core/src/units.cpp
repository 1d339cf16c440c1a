#include "gyronoise/core/units.hpp"

#include <algorithm>
#include <array>
#include <string>

#include "gyronoise/core/error.hpp"

namespace gyronoise::units {
namespace {

struct Entry {
  std::string_view alias;  // what the user may type
  Unit unit;               // canonical symbol and factor
};

constexpr double kDegPerHour = degree / hour;
constexpr double kMilliG = 1e-3 * standard_gravity;
constexpr double kMicroG = 1e-6 * standard_gravity;

// The one table. The first entry of each canonical symbol is the canonical one.
const std::array kTable{
    Entry{"1", {"1", Dimension::dimensionless, 1.0}},
    Entry{"s", {"s", Dimension::time, 1.0}},
    Entry{"rad", {"rad", Dimension::angle, 1.0}},
    Entry{"deg", {"deg", Dimension::angle, degree}},
    Entry{"arcsec", {"arcsec", Dimension::angle, arcsec}},
    Entry{"urad", {"urad", Dimension::angle, microradian}},
    Entry{"rad/s", {"rad/s", Dimension::rate, 1.0}},
    Entry{"deg/s", {"deg/s", Dimension::rate, degree}},
    Entry{"dps", {"deg/s", Dimension::rate, degree}},
    Entry{"deg/h", {"deg/h", Dimension::rate, kDegPerHour}},
    Entry{"deg/hr", {"deg/h", Dimension::rate, kDegPerHour}},
    Entry{"arcsec/s", {"arcsec/s", Dimension::rate, arcsec}},
    Entry{"urad/s", {"urad/s", Dimension::rate, microradian}},
    Entry{"mrad/s", {"mrad/s", Dimension::rate, 1e-3}},
    Entry{"rad/sqrt(s)", {"rad/sqrt(s)", Dimension::arw, 1.0}},
    Entry{"deg/sqrt(h)", {"deg/sqrt(h)", Dimension::arw, degree / sqrt_hour}},
    Entry{"deg/sqrt(hr)", {"deg/sqrt(h)", Dimension::arw, degree / sqrt_hour}},
    Entry{"deg/sqrt(s)", {"deg/sqrt(s)", Dimension::arw, degree}},
    Entry{"deg/h/sqrt(Hz)", {"deg/h/sqrt(Hz)", Dimension::arw, kDegPerHour}},
    Entry{"rad/s/sqrt(Hz)", {"rad/s/sqrt(Hz)", Dimension::arw, 1.0}},
    Entry{"rad/s^1.5", {"rad/s^1.5", Dimension::rrw, 1.0}},
    Entry{"rad/s/sqrt(s)", {"rad/s^1.5", Dimension::rrw, 1.0}},
    Entry{"deg/h/sqrt(h)", {"deg/h/sqrt(h)", Dimension::rrw, kDegPerHour / sqrt_hour}},
    Entry{"deg/h^1.5", {"deg/h/sqrt(h)", Dimension::rrw, kDegPerHour / sqrt_hour}},
    Entry{"deg/s^1.5", {"deg/s^1.5", Dimension::rrw, degree}},
    Entry{"rad/s^2", {"rad/s^2", Dimension::ramp, 1.0}},
    Entry{"deg/h^2", {"deg/h^2", Dimension::ramp, kDegPerHour / hour}},
    Entry{"deg/s^2", {"deg/s^2", Dimension::ramp, degree}},
    // Accelerometers (docs/units.md, "Accelerometers"). A density in X/sqrt(Hz) is the
    // same dimension as X*sqrt(s) and, in SI, the same number: m/s^2/sqrt(Hz) is the
    // velocity random walk m/s/sqrt(s), m/s^3/sqrt(Hz) the acceleration random walk.
    Entry{"m/s", {"m/s", Dimension::velocity, 1.0}},
    Entry{"m/s^2", {"m/s^2", Dimension::acceleration, 1.0}},
    Entry{"m/s2", {"m/s^2", Dimension::acceleration, 1.0}},
    Entry{"m/s/s", {"m/s^2", Dimension::acceleration, 1.0}},
    Entry{"mps2", {"m/s^2", Dimension::acceleration, 1.0}},
    Entry{"g", {"g", Dimension::acceleration, standard_gravity}},
    Entry{"mg", {"mg", Dimension::acceleration, kMilliG}},
    Entry{"ug", {"ug", Dimension::acceleration, kMicroG}},
    Entry{"m/s/h", {"m/s/h", Dimension::acceleration, 1.0 / hour}},
    Entry{"m/s/sqrt(s)", {"m/s/sqrt(s)", Dimension::velocity_random_walk, 1.0}},
    Entry{"m/s^1.5", {"m/s/sqrt(s)", Dimension::velocity_random_walk, 1.0}},
    Entry{"m/s/sqrt(h)", {"m/s/sqrt(h)", Dimension::velocity_random_walk, 1.0 / sqrt_hour}},
    Entry{"m/s/sqrt(hr)", {"m/s/sqrt(h)", Dimension::velocity_random_walk, 1.0 / sqrt_hour}},
    Entry{"m/s^2/sqrt(Hz)", {"m/s^2/sqrt(Hz)", Dimension::velocity_random_walk, 1.0}},
    Entry{"ug/sqrt(Hz)", {"ug/sqrt(Hz)", Dimension::velocity_random_walk, kMicroG}},
    Entry{"mg/sqrt(Hz)", {"mg/sqrt(Hz)", Dimension::velocity_random_walk, kMilliG}},
    Entry{"m/s^2.5", {"m/s^2.5", Dimension::acceleration_random_walk, 1.0}},
    Entry{"m/s^2/sqrt(s)", {"m/s^2.5", Dimension::acceleration_random_walk, 1.0}},
    Entry{"m/s^3/sqrt(Hz)", {"m/s^3/sqrt(Hz)", Dimension::acceleration_random_walk, 1.0}},
    Entry{"m/s/h/sqrt(h)", {"m/s/h/sqrt(h)", Dimension::acceleration_random_walk, 1.0 / (hour * sqrt_hour)}},
    Entry{"ug/sqrt(s)", {"ug/sqrt(s)", Dimension::acceleration_random_walk, kMicroG}},
    Entry{"m/s^3", {"m/s^3", Dimension::acceleration_ramp, 1.0}},
    Entry{"m/s/h^2", {"m/s/h^2", Dimension::acceleration_ramp, 1.0 / (hour * hour)}},
};

std::string_view dimension_name(Dimension d) {
  switch (d) {
    case Dimension::dimensionless: return "dimensionless";
    case Dimension::time: return "time";
    case Dimension::angle: return "angle";
    case Dimension::rate: return "angular rate";
    case Dimension::arw: return "angle random walk";
    case Dimension::rrw: return "rate random walk";
    case Dimension::ramp: return "rate ramp";
    case Dimension::velocity: return "velocity";
    case Dimension::acceleration: return "acceleration";
    case Dimension::velocity_random_walk: return "velocity random walk";
    case Dimension::acceleration_random_walk: return "acceleration random walk";
    case Dimension::acceleration_ramp: return "acceleration ramp";
  }
  return "?";
}

std::string join(const std::vector<std::string_view>& items) {
  std::string out;
  for (auto s : items) out += (out.empty() ? "" : ", ") + std::string(s);
  return out;
}

const Unit* lookup(std::string_view symbol, const Dimension* dim) {
  for (const auto& e : kTable) {
    if (e.alias == symbol && (!dim || e.unit.dimension == *dim)) return &e.unit;
  }
  return nullptr;
}

}  // namespace

bool is_sensor_rate(Dimension dimension) {
  return dimension == Dimension::rate || dimension == Dimension::acceleration;
}

std::vector<std::string_view> symbols(Dimension dimension) {
  std::vector<std::string_view> out;
  for (const auto& e : kTable)
    if (e.unit.dimension == dimension &&
        std::find(out.begin(), out.end(), e.unit.symbol) == out.end())
      out.push_back(e.unit.symbol);
  return out;
}

const Unit& find_unit(std::string_view symbol) {
  if (const Unit* u = lookup(symbol, nullptr)) return *u;
  std::vector<std::string_view> all;
  for (auto d : {Dimension::dimensionless, Dimension::angle, Dimension::rate, Dimension::velocity,
                 Dimension::acceleration})
    for (auto s : symbols(d)) all.push_back(s);
  throw InputError("unknown unit; known: " + join(all), {.value = std::string(symbol)});
}

const Unit& find_unit(std::string_view symbol, Dimension required) {
  if (const Unit* u = lookup(symbol, &required)) return *u;
  throw InputError("not a unit of " + std::string(dimension_name(required)) +
                       "; expected one of: " + join(symbols(required)),
                   {.value = std::string(symbol)});
}

Dimension integrated(Dimension rate_like) {
  switch (rate_like) {
    case Dimension::rate: return Dimension::angle;
    case Dimension::acceleration: return Dimension::velocity;
    case Dimension::dimensionless: return Dimension::time;
    default: break;
  }
  GYRONOISE_EXPECTS(false && "integrated() takes a rate or dimensionless unit");
  return rate_like;
}

const Unit& si_unit(Dimension dimension) {
  for (const auto& e : kTable)
    if (e.unit.dimension == dimension && e.unit.to_si == 1.0) return e.unit;
  GYRONOISE_EXPECTS(false && "every dimension has an SI unit");
  return kTable.front().unit;
}

const Unit& rate_unit_of_angle(const Unit& angle) {
  if (angle.dimension == Dimension::time) return find_unit("1");
  if (angle.dimension == Dimension::velocity) return si_unit(Dimension::acceleration);
  GYRONOISE_EXPECTS(angle.dimension == Dimension::angle);
  const Dimension rate = Dimension::rate;
  if (const Unit* u = lookup(std::string(angle.symbol) + "/s", &rate)) return *u;
  return si_unit(Dimension::rate);
}

const Unit& angle_unit_of_rate(const Unit& rate) {
  if (rate.dimension == Dimension::dimensionless) return find_unit("s");
  if (rate.dimension == Dimension::acceleration) return si_unit(Dimension::velocity);
  GYRONOISE_EXPECTS(rate.dimension == Dimension::rate);
  const Dimension angle = Dimension::angle;
  if (const Unit* u = lookup(rate.symbol.substr(0, rate.symbol.find('/')), &angle)) return *u;
  return si_unit(Dimension::angle);
}

double convert(double value, const Unit& from, const Unit& to) {
  if (from.dimension != to.dimension)
    throw InputError("cannot convert " + std::string(from.symbol) + " (" +
                     std::string(dimension_name(from.dimension)) + ") to " + std::string(to.symbol) +
                     " (" + std::string(dimension_name(to.dimension)) + ")");
  return value * from.to_si / to.to_si;
}

}  // namespace gyronoise::units
