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
  for (auto d : {Dimension::dimensionless, Dimension::angle, Dimension::rate})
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
  GYRONOISE_EXPECTS(angle.dimension == Dimension::angle);
  const Dimension rate = Dimension::rate;
  if (const Unit* u = lookup(std::string(angle.symbol) + "/s", &rate)) return *u;
  return si_unit(Dimension::rate);
}

const Unit& angle_unit_of_rate(const Unit& rate) {
  if (rate.dimension == Dimension::dimensionless) return find_unit("s");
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
