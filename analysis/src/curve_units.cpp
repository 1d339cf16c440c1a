// Where a curve's unit is attached and converted: allan() told the record's rate unit,
// in_unit(), and fit_input(), the one road from a curve to the fit's SI input
// (ARCHITECTURE.md, "Units").
#include <optional>
#include <string>

#include "gyronoise/analysis/allan.hpp"
#include "gyronoise/analysis/fit.hpp"
#include "gyronoise/core/error.hpp"

namespace gyronoise::analysis {
namespace {

const units::Unit& known_unit(const AllanCurve& curve) {
  if (!curve.rate_unit)
    throw InputError("the curve's unit is unknown: give allan() the record's rate unit "
                     "(TimeSeries::rate_unit())",
                     {.source = "curve", .key = "unit", .value = std::string(name(curve.estimator))});
  return *curve.rate_unit;
}

}  // namespace

AllanCurve allan(Estimator e, std::span<const double> x, double tau0, const units::Unit& rate_unit,
                 const AllanOptions& options) {
  if (!units::is_sensor_rate(rate_unit.dimension) && rate_unit.dimension != units::Dimension::dimensionless)
    throw InputError("the deviations' unit must be a rate unit (an angular rate or an acceleration; or 1 for "
                     "dimensionless data)",
                     {.key = "unit", .value = std::string(rate_unit.symbol)});
  AllanCurve curve = allan(e, x, tau0, options);
  curve.rate_unit = rate_unit;
  return curve;
}

AllanCurve in_unit(AllanCurve curve, const units::Unit& rate_unit) {
  const units::Unit& from = known_unit(curve);
  if (from.dimension != rate_unit.dimension)
    throw InputError("a curve in " + std::string(from.symbol) + " cannot be expressed in this unit (another dimension)",
                     {.source = "curve", .key = "unit", .value = std::string(rate_unit.symbol)});
  const double factor = from.to_si / rate_unit.to_si;
  for (auto& p : curve.points) {
    p.deviation *= factor;
    p.ci_low *= factor;
    p.ci_high *= factor;
  }
  curve.rate_unit = rate_unit;
  return curve;
}

// The fit is unit-agnostic in SI: the five-term model is the same for an angular rate
// and an acceleration (docs/units.md, "Accelerometers"); the curve's dimension says
// which sensor the coefficients belong to.
FitInput fit_input(const AllanCurve& curve) {
  const units::Unit& unit = known_unit(curve);
  const std::optional<SensorKind> sensor = sensor_kind(unit.dimension);
  if (!sensor)
    throw InputError("the fit needs a gyro record (angular rate or angle units) or an accelerometer record "
                     "(acceleration or velocity units), not dimensionless data",
                     {.source = "curve", .key = "unit", .value = std::string(unit.symbol)});
  AllanCurve si = in_unit(curve, units::si_unit(unit.dimension));
  return {.points = std::move(si.points),
          .estimator = curve.estimator,
          .n_phase_points = curve.n_phase_points,
          .tau0 = curve.tau0_s,
          .sensor = *sensor};
}

}  // namespace gyronoise::analysis
