#pragma once
// Units: SI inside (rad, s); conventional units at the edges. Every conversion of
// the project goes through this table, so a unit has exactly one definition.
//
// Conventional gyro units (IEEE Std 952, docs/theory.md s.1):
//   1 deg/sqrt(h)     = (pi/180) / 60     rad/sqrt(s)    (ARW, N)
//   1 deg/h           = (pi/180) / 3600   rad/s          (bias instability, B)
//   1 deg/h/sqrt(h)   = (pi/180) / 216000 rad/s^1.5      (rate random walk, K)
//   1 deg/h^2         = (pi/180) / 3600^2 rad/s^2        (rate ramp, R)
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

/// What a unit measures. Conversions are only allowed within one dimension.
enum class Dimension {
  dimensionless,  ///< e.g. fractional frequency (rate-like, "1")
  time,           ///< s (phase of fractional-frequency data)
  angle,          ///< rad
  rate,           ///< rad/s         also the bias instability B
  arw,            ///< rad/sqrt(s)   angle random walk N
  rrw,            ///< rad/s^1.5     rate random walk K
  ramp,           ///< rad/s^2       rate ramp R
};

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

/// The dimension a rate unit integrates to (rate -> angle, dimensionless -> time).
Dimension integrated(Dimension rate_like);

/// Canonical SI unit of each dimension.
const Unit& si_unit(Dimension dimension);

/// The rate unit an angle-like unit per second is: rad -> rad/s, deg -> deg/s, s -> 1
/// (phase of fractional frequency). Its SI factor is the angle unit's.
const Unit& rate_unit_of_angle(const Unit& angle);
/// The angle-like unit a rate-like unit integrates to: the symbol before '/' (deg/h ->
/// deg, urad/s -> urad), rad when there is none (mrad/s), s for 1.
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
