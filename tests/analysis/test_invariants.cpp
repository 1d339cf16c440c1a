// Invariants every Allan-family estimator must satisfy, run over kAllEstimators.
// Each tolerance is a rounding bound derived in the comment next to it (eps = 2^-52).
#include <gtest/gtest.h>

#include <algorithm>
#include <boost/random/mersenne_twister.hpp>
#include <boost/random/normal_distribution.hpp>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "gyronoise/analysis/estimators.hpp"
#include "gyronoise/analysis/phase.hpp"

using namespace gyronoise::analysis;

namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();
constexpr double kTau0 = 0.01;  // s (100 Hz)

/// White rate noise, sigma = 1 rad/s, plus a slow random walk, from a fixed seed.
std::vector<double> rate_samples(std::size_t n, std::uint32_t seed) {
  boost::random::mt19937 gen(seed);
  boost::random::normal_distribution<double> normal(0.0, 1.0);
  std::vector<double> y(n);
  double walk = 0.0;
  for (auto& v : y) {
    walk += 0.02 * normal(gen);
    v = normal(gen) + walk;
  }
  return y;
}

/// Order of the differences behind estimator e (2 Allan family, 3 Hadamard; checked
/// against the estimators themselves in test_estimator_traits.cpp).
int difference_order(Estimator e) { return traits(e).difference.order; }

/// RMS of the differences whose squares the estimator averages, recovered from its
/// variance: sigma^2 = <d^2> / (c tau^2) with c = 2 (Allan) or 6 (Hadamard). For MVAR
/// the averaged quantity is the inner sum s of m second differences,
/// sigma^2 = <s^2> / (2 m^2 tau^2), so s / m has the same rms as below; for TVAR the
/// MVAR value is used.
double difference_rms(Estimator e, double var, long m) {
  const double tau = static_cast<double>(m) * kTau0;
  if (e == Estimator::tdev) var *= 3.0 / (tau * tau);
  return std::sqrt(var * (difference_order(e) == 3 ? 6.0 : 2.0) * tau * tau);
}

/// Averaging factors exercised for estimator e on N phase points.
std::vector<long> factors_for(Estimator e, long n) {
  std::vector<long> out;
  for (const long m : {1L, 2L, 3L, 7L, 16L, 50L, 200L})
    if (m <= max_averaging_factor(e, n)) out.push_back(m);
  out.push_back(max_averaging_factor(e, n));
  return out;
}

double max_abs(const std::vector<double>& x) {
  double out = 0.0;
  for (const double v : x) out = std::max(out, std::fabs(v));
  return out;
}

class Invariants : public ::testing::TestWithParam<Estimator> {
 protected:
  const std::vector<double> rate = rate_samples(3000, 7u);
  const std::vector<double> x = phase_from_rate(rate, kTau0);
  const long n = static_cast<long>(x.size());
};

std::string param_name(const ::testing::TestParamInfo<Estimator>& p) {
  return std::string(name(p.param));
}

}  // namespace

TEST_P(Invariants, ScalingTheDataScalesTheVarianceByTheSquare) {
  // c x rounds each value once (relative eps/2); a k-th difference of the rounded
  // values then errs by at most 2^(k-1) eps max|x|, i.e. the variance by at most
  // 2^k eps max|x| / rms(d) relative. The test first checks that this bound is below
  // the 1e-12 it then asserts.
  const Estimator e = GetParam();
  const double c = 3.7;
  std::vector<double> scaled(x);
  for (auto& v : scaled) v *= c;
  const double big_x = max_abs(scaled);
  for (const long m : factors_for(e, n)) {
    const double ref = variance(e, x, kTau0, m).variance;
    const double bound =
        std::ldexp(1.0, difference_order(e)) * kEps * big_x / difference_rms(e, c * c * ref, m);
    ASSERT_LT(bound, 1e-12) << name(e) << " m = " << m;
    EXPECT_NEAR(variance(e, scaled, kTau0, m).variance, c * c * ref, 1e-12 * c * c * ref)
        << name(e) << " m = " << m;
  }
}

TEST_P(Invariants, ConstantRateBiasChangesNothing) {
  // y + b: each sum rounds with error <= eps/2 |b| per sample, after the mean removal
  // a white rate error of that size. A difference spanning k m samples then errs by
  // <= sqrt(k m) eps |b| / 2 (random rounding) against its rms ~ sqrt(k m) sigma_y,
  // sigma_y = 1: relative <= eps |b| per difference, 2 eps |b| on the variance. With
  // b = 1e4 sigma_y that is 4.4e-12; the tolerance takes 50x margin: 100 eps |b|.
  const Estimator e = GetParam();
  const double b = 1e4;
  std::vector<double> biased(rate);
  for (auto& v : biased) v += b;
  const auto xb = phase_from_rate(biased, kTau0);
  for (const long m : factors_for(e, n)) {
    const double ref = variance(e, x, kTau0, m).variance;
    EXPECT_NEAR(variance(e, xb, kTau0, m).variance, ref, 100 * kEps * b * ref)
        << name(e) << " m = " << m;
  }
}

TEST_P(Invariants, LinearPhaseDriftChangesNothing) {
  // x + a + r t (an angle offset and a constant rate) is removed exactly by every
  // second difference, and by the reflection of TOTVAR. Rounding: each value errs by
  // <= eps/2 X, X = max|x + drift|; a k-th difference sums 2^k such errors, so
  // |delta d| <= 2^(k-1) eps X and the variance moves by <= 2 |delta d| / rms(d)
  // relative (Cauchy-Schwarz on sum 2 d delta_d). The tolerance is 4x that bound
  // (TOTVAR's reflected points 2 x[0] - x[j] reach 2X).
  const Estimator e = GetParam();
  const double a = 50.0, r = 3.0;  // rad, rad/s
  std::vector<double> drifted(x);
  for (std::size_t i = 0; i < drifted.size(); ++i)
    drifted[i] += a + r * kTau0 * static_cast<double>(i);
  const double big_x = max_abs(drifted);
  const int k = difference_order(e);
  for (const long m : factors_for(e, n)) {
    const double ref = variance(e, x, kTau0, m).variance;
    const double bound = 2.0 * std::ldexp(1.0, k - 1) * kEps * big_x / difference_rms(e, ref, m);
    EXPECT_NEAR(variance(e, drifted, kTau0, m).variance, ref, 4 * bound * ref)
        << name(e) << " m = " << m << " bound " << bound;
  }
}

TEST_P(Invariants, RateAndAngleInputsAgree) {
  // The angle a[n] = tau0 sum_{i<n} y[i] (as a gyro integrating itself would give it)
  // and the rate give phases that differ by a line (invariant) plus the rounding of
  // two different running sums: <= ~sqrt(N) eps max|a| per value, a relative error on
  // a difference of sqrt(N) eps max|a| / rms(d) ~ 1e-13 here; tolerance 1e-11.
  const Estimator e = GetParam();
  std::vector<double> angle(rate.size() + 1, 0.0);
  for (std::size_t i = 0; i < rate.size(); ++i) angle[i + 1] = angle[i] + kTau0 * rate[i];
  const auto xa = phase_from_angle(angle);
  ASSERT_EQ(xa.size(), x.size());
  for (const long m : factors_for(e, n)) {
    const double ref = variance(e, x, kTau0, m).variance;
    EXPECT_NEAR(variance(e, xa, kTau0, m).variance, ref, 1e-11 * ref)
        << name(e) << " m = " << m;
  }
}

TEST_P(Invariants, BitIdenticalForAnyThreadCount) {
  // 40001 points: ~10 chunks of 4096 terms, so 2 and 3 threads really split the work.
  const Estimator e = GetParam();
  const auto big = phase_from_rate(rate_samples(40000, 11u), kTau0);
  const auto ms = factors_for(e, static_cast<long>(big.size()));
  BatchOptions one, two, three;
  two.threads = 2;
  three.threads = 3;
  const auto r1 = variances(e, big, kTau0, ms, one);
  const auto r2 = variances(e, big, kTau0, ms, two);
  const auto r3 = variances(e, big, kTau0, ms, three);
  for (std::size_t i = 0; i < ms.size(); ++i) {
    EXPECT_EQ(r1[i].variance, r2[i].variance) << name(e) << " m = " << ms[i];
    EXPECT_EQ(r1[i].variance, r3[i].variance) << name(e) << " m = " << ms[i];
    EXPECT_EQ(r1[i].n_terms, r2[i].n_terms);
    // ... and equal to the one-factor call.
    EXPECT_EQ(r1[i].variance, variance(e, big, kTau0, ms[i]).variance) << name(e);
  }
}

TEST_P(Invariants, PositiveAndFinite) {
  const Estimator e = GetParam();
  for (const long m : factors_for(e, n)) {
    const auto v = variance(e, x, kTau0, m);
    EXPECT_GT(v.variance, 0.0);
    EXPECT_TRUE(std::isfinite(v.variance));
    EXPECT_EQ(v.n_terms, term_count(e, n, m));
  }
}

INSTANTIATE_TEST_SUITE_P(AllEstimators, Invariants, ::testing::ValuesIn(kAllEstimators),
                         param_name);

TEST(InvariantsAtTau0, AllanModifiedAndTotalAgreeAtMEqualsOne) {
  // At m = 1 ADEV, OADEV, MDEV and TOTDEV average the same N-2 squared second
  // differences (TOTDEV needs no reflected point at m = 1). They differ only in the
  // order of the summation (and MDEV's running inner sum, <= sqrt(4096) eps relative
  // per term): a few hundred eps at most. Tolerance 1e-13.
  const auto x = phase_from_rate(rate_samples(20000, 3u), kTau0);
  const double ref = oavar(x, kTau0, 1).variance;
  EXPECT_NEAR(avar(x, kTau0, 1).variance, ref, 1e-13 * ref);
  EXPECT_NEAR(mvar(x, kTau0, 1).variance, ref, 1e-13 * ref);
  EXPECT_NEAR(totvar(x, kTau0, 1).variance, ref, 1e-13 * ref);
  EXPECT_EQ(avar(x, kTau0, 1).n_terms, oavar(x, kTau0, 1).n_terms);
  EXPECT_EQ(mvar(x, kTau0, 1).n_terms, oavar(x, kTau0, 1).n_terms);
  // HDEV and OHDEV likewise at m = 1.
  EXPECT_NEAR(hvar(x, kTau0, 1).variance, ohvar(x, kTau0, 1).variance,
              1e-13 * ohvar(x, kTau0, 1).variance);
  // TVAR = tau^2 / 3 MVAR (NIST SP 1065 eq. 5.11).
  EXPECT_NEAR(tvar(x, kTau0, 5).variance,
              0.05 * 0.05 / 3.0 * mvar(x, kTau0, 5).variance,
              1e-15 * tvar(x, kTau0, 5).variance);
}

TEST(InvariantsHadamard, QuadraticPhaseDriftChangesNothing) {
  // A linear rate drift (quadratic phase) is cancelled by third differences. Bound as
  // for the linear drift: 2 * 4 eps X / rms(d), tolerance 4x.
  const auto x = phase_from_rate(rate_samples(3000, 5u), kTau0);
  std::vector<double> drifted(x);
  for (std::size_t i = 0; i < drifted.size(); ++i) {
    const double t = kTau0 * static_cast<double>(i);
    drifted[i] += 0.5 * 2.0 * t * t;  // rate ramp 2 rad/s^2
  }
  const double big_x = max_abs(drifted);
  for (const Estimator e : {Estimator::hdev, Estimator::ohdev}) {
    for (const long m : {1L, 4L, 30L, 150L}) {
      const double ref = variance(e, x, kTau0, m).variance;
      const double bound = 8.0 * kEps * big_x / difference_rms(e, ref, m);
      EXPECT_NEAR(variance(e, drifted, kTau0, m).variance, ref, 4 * bound * ref)
          << name(e) << " m = " << m;
    }
    // ... whereas the Allan variance sees the drift (the test can tell).
    EXPECT_GT(oavar(drifted, kTau0, 150).variance, 2 * oavar(x, kTau0, 150).variance);
  }
}
