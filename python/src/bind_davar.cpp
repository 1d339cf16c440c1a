// _davar: the dynamic Allan variance surface of an array over fixed windows
// (analysis/davar.hpp, docs/davar.md; python/gyronoise/__init__.py: davar()).
//
// The window and step follow `gyronoise davar --window/--step` (cli/cmd_davar.cpp): a
// window is an odd sample count (>= analysis::kMinWindowLength) or seconds, taken to the
// nearest odd count 2 floor(T / (2 tau0)) + 1; a step is a sample count >= 1 or seconds
// (rounded to samples); step "auto" gives about 1000 analysis times over the record. The
// surface is analysis::davar (the fast exact engine) on the record's phase, its
// deviations in output_units by one factor as the CLI converts them. The adaptive window
// (PID-DAVAR) and the coefficient tracks are not bound yet: `gyronoise davar` has them.
#include <cmath>
#include <string>
#include <vector>

#include <pybind11/stl.h>

#include "arrays.hpp"
#include "bindings.hpp"
#include "gyronoise/analysis/davar.hpp"
#include "gyronoise/core/error.hpp"
#include "gyronoise/core/text.hpp"
#include "options.hpp"

namespace gyronoise::python {
namespace {

/// The CLI's default step: about this many analysis times over the record.
constexpr long kAutoAnalysisTimes = 1000;

/// A length argument: an int (samples) or a str "30s" (seconds) / "1001" (samples).
struct Length {
  double value = 0.0;
  bool seconds = false;
  std::string text;
};

Length length_of(const py::handle& value, const std::string& key) {
  Length l;
  if (py::isinstance<py::int_>(value) && !py::isinstance<py::bool_>(value)) {
    l.value = value.cast<double>();
    l.text = std::string(py::str(value));
    return l;
  }
  if (!py::isinstance<py::str>(value))
    throw InputError("expected a sample count (1001) or seconds as text (\"30s\")",
                     {.key = key, .value = std::string(py::repr(value))});
  l.text = value.cast<std::string>();
  std::string body(text::trim(l.text));
  l.seconds = !body.empty() && body.back() == 's';
  if (l.seconds) body = std::string(text::trim(std::string_view(body).substr(0, body.size() - 1)));
  char* end = nullptr;
  l.value = std::strtod(body.c_str(), &end);
  if (body.empty() || *end != '\0' || !std::isfinite(l.value))
    throw InputError("not a length: a sample count (1001) or seconds (\"30s\")", {.key = key, .value = l.text});
  return l;
}

long window_samples(const Length& l, double tau0) {
  double samples = l.value;
  if (l.seconds) {
    if (!(l.value > 0)) throw InputError("a length in seconds must be > 0", {.key = "window", .value = l.text});
    samples = 2 * std::floor(l.value / tau0 / 2) + 1;
  }
  if (samples != std::floor(samples) || samples > 1e15 || samples < analysis::kMinWindowLength ||
      std::fmod(samples, 2.0) == 0.0)
    throw InputError("a window is an odd number of samples, at least " + std::to_string(analysis::kMinWindowLength) +
                         (l.seconds ? " (this one is " + text::number(samples) + " samples)" : std::string()),
                     {.key = "window", .value = l.text});
  return static_cast<long>(samples);
}

long step_samples(const py::handle& step, double tau0, long intervals) {
  if (py::isinstance<py::str>(step) && step.cast<std::string>() == "auto")
    return std::max(1L, intervals / kAutoAnalysisTimes);
  const Length l = length_of(step, "step");
  const double samples = l.seconds ? std::round(l.value / tau0) : l.value;
  if (!(samples >= 1) || samples != std::floor(samples) || samples > 1e15)
    throw InputError("a step is a whole number of samples, at least 1 (or seconds: \"0.1s\")",
                     {.key = "step", .value = l.text});
  return static_cast<long>(samples);
}

py::dict surface_dict(const analysis::DavarSurface& s, double factor, const std::string& unit, long step) {
  const std::size_t n = s.points.size();
  std::vector<double> t(n), tau(n), deviation(n), low(n), high(n), edf(n);
  std::vector<std::int64_t> window(n), m(n), terms(n), alpha(n);
  for (std::size_t k = 0; k < s.windows.size(); ++k)
    for (std::size_t i = s.first_point[k]; i < s.first_point[k + 1]; ++i) {
      const analysis::AllanPoint& p = s.points[i];
      window[i] = static_cast<std::int64_t>(k);
      t[i] = static_cast<double>(s.windows[k].centre) * s.tau0_s;
      tau[i] = p.tau_s;
      m[i] = p.m;
      terms[i] = p.n_terms;
      deviation[i] = p.deviation * factor;
      low[i] = p.ci_low * factor;
      high[i] = p.ci_high * factor;
      edf[i] = p.edf;
      alpha[i] = p.alpha;
    }
  std::vector<double> centre_t(s.windows.size());
  std::vector<std::int64_t> start(s.windows.size()), length(s.windows.size());
  for (std::size_t k = 0; k < s.windows.size(); ++k) {
    centre_t[k] = static_cast<double>(s.windows[k].centre) * s.tau0_s;
    start[k] = s.windows[k].start;
    length[k] = s.windows[k].length;
  }
  py::dict d;
  d["estimator"] = std::string(analysis::name(s.estimator));
  d["unit"] = unit;
  d["tau0_s"] = s.tau0_s;
  d["step_samples"] = step;
  d["window_t_s"] = to_array(centre_t);
  d["window_start"] = to_int_array(start);
  d["window_samples"] = to_int_array(length);
  d["window"] = to_int_array(window);
  d["t_s"] = to_array(t);
  d["tau_s"] = to_array(tau);
  d["m"] = to_int_array(m);
  d["n"] = to_int_array(terms);
  d["deviation"] = to_array(deviation);
  d["ci_low"] = to_array(low);
  d["ci_high"] = to_array(high);
  d["edf"] = to_array(edf);
  d["alpha"] = to_int_array(alpha);
  return d;
}

py::dict davar(const py::handle& data, double rate_hz, const py::handle& window, const py::handle& step,
               const std::string& placement, const std::string& input_kind, const std::string& estimator,
               const py::handle& taus, double confidence, const py::handle& noise, const std::string& edf,
               const std::string& units, const std::string& output_units, int threads) {
  const ArrayRecord record = array_record(data, rate_hz, input_kind, units);
  analysis::DavarOptions o;
  o.estimator = analysis::parse_estimator(estimator);
  const analysis::AllanOptions allan = allan_options(taus, confidence, noise, edf, threads);
  o.taus = allan.taus;
  o.confidence = allan.confidence;
  o.noise = allan.noise;
  o.edf_model = allan.edf_model;
  o.threads = allan.threads;
  o.validate();
  const units::Unit& native = record.rate_unit();
  const units::Unit* shown = &native;
  if (!output_units.empty()) {
    try {
      shown = &units::find_unit(output_units, native.dimension);
    } catch (const InputError& e) {
      throw InputError(e.rule(), {.key = "output_units", .value = output_units});
    }
  }
  const analysis::WindowPlacement where = analysis::parse_window_placement(placement);
  // Sample intervals of the record: rate samples, or angle readings - 1 (the phase's).
  const long intervals = static_cast<long>(record.samples.values.size()) - (record.kind == SampleKind::angle ? 1 : 0);
  const long length = window_samples(length_of(window, "window"), record.tau0_s);
  if (length > intervals)
    throw InputError("is longer than the record: " + std::to_string(length) + " samples, the record has " +
                         std::to_string(intervals) + " sample intervals",
                     {.key = "window", .value = std::to_string(length)});
  const long every = step_samples(step, record.tau0_s, intervals);
  const std::vector<analysis::DavarWindow> windows = analysis::fixed_windows(intervals, length, every, where);
  analysis::DavarSurface surface;
  {
    py::gil_scoped_release free_interpreter;
    const std::vector<double> phase = record_phase(record);
    surface = analysis::davar(phase, record.tau0_s, native, windows, o);
  }
  return surface_dict(surface, units::convert(1.0, native, *shown), std::string(shown->symbol), every);
}

}  // namespace

void bind_davar(py::module_& m) {
  m.def("_davar", &davar, py::arg("data"), py::arg("rate"), py::arg("window"), py::arg("step"), py::arg("placement"),
        py::arg("input_kind"), py::arg("estimator"), py::arg("taus"), py::arg("confidence"), py::arg("noise_id"),
        py::arg("edf_model"), py::arg("units"), py::arg("output_units"), py::arg("threads"),
        "Internal: a fixed-window DAVAR surface as a dict of arrays; see gyronoise.davar.");
}

}  // namespace gyronoise::python
