// From a gyro record in deg/h to its noise coefficients with intervals, in the units a
// data sheet uses: the library's whole road in one page (README.md, "Use as a library").
// The record is simulated here, with known coefficients; io::read_record reads yours.
#include <cstdio>
#include <string>
#include <vector>

#include "gyronoise/analysis/allan.hpp"
#include "gyronoise/analysis/fit.hpp"
#include "gyronoise/analysis/phase.hpp"
#include "gyronoise/core/coefficients.hpp"
#include "gyronoise/simulator/simulate.hpp"

using namespace gyronoise;

int main() {
  // Two hours at 100 Hz of a MEMS gyro at rest, logged in deg/h.
  simulator::Scenario gyro;
  gyro.duration_s = 7200.0;
  NoiseCoefficients& truth = gyro.axes[0].coefficients;
  truth.N = from_conventional(NoiseTerm::N, 0.5);   // deg/sqrt(h)
  truth.B = from_conventional(NoiseTerm::B, 5.0);   // deg/h
  truth.K = from_conventional(NoiseTerm::K, 20.0);  // deg/h/sqrt(h)
  TimeSeries record = simulator::simulate(gyro).axes[0];  // rad/s
  record.unit = units::find_unit("deg/h");
  for (double& v : record.values) v = units::from_si(v, record.unit);

  // Record -> phase -> overlapping Allan deviation; the curve carries the record's unit.
  const std::vector<double> x = analysis::record_phase(record, "gyro");
  const analysis::AllanCurve curve =
      analysis::allan(analysis::Estimator::oadev, x, record.sample_interval_s, record.rate_unit(), {});
  // Curve -> fit input in SI -> weighted fit, terms chosen automatically, 95 % intervals.
  const analysis::FitResult fit = analysis::fit(analysis::fit_input(curve));

  // A term the record does not resolve gets a one-sided bound [0, upper] instead.
  std::printf("term estimate [%g %% interval] unit (truth)\n", 100.0 * fit.confidence);
  for (const NoiseTerm t : kAllTerms) {
    const analysis::TermEstimate& e = fit[t];
    const std::string name(symbol(t)), unit(conventional_unit_symbol(t));
    if (e.fitted)
      std::printf("%s %.4g [%.4g, %.4g] %s (%.4g)%s\n", name.c_str(), to_conventional(t, e.value),
                  to_conventional(t, e.ci_low), to_conventional(t, e.ci_high), unit.c_str(),
                  to_conventional(t, truth[t]), e.resolved ? "" : " unresolved: upper bound");
    else if (truth[t] > 0.0)
      std::printf("%s not fitted (%.4g %s)\n", name.c_str(), to_conventional(t, truth[t]), unit.c_str());
  }
  return 0;
}
