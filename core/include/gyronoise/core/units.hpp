#pragma once
// Units: SI inside (rad, s); conventional units at the edges. Every conversion of
// the project goes through this table, so a unit has exactly one definition.
//
// Conventional gyro units (IEEE Std 952, docs/theory.md s.1):
//   1 deg/sqrt(h)     = (pi/180) / 60     rad/sqrt(s)    (ARW, N)
//   1 deg/h           = (pi/180) / 3600   rad/s          (bias instability, B)
//   1 deg/h/sqrt(h)   = (pi/180) / 216000 rad/s^1.5      (rate random walk, K)
//   1 deg/h^2         = (pi/180) / 3600^2 rad/s^2        (rate ramp, R)
//
// Accelerometer units (docs/units.md, "Accelerometers"; standard gravity g = 9.80665 m/s^2,
// the CGPM's conventional value, not the local gravity):
//   1 m/s/sqrt(h)     = 1 / 60             m/s/sqrt(s)    (velocity random walk, N)
//   1 ug/sqrt(Hz)     = 1e-6 g             m/s/sqrt(s)
//   1 m/s^2/sqrt(Hz)  = 1                  m/s/sqrt(s)    (the same dimension: a white
//                       acceleration density's root, (m/s^2) * sqrt(s) = m/s/sqrt(s))
//   1 mg              = 1e-3 g             m/s^2          (bias instability, B)
//   1 m/s/h/sqrt(h)   = 1 / 216000         m/s^2.5        (acceleration random walk, K)
//   1 m/s^3/sqrt(Hz)  = 1                  m/s^2.5        (the same dimension)
//   1 m/s/h^2         = 1 / 3600^2         m/s^3          (acceleration ramp, R)
#include <numbers>
#include <string>
#include <string_view>
#include <vector>

namespace gyronoise::units {

inline constexpr double pi = std::numbers::pi;
inline constexpr double degree = pi / 180.0;          ///< rad
inline constexpr double arcsec = degree / 3600.0;     ///< rad
inline constexpr double microradian = 1e-6;           ///< rad
inline constexpr double hour = 3600.0;                ///< s
inline constexpr double sqrt_hour = 60.0;             ///< sqrt(s)
/// Standard gravity, m/s^2 (3rd CGPM 1901): the g of mg and ug, not the local gravity.
inline constexpr double standard_gravity = 9.80665;

/// What a unit measures. Conversions are only allowed within one dimension.
enum class Dimension {
  dimensionless,  ///< e.g. fractional frequency (rate-like, "1")
  time,           ///< s (phase of fractional-frequency data)
  angle,          ///< rad
  rate,           ///< rad/s         also the bias instability B
  arw,            ///< rad/sqrt(s)   angle random walk N
  rrw,            ///< rad/s^1.5     rate random walk K
  ramp,           ///< rad/s^2       rate ramp R
  // The accelerometer's: a record of acceleration integrates to velocity as a gyro's
  // rate does to angle, and its coefficients have these dimensions (docs/units.md).
  velocity,                  ///< m/s       what acceleration integrates to (Q)
  acceleration,              ///< m/s^2     rate-like; also the bias instability B
  velocity_random_walk,      ///< m/s/sqrt(s)  N
  acceleration_random_walk,  ///< m/s^2.5   K
  acceleration_ramp,         ///< m/s^3     R
};

/// The dimensions a record's rate samples may have: an angular rate or an acceleration.
/// (Dimensionless fractional frequency is rate-like, too, but has no noise coefficients.)
bool is_sensor_rate(Dimension dimension);

/// One unit: its canonical symbol and the factor that turns a value in it into SI.
struct Unit {
  std::string_view symbol;
  Dimension dimension;
  double to_si;  ///< value_si = value * to_si
};

/// Finds a unit by symbol (aliases accepted, e.g. "deg/hr", "dps", "rad/s^1.5").
/// Throws InputError naming the symbol and the known units if it is unknown.
const Unit& find_unit(std::string_view symbol);

/// As find_unit, but also requires the given dimension (error names both).
const Unit& find_unit(std::string_view symbol, Dimension required);

/// All canonical symbols of a dimension, for --help texts and error messages.
std::vector<std::string_view> symbols(Dimension dimension);

/// The dimension a rate unit integrates to (rate -> angle, acceleration -> velocity,
/// dimensionless -> time).
Dimension integrated(Dimension rate_like);

/// Canonical SI unit of each dimension.
const Unit& si_unit(Dimension dimension);

/// The rate unit an angle-like unit per second is: rad -> rad/s, deg -> deg/s, s -> 1
/// (phase of fractional frequency), m/s -> m/s^2. Its SI factor is the angle unit's.
const Unit& rate_unit_of_angle(const Unit& angle);
/// The angle-like unit a rate-like unit integrates to: the symbol before '/' (deg/h ->
/// deg, urad/s -> urad), rad when there is none (mrad/s), s for 1; m/s for every
/// acceleration unit (mg, ug and g have no velocity unit of their own: their integral
/// is given in SI).
const Unit& angle_unit_of_rate(const Unit& rate);

inline double to_si(double value, const Unit& unit) { return value * unit.to_si; }
inline double from_si(double value_si, const Unit& unit) { return value_si / unit.to_si; }
/// Converts between two units of the same dimension (checked).
double convert(double value, const Unit& from, const Unit& to);

// Named conversions for the five coefficients in their conventional units.
inline double arw_from_deg_per_sqrt_h(double v) { return v * degree / sqrt_hour; }
inline double arw_to_deg_per_sqrt_h(double si) { return si / (degree / sqrt_hour); }
inline double bias_from_deg_per_h(double v) { return v * degree / hour; }
inline double bias_to_deg_per_h(double si) { return si / (degree / hour); }
inline double rrw_from_deg_per_h_sqrt_h(double v) { return v * degree / (hour * sqrt_hour); }
inline double rrw_to_deg_per_h_sqrt_h(double si) { return si / (degree / (hour * sqrt_hour)); }
inline double ramp_from_deg_per_h2(double v) { return v * degree / (hour * hour); }
inline double ramp_to_deg_per_h2(double si) { return si / (degree / (hour * hour)); }
inline double angle_from_arcsec(double v) { return v * arcsec; }
inline double angle_to_arcsec(double si) { return si / arcsec; }

}  // namespace gyronoise::units
