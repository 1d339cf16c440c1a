// Power-law noise identification (analysis/noise_id.hpp) on synthetic noises generated
// here. (Stable32's own Alpha columns are reproduced through the engine in
// test_allan_engine.cpp.)
//
// Generators (tau0 = 1): white noise w ~ N(0, 1) from Boost.Random (fixed seeds);
// flicker noise by the Kasdin & Walter (1992) fractional integration filter
// h[0] = 1, h[k] = h[k-1] (k - 1 + a/2) / k with a = 1 applied to the whole record (a
// full, untruncated causal convolution); integration by cumulative sums. As phase x:
//   white PM  x = w                      alpha = +2
//   flicker PM x = flicker               alpha = +1
//   white FM  x = sum w                  alpha =  0
//   flicker FM x = sum flicker           alpha = -1
//   RW FM     x = sum sum w              alpha = -2
//   flicker walk FM x = sum sum flicker  alpha = -3 (Hadamard only)
//   random run FM x = sum sum sum w      alpha = -4 (Hadamard only)
#include <gtest/gtest.h>

#include <array>
#include <boost/random/mersenne_twister.hpp>
#include <boost/random/normal_distribution.hpp>
#include <cmath>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "gyronoise/analysis/estimators.hpp"
#include "gyronoise/analysis/noise_id.hpp"
#include "analysis/noise_support.hpp"

using namespace gyronoise::analysis;

namespace {

using gyronoise::test::integrate;
using gyronoise::test::Rng;
using gyronoise::test::white;



/// Kasdin & Walter (1992): white noise through (1 - z^-1)^(-1/2), PSD ~ |2 sin(pi f)|^-1.
std::vector<double> flicker(long n, Rng& rng) {
  const std::vector<double> w = white(n, rng);
  std::vector<double> h(static_cast<std::size_t>(n));
  h[0] = 1.0;
  for (long k = 1; k < n; ++k)
    h[k] = h[k - 1] * (static_cast<double>(k) - 0.5) / static_cast<double>(k);
  std::vector<double> out(static_cast<std::size_t>(n), 0.0);
  for (long i = 0; i < n; ++i) {
    double s = 0.0;
    for (long k = 0; k <= i; ++k) s += h[k] * w[i - k];
    out[i] = s;
  }
  return out;
}


struct Noise {
  std::string name;
  int alpha;
  std::vector<double> phase;
};

/// One record of each power law, about n phase points each.
std::vector<Noise> power_laws(long n, Rng& rng) {
  const std::vector<double> fl = flicker(n, rng);
  return {
      {"white PM", 2, white(n, rng)},
      {"flicker PM", 1, fl},
      {"white FM", 0, integrate(white(n, rng))},
      {"flicker FM", -1, integrate(flicker(n, rng))},
      {"random-walk FM", -2, integrate(integrate(white(n, rng)))},
      {"flicker-walk FM", -3, integrate(integrate(flicker(n, rng)))},
      {"random-run FM", -4, integrate(integrate(integrate(white(n, rng))))},
  };
}

Estimator family_for(int alpha) { return alpha >= -2 ? Estimator::oadev : Estimator::ohdev; }

}  // namespace

// Lag-1 method (4096 points, >= 256 tau-averages). Every type at m = 1, where the
// generators are exactly the discrete fractionally integrated noises the method is built
// on (Riley & Greenhall 2004); the non-flicker types also at m = 4 and 16. Margin: the
// estimate of delta has a spread ~ 1/sqrt(n) <= 0.06 against a decision margin of 0.25.
// Over 200 other seeds (5000..5199) all 3800 such identifications were right.
// Flicker at m >= 4 is omitted on purpose: decimated (tau-averaged) flicker is no longer
// the discrete model, and the method then reads flicker FM as random-walk FM in ~10-40 %
// of records -- the bias Stable32's own pink-noise table shows (alpha = -2 at m = 2..32).
TEST(NoiseIdLag1, IdentifiesEveryPowerLaw) {
  Rng rng(77);
  for (const Noise& noise : power_laws(4096, rng)) {
    const Estimator e = family_for(noise.alpha);
    const bool is_flicker = noise.alpha == 1 || noise.alpha == -1 || noise.alpha == -3;
    for (long m : {1L, 4L, 16L}) {
      if (is_flicker && m > 1) continue;
      const NoiseIdResult r = identify_noise(noise.phase, m, e);
      EXPECT_EQ(r.method, NoiseIdMethod::lag1_autocorrelation);
      EXPECT_EQ(r.alpha, noise.alpha) << noise.name << " m = " << m << " delta " << r.statistic;
      if (e == Estimator::ohdev) {
        EXPECT_EQ(identify_alpha(noise.phase, m, Estimator::hdev), noise.alpha);
      }
    }
  }
}

// The Allan family measures alpha >= -2 only: steeper noise is reported as -2.
TEST(NoiseIdLag1, AllanFamilyClampsAtRandomWalkFm) {
  Rng rng(78);
  const std::vector<double> run = integrate(integrate(integrate(white(4096, rng))));
  for (Estimator e :
       {Estimator::adev, Estimator::oadev, Estimator::mdev, Estimator::tdev, Estimator::totdev})
    EXPECT_EQ(identify_alpha(run, 1, e), -2) << name(e);
  EXPECT_EQ(identify_alpha(run, 1, Estimator::ohdev), -4);
}

// The method is scale-free and ignores the frequency offset and drift of the phase
// (a quadratic, removed before the autocorrelation).
TEST(NoiseIdLag1, IgnoresScaleOffsetAndDrift) {
  Rng rng(79);
  for (const Noise& noise : power_laws(2048, rng)) {
    const Estimator e = family_for(noise.alpha);
    std::vector<double> scaled(noise.phase.size()), drifting(noise.phase.size());
    for (std::size_t i = 0; i < noise.phase.size(); ++i) {
      const double t = static_cast<double>(i);
      scaled[i] = 1e-9 * noise.phase[i];
      drifting[i] = noise.phase[i] + 5.0 + 3.0 * t + 0.01 * t * t;
    }
    const int reference = identify_alpha(noise.phase, 1, e);
    EXPECT_EQ(identify_alpha(scaled, 1, e), reference) << noise.name;
    EXPECT_EQ(identify_alpha(drifting, 1, e), reference) << noise.name;
  }
}

// B1 / R(n) on short records: 200 rate samples, m = 8, i.e. 25 tau-averages (< 30, so
// not the lag-1 method), ADEV (B1 evaluated at its term count, 24). Single records are
// identified right in 71-81 % of cases (measured on 2000 other seeds: white PM 0.80,
// flicker PM 0.71, white FM 0.81, flicker FM 0.79, random-walk FM 0.76). Over 300 records
// the right alpha must be the most frequent and reach 0.6: the worst rate 0.71 with a
// binomial standard error sqrt(0.71 * 0.29 / 300) = 0.026 sits 4 errors above 0.6.
TEST(NoiseIdB1, IdentifiesShortRecordsMostOfTheTime) {
  constexpr int kRecords = 300;
  Rng rng(80);
  std::map<std::string, std::map<int, int>> counts;
  std::map<std::string, int> truth;
  for (int r = 0; r < kRecords; ++r) {
    const std::vector<Noise> laws = {
        {"white PM", 2, white(201, rng)},
        {"flicker PM", 1, flicker(201, rng)},
        {"white FM", 0, integrate(white(200, rng))},
        {"flicker FM", -1, integrate(flicker(200, rng))},
        {"random-walk FM", -2, integrate(integrate(white(200, rng)))},
    };
    for (const Noise& noise : laws) {
      const NoiseIdResult id = identify_noise(noise.phase, 8, Estimator::adev);
      ASSERT_TRUE(id.method == NoiseIdMethod::b1_ratio || id.method == NoiseIdMethod::b1_ratio_rn);
      EXPECT_EQ(id.method == NoiseIdMethod::b1_ratio_rn, id.alpha >= 1);
      ++counts[noise.name][id.alpha];
      truth[noise.name] = noise.alpha;
    }
  }
  for (const auto& [law, histogram] : counts) {
    int best_alpha = 0, best = -1;
    for (const auto& [alpha, count] : histogram)
      if (count > best) best = count, best_alpha = alpha;
    EXPECT_EQ(best_alpha, truth[law]) << law;
    const int right = histogram.count(truth[law]) ? histogram.at(truth[law]) : 0;
    EXPECT_GE(right, 0.6 * kRecords) << law;
  }
}

// B1 is the ratio of the sample variance of the non-overlapped tau-averages to the
// non-overlapped Allan variance, whatever the estimator: the same statistic for ADEV and
// OADEV (Stable32 only changes the n at which it evaluates the expectations).
TEST(NoiseIdB1, SameStatisticForEveryEstimator) {
  Rng rng(81);
  // Random-walk FM: B1 ~ n/2 = 10, far above the PM boundary (~0.85), so the decision
  // stays with B1 (no R(n)) and the statistic reported is B1.
  const std::vector<double> x = integrate(integrate(white(400, rng)));
  const NoiseIdResult a = identify_noise(x, 20, Estimator::adev);
  ASSERT_EQ(a.method, NoiseIdMethod::b1_ratio);
  for (Estimator e :
       {Estimator::oadev, Estimator::mdev, Estimator::hdev, Estimator::ohdev, Estimator::totdev}) {
    const NoiseIdResult b = identify_noise(x, 20, e);
    if (b.method == NoiseIdMethod::b1_ratio) {
      EXPECT_DOUBLE_EQ(b.statistic, a.statistic) << name(e);
    }
  }
  // Direct check of the statistic: sample variance of the 20 averages over avar.
  std::vector<double> y;
  for (std::size_t i = 0; i + 20 < x.size(); i += 20) y.push_back((x[i + 20] - x[i]) / 20.0);
  double mean = 0.0, var = 0.0;
  for (double v : y) mean += v;
  mean /= static_cast<double>(y.size());
  for (double v : y) var += (v - mean) * (v - mean);
  var /= static_cast<double>(y.size() - 1);
  EXPECT_NEAR(a.statistic, var / avar(x, 1.0, 20).variance, 1e-12 * a.statistic);
}

// Which rule applies: lag-1 with >= 30 tau-averages, B1 below while 2m is within the
// estimator's averaging limit (TOTDEV: OADEV's), the caller's fallback beyond.
TEST(NoiseIdRules, MethodByNumberOfAverages) {
  Rng rng(82);
  const std::vector<double> x = integrate(white(1000, rng));  // 1001 phase points
  EXPECT_EQ(identify_noise(x, 33, Estimator::oadev).method,
            NoiseIdMethod::lag1_autocorrelation);  // 30 averages
  EXPECT_NE(identify_noise(x, 34, Estimator::oadev).method,
            NoiseIdMethod::lag1_autocorrelation);  // 29
  EXPECT_NE(identify_noise(x, 34, Estimator::oadev).method, NoiseIdMethod::fallback);
  // max_averaging_factor: adev 199, oadev 249 for 1001 points.
  EXPECT_NE(identify_noise(x, 99, Estimator::adev).method, NoiseIdMethod::fallback);
  EXPECT_EQ(identify_noise(x, 100, Estimator::adev, 7).method, NoiseIdMethod::fallback);
  EXPECT_EQ(identify_noise(x, 100, Estimator::adev, 7).alpha, 7);
  EXPECT_NE(identify_noise(x, 124, Estimator::oadev).method, NoiseIdMethod::fallback);
  EXPECT_EQ(identify_alpha(x, 125, Estimator::oadev, -1), -1);
  EXPECT_EQ(identify_alpha(x, 125, Estimator::totdev, -1), -1);  // OADEV's limit
  EXPECT_EQ(identify_alpha(x, 400, Estimator::totdev, 2), 2);
}

TEST(NoiseIdRules, ConstantOrTinyDataFallBack) {
  const std::vector<double> constant(500, 3.0);
  EXPECT_EQ(identify_noise(constant, 1, Estimator::oadev, -1).method, NoiseIdMethod::fallback);
  EXPECT_EQ(identify_alpha(constant, 1, Estimator::oadev, -1), -1);
  EXPECT_EQ(identify_alpha(constant, 20, Estimator::adev, 1), 1);
  const std::vector<double> two{0.0, 1.0};
  EXPECT_EQ(identify_alpha(two, 1, Estimator::oadev, 0), 0);
  // A pure quadratic phase (frequency offset and drift, no noise) is constant once
  // detrended.
  std::vector<double> ramp(500);
  for (std::size_t i = 0; i < ramp.size(); ++i) ramp[i] = 0.5 * static_cast<double>(i * i);
  EXPECT_EQ(identify_noise(ramp, 1, Estimator::oadev, 2).alpha, 2);
}
