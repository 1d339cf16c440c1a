// Equivalent degrees of freedom of the Allan-family estimators and chi-square intervals.
//
// Sources:
//  [GR03] C. A. Greenhall and W. J. Riley, "Uncertainty of stability variances based on
//         finite differences", Proc. 35th PTTI Meeting, 2003 (the algorithm Stable32 uses).
//         Its named quantities are kept: the kernels sw, sx, sz, the sum BasicSum, the
//         case split at J_max = 100, Tables 1-3 (the large-r coefficients).
//  [SP1065] W. J. Riley, "Handbook of Frequency Stability Analysis", NIST SP 1065, 2008:
//         eq. (5.46) chi-square interval, Table 11 total-variance EDF.
//
// The Greenhall-Riley model: a variance estimator is the mean of squares of z_n, the d-th
// difference (d = 2 Allan, 3 Hadamard) of phase averaged over tau/F (F = 1 modified,
// F = m unmodified), taken at stride tau/S (S = 1 non-overlapped, S = m overlapped). Its
// EDF is 2 E^2 / Var of that mean under a Gaussian power-law noise S_y(f) ~ f^alpha; the
// autocovariance of z at lag t (in units of tau) is proportional to sz(t).
//
// EdfModel::stable32 follows the paper's case split exactly (what Stable32 computes).
// EdfModel::sampled_phase differs only for the FM noises (alpha <= 0) in the direct-sum
// branches: phase enters as point samples (F = infinity; for the modified variances the
// mean of m point samples), which is the exact covariance of a record of samples. The
// paper's F = m (phase averaged over tau0) is needed for the PM noises, whose point
// samples have no continuous-time limit, but misstates the FM EDF at small m: for white
// FM OADEV on 1025 points by +17 % at m = 1 and -11 % at m = 4 (test_edf.cpp checks both
// models by brute force and Monte Carlo).
#include "gyronoise/analysis/edf.hpp"

#include <algorithm>
#include <array>
#include <boost/math/distributions/chi_squared.hpp>
#include <boost/math/distributions/normal.hpp>
#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include "edf_cache.hpp"
#include "gyronoise/analysis/estimators.hpp"
#include "gyronoise/core/error.hpp"

namespace gyronoise::analysis {
namespace {


/// [GR03] J_max: above this many lags the sum (10) is replaced by its
/// asymptotic form (Tables 1-3).
constexpr double kJmax = 100.0;

/// t^k ln|t|, continuous at t = 0 (value 0) for k >= 1.
double pow_log(double t, int k) {
  if (t == 0.0) return 0.0;
  return std::pow(t, k) * std::log(std::fabs(t));
}

/// [GR03] sw: the generalized autocovariance kernel of phase for S_y ~ f^alpha.
double sw(double t, int alpha) {
  const double a = std::fabs(t);
  switch (alpha) {
    case 2:
      return -a;
    case 1:
      return pow_log(t, 2);
    case 0:
      return a * a * a;
    case -1:
      return -pow_log(t, 4);
    case -2:
      return -std::pow(a, 5);
    case -3:
      return pow_log(t, 6);
    case -4:
      return std::pow(a, 7);
    default:
      break;
  }
  throw std::logic_error("greenhall sw: alpha " + std::to_string(alpha) + " outside [-4, 2]");
}

/// Even derivatives sw''(t), sw''''(t), sw^(6)(t) for t != 0 (|t| is used; sw is even).
/// They give the second central difference of sw with a small step h without the
/// cancellation of the direct formula (see sx): 2 sw(t) - sw(t-h) - sw(t+h) =
/// -h^2 sw'' - h^4 sw''''/12 - h^6 sw^(6)/360 - O(h^8 sw^(8)).
std::array<double, 3> sw_even_derivatives(double t, int alpha) {
  const double a = std::fabs(t);
  const double l = std::log(a);
  // The sign of each kernel of sw is carried through.
  switch (alpha) {
    case 2:
      return {0.0, 0.0, 0.0};
    case 1:
      return {2.0 * l + 3.0, -2.0 / (a * a), -12.0 / std::pow(a, 4)};
    case 0:
      return {6.0 * a, 0.0, 0.0};
    case -1:
      return {-(12.0 * a * a * l + 7.0 * a * a), -(24.0 * l + 50.0), 24.0 / (a * a)};
    case -2:
      return {-20.0 * a * a * a, -120.0 * a, 0.0};
    case -3:
      return {30.0 * std::pow(a, 4) * l + 11.0 * std::pow(a, 4), 360.0 * a * a * l + 342.0 * a * a,
              720.0 * l + 1764.0};
    case -4:
      return {42.0 * std::pow(a, 5), 840.0 * a * a * a, 5040.0 * a};
    default:
      break;
  }
  throw std::logic_error("greenhall sw: alpha " + std::to_string(alpha) + " outside [-4, 2]");
}

/// How phase enters the d-th difference. [GR03] averages it over tau/F (F = 1 for the
/// modified variances, F = m otherwise); F = infinity means point samples. The
/// discrete form (discrete_m > 0) is the average of discrete_m point samples spaced
/// tau/discrete_m: the exact modified filter of sampled data.
struct PhaseFilter {
  double F = std::numeric_limits<double>::infinity();
  long discrete_m = 0;
};

PhaseFilter averaged(double F) { return {F, 0}; }
PhaseFilter point_samples() { return {}; }
PhaseFilter discrete_average(long m) { return {std::numeric_limits<double>::infinity(), m}; }

/// Second central difference of sw over the step h = 1/F, times F^2.
double averaged_kernel(double t, double F, int alpha) {
  const double h = 1.0 / F;
  // Far from the origin (|t| >> h) the direct second difference loses ~ (t/h)^2 ulps;
  // use its Taylor series there (truncation ~ (h/t)^8, negligible past 1000 steps).
  if (std::fabs(t) > 1000.0 * h) {
    const auto d = sw_even_derivatives(t, alpha);
    return -(d[0] + h * h * d[1] / 12.0 + h * h * h * h * d[2] / 360.0);
  }
  return F * F * (2.0 * sw(t, alpha) - sw(t - h, alpha) - sw(t + h, alpha));
}

/// Kernel of the mean of m point samples spaced 1/m: sum_k (m - |k|) sw(t + k/m, alpha+2),
/// up to a constant factor (the EDF is a ratio of kernels, so constants cancel).
double discrete_average_kernel(double t, long m, int alpha) {
  const double md = static_cast<double>(m);
  double sum = md * sw(t, alpha + 2);
  for (long k = 1; k < m; ++k) {
    const double u = static_cast<double>(k) / md;
    sum += (md - static_cast<double>(k)) * (sw(t - u, alpha + 2) + sw(t + u, alpha + 2));
  }
  return sum / (md * md);
}

/// [GR03] sx: kernel of the filtered phase; F = infinity gives sw(t, alpha + 2).
double sx(double t, const PhaseFilter& f, int alpha) {
  if (f.discrete_m > 0) return discrete_average_kernel(t, f.discrete_m, alpha);
  if (std::isinf(f.F)) return sw(t, alpha + 2);
  return averaged_kernel(t, f.F, alpha);
}

/// [GR03] sz: kernel of the d-th difference, sum_k (-1)^k C(2d, d+k) sx(t + k).
double sz(double t, const PhaseFilter& f, int alpha, int d) {
  double c = 1.0;  // C(2d, d + k), updated from k = 0 upwards
  for (int k = 1; k <= d; ++k) c = c * (d + k) / k;
  double sum = c * sx(t, f, alpha);
  for (int k = 1; k <= d; ++k) {
    c = c * (d - k + 1) / (d + k);  // C(2d, d+k) from C(2d, d+k-1)
    const double sign = (k % 2 == 1) ? -1.0 : 1.0;
    sum += sign * c * (sx(t - k, f, alpha) + sx(t + k, f, alpha));
  }
  return sum;
}

// [GR03] BasicSum = sum over lags |j| < J of (1 - |j|/M) sz(j/S)^2 = sz(0)^2 + 2 (A - B /
// M) with the lag sums A, B of edf_cache.hpp: they do not depend on M, so edf() at one
// (alpha, m) for many record lengths evaluates the kernels once (EdfLagCache). (The
// paper's extra term (1 - J/M) sz(J/S)^2 vanishes identically: either J = M or J/S =
// d + 1, beyond the support of sz, so it is left out.)

detail::EdfLagSums lag_sums(double J, double S, const PhaseFilter& f, int alpha, int d) {
  const double s0 = sz(0.0, f, alpha, d);
  detail::EdfLagSums out{.s0_squared = s0 * s0};
  const long jmax = static_cast<long>(J);
  for (long j = 1; j < jmax; ++j) {
    const double v = sz(static_cast<double>(j) / S, f, alpha, d);
    out.a += v * v;
    out.b += static_cast<double>(j) * v * v;
  }
  return out;
}

double basic_sum(const detail::EdfLagSums& l, double M) { return l.s0_squared + 2.0 * (l.a - l.b / M); }

/// The lag sums of (J, S, f, alpha, d), from `cache` when it holds them.
detail::EdfLagSums cached_lag_sums(detail::EdfLagCache* cache, double J, double S, const PhaseFilter& f, int alpha, int d) {
  if (cache == nullptr) return lag_sums(J, S, f, alpha, d);
  return cache->get({.alpha = alpha, .d = d, .J = J, .S = S, .F = f.F, .discrete_m = f.discrete_m},
                    [&] { return lag_sums(J, S, f, alpha, d); });
}

/// [GR03]: edf = sz(0)^2 M / BasicSum.
double direct_edf(double J, double M, double S, const PhaseFilter& f, int alpha, int d,
                  detail::EdfLagCache* cache) {
  const detail::EdfLagSums l = cached_lag_sums(cache, J, S, f, alpha, d);
  return l.s0_squared * M / basic_sum(l, M);
}

struct Coefficients {
  double a0 = 0.0;
  double a1 = 0.0;
};

/// [GR03] Table 1: modified variances (F = 1), 1/edf ~ (a0 - a1/r)/r for large r.
/// Rows alpha = 2 .. -4, columns d = 1, 2, 3; {0, 0} where alpha + 2d <= 1.
constexpr Coefficients kTable1[7][3] = {
    {{2.0 / 3.0, 1.0 / 3.0}, {7.0 / 9.0, 1.0 / 2.0}, {22.0 / 25.0, 2.0 / 3.0}},
    {{0.840, 0.345}, {0.997, 0.616}, {1.141, 0.843}},
    {{1.079, 0.368}, {1.033, 0.607}, {1.184, 0.848}},
    {{0.0, 0.0}, {1.048, 0.534}, {1.180, 0.816}},
    {{0.0, 0.0}, {1.302, 0.535}, {1.175, 0.777}},
    {{0.0, 0.0}, {0.0, 0.0}, {1.194, 0.703}},
    {{0.0, 0.0}, {0.0, 0.0}, {1.489, 0.702}},
};

/// [GR03] Table 2: unmodified variances (F = infinity; for alpha = 1 un-normalized, see
/// Table 3).
constexpr Coefficients kTable2[7][3] = {
    {{3.0 / 2.0, 1.0 / 2.0}, {35.0 / 18.0, 1.0}, {231.0 / 100.0, 3.0 / 2.0}},
    {{78.6, 25.2}, {790.0, 410.0}, {9950.0, 6520.0}},
    {{2.0 / 3.0, 1.0 / 6.0}, {2.0 / 3.0, 1.0 / 3.0}, {7.0 / 9.0, 1.0 / 2.0}},
    {{0.0, 0.0}, {0.852, 0.375}, {0.997, 0.617}},
    {{0.0, 0.0}, {1.079, 0.368}, {1.033, 0.607}},
    {{0.0, 0.0}, {0.0, 0.0}, {1.053, 0.553}},
    {{0.0, 0.0}, {0.0, 0.0}, {1.302, 0.535}},
};

/// [GR03] Table 3: flicker PM, unmodified: sz(0) ~ b0 + b1 ln m, for d = 1, 2, 3.
constexpr Coefficients kTable3[3] = {{6.0, 4.0}, {15.23, 12.0}, {47.8, 40.0}};

Coefficients table_entry(const Coefficients (&table)[7][3], int alpha, int d) {
  return table[2 - alpha][d - 1];
}

double binomial(int n, int k) {
  double c = 1.0;
  for (int i = 1; i <= k; ++i) c = c * (n - k + i) / i;
  return c;
}

/// White PM, unmodified ([GR03] case 4). The d-th differences of white phase are
/// correlated only at lags that are multiples of tau, with correlation
/// rho_j = (-1)^j C(2d, d+j) / C(2d, d), so the EDF is exact in closed form:
///   1/edf = (1/M) sum_{|j| < min(K, d+1)} (1 - |j|/r) rho_j^2,   K = ceil(r).
/// For K > d this is (1/M)(a0 - a1/r) with a0 = C(4d, 2d)/C(2d, d)^2 and a1 = d/2
/// (Vandermonde), the paper's Table 2 row alpha = 2.
double edf_white_pm_unmodified(int d, double M, double r) {
  const double K = std::ceil(r);
  const double c0 = binomial(2 * d, d);
  double sum = 1.0;
  for (int j = 1; j <= d && j < K; ++j) {
    const double rho = binomial(2 * d, d + j) / c0;
    sum += 2.0 * (1.0 - j / r) * rho * rho;
  }
  return M / sum;
}

}  // namespace

double greenhall_edf(int alpha, FiniteDifference difference, long m, long n_phase_points,
                     EdfModel model) {
  return detail::greenhall_edf(alpha, difference, m, n_phase_points, model, nullptr);
}

namespace detail {

double greenhall_edf(int alpha, FiniteDifference difference, long m, long n_phase_points, EdfModel model,
                     EdfLagCache* cache) {
  const int d = difference.order;
  const bool modified = difference.modified;
  GYRONOISE_EXPECTS(d >= 1 && d <= 3);
  GYRONOISE_EXPECTS(m >= 1);
  if (alpha > 2 || alpha + 2 * d <= 1)
    throw std::logic_error("greenhall edf: alpha " + std::to_string(alpha) +
                           " not measurable with a difference of order " + std::to_string(d));
  const double md = static_cast<double>(m);
  const double F = modified ? 1.0 : md;
  const double S = difference.overlapping ? md : 1.0;
  const double L = md / F + md * d;  // filter length in phase samples
  const double N = static_cast<double>(n_phase_points);
  GYRONOISE_EXPECTS(N >= L);
  const double M = 1.0 + std::floor(S * (N - L) / md);  // number of terms
  const double J = std::min(M, (d + 1) * S);
  const double r = M / S;
  // The sampled model replaces [GR03]'s averaged phase by point samples for the FM
  // noises, where point samples are well defined (see EdfModel). Past m = 1000 the
  // discrete modified filter equals the continuous one to O(1/m^2).
  const bool sampled = model == EdfModel::sampled_phase && alpha <= 0;

  if (modified) {  // case 1: modified variances, every alpha
    if (J <= kJmax) {
      const PhaseFilter f = (sampled && m <= 1000) ? discrete_average(m) : averaged(1.0);
      return direct_edf(J, M, S, f, alpha, d, cache);
    }
    if (r > d + 1) {
      const auto c = table_entry(kTable1, alpha, d);
      return r / (c.a0 - c.a1 / r);
    }
    return direct_edf(kJmax, kJmax, kJmax / r, averaged(1.0), alpha, d, nullptr);
  }
  if (alpha <= 0) {  // case 2: unmodified, alpha <= 0
    if (J <= kJmax) {
      const bool finite_f = !sampled && md * (d + 1) <= kJmax;
      return direct_edf(J, M, S, finite_f ? averaged(md) : point_samples(), alpha, d, cache);
    }
    if (r > d + 1) {
      const auto c = table_entry(kTable2, alpha, d);
      return r / (c.a0 - c.a1 / r);
    }
    return direct_edf(kJmax, kJmax, kJmax / r, point_samples(), alpha, d, nullptr);
  }
  if (alpha == 1) {  // case 3: unmodified, flicker PM
    if (J <= kJmax) return direct_edf(J, M, S, averaged(md), 1, d, cache);
    const auto b = kTable3[d - 1];
    const double norm = b.a0 + b.a1 * std::log(md);
    if (r > d + 1) {
      const auto c = table_entry(kTable2, 1, d);
      return norm * norm * r / (c.a0 - c.a1 / r);
    }
    const double mp = kJmax / r;
    return norm * norm * kJmax / basic_sum(lag_sums(kJmax, mp, averaged(mp), 1, d), kJmax);
  }
  return edf_white_pm_unmodified(d, M, r);  // case 4: unmodified, white PM
}

}  // namespace detail

namespace {

/// NIST SP 1065 Table 11 (D. A. Howe): TOTVAR edf = b (T/tau) - c, T = record length.
double edf_totdev(int alpha, long m, long n_phase_points) {
  if (alpha > 0) {
    // Table 11 lists only the FM noises. For white and flicker PM the total variance
    // behaves like the overlapping Allan variance it extends (its reflected tail adds
    // little for PM noise), so their Greenhall EDF is used.
    return greenhall_edf(alpha, traits(Estimator::oadev).difference, m, n_phase_points,
                         EdfModel::stable32);
  }
  struct BC {
    double b, c;
  };
  constexpr BC table11[3] = {{1.50, 0.0}, {1.17, 0.22}, {0.93, 0.36}};  // alpha = 0, -1, -2
  const BC bc = table11[-alpha];
  // T/tau = N/m with N the number of phase points: Stable32's convention. On PHASE.DAT
  // (N = 1001) it reproduces the TOTDEV bounds with residuals symmetric about the
  // chi-square rounding, where (N - 1)/m leaves a one-sided +4e-4 at m = 256.
  const double t_over_tau = static_cast<double>(n_phase_points) / static_cast<double>(m);
  return bc.b * t_over_tau - bc.c;
}

}  // namespace

double edf(Estimator e, int alpha, long m, long n_phase_points) {
  return edf(e, alpha, m, n_phase_points, EdfModel::stable32);
}

namespace {

double checked_edf(Estimator e, int alpha, long m, long n_phase_points, EdfModel model,
                   detail::EdfLagCache* cache) {
  GYRONOISE_EXPECTS(m >= 1);
  const EstimatorTraits& t = traits(e);
  if (alpha > t.max_alpha || alpha < t.min_alpha)
    throw std::logic_error("edf: alpha " + std::to_string(alpha) + " outside [" +
                           std::to_string(t.min_alpha) + ", " + std::to_string(t.max_alpha) +
                           "] for " + std::string(t.name));
  const double nu = t.edf_family == EdfFamily::total
                        ? edf_totdev(alpha, m, n_phase_points)
                        : detail::greenhall_edf(alpha, t.difference, m, n_phase_points, model, cache);
  // Every branch is a positive ratio (BasicSum > 0; a0 > a1 / r whenever r > d + 1).
  GYRONOISE_EXPECTS(std::isfinite(nu) && nu > 0.0);
  return nu;
}

}  // namespace

double edf(Estimator e, int alpha, long m, long n_phase_points, EdfModel model) {
  return checked_edf(e, alpha, m, n_phase_points, model, nullptr);
}

double detail::edf(Estimator e, int alpha, long m, long n_phase_points, EdfModel model, EdfLagCache& cache) {
  return checked_edf(e, alpha, m, n_phase_points, model, &cache);
}

namespace {

/// Past this EDF the chi-square quantiles come from the Wilson-Hilferty approximation:
/// Boost.Math's incomplete-gamma series need ~sqrt(nu) terms (44 ms at 1e9) and give up
/// near 1e12; at 1e8 the cube agrees with Boost to 6e-12 relative.
constexpr double kWilsonHilfertyEdf = 1e8;

/// The chi-square(nu) quantiles of lower-tail probability q and of upper-tail probability q.
std::pair<double, double> chi_square_quantiles(double nu, double q) {
  if (nu > kWilsonHilfertyEdf) {
    const double z = boost::math::quantile(boost::math::complement(boost::math::normal(), q));
    const double h = 2.0 / (9.0 * nu);
    const auto cube = [&](double zz) { return nu * std::pow(1.0 - h + zz * std::sqrt(h), 3); };
    return {cube(-z), cube(z)};
  }
  // In double, not promoted to long double (Boost's default): the x87 powl and expl
  // were half of a DAVAR surface's interval cost, and double keeps Boost's accuracy of a
  // few ulps (docs/davar.md, "EDF and intervals: a cache").
  using Double = boost::math::policies::policy<boost::math::policies::promote_double<false>>;
  const boost::math::chi_squared_distribution<double, Double> chi2(nu);
  return {boost::math::quantile(chi2, q), boost::math::quantile(boost::math::complement(chi2, q))};
}

}  // namespace

Interval deviation_interval(double deviation, double nu, double confidence) {
  if (!(confidence > 0.0 && confidence < 1.0))
    throw InputError("the confidence level must lie strictly between 0 and 1 (e.g. 0.683)",
                     {.key = "confidence", .value = std::to_string(confidence)});
  GYRONOISE_EXPECTS(nu > 0.0 && std::isfinite(nu));
  GYRONOISE_EXPECTS(deviation >= 0.0 && std::isfinite(deviation));
  // NIST SP 1065 eq. (5.46): nu s^2 / chi2(1 - p/2) <= sigma^2 <= nu s^2 / chi2(p/2).
  const double p = 1.0 - confidence;
  const auto [q_low, q_high] = chi_square_quantiles(nu, p / 2.0);
  const double var = deviation * deviation;
  const Interval interval{std::sqrt(nu * var / q_high), std::sqrt(nu * var / q_low)};
  if (!std::isfinite(interval.high))
    throw InputError("an EDF this small leaves the upper bound of a " + std::to_string(confidence) +
                         " interval beyond the range of a double (an Allan-family estimate has EDF >= 1)",
                     {.key = "edf", .value = std::to_string(nu)});
  return interval;
}

}  // namespace gyronoise::analysis
