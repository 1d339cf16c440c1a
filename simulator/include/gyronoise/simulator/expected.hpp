#pragma once
// The exact expected Allan variance of what the simulator generates: the discrete forms
// for rate samples y[n] at interval tau0 and averaging factor m (tau = m tau0), not only
// the IEEE Std 952 asymptotes. Independent terms add in variance. All SI: coefficients
// as in NoiseCoefficients, results in (rad/s)^2.
//
// Derivations (AVAR(m) = E[(ybar_{k+1} - ybar_k)^2] / 2 over m-sample means):
//  * white angle Q, y[n] = (e[n+1] - e[n]) / tau0, e ~ N(0, Q^2): 3 Q^2 / tau^2 exactly.
//  * ARW N, y[n] = N sqrt(fs) w[n]: N^2 / tau exactly.
//  * flicker B (Kasdin & Walter 1992, alpha = 1, white variance Qd = B^2): the increments
//    of y are ARFIMA(0, -1/2, 0) with autocovariance gamma(k) = 4 Qd / (pi (1 - 4 k^2));
//    m (ybar_1 - ybar_0) = sum_j c_j dy_j with triangular weights c_j = min(j, 2m - j),
//    whose autocorrelation is A(k) = m (2m^2 + 1)/3 - k (2mk + 1 - k^2)/2
//    - (2/3)(k-m+1)(k-m)(k-m-1) [k >= m]. With sum_k gamma(k) = 0 and the telescoping tail
//    sum_{k>=K} gamma(k) = -(2/pi)/(2K - 1):
//      AVAR(m) = Qd/(2 m^2) [ (8/pi) sum_{k=1}^{2m-2} (A(0) - A(k))/(4k^2 - 1) + (4/pi) A(0)/(4m - 3) ],
//    a sum of positive terms (evaluated in closed form with the digamma function, O(1)
//    in m: see expected.cpp), equal to the spectral form
//    (2 Qd / m^2) int_0^{1/2} sin^4(pi m v) / sin^3(pi v) dv (docs/theory.md s.2) and tending
//    to the plateau (2 ln 2 / pi) B^2 = (0.66428 B)^2. Qd = B^2 at any fs: the filter's
//    two-sided PSD Qd tau0 / |2 sin(pi f tau0)| -> Qd / (2 pi f) = IEEE's (B^2 / 2 pi) / f.
//    That is the limit of a filter started infinitely long ago. The simulator's exact
//    generator starts from rest at the record's first sample, so over a stretch
//    [start, start + n) of its record the expectation of the overlapping estimator is
//    lower (by up to 0.8 % in AVAR at m <= n/8 and 1.9 % at m = n/4 for start = 0):
//      E[OAVAR(m)] = (1/(2 m^2)) [ sum_{t < L} G(t)^2 + (1/W) sum_{t=L}^{end-1} G(t)^2 (end - t) ],
//    G(t) = H(t) - 2 H(t - m) + H(t - 2m), H(s) = Gamma(s + 3/2) / (Gamma(3/2) Gamma(s + 1))
//    the taps' prefix sums (0 below 0), L = start + 2m, end = start + n, W = n - 2m + 1
//    windows (each window's E[(m (ybar_1 - ybar_0))^2] is sum_{t < i + 2m} G(t)^2).
//    Evaluated in O(log n) per m (kasdin_flicker_record_oavar_unit; expected.cpp).
//  * RRW K, exact interval-average generator: K^2 tau / 3 exactly.
//  * ramp R: R^2 tau^2 / 2 exactly.
//  * Gauss-Markov (q, T), exact AR(1) y[n] = phi y[n-1] + ..., phi = exp(-tau0/T): from
//    gamma(k) = q^2 phi^k and the weights d = (-1 x m, +1 x m) with autocorrelation
//    R(k) = 2m - 3k (k <= m), -(2m - k) (m < k < 2m), sum_k R(k) = 0:
//      AVAR = (q^2 / m^2) sum_{k=1}^{2m-1} R(k) (phi^k - 1)
//           = (q^2 / (m^2 a^2)) [m (2 - a) a - 2 (1 - a) P - (1 - a) P^2],  a = 1 - phi, P = 1 - phi^m.
//    The closed form is used when m tau0 / T >= 0.01 (rounding <= eps/(m tau0/T)^2), below
//    that the Taylor series in tau0/T with the moments sum_k R(k) k^j (Faulhaber sums):
//    O(1) in m either way. Cross-check: tau >> T gives the continuous 2 q^2 T / tau.
//  * a sinusoid of amplitude A at f, point-sampled, phase uniform:
//      A^2 sin^4(pi f m tau0) / (m^2 sin^2(pi f tau0)); aliasing is built in (periodic in f fs).
//  * real quantizer of step D on the integrated angle theta: the phase is theta - e,
//    e = theta mod D = D (1/2 - sum_k sin(2 pi k theta / D) / (pi k)). Where theta mod D is
//    uniform and independent of the angle's increments (once the angle has spread over
//    several steps), the cross terms average out and
//      AVAR = AVAR_theta + (D^2 / (4 pi^2 tau^2)) sum_k (6 - 8 rho_k(m) + 2 rho_k(2m)) / k^2,
//    rho_k(d) = E[cos(2 pi k (theta[n+d] - theta[n]) / D)]. expected_avar takes rho = 0,
//    the dithered form: white angle noise Q^2 = D^2 / 12, i.e. D^2 / (4 tau^2) (Widrow's
//    quantization theorem). The white (Gaussian, independent) part of the increment has
//    variance s_d^2 = N^2 d tau0 + 2 Q^2, and other independent terms can only shrink the
//    characteristic function, so |rho_k(d)| <= exp(-2 pi^2 k^2 s_d^2 / D^2) and the
//    dithered form is off by at most (D^2 / (4 pi^2 tau^2)) sum_k (8 rho_k(m) + 2 rho_k(2m))
//    / k^2 with those bounds (quantizer_departure_bound; below 1e-100 of it once
//    s_1 > 2 D). The first samples, before the angle has spread, are not covered.
#include <optional>
#include <vector>

#include "gyronoise/core/coefficients.hpp"
#include "gyronoise/simulator/flicker_design.hpp"
#include "gyronoise/simulator/scenario.hpp"
#include "gyronoise/simulator/truth.hpp"

namespace gyronoise::simulator {

// --- each term alone --------------------------------------------------------------
double white_angle_avar(double q_rad, long m, double tau0);
double angle_random_walk_avar(double n_rad_per_sqrt_s, long m, double tau0);
/// Kasdin flicker with white variance Qd = 1 (per-sample units; independent of tau0).
double kasdin_flicker_avar_unit(long m);
/// B^2 * kasdin_flicker_avar_unit(m).
double flicker_avar(double b_rad_per_s, long m);
/// Exact E[OAVAR(m)] of unit Kasdin flicker started from rest at sample 0, over the
/// `samples` samples from `start` on (samples >= 2m): the stretch a record's segment sees.
/// Tends to kasdin_flicker_avar_unit(m) as start or samples / m grow.
double kasdin_flicker_record_oavar_unit(long m, long start, long samples);
/// The interval-average generator: K^2 tau / 3.
double rate_random_walk_avar(double k_rad_per_s15, long m, double tau0);
/// A point-sampled walk b[n+1] = b[n] + K sqrt(tau0) w[n]: K^2 tau / 3 + K^2 tau0^2 / (6 tau)
/// (its spurious white term; for the tests that show the exact generator avoids it).
double point_sampled_rate_random_walk_avar(double k_rad_per_s15, long m, double tau0);
double rate_ramp_avar(double r_rad_per_s2, long m, double tau0);
/// Unit-variance AR(1) with phi = exp(-lambda), lambda = tau0 / T > 0.
double ar1_avar_unit(double lambda, long m);
double gauss_markov_avar(const GaussMarkov& gm, long m, double tau0);
double sinusoid_avar(double amplitude_rad_per_s, double frequency_hz, long m, double tau0);
/// The dithered form D^2 / (4 tau^2) (see above).
double quantizer_avar(double step_rad, long m, double tau0);

// --- a stationary piece of a record -------------------------------------------------

/// Where a segment lies in a record whose exact flicker started from rest at sample 0.
struct KasdinRecordSpan {
  long start = 0;    ///< the segment's first sample in the record
  long samples = 0;  ///< the segment's length
};

/// Everything whose Allan variance a stationary segment sums.
struct ExpectedTerms {
  NoiseCoefficients coefficients{};  ///< Q as white angle noise, B as flicker, SI
  GaussMarkov gauss_markov{};
  double quantizer_step = 0.0;       ///< rad (real quantizer; dithered form, see above)
  std::vector<Sinusoid> sinusoids;   ///< phases ignored (averaged)
  /// The streaming flicker filter, when B was generated by it: its own exact AVAR is
  /// used instead of Kasdin's (empty = exact Kasdin flicker).
  std::optional<StreamingFlickerDesign> streaming_flicker;
  /// Exact (Kasdin) flicker generated from rest: the segment's place in its record. With
  /// it the flicker term is the expectation of the overlapping estimator over that
  /// stretch (kasdin_flicker_record_oavar_unit); without it, the stationary form.
  std::optional<KasdinRecordSpan> kasdin_record;
};

/// Sum of the terms' exact AVAR at averaging factor m >= 1, (rad/s)^2 (with
/// kasdin_record: the expected overlapping AVAR of that stretch, 2m <= its samples).
double expected_avar(const ExpectedTerms& terms, long m, double tau0);
/// Bound on |AVAR - expected_avar| from the real quantizer's dithered form, (rad/s)^2
/// (0 without a quantizer): what the white part of the angle's increments (N, Q) proves.
double quantizer_departure_bound(const ExpectedTerms& terms, long m, double tau0);
/// sqrt(expected_avar) at m = 1, 2, 4, ... <= max_m, with the quantizer's relative bound.
std::vector<ExpectedAdev> expected_adev_octaves(const ExpectedTerms& terms, double tau0, long max_m);

}  // namespace gyronoise::simulator
