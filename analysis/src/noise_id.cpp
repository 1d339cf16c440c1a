// Power-law noise identification (see noise_id.hpp for the procedure and its sources).
#include "gyronoise/analysis/noise_id.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>

#include "gyronoise/core/error.hpp"

namespace gyronoise::analysis {
namespace {

/// Riley & Greenhall 2004: the lag-1 method needs about 30 points.
constexpr long kMinLag1Averages = 30;
/// delta = r1/(1+r1) < 0.25 marks a stationary series (Riley & Greenhall 2004).
constexpr double kStationaryDelta = 0.25;

/// The phase decimated by m, z_k = x[km] (k = 0 .. n-1), less its least-squares
/// quadratic (frequency offset and drift, which are not noise), evaluated in place:
/// the record is never copied.
class DetrendedDecimation {
 public:
  DetrendedDecimation(std::span<const double> x, long m)
      : x_(x),
        m_(m),
        n_(static_cast<long>((x.size() - 1) / static_cast<std::size_t>(m)) + 1),
        centre_(0.5 * static_cast<double>(n_ - 1)),
        inverse_n_(1.0 / static_cast<double>(n_)) {
    // Normal equations of the fit c0 + c1 u + c2 u^2 in the centred, scaled abscissa
    // u = (k - (n-1)/2) / n, from the power sums of u and the moments of z.
    std::array<double, 5> u_sums{};
    std::array<double, 3> z_sums{};
    for (long k = 0; k < n_; ++k) {
      const double u = abscissa(k), z = x_[k * m_];
      double power = 1.0;
      for (int j = 0; j < 5; ++j, power *= u) {
        u_sums[j] += power;
        if (j < 3) z_sums[j] += z * power;
      }
      scale_ = std::max(scale_, std::fabs(z));
    }
    Eigen::Matrix3d a;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) a(i, j) = u_sums[i + j];
    const Eigen::Vector3d c = a.ldlt().solve(Eigen::Vector3d(z_sums[0], z_sums[1], z_sums[2]));
    c0_ = c(0);
    c1_ = c(1);
    c2_ = c(2);
  }
  long size() const { return n_; }
  /// Largest |z_k| before detrending: residuals below ~1e-12 of it are rounding, not noise.
  double scale() const { return scale_; }
  double operator[](long k) const {
    const double u = abscissa(k);
    return x_[k * m_] - (c0_ + u * (c1_ + u * c2_));
  }

 private:
  double abscissa(long k) const { return (static_cast<double>(k) - centre_) * inverse_n_; }
  std::span<const double> x_;
  long m_;
  long n_;
  double centre_;
  double inverse_n_;
  double c0_ = 0.0, c1_ = 0.0, c2_ = 0.0;
  double scale_ = 0.0;
};

constexpr int kMaxOrder = 3;

/// Running sums of one series v_0 .. v_{n-1} for its lag-1 autocorrelation.
struct Lag1Sums {
  long n = 0;
  double sum = 0.0, sum_squares = 0.0, sum_lag = 0.0, first = 0.0, last = 0.0;

  void add(double v) {
    if (n == 0) first = v;
    if (n > 0) sum_lag += last * v;
    sum += v;
    sum_squares += v * v;
    last = v;
    ++n;
  }
  /// delta = r1 / (1 + r1), r1 the lag-1 autocorrelation about the mean
  /// (Riley & Greenhall 2004); NaN if the series is constant to rounding (below
  /// `floor` in rms): such a series carries no noise type.
  double delta(double floor) const {
    const double nd = static_cast<double>(n);
    const double mean = sum / nd;
    const double lag0 = sum_squares - nd * mean * mean;
    const double lag1 = sum_lag - mean * ((sum - last) + (sum - first)) + (nd - 1.0) * mean * mean;
    if (!(lag0 > 0.0) || !(std::sqrt(lag0 / nd) > floor))
      return std::numeric_limits<double>::quiet_NaN();
    const double r1 = lag1 / lag0;
    return r1 / (1.0 + r1);
  }
};

/// The lag-1 sums of the detrended decimated phase and of its differences of order
/// 1 .. kMaxOrder, all in one pass over the record. The series are nearly centred (the
/// quadratic fit removes the mean of order 0; a difference's mean is (last - first)/n,
/// at most ~n^-1/2 of its spread), so the one-pass centring costs ~1/n relative.
std::array<Lag1Sums, kMaxOrder + 1> lag1_sums(const DetrendedDecimation& z) {
  std::array<Lag1Sums, kMaxOrder + 1> sums{};
  std::array<double, kMaxOrder + 1> previous{}, current{};
  for (long k = 0; k < z.size(); ++k) {
    current[0] = z[k];
    for (int d = 1; d <= kMaxOrder && d <= k; ++d) current[d] = current[d - 1] - previous[d - 1];
    for (int d = 0; d <= kMaxOrder && d <= k; ++d) sums[d].add(current[d]);
    previous = current;
  }
  return sums;
}

NoiseIdResult lag1_method(std::span<const double> x, long m, Estimator e, int fallback_alpha) {
  const EstimatorTraits& family = traits(e);
  const int dmax = family.difference.order;  // 2 Allan type and totdev, 3 Hadamard type
  const DetrendedDecimation z(x, m);
  const auto sums = lag1_sums(z);
  const double floor = 1e-12 * z.scale();
  for (int d = 0;; ++d) {
    const double delta = sums[d].delta(floor);
    if (std::isnan(delta)) return {fallback_alpha, NoiseIdMethod::fallback, 0.0, d};
    if (delta < kStationaryDelta || d >= dmax) {
      // p = -round(2 delta) - 2d is the phase-PSD exponent; alpha = p + 2.
      const int p = -static_cast<int>(std::lround(2.0 * delta)) - 2 * d;
      const int alpha = std::clamp(p + 2, family.min_alpha, family.max_alpha);
      return {alpha, NoiseIdMethod::lag1_autocorrelation, delta, d};
    }
  }
}

/// Barnes' B1 bias function (as given in NIST SP 1065): the expected ratio of the
/// N-sample variance to the Allan variance for sigma_y^2(tau) ~ tau^mu, with its limit
/// at mu = 0.
double expected_b1(double n, int mu) {
  if (mu == 0) return n * std::log(n) / (2.0 * (n - 1.0) * std::numbers::ln2);
  const double mu_d = mu;
  return n * (1.0 - std::pow(n, mu_d)) / (2.0 * (n - 1.0) * (1.0 - std::pow(2.0, mu_d)));
}

/// Expected R(n) = MVAR/AVAR: white PM 1/m; flicker PM 3 ln(256/27) / (2 (1.038 +
/// 3 ln(2 pi f_h tau))) with f_h tau = m/2 (the AVAR and MVAR
/// power-law responses of IEEE Std 1139 / NIST SP 1065).
double expected_rn_white_pm(long m) { return 1.0 / static_cast<double>(m); }
double expected_rn_flicker_pm(long m) {
  return 3.0 * std::log(256.0 / 27.0) /
         (2.0 * (1.038 + 3.0 * std::log(std::numbers::pi * static_cast<double>(m))));
}

/// Sample variance (n - 1 denominator) of the floor((N-1)/m) non-overlapped frequency
/// averages (x[(i+1)m] - x[im]) / m, in the unit of avar(x, 1, m).
double averaged_frequency_variance(std::span<const double> x, long m) {
  const long n = static_cast<long>((x.size() - 1) / static_cast<std::size_t>(m));
  const double md = static_cast<double>(m);
  auto y = [&](long i) { return (x[(i + 1) * m] - x[i * m]) / md; };
  double mean = 0.0;
  for (long i = 0; i < n; ++i) mean += y(i);
  mean /= static_cast<double>(n);
  double sum = 0.0;
  for (long i = 0; i < n; ++i) sum += (y(i) - mean) * (y(i) - mean);
  return sum / static_cast<double>(n - 1);
}

NoiseIdResult b1_method(std::span<const double> x, long m, Estimator e, int fallback_alpha) {
  const long n_points = static_cast<long>(x.size());
  const double n_terms = static_cast<double>(term_count(e, n_points, m));
  const double allan = avar(x, 1.0, m).variance;
  if (n_terms < 2.0 || !(allan > 0.0)) return {fallback_alpha, NoiseIdMethod::fallback, 0.0, 0};
  const double b1 = averaged_frequency_variance(x, m) / allan;
  // Candidates from the highest alpha: PM (mu = -2), 0 (-1), -1 (0), -2 (1).
  constexpr std::array<int, 4> kAlpha{1, 0, -1, -2};
  constexpr std::array<int, 4> kMu{-2, -1, 0, 1};
  int alpha = kAlpha.back();
  for (std::size_t k = 0; k + 1 < kAlpha.size(); ++k) {
    const double boundary =
        std::sqrt(expected_b1(n_terms, kMu[k]) * expected_b1(n_terms, kMu[k + 1]));
    if (b1 < boundary) {
      alpha = kAlpha[k];
      break;
    }
  }
  if (alpha != 1) return {alpha, NoiseIdMethod::b1_ratio, b1, 0};
  // B1 cannot tell white from flicker PM (both mu = -2): R(n) = MVAR/AVAR can.
  if (term_count(Estimator::mdev, n_points, m) < 1)
    return {fallback_alpha, NoiseIdMethod::fallback, 0.0, 0};
  const double rn = mvar(x, 1.0, m).variance / allan;
  const double boundary = std::sqrt(expected_rn_white_pm(m) * expected_rn_flicker_pm(m));
  return {rn < boundary ? 2 : 1, NoiseIdMethod::b1_ratio_rn, rn, 0};
}

}  // namespace

NoiseIdResult identify_noise(std::span<const double> x, long m, Estimator e, int fallback_alpha) {
  GYRONOISE_EXPECTS(m >= 1);
  if (x.size() < 3 || static_cast<std::size_t>(m) > (x.size() - 1) / 2)
    return {fallback_alpha, NoiseIdMethod::fallback, 0.0, 0};
  const long n_points = static_cast<long>(x.size());
  const long averages = (n_points - 1) / m;
  if (averages >= kMinLag1Averages) return lag1_method(x, m, e, fallback_alpha);
  // Stable32's TOTDEV shares OADEV's noise identification, limit included.
  const Estimator limit_family = e == Estimator::totdev ? Estimator::oadev : e;
  if (2 * m <= max_averaging_factor(limit_family, n_points) && term_count(e, n_points, m) >= 2)
    return b1_method(x, m, e, fallback_alpha);
  return {fallback_alpha, NoiseIdMethod::fallback, 0.0, 0};
}

int identify_alpha(std::span<const double> x, long m, Estimator e, int fallback_alpha) {
  return identify_noise(x, m, e, fallback_alpha).alpha;
}

namespace {

bool trusted(std::span<const double> x, long m) {
  return static_cast<long>(x.size() - 1) / m >= kTrustedAverages;
}

/// Largest power of two below m (m >= 2).
long octave_below(long m) {
  long p = 1;
  while (p <= (m - 1) / 2) p *= 2;
  return p;
}

/// alpha(m) of identify_alphas_carried, memoised: each factor is identified once, whether
/// the grid or the octave ladder below a longer tau asks for it first.
class CarriedAlphas {
 public:
  CarriedAlphas(std::span<const double> x, Estimator e) : x_(x), e_(e) {}

  int at(long m) {
    if (const auto found = known_.find(m); found != known_.end()) return found->second;
    int alpha = 0;
    if (m == 1 || trusted(x_, m)) {
      alpha = identify_alpha(x_, m, e_, 0);
    } else {
      const int carried = at(octave_below(m));
      alpha = std::min(identify_alpha(x_, m, e_, carried), carried);
    }
    known_.emplace(m, alpha);
    return alpha;
  }

 private:
  std::span<const double> x_;
  Estimator e_;
  std::map<long, int> known_;
};

}  // namespace

std::vector<int> identify_alphas_carried(std::span<const double> x, std::span<const long> ms,
                                         Estimator e) {
  CarriedAlphas alphas(x, e);
  std::vector<int> out;
  out.reserve(ms.size());
  for (const long m : ms) out.push_back(alphas.at(m));
  return out;
}

}  // namespace gyronoise::analysis
