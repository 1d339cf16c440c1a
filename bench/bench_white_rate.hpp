#pragma once
// The record bench_allan and bench_python_reference time: 1e7 white rate samples at
// 100 Hz (0.1 rad/s rms on a 0.02 rad/s bias), drawn once per program from a fixed seed,
// so the two programs (and bench/python_vs_cpp.py beside them) time the same samples.
#include <boost/random/mersenne_twister.hpp>
#include <boost/random/normal_distribution.hpp>
#include <cstddef>
#include <vector>

namespace gyronoise::bench {

inline constexpr std::size_t kWhiteRateSamples = 10'000'000;
inline constexpr double kWhiteRateTau0 = 0.01;  // s (100 Hz)

/// The samples (rad/s), made on the first call.
inline const std::vector<double>& white_rate() {
  static const std::vector<double> y = [] {
    boost::random::mt19937 gen(20240611u);
    boost::random::normal_distribution<double> normal(0.02, 0.1);
    std::vector<double> v(kWhiteRateSamples);
    for (auto& s : v) s = normal(gen);
    return v;
  }();
  return y;
}

}  // namespace gyronoise::bench
