#pragma once
// Shared by the fit tests (test_fit.cpp, test_fit_statistics.cpp): the tests' own,
// independent statement of which noise type a point of a five-term curve has.
#include "gyronoise/core/coefficients.hpp"
#include "gyronoise/core/noise_model.hpp"

namespace gyronoise::test {

/// alpha (S_y ~ f^alpha) of the term with the largest Allan variance at tau: Q white PM
/// (+2), N white FM (0), B flicker FM (-1), K random-walk FM (-2); R, which the Allan
/// family has no EDF for, as random-walk FM (-2).
inline int dominant_alpha(const NoiseCoefficients& c, double tau) {
  constexpr int alpha_of[5] = {2, 0, -1, -2, -2};
  int best = 0;
  double largest = -1.0;
  for (auto t : kAllTerms) {
    const double part = model::avar_term(t, c[t], tau);
    if (part > largest) largest = part, best = alpha_of[static_cast<int>(t)];
  }
  return best;
}

}  // namespace gyronoise::test
