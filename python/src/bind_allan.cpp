// _allan: `gyronoise allan` on an array (python/gyronoise/__init__.py: allan()).
//
// The same steps as the CLI (cli/cmd_allan.cpp): the record's phase (variation check,
// phase_from_rate / phase_from_angle), analysis::allan for each estimator over the tau
// grid, then the deviations in output_units (TDEV in the angle unit that rate unit
// integrates to), by the rules of cli/record_options.hpp's result_units. The GIL is
// released from the phase to the last curve.
#include <string>
#include <vector>

#include "bindings.hpp"
#include "curves.hpp"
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

}  // namespace

void bind_allan(py::module_& m) {
  m.def("_allan", &allan, py::arg("data"), py::arg("rate"), py::arg("input_kind"), py::arg("estimators"),
        py::arg("taus"), py::arg("confidence"), py::arg("noise_id"), py::arg("edf_model"), py::arg("units"),
        py::arg("output_units"), py::arg("threads"),
        "Internal: the curves of gyronoise.allan() as a list of dicts (see gyronoise.allan).");
}

}  // namespace gyronoise::python
