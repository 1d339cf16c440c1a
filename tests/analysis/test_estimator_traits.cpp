// The estimator traits table (estimators.hpp, EstimatorTraits): every trait is checked
// against what the estimator computes, not against a second copy of the table. The
// facts used are properties of the formulas (NIST SP 1065 section 5, estimators.hpp):
//  - a difference of order d cancels every phase polynomial of degree < d exactly;
//  - a non-overlapping estimator at factor m reads only the samples x[k m];
//  - a modified variance at m is the unmodified overlapping one of the phase averaged
//    over m samples (MVAR(x, m) = OAVAR(xbar, m), xbar[j] = mean x[j .. j+m-1]: the
//    inner sum of m second differences of x is m times one second difference of xbar,
//    and both have N - 3m + 1 terms);
//  - TVAR = tau^2 / 3 MVAR (SP 1065 eq. 5.11);
//  - TOTDEV's EDF for white FM is 1.5 N/m (SP 1065 Table 11, b = 1.5, c = 0).
#include <gtest/gtest.h>

#include <boost/random/mersenne_twister.hpp>
#include <boost/random/normal_distribution.hpp>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "gyronoise/analysis/edf.hpp"
#include "gyronoise/analysis/estimators.hpp"
#include "gyronoise/analysis/noise_id.hpp"

using namespace gyronoise::analysis;

namespace {

/// x[i] = i^degree for i < n: integers below 2^53, so every difference is exact.
std::vector<double> power_of_index(long n, int degree) {
  std::vector<double> x(static_cast<std::size_t>(n));
  for (long i = 0; i < n; ++i) x[static_cast<std::size_t>(i)] = std::pow(static_cast<double>(i), degree);
  return x;
}

/// White noise integrated `times` times (fixed seed: the checks below hold for any).
std::vector<double> integrated_white(long n, int times, unsigned seed) {
  boost::random::mt19937 rng(seed);
  boost::random::normal_distribution<double> normal;
  std::vector<double> x(static_cast<std::size_t>(n));
  for (auto& v : x) v = normal(rng);
  for (int t = 0; t < times; ++t)
    for (std::size_t i = 1; i < x.size(); ++i) x[i] += x[i - 1];
  return x;
}

/// The mean of every m consecutive samples: xbar[j] = mean x[j .. j+m-1].
std::vector<double> running_mean(const std::vector<double>& x, long m) {
  std::vector<double> out(x.size() - static_cast<std::size_t>(m) + 1);
  for (std::size_t j = 0; j < out.size(); ++j) {
    double sum = 0.0;
    for (long i = 0; i < m; ++i) sum += x[j + static_cast<std::size_t>(i)];
    out[j] = sum / static_cast<double>(m);
  }
  return out;
}

std::string label(Estimator e) { return std::string(name(e)); }

}  // namespace

TEST(EstimatorTraits, TableIsIndexedByTheEstimatorAndNamesParseBack) {
  for (const Estimator e : kAllEstimators) {
    SCOPED_TRACE(label(e));
    EXPECT_EQ(traits(e).estimator, e);
    EXPECT_EQ(traits(e).name, name(e));
    EXPECT_EQ(traits(e).title, title(e));
    EXPECT_EQ(parse_estimator(traits(e).name), e);
    EXPECT_EQ(traits(e).time_deviation, is_time_deviation(e));
  }
}

// Order d cancels a polynomial of degree d - 1 and not one of degree d: the estimate on
// x[i] = i^(d-1) is exactly 0, on x[i] = i^d it is not (TOTDEV's reflection keeps a
// line a line, so it cancels degree 1 too).
TEST(EstimatorTraits, DifferenceOrderIsTheFirstPolynomialDegreeNotCancelled) {
  constexpr long n = 200, m = 3;
  for (const Estimator e : kAllEstimators) {
    SCOPED_TRACE(label(e));
    const int d = traits(e).difference.order;
    EXPECT_EQ(variance(e, power_of_index(n, d - 1), 1.0, m).variance, 0.0);
    EXPECT_GT(variance(e, power_of_index(n, d), 1.0, m).variance, 0.0);
  }
}

// A non-overlapping estimator at m = 4 does not read x[1]; an overlapping one does.
TEST(EstimatorTraits, OnlyOverlappingEstimatorsReadSamplesBetweenTheDecimatedOnes) {
  constexpr long m = 4;
  const std::vector<double> x = integrated_white(1001, 1, 11);
  std::vector<double> changed = x;
  changed[1] += 10.0;
  for (const Estimator e : kAllEstimators) {
    SCOPED_TRACE(label(e));
    const bool reads_x1 = variance(e, x, 1.0, m).variance != variance(e, changed, 1.0, m).variance;
    EXPECT_EQ(reads_x1, traits(e).difference.overlapping);
  }
}

// Modified: the estimate equals the unmodified overlapping estimate of the same order on
// the phase averaged over m (divided by tau^2/3 for TDEV). For white FM the two differ
// by a factor of about 2 (MVAR/AVAR -> 1/2), far outside the 1e-9 rounding allowance.
TEST(EstimatorTraits, ModifiedEstimatorsAverageThePhaseOverTau) {
  constexpr long m = 8;
  constexpr double tau0 = 0.5, tau = m * tau0;
  const std::vector<double> x = integrated_white(4001, 1, 12);
  const std::vector<double> averaged = running_mean(x, m);
  for (const Estimator e : kAllEstimators) {
    SCOPED_TRACE(label(e));
    const EstimatorTraits& t = traits(e);
    const double scale = t.time_deviation ? tau * tau / 3.0 : 1.0;
    const double estimate = variance(e, x, tau0, m).variance / scale;
    const double of_average =
        (t.difference.order == 3 ? ohvar(averaged, tau0, m) : oavar(averaged, tau0, m)).variance;
    EXPECT_EQ(std::fabs(estimate / of_average - 1.0) < 1e-9, t.difference.modified)
        << estimate << " against " << of_average;
  }
}

TEST(EstimatorTraits, OnlyTdevIsAPhaseDeviation) {
  constexpr long m = 5;
  constexpr double tau0 = 0.1, tau = m * tau0;
  const std::vector<double> x = integrated_white(1001, 1, 13);
  const double ratio = tvar(x, tau0, m).variance / mvar(x, tau0, m).variance;
  EXPECT_NEAR(ratio, tau * tau / 3.0, 1e-12 * ratio);
  for (const Estimator e : kAllEstimators)
    EXPECT_EQ(traits(e).time_deviation, e == Estimator::tdev) << label(e);
}

// The alpha range is what the EDF accepts and what noise identification can return:
// random-run FM (alpha = -4, white noise integrated three times into phase) is read as
// the lowest alpha the estimator measures (-2 for the Allan type, -4 for the Hadamard
// type). Lag-1 at m = 1 on 4096 points: delta's spread ~ 1/sqrt(4096) against a
// decision margin of 0.25 (noise_id.hpp).
TEST(EstimatorTraits, AlphaRangeIsWhatTheEdfAndTheNoiseIdentificationAccept) {
  constexpr long n = 1001, m = 4;
  const std::vector<double> random_run = integrated_white(4096, 3, 14);
  for (const Estimator e : kAllEstimators) {
    SCOPED_TRACE(label(e));
    const EstimatorTraits& t = traits(e);
    EXPECT_EQ(t.min_alpha, t.difference.order == 3 ? -4 : -2);
    EXPECT_EQ(t.max_alpha, 2);
    for (int alpha = t.min_alpha; alpha <= t.max_alpha; ++alpha)
      EXPECT_GT(edf(e, alpha, m, n), 0.0) << "alpha " << alpha;
    EXPECT_THROW(edf(e, t.min_alpha - 1, m, n), std::logic_error);
    EXPECT_THROW(edf(e, t.max_alpha + 1, m, n), std::logic_error);
    EXPECT_EQ(identify_alpha(random_run, 1, e), t.min_alpha);
  }
}

// The EDF family: TOTDEV takes SP 1065 Table 11 (white FM: 1.5 N/m), the others the
// Greenhall-Riley algorithm with their own difference description.
TEST(EstimatorTraits, EdfFamilyChoosesTheFormula) {
  constexpr long n = 1001, m = 16;
  for (const Estimator e : kAllEstimators) {
    SCOPED_TRACE(label(e));
    const EstimatorTraits& t = traits(e);
    EXPECT_EQ(t.edf_family == EdfFamily::total, e == Estimator::totdev);
    if (t.edf_family == EdfFamily::total) {
      EXPECT_NEAR(edf(e, 0, m, n), 1.5 * n / m, 1e-12 * n);
      continue;
    }
    for (const EdfModel model : {EdfModel::stable32, EdfModel::sampled_phase})
      for (int alpha = t.min_alpha; alpha <= t.max_alpha; ++alpha)
        EXPECT_EQ(edf(e, alpha, m, n, model), greenhall_edf(alpha, t.difference, m, n, model));
  }
}

// The stop divisor k: the largest factor is floor((N-2)/k), the fewest phase points k + 2.
TEST(EstimatorTraits, StopDivisorIsStable32sStopRule) {
  for (const Estimator e : kAllEstimators) {
    SCOPED_TRACE(label(e));
    const long k = traits(e).stop_divisor;
    for (const long n : {7L, 10L, 1001L, 1000000L}) {
      const long largest = max_averaging_factor(e, n);
      EXPECT_LT(k * largest, n - 1);
      EXPECT_GE(k * (largest + 1), n - 1);
    }
    EXPECT_EQ(minimum_phase_points(e), k + 2);
  }
}

// The boolean pair of greenhall_edf is named: unmodified non-overlapping is ADEV's EDF,
// and swapping the two flags (modified, non-overlapping) gives another number.
TEST(EstimatorTraits, GreenhallEdfTakesNamedFields) {
  constexpr long n = 1001, m = 4;
  const double adev_edf =
      greenhall_edf(0, {.order = 2, .modified = false, .overlapping = false}, m, n);
  EXPECT_EQ(adev_edf, edf(Estimator::adev, 0, m, n));
  EXPECT_NE(adev_edf, greenhall_edf(0, {.order = 2, .modified = true, .overlapping = true}, m, n));
  EXPECT_EQ(greenhall_edf(0, {.order = 3, .modified = false, .overlapping = true}, m, n),
            edf(Estimator::ohdev, 0, m, n));
}
