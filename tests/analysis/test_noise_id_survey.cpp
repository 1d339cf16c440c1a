// The noise identification of a whole grid (the Allan engine surveys every averaging
// factor's decimated series in one sweep over the record, noise_id.cpp) against
// (1) identify_noise() called per tau, and (2) an independent, plain implementation of
// the lag-1 rule written here (Riley & Greenhall 2004, as noise_id.hpp states it:
// decimate, remove the least-squares quadratic, difference while delta >= 0.25, two-pass
// sample moments). The library sums in lanes and takes the abscissa's power sums in
// closed form (other roundings), so delta agrees to rounding only: a detrended value
// carries ~eps max|z| of rounding, which the differences amplify against their own
// spread (random-run phase: |z| ~ 1e8 against third differences ~ 1, so ~1e-8 in the
// differences, ~1e-9 measured in delta); tolerance 1e-6. Alpha agrees exactly, except at
// a tie (2 delta within 1e-6 of a half-integer), checked not to occur on these records.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <boost/random/mersenne_twister.hpp>
#include <boost/random/normal_distribution.hpp>
#include <cmath>
#include <string>
#include <vector>

#include "gyronoise/analysis/allan.hpp"
#include "gyronoise/analysis/noise_id.hpp"
#include "gyronoise/analysis/tau_grid.hpp"
#include "analysis/noise_support.hpp"

using namespace gyronoise::analysis;

namespace {

using gyronoise::test::integrate;
using gyronoise::test::Rng;
using gyronoise::test::white;




/// A white-FM phase plus a random walk FM and a quadratic drift: the decisions span
/// alpha 0 .. -2 along the grid, and the detrending matters.
std::vector<double> mixed_record(long n, Rng& rng) {
  std::vector<double> x = integrate(white(n, rng));
  const std::vector<double> walk = integrate(integrate(white(n, rng)));
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double t = static_cast<double>(i);
    x[i] += 1e-3 * walk[i] + 2.0 + 1e-2 * t + 3e-6 * t * t;
  }
  return x;
}

struct Record {
  std::string name;
  std::vector<double> phase;
};

std::vector<Record> records() {
  Rng rng(20261216);
  const long n = 6000;
  return {{"white PM", white(n, rng)},
          {"white FM", integrate(white(n, rng))},
          {"random-walk FM", integrate(integrate(white(n, rng)))},
          {"random-run FM", integrate(integrate(integrate(white(n, rng))))},
          {"mixed with drift", mixed_record(n, rng)},
          // longer than one sweep round of the survey (2^15 points): pieces across rounds
          {"mixed, 70001 points", mixed_record(70000, rng)}};
}

struct PlainLag1 {
  double delta = 0.0;
  int differences = 0;
};

/// delta = r1 / (1 + r1) of v about its mean, moments by two passes.
double plain_delta(const std::vector<double>& v) {
  double mean = 0.0;
  for (double a : v) mean += a;
  mean /= static_cast<double>(v.size());
  double lag0 = 0.0, lag1 = 0.0;
  for (std::size_t k = 0; k < v.size(); ++k) {
    lag0 += (v[k] - mean) * (v[k] - mean);
    if (k > 0) lag1 += (v[k] - mean) * (v[k - 1] - mean);
  }
  const double r1 = lag1 / lag0;
  return r1 / (1.0 + r1);
}

/// Solves the 3 x 3 system a c = b by Gaussian elimination with partial pivoting.
std::array<double, 3> solve3(std::array<std::array<double, 3>, 3> a, std::array<double, 3> b) {
  for (int col = 0; col < 3; ++col) {
    int pivot = col;
    for (int row = col + 1; row < 3; ++row)
      if (std::fabs(a[row][col]) > std::fabs(a[pivot][col])) pivot = row;
    std::swap(a[col], a[pivot]);
    std::swap(b[col], b[pivot]);
    for (int row = col + 1; row < 3; ++row) {
      const double f = a[row][col] / a[col][col];
      for (int j = col; j < 3; ++j) a[row][j] -= f * a[col][j];
      b[row] -= f * b[col];
    }
  }
  std::array<double, 3> c{};
  for (int row = 2; row >= 0; --row) {
    double s = b[row];
    for (int j = row + 1; j < 3; ++j) s -= a[row][j] * c[j];
    c[row] = s / a[row][row];
  }
  return c;
}

/// The lag-1 rule of noise_id.hpp step 1, written plainly: z = x[0], x[m], ...; its
/// least-squares quadratic in u = (k - (n-1)/2) / n removed (normal equations);
/// differenced while delta >= 0.25.
PlainLag1 plain_lag1(const std::vector<double>& x, long m, int dmax) {
  std::vector<double> z;
  for (std::size_t i = 0; i < x.size(); i += static_cast<std::size_t>(m)) z.push_back(x[i]);
  const auto n = static_cast<double>(z.size());
  auto u = [&](std::size_t k) { return (static_cast<double>(k) - 0.5 * (n - 1.0)) / n; };
  std::array<std::array<double, 3>, 3> a{};
  std::array<double, 3> b{};
  for (std::size_t k = 0; k < z.size(); ++k) {
    const std::array<double, 3> basis = {1.0, u(k), u(k) * u(k)};
    for (int i = 0; i < 3; ++i) {
      b[i] += basis[i] * z[k];
      for (int j = 0; j < 3; ++j) a[i][j] += basis[i] * basis[j];
    }
  }
  const std::array<double, 3> c = solve3(a, b);
  std::vector<double> v(z.size());
  for (std::size_t k = 0; k < z.size(); ++k) v[k] = z[k] - (c[0] + c[1] * u(k) + c[2] * u(k) * u(k));
  for (int d = 0;; ++d) {
    const double delta = plain_delta(v);
    if (delta < 0.25 || d >= dmax) return {delta, d};
    for (std::size_t k = v.size() - 1; k > 0; --k) v[k] -= v[k - 1];
    v.erase(v.begin());
  }
}

}  // namespace

// Every m with at least 30 tau-averages (the lag-1 rule's domain) on each record, for
// the Allan family (dmax 2) and the Hadamard family (dmax 3).
TEST(NoiseIdSurvey, Lag1AgreesWithPlainImplementation) {
  int ties = 0, compared = 0;
  for (const Record& r : records()) {
    const long n = static_cast<long>(r.phase.size());
    for (Estimator e : {Estimator::oadev, Estimator::ohdev}) {
      const int dmax = e == Estimator::ohdev ? 3 : 2;
      for (long m = 1; (n - 1) / m >= 30; m += 1 + m / 8) {
        const NoiseIdResult got = identify_noise(r.phase, m, e);
        ASSERT_EQ(got.method, NoiseIdMethod::lag1_autocorrelation) << r.name << " m=" << m;
        const PlainLag1 want = plain_lag1(r.phase, m, dmax);
        EXPECT_EQ(got.differences, want.differences) << r.name << " m=" << m;
        EXPECT_NEAR(got.statistic, want.delta, 1e-6) << r.name << " m=" << m;
        const double twice = 2.0 * want.delta;
        if (std::fabs(twice - std::floor(twice) - 0.5) < 2e-6) {
          ++ties;
          continue;
        }
        const int alpha = std::clamp(2 - static_cast<int>(std::lround(twice)) - 2 * want.differences,
                                     dmax == 3 ? -4 : -2, 2);
        EXPECT_EQ(got.alpha, alpha) << r.name << " m=" << m;
        ++compared;
      }
    }
  }
  EXPECT_EQ(ties, 0);
  EXPECT_GT(compared, 300);
}

// Stable32's rule through the engine (one survey for the whole grid) gives
// identify_noise's alpha at each tau, the previous point's alpha carried as the
// fallback, on every grid kind and for all seven estimators: lag-1 points, B1 / R(n)
// points and fallbacks alike.
TEST(NoiseIdSurvey, EngineMatchesPerTauIdentification) {
  std::vector<TauGrid> grids;
  for (const char* text : {"octave", "decade", "all", "log:40"}) grids.push_back(TauGrid::parse(text));
  for (const Record& r : records()) {
    for (Estimator e : kAllEstimators) {
      for (const TauGrid& grid : grids) {
        AllanOptions o;
        o.taus = grid;
        o.noise.mode = NoiseIdPolicy::Mode::stable32;
        const AllanCurve curve = allan(e, r.phase, 1.0, o);
        int previous = 0;
        for (const AllanPoint& p : curve.points) {
          const int expected = identify_alpha(r.phase, p.m, e, previous);
          ASSERT_EQ(p.alpha, expected) << r.name << " " << name(e) << " m=" << p.m;
          previous = expected;
        }
      }
    }
  }
}

// The default (carried) identification through the survey equals the rule of
// noise_id.hpp computed directly with identify_alpha per factor: identify_noise's own
// reading where kTrustedAverages tau-averages remain, else the minimum of the reading
// and the alpha of the power of two below.
namespace {
int carried_alpha(std::span<const double> x, long m, Estimator e) {
  if (m == 1 || static_cast<long>(x.size() - 1) / m >= kTrustedAverages) return identify_alpha(x, m, e, 0);
  long below = 1;
  while (below <= (m - 1) / 2) below *= 2;
  const int carried = carried_alpha(x, below, e);
  return std::min(identify_alpha(x, m, e, carried), carried);
}
}  // namespace

TEST(NoiseIdSurvey, DefaultEngineMatchesTheCarriedRulePerTau) {
  for (const Record& r : records()) {
    for (Estimator e : kAllEstimators) {
      for (const char* text : {"octave", "all", "log:40"}) {
        AllanOptions o;
        o.taus = TauGrid::parse(text);
        const AllanCurve curve = allan(e, r.phase, 1.0, o);
        for (const AllanPoint& p : curve.points)
          ASSERT_EQ(p.alpha, carried_alpha(r.phase, p.m, e)) << r.name << " " << name(e) << " " << text << " m=" << p.m;
      }
    }
  }
}
