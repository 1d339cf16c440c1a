// Random streams: the engine against its published reference, the seed derivation, and
// the correlated normal source.
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <vector>

#include "random.hpp"

using namespace gyronoise::simulator;

// xoshiro256plusplus.c (Blackman & Vigna, public domain) from state {1, 2, 3, 4}. The
// first two values also follow by hand from the algorithm: rotl(1 + 4, 23) + 1 =
// 41943041, and after one update (s0 = 7, s3 = rotl(6, 45)) rotl(7 + 6 * 2^45, 23) + 7 =
// 58720359.
TEST(Xoshiro256pp, MatchesReferenceOutputFromKnownState) {
  Xoshiro256pp e(std::array<std::uint64_t, 4>{1, 2, 3, 4});
  const std::uint64_t expected[] = {41943041ULL, 58720359ULL, 3588806011781223ULL, 3591011842654386ULL,
                                    9228616714210784205ULL, 9973669472204895162ULL};
  for (std::uint64_t v : expected) EXPECT_EQ(e(), v);
}

TEST(Xoshiro256pp, SplitmixSeedingGivesDistinctStates) {
  Xoshiro256pp a(0), b(1);
  EXPECT_NE(a(), b());
  EXPECT_FALSE(Xoshiro256pp(7) == Xoshiro256pp(8));
  EXPECT_TRUE(Xoshiro256pp(7) == Xoshiro256pp(7));
}

TEST(StreamSeed, DependsOnSeedAxisAndTermOnly) {
  std::set<std::uint64_t> seen;
  for (std::uint64_t seed : {0ULL, 1ULL, 2ULL, 0xFFFFFFFFFFFFFFFFULL})
    for (std::uint32_t axis : {0u, 1u, 2u, kCommonAxis})
      for (auto term : {StreamTerm::white_angle, StreamTerm::angle_random_walk, StreamTerm::flicker,
                        StreamTerm::rate_random_walk, StreamTerm::gauss_markov, StreamTerm::vibration_phase})
        EXPECT_TRUE(seen.insert(stream_seed(seed, axis, term)).second);
  EXPECT_EQ(stream_seed(5, 1, StreamTerm::flicker), stream_seed(5, 1, StreamTerm::flicker));
}

TEST(NormalSource, FillGivesTheSameValuesAsSingleDraws) {
  NormalSource a(11, 0, StreamTerm::angle_random_walk, 0.3), b = a;
  std::vector<double> block(1000);
  a.fill(block);
  for (double v : block) EXPECT_EQ(v, b());
}

// Sample moments of 2e5 unit normals: mean within 4/sqrt(n) (4 standard errors),
// variance within 4 sqrt(2/n).
TEST(NormalSource, UnitMomentsAndRequestedCorrelation) {
  const double rho = 0.6;
  const int n = 200000;
  NormalSource x(3, 0, StreamTerm::flicker, rho), y(3, 1, StreamTerm::flicker, rho);
  double sx = 0, sy = 0, sxx = 0, syy = 0, sxy = 0;
  for (int i = 0; i < n; ++i) {
    const double a = x(), b = y();
    sx += a; sy += b; sxx += a * a; syy += b * b; sxy += a * b;
  }
  EXPECT_NEAR(sx / n, 0.0, 4.0 / std::sqrt(n));
  EXPECT_NEAR(sxx / n, 1.0, 4.0 * std::sqrt(2.0 / n));
  EXPECT_NEAR(syy / n, 1.0, 4.0 * std::sqrt(2.0 / n));
  // Standard error of a sample correlation: (1 - rho^2) / sqrt(n).
  const double r = (sxy / n - sx * sy / n / n) / std::sqrt((sxx / n - sx * sx / n / n) * (syy / n - sy * sy / n / n));
  EXPECT_NEAR(r, rho, 4.0 * (1.0 - rho * rho) / std::sqrt(n));
}
