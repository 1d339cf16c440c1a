#pragma once
// Writers of a noise-coefficient fit (analysis::FitResult): a human table, JSON, and the
// noise YAML of Kalibr / OpenVINS / VINS-Mono (the gyroscope pair of one record, or the
// complete imu.yaml of a bag's six axes).
//
// Coefficients are held in SI (core/coefficients.hpp) and written in their sensor's
// conventional unit (gyro: Q arcsec, N deg/sqrt(h), B deg/h, K deg/h/sqrt(h), R deg/h^2;
// accelerometer: Q m/s, N m/s/sqrt(h), B mg, K m/s/h/sqrt(h), R m/s/h^2; FitReport::sensor)
// with the SI value beside. The writers refuse a non-finite number (a programmer error)
// rather than print "nan".
//
// JSON (nlohmann-json), pretty-printed:
//   { "source": "...", "input": "record"|"curve", "sensor": "gyro"|"accelerometer",
//     "estimator": "oadev",
//     "method": "ceres", "confidence": 0.95, "points": 14,
//     "n_phase_points": 60001 | null, "sample_interval_s": 0.01 | null,
//     "coefficients": {
//       "N": { "fitted": true, "value": 1.72, "unit": "deg/sqrt(h)",
//              "ci_low": 1.70, "ci_high": 1.74,            (null: no interval)
//              "resolved": true,     (false: the interval is the one-sided bound [0, ci_high])
//              "si_value": 5.0e-4, "si_unit": "rad/sqrt(s)",
//              "si_ci_low": ..., "si_ci_high": ..., "z_score": 230.1 },
//       "B": { "fitted": false }, ... one entry for each of Q, N, B, K, R },
//     "quality": { "chi2", "degrees_of_freedom", "chi2_per_dof", "chi2_expected",
//                  "p_value" (null with no degrees of freedom), "interval_inflation", "correlation_modelled",
//                  "reweight_iterations",
//                  "residuals": [ { "tau_s", "log_ratio", "edf", "alpha" }, ... ] },
//     "warnings": [ "...", ... ],            (analysis::message of each note)
//     "notes": [ { "code": "weakly_supported", "term": "K" | null, "message": "..." }, ... ] }
// log_ratio = ln(measured / model AVAR) per point; see analysis/fit.hpp for the rest.
//
// Kalibr YAML (kalibr_yaml): the two gyroscope fields of Kalibr's imu.yaml, which
// OpenVINS and VINS-Mono read too, with the conversion in its header comment:
//   gyroscope_noise_density = N, the angle random walk. White rate noise of two-sided
//     PSD N^2 has AVAR N^2 / tau, so N in rad/s/sqrt(Hz) is numerically N in rad/sqrt(s).
//   gyroscope_random_walk = K, the RATE random walk: rate PSD (K / 2 pi f)^2, AVAR
//     K^2 tau / 3, so K in rad/s^2/sqrt(Hz) is numerically K in rad/s^1.5.
// Those tools call K the "random walk"; the bias instability B is not theirs and is
// never written there. Both N and K must have been fitted (InputError otherwise).
// Those tools take the two numbers as measured, so a coefficient the record does not
// resolve (a weighted fit's term with z = a / se(a) < 2, the fit's "weakly supported"
// term, or a term at zero) is refused (InputError naming it, its value and z) unless
// UnresolvedKalibr::upper_bound asks for the upper end of its interval, which is then
// written with a comment saying it is a bound, not an estimate.
//
// Several axes (a bag's gx..az, format_axes_fit_json; the form of the allan and davar
// bag documents, docs/bags.md "Outputs"): { "source", "format", "topic", "stamps": {...},
//   "axes": [ { "axis": "gx", "topic", ...every key of one fit above... }, ... ],
//   "kalibr": { "<field>": { "axis", "value", "unit", "estimate_si", "upper_bound",
//                            "inflation", "candidates": [ { "axis", "value", "resolved",
//                            "ci_low", "ci_high" } ] } } | absent without --kalibr }
//
// The complete imu.yaml (kalibr_imu_yaml; docs/units.md, "Kalibr's imu.yaml"):
// accelerometer_noise_density, accelerometer_random_walk, gyroscope_noise_density,
// gyroscope_random_walk, rostopic, update_rate. The noise densities are N in SI (m/s^2/
// sqrt(Hz) = m/s/sqrt(s), rad/s/sqrt(Hz) = rad/sqrt(s)), the random walks K in SI
// (m/s^3/sqrt(Hz) = m/s^2.5, rad/s^2/sqrt(Hz) = rad/s^1.5). Those tools take one number
// per sensor for its three axes, so each field gets the LARGEST axis (the noisiest:
// a filter told too much noise stays consistent), named with every axis's value in the
// file's comment and in the JSON. The unresolved rule above holds for each of the four
// numbers: an axis whose coefficient is not resolved refuses the file unless it cannot
// be the largest (its upper bound is below a resolved axis's estimate), or
// --kalibr-allow-unresolved lets its upper bound compete (and be written, marked).
// An inflation factor F (off: 1) multiplies both random walks after the choice, as users
// of those tools commonly do for unmodelled effects; the comment names it and its value.
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "gyronoise/analysis/fit.hpp"
#include "gyronoise/io/bag_stamps.hpp"

namespace gyronoise::io {

/// What a fit report states besides the result.
struct FitReport {
  std::string source;           ///< record or curve file, "-" for standard input
  std::string input = "record"; ///< "record" (through the Allan engine) or "curve" (a file)
  analysis::Estimator estimator = analysis::Estimator::oadev;
  SensorKind sensor = SensorKind::gyro;  ///< whose units the coefficients are written in
  std::size_t points = 0;       ///< taus of the curve fitted
  long n_phase_points = 0;      ///< N of the record, 0 if unknown
  double sample_interval_s = 0; ///< tau0, s, 0 if unknown
  analysis::FitResult result;
  std::vector<double> taus_s;   ///< tau of each point (for the residuals), s
};

enum class FitOutputFormat { table, json };
std::string_view name(FitOutputFormat format);
/// "table" or "json"; throws InputError naming the value and the choices.
FitOutputFormat parse_fit_output_format(std::string_view text);

/// Text: a comment block about the run, one row per term (value, unit, interval, SI),
/// the fit quality and the warnings. Five significant digits.
std::string format_fit_table(const FitReport& report);
/// JSON as described in the file comment, full precision.
std::string format_fit_json(const FitReport& report);
std::string format_fit(const FitReport& report, FitOutputFormat format);

/// What the Kalibr YAML gets for a coefficient the record does not resolve.
enum class UnresolvedKalibr {
  refuse,       ///< InputError naming the coefficient (default)
  upper_bound,  ///< the upper end of its interval, with a comment saying so
};

/// The Kalibr / OpenVINS / VINS-Mono gyroscope YAML of one gyro record (see the file
/// comment). random_walk_inflation 1 (off) gives the file as it has always been; another
/// F multiplies gyroscope_random_walk and a comment names it.
std::string kalibr_yaml(const FitReport& report, UnresolvedKalibr unresolved = UnresolvedKalibr::refuse,
                        double random_walk_inflation = 1.0);

/// One axis of a bag (or any multi-axis record) fitted on its own.
struct AxisFit {
  std::string axis;   ///< "gx" .. "az"
  FitReport report;   ///< its sensor says gyro or accelerometer
};

/// What the complete imu.yaml needs besides the fits.
struct KalibrImuOptions {
  std::string rostopic;               ///< the Imu topic the axes came from
  double update_rate_hz = 0.0;        ///< > 0: the rate written; 0: 1 / the first axis's sample interval
  UnresolvedKalibr unresolved = UnresolvedKalibr::refuse;
  double random_walk_inflation = 1.0; ///< F >= 1 on both random walks; 1 = off
};
/// The smallest and largest inflation accepted: below 1 would tell a filter less noise
/// than measured; 1000 is far past the factor of about 10 users apply.
inline constexpr double kMinRandomWalkInflation = 1.0;
inline constexpr double kMaxRandomWalkInflation = 1000.0;

/// One field of the imu.yaml and how its number was chosen among the axes.
struct KalibrField {
  std::string field;          ///< e.g. "accelerometer_noise_density"
  SensorKind sensor = SensorKind::gyro;
  NoiseTerm term = NoiseTerm::N;
  std::string axis;           ///< the axis chosen (the largest)
  double estimate_si = 0.0;   ///< its estimate, or its upper bound when upper_bound
  bool upper_bound = false;   ///< the axis's coefficient is unresolved: its upper bound is written
  double inflation = 1.0;     ///< applied to the random walks only
  double written_si = 0.0;    ///< estimate_si * inflation: the number in the file
  std::vector<const AxisFit*> candidates;  ///< the axes of its sensor, in the given order
};

/// Chooses each of the four numbers among the axes (the rule in the file comment). A
/// sensor with no axis among `axes` gives no fields. Throws InputError naming the axis,
/// the coefficient and the field when a number is not fitted or not resolved (and not
/// allowed); InputError when the inflation is outside its range.
std::vector<KalibrField> kalibr_fields(std::span<const AxisFit> axes, const KalibrImuOptions& options);

/// The complete Kalibr / OpenVINS imu.yaml of these axes (see the file comment); the
/// fields of a sensor not among the axes are left out, and the comment says so.
std::string kalibr_imu_yaml(std::span<const AxisFit> axes, const KalibrImuOptions& options);

/// Where several axes came from: a bag, its storage format, topic and stamps.
struct AxesSource {
  std::string source;                ///< the bag's path
  std::string format;                ///< "ros1", "ros2-sqlite3", "mcap"
  std::string topic;
  std::optional<StampReport> stamps; ///< the same for every axis
};

/// The JSON of several axes' fits (see the file comment); `kalibr` adds the choice of
/// each imu.yaml field when given.
std::string format_axes_fit_json(std::span<const AxisFit> axes, const AxesSource& from,
                                 const std::vector<KalibrField>* kalibr = nullptr);
/// A preamble (bag, topic, stamps), then each axis's table under "# ==== axis gx (gyro)".
std::string format_axes_fit_table(std::span<const AxisFit> axes, const AxesSource& from);

}  // namespace gyronoise::io
