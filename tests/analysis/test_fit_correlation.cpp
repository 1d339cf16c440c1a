// The model of the points' joint scatter behind the weighted fits' intervals
// (analysis::point_scatter_model, analysis/src/fit_correlation.hpp), checked three ways:
// against a brute-force sum of its defining formula, against closed forms and the
// Greenhall-Riley EDF, and against Monte Carlo records.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include <boost/math/special_functions/trigamma.hpp>
#include <boost/random/mersenne_twister.hpp>
#include <boost/random/normal_distribution.hpp>

#include "gyronoise/analysis/edf.hpp"
#include "gyronoise/analysis/fit.hpp"
#include "gyronoise/core/error.hpp"
#include "gyronoise/core/noise_model.hpp"

using namespace gyronoise;
using namespace gyronoise::analysis;

namespace {

constexpr double kTau0 = 0.01;

/// An octave OADEV curve shape for an n-point record (deviations are not used by the
/// scatter model but must be valid).
FitInput octave_input(long n) {
  FitInput in;
  in.n_phase_points = n;
  in.tau0 = kTau0;
  for (long m = 1; m <= (n - 1) / 4; m *= 2) {
    AllanPoint p;
    p.m = m;
    p.tau_s = static_cast<double>(m) * kTau0;
    p.n_terms = n - 2 * m;
    p.deviation = 1.0;
    p.edf = 1.0;
    in.points.push_back(p);
  }
  return in;
}

/// Brute force of the definition: the generalized autocovariance of phase per term
/// (white PM Q^2 delta(h); white FM -N^2 tau0 |h| / 2; flicker FM B^2 tau0^2 h^2 ln|h| /
/// (2 pi); random-walk FM K^2 tau0^3 |h|^3 / 12), C(L) = sum_{p,q} a_p a'_q G(L + q k - p m)
/// for the second differences (taps 1, -2, 1), and Cov(s_m, s_k) proportional to
/// sum over EVERY lag of count(L) C(L)^2, count(L) the overlapping index pairs.
double brute_covariance(const NoiseCoefficients& c, long n, long m, long k) {
  const double taps[3] = {1.0, -2.0, 1.0};
  auto g = [&](long h) {
    const double a = std::fabs(static_cast<double>(h));
    double v = (h == 0 ? c.Q * c.Q : 0.0) - c.N * c.N * kTau0 * a / 2.0 +
               c.K * c.K * std::pow(kTau0, 3) * a * a * a / 12.0;
    if (h != 0) v += c.B * c.B * kTau0 * kTau0 * a * a * std::log(a) / (2.0 * std::numbers::pi);
    return v;
  };
  const long n1 = n - 2 * m, n2 = n - 2 * k;
  double sum = 0.0, linear = 0.0;
  for (long lag = -(n1 - 1); lag <= n2 - 1; ++lag) {
    double cl = 0.0;
    for (int p = 0; p < 3; ++p)
      for (int q = 0; q < 3; ++q) cl += taps[p] * taps[q] * g(lag + q * k - p * m);
    const double count = static_cast<double>(std::min(n1, n2 - lag) - std::max(0L, -lag));
    sum += count * cl * cl;
    linear += count * cl;
  }
  // A rate ramp R adds the constant R (m tau0)^2 to every second difference of phase:
  // Cov(z^2, z'^2) = 2 C^2 + 4 d d' C for z = d + e.
  const double d_m = c.R * std::pow(static_cast<double>(m) * kTau0, 2);
  const double d_k = c.R * std::pow(static_cast<double>(k) * kTau0, 2);
  return (2.0 * sum + 4.0 * d_m * d_k * linear) / (static_cast<double>(n1) * static_cast<double>(n2) * 4.0 * static_cast<double>(m * m) *
                      static_cast<double>(k * k) * std::pow(kTau0, 4));
}

NoiseCoefficients mixture() {
  NoiseCoefficients c;
  c.Q = 2e-6;
  c.N = 1e-4;
  c.B = 3e-5;
  c.K = 2e-5;
  return c;
}

}  // namespace

TEST(FitScatterModel, MatchesTheBruteForceSum) {
  // The model sums lags by exact pieces and Gauss-Legendre/Gregory quadrature; the
  // quadrature's error, measured at 6e-5 of the variances, sets the tolerance 2e-4.
  const long n = 2049;
  const FitInput in = octave_input(n);
  NoiseCoefficients only_b;
  only_b.B = 1e-4;
  NoiseCoefficients with_ramp = mixture();
  with_ramp.R = 1e-5;  // rad/s^2: its Allan variance passes the noise's at the last taus
  for (const NoiseCoefficients& c : {mixture(), only_b, with_ramp}) {
    const PointScatterModel s = point_scatter_model(in, c, RampModel::deterministic);
    const std::size_t M = in.points.size();
    for (std::size_t j = 0; j < M; ++j) {
      const long m = in.points[j].m;
      const double var = brute_covariance(c, n, m, m);
      const double avar = model::avar(c, in.points[j].tau_s);
      EXPECT_NEAR(s.edf[j] / (2.0 * avar * avar / var), 1.0, 2e-4) << "m " << m;
      for (std::size_t k = j + 1; k < M; ++k) {
        const long mk = in.points[k].m;
        const double rho = brute_covariance(c, n, m, mk) / std::sqrt(var * brute_covariance(c, n, mk, mk));
        EXPECT_NEAR(s.correlation[j * M + k], rho, 2e-4) << m << " vs " << mk;
        EXPECT_DOUBLE_EQ(s.correlation[j * M + k], s.correlation[k * M + j]);
      }
      EXPECT_EQ(s.correlation[j * M + j], 1.0);
    }
  }
}

TEST(FitScatterModel, ClosedFormsAndGreenhallRiley) {
  // m = 1, white FM: the second differences are tau0 (y[i+1] - y[i]), an MA(1) with
  // lag-1 correlation -1/2, so Var(mean of n squares) = 2 sigma^4 (n + (n - 1) / 2) / n^2
  // and nu = 2 n^2 / (3 n - 1) exactly, n = N - 2.
  const long n = 100001;
  const FitInput in = octave_input(n);
  NoiseCoefficients white;
  white.N = 1e-3;
  const PointScatterModel s = point_scatter_model(in, white);
  const double terms = static_cast<double>(n - 2);
  EXPECT_NEAR(s.edf[0] / (2.0 * terms * terms / (3.0 * terms - 1.0)), 1.0, 1e-9);
  // For m >= 64 the discrete record is in the continuous-time limit that Greenhall and
  // Riley's algorithm computes: the two independent implementations agree within 1 %.
  const NoiseCoefficients pure[] = {{.Q = 1e-6}, {.N = 1e-3}, {.B = 1e-4}, {.K = 1e-4}};
  const int alpha[] = {2, 0, -1, -2};
  for (int t = 0; t < 4; ++t) {
    const PointScatterModel p = point_scatter_model(in, pure[t]);
    for (std::size_t j = 0; j < in.points.size(); ++j) {
      if (in.points[j].m < 64) continue;
      EXPECT_NEAR(p.edf[j] / edf(Estimator::oadev, alpha[t], in.points[j].m, n), 1.0, 0.01)
          << "alpha " << alpha[t] << " m " << in.points[j].m;
    }
  }
}

TEST(FitScatterModel, MatchesMonteCarloRecords) {
  // 400 records each of white FM and of random-walk FM (interval-averaged, docs/theory.md
  // s.2), 4097 phase points. Tolerances, 3 standard errors: of a correlation estimate
  // (1 - rho^2) / sqrt(T), of a variance ratio sqrt(2 / (T - 1)).
  constexpr int kTrials = 400;
  const long n = 4097;
  const FitInput in = octave_input(n);
  const std::size_t M = in.points.size();
  boost::random::mt19937_64 rng(2718);
  boost::random::normal_distribution<double> gauss;
  for (int type = 0; type < 2; ++type) {
    NoiseCoefficients c;
    (type == 0 ? c.N : c.K) = 1e-3;
    std::vector<std::vector<double>> logs(M);
    for (int t = 0; t < kTrials; ++t) {
      std::vector<double> x(static_cast<std::size_t>(n), 0.0);
      double walk = 0.0;
      for (long i = 0; i + 1 < n; ++i) {
        double y = 0.0;
        if (type == 0) {
          y = c.N / std::sqrt(kTau0) * gauss(rng);
        } else {
          const double next = walk + c.K * std::sqrt(kTau0) * gauss(rng);
          y = 0.5 * (walk + next) + c.K * std::sqrt(kTau0 / 12.0) * gauss(rng);
          walk = next;
        }
        x[static_cast<std::size_t>(i + 1)] = x[static_cast<std::size_t>(i)] + kTau0 * y;
      }
      for (std::size_t j = 0; j < M; ++j) {
        const long m = in.points[j].m;
        double sum = 0.0;
        for (long i = 0; i + 2 * m < n; ++i) {
          const double d = x[static_cast<std::size_t>(i + 2 * m)] - 2.0 * x[static_cast<std::size_t>(i + m)] +
                           x[static_cast<std::size_t>(i)];
          sum += d * d;
        }
        logs[j].push_back(std::log(sum));
      }
    }
    const PointScatterModel s = point_scatter_model(in, c);
    std::vector<double> mean(M, 0.0), var(M, 0.0);
    for (std::size_t j = 0; j < M; ++j) {
      for (double v : logs[j]) mean[j] += v / kTrials;
      for (double v : logs[j]) var[j] += (v - mean[j]) * (v - mean[j]) / (kTrials - 1);
    }
    for (std::size_t j = 0; j + 1 < M; ++j) {
      double cov = 0.0;
      for (int t = 0; t < kTrials; ++t) cov += (logs[j][t] - mean[j]) * (logs[j + 1][t] - mean[j + 1]) / (kTrials - 1);
      const double rho = s.correlation[j * M + j + 1];
      EXPECT_NEAR(cov / std::sqrt(var[j] * var[j + 1]), rho, 3.0 * (1.0 - rho * rho) / std::sqrt(kTrials))
          << "type " << type << " m " << in.points[j].m;
      EXPECT_NEAR(var[j] / boost::math::trigamma(s.edf[j] / 2.0), 1.0, 3.0 * std::sqrt(2.0 / (kTrials - 1)))
          << "type " << type << " m " << in.points[j].m;
    }
  }
}

TEST(FitScatterModel, NeedsTheRecordAndANoise) {
  FitInput in = octave_input(1001);
  EXPECT_THROW(point_scatter_model(in, NoiseCoefficients{}), InputError);
  in.n_phase_points = 0;
  in.tau0 = 0.0;
  EXPECT_THROW(point_scatter_model(in, mixture()), InputError);
}
