// Power-law noise identification (see noise_id.hpp for the procedure and its sources).
#include "gyronoise/analysis/noise_id.hpp"
#include "noise_identifier.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <vector>
#include <numbers>

#include "chunked_sum.hpp"
#include "est_simd.hpp"
#include "gyronoise/core/error.hpp"

namespace gyronoise::analysis {
namespace {

/// Riley & Greenhall 2004: the lag-1 method needs about 30 points.
constexpr long kMinLag1Averages = 30;
/// delta = r1/(1+r1) < 0.25 marks a stationary series (Riley & Greenhall 2004).
constexpr double kStationaryDelta = 0.25;


constexpr int kMaxOrder = 3;

/// Running sums of one series v_0 .. v_{n-1} for its lag-1 autocorrelation, each
/// accumulated in kLanes lanes by the index of its term (term k in lane k % kLanes,
/// lanes combined in a fixed order: chunked_sum.hpp), so that the loops vectorise.
struct Lag1Sums {
  long n = 0;
  detail::Lanes sum{}, sum_squares{}, sum_lag{};
  double first = 0.0, last = 0.0;

  /// delta = r1 / (1 + r1), r1 the lag-1 autocorrelation about the mean
  /// (Riley & Greenhall 2004); NaN if the series is constant to rounding (below
  /// `floor` in rms): such a series carries no noise type.
  double delta(double floor) const {
    const double nd = static_cast<double>(n);
    const double total = detail::combine(sum);
    const double mean = total / nd;
    const double lag0 = detail::combine(sum_squares) - nd * mean * mean;
    const double lag1 = detail::combine(sum_lag) - mean * ((total - last) + (total - first)) +
                        (nd - 1.0) * mean * mean;
    if (!(lag0 > 0.0) || !(std::sqrt(lag0 / nd) > floor))
      return std::numeric_limits<double>::quiet_NaN();
    const double r1 = lag1 / lag0;
    return r1 / (1.0 + r1);
  }
};

/// Terms of one series gathered per step: the working arrays stay in L1.
constexpr long kChunk = 1024;
static_assert(kChunk % detail::kLanes == 0);
/// Working arrays of one piece: pass 1's products z u and z u^2; pass 2's s_0 .. s_kMaxOrder, each
/// with its predecessor's last value in front.
using Work = std::array<std::array<double, kChunk + 1>, kMaxOrder + 1>;

/// One decimated phase series z_k = x[km] (k = 0 .. n-1), less its least-squares
/// quadratic (frequency offset and drift, which are not noise), and the lag-1 sums of
/// it and of its differences of order 1 .. kMaxOrder. Filled in two passes (the
/// quadratic's moments, then the detrended sums), each fed the series in consecutive
/// pieces: the record is never copied, and one sweep over it serves every m
/// (lag1_survey). The series are nearly centred (the quadratic fit removes the mean of
/// order 0; a difference's mean is (last - first)/n, at most ~n^-1/2 of its spread), so
/// the one-pass centring costs ~1/n relative.
class DecimatedSeries {
 public:
  DecimatedSeries(long n_points, long m)
      : m_(m),
        n_((n_points - 1) / m + 1),
        centre_(0.5 * static_cast<double>(n_ - 1)),
        inverse_n_(1.0 / static_cast<double>(n_)) {}
  long m() const { return m_; }
  long size() const { return n_; }
  /// Terms of the current pass already taken.
  long taken() const { return next_; }

  /// Pass 1, terms k in [taken(), taken() + count): the moments of z against the
  /// centred, scaled abscissa u = (k - (n-1)/2) / n, for the normal equations of the fit
  /// c0 + c1 u + c2 u^2. Pieces start at a lane-0 term (sweep()).
  GYRONOISE_SIMD_CLONES void add_moments(const double* z, long count, Work& work) {
    const double first = static_cast<double>(next_), centre = centre_, inverse_n = inverse_n_;
    double *zu = work[0].data(), *zu2 = work[1].data();
    for (int i = 0; i < static_cast<int>(count); ++i) {  // int: converts in vectors
      // k = first + i exactly (integers below 2^53), so u is the same double as from k.
      const double u = ((first + static_cast<double>(i)) - centre) * inverse_n;
      zu[i] = z[i] * u;
      zu2[i] = z[i] * (u * u);
    }
    std::array<detail::Lanes, 3> z_sums = z_sums_;
    detail::Lanes scale{};
    constexpr int L = detail::kLanes;
    auto group = [&](long i, int lanes) {  // terms i .. i + lanes - 1, lane l = term i + l
      for (int l = 0; l < lanes; ++l) z_sums[0][l] += z[i + l];
      for (int l = 0; l < lanes; ++l) z_sums[1][l] += zu[i + l];
      for (int l = 0; l < lanes; ++l) z_sums[2][l] += zu2[i + l];
      for (int l = 0; l < lanes; ++l) scale[l] = std::max(scale[l], std::fabs(z[i + l]));
    };
    long i = 0;
    for (; i + L <= count; i += L) group(i, L);  // each line vectorises
    if (i < count) group(i, static_cast<int>(count - i));
    z_sums_ = z_sums;
    for (double v : scale) scale_ = std::max(scale_, v);
    next_ += count;
  }

  /// Ends pass 1: solves the normal equations for the quadratic. The power sums of u
  /// are those of a centred discrete uniform variable, in closed form: sum u^0 = n,
  /// sum u = sum u^3 = 0, sum u^2 = (n^2 - 1) / (12 n), sum u^4 = (n^2 - 1)(3 n^2 - 7) /
  /// (240 n^3).
  void solve_trend() {
    GYRONOISE_EXPECTS(next_ == n_);
    const double n = static_cast<double>(n_), n2 = n * n;
    const double s2 = (n2 - 1.0) / (12.0 * n), s4 = (n2 - 1.0) * (3.0 * n2 - 7.0) / (240.0 * n2 * n);
    const std::array<double, 5> u_sums = {n, 0.0, s2, 0.0, s4};
    Eigen::Matrix3d a;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) a(i, j) = u_sums[static_cast<std::size_t>(i + j)];
    const Eigen::Vector3d c = a.ldlt().solve(Eigen::Vector3d(
        detail::combine(z_sums_[0]), detail::combine(z_sums_[1]), detail::combine(z_sums_[2])));
    c0_ = c(0);
    c1_ = c(1);
    c2_ = c(2);
    next_ = 0;
  }

  /// Pass 2, terms k in [taken(), taken() + count): the detrended series s0 and its
  /// differences s_d (d = 1 .. kMaxOrder), s_d[k] defined for k >= d and taken as 0
  /// before, which adds nothing to any sum; each array holds the previous piece's last
  /// value in front, for the differences and the lag products. Pieces start at a
  /// lane-0 term (sweep()).
  GYRONOISE_SIMD_CLONES void add_lag_sums(const double* z, long count, Work& work) {
    const long k0 = next_;
    const double first = static_cast<double>(k0), centre = centre_, inverse_n = inverse_n_;
    const double c0 = c0_, c1 = c1_, c2 = c2_;
    for (int d = 0; d <= kMaxOrder; ++d) work[d][0] = previous_[d];
    double* s0 = work[0].data() + 1;
    for (int i = 0; i < static_cast<int>(count); ++i) {  // int: converts in vectors
      const double u = ((first + static_cast<double>(i)) - centre) * inverse_n;
      s0[i] = z[i] - (c0 + u * (c1 + u * c2));
    }
    for (int d = 1; d <= kMaxOrder; ++d) {
      const double* lower = work[d - 1].data() + 1;
      double* s = work[d].data() + 1;
      for (long i = 0; i < count; ++i) s[i] = lower[i] - lower[i - 1];
      for (long k = k0; k < std::min<long>(d, k0 + count); ++k) s[k - k0] = 0.0;
    }
    std::array<detail::Lanes, kMaxOrder + 1> sum, squares, lag;
    for (int d = 0; d <= kMaxOrder; ++d) {
      sum[d] = sums_[d].sum;
      squares[d] = sums_[d].sum_squares;
      lag[d] = sums_[d].sum_lag;
    }
    constexpr int L = detail::kLanes;
    auto group = [&](long i, int lanes) {  // terms i .. i + lanes - 1, lane l = term i + l
      for (int d = 0; d <= kMaxOrder; ++d) {
        const double* v = work[d].data() + 1 + i;
        for (int l = 0; l < lanes; ++l) sum[d][l] += v[l];
        for (int l = 0; l < lanes; ++l) squares[d][l] += v[l] * v[l];
        for (int l = 0; l < lanes; ++l) lag[d][l] += v[l - 1] * v[l];
      }
    };
    long i = 0;
    for (; i + L <= count; i += L) group(i, L);  // each line vectorises
    if (i < count) group(i, static_cast<int>(count - i));
    const long end = k0 + count;
    for (int d = 0; d <= kMaxOrder; ++d) {
      Lag1Sums& sums = sums_[static_cast<std::size_t>(d)];
      sums.sum = sum[d];
      sums.sum_squares = squares[d];
      sums.sum_lag = lag[d];
      const double* s = work[d].data() + 1 - k0;  // s[k] for k in [k0 - 1, end)
      if (k0 <= d && d < end) sums.first = s[d];
      sums.last = s[end - 1];
      previous_[d] = s[end - 1];
    }
    next_ = end;
  }

  /// After pass 2: the lag-1 sums of order d (a series of n - d terms).
  Lag1Sums lag_sums(int d) const {
    GYRONOISE_EXPECTS(next_ == n_);
    Lag1Sums sums = sums_[static_cast<std::size_t>(d)];
    sums.n = n_ - d;
    return sums;
  }
  /// Largest |z_k| before detrending: residuals below ~1e-12 of it are rounding, not noise.
  double scale() const { return scale_; }

 private:
  long m_;
  long n_;
  double centre_;
  double inverse_n_;
  long next_ = 0;
  std::array<detail::Lanes, 3> z_sums_{};
  double scale_ = 0.0;
  double c0_ = 0.0, c1_ = 0.0, c2_ = 0.0;
  std::array<double, kMaxOrder + 1> previous_{};
  std::array<Lag1Sums, kMaxOrder + 1> sums_{};
};

/// x indices swept per round: every series takes its terms below the round's end, so
/// the record is read from memory once per pass while a round's stretch is in cache.
constexpr long kRoundPoints = 1L << 15;

/// Feeds every series its terms in rounds over x, gathered into a buffer of kChunk.
template <class Add>
void sweep(std::span<const double> x, std::vector<DecimatedSeries>& series, const Add& add) {
  std::array<double, kChunk> z{};
  const auto n_points = static_cast<long>(x.size());
  for (long round_end = 0; round_end < n_points;) {
    round_end = std::min(n_points, round_end + kRoundPoints);
    for (DecimatedSeries& s : series) {
      const long m = s.m();
      // Terms with km < round_end, cut to whole lane groups but at the series' end: every
      // piece then starts at a lane-0 term (kChunk is a multiple of kLanes).
      long end = std::min(s.size(), (round_end - 1) / m + 1);
      if (end < s.size()) end -= end % detail::kLanes;
      for (long k = s.taken(); k < end;) {
        const long count = std::min(kChunk, end - k);
        if (m == 1) {  // the record itself, read in place
          add(s, x.data() + k, count);
        } else {
          for (long i = 0; i < count; ++i) z[static_cast<std::size_t>(i)] = x[static_cast<std::size_t>((k + i) * m)];
          add(s, z.data(), count);
        }
        k += count;
      }
    }
  }
}

NoiseIdResult lag1_decision(const DecimatedSeries& z, Estimator e) {
  const EstimatorTraits& family = traits(e);
  const int dmax = family.difference.order;  // 2 Allan type and totdev, 3 Hadamard type
  const double floor = 1e-12 * z.scale();
  for (int d = 0;; ++d) {
    const double delta = z.lag_sums(d).delta(floor);
    if (std::isnan(delta)) return {0, NoiseIdMethod::fallback, 0.0, d};
    if (delta < kStationaryDelta || d >= dmax) {
      // p = -round(2 delta) - 2d is the phase-PSD exponent; alpha = p + 2.
      const int p = -static_cast<int>(std::lround(2.0 * delta)) - 2 * d;
      const int alpha = std::clamp(p + 2, family.min_alpha, family.max_alpha);
      return {alpha, NoiseIdMethod::lag1_autocorrelation, delta, d};
    }
  }
}

/// The lag-1 statistics of every averaging factor in ms, from two sweeps over x.
std::vector<DecimatedSeries> lag1_survey(std::span<const double> x, std::span<const long> ms) {
  std::vector<DecimatedSeries> series;
  series.reserve(ms.size());
  for (long m : ms) series.emplace_back(static_cast<long>(x.size()), m);
  auto work = std::make_unique<Work>();
  sweep(x, series, [&](DecimatedSeries& s, const double* z, long count) { s.add_moments(z, count, *work); });
  for (DecimatedSeries& s : series) s.solve_trend();
  sweep(x, series, [&](DecimatedSeries& s, const double* z, long count) { s.add_lag_sums(z, count, *work); });
  return series;
}

NoiseIdResult with_fallback(NoiseIdResult r, int fallback_alpha) {
  if (r.method == NoiseIdMethod::fallback) r.alpha = fallback_alpha;
  return r;
}

NoiseIdResult lag1_method(std::span<const double> x, long m, Estimator e, int fallback_alpha) {
  const long one[] = {m};
  return with_fallback(lag1_decision(lag1_survey(x, one).front(), e), fallback_alpha);
}

/// Barnes' B1 bias function (as given in NIST SP 1065): the expected ratio of the
/// N-sample variance to the Allan variance for sigma_y^2(tau) ~ tau^mu, with its limit
/// at mu = 0.
double expected_b1(double n, int mu) {
  if (mu == 0) return n * std::log(n) / (2.0 * (n - 1.0) * std::numbers::ln2);
  const double mu_d = mu;
  return n * (1.0 - std::pow(n, mu_d)) / (2.0 * (n - 1.0) * (1.0 - std::pow(2.0, mu_d)));
}

}  // namespace

B1Boundaries b1_boundaries(double n_terms) {
  // Between the candidates PM (mu = -2), 0 (-1), -1 (0) and -2 (1): the geometric means
  // of neighbouring expected ratios.
  constexpr std::array<int, 4> kMu{-2, -1, 0, 1};
  B1Boundaries out{};
  for (std::size_t k = 0; k < out.size(); ++k)
    out[k] = std::sqrt(expected_b1(n_terms, kMu[k]) * expected_b1(n_terms, kMu[k + 1]));
  return out;
}

int b1_decision(double b1, const B1Boundaries& boundaries, double* margin) {
  // Candidates from the highest alpha: PM, 0, -1, -2.
  constexpr std::array<int, 4> kAlpha{1, 0, -1, -2};
  int alpha = kAlpha.back();
  bool decided = false;
  double least = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < boundaries.size(); ++k) {
    const double boundary = boundaries[k];
    least = std::min(least, std::fabs(b1 / boundary - 1.0));
    if (!decided && b1 < boundary) {
      alpha = kAlpha[k];
      decided = true;
    }
  }
  if (margin != nullptr) *margin = least;
  return alpha;
}

int b1_decision(double b1, double n_terms, double* margin) {
  return b1_decision(b1, b1_boundaries(n_terms), margin);
}

namespace {

/// Expected R(n) = MVAR/AVAR: white PM 1/m; flicker PM 3 ln(256/27) / (2 (1.038 +
/// 3 ln(2 pi f_h tau))) with f_h tau = m/2 (the AVAR and MVAR
/// power-law responses of IEEE Std 1139 / NIST SP 1065).
double expected_rn_white_pm(long m) { return 1.0 / static_cast<double>(m); }
double expected_rn_flicker_pm(long m) {
  return 3.0 * std::log(256.0 / 27.0) /
         (2.0 * (1.038 + 3.0 * std::log(std::numbers::pi * static_cast<double>(m))));
}

}  // namespace

double rn_boundary(long m) { return std::sqrt(expected_rn_white_pm(m) * expected_rn_flicker_pm(m)); }

int rn_decision(double rn, long m) { return rn < rn_boundary(m) ? 2 : 1; }

namespace {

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
  const int alpha = b1_decision(b1, n_terms);
  if (alpha != 1) return {alpha, NoiseIdMethod::b1_ratio, b1, 0};
  // B1 cannot tell white from flicker PM (both mu = -2): R(n) = MVAR/AVAR can.
  if (term_count(Estimator::mdev, n_points, m) < 1)
    return {fallback_alpha, NoiseIdMethod::fallback, 0.0, 0};
  const double rn = mvar(x, 1.0, m).variance / allan;
  return {rn_decision(rn, m), NoiseIdMethod::b1_ratio_rn, rn, 0};
}

bool too_short(std::span<const double> x, long m) {
  return x.size() < 3 || static_cast<std::size_t>(m) > (x.size() - 1) / 2;
}
bool lag1_applies(std::span<const double> x, long m) {
  return !too_short(x, m) && (static_cast<long>(x.size()) - 1) / m >= kMinLag1Averages;
}

}  // namespace

NoiseIdResult identify_noise(std::span<const double> x, long m, Estimator e, int fallback_alpha) {
  GYRONOISE_EXPECTS(m >= 1);
  if (too_short(x, m)) return {fallback_alpha, NoiseIdMethod::fallback, 0.0, 0};
  const long n_points = static_cast<long>(x.size());
  if (lag1_applies(x, m)) return lag1_method(x, m, e, fallback_alpha);
  // Stable32's TOTDEV shares OADEV's noise identification, limit included.
  const Estimator limit_family = e == Estimator::totdev ? Estimator::oadev : e;
  if (2 * m <= max_averaging_factor(limit_family, n_points) && term_count(e, n_points, m) >= 2)
    return b1_method(x, m, e, fallback_alpha);
  return {fallback_alpha, NoiseIdMethod::fallback, 0.0, 0};
}

int identify_alpha(std::span<const double> x, long m, Estimator e, int fallback_alpha) {
  return identify_noise(x, m, e, fallback_alpha).alpha;
}

NoiseIdentifier::NoiseIdentifier(std::span<const double> x, std::span<const long> ms, Estimator e)
    : x_(x), ms_(ms.begin(), ms.end()), e_(e), lag1_(ms.size()) {
  std::vector<long> surveyed;
  for (long m : ms_) {
    GYRONOISE_EXPECTS(m >= 1);
    if (lag1_applies(x, m)) surveyed.push_back(m);
  }
  const std::vector<DecimatedSeries> series = lag1_survey(x, surveyed);
  auto next = series.begin();
  for (std::size_t k = 0; k < ms_.size(); ++k)
    if (lag1_applies(x, ms_[k])) lag1_[k] = lag1_decision(*next++, e);
}

NoiseIdResult NoiseIdentifier::identify(std::size_t k, int fallback_alpha) const {
  GYRONOISE_EXPECTS(k < ms_.size());
  if (lag1_[k]) return with_fallback(*lag1_[k], fallback_alpha);
  return identify_noise(x_, ms_[k], e_, fallback_alpha);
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

/// Every factor identify_alphas_carried reads for the grid ms: each grid factor and the
/// octave ladder below it down to a trusted factor (or m = 1), ascending and distinct.
std::vector<long> factors_read(std::span<const double> x, std::span<const long> ms) {
  std::vector<long> out;
  for (long m : ms) {
    out.push_back(m);
    while (m != 1 && !trusted(x, m)) out.push_back(m = octave_below(m));
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

/// alpha(m) of identify_alphas_carried, memoised: each factor is identified once, whether
/// the grid or the octave ladder below a longer tau asks for it first; the lag-1
/// statistics of all of them come from one survey of the record (NoiseIdentifier).
class CarriedAlphas {
 public:
  CarriedAlphas(std::span<const double> x, std::span<const long> ms, Estimator e)
      : x_(x), read_(factors_read(x, ms)), identifier_(x, read_, e) {}

  int at(long m) {
    if (const auto found = known_.find(m); found != known_.end()) return found->second;
    const auto k = static_cast<std::size_t>(
        std::lower_bound(read_.begin(), read_.end(), m) - read_.begin());
    int alpha = 0;
    if (m == 1 || trusted(x_, m)) {
      alpha = identifier_.identify(k, 0).alpha;
    } else {
      const int carried = at(octave_below(m));
      alpha = std::min(identifier_.identify(k, carried).alpha, carried);
    }
    known_.emplace(m, alpha);
    return alpha;
  }

 private:
  std::span<const double> x_;
  std::vector<long> read_;
  NoiseIdentifier identifier_;
  std::map<long, int> known_;
};

}  // namespace

std::vector<int> identify_alphas_carried(std::span<const double> x, std::span<const long> ms,
                                         Estimator e) {
  CarriedAlphas alphas(x, ms, e);
  std::vector<int> out;
  out.reserve(ms.size());
  for (const long m : ms) out.push_back(alphas.at(m));
  return out;
}

}  // namespace gyronoise::analysis
