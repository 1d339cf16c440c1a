// _fit_record and _fit_curve: `gyronoise fit` on an array or on a curve
// (python/gyronoise/__init__.py: fit()).
//
// A record goes the CLI's way (cli/cmd_fit.cpp, from_record): the Allan engine over the
// grid (at most analysis::kMaxFitPoints taus), fit_input (to rad/s; dimensionless data
// refused), then analysis::fit_record with the phase in rad, so that the weighted
// methods take R from the record. A curve arrives as the CSV text of its columns
// (written by the Python side with repr, which reads back exactly) and is read by the
// io layer's curve reader (io/curve_reader.hpp), whose rules (units, inferred N and
// tau0, every check) are the CLI's for a curve file. The result is the CLI's JSON
// (io::format_fit_json), which the Python side loads, and its Kalibr YAML (--kalibr,
// io::kalibr_yaml) or the reason it is refused. The GIL is released while fitting.
#include <optional>
#include <string>
#include <vector>

#include <pybind11/stl.h>

#include "bindings.hpp"
#include "gyronoise/analysis/fit.hpp"
#include "gyronoise/core/error.hpp"
#include "gyronoise/io/curve_reader.hpp"
#include "gyronoise/io/fit_output.hpp"
#include "gyronoise/validation/monte_carlo.hpp"
#include "options.hpp"

namespace gyronoise::python {
namespace {

/// Options of the fit itself, shared by both inputs (the names of `gyronoise fit`'s).
struct FitArgs {
  std::string method = "ceres";
  std::string terms = "auto";
  double confidence = 0.95;
  double selection_z = 1.0;
  std::string ramp_model = "rw-fm";
  std::string tau_correlation = "modelled";
  bool cross_check = false;
};

/// terms: "auto" or a list of Q, N, B, K, R (validation's ModelTerms rule, "truth"
/// excluded: a fit has no truth).
std::optional<std::vector<NoiseTerm>> fit_terms(const std::string& text) {
  const validation::ModelTerms terms = validation::ModelTerms::parse(text);
  if (terms.mode == validation::ModelTerms::Mode::truth)
    throw InputError("expected 'auto' or a comma-separated list of Q, N, B, K, R", {.key = "terms", .value = text});
  if (terms.mode == validation::ModelTerms::Mode::automatic) return std::nullopt;
  return terms.list;
}

analysis::FitOptions fit_options(const FitArgs& a) {
  analysis::FitOptions o;
  o.method = analysis::parse_fit_method(a.method);
  o.terms = fit_terms(a.terms);
  o.confidence = a.confidence;
  o.selection_z = a.selection_z;
  o.ramp_model = analysis::parse_ramp_model(a.ramp_model);
  o.tau_correlation = choice(a.tau_correlation, "tau_correlation", {"modelled", "ignored"}) == "ignored"
                          ? analysis::TauCorrelation::ignored
                          : analysis::TauCorrelation::modelled;
  o.cross_check = a.cross_check;
  o.validate();
  return o;
}

FitArgs fit_args(const std::string& method, const std::string& terms, double confidence, double selection_z,
                 const std::string& ramp_model, const std::string& tau_correlation, bool cross_check) {
  return {method, terms, confidence, selection_z, ramp_model, tau_correlation, cross_check};
}

/// The fit's report as the CLI writes it: "json" (io::format_fit_json) and, for each way of
/// treating an unresolved coefficient, the Kalibr YAML (io::kalibr_yaml) or the InputError
/// message that refuses it ("kalibr" / "kalibr_error": refuse; "kalibr_bound" /
/// "kalibr_bound_error": upper_bound), so that FitResult.kalibr_yaml() needs no second fit.
struct ReportTexts {
  std::string json;
  std::optional<std::string> kalibr, kalibr_error, kalibr_bound, kalibr_bound_error;
};

ReportTexts report_texts(const std::string& source, const std::string& kind, const analysis::FitInput& input,
                         analysis::FitResult result) {
  io::FitReport report;
  report.source = source;
  report.input = kind;
  report.estimator = input.estimator;
  report.points = input.points.size();
  report.n_phase_points = input.n_phase_points;
  report.sample_interval_s = input.tau0;
  for (const auto& p : input.points) report.taus_s.push_back(p.tau_s);
  report.result = std::move(result);
  ReportTexts texts;
  texts.json = io::format_fit_json(report);
  const auto kalibr = [&](io::UnresolvedKalibr mode, std::optional<std::string>& text, std::optional<std::string>& error) {
    try {
      text = io::kalibr_yaml(report, mode);
    } catch (const InputError& e) {
      error = e.what();
    }
  };
  kalibr(io::UnresolvedKalibr::refuse, texts.kalibr, texts.kalibr_error);
  kalibr(io::UnresolvedKalibr::upper_bound, texts.kalibr_bound, texts.kalibr_bound_error);
  return texts;
}

py::dict texts_dict(const ReportTexts& t) {
  py::dict d;
  d["json"] = t.json;
  d["kalibr"] = t.kalibr;
  d["kalibr_error"] = t.kalibr_error;
  d["kalibr_bound"] = t.kalibr_bound;
  d["kalibr_bound_error"] = t.kalibr_bound_error;
  return d;
}

/// The grid's points on this record within the fit's limit (cmd_fit.cpp's check_fit_points).
void check_fit_points(const analysis::TauGrid& grid, double tau0, analysis::Estimator e, long n_phase_points) {
  const std::size_t points = analysis::averaging_factors(grid, tau0, e, n_phase_points).size();
  if (points > analysis::kMaxFitPoints)
    throw InputError("gives " + std::to_string(points) + " taus on this record; a fit takes at most " +
                         std::to_string(analysis::kMaxFitPoints) + " (use log:K, K <= " +
                         std::to_string(analysis::kMaxFitPointsPerDecade) + ")",
                     {.key = "taus"});
}

py::dict fit_record(const py::handle& data, double rate_hz, const std::string& input_kind, const std::string& units,
                       const std::string& estimator, const py::handle& taus, const py::handle& noise,
                       const std::string& method, const std::string& terms, double confidence, double selection_z,
                       const std::string& ramp_model, const std::string& tau_correlation, bool cross_check,
                       int threads) {
  const ArrayRecord record = array_record(data, rate_hz, input_kind, units);
  const analysis::Estimator e = analysis::parse_estimator(estimator);
  // As the CLI's fit: the points' intervals at the fit's confidence, the default EDF model.
  const analysis::AllanOptions allan = allan_options(taus, confidence, noise, "sampled", threads);
  analysis::check_fit_grid(allan.taus, {.key = "taus"});
  const analysis::FitOptions options = fit_options(
      fit_args(method, terms, confidence, selection_z, ramp_model, tau_correlation, cross_check));
  check_length(e, record);
  ReportTexts texts;
  {
    py::gil_scoped_release free_interpreter;
    std::vector<double> phase = record_phase(record);
    check_fit_points(allan.taus, record.tau0_s, e, static_cast<long>(phase.size()));
    const analysis::AllanCurve curve = analysis::allan(e, phase, record.tau0_s, record.rate_unit(), allan);
    const analysis::FitInput input = analysis::fit_input(curve);
    for (double& v : phase) v *= record.unit.to_si;  // the record's phase in rad (fit_record's unit)
    texts = report_texts("array", "record", input, analysis::fit_record(input, phase, options));
  }
  return texts_dict(texts);
}

py::dict fit_curve(const std::string& csv, const std::string& unit, const std::string& estimator,
                      std::optional<double> duration_s, std::optional<double> tau0_s, const std::string& method,
                      const std::string& terms, double confidence, double selection_z, const std::string& ramp_model,
                      const std::string& tau_correlation, bool cross_check) {
  io::CurveReadOptions read;
  read.unit = unit;
  read.estimator = estimator;
  read.duration_s = duration_s;
  read.tau0_s = tau0_s;
  read.validate();
  const analysis::FitOptions options = fit_options(
      fit_args(method, terms, confidence, selection_z, ramp_model, tau_correlation, cross_check));
  ReportTexts texts;
  {
    py::gil_scoped_release free_interpreter;
    const io::CurveFile file = io::parse_curve_text(csv, "curve", read);
    texts = report_texts("curve", "curve", file.input, analysis::fit(file.input, options));
  }
  return texts_dict(texts);
}

}  // namespace

void bind_fit(py::module_& m) {
  m.def("_fit_record", &fit_record, py::arg("data"), py::arg("rate"), py::arg("input_kind"), py::arg("units"),
        py::arg("estimator"), py::arg("taus"), py::arg("noise_id"), py::arg("method"), py::arg("terms"),
        py::arg("confidence"), py::arg("selection_z"), py::arg("ramp_model"), py::arg("tau_correlation"),
        py::arg("cross_check"), py::arg("threads"),
        "Internal: the texts of `gyronoise fit --output json` and --kalibr for a record array; see gyronoise.fit.");
  m.def("_fit_curve", &fit_curve, py::arg("csv"), py::arg("unit"), py::arg("estimator"), py::arg("duration"),
        py::arg("tau0"), py::arg("method"), py::arg("terms"), py::arg("confidence"), py::arg("selection_z"),
        py::arg("ramp_model"), py::arg("tau_correlation"), py::arg("cross_check"),
        "Internal: the texts of `gyronoise fit --output json` and --kalibr for a curve given as CSV text; see gyronoise.fit.");
}

}  // namespace gyronoise::python
