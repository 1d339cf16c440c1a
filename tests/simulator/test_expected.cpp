// The exact expected AVAR forms against independent evaluations: quadrature of the
// spectral form, direct autocovariance sums, phase averages and the continuous limits.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include <boost/math/quadrature/gauss_kronrod.hpp>

#include "gyronoise/core/noise_model.hpp"
#include "gyronoise/simulator/expected.hpp"

using namespace gyronoise;
using namespace gyronoise::simulator;

namespace {

// (2 / m^2) int_0^{1/2} sin^4(pi m v) / sin^3(pi v) dv by Gauss-Kronrod (Boost.Math) on
// each of the m half-periods of the numerator, where the integrand is smooth.
double flicker_by_quadrature(long m) {
  const double pi = std::numbers::pi;
  auto f = [&](double v) {
    const double a = std::sin(pi * static_cast<double>(m) * v), b = std::sin(pi * v);
    return b == 0.0 ? 0.0 : a * a * a * a / (b * b * b);
  };
  double integral = 0.0;
  for (long j = 0; j < m; ++j) {
    const double lo = 0.5 * static_cast<double>(j) / static_cast<double>(m);
    const double hi = 0.5 * static_cast<double>(j + 1) / static_cast<double>(m);
    integral += boost::math::quadrature::gauss_kronrod<double, 61>::integrate(f, lo, hi, 10, 1e-14);
  }
  return 2.0 / static_cast<double>(m * m) * integral;
}

// (1/m^2) sum_k R(k) (phi^k - 1) in long double with expm1 per term: the AR(1) reference.
double ar1_direct(double lambda, long m) {
  long double s = 0;
  for (long k = 1; k <= 2 * m - 1; ++k) {
    const long double r = k <= m ? 2.0L * m - 3.0L * k : -(2.0L * m - k);
    s += r * std::expm1(-static_cast<long double>(k) * lambda);
  }
  return static_cast<double>(s / (static_cast<long double>(m) * m));
}

}  // namespace

TEST(ExpectedAvar, KasdinFlickerMatchesSpectralQuadrature) {
  for (long m : {1L, 2L, 3L, 4L, 7L, 16L, 33L}) {
    EXPECT_NEAR(kasdin_flicker_avar_unit(m) / flicker_by_quadrature(m), 1.0, 1e-11) << "m=" << m;
  }
}

// docs/theory.md s.2: ADEV / plateau = 1.2011 (m=1), 1.0247 (4), 1.0077 (8), 1.0023 (16),
// 1.0006 (32); m = 1 is exactly 1/sqrt(ln 2).
TEST(ExpectedAvar, KasdinFlickerSmallMRatiosAndPlateau) {
  const double plateau = 2.0 * std::log(2.0) / std::numbers::pi;
  auto ratio = [&](long m) { return std::sqrt(kasdin_flicker_avar_unit(m) / plateau); };
  EXPECT_NEAR(kasdin_flicker_avar_unit(1), 2.0 / std::numbers::pi, 1e-15);
  EXPECT_NEAR(ratio(1), 1.0 / std::sqrt(std::log(2.0)), 1e-14);
  EXPECT_NEAR(ratio(4), 1.0247, 5e-5);
  EXPECT_NEAR(ratio(8), 1.0077, 5e-5);
  EXPECT_NEAR(ratio(16), 1.0023, 5e-5);
  EXPECT_NEAR(ratio(32), 1.0007, 5e-5);
  EXPECT_NEAR(ratio(4096), 1.0, 1e-6);
  // The plateau in the IEEE model: B^2 flicker_avar -> (0.66428 B)^2.
  EXPECT_NEAR(std::sqrt(flicker_avar(2.0, 1 << 14)), 2.0 * model::bias_instability_factor(), 1e-8);
}

TEST(ExpectedAvar, Ar1ClosedFormMatchesDirectSumOnBothBranches) {
  for (double lambda : {1e-9, 1e-6, 1e-3, 0.1, 1.0, 5.0})
    for (long m : {1L, 2L, 3L, 10L, 99L, 1000L, 20000L}) {
      const double ref = ar1_direct(lambda, m);
      EXPECT_NEAR(ar1_avar_unit(lambda, m) / ref, 1.0, 1e-9) << "lambda=" << lambda << " m=" << m;
    }
  EXPECT_NEAR(ar1_avar_unit(0.3, 1), 1.0 - std::exp(-0.3), 1e-15);  // AVAR(1) = sigma^2 (1 - phi)
}

// Cross-checks against core/noise_model.hpp: for tau >> T the discrete and continuous
// forms both tend to 2 q^2 T / tau; for tau << T the AR(1) is a point-sampled random
// walk with K^2 = 2 q^2 / T (up to O(m tau0 / T)).
TEST(ExpectedAvar, GaussMarkovLimits) {
  const double tau0 = 0.01;
  const GaussMarkov gm{2e-3, 1.0};  // T = 100 samples
  const long m_long = 1000000;
  EXPECT_NEAR(gauss_markov_avar(gm, m_long, tau0) / model::avar_gauss_markov(gm, m_long * tau0), 1.0, 1e-4);
  const GaussMarkov slow{2e-3, 1e6};
  const double k = std::sqrt(2.0) * slow.sigma / std::sqrt(slow.correlation_time);
  for (long m : {1L, 10L}) {
    EXPECT_NEAR(gauss_markov_avar(slow, m, tau0) / point_sampled_rate_random_walk_avar(k, m, tau0), 1.0, 1e-6);
  }
  EXPECT_EQ(gauss_markov_avar({0.0, 0.0}, 5, tau0), 0.0);
}

// Phase average of the exact window statistic of a sampled sinusoid: the mean of
// (ybar_1 - ybar_0)^2 / 2 over 720 equally spaced phases is exact for this degree-2
// trigonometric polynomial in the phase.
TEST(ExpectedAvar, SinusoidMatchesPhaseAverageAndAliases) {
  const double tau0 = 0.01, amplitude = 0.7;
  for (double f : {3.3, 35.0, 65.0, 137.0})
    for (long m : {1L, 2L, 5L, 16L}) {
      double sum = 0.0;
      const int phases = 720;
      for (int p = 0; p < phases; ++p) {
        const double phi = 2.0 * std::numbers::pi * p / phases;
        double d = 0.0;
        for (long i = 0; i < 2 * m; ++i)
          d += (i < m ? -1.0 : 1.0) * amplitude * std::sin(2.0 * std::numbers::pi * f * static_cast<double>(i) * tau0 + phi);
        d /= static_cast<double>(m);
        sum += 0.5 * d * d;
      }
      EXPECT_NEAR(sinusoid_avar(amplitude, f, m, tau0), sum / phases, 1e-12) << "f=" << f << " m=" << m;
    }
  // 65 Hz at 100 Hz is 35 Hz.
  for (long m : {1L, 3L, 8L}) EXPECT_NEAR(sinusoid_avar(1.0, 65.0, m, tau0), sinusoid_avar(1.0, 35.0, m, tau0), 1e-15);
  EXPECT_EQ(sinusoid_avar(1.0, 100.0, 4, tau0), 0.0);  // f = fs: constant samples
}

TEST(ExpectedAvar, SumOfTermsAndClosedForms) {
  const double tau0 = 0.005;
  ExpectedTerms t;
  t.coefficients = {1e-6, 2e-5, 3e-5, 4e-6, 5e-7};
  t.gauss_markov = {1e-4, 2.0};
  t.quantizer_step = 1e-6;
  t.sinusoids.push_back({12.0, 1e-3, 0.4});
  for (long m : {1L, 8L, 1000L}) {
    const double tau = static_cast<double>(m) * tau0;
    const double sum = 3 * 1e-12 / (tau * tau) + 4e-10 / tau + 9e-10 * kasdin_flicker_avar_unit(m) +
                       16e-12 * tau / 3 + 25e-14 * tau * tau / 2 + gauss_markov_avar(t.gauss_markov, m, tau0) +
                       1e-12 / (4 * tau * tau) + sinusoid_avar(1e-3, 12.0, m, tau0);
    EXPECT_NEAR(expected_avar(t, m, tau0) / sum, 1.0, 1e-14);
  }
  const auto curve = expected_adev_octaves(t, tau0, 100);
  ASSERT_EQ(curve.size(), 7u);  // 1 .. 64
  EXPECT_EQ(curve.back().m, 64);
  EXPECT_DOUBLE_EQ(curve.back().tau_s, 64.0 * tau0);
  EXPECT_DOUBLE_EQ(curve.back().adev, std::sqrt(expected_avar(t, 64, tau0)));
}

// The closed form (digamma sums) against the direct O(m) sum of positive terms it
// evaluates, over small, octave and odd m.
TEST(ExpectedAvar, KasdinClosedFormMatchesDirectSum) {
  auto direct = [](long m) {
    const long double md = m, a0 = md * (2 * md * md + 1) / 3;
    long double s = 0;
    for (long k = 1; k <= 2 * m - 2; ++k) {
      const long double kd = k;
      long double drop = 0.5L * kd * (2 * md * kd + 1 - kd * kd);
      if (k >= m) drop += (2.0L / 3) * (kd - md + 1) * (kd - md) * (kd - md - 1);
      s += drop / (4 * kd * kd - 1);
    }
    const long double pi = std::numbers::pi_v<long double>;
    return static_cast<double>(((8 / pi) * s + (4 / pi) * a0 / (4 * md - 3)) / (2 * md * md));
  };
  for (long m : {1L, 2L, 3L, 5L, 8L, 33L, 64L, 1000L, 4097L, 65536L, 1000003L})
    EXPECT_NEAR(kasdin_flicker_avar_unit(m) / direct(m), 1.0, 1e-12) << "m=" << m;
}

// The real quantizer's dithered-form bound (expected.hpp): with no white increment at all
// (every rho = 1) it is (8 + 2) (pi^2 / 6) / pi^2 = 10/6 of the dithered AVAR D^2 / (4 tau^2)
// (no guarantee); it is continuous where gaussian_zeta2 switches from its small-x form
// to the series (x = 2 pi^2 s^2 / D^2 = 0.1); it is negligible for a self-dithered axis
// (tactical_grade's 0.42 arcsec step per sample against D = 0.1 arcsec); and it agrees
// with the direct series sum_k exp(-x k^2) / k^2 (10^5 terms) where the angle moves less
// than D per sample.
TEST(ExpectedAvar, QuantizerDepartureBound) {
  const double pi = std::numbers::pi, d = 1e-6, tau0 = 0.01;
  ExpectedTerms t;
  t.quantizer_step = d;
  EXPECT_NEAR(quantizer_departure_bound(t, 1, tau0) / quantizer_avar(d, 1, tau0), 10.0 / 6.0, 1e-14);
  EXPECT_EQ(quantizer_departure_bound(ExpectedTerms{}, 1, tau0), 0.0);
  // x(lag) = 2 pi^2 N^2 lag tau0 / D^2: put x(1) on either side of 0.1.
  const auto with_x = [&](double x) {
    ExpectedTerms u = t;
    u.coefficients.N = std::sqrt(x * d * d / (2 * pi * pi * tau0));
    return quantizer_departure_bound(u, 1, tau0);
  };
  EXPECT_NEAR(with_x(0.1 * (1 - 1e-12)) / with_x(0.1 * (1 + 1e-12)), 1.0, 1e-10);
  const auto direct = [&](double x) {
    double sum = 0.0;
    for (int k = 100000; k >= 1; --k) sum += std::exp(-x * k * k) / (static_cast<double>(k) * k);
    return sum;
  };
  for (double x : {0.01, 0.0999, 0.5, 3.0}) {
    const double expected = d * d / (4 * pi * pi * tau0 * tau0) * (8 * direct(x) + 2 * direct(2 * x));
    EXPECT_NEAR(with_x(x) / expected, 1.0, 1e-9) << "x=" << x;
  }
  ExpectedTerms tactical;
  tactical.quantizer_step = 0.1 / 3600 * pi / 180;              // 0.1 arcsec
  tactical.coefficients.N = 0.1 * pi / 180 / 60;                // 0.1 deg/sqrt(h)
  EXPECT_LT(quantizer_departure_bound(tactical, 1, 1.0 / 200) / quantizer_avar(tactical.quantizer_step, 1, 1.0 / 200),
            1e-100);
}
