// _allan: `gyronoise allan` on an array (python/gyronoise/__init__.py: allan()).
//
// The same steps as the CLI (cli/cmd_allan.cpp): the record's phase (variation check,
// phase_from_rate / phase_from_angle), analysis::allan for each estimator over the tau
// grid, then the deviations in output_units (TDEV in the angle unit that rate unit
// integrates to), by the rules of cli/record_options.hpp's result_units. The GIL is
// released from the phase to the last curve.
#include <cmath>
#include <string>
#include <vector>

#include "bindings.hpp"
#include "arrays.hpp"
#include "curves.hpp"
#include "gyronoise/analysis/estimators.hpp"
#include "gyronoise/analysis/tau_grid.hpp"
#include "gyronoise/analysis/allan.hpp"
#include "gyronoise/analysis/phase.hpp"
#include "gyronoise/core/error.hpp"
#include "options.hpp"

namespace gyronoise::python {
namespace {

/// The rate unit deviations are reported in: the record's own, or output_units (of the
/// same dimension).
const units::Unit& report_rate_unit(const ArrayRecord& record, const std::string& output_units) {
  const units::Unit& native = record.rate_unit();
  if (output_units.empty()) return native;
  try {
    return units::find_unit(output_units, native.dimension);
  } catch (const InputError& e) {
    throw InputError(e.rule(), {.key = "output_units", .value = output_units});
  }
}

/// A curve in the output units, with the symbol of its unit (cli/cmd_allan.cpp, in_output_units).
std::pair<analysis::AllanCurve, std::string> in_output_units(const analysis::AllanCurve& curve,
                                                             const ArrayRecord& record,
                                                             const std::string& output_units) {
  const units::Unit& rate = report_rate_unit(record, output_units);
  if (!analysis::is_time_deviation(curve.estimator)) return {analysis::in_unit(curve, rate), std::string(rate.symbol)};
  const units::Unit& angle = record.kind == SampleKind::angle && output_units.empty()
                                 ? record.unit
                                 : units::angle_unit_of_rate(rate);
  return {analysis::in_unit(curve, units::rate_unit_of_angle(angle)), std::string(angle.symbol)};
}

py::list allan(const py::handle& data, double rate_hz, const std::string& input_kind, const py::handle& estimator_names,
               const py::handle& taus, double confidence, const py::handle& noise, const std::string& edf,
               const std::string& units, const std::string& output_units, int threads) {
  const ArrayRecord record = array_record(data, rate_hz, input_kind, units);
  const analysis::AllanOptions options = allan_options(taus, confidence, noise, edf, threads);
  const std::vector<analysis::Estimator> wanted = estimators(estimator_names);
  report_rate_unit(record, output_units);  // a bad unit is refused before the work
  for (const auto e : wanted) check_length(e, record);
  std::vector<analysis::AllanCurve> curves;
  {
    py::gil_scoped_release free_interpreter;
    const std::vector<double> phase = record_phase(record);
    for (const auto e : wanted) curves.push_back(analysis::allan(e, phase, record.tau0_s, record.rate_unit(), options));
  }
  py::list out;
  for (const auto& curve : curves) {
    const auto [converted, unit] = in_output_units(curve, record, output_units);
    out.append(curve_dict(converted, unit));
  }
  return out;
}

/// The deviations alone (no noise identification, EDF or interval): the estimator's batch
/// over the grid's factors (analysis::variances: cache-blocked for oadev and ohdev), on the
/// record's phase, in the record's own unit (TDEV in its angle unit). What a caller that
/// needs no intervals (allantools' functions, gyronoise.allantools) pays for.
py::dict deviations(const py::handle& data, double rate_hz, const std::string& input_kind,
                    const std::string& estimator, const py::handle& taus, const std::string& units, int threads) {
  const ArrayRecord record = array_record(data, rate_hz, input_kind, units);
  const analysis::Estimator e = analysis::parse_estimator(estimator);
  const analysis::TauGrid grid = tau_grid(taus);
  analysis::BatchOptions batch;
  batch.threads = threads;
  batch.validate();
  check_length(e, record);
  std::vector<long> ms;
  std::vector<analysis::VarianceEstimate> estimates;
  {
    py::gil_scoped_release free_interpreter;
    const std::vector<double> phase = record_phase(record);
    ms = analysis::averaging_factors(grid, record.tau0_s, e, static_cast<long>(phase.size()));
    estimates = analysis::variances(e, phase, record.tau0_s, ms, batch);
  }
  // TDEV in the angle unit its rate unit integrates to, converted as allan() reports it
  // (in_output_units above): rad for mrad/s, which has no angle unit of its own.
  const bool time_deviation = analysis::is_time_deviation(e);
  const units::Unit& angle = record.kind == SampleKind::angle ? record.unit : units::angle_unit_of_rate(record.unit);
  const units::Unit& unit = time_deviation ? angle : record.rate_unit();
  const double factor = time_deviation ? units::convert(1.0, record.rate_unit(), units::rate_unit_of_angle(angle)) : 1.0;
  std::vector<double> tau(ms.size()), deviation(ms.size());
  std::vector<std::int64_t> m(ms.size()), terms(ms.size());
  for (std::size_t i = 0; i < ms.size(); ++i) {
    tau[i] = static_cast<double>(ms[i]) * record.tau0_s;
    m[i] = ms[i];
    terms[i] = estimates[i].n_terms;
    deviation[i] = std::sqrt(estimates[i].variance) * factor;
  }
  py::dict d;
  d["estimator"] = std::string(analysis::name(e));
  d["unit"] = std::string(unit.symbol);
  d["tau_s"] = to_array(tau);
  d["m"] = to_int_array(m);
  d["n"] = to_int_array(terms);
  d["deviation"] = to_array(deviation);
  return d;
}

}  // namespace

void bind_allan(py::module_& m) {
  m.def("_deviations", &deviations, py::arg("data"), py::arg("rate"), py::arg("input_kind"), py::arg("estimator"),
        py::arg("taus"), py::arg("units"), py::arg("threads"),
        "Internal: one estimator's deviations without intervals; see gyronoise.deviations.");
  m.def("_allan", &allan, py::arg("data"), py::arg("rate"), py::arg("input_kind"), py::arg("estimators"),
        py::arg("taus"), py::arg("confidence"), py::arg("noise_id"), py::arg("edf_model"), py::arg("units"),
        py::arg("output_units"), py::arg("threads"),
        "Internal: the curves of gyronoise.allan() as a list of dicts (see gyronoise.allan).");
}

}  // namespace gyronoise::python
