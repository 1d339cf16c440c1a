// The selection-corrected value of an unresolved term (fit_selection_adjusted.cpp).
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <vector>

#include <boost/math/distributions/normal.hpp>
#include <boost/random/mersenne_twister.hpp>
#include <boost/random/normal_distribution.hpp>

#include "fit_selection_adjusted.hpp"

namespace {
using gyronoise::analysis::fit_detail::selection_adjusted_value;

/// The same value, sqrt(E_c[a]) under phi((a_hat - a) / s) / Phi((a - c s) / s) on
/// a >= 0, by another route: the midpoint rule in mu = a / s on a grid fine enough that
/// its error is far below 1e-9, Boost's normal distribution in place of erfc.
double brute_force(double value, double z, double c) {
  const boost::math::normal normal;
  const double s = value * value / z;
  const int steps = 200'000;
  const double top = z + 14.0, h = top / steps;
  double num = 0.0, den = 0.0;
  for (int i = 0; i < steps; ++i) {
    const double mu = (i + 0.5) * h;
    const double w = std::exp(-0.5 * (z - mu) * (z - mu)) / boost::math::cdf(normal, mu - c);
    num += mu * w;
    den += w;
  }
  return std::sqrt(s * num / den);
}

TEST(SelectionAdjusted, EqualsTheConditionalMeanByAnotherQuadrature) {
  for (double c : {0.5, 1.0, 1.5}) {
    for (double z : {0.9, 1.0, 1.3, 1.7, 1.99}) {
      const double value = 3.7e-5;
      const double expected = brute_force(value, z, c);
      EXPECT_NEAR(selection_adjusted_value(value, z, c), expected, 1e-9 * expected) << "z " << z << " c " << c;
    }
  }
}

TEST(SelectionAdjusted, ShrinksTheEstimateAndGrowsWithIt) {
  // For one se(a) = s (here 1), a larger estimate a_hat = u s gives a larger corrected
  // value, always below the estimate sqrt(u) (the selection inflates it), and the
  // correction fades far above the threshold, where the selection excluded almost
  // nothing of the likelihood: at u = 8 it is below 0.1 % (Phi(8 - 1) leaves 1e-12 out).
  // The value scales as a coefficient does.
  double previous = 0.0;
  for (double u : {1.0, 1.2, 1.4, 1.6, 1.8, 1.99, 3.0, 8.0}) {
    const double adjusted = selection_adjusted_value(std::sqrt(u), u, 1.0);
    std::cout << "u " << u << ": corrected / estimate " << adjusted / std::sqrt(u) << "\n";
    EXPECT_LT(adjusted, std::sqrt(u)) << u;
    EXPECT_GT(adjusted, previous) << u;
    previous = adjusted;
    EXPECT_NEAR(selection_adjusted_value(1e-6 * std::sqrt(u), u, 1.0) / (1e-6 * adjusted), 1.0, 1e-12) << u;
  }
  EXPECT_GT(previous / std::sqrt(8.0), 0.999);
}

TEST(SelectionAdjusted, ReducesTheSelectionsBiasOnTheModelItAssumes) {
  // a_hat ~ N(a, s^2), s known, kept when a_hat / s >= 1, at a = 1.15 s (the median z of
  // K on the 2 h consumer gyro, docs/validation.md): over the kept draws the estimate
  // c = sqrt(a_hat) is biased up (the winner's curse), the corrected value less:
  // integrating over the kept a_hat (a separate quadrature, done when this test was
  // written) gives +25.3 % and +16.6 %, standard deviations 0.21 and 0.21 of the truth.
  // 20,000 draws keep about 11,200: each mean's MC standard error is below 0.25 % of
  // the truth, and the difference of the two (paired) far less, so the bands below (the
  // raw bias above 20 %, the corrected one at least 5 points lower and below 20 %) sit
  // more than 12 standard errors from those values.
  boost::random::mt19937 gen(20261222u);
  boost::random::normal_distribution<double> draw(1.15, 1.0);
  double raw = 0.0, adjusted = 0.0;
  int kept = 0;
  for (int i = 0; i < 20'000; ++i) {
    const double u = draw(gen);  // a_hat / s with s = 1
    if (u < 1.0) continue;
    ++kept;
    raw += std::sqrt(u);
    adjusted += selection_adjusted_value(std::sqrt(u), u, 1.0);
  }
  const double truth = std::sqrt(1.15);
  const double raw_bias = raw / kept / truth - 1.0, adjusted_bias = adjusted / kept / truth - 1.0;
  std::cout << "kept " << kept << ": raw bias " << 100.0 * raw_bias << " %, corrected " << 100.0 * adjusted_bias
            << " %\n";
  EXPECT_GT(raw_bias, 0.20);
  EXPECT_LT(adjusted_bias, raw_bias - 0.05);
  EXPECT_LT(std::fabs(adjusted_bias), 0.20);
}

}  // namespace
