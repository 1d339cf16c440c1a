#pragma once
// The closed-form five-term Allan variance model (IEEE Std 952-1997 Annex C;
// El-Sheimy, Hou & Niu 2008, Table 1; docs/theory.md s.1). Independent terms
// add in VARIANCE:
//   sigma^2(tau) = 3 Q^2/tau^2 + N^2/tau + (2 ln2/pi) B^2 + K^2 tau/3 + R^2 tau^2/2
// The seed paper's Eqs. (3), (5), (8) carry typos (sqrt(3)Q/tau, 0.6648, K tau^2/3);
// these are the correct forms. All inputs SI (rad, s); outputs in (rad/s)^2.
#include "gyronoise/core/coefficients.hpp"

namespace gyronoise::model {

/// sqrt(2 ln 2 / pi) = 0.664282...: the flicker floor of ADEV is this times B.
double bias_instability_factor();

/// Allan variance of one term per unit coefficient squared: sigma^2 = c^2 * basis(term, tau).
/// The model is linear in the squared coefficients; the fit uses this basis.
double basis(NoiseTerm term, double tau_s);

/// Allan variance contributed by one term with coefficient c (SI), at tau (s).
double avar_term(NoiseTerm term, double coefficient_si, double tau_s);

/// Sum of all five terms (variance), (rad/s)^2.
double avar(const NoiseCoefficients& c, double tau_s);
/// sqrt(avar), rad/s.
double adev(const NoiseCoefficients& c, double tau_s);

/// Continuous-time first-order Gauss-Markov AVAR with stationary std q, correlation T:
///   sigma^2 = (2 q^2 T / tau) [1 - (T / 2 tau)(3 - 4 e^{-tau/T} + e^{-2 tau/T})]
/// (IEEE Std 952 Annex C.7 with q_c^2 = 2 q^2 / T). Tends to N^2/tau with N^2 = 2 q^2 T
/// for tau >> T and to K^2 tau / 3 with K^2 = 2 q^2 / T for tau << T.
double avar_gauss_markov(const GaussMarkov& gm, double tau_s);

/// Slope of log ADEV against log tau for each term: -1, -1/2, 0, +1/2, +1.
double adev_slope(NoiseTerm term);

/// The tau at which the IEEE read-off of each term is made on the ADEV curve:
/// Q at sqrt(3), N at 1, K at 3, R at sqrt(2) (s); B has none (floor), returns 0.
double readoff_tau(NoiseTerm term);

}  // namespace gyronoise::model
