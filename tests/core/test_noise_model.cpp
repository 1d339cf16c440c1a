// The closed-form five-term model: per-term forms, read-off points, variance sum.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "gyronoise/core/noise_model.hpp"

using namespace gyronoise;

TEST(NoiseModel, BiasInstabilityFactor) {
  EXPECT_NEAR(model::bias_instability_factor(), 0.664282, 1e-6);  // not the paper's 0.6648
}

TEST(NoiseModel, EachTermReadsOffAtItsIeeeTau) {
  // sigma(sqrt3) = Q, sigma(1) = N, sigma(3) = K, sigma(sqrt2) = R (IEEE Std 952 Annex C).
  for (auto t : {NoiseTerm::Q, NoiseTerm::N, NoiseTerm::K, NoiseTerm::R}) {
    const double tau = model::readoff_tau(t);
    EXPECT_NEAR(std::sqrt(model::avar_term(t, 0.37, tau)), 0.37, 1e-15) << symbol(t);
  }
  EXPECT_NEAR(std::sqrt(model::avar_term(NoiseTerm::B, 1.0, 123.0)), 0.664282, 1e-6);
}

TEST(NoiseModel, SlopesOnLogLog) {
  for (auto t : kAllTerms) {
    const double s = std::log(std::sqrt(model::avar_term(t, 1.0, 20.0)) /
                              std::sqrt(model::avar_term(t, 1.0, 10.0))) / std::log(2.0);
    EXPECT_NEAR(s, model::adev_slope(t), 1e-12) << symbol(t);
  }
}

TEST(NoiseModel, TermsAddInVarianceNotDeviation) {
  NoiseCoefficients c{.Q = 1e-5, .N = 2e-4, .B = 1e-4, .K = 3e-5, .R = 1e-7};
  const double tau = 7.0;
  double sum = 0.0;
  for (auto t : kAllTerms) sum += model::avar_term(t, c[t], tau);
  EXPECT_DOUBLE_EQ(model::avar(c, tau), sum);
  EXPECT_LT(model::adev(c, tau), std::sqrt(model::avar_term(NoiseTerm::N, c.N, tau)) +
                                     std::sqrt(model::avar_term(NoiseTerm::B, c.B, tau)));
}

TEST(NoiseModel, SeedPaperGyroMinimum) {
  // docs/theory.md s.5: N = 1.72 deg/sqrt(h), B = 18.89 deg/h, K = 102.28 deg/h^1.5 has its
  // ADEV minimum near 19.0 deg/h around tau ~ 105 s (no flat region).
  NoiseCoefficients c;
  c.N = from_conventional(NoiseTerm::N, 1.72);
  c.B = from_conventional(NoiseTerm::B, 18.89);
  c.K = from_conventional(NoiseTerm::K, 102.28);
  double best_tau = 0, best = 1e300;
  for (double tau = 1; tau < 1000; tau *= 1.001) {
    const double a = model::adev(c, tau);
    if (a < best) best = a, best_tau = tau;
  }
  EXPECT_NEAR(units::bias_to_deg_per_h(best), 19.0, 0.3);
  EXPECT_NEAR(best_tau, 105.0, 10.0);
}

TEST(NoiseModel, GaussMarkovLimits) {
  const GaussMarkov gm{.sigma = 0.01, .correlation_time = 50.0};
  // tau >> T: white with N^2 = 2 q^2 T.
  EXPECT_NEAR(model::avar_gauss_markov(gm, 1e6) * 1e6, 2 * 1e-4 * 50.0, 2e-4 * 50.0 * 1e-3);
  // tau << T: random walk with K^2 = 2 q^2 / T, sigma^2 = K^2 tau / 3 (1 - 3x/4 + O(x^2)).
  const double tau = 1e-3, x = tau / 50.0;
  EXPECT_NEAR(model::avar_gauss_markov(gm, tau) / (2 * 1e-4 / 50.0 * tau / 3.0), 1 - 0.75 * x, 1e-9);
  // continuity across the series switch-over at tau = T / 2
  EXPECT_NEAR(model::avar_gauss_markov(gm, 25.0 * (1 - 1e-12)) / model::avar_gauss_markov(gm, 25.0),
              1.0, 1e-11);
}
