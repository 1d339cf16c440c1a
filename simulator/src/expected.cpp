#include "gyronoise/simulator/expected.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include <boost/math/quadrature/gauss.hpp>
#include <boost/math/special_functions/digamma.hpp>
#include <boost/math/special_functions/gamma.hpp>

#include "gyronoise/core/error.hpp"

namespace gyronoise::simulator {
namespace {

constexpr double kPi = std::numbers::pi;

/// Neumaier's compensated sum: the O(m) sums below reach 10^7 terms.
struct CompensatedSum {
  double sum = 0.0, carry = 0.0;
  void add(double v) {
    const double t = sum + v;
    carry += std::fabs(sum) >= std::fabs(v) ? (sum - t) + v : (v - t) + sum;
    sum = t;
  }
  double value() const { return sum + carry; }
};

double tau_of(long m, double tau0) { return static_cast<double>(m) * tau0; }

/// Power sum S_p(n) = sum_{k=1}^n k^p by Faulhaber's formula with the Bernoulli numbers
/// B_j^+ (B_1 = +1/2), in long double; p <= 11.
long double power_sum(int p, long double n) {
  static constexpr long double bernoulli[] = {1.0L, 0.5L, 1.0L / 6, 0.0L, -1.0L / 30, 0.0L,
                                              1.0L / 42, 0.0L, -1.0L / 30, 0.0L, 5.0L / 66, 0.0L};
  long double sum = 0.0L, binom = 1.0L;  // C(p+1, j)
  for (int j = 0; j <= p; ++j) {
    sum += binom * bernoulli[j] * std::pow(n, static_cast<long double>(p + 1 - j));
    binom = binom * (p + 1 - j) / (j + 1);
  }
  return sum / (p + 1);
}

/// M_j = sum_{k=1}^{2m-1} R(k) k^j for the weights R of ar1_avar_unit:
/// 4m S_j(m) - 4 S_{j+1}(m) - 2m S_j(2m-1) + S_{j+1}(2m-1).
long double weight_moment(int j, long m) {
  const long double md = static_cast<long double>(m), top = 2.0L * md - 1.0L;
  return 4.0L * md * power_sum(j, md) - 4.0L * power_sum(j + 1, md) - 2.0L * md * power_sum(j, top) +
         power_sum(j + 1, top);
}

}  // namespace

double white_angle_avar(double q, long m, double tau0) {
  const double tau = tau_of(m, tau0);
  return 3.0 * q * q / (tau * tau);
}

double angle_random_walk_avar(double n, long m, double tau0) { return n * n / tau_of(m, tau0); }

namespace {

/// sum_{k=1}^{n} 1/(2k - 1) = (psi(n + 1/2) - psi(1/2)) / 2 (Boost.Math digamma).
double odd_harmonic(long n) {
  if (n <= 0) return 0.0;
  return 0.5 * (boost::math::digamma(static_cast<double>(n) + 0.5) - boost::math::digamma(0.5));
}

/// sum_{k=a}^{b} D(k) / (4k^2 - 1) for the cubic D(k) = c3 k^3 + c2 k^2 + c1 k + c0, in
/// closed form: D / (4k^2 - 1) = q1 k + q0 + (r1 k + r0) / (4k^2 - 1) (polynomial
/// division), with k / (4k^2 - 1) = [1/(2k-1) + 1/(2k+1)] / 4 (odd harmonic sums) and
/// 1 / (4k^2 - 1) = [1/(2k-1) - 1/(2k+1)] / 2 (telescoping).
double rational_sum(double c3, double c2, double c1, double c0, long a, long b) {
  if (b < a) return 0.0;
  const double q1 = c3 / 4.0, q0 = c2 / 4.0, r1 = c1 + q1, r0 = c0 + q0;
  const double ad = static_cast<double>(a), bd = static_cast<double>(b), count = bd - ad + 1.0;
  const double polynomial = q1 * 0.5 * (ad + bd) * count + q0 * count;
  const double minus = odd_harmonic(b) - odd_harmonic(a - 1);  // sum 1/(2k-1)
  const double plus = odd_harmonic(b + 1) - odd_harmonic(a);   // sum 1/(2k+1)
  return polynomial + 0.25 * r1 * (minus + plus) + 0.5 * r0 * (1.0 / (2.0 * ad - 1.0) - 1.0 / (2.0 * bd + 1.0));
}

}  // namespace

double kasdin_flicker_avar_unit(long m) {
  GYRONOISE_EXPECTS(m >= 1);
  // See expected.hpp: with D(k) = A(0) - A(k) for the triangular weights,
  //   k <= m:      D(k) = (-k^3 + 2m k^2 + k) / 2
  //   m <= k:      D(k) + (2/3)((k - m)^3 - (k - m)) = k^3/6 - m k^2 + (2m^2 - 1/6) k + (2/3)(m - m^3)
  // and the sum over k in [1, 2m - 2] of D(k) / (4k^2 - 1) is done in closed form (O(1)
  // in m; checked against the direct sum and the spectral quadrature in the tests).
  const double md = static_cast<double>(m);
  const double a0 = md * (2.0 * md * md + 1.0) / 3.0;
  const double low = rational_sum(-0.5, md, 0.5, 0.0, 1, m - 1);
  const double high = rational_sum(1.0 / 6.0, -md, 2.0 * md * md - 1.0 / 6.0, (2.0 / 3.0) * (md - md * md * md), m, 2 * m - 2);
  const double total = (8.0 / kPi) * (low + high) + (4.0 / kPi) * a0 / (4.0 * md - 3.0);
  return total / (2.0 * md * md);
}

double flicker_avar(double b, long m) { return b * b * kasdin_flicker_avar_unit(m); }

namespace {

/// H(s) = sum_{k=0}^{s} h[k] = Gamma(s + 3/2) / (Gamma(3/2) Gamma(s + 1)), the prefix sums
/// of the Kasdin taps (the coefficients of (1 - z)^(-3/2)), for real s > -1: analytic
/// there, with its nearest singularity at s = -3/2. Small integers from a table (the
/// recurrence H(s) = H(s - 1) (s + 1/2) / s in long double); from x = s + 1 >= 64 the
/// asymptotic series Gamma(x + 1/2) / Gamma(x) = sqrt(x) sum_k c_k x^-k (from the
/// Bernoulli-polynomial expansion of ln Gamma), whose first omitted term is below 1e-18
/// there; Boost's tgamma_delta_ratio in between (not reached by the sums below).
double kasdin_prefix(double s) {
  constexpr double kGammaThreeHalves = 0.886226925452758013649;  // sqrt(pi) / 2
  constexpr int kTable = 64;
  static const std::array<double, kTable> table = [] {
    std::array<double, kTable> h{};
    long double v = 1.0L;
    for (int k = 0; k < kTable; ++k) {
      if (k > 0) v = v * (k + 0.5L) / k;
      h[static_cast<std::size_t>(k)] = static_cast<double>(v);
    }
    return h;
  }();
  const double x = s + 1.0;
  if (x >= kTable) {
    static constexpr double c[] = {1.0, -1.0 / 8, 1.0 / 128, 5.0 / 1024, -21.0 / 32768, -399.0 / 262144,
                                   869.0 / 4194304, 39325.0 / 33554432};
    const double u = 1.0 / x;
    double series = 0.0;
    for (int k = 7; k >= 0; --k) series = series * u + c[k];
    return std::sqrt(x) * series / kGammaThreeHalves;
  }
  if (s >= 0.0 && s == std::floor(s)) return table[static_cast<std::size_t>(s)];
  return 1.0 / (kGammaThreeHalves * boost::math::tgamma_delta_ratio(x, 0.5));
}

/// sum_{t=lo}^{hi} f(t) for an f analytic on [lo - 1, inf) whose nearest singularity is
/// at `singular` < lo (the only place where it varies fast). The points within kDirect
/// of the singularity are summed directly; the rest by the midpoint Euler-Maclaurin
/// formula, sum_{t=a}^{b} f(t) = int_{a-1/2}^{b+1/2} f - (f'(b+1/2) - f'(a-1/2)) / 24 +
/// O(f'''), whose first omitted term is ~1e-3 / kDirect^4 of the sum. The integral is
/// Gauss-Legendre over panels that double their distance from the singularity (each
/// panel's Bernstein ellipse then has rho = 3 + sqrt(8): 12 nodes leave ~1e-18).
template <class F>
double smooth_sum(const F& f, long lo, long hi, double singular) {
  constexpr long kDirect = 512;
  CompensatedSum sum;
  const long direct_end = std::min(hi, std::max(lo, static_cast<long>(std::ceil(singular)) + kDirect));
  for (long t = lo; t <= direct_end; ++t) sum.add(f(static_cast<double>(t)));
  if (direct_end >= hi) return sum.value();
  const double from = static_cast<double>(direct_end) + 0.5, to = static_cast<double>(hi) + 0.5;
  using Rule = boost::math::quadrature::gauss<double, 12>;
  for (double a = from; a < to;) {
    const double b = std::min(to, singular + 2.0 * (a - singular));
    sum.add(Rule::integrate(f, a, b));
    a = b;
  }
  const auto slope = [&](double x) { return (f(x + 1.0) - f(x - 1.0)) / 2.0; };  // error f'''/6
  sum.add(-(slope(to) - slope(from)) / 24.0);
  return sum.value();
}

}  // namespace

double kasdin_flicker_record_oavar_unit(long m, long start, long samples) {
  GYRONOISE_EXPECTS(m >= 1 && start >= 0 && samples >= 2 * m);
  // The window at sample i (i .. i + 2m - 1) has m (ybar_1 - ybar_0) = sum_j G(t) w[j] with
  // t = i + 2m - 1 - j in [0, i + 2m - 1] and G(t) = H(t) - 2 H(t - m) + H(t - 2m) (H = 0
  // below 0), so E = sum_{t < i + 2m} G(t)^2. Averaged over the W = samples - 2m + 1
  // windows i in [start, end - 2m] (end = start + samples, L = start + 2m):
  //   mean E = sum_{t < L} G(t)^2 + (1/W) sum_{t=L}^{end-1} G(t)^2 (end - t).
  // Each piece between the points where a term of G begins (0, m, 2m) is analytic.
  const double md = static_cast<double>(m);
  const long end = start + samples, first_full = start + 2 * m;
  const double windows = static_cast<double>(samples - 2 * m + 1), end_d = static_cast<double>(end);
  const auto g = [md](double t, int terms) {
    double v = kasdin_prefix(t);
    if (terms > 1) v -= 2.0 * kasdin_prefix(t - md);
    if (terms > 2) v += kasdin_prefix(t - 2.0 * md);
    return v;
  };
  const auto squared = [&g](int terms) {
    return [&g, terms](double t) {
      const double v = g(t, terms);
      return v * v;
    };
  };
  const auto weighted = [&](double t) {
    const double v = g(t, 3);
    return v * v * (end_d - t) / windows;
  };
  CompensatedSum total;
  total.add(smooth_sum(squared(1), 0, m - 1, -1.5));
  total.add(smooth_sum(squared(2), m, 2 * m - 1, md - 1.5));
  if (start > 0) total.add(smooth_sum(squared(3), 2 * m, first_full - 1, 2.0 * md - 1.5));
  total.add(smooth_sum(weighted, first_full, end - 1, 2.0 * md - 1.5));
  return total.value() / (2.0 * md * md);
}

double rate_random_walk_avar(double k, long m, double tau0) { return k * k * tau_of(m, tau0) / 3.0; }

double point_sampled_rate_random_walk_avar(double k, long m, double tau0) {
  const double tau = tau_of(m, tau0);
  return k * k * tau / 3.0 + k * k * tau0 * tau0 / (6.0 * tau);
}

double rate_ramp_avar(double r, long m, double tau0) {
  const double tau = tau_of(m, tau0);
  return r * r * tau * tau / 2.0;
}

double ar1_avar_unit(double lambda, long m) {
  GYRONOISE_EXPECTS(m >= 1 && lambda > 0.0);
  const double md = static_cast<double>(m);
  const double a = -std::expm1(-lambda);  // 1 - phi
  if (md * lambda >= 1e-2) {
    // Closed form (expected.hpp); its cancellation costs ~eps / (m lambda)^2 <= 1e-12.
    const double big_p = -std::expm1(-md * lambda);  // 1 - phi^m
    const double num = md * (2.0 - a) * a - 2.0 * (1.0 - a) * big_p - (1.0 - a) * big_p * big_p;
    return num / (a * a * md * md);
  }
  // Taylor series of sum_k R(k) (e^{-k lambda} - 1) = sum_j (-lambda)^j M_j / j!: the
  // j-th term is ~ (2 m lambda)^(j-1) / j! of the first, so 10 terms leave < 1e-20
  // relative at m lambda < 0.01. O(1) in m.
  long double sum = 0.0L, factor = 1.0L;
  for (int j = 1; j <= 10; ++j) {
    factor *= -static_cast<long double>(lambda) / j;
    sum += factor * weight_moment(j, m);
  }
  return static_cast<double>(sum / (static_cast<long double>(md) * md));
}

double gauss_markov_avar(const GaussMarkov& gm, long m, double tau0) {
  if (gm.sigma == 0.0) return 0.0;
  GYRONOISE_EXPECTS(gm.correlation_time > 0.0);
  const double lambda = tau0 / gm.correlation_time;
  if (lambda > 700.0) return gm.sigma * gm.sigma / static_cast<double>(m);  // phi = 0: white
  return gm.sigma * gm.sigma * ar1_avar_unit(lambda, m);
}

double sinusoid_avar(double amplitude, double frequency_hz, long m, double tau0) {
  // Reduce f tau0 and m f tau0 modulo 1 first (both sines have period 1 in them) so that
  // large m or f lose no accuracy.
  const double v = std::fmod(frequency_hz * tau0, 1.0);
  const double s1 = std::sin(kPi * v);
  if (s1 == 0.0) return 0.0;  // f a multiple of fs: the samples are constant
  const double mv = std::fmod(static_cast<double>(m) * v, 1.0);
  const double sm = std::sin(kPi * mv);
  const double md = static_cast<double>(m);
  return amplitude * amplitude * sm * sm * sm * sm / (md * md * s1 * s1);
}

double quantizer_avar(double step, long m, double tau0) { return white_angle_avar(step / std::sqrt(12.0), m, tau0); }

namespace {

double flicker_avar_unit(const ExpectedTerms& t, long m) {
  if (t.streaming_flicker) return streaming_flicker_avar_unit(*t.streaming_flicker, m);
  if (t.kasdin_record) return kasdin_flicker_record_oavar_unit(m, t.kasdin_record->start, t.kasdin_record->samples);
  return kasdin_flicker_avar_unit(m);
}

}  // namespace

double expected_avar(const ExpectedTerms& t, long m, double tau0) {
  GYRONOISE_EXPECTS(m >= 1 && tau0 > 0.0);
  const NoiseCoefficients& c = t.coefficients;
  double avar = 0.0;
  if (c.Q > 0.0) avar += white_angle_avar(c.Q, m, tau0);
  if (c.N > 0.0) avar += angle_random_walk_avar(c.N, m, tau0);
  if (c.B > 0.0) {
    avar += c.B * c.B * flicker_avar_unit(t, m);
  }
  if (c.K > 0.0) avar += rate_random_walk_avar(c.K, m, tau0);
  if (c.R > 0.0) avar += rate_ramp_avar(c.R, m, tau0);
  avar += gauss_markov_avar(t.gauss_markov, m, tau0);
  if (t.quantizer_step > 0.0) avar += quantizer_avar(t.quantizer_step, m, tau0);
  for (const Sinusoid& s : t.sinusoids) avar += sinusoid_avar(s.amplitude, s.frequency_hz, m, tau0);
  return avar;
}

namespace {

/// sum_{k>=1} exp(-x k^2) / k^2 for x >= 0. Small x: pi^2/6 - sqrt(pi x) + x/2, from
/// integrating -sum_k exp(-x k^2) = (1 - sqrt(pi / x)) / 2 + O(exp(-pi^2 / x)) (Poisson
/// summation); the omitted part is < 1e-40 at x < 0.1. Else the series (< 60 terms).
double gaussian_zeta2(double x) {
  if (x < 0.1) return kPi * kPi / 6.0 - std::sqrt(kPi * x) + x / 2.0;
  double sum = 0.0;
  for (int k = 1; k <= 60; ++k) {
    const double term = std::exp(-x * k * k) / (static_cast<double>(k) * k);
    sum += term;
    if (term < 1e-18 * sum) break;
  }
  return sum;
}

}  // namespace

double quantizer_departure_bound(const ExpectedTerms& terms, long m, double tau0) {
  const double d = terms.quantizer_step;
  if (d <= 0.0) return 0.0;
  GYRONOISE_EXPECTS(m >= 1 && tau0 > 0.0);
  const NoiseCoefficients& c = terms.coefficients;
  const auto exponent = [&](long lag) {  // 2 pi^2 s_d^2 / D^2, s_d^2 = N^2 d tau0 + 2 Q^2
    const double s2 = c.N * c.N * static_cast<double>(lag) * tau0 + 2.0 * c.Q * c.Q;
    return 2.0 * kPi * kPi * s2 / (d * d);
  };
  const double tau = tau_of(m, tau0);
  const double sum = 8.0 * gaussian_zeta2(exponent(m)) + 2.0 * gaussian_zeta2(exponent(2 * m));
  return d * d / (4.0 * kPi * kPi * tau * tau) * sum;
}

std::vector<ExpectedAdev> expected_adev_octaves(const ExpectedTerms& terms, double tau0, long max_m) {
  std::vector<ExpectedAdev> curve;
  for (long m = 1; m <= max_m; m *= 2) {
    const double avar = expected_avar(terms, m, tau0), bound = quantizer_departure_bound(terms, m, tau0);
    curve.push_back({.tau_s = tau_of(m, tau0),
                     .m = m,
                     .adev = std::sqrt(avar),
                     .quantizer_bound = bound > 0.0 ? bound / avar : 0.0});  // avar >= D^2/(4 tau^2) > 0
    if (m > max_m / 2) break;  // no overflow for max_m near LONG_MAX
  }
  return curve;
}

}  // namespace gyronoise::simulator
