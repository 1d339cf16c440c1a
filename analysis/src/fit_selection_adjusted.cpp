// The value of a term that the automatic selection kept on weak evidence, corrected for
// that selection (docs/validation.md, "An unresolved term's value: corrected for its
// selection").
//
// The selection keeps a term when z = a_hat / s >= selection_z (a_hat its squared
// coefficient, s = se(a_hat)). Over the records where it is kept, a_hat is therefore
// larger than a on average (the winner's curse), by far the most where the term is kept
// near the threshold: those are the unresolved terms (z < 2). The likelihood of a_hat
// given that it was kept is the truncated normal
//   L_c(a) = phi((a_hat - a) / s) / Phi((a - selection_z s) / s),   a >= 0
// (se treated as known, as the fit's intervals treat it). Its maximiser (the conditional
// MLE, Zhong & Prentice, Biostatistics 9 (2008) 621-634) runs off to a = 0 for a_hat near
// the threshold; the mean of the normalised conditional likelihood does not (Ghosh, Zou
// & Wright, Am. J. Hum. Genet. 82 (2008) 1064-1074). We report the coefficient c = sqrt(a),
// so the value is that mean taken of c: E_c[sqrt(a)] = int sqrt(a) L_c da / int L_c da
// (the least-squares choice for c under the normalised likelihood; of sqrt(E_c[a]), the
// other reading, docs/validation.md gives the numbers too).
#include <algorithm>
#include <cmath>

#include <boost/math/quadrature/gauss_kronrod.hpp>
#include <boost/math/special_functions/erf.hpp>

#include "fit_selection_adjusted.hpp"
#include "gyronoise/core/error.hpp"

namespace gyronoise::analysis::fit_detail {
namespace {

/// Phi(x), the standard normal distribution function, without cancellation for x < 0.
double normal_cdf(double x) { return 0.5 * boost::math::erfc(-x / std::sqrt(2.0)); }

/// The normalised conditional likelihood's integrals I_k = int_0^inf mu^(k/2) w(mu) dmu,
/// w(mu) = exp(-(u - mu)^2 / 2) / Phi(mu - c), in units of s (mu = a / s, u = z, c =
/// selection_z), after mu = v^2, which removes sqrt(mu)'s infinite slope at 0:
/// I_k = int_0^inf 2 v^(k+1) w(v^2) dv. Beyond mu = u + 12 the integrand is below
/// exp(-72) of its peak (Phi(mu - c) >= Phi(-c) > 0 there).
double conditional_integral(double u, double c, int k) {
  const auto integrand = [&](double v) {
    const double mu = v * v;
    const double weight = std::exp(-0.5 * (u - mu) * (u - mu)) / normal_cdf(mu - c);
    return 2.0 * std::pow(v, k + 1) * weight;
  };
  const double top = std::sqrt(std::max(u, 0.0) + 12.0);
  return boost::math::quadrature::gauss_kronrod<double, 31>::integrate(integrand, 0.0, top, 15, 1e-12);
}

}  // namespace

double selection_adjusted_value(double value, double z, double selection_z) {
  GYRONOISE_EXPECTS(value > 0.0 && z > 0.0 && selection_z > 0.0);
  const double s = value * value / z;  // se(a_hat): z = a_hat / se
  const double mean_sqrt_mu =
      conditional_integral(z, selection_z, 1) / conditional_integral(z, selection_z, 0);
  const double adjusted = std::sqrt(s) * mean_sqrt_mu;
  GYRONOISE_EXPECTS(std::isfinite(adjusted) && adjusted > 0.0);
  return adjusted;
}

}  // namespace gyronoise::analysis::fit_detail
