#pragma once
// Writers of a noise-coefficient fit (analysis::FitResult): a human table, JSON, and the
// gyroscope noise YAML of Kalibr / OpenVINS / VINS-Mono.
//
// Coefficients are held in SI (core/coefficients.hpp) and written in their conventional
// unit (Q arcsec, N deg/sqrt(h), B deg/h, K deg/h/sqrt(h), R deg/h^2) with the SI value
// beside. The writers refuse a non-finite number (a programmer error) rather than print
// "nan".
//
// JSON (nlohmann-json), pretty-printed:
//   { "source": "...", "input": "record"|"curve", "estimator": "oadev",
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
#include <string>
#include <string_view>
#include <vector>

#include "gyronoise/analysis/fit.hpp"

namespace gyronoise::io {

/// What a fit report states besides the result.
struct FitReport {
  std::string source;           ///< record or curve file, "-" for standard input
  std::string input = "record"; ///< "record" (through the Allan engine) or "curve" (a file)
  analysis::Estimator estimator = analysis::Estimator::oadev;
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

/// The Kalibr / OpenVINS / VINS-Mono gyroscope YAML (see the file comment).
std::string kalibr_yaml(const FitReport& report, UnresolvedKalibr unresolved = UnresolvedKalibr::refuse);

}  // namespace gyronoise::io
