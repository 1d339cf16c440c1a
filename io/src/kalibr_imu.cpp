// The complete Kalibr / OpenVINS imu.yaml of several axes: which axis gives each of the
// four numbers, the unresolved rule for each, the random-walk inflation, and the file
// with its comment (io/fit_output.hpp; the conversion: docs/units.md, "Kalibr's imu.yaml").
#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "gyronoise/core/coefficients.hpp"
#include "gyronoise/core/error.hpp"
#include "gyronoise/core/text.hpp"
#include "gyronoise/io/fit_output.hpp"
#include "kalibr_common.hpp"

namespace gyronoise::io {
namespace {

struct FieldSpec {
  const char* field;
  SensorKind sensor;
  NoiseTerm term;
};
// The file's order: Kalibr's own imu.yaml lists the accelerometer first.
constexpr FieldSpec kFields[] = {
    {"accelerometer_noise_density", SensorKind::accelerometer, NoiseTerm::N},
    {"accelerometer_random_walk", SensorKind::accelerometer, NoiseTerm::K},
    {"gyroscope_noise_density", SensorKind::gyro, NoiseTerm::N},
    {"gyroscope_random_walk", SensorKind::gyro, NoiseTerm::K},
};

bool is_random_walk(NoiseTerm t) { return t == NoiseTerm::K; }

/// A coefficient in its sensor's conventional unit, for messages: "1.2345 m/s/sqrt(h)".
std::string conventional(SensorKind kind, NoiseTerm t, double si) {
  return text::number(to_conventional(kind, t, si), 5) + " " + std::string(conventional_unit_symbol(kind, t));
}

/// The unit Kalibr reads the field in (docs/units.md): numerically the SI coefficient.
std::string kalibr_unit(SensorKind kind, NoiseTerm t) {
  if (kind == SensorKind::accelerometer) return t == NoiseTerm::N ? "m/s^2/sqrt(Hz)" : "m/s^3/sqrt(Hz)";
  return t == NoiseTerm::N ? "rad/s/sqrt(Hz)" : "rad/s^2/sqrt(Hz)";
}

std::string term_text(SensorKind kind, NoiseTerm t) {
  return std::string(symbol(t)) + " (" + std::string(long_name(kind, t)) + ")";
}

[[noreturn]] void refuse_unfitted(const AxisFit& a, const FieldSpec& f) {
  throw InputError("Kalibr's " + std::string(f.field) + " needs " + term_text(f.sensor, f.term) +
                       " of every " + std::string(name(f.sensor)) + " axis, but axis " + a.axis +
                       " did not fit it; fit it explicitly, e.g. --terms N,B,K",
                   {.source = a.report.source,
                    .key = a.axis + " " + std::string(symbol(f.term)) + " (" + f.field + ")",
                    .value = "not fitted"});
}

[[noreturn]] void refuse_unresolved(const AxisFit& a, const FieldSpec& f, const std::optional<double>& largest_resolved) {
  const analysis::TermEstimate& e = a.report.result[f.term];
  const std::string bound = conventional(f.sensor, f.term, e.ci_high);
  const std::string confidence = text::number(100.0 * a.report.result.confidence, 5);
  throw InputError(
      "axis " + a.axis + " does not resolve " + term_text(f.sensor, f.term) + ": z = " + text::number(e.z_score, 5) +
          (e.value > 0.0 ? " < 2, one standard error is over 25 % of it" : ", it came out at zero") + ", and " +
          (largest_resolved ? "its upper bound (" + bound + ") is above the largest resolved axis (" +
                                  conventional(f.sensor, f.term, *largest_resolved) + "), so the largest axis is not known"
                            : std::string("no axis resolves it")) +
          "; the tools that read " + f.field + " take it as measured, so nothing was written. "
          "--kalibr-allow-unresolved lets its " + confidence + " % upper bound (" + bound +
          ") compete instead, marked as a bound",
      {.source = a.report.source,
       .key = a.axis + " " + std::string(symbol(f.term)) + " (" + f.field + ")",
       .value = conventional(f.sensor, f.term, e.value)});
}

/// The rule of io/fit_output.hpp for one field: the largest axis; an unresolved axis
/// competes with its upper bound when allowed, is ignored when its bound cannot be the
/// largest, and refuses the file otherwise.
KalibrField choose(std::span<const AxisFit> axes, const FieldSpec& f, const KalibrImuOptions& options) {
  KalibrField out{.field = f.field, .sensor = f.sensor, .term = f.term};
  for (const AxisFit& a : axes)
    if (a.report.sensor == f.sensor) out.candidates.push_back(&a);
  std::optional<double> largest_resolved;
  for (const AxisFit* a : out.candidates) {
    const analysis::TermEstimate& e = a->report.result[f.term];
    if (!e.fitted) refuse_unfitted(*a, f);
    if (e.resolved) largest_resolved = std::max(largest_resolved.value_or(e.value), e.value);
  }
  bool chosen = false;
  for (const AxisFit* a : out.candidates) {
    const analysis::TermEstimate& e = a->report.result[f.term];
    double value = e.value;
    if (!e.resolved) {
      if (largest_resolved && e.ci_high <= *largest_resolved) continue;  // cannot be the largest
      if (options.unresolved == UnresolvedKalibr::refuse) refuse_unresolved(*a, f, largest_resolved);
      value = e.ci_high;
    }
    if (!chosen || value > out.estimate_si) {
      chosen = true;
      out.axis = a->axis;
      out.estimate_si = value;
      out.upper_bound = !e.resolved;
    }
  }
  GYRONOISE_EXPECTS(chosen);
  out.inflation = is_random_walk(f.term) ? options.random_walk_inflation : 1.0;
  out.written_si = out.inflation * out.estimate_si;
  if (!std::isfinite(out.written_si)) throw std::logic_error("kalibr imu yaml: non-finite " + out.field);
  return out;
}

/// "accelerometer_noise_density = N of ay, the largest of ax 1.2e-3, ay 1.5e-3, az 1.3e-3 m/s^2/sqrt(Hz)"
std::string choice_comment(const KalibrField& f) {
  std::string axes;
  for (const AxisFit* a : f.candidates) {
    const analysis::TermEstimate& e = a->report.result[f.term];
    axes += (axes.empty() ? "" : ", ") + a->axis + " " + text::number(e.value, 5) +
            (e.resolved ? "" : " (unresolved, bound " + text::number(e.ci_high, 5) + ")");
  }
  return f.field + " = " + std::string(symbol(f.term)) + " of " + f.axis + (f.upper_bound ? " (its upper bound)" : "") +
         ", the largest of " + axes + " " + kalibr_unit(f.sensor, f.term);
}

std::string bound_comment(const KalibrField& f) {
  const AxisFit* a = *std::find_if(f.candidates.begin(), f.candidates.end(),
                                   [&](const AxisFit* c) { return c->axis == f.axis; });
  const analysis::TermEstimate& e = a->report.result[f.term];
  return f.field + " is NOT an estimate: " + std::string(symbol(f.term)) + " of " + f.axis +
         " is not resolved (z = " + text::number(e.z_score, 5) + " < 2; estimate " +
         conventional(f.sensor, f.term, e.value) + "), and this is its " +
         text::number(100.0 * a->report.result.confidence, 5) + " % one-sided upper bound (" +
         conventional(f.sensor, f.term, e.ci_high) + "), written because --kalibr-allow-unresolved was given.";
}

double update_rate(std::span<const AxisFit> axes, const KalibrImuOptions& options) {
  if (options.update_rate_hz > 0.0) return options.update_rate_hz;
  GYRONOISE_EXPECTS(!axes.empty() && axes.front().report.sample_interval_s > 0.0);
  return 1.0 / axes.front().report.sample_interval_s;
}

void add_header_comments(YAML::Emitter& y, std::span<const AxisFit> axes, const KalibrImuOptions& options) {
  const FitReport& first = axes.front().report;
  y << YAML::Comment("IMU noise for Kalibr / OpenVINS (imu.yaml), from gyronoise fit (method " +
                     std::string(analysis::name(first.result.method)) + ") of " + first.source +
                     (options.rostopic.empty() ? std::string() : ", topic " + options.rostopic) + ", each axis fitted on its own.");
  y << YAML::Newline
    << YAML::Comment("*_noise_density = N, the white noise of the samples: a white PSD N^2 has AVAR N^2/tau, so N in "
                     "unit/sqrt(Hz) is numerically N in SI (rad/sqrt(s) for the gyroscope, m/s/sqrt(s) for the "
                     "accelerometer).");
  y << YAML::Newline
    << YAML::Comment("*_random_walk = K, the random walk of the bias (rate or acceleration random walk): PSD (K/2 pi f)^2, "
                     "AVAR K^2 tau/3, so K in unit/s/sqrt(Hz) is numerically K in SI (rad/s^1.5, m/s^2.5).");
  y << YAML::Newline
    << YAML::Comment("These tools take one number per sensor for its three axes: each is the largest axis (a filter told too "
                     "much noise stays consistent); every axis with its interval is in the fit's JSON.");
}

}  // namespace

void check_random_walk_inflation(double factor) {
  if (!(factor >= kMinRandomWalkInflation && factor <= kMaxRandomWalkInflation))
    throw InputError("must be in [" + text::number(kMinRandomWalkInflation) + ", " + text::number(kMaxRandomWalkInflation) +
                         "]: below 1 would tell the filter less noise than measured",
                     {.key = "--random-walk-inflation", .value = text::number(factor)});
}

std::string inflation_comment(double factor, const std::string& measured) {
  return "The random walks are INFLATED: multiplied by --random-walk-inflation " + text::number(factor) +
         " (the margin those tools' users add for what a static record does not show: temperature, vibration); "
         "measured: " + measured + ".";
}

std::vector<KalibrField> kalibr_fields(std::span<const AxisFit> axes, const KalibrImuOptions& options) {
  check_random_walk_inflation(options.random_walk_inflation);
  std::vector<KalibrField> out;
  for (const FieldSpec& f : kFields) {
    const bool present = std::any_of(axes.begin(), axes.end(), [&](const AxisFit& a) { return a.report.sensor == f.sensor; });
    if (present) out.push_back(choose(axes, f, options));
  }
  return out;
}

std::string kalibr_imu_yaml(std::span<const AxisFit> axes, const KalibrImuOptions& options) {
  GYRONOISE_EXPECTS(!axes.empty());
  const std::vector<KalibrField> fields = kalibr_fields(axes, options);
  YAML::Emitter y;
  y.SetDoublePrecision(10);
  add_header_comments(y, axes, options);
  for (const KalibrField& f : fields) y << YAML::Newline << YAML::Comment(choice_comment(f));
  for (const KalibrField& f : fields)
    if (f.upper_bound) y << YAML::Newline << YAML::Comment(bound_comment(f));
  for (SensorKind kind : {SensorKind::accelerometer, SensorKind::gyro})
    if (std::none_of(fields.begin(), fields.end(), [&](const KalibrField& f) { return f.sensor == kind; })) {
      const std::string prefix = kind == SensorKind::accelerometer ? "accelerometer" : "gyroscope";
      y << YAML::Newline
        << YAML::Comment("No " + std::string(name(kind)) + " axis was fitted, so " + prefix + "_noise_density and " + prefix +
                         "_random_walk are not written (--axis all gives every field).");
    }
  if (options.random_walk_inflation != 1.0) {
    std::string measured;
    for (const KalibrField& f : fields)
      if (is_random_walk(f.term))
        measured += (measured.empty() ? "" : ", ") + f.field + " = " + text::number(f.estimate_si, 10) + " " +
                    kalibr_unit(f.sensor, f.term);
    y << YAML::Newline << YAML::Comment(inflation_comment(options.random_walk_inflation, measured));
  }
  y << YAML::Newline
    << YAML::Comment("B (bias instability) is not one of these tools' parameters and is not written; update_rate is the "
                     "IMU's message rate, Hz (a bag's: 1 / the median step of its stamps).");
  y << YAML::Newline << YAML::BeginMap;
  for (const KalibrField& f : fields) y << YAML::Key << f.field << YAML::Value << f.written_si;
  if (!options.rostopic.empty()) y << YAML::Key << "rostopic" << YAML::Value << options.rostopic;
  y << YAML::Key << "update_rate" << YAML::Value << update_rate(axes, options);
  y << YAML::EndMap;
  if (!y.good()) throw std::logic_error("kalibr imu yaml: " + y.GetLastError());
  return std::string(y.c_str()) + "\n";
}

}  // namespace gyronoise::io
