// A user's program: the installed headers and libraries, found by find_package.
#include <cmath>
#include <cstdio>
#include <vector>

#include <gyronoise/analysis/estimators.hpp>
#include <gyronoise/analysis/phase.hpp>
#include <gyronoise/core/noise_model.hpp>
#include <gyronoise/plots/gnuplot.hpp>

int main() {
  // NBS14 9-point frequency set (NIST SP 1065 section 12): ADEV(tau0) = 91.22945.
  const std::vector<double> y{892, 809, 823, 798, 671, 644, 883, 903, 677};
  const auto x = gyronoise::analysis::phase_from_rate(y, 1.0);
  const auto v = gyronoise::analysis::oavar(x, 1.0, 1);
  const double adev = std::sqrt(v.variance);
  gyronoise::NoiseCoefficients c;
  c.N = 1.0;
  // gyronoise::plots links too (its Boost.Iostreams dependency found by the package).
  const bool plots_ok = !gyronoise::plots::default_deviation_unit().symbol.empty();
  const bool ok = std::fabs(adev - 91.22945) < 1e-4 && gyronoise::model::avar(c, 1.0) == 1.0 && plots_ok;
  std::printf(ok ? "consumer ok\n" : "consumer FAILED adev=%g\n", adev);
  return ok ? 0 : 1;
}
