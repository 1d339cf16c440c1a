#pragma once
// R's default random numbers, to regenerate the data of the R package changepoint's
// published examples (tests/testthat/test-examples.R): set.seed(s) then rnorm(n, mu, sd)
// under R's defaults (Mersenne-Twister, normal.kind = "Inversion"). Written from R's
// documented algorithm (src/main/RNG.c, src/nmath/snorm.c): set.seed scrambles the
// seed with 50 steps of the LCG seed = 69069 seed + 1, fills the 624 MT words with
// further LCG steps, and starts at mti = 624; unif_rand is the 32-bit output times
// 2^-32 kept inside (0, 1); rnorm's inversion takes u = floor(2^27 u1) + u2 and
// returns qnorm(u / 2^27). The quantile here is Boost's, accurate to a few ulps, which
// cannot move a change point of these examples. Checked against rnorm's known values.
#include <array>
#include <cstdint>
#include <vector>

#include <boost/math/distributions/normal.hpp>

namespace gyronoise::test {

class RRandom {
 public:
  explicit RRandom(std::uint32_t seed) {
    for (int j = 0; j < 50; ++j) seed = 69069u * seed + 1u;
    seed = 69069u * seed + 1u;  // i_seed[0], the slot of mti, overwritten by 624
    for (auto& word : mt_) {
      seed = 69069u * seed + 1u;
      word = seed;
    }
    mti_ = kN;
  }

  double unif_rand() {
    const double x = static_cast<double>(next()) * 2.3283064365386963e-10;
    constexpr double i2_32m1 = 2.328306437080797e-10;
    if (x <= 0.0) return 0.5 * i2_32m1;
    if (1.0 - x <= 0.0) return 1.0 - 0.5 * i2_32m1;
    return x;
  }

  double norm_rand() {
    constexpr double big = 134217728.0;  // 2^27
    double u = unif_rand();
    u = static_cast<double>(static_cast<int>(big * u)) + unif_rand();
    return boost::math::quantile(boost::math::normal(), u / big);
  }

  /// Appends rnorm(n, mean, sd) to out.
  void rnorm(std::vector<double>& out, int n, double mean, double sd) {
    for (int i = 0; i < n; ++i) out.push_back(mean + sd * norm_rand());
  }

 private:
  static constexpr int kN = 624, kM = 397;

  std::uint32_t next() {
    constexpr std::uint32_t upper = 0x80000000u, lower = 0x7fffffffu;
    constexpr std::array<std::uint32_t, 2> mag01{0x0u, 0x9908b0dfu};
    if (mti_ >= kN) {
      int kk = 0;
      for (; kk < kN - kM; ++kk) {
        const std::uint32_t y = (mt_[kk] & upper) | (mt_[kk + 1] & lower);
        mt_[kk] = mt_[kk + kM] ^ (y >> 1) ^ mag01[y & 1u];
      }
      for (; kk < kN - 1; ++kk) {
        const std::uint32_t y = (mt_[kk] & upper) | (mt_[kk + 1] & lower);
        mt_[kk] = mt_[kk + (kM - kN)] ^ (y >> 1) ^ mag01[y & 1u];
      }
      const std::uint32_t y = (mt_[kN - 1] & upper) | (mt_[0] & lower);
      mt_[kN - 1] = mt_[kM - 1] ^ (y >> 1) ^ mag01[y & 1u];
      mti_ = 0;
    }
    std::uint32_t y = mt_[static_cast<std::size_t>(mti_++)];
    y ^= (y >> 11);
    y ^= (y << 7) & 0x9d2c5680u;
    y ^= (y << 15) & 0xefc60000u;
    y ^= (y >> 18);
    return y;
  }

  std::array<std::uint32_t, kN> mt_{};
  int mti_ = kN;
};

}  // namespace gyronoise::test
