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
// & Wright, Am. J. Hum. Genet. 82 (2008) 1064-1074, their beta-tilde). As they define it,
// the mean is taken in the parameter whose estimate is normal, here a:
// a_tilde = int a L_c da / int L_c da, and the value is c = sqrt(a_tilde). (The same
// mean taken of sqrt(a) shrinks further; docs/validation.md gives the numbers of both.)
#include <algorithm>
#include <cmath>

#include <boost/math/distributions/normal.hpp>
#include <boost/math/quadrature/gauss_kronrod.hpp>

#include "fit_selection_adjusted.hpp"
#include "gyronoise/core/error.hpp"

namespace gyronoise::analysis::fit_detail {
namespace {

/// The normalised conditional likelihood's moments I_k = int_0^inf mu^k w(mu) dmu,
/// w(mu) = exp(-(u - mu)^2 / 2) / Phi(mu - c), in units of s (mu = a / s, u = z, c =
/// selection_z). w is smooth on [0, inf); beyond mu = u + 12 it is below exp(-72) of its
/// peak (Phi(mu - c) >= Phi(-c) > 0 there).
double conditional_moment(double u, double c, int k) {
  const auto integrand = [&](double mu) {
    const double weight = std::exp(-0.5 * (u - mu) * (u - mu)) / boost::math::cdf(boost::math::normal(), mu - c);
    return (k == 0 ? 1.0 : mu) * weight;
  };
  const double top = std::max(u, 0.0) + 12.0;
  return boost::math::quadrature::gauss_kronrod<double, 31>::integrate(integrand, 0.0, top, 15, 1e-12);
}

}  // namespace

double selection_adjusted_value(double value, double z, double selection_z) {
  GYRONOISE_EXPECTS(value > 0.0 && z > 0.0 && selection_z > 0.0);
  // a~ = s mean_mu with s = se(a_hat) = value^2 / z: c = value sqrt(mean_mu / z), which
  // does not square a small coefficient.
  const double mean_mu = conditional_moment(z, selection_z, 1) / conditional_moment(z, selection_z, 0);
  const double adjusted = value * std::sqrt(mean_mu / z);
  GYRONOISE_EXPECTS(std::isfinite(adjusted) && adjusted > 0.0);
  return adjusted;
}

}  // namespace gyronoise::analysis::fit_detail
