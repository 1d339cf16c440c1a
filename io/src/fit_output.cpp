// Writers of a fit result: table, JSON, Kalibr YAML (see fit_output.hpp).
#include "gyronoise/io/fit_output.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>
#include <utility>

#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include "gyronoise/analysis/estimators.hpp"
#include "gyronoise/core/coefficients.hpp"
#include "gyronoise/core/error.hpp"
#include "gyronoise/core/text.hpp"
#include "bag_stamps_json.hpp"
#include "kalibr_common.hpp"

namespace gyronoise::io {
namespace {

double finite(double v, const char* what) {
  if (!std::isfinite(v)) throw std::logic_error(std::string("fit output: non-finite ") + what);
  return v;
}

std::string pad(std::string s, std::size_t width) {
  if (s.size() < width) s.append(width - s.size(), ' ');
  return s;
}

nlohmann::ordered_json term_json(SensorKind kind, const analysis::TermEstimate& e) {
  nlohmann::ordered_json j;
  j["fitted"] = e.fitted;
  if (!e.fitted) return j;
  const NoiseTerm t = e.term;
  j["value"] = finite(to_conventional(kind, t, e.value), "value");
  j["unit"] = std::string(conventional_unit_symbol(kind, t));
  if (e.has_interval) {
    j["ci_low"] = finite(to_conventional(kind, t, e.ci_low), "ci_low");
    j["ci_high"] = finite(to_conventional(kind, t, e.ci_high), "ci_high");
  } else {
    j["ci_low"] = nullptr;
    j["ci_high"] = nullptr;
  }
  // false: not resolved by the record; the interval is then the one-sided upper bound
  // [0, ci_high] (analysis/fit.hpp, TermEstimate::resolved)
  j["resolved"] = e.resolved;
  j["si_value"] = finite(e.value, "value");
  j["si_unit"] = std::string(si_unit_symbol(kind, t));
  if (e.has_interval) {
    j["si_ci_low"] = finite(e.ci_low, "ci_low");
    j["si_ci_high"] = finite(e.ci_high, "ci_high");
    j["z_score"] = finite(e.z_score, "z_score");
  } else {
    j["si_ci_low"] = nullptr;
    j["si_ci_high"] = nullptr;
  }
  return j;
}

nlohmann::ordered_json quality_json(const FitReport& report) {
  const analysis::FitResult& r = report.result;
  nlohmann::ordered_json q;
  q["chi2"] = finite(r.chi2, "chi2");
  q["degrees_of_freedom"] = r.degrees_of_freedom;
  q["chi2_per_dof"] = finite(r.chi2_per_dof, "chi2_per_dof");
  q["chi2_expected"] = finite(r.chi2_expected, "chi2_expected");
  // No degrees of freedom, no test: null rather than a p-value of 1 that means nothing.
  if (r.degrees_of_freedom > 0)
    q["p_value"] = finite(r.p_value, "p_value");
  else
    q["p_value"] = nullptr;
  q["interval_inflation"] = finite(r.interval_inflation, "interval_inflation");
  q["correlation_modelled"] = r.correlation_modelled;
  q["reweight_iterations"] = r.reweight_iterations;
  nlohmann::ordered_json residuals = nlohmann::ordered_json::array();
  for (std::size_t j = 0; j < r.residuals.size(); ++j) {
    nlohmann::ordered_json p;
    if (j < report.taus_s.size()) p["tau_s"] = finite(report.taus_s[j], "tau");
    p["log_ratio"] = finite(r.residuals[j], "residual");
    if (j < r.edf.size()) p["edf"] = finite(r.edf[j], "edf");
    if (j < r.alpha.size()) p["alpha"] = r.alpha[j];
    residuals.push_back(std::move(p));
  }
  q["residuals"] = std::move(residuals);
  return q;
}

}  // namespace

std::string_view name(FitOutputFormat format) { return format == FitOutputFormat::json ? "json" : "table"; }

FitOutputFormat parse_fit_output_format(std::string_view text) {
  if (text == "table") return FitOutputFormat::table;
  if (text == "json") return FitOutputFormat::json;
  throw InputError("unknown output format; choose table or json", {.key = "output", .value = std::string(text)});
}

namespace {

/// One fit's JSON object; `j` may already hold keys that come first (an axis's name).
void add_fit_json(nlohmann::ordered_json& j, const FitReport& report) {
  const analysis::FitResult& r = report.result;
  j["source"] = report.source;
  j["input"] = report.input;
  j["sensor"] = std::string(name(report.sensor));
  j["estimator"] = std::string(analysis::name(report.estimator));
  j["method"] = std::string(analysis::name(r.method));
  j["confidence"] = finite(r.confidence, "confidence");
  j["points"] = report.points;
  if (report.n_phase_points > 0) j["n_phase_points"] = report.n_phase_points;
  else j["n_phase_points"] = nullptr;
  if (report.sample_interval_s > 0.0) j["sample_interval_s"] = report.sample_interval_s;
  else j["sample_interval_s"] = nullptr;
  nlohmann::ordered_json coefficients;
  for (auto t : kAllTerms) coefficients[std::string(symbol(t))] = term_json(report.sensor, r[t]);
  j["coefficients"] = std::move(coefficients);
  j["quality"] = quality_json(report);
  nlohmann::ordered_json warnings = nlohmann::ordered_json::array();
  nlohmann::ordered_json notes = nlohmann::ordered_json::array();
  for (const auto& n : r.notes) {
    warnings.push_back(analysis::message(n));
    nlohmann::ordered_json note;
    note["code"] = std::string(analysis::name(n.code));
    if (n.term) note["term"] = std::string(symbol(*n.term));
    else note["term"] = nullptr;
    note["message"] = analysis::message(n);
    notes.push_back(std::move(note));
  }
  j["warnings"] = std::move(warnings);
  j["notes"] = std::move(notes);
}

nlohmann::ordered_json kalibr_field_json(const KalibrField& f) {
  nlohmann::ordered_json j;
  j["axis"] = f.axis;
  j["value"] = finite(f.written_si, "kalibr value");
  j["unit"] = std::string(si_unit_symbol(f.sensor, f.term));
  j["term"] = std::string(symbol(f.term));
  j["estimate_si"] = finite(f.estimate_si, "kalibr estimate");
  j["upper_bound"] = f.upper_bound;
  j["inflation"] = finite(f.inflation, "inflation");
  nlohmann::ordered_json candidates = nlohmann::ordered_json::array();
  for (const AxisFit* a : f.candidates) {
    const analysis::TermEstimate& e = a->report.result[f.term];
    nlohmann::ordered_json c;
    c["axis"] = a->axis;
    c["fitted"] = e.fitted;
    if (e.fitted) {
      c["value"] = finite(e.value, "value");
      c["resolved"] = e.resolved;
      if (e.has_interval) {
        c["ci_low"] = finite(e.ci_low, "ci_low");
        c["ci_high"] = finite(e.ci_high, "ci_high");
      } else {
        c["ci_low"] = nullptr;
        c["ci_high"] = nullptr;
      }
    }
    candidates.push_back(std::move(c));
  }
  j["candidates"] = std::move(candidates);
  return j;
}

}  // namespace

std::string format_fit_json(const FitReport& report) {
  nlohmann::ordered_json j;
  add_fit_json(j, report);
  return j.dump(2) + "\n";
}

std::string format_axes_fit_json(std::span<const AxisFit> axes, const AxesSource& from,
                                 const std::vector<KalibrField>* kalibr) {
  nlohmann::ordered_json j;
  j["source"] = from.source;
  j["format"] = from.format;
  j["topic"] = from.topic;
  if (from.stamps) j["stamps"] = detail::stamps_json(*from.stamps);
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  for (const AxisFit& a : axes) {
    nlohmann::ordered_json one;
    one["axis"] = a.axis;
    one["topic"] = from.topic;
    add_fit_json(one, a.report);
    list.push_back(std::move(one));
  }
  j["axes"] = std::move(list);
  if (kalibr) {
    nlohmann::ordered_json fields;
    for (const KalibrField& f : *kalibr) fields[f.field] = kalibr_field_json(f);
    j["kalibr"] = std::move(fields);
  }
  return j.dump(2) + "\n";
}

std::string format_fit_table(const FitReport& report) {
  const analysis::FitResult& r = report.result;
  std::ostringstream out;
  out << "# gyronoise fit: " << report.source << " (" << report.input << ", "
      << (report.sensor == SensorKind::accelerometer ? "accelerometer, " : "") << analysis::name(report.estimator) << ", " << report.points << " taus)\n"
      << "# method " << analysis::name(r.method) << "; intervals at " << text::number(100.0 * r.confidence, 5)
      << " %\n";
  out << pad("term", 6) << pad("value", 13) << pad("unit", 15) << pad("ci_low", 13) << pad("ci_high", 13)
      << pad("si_value", 13) << "si_unit\n";
  for (auto t : kAllTerms) {
    const analysis::TermEstimate& e = r[t];
    out << pad(std::string(symbol(t)), 6);
    if (!e.fitted) {
      out << "not fitted\n";
      continue;
    }
    const SensorKind k = report.sensor;
    out << pad(text::number(finite(to_conventional(k, t, e.value), "value"), 5), 13)
        << pad(std::string(conventional_unit_symbol(k, t)), 15)
        << pad(e.has_interval ? text::number(to_conventional(k, t, e.ci_low), 5) : "-", 13)
        << pad(e.has_interval ? text::number(to_conventional(k, t, e.ci_high), 5) : "-", 13)
        << pad(text::number(e.value, 5), 13) << si_unit_symbol(k, t) << "\n";
  }
  out << "# fit quality: chi2 = " << text::number(r.chi2, 5) << " with " << r.degrees_of_freedom
      << " degrees of freedom (chi2/dof = " << text::number(r.chi2_per_dof, 5) << "; expected chi2 "
      << text::number(r.chi2_expected, 5) << (r.correlation_modelled ? " with the taus' correlation" : "")
      << "), p = "
      << (r.degrees_of_freedom > 0 ? text::number(r.p_value, 5) : "none (no degrees of freedom left to test the fit)") << "\n";
  if (r.interval_inflation != 1.0)
    out << "# intervals widened by " << text::number(r.interval_inflation, 5) << " (model misfit)\n";
  for (const auto& n : r.notes) out << "# warning: " << analysis::message(n) << "\n";
  return out.str();
}

std::string format_axes_fit_table(std::span<const AxisFit> axes, const AxesSource& from) {
  std::string out = "# gyronoise fit: " + from.source + " (" + from.format + " bag), topic " + from.topic + "\n";
  if (from.stamps) out += "# stamps: " + from.stamps->summary() + "\n";
  for (const AxisFit& a : axes)
    out += "\n# ==== axis " + a.axis + " (" + std::string(name(a.report.sensor)) + ")\n" + format_fit_table(a.report);
  return out;
}

std::string format_fit(const FitReport& report, FitOutputFormat format) {
  return format == FitOutputFormat::json ? format_fit_json(report) : format_fit_table(report);
}

namespace {

/// The fit's own signal that a coefficient is not resolved by the record
/// (analysis::TermEstimate::resolved: an automatic term kept with z < 2, whose interval
/// is a one-sided upper bound). Methods without intervals give no such signal.
/// The one place that decides it for the Kalibr export.
bool resolved(const analysis::TermEstimate& e) { return e.resolved; }

/// The value a Kalibr field gets: the estimate when resolved; otherwise the upper end of
/// its interval when asked (a filter told too much noise stays consistent, one told too
/// little trusts a wrong bias model), else InputError naming the coefficient.
double kalibr_value(const FitReport& report, NoiseTerm t, const char* field, UnresolvedKalibr unresolved) {
  const analysis::TermEstimate& e = report.result[t];
  if (!e.fitted)
    throw InputError(std::string("Kalibr needs both N (gyroscope_noise_density) and K "
                                 "(gyroscope_random_walk), but ") +
                         std::string(symbol(t)) + " (" + std::string(long_name(t)) +
                         ") was not fitted; fit it explicitly, e.g. --terms N,K",
                     {.key = "kalibr", .value = std::string(symbol(t))});
  if (resolved(e)) return finite(e.value, field);
  if (unresolved == UnresolvedKalibr::upper_bound) return finite(e.ci_high, field);
  const std::string unit(conventional_unit_symbol(t));
  throw InputError("the " + report.input + " does not resolve " + std::string(symbol(t)) + " (" +
                       std::string(long_name(t)) + "): z = " + text::number(e.z_score, 5) +
                       (e.value > 0.0 ? " < 2, one standard error is over 25 % of it" : ", it came out at zero") +
                       "; the tools that read " + field +
                       " take it as measured, so nothing was written. --kalibr-allow-unresolved writes "
                       "its " + text::number(100.0 * report.result.confidence, 5) + " % upper bound (" +
                       text::number(to_conventional(t, e.ci_high), 5) + " " + unit + ") instead, marked as a bound",
                   {.source = report.source,
                    .key = std::string(symbol(t)) + " (" + field + ")",
                    .value = text::number(to_conventional(t, e.value), 5) + " " + unit});
}

std::string upper_bound_comment(const FitReport& report, NoiseTerm t, const char* field) {
  const analysis::TermEstimate& e = report.result[t];
  const std::string unit(conventional_unit_symbol(t));
  return std::string(field) + " is NOT an estimate: " + std::string(symbol(t)) +
         " is not resolved by this " + report.input + " (z = " + text::number(e.z_score, 5) + " < 2; estimate " +
         text::number(to_conventional(t, e.value), 5) + " " + unit + "), and this is its " +
         text::number(100.0 * report.result.confidence, 5) + " % one-sided upper bound (" + text::number(to_conventional(t, e.ci_high), 5) + " " + unit +
         "), written because --kalibr-allow-unresolved was given.";
}

}  // namespace

std::string kalibr_yaml(const FitReport& report, UnresolvedKalibr unresolved, double random_walk_inflation) {
  check_random_walk_inflation(random_walk_inflation);
  const analysis::FitResult& r = report.result;
  const double n = kalibr_value(report, NoiseTerm::N, "gyroscope_noise_density", unresolved);
  const double measured_k = kalibr_value(report, NoiseTerm::K, "gyroscope_random_walk", unresolved);
  const double k = random_walk_inflation * measured_k;
  YAML::Emitter y;
  y.SetDoublePrecision(10);
  y << YAML::Comment(
      "Gyroscope noise for Kalibr / OpenVINS / VINS-Mono (imu.yaml), from gyronoise fit (method " +
      std::string(analysis::name(r.method)) + ") of " + report.source + ".");
  y << YAML::Newline
    << YAML::Comment("gyroscope_noise_density = N, the angle random walk, in rad/s/sqrt(Hz): white "
                     "rate noise of PSD N^2 has AVAR N^2/tau, so it is numerically N in rad/sqrt(s).");
  y << YAML::Newline
    << YAML::Comment("gyroscope_random_walk = K, the RATE random walk, in rad/s^2/sqrt(Hz): rate PSD "
                     "(K/2 pi f)^2, AVAR K^2 tau/3, numerically K in rad/s^1.5.");
  y << YAML::Newline
    << YAML::Comment("These tools call K the random walk; the bias instability B is not one of "
                     "their parameters and is not written here.");
  for (const auto& [t, field] : {std::pair{NoiseTerm::N, "gyroscope_noise_density"},
                                 std::pair{NoiseTerm::K, "gyroscope_random_walk"}})
    if (!resolved(r[t])) y << YAML::Newline << YAML::Comment(upper_bound_comment(report, t, field));
  if (random_walk_inflation != 1.0)
    y << YAML::Newline << YAML::Comment(inflation_comment(random_walk_inflation, "gyroscope_random_walk = " +
                                                                                     text::number(measured_k, 10) + " rad/s^2/sqrt(Hz)"));
  y << YAML::Newline << YAML::BeginMap;
  y << YAML::Key << "gyroscope_noise_density" << YAML::Value << n;
  y << YAML::Key << "gyroscope_random_walk" << YAML::Value << k;
  y << YAML::EndMap;
  if (!y.good()) throw std::logic_error("kalibr yaml: " + y.GetLastError());
  return std::string(y.c_str()) + "\n";
}

}  // namespace gyronoise::io
