#include "curves.hpp"

#include <vector>

#include "arrays.hpp"

namespace gyronoise::python {

py::dict curve_dict(const analysis::AllanCurve& curve, const std::string& unit) {
  const std::size_t n = curve.points.size();
  std::vector<double> tau(n), deviation(n), low(n), high(n), edf(n);
  std::vector<std::int64_t> m(n), terms(n), alpha(n);
  for (std::size_t i = 0; i < n; ++i) {
    const analysis::AllanPoint& p = curve.points[i];
    tau[i] = p.tau_s;
    m[i] = p.m;
    terms[i] = p.n_terms;
    deviation[i] = p.deviation;
    low[i] = p.ci_low;
    high[i] = p.ci_high;
    edf[i] = p.edf;
    alpha[i] = p.alpha;
  }
  py::dict d;
  d["estimator"] = std::string(analysis::name(curve.estimator));
  d["unit"] = unit;
  d["tau0_s"] = curve.tau0_s;
  d["n_phase_points"] = curve.n_phase_points;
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

}  // namespace gyronoise::python
