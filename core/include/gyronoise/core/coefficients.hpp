#pragma once
// The five IEEE Std 952 noise coefficients (plus first-order Gauss-Markov), in SI.
//
// The same five terms describe a gyroscope's rate and an accelerometer's acceleration
// (IEEE Std 1293 uses the gyro's model for accelerometers); only the units and the long
// names differ (docs/units.md, "Accelerometers"). Every per-term function takes the
// sensor kind first; the overloads without it are the gyroscope's.
#include <array>
#include <optional>
#include <string_view>

#include "gyronoise/core/units.hpp"

namespace gyronoise {

/// The five power-law terms of the gyro noise model, in order of ADEV slope.
enum class NoiseTerm { Q, N, B, K, R };
inline constexpr std::array kAllTerms{NoiseTerm::Q, NoiseTerm::N, NoiseTerm::B, NoiseTerm::K,
                                      NoiseTerm::R};

/// What the record measured: a gyroscope's angular rate or an accelerometer's specific force.
enum class SensorKind { gyro, accelerometer };
std::string_view name(SensorKind kind);  ///< "gyro", "accelerometer"
/// The sensor whose rate samples have this dimension (rate: gyro, acceleration:
/// accelerometer); none for any other (dimensionless data has no noise coefficients).
std::optional<SensorKind> sensor_kind(units::Dimension rate_dimension);
/// The dimension of the sensor's samples: rate (rad/s) or acceleration (m/s^2).
units::Dimension rate_dimension(SensorKind kind);

/// "Q", "N", ... and the long names ("quantization", "angle random walk", ...; for an
/// accelerometer "velocity quantization", "velocity random walk", "bias instability",
/// "acceleration random walk", "acceleration ramp").
std::string_view symbol(NoiseTerm term);
std::string_view long_name(NoiseTerm term);
std::string_view long_name(SensorKind kind, NoiseTerm term);
/// Parses "Q".."R" (case-insensitive); throws InputError otherwise.
NoiseTerm parse_noise_term(std::string_view text);

/// Per term: the SI unit symbol, the conventional unit, and its dimension.
/// gyro:          rad, rad/sqrt(s), rad/s, rad/s^1.5, rad/s^2
///                conventional arcsec, deg/sqrt(h), deg/h, deg/h/sqrt(h), deg/h^2
/// accelerometer: m/s, m/s/sqrt(s), m/s^2, m/s^2.5, m/s^3
///                conventional m/s, m/s/sqrt(h), mg, m/s/h/sqrt(h), m/s/h^2
std::string_view si_unit_symbol(SensorKind kind, NoiseTerm term);
std::string_view conventional_unit_symbol(SensorKind kind, NoiseTerm term);
units::Dimension dimension(SensorKind kind, NoiseTerm term);
double to_conventional(SensorKind kind, NoiseTerm term, double value_si);
double from_conventional(SensorKind kind, NoiseTerm term, double conventional_value);
// The gyroscope's (SensorKind::gyro).
std::string_view si_unit_symbol(NoiseTerm term);
std::string_view conventional_unit_symbol(NoiseTerm term);
units::Dimension dimension(NoiseTerm term);
double to_conventional(NoiseTerm term, double value_si);
double from_conventional(NoiseTerm term, double conventional_value);

/// Noise coefficients in SI. A zero coefficient means the term is absent. The units are
/// a gyroscope's; an accelerometer's are m/s, m/s/sqrt(s), m/s^2, m/s^2.5, m/s^3.
struct NoiseCoefficients {
  double Q = 0.0;  ///< quantization, rad
  double N = 0.0;  ///< angle random walk, rad/sqrt(s)
  double B = 0.0;  ///< bias instability, rad/s
  double K = 0.0;  ///< rate random walk, rad/s^1.5
  double R = 0.0;  ///< rate ramp, rad/s^2

  double operator[](NoiseTerm t) const;
  double& operator[](NoiseTerm t);
  bool operator==(const NoiseCoefficients&) const = default;
};

/// First-order Gauss-Markov (exponentially correlated) rate noise.
struct GaussMarkov {
  double sigma = 0.0;             ///< stationary standard deviation q, rad/s
  double correlation_time = 0.0;  ///< T, s (> 0 when sigma > 0)
  bool operator==(const GaussMarkov&) const = default;
};

}  // namespace gyronoise
