// Equivalent degrees of freedom and confidence intervals (analysis/edf.hpp).
//
// Sources of the expected numbers:
//  [GR03] C. A. Greenhall, W. J. Riley, "Uncertainty of stability variances based on
//         finite differences", 35th PTTI, 2003: Tables 1-3 (large-r coefficients).
//  [SP1065] W. J. Riley, NIST SP 1065 (2008): Table 5 (closed-form EDF approximations),
//         Table 11 (TOTVAR), eq. 5.46 (interval).
//  [E-HB] NIST/SEMATECH e-Handbook of Statistical Methods, section 1.3.6.7.4, critical
//         values of the chi-square distribution.
//  Exact EDFs computed here by brute force: an estimator is s^2 = (1/M) sum z_i^2 of
//  Gaussian terms z with covariance C, so 2 E[s^2]^2 / Var[s^2] = (tr C)^2 / ||C||_F^2
//  (the definition of the EDF in [GR03]), C built from the phase covariance of
//  white PM (iid phase) or white FM (phase = random walk of iid rate samples).
#include <gtest/gtest.h>

#include <algorithm>
#include <boost/math/distributions/chi_squared.hpp>
#include <boost/random/mersenne_twister.hpp>
#include <boost/random/normal_distribution.hpp>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <string>
#include <vector>

#include "edf_cache.hpp"
#include "gyronoise/analysis/edf.hpp"
#include "gyronoise/analysis/estimators.hpp"
#include "gyronoise/analysis/phase.hpp"
#include "gyronoise/core/error.hpp"

using namespace gyronoise;
using namespace gyronoise::analysis;

namespace {

int min_alpha(Estimator e) { return traits(e).min_alpha; }  // test_estimator_traits.cpp

// ---- brute-force exact EDF of a quadratic form ---------------------------------------

/// One estimator term z = sum_k coeff[k] x[index[k]].
struct Term {
  std::vector<long> index;
  std::vector<double> coeff;
};

void add_difference(Term& t, long start, long m, int order, double scale) {
  // order-th difference at lag m: sum_j (-1)^(order-j) C(order, j) x[start + j m]
  double c = 1.0;
  for (int j = 0; j <= order; ++j) {
    if (j > 0) c = c * (order - j + 1) / j;
    t.index.push_back(start + j * m);
    t.coeff.push_back(scale * (((order - j) % 2 == 0) ? c : -c));
  }
}

/// The terms of estimator e at factor m on N phase points (NIST SP 1065 section 5).
std::vector<Term> terms(Estimator e, long n, long m) {
  std::vector<Term> out;
  switch (e) {
    case Estimator::adev:
      for (long i = 0; i + 2 * m <= n - 1; i += m) add_difference(out.emplace_back(), i, m, 2, 1.0);
      break;
    case Estimator::oadev:
      for (long i = 0; i + 2 * m <= n - 1; ++i) add_difference(out.emplace_back(), i, m, 2, 1.0);
      break;
    case Estimator::mdev:
      for (long j = 0; j + 3 * m - 1 <= n - 1; ++j) {
        Term& t = out.emplace_back();
        for (long i = j; i < j + m; ++i) add_difference(t, i, m, 2, 1.0);
      }
      break;
    case Estimator::hdev:
      for (long i = 0; i + 3 * m <= n - 1; i += m) add_difference(out.emplace_back(), i, m, 3, 1.0);
      break;
    case Estimator::ohdev:
      for (long i = 0; i + 3 * m <= n - 1; ++i) add_difference(out.emplace_back(), i, m, 3, 1.0);
      break;
    default:
      ADD_FAILURE() << "no brute force for this estimator";
  }
  return out;
}

/// (tr C)^2 / ||C||_F^2 for the terms under phase covariance cov(a, b).
double exact_edf(const std::vector<Term>& z, const std::function<double(long, long)>& cov) {
  const std::size_t n = z.size();
  std::vector<double> c(n * n, 0.0);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i; j < n; ++j) {
      double s = 0.0;
      for (std::size_t a = 0; a < z[i].index.size(); ++a)
        for (std::size_t b = 0; b < z[j].index.size(); ++b)
          s += z[i].coeff[a] * z[j].coeff[b] * cov(z[i].index[a], z[j].index[b]);
      c[i * n + j] = c[j * n + i] = s;
    }
  double trace = 0.0, frob = 0.0;
  for (std::size_t i = 0; i < n; ++i) trace += c[i * n + i];
  for (double v : c) frob += v * v;
  return trace * trace / frob;
}

double white_pm_cov(long a, long b) { return a == b ? 1.0 : 0.0; }
double white_fm_cov(long a, long b) { return static_cast<double>(std::min(a, b)); }  // x[0] = 0

// ---- [GR03] tables, as printed in the paper ------------------------------------------

struct Coefficients {
  double a0, a1;
};
// Rows alpha = 2 .. -4, columns d = 1, 2, 3; {0, 0} where alpha + 2d <= 1.
const Coefficients kTable1[7][3] = {{{2.0 / 3, 1.0 / 3}, {7.0 / 9, 1.0 / 2}, {22.0 / 25, 2.0 / 3}},
                                    {{0.840, 0.345}, {0.997, 0.616}, {1.141, 0.843}},
                                    {{1.079, 0.368}, {1.033, 0.607}, {1.184, 0.848}},
                                    {{0, 0}, {1.048, 0.534}, {1.180, 0.816}},
                                    {{0, 0}, {1.302, 0.535}, {1.175, 0.777}},
                                    {{0, 0}, {0, 0}, {1.194, 0.703}},
                                    {{0, 0}, {0, 0}, {1.489, 0.702}}};
const Coefficients kTable2[7][3] = {{{3.0 / 2, 1.0 / 2}, {35.0 / 18, 1.0}, {231.0 / 100, 3.0 / 2}},
                                    {{78.6, 25.2}, {790, 410}, {9950, 6520}},
                                    {{2.0 / 3, 1.0 / 6}, {2.0 / 3, 1.0 / 3}, {7.0 / 9, 1.0 / 2}},
                                    {{0, 0}, {0.852, 0.375}, {0.997, 0.617}},
                                    {{0, 0}, {1.079, 0.368}, {1.033, 0.607}},
                                    {{0, 0}, {0, 0}, {1.053, 0.553}},
                                    {{0, 0}, {0, 0}, {1.302, 0.535}}};
const Coefficients kTable3[3] = {{6.0, 4.0}, {15.23, 12.0}, {47.8, 40.0}};  // b0, b1

/// r = M/S of an overlapped estimator (S = m): M = N - m (d + 1/F) + 1.
double overlapped_r(long n, long m, int d, bool modified) {
  const long length = modified ? m + d * m : 1 + d * m;
  return static_cast<double>(n - length + 1) / static_cast<double>(m);
}

// ---- NIST SP 1065 Table 5 closed forms (overlapping ADEV) ----------------------------

double sp1065_table5(int alpha, double n, double m) {
  switch (alpha) {
    case 2:
      return (n + 1) * (n - 2 * m) / (2 * (n - m));
    case 0:
      return (3 * (n - 1) / (2 * m) - 2 * (n - 2) / n) * 4 * m * m / (4 * m * m + 5);
    case -1:  // the m = 1 form has a square: 2 (N-2)^2 / (2.3 N - 4.9)
      return m == 1 ? 2 * (n - 2) * (n - 2) / (2.3 * n - 4.9) : 5 * n * n / (4 * m * (n + 3 * m));
    case -2:
      return (n - 2) / (m * (n - 3) * (n - 3)) * ((n - 1) * (n - 1) - 3 * m * (n - 1) + 4 * m * m);
    default:
      return 0.0;
  }
}

}  // namespace

// The sampled-phase model is exact: it equals the brute-force EDF of white PM
// (unmodified estimators, closed form) and white FM (all five Greenhall estimators,
// point-sampled phase; for mdev the discrete m-point average) wherever the direct sum
// applies (here every case: J <= 100).
TEST(Edf, SampledPhaseModelIsExactForWhiteNoise) {
  const long n = 64;
  for (Estimator e :
       {Estimator::adev, Estimator::oadev, Estimator::mdev, Estimator::hdev, Estimator::ohdev}) {
    for (long m : {1L, 2L, 3L, 5L, 8L}) {
      if (term_count(e, n, m) < 2) continue;
      SCOPED_TRACE(std::string(name(e)) + " m = " + std::to_string(m));
      const auto z = terms(e, n, m);
      ASSERT_EQ(static_cast<long>(z.size()), term_count(e, n, m));
      EXPECT_NEAR(edf(e, 0, m, n, EdfModel::sampled_phase) / exact_edf(z, white_fm_cov), 1.0,
                  1e-10);
      if (e != Estimator::mdev) {  // white PM of the unmodified variances: [GR03] case 4
        EXPECT_NEAR(edf(e, 2, m, n) / exact_edf(z, white_pm_cov), 1.0, 1e-10);
      }
    }
  }
}

// Beyond Stable32's stop, up to the last factor a listed tau may take
// (largest_defined_factor), the EDF of a few terms is still [GR03]'s direct sum and
// still exact: white FM and white PM against the brute force, on NBS14's 10 points
// and on 31 and 64.
TEST(Edf, ExactForWhiteNoiseUpToTheLastListedFactor) {
  for (const long n : {10L, 31L, 64L})
    for (Estimator e :
         {Estimator::adev, Estimator::oadev, Estimator::mdev, Estimator::hdev, Estimator::ohdev})
      for (long m = max_averaging_factor(e, n) + 1; m <= largest_defined_factor(e, n); ++m) {
        SCOPED_TRACE(std::string(name(e)) + " N = " + std::to_string(n) + " m = " + std::to_string(m));
        const auto z = terms(e, n, m);
        ASSERT_EQ(static_cast<long>(z.size()), term_count(e, n, m));
        EXPECT_NEAR(edf(e, 0, m, n, EdfModel::sampled_phase) / exact_edf(z, white_fm_cov), 1.0,
                    1e-10);
        if (e != Estimator::mdev) {
          EXPECT_NEAR(edf(e, 2, m, n) / exact_edf(z, white_pm_cov), 1.0, 1e-10);
        }
      }
}

// Stable32's model ([GR03] with F = m for the unmodified variances at small m) is not
// exact for point-sampled white FM: at m = 1 it assumes a phase averaged over tau0,
// whose second differences correlate at -1/3 and -1/6 instead of -1/2 and 0.
TEST(Edf, Stable32ModelDiffersForSampledWhiteFmAtSmallM) {
  const long n = 1001;
  const double exact_m1 = 999.0 / (1.0 + 2.0 * (1.0 - 1.0 / 999.0) * 0.25);  // rho1 = -1/2
  EXPECT_NEAR(edf(Estimator::oadev, 0, 1, n, EdfModel::sampled_phase), exact_m1, 1e-9 * exact_m1);
  // [GR03] with F = 1: rho1 = -1/3, rho2 = -1/6 -> 999 / (1 + 2 (1/9 + 1/36)) up to (1 - j/M).
  const double gr_m1 = 999.0 / (1.0 + 2.0 * ((1.0 - 1.0 / 999) / 9.0 + (1.0 - 2.0 / 999) / 36.0));
  EXPECT_NEAR(edf(Estimator::oadev, 0, 1, n), gr_m1, 1e-9 * gr_m1);
  EXPECT_NEAR(gr_m1, 782.03, 0.01);  // the EDF behind Stable32's PHASE.DAT bounds at m = 1
  // They agree from m = 34 on, where [GR03] switches to F = infinity itself.
  for (long m : {34L, 64L, 128L})
    EXPECT_DOUBLE_EQ(edf(Estimator::oadev, 0, m, n),
                     edf(Estimator::oadev, 0, m, n, EdfModel::sampled_phase));
}

// Random-walk FM at m = 1 under the sampled model (continuous Brownian frequency,
// point-sampled phase): y_i are tau0-averages of a Brownian motion, so z_i = y_{i+1} - y_i
// has Var 2/3 and lag-1 covariance 1/6 (double integrals of the interval overlaps),
// rho1 = 1/4, rho2 = 0: edf = M / (1 + 2 (1 - 1/M) / 16).
TEST(Edf, RandomWalkFmAtUnitFactor) {
  for (long n : {101L, 1001L}) {
    const double m_terms = static_cast<double>(n - 2);
    const double expected = m_terms / (1.0 + 2.0 * (1.0 - 1.0 / m_terms) / 16.0);
    EXPECT_NEAR(edf(Estimator::oadev, -2, 1, n, EdfModel::sampled_phase), expected,
                1e-9 * expected);
  }
}

// [GR03] Tables 1 and 2 against the paper's own direct sum (BasicSum) at the largest m
// that still uses it (m = 33 for d <= 2, 25 for d = 3), at r ~ 30000 (a0 dominates) and
// r ~ 5 (a1 matters). The direct sum is a Riemann sum of the integrals defining a0 and
// a1 with step 1/m; its error is O(1/m^2) <= 0.3 % here, the tables' rounding (3-4
// digits) <= 0.06 %: 0.5 % tolerance, which a wrong table digit (>= 1 %) would fail.
TEST(Edf, GreenhallTablesMatchTheDirectSum) {
  for (int modified = 0; modified <= 1; ++modified)
    for (int d = 1; d <= 3; ++d)
      for (int alpha = 2; alpha >= -4; --alpha) {
        if (alpha + 2 * d <= 1 || (!modified && alpha >= 1)) continue;
        const long m = d == 3 ? 25 : 33;
        for (long n : {1000000L, (modified ? (d + 1) * m : 1 + d * m) + 5 * m}) {
          SCOPED_TRACE("modified " + std::to_string(modified) + " d " + std::to_string(d) +
                       " alpha " + std::to_string(alpha) + " N " + std::to_string(n));
          const double r = overlapped_r(n, m, d, modified);
          const Coefficients c = modified ? kTable1[2 - alpha][d - 1] : kTable2[2 - alpha][d - 1];
          const double table = r / (c.a0 - c.a1 / r);
          // Unmodified: the continuous limit F = infinity is the sampled model's kernel.
          const FiniteDifference difference{
              .order = d, .modified = modified == 1, .overlapping = true};
          const double direct = greenhall_edf(alpha, difference, m, n, EdfModel::sampled_phase);
          EXPECT_NEAR(direct / table, 1.0, 5e-3);
          if (modified) {
            EXPECT_NEAR(greenhall_edf(alpha, difference, m, n) / table, 1.0, 5e-3);
          }
        }
      }
}

// Flicker PM, unmodified ([GR03] Tables 2 and 3): sz(0) ~ b0 + b1 ln m is an asymptotic
// form, 2-3 % off the direct sum at m = 33 (measured): 4 % tolerance.
TEST(Edf, FlickerPmTablesMatchTheDirectSum) {
  for (int d = 1; d <= 3; ++d) {
    const long m = d == 3 ? 25 : 33, n = 1000000;
    const double r = overlapped_r(n, m, d, false);
    const double norm = kTable3[d - 1].a0 + kTable3[d - 1].a1 * std::log(static_cast<double>(m));
    const Coefficients c = kTable2[1][d - 1];
    const double table = norm * norm * r / (c.a0 - c.a1 / r);
    const FiniteDifference unmodified{.order = d, .modified = false, .overlapping = true};
    EXPECT_NEAR(greenhall_edf(1, unmodified, m, n) / table, 1.0, 0.04) << "d = " << d;
  }
}

// Large N/m: white FM OADEV has edf -> r / (a0 - a1/r) with r = (N - 2m)/m, a0 = 2/3,
// a1 = 1/3 ([GR03] Table 2; SP 1065 Table 5's leading term 3(N-1)/(2m)), so
// edf m / N = 1.5 (1 - 2m/N)(1 + 1/(2r) + ...) -> 1.5 within 3 m/N.
TEST(Edf, WhiteFmGrowsLikeOneAndAHalfNOverM) {
  const long n = 1000000;
  for (long m : {40L, 100L, 1000L}) {
    const double n_over_m = static_cast<double>(n) / static_cast<double>(m);
    EXPECT_NEAR(edf(Estimator::oadev, 0, m, n) / n_over_m, 1.5, 3.0 / n_over_m) << "m = " << m;
  }
  // Doubling N doubles the EDF (to the same order).
  EXPECT_NEAR(edf(Estimator::oadev, 0, 100, 2 * n) / edf(Estimator::oadev, 0, 100, n), 2.0, 2e-3);
}

// The EDF of the FM noises never decreases when the record grows. (The PM noises are
// excluded for two real reasons: the exact white-PM EDF dips by up to 0.3 % just after
// r = M/S passes an integer, when a new strongly correlated lag enters, and [GR03]'s
// flicker-PM asymptotic form joins the direct sum with a 2-3 % step.)
TEST(Edf, MonotonicInRecordLengthForFmNoise) {
  for (EdfModel model : {EdfModel::stable32, EdfModel::sampled_phase})
    for (Estimator e : kAllEstimators)
      for (int alpha = 0; alpha >= min_alpha(e); --alpha)
        for (long m : {1L, 3L, 33L, 34L, 100L}) {
          double previous = 0.0;
          for (long n = 3; n <= 2000; n += 1 + n / 16) {
            if (term_count(e, n, m) < 1) continue;
            const double v = edf(e, alpha, m, n, model);
            ASSERT_GE(v, previous) << name(e) << " alpha " << alpha << " m " << m << " N " << n;
            previous = v;
          }
        }
}

// Always finite and positive, for every estimator, alpha, m up to the estimator's last
// term, and both models, down to the shortest records.
TEST(Edf, AlwaysFinitePositive) {
  for (EdfModel model : {EdfModel::stable32, EdfModel::sampled_phase})
    for (Estimator e : kAllEstimators)
      for (int alpha = 2; alpha >= min_alpha(e); --alpha)
        for (long n : {3L, 4L, 5L, 7L, 10L, 31L, 100L, 1001L, 100000L})
          for (long m = 1; term_count(e, n, m) >= 1; m = m < 8 ? m + 1 : m * 3) {
            const double v = edf(e, alpha, m, n, model);
            EXPECT_TRUE(std::isfinite(v) && v > 0.0)
                << name(e) << " alpha " << alpha << " m " << m << " N " << n << ": " << v;
          }
}

TEST(Edf, AlphaOutsideTheEstimatorsRangeIsAProgrammerError) {
  EXPECT_THROW(edf(Estimator::oadev, -3, 1, 100), std::logic_error);
  EXPECT_THROW(edf(Estimator::mdev, 3, 1, 100), std::logic_error);
  EXPECT_NO_THROW(edf(Estimator::ohdev, -4, 1, 100));
  EXPECT_THROW(edf(Estimator::hdev, -5, 1, 100), std::logic_error);
}

// NIST SP 1065 Table 5 as an independent cross-check where it is accurate (measured
// against the exact sampled-phase EDF): white FM to 1 % for N >= 1001 (1.5 % at N = 101);
// flicker FM at m = 1 to 2.5 % -- with the square of (N-2): without it (a widely copied
// slip) the value is ~N/2 times too small; white PM to its known asymptotic ratio
// (35/18 in [GR03] vs 2 in Table 5: exact/Table 5 -> 36/35).
TEST(Edf, AgreesWithSp1065Table5WhereItIsAccurate) {
  for (long n : {101L, 1001L, 10001L})
    for (long m : {1L, 2L, 4L, 8L, 16L, 32L, 64L}) {
      if (5 * m > n) continue;
      const double tol = n == 101 ? 0.015 : 0.01;
      const double md = static_cast<double>(m), nd = static_cast<double>(n);
      EXPECT_NEAR(
          edf(Estimator::oadev, 0, m, n, EdfModel::sampled_phase) / sp1065_table5(0, nd, md), 1.0,
          tol)
          << "N " << n << " m " << m;
    }
  for (long n : {101L, 1001L, 10001L}) {
    const double nd = static_cast<double>(n);
    const double with_square = sp1065_table5(-1, nd, 1.0);
    EXPECT_NEAR(edf(Estimator::oadev, -1, 1, n, EdfModel::sampled_phase) / with_square, 1.0, 0.025);
    const double without_square = 2 * (nd - 2) / (2.3 * nd - 4.9);
    EXPECT_GT(edf(Estimator::oadev, -1, 1, n) / without_square, nd / 4);
  }
  const double nd = 100001;
  EXPECT_NEAR(edf(Estimator::oadev, 2, 10, 100001) / sp1065_table5(2, nd, 10.0), 36.0 / 35.0, 2e-3);
}

// TOTDEV ([SP1065] Table 11): edf = b N/m - c for white, flicker, random-walk FM.
TEST(Edf, TotdevTable11) {
  const long n = 1001;
  for (long m : {1L, 16L, 256L}) {
    const double r = static_cast<double>(n) / static_cast<double>(m);
    EXPECT_DOUBLE_EQ(edf(Estimator::totdev, 0, m, n), 1.50 * r);
    EXPECT_DOUBLE_EQ(edf(Estimator::totdev, -1, m, n), 1.17 * r - 0.22);
    EXPECT_DOUBLE_EQ(edf(Estimator::totdev, -2, m, n), 0.93 * r - 0.36);
    // PM noises: the OADEV EDF (Table 11 has no PM rows).
    EXPECT_DOUBLE_EQ(edf(Estimator::totdev, 2, m, n), edf(Estimator::oadev, 2, m, n));
  }
}

// [E-HB] chi2 quantiles for nu = 10: 3.247 (2.5 %), 20.483 (97.5 %); a 95 % interval on a
// unit deviation is [sqrt(10/20.483), sqrt(10/3.247)]. Four printed digits: <= 1.5e-4
// relative on a quantile, half that on its square root.
// edf() with the lag sums kept between calls (the DAVAR point classes' path,
// edf_cache.hpp) must equal edf() to the bit: every estimator and phase model, every
// alpha it measures, factors across the direct, tabulated and J = M branches, and
// record lengths from the shortest each factor allows, one cache per (estimator,
// model, m) as the engine keeps one per factor.
TEST(Edf, CachedLagSumsEqualTheDirectEvaluationToTheBit) {
  long compared = 0, mismatched = 0;
  for (const Estimator e : {Estimator::adev, Estimator::oadev, Estimator::mdev, Estimator::hdev,
                            Estimator::ohdev, Estimator::totdev})
    for (const EdfModel model : {EdfModel::stable32, EdfModel::sampled_phase})
      for (const long m : {1L, 2L, 3L, 7L, 16L, 33L, 34L, 50L, 200L, 1500L}) {
        detail::EdfLagCache cache;
        for (int alpha = traits(e).min_alpha; alpha <= traits(e).max_alpha; ++alpha)
          for (long n = 4 * m + 2; n < 4 * m + 2 + 400; n += 7) {
            if (term_count(e, n, m) < 1) continue;
            const double direct = edf(e, alpha, m, n, model);
            const double cached = detail::edf(e, alpha, m, n, model, cache);
            ++compared;
            if (std::memcmp(&direct, &cached, sizeof(double)) != 0) ++mismatched;
          }
      }
  EXPECT_GT(compared, 10000);
  EXPECT_EQ(mismatched, 0) << "of " << compared;
  std::printf("cached EDF lag sums: %ld cases compared\n", compared);
}

TEST(DeviationInterval, MatchesPublishedChiSquareQuantiles) {
  const Interval ci = deviation_interval(1.0, 10.0, 0.95);
  EXPECT_NEAR(ci.low, std::sqrt(10.0 / 20.483), 1e-4);
  EXPECT_NEAR(ci.high, std::sqrt(10.0 / 3.247), 2e-4);
  // nu = 5: 0.831 (2.5 %), 12.833 (97.5 %).
  const Interval c5 = deviation_interval(2.0, 5.0, 0.95);
  EXPECT_NEAR(c5.low, 2.0 * std::sqrt(5.0 / 12.833), 2e-4);
  EXPECT_NEAR(c5.high, 2.0 * std::sqrt(5.0 / 0.831), 2e-3);
}

// The quantiles are evaluated in double (Boost's promote_double<false>, for speed); Boost's
// default evaluation in long double is the independent check: over nu from 1 to 1e8 and
// the tails in use, the intervals agree to a few ulps (5.1e-16 measured, printed), far
// inside 1e-13 (a quantile off by one part in 1e13 would be a different algorithm).
TEST(DeviationInterval, DoubleEvaluationAgreesWithLongDouble) {
  double worst = 0.0;
  for (double nu = 1.0; nu < 1e8; nu *= 1.37)
    for (const double confidence : {0.5, 0.683, 0.9, 0.95, 0.99, 1.0 - 1e-9}) {
      const double q = (1.0 - confidence) / 2.0;
      const boost::math::chi_squared chi2(nu);  // long double inside
      const double low = std::sqrt(nu / boost::math::quantile(boost::math::complement(chi2, q)));
      const double high = std::sqrt(nu / boost::math::quantile(chi2, q));
      const Interval ci = deviation_interval(1.0, nu, confidence);
      worst = std::max({worst, std::fabs(ci.low - low) / low, std::fabs(ci.high - high) / high});
    }
  EXPECT_LT(worst, 1e-13);
  std::printf("double against long-double quantiles: worst relative difference %.3g\n", worst);
}

TEST(DeviationInterval, BracketsTheDeviationAndNarrowsWithEdf) {
  double previous_width = INFINITY;
  for (double nu : {1.0, 2.5, 10.0, 100.0, 1e4, 1e6}) {
    const Interval ci = deviation_interval(3.0, nu, 0.683);
    EXPECT_LT(ci.low, 3.0);
    EXPECT_GT(ci.high, 3.0);
    EXPECT_LT(ci.high - ci.low, previous_width);
    previous_width = ci.high - ci.low;
  }
  const Interval zero = deviation_interval(0.0, 10.0, 0.683);
  EXPECT_EQ(zero.low, 0.0);
  EXPECT_EQ(zero.high, 0.0);
}

TEST(DeviationInterval, ConfidenceOutsideZeroOneIsAnInputError) {
  for (double c : {0.0, 1.0, 1.2, -0.1, std::nan("")}) {
    try {
      deviation_interval(1.0, 10.0, c);
      ADD_FAILURE() << "no InputError for confidence " << c;
    } catch (const InputError& e) {
      EXPECT_EQ(e.context().key, "confidence");
    }
  }
}

// Monte Carlo coverage of the 68.3 % OADEV interval for white FM (white rate noise, unit
// variance per sample, tau0 = 1 s: true AVAR = 1/m exactly), 2000 records of 1024
// samples. Each record covers or not independently, so the coverage count is binomial:
// its standard error is sqrt(p (1 - p) / 2000) = 0.0104 for p = 0.683, and the test
// allows 3 of them. The sampled-phase model must give 0.683. Stable32's model is checked
// against its own prediction: if the true EDF is nu (sampled model) and the interval is
// built with nu' (Stable32's), it covers with probability
// F_nu(nu q_hi(nu')/nu') - F_nu(nu q_lo(nu')/nu'), e.g. 0.645 at m = 1.
TEST(EdfMonteCarlo, OadevIntervalCoverageForWhiteFm) {
  constexpr int kRecords = 2000;
  constexpr long kSamples = 1024;
  const std::vector<long> ms{1, 4, 16};
  const long n_phase = kSamples + 1;
  boost::random::mt19937_64 rng(20240613);
  boost::random::normal_distribution<double> normal(0.0, 1.0);
  std::vector<int> covered_sampled(ms.size(), 0), covered_stable32(ms.size(), 0);
  std::vector<double> rate(kSamples);
  for (int r = 0; r < kRecords; ++r) {
    for (auto& v : rate) v = normal(rng);
    const std::vector<double> x = phase_from_rate(rate, 1.0);
    for (std::size_t k = 0; k < ms.size(); ++k) {
      const long m = ms[k];
      const double truth = std::sqrt(1.0 / static_cast<double>(m));
      const double dev = std::sqrt(oavar(x, 1.0, m).variance);
      const Interval a = deviation_interval(
          dev, edf(Estimator::oadev, 0, m, n_phase, EdfModel::sampled_phase), 0.683);
      const Interval b =
          deviation_interval(dev, edf(Estimator::oadev, 0, m, n_phase, EdfModel::stable32), 0.683);
      covered_sampled[k] += a.low <= truth && truth <= a.high;
      covered_stable32[k] += b.low <= truth && truth <= b.high;
    }
  }
  auto three_se = [&](double p) { return 3.0 * std::sqrt(p * (1.0 - p) / kRecords); };
  for (std::size_t k = 0; k < ms.size(); ++k) {
    const long m = ms[k];
    const double observed = static_cast<double>(covered_sampled[k]) / kRecords;
    EXPECT_NEAR(observed, 0.683, three_se(0.683)) << "sampled model, m = " << m;

    const double nu = edf(Estimator::oadev, 0, m, n_phase, EdfModel::sampled_phase);
    const double nu_s32 = edf(Estimator::oadev, 0, m, n_phase, EdfModel::stable32);
    const boost::math::chi_squared used(nu_s32), truth(nu);
    const double q_lo = boost::math::quantile(used, 0.317 / 2) / nu_s32;
    const double q_hi = boost::math::quantile(used, 1 - 0.317 / 2) / nu_s32;
    const double predicted =
        boost::math::cdf(truth, nu * q_hi) - boost::math::cdf(truth, nu * q_lo);
    const double observed_s32 = static_cast<double>(covered_stable32[k]) / kRecords;
    EXPECT_NEAR(observed_s32, predicted, three_se(predicted)) << "Stable32 model, m = " << m;
    std::printf(
        "m = %2ld: coverage %.4f (sampled, nu %.1f); %.4f (Stable32, nu %.1f, predicted %.4f)\n", m,
        observed, nu, observed_s32, nu_s32, predicted);
  }
}

// --confidence's usable range (kMinConfidence, kMaxConfidence) gives finite intervals
// for every EDF the engine produces (>= 1) up to far beyond any record's (1e15), and
// never a Boost.Math overflow or evaluation error: the upper quantile is a complement
// (1 - p/2 rounds to 1 at 0.9999999999999999), and past nu = 1e8 the Wilson-Hilferty
// cube replaces Boost's series, which give up near nu = 1e12.
TEST(DeviationInterval, FiniteAtTheEndsOfTheConfidenceRangeForSmallAndHugeEdf) {
  for (double nu : {1.0, 1.5, 2.0, 10.0, 1e3, 1e6, 1e8, 1.0000001e8, 1e9, 1e12, 1e15})
    for (double confidence : {kMinConfidence, 0.683, 0.95, kMaxConfidence, 0.9999999999999999}) {
      Interval ci;
      ASSERT_NO_THROW(ci = deviation_interval(2.0, nu, confidence)) << "nu " << nu << " confidence " << confidence;
      EXPECT_TRUE(std::isfinite(ci.low) && std::isfinite(ci.high)) << nu << " " << confidence;
      EXPECT_GT(ci.low, 0.0) << nu << " " << confidence;
      EXPECT_LE(ci.low, ci.high) << nu << " " << confidence;
      // Both ends bracket the chi-square median, which lies below nu: high >= dev.
      EXPECT_GE(ci.high, 2.0) << nu << " " << confidence;
    }
}

TEST(DeviationInterval, WilsonHilfertyTakesOverContinuously) {
  // Just below and above the switch the two quantile sources agree to ~1e-11.
  for (double confidence : {0.683, 0.95, kMaxConfidence}) {
    const Interval below = deviation_interval(1.0, 1e8, confidence);
    const Interval above = deviation_interval(1.0, 1e8 * (1.0 + 1e-15), confidence);
    EXPECT_NEAR(above.low / below.low, 1.0, 1e-10) << confidence;
    EXPECT_NEAR(above.high / below.high, 1.0, 1e-10) << confidence;
  }
  // Far above it the interval is the normal one, 1 -+ z / sqrt(2 nu), to O(1/nu).
  const Interval ci = deviation_interval(1.0, 1e12, 0.95);
  EXPECT_NEAR(ci.high - 1.0, 1.959963984540054 / std::sqrt(2e12), 1e-9);
}

TEST(DeviationInterval, MatchesBoostWhereBoostIsExact) {
  // Below the switch the bounds are NIST SP 1065 eq. 5.46 with Boost's quantiles.
  for (double nu : {1.0, 7.5, 300.0})
    for (double confidence : {0.683, 0.95}) {
      const boost::math::chi_squared chi2(nu);
      const double p = 1.0 - confidence;
      const Interval ci = deviation_interval(1.5, nu, confidence);
      EXPECT_NEAR(ci.low, std::sqrt(nu * 2.25 / boost::math::quantile(chi2, 1.0 - p / 2.0)), 1e-12);
      EXPECT_NEAR(ci.high, std::sqrt(nu * 2.25 / boost::math::quantile(chi2, p / 2.0)), 1e-12);
    }
}

TEST(DeviationInterval, AnEdfBelowOneThatLeavesNoFiniteBoundIsNamed) {
  // Only a curve file can state such an EDF; the engine's are >= 1.
  try {
    deviation_interval(1.0, 1e-3, 0.95);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.context().key, "edf");
  }
}

TEST(DeviationInterval, EngineEdfsAreAtLeastOne) {
  // The premise of the usable confidence range: every EDF the engine computes is >= 1.
  for (EdfModel model : {EdfModel::stable32, EdfModel::sampled_phase})
    for (Estimator e : kAllEstimators)
      for (int alpha = 2; alpha >= min_alpha(e); --alpha)
        for (long n : {3L, 4L, 5L, 7L, 10L, 31L, 100L, 1001L, 100000L})
          for (long m = 1; term_count(e, n, m) >= 1; m = m < 8 ? m + 1 : m * 3)
            EXPECT_GE(edf(e, alpha, m, n, model), 1.0) << name(e) << " alpha " << alpha << " m " << m << " N " << n;
}
