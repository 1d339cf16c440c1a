#pragma once
// Phase series for the noise-identification tests: unit white noise and its running
// sum, from a fixed-seed Boost.Random engine.
#include <cstddef>
#include <vector>

#include <boost/random/mersenne_twister.hpp>
#include <boost/random/normal_distribution.hpp>

namespace gyronoise::test {

using Rng = boost::random::mt19937_64;

/// n samples of unit white noise.
inline std::vector<double> white(long n, Rng& rng) {
  boost::random::normal_distribution<double> normal(0.0, 1.0);
  std::vector<double> w(static_cast<std::size_t>(n));
  for (auto& v : w) v = normal(rng);
  return w;
}

/// The running sum x[0] = 0, x[i + 1] = x[i] + y[i] (rate to phase, one level down).
inline std::vector<double> integrate(const std::vector<double>& y) {
  std::vector<double> x(y.size() + 1, 0.0);
  for (std::size_t i = 0; i < y.size(); ++i) x[i + 1] = x[i] + y[i];
  return x;
}

}  // namespace gyronoise::test
