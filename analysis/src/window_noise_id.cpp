// The noise type behind each DAVAR point (window_noise_id.hpp): the reference (each
// window's phase handed to the existing identifiers) and the fast path (running sums
// over the phase; docs/davar-noise-id.md, "Noise types per window").
#include "window_noise_id.hpp"

// The double-double transformations need every product and sum rounded on its own.
#if defined(__clang__)
#pragma clang fp contract(off)
#elif defined(__GNUC__)
#pragma GCC optimize("fp-contract=off")
#endif

#include <algorithm>
#include <array>
#include <atomic>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <thread>
#include <utility>
#include <vector>

#include "double_double.hpp"
#include "gyronoise/analysis/estimators.hpp"
#include "gyronoise/analysis/noise_id.hpp"
#include "gyronoise/core/error.hpp"
#include "mvar_batch.hpp"
#include "noise_identifier.hpp"

namespace gyronoise::analysis::detail {
namespace {

std::span<const double> window_phase(std::span<const double> phase, const DavarWindow& w) {
  GYRONOISE_EXPECTS(w.start >= 0 && w.length >= 1);
  GYRONOISE_EXPECTS(static_cast<std::size_t>(w.start + w.length) < phase.size());
  return phase.subspan(static_cast<std::size_t>(w.start), static_cast<std::size_t>(w.length) + 1);
}

/// Stable32's Alpha column on one window: as allan()'s stable32 policy (allan.cpp), each
/// tau identified alone with the previous point's alpha as fallback, white FM before.
std::vector<int> stable32_alphas(std::span<const double> x, std::span<const long> ms, Estimator e) {
  const NoiseIdentifier identifier(x, ms, e);
  std::vector<int> out;
  int previous_alpha = 0;
  for (std::size_t k = 0; k < ms.size(); ++k)
    out.push_back(previous_alpha = identifier.identify(k, previous_alpha).alpha);
  return out;
}

void check_layout(std::span<const DavarWindow> windows, std::span<const long> ms,
                  std::span<const std::size_t> first_point) {
  GYRONOISE_EXPECTS(first_point.size() == windows.size() + 1);
  GYRONOISE_EXPECTS(first_point.front() == 0);
  for (std::size_t k = 0; k < windows.size(); ++k) {
    GYRONOISE_EXPECTS(first_point[k] <= first_point[k + 1]);
    GYRONOISE_EXPECTS(first_point[k + 1] - first_point[k] <= ms.size());
  }
  GYRONOISE_EXPECTS(std::is_sorted(ms.begin(), ms.end()));
  GYRONOISE_EXPECTS(ms.empty() || ms.front() >= 1);
}

}  // namespace

std::vector<int> window_alphas_reference(std::span<const double> phase,
                                         std::span<const DavarWindow> windows,
                                         std::span<const long> ms,
                                         std::span<const std::size_t> first_point, Estimator e,
                                         const NoiseIdPolicy& policy) {
  GYRONOISE_EXPECTS(policy.mode != NoiseIdPolicy::Mode::per_tau);
  check_layout(windows, ms, first_point);
  std::vector<int> out(first_point.back(), policy.alpha);
  if (policy.mode == NoiseIdPolicy::Mode::fixed) return out;
  for (std::size_t k = 0; k < windows.size(); ++k) {
    const std::span<const double> x = window_phase(phase, windows[k]);
    const std::span<const long> own = ms.first(first_point[k + 1] - first_point[k]);
    if (own.empty()) continue;
    const std::vector<int> alphas = policy.mode == NoiseIdPolicy::Mode::automatic
                                        ? identify_alphas_carried(x, own, e)
                                        : stable32_alphas(x, own, e);
    std::copy(alphas.begin(), alphas.end(), out.begin() + static_cast<long>(first_point[k]));
  }
  return out;
}

namespace {

// ---- The fast path (docs/davar-noise-id.md, "Noise types per window") ----

/// Riley & Greenhall 2004, as noise_id.cpp: the lag-1 method needs 30 tau-averages, and
/// delta < 0.25 marks a stationary series.
constexpr long kMinLag1Averages = 30;
constexpr double kStationaryDelta = 0.25;
/// Highest difference order whose sums a lag-1 reading needs: dmax + 1 (Hadamard: 3 + 1).
constexpr int kMaxOrders = 4;

/// A lag-1 reading of one (window, factor): an alpha, or one of these.
using Reading = std::int8_t;
constexpr Reading kAskReference = 100;  ///< not read here: identify_noise on the window decides
constexpr Reading kNeedMore = 101;      ///< the decision reads orders beyond those evaluated
/// Neither the lag-1 nor the B1 rule applies (too few points, or 2m beyond the estimator's
/// stop): identify_noise returns the fallback alpha at once, so the window asks nothing.
constexpr Reading kFallback = 102;
/// B1 reads a PM noise, well clear of its boundaries: R(n) = MVAR / AVAR on the window
/// decides, as identify_noise does next (rn_readings); never left in the readings.
constexpr Reading kPmByB1 = 103;

bool lag1_applies(long length, long m) {
  return m <= length / 2 && length / m >= kMinLag1Averages;
}

/// max |x| over the record: the scale of the phase's own rounding in every bound below.
double phase_scale(std::span<const double> x) {
  double scale = 0.0;
  for (double v : x) scale = std::max(scale, std::fabs(v));
  return scale;
}

/// The phase less the quadratic through its first, middle and last points. Each window's
/// decimated series is detrended by its own least-squares quadratic, to which a global
/// quadratic adds nothing, so the readings are unchanged; but a gyro's bias and drift no
/// longer inflate the running sums whose differences give each window's statistics.
std::vector<double> without_global_quadratic(std::span<const double> x) {
  const std::size_t n = x.size();
  std::vector<double> out(x.begin(), x.end());
  if (n < 3) return out;
  const double last = static_cast<double>(n - 1), mid_index = std::floor(0.5 * last);
  const double x0 = x.front(), x1 = x[static_cast<std::size_t>(mid_index)], x2 = x.back();
  // Newton's divided differences through (0, x0), (mid, x1), (last, x2).
  const double d01 = (x1 - x0) / mid_index, d12 = (x2 - x1) / (last - mid_index);
  const double d012 = (d12 - d01) / last;
  for (std::size_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i);
    out[i] = x[i] - (x0 + t * (d01 + (t - mid_index) * d012));
  }
  return out;
}

/// One window's sums at one factor m, over its decimated series z_k = x[s + k m]
/// (k in [0, n)), by the global decimated index t = (s + k m) div m: sum z, sum z t,
/// sum z t^2, sum z^2, and q[d - 1] = sum over k in [d, n) of (Delta^d z_k)^2.
struct WindowSums {
  std::array<DoubleDouble, 4> z{};
  std::array<DoubleDouble, kMaxOrders> q{};
};

/// The running sums a window reads: the z sums and q[d - 1] of each order d.
struct ReadSums {
  std::array<CompensatedSum, 4> z{};
  std::array<CompensatedSum, kMaxOrders> q{};
};

/// The running sums of one residue class s mod m, read at the windows' first and last
/// decimated indices.
struct ResidueSums : ReadSums {
  std::array<double, kMaxOrders> previous{};  ///< Delta^d z one decimated step back
};

/// The statistics the lag-1 rule reads for orders d = 0 .. 4 of one window's decimated,
/// quadratic-detrended series s_0 = z - fit, s_d = Delta^d s_0 (k in [d, n)): the sums of
/// squares, the first (k = d) and last (k = n - 1) terms, and bounds on their rounding
/// errors (zero for the double-double evaluation).
struct Lag1Statistics {
  long n = 0;
  int max_order = 4;  ///< orders d <= max_order are evaluated (their ends; squares to d + 1)
  std::array<double, 5> squares{}, first{}, last{};
  std::array<double, 5> squares_error{}, end_error{};
};

constexpr double kEps = 0x1p-52;
constexpr double square(double v) { return v * v; }
/// A generous multiple of the unit roundoff for a few chained operations.
constexpr double kGamma = 16.0 * kEps;

/// The constants of the Gram polynomials of v = 2k - (n-1) on n points: 1, v,
/// v^2 - (n^2-1)/3, with squared norms n, n(n^2-1)/3, 4n(n^2-1)(n^2-4)/45.
struct GramConstants {
  DoubleDouble c3, norm1, norm2;
  double inverse_n, inverse_norm1, inverse_norm2;  ///< for the double evaluation
  explicit GramConstants(long n) {
    const double nd = static_cast<double>(n), n2m1 = nd * nd - 1.0;  // exact below 2^26
    c3 = DoubleDouble{n2m1, 0.0} / 3.0;
    norm1 = DoubleDouble{nd, 0.0} * n2m1 / 3.0;
    norm2 = DoubleDouble{nd, 0.0} * n2m1 * (nd * nd - 4.0) * 4.0 / 45.0;
    inverse_n = 1.0 / nd;
    inverse_norm1 = 1.0 / norm1.hi;
    inverse_norm2 = 1.0 / norm2.hi;
  }
};

/// s_d at k = d and k = n - 1 for d = 0 .. 4, differenced from the detrended first and
/// last five values as the reference differences its series; end_error bounds the
/// rounding, given a bound on the fit's error at the ends.
void end_values(long n, double a0, double a1, double a2, double fit_error,
                const std::array<double, 5>& head, const std::array<double, 5>& tail,
                Lag1Statistics& out) {
  const double nd = static_cast<double>(n);
  auto residual = [&](double z, double k) {
    const double v = 2.0 * k - (nd - 1.0);
    return z - (a0 + v * (a1 + v * a2));
  };
  const auto orders = static_cast<std::size_t>(out.max_order);
  std::array<double, 5> h{}, t{};
  double scale = 0.0;
  for (std::size_t j = 0; j <= orders; ++j) {
    h[j] = residual(head[j], static_cast<double>(j));
    t[4 - j] = residual(tail[4 - j], nd - 1.0 - static_cast<double>(j));
    const double larger = std::fabs(head[j]) > std::fabs(tail[4 - j]) ? std::fabs(head[j]) : std::fabs(tail[4 - j]);
    scale = larger > scale ? larger : scale;
  }
  out.first[0] = h[0];
  out.last[0] = t[4];
  double error = kGamma * scale + fit_error;
  out.end_error[0] = error;
  for (std::size_t d = 1; d <= orders; ++d) {
    for (std::size_t k = orders; k >= d; --k) h[k] -= h[k - 1];
    for (std::size_t j = 4; j >= 5 - orders + d - 1 && j >= 1; --j) t[j] -= t[j - 1];
    out.first[d] = h[d];
    out.last[d] = t[4];
    error = 2.0 * error + kGamma * (std::fabs(h[d]) + std::fabs(t[4]));
    out.end_error[d] = error;
  }
}

/// The decimated index v = 2k - (n-1) = 2t - T of the window's terms, T below.
double index_offset(long n, long t_start) { return static_cast<double>(2 * t_start + n - 1); }

/// The statistics in double-double (docs/davar-noise-id.md, "The detrending algebra"):
/// the fit a0 + a1 v + a2 v^2 by the Gram polynomials, the sum of squared residuals by
/// projection, the differenced series' squares from the sums of (Delta^d z)^2 less the
/// fit's differences (g1 = b0 + b1 v, g2 = 8 a2, nothing beyond).
Lag1Statistics precise_statistics(const WindowSums& sums, long n, long t_start, const GramConstants& g,
                                  const std::array<double, 5>& head, const std::array<double, 5>& tail) {
  using DD = DoubleDouble;
  const double nd = static_cast<double>(n), big_t = index_offset(n, t_start);
  const DD z0 = sums.z[0];
  const DD zv = sums.z[1] * 2.0 - sums.z[0] * big_t;
  const DD zv2 = sums.z[2] * 4.0 - sums.z[1] * (4.0 * big_t) + sums.z[0] * (big_t * big_t);
  const DD zp2 = zv2 - g.c3 * z0;
  const DD mean = z0 / nd;
  const DD a1 = zv / g.norm1, a2 = zp2 / g.norm2;
  const DD a0 = mean - a2 * g.c3;
  Lag1Statistics out;
  out.n = n;
  out.squares[0] = (sums.z[3] - z0 * mean - zv * a1 - zp2 * a2).hi;
  const DD b0 = a1 * 2.0 - a2 * 4.0, b1 = a2 * 4.0;
  const DD sum_d1 = two_sum(tail[4], -head[0]);
  const DD sum_d1v = two_product(tail[4], nd + 1.0) + two_product(head[0], nd - 1.0) - z0 * 2.0;
  const DD g1_at_0 = b0 - b1 * (nd - 1.0);  // k = 0 lies outside the sum
  const DD sum_g1 = b0 * b0 * nd + b1 * b1 * g.norm1 - g1_at_0 * g1_at_0;
  out.squares[1] = (sums.q[0] - (b0 * sum_d1 + b1 * sum_d1v) * 2.0 + sum_g1).hi;
  const DD sum_d2 = two_sum(tail[4] - tail[3], -(head[1] - head[0]));
  const DD g2 = a2 * 8.0;
  out.squares[2] = (sums.q[1] - g2 * sum_d2 * 2.0 + g2 * g2 * (nd - 2.0)).hi;
  out.squares[3] = sums.q[2].hi;
  out.squares[4] = sums.q[3].hi;
  end_values(n, a0.hi, a1.hi, a2.hi, 0.0, head, tail, out);
  out.end_error = {};
  return out;
}

/// The same algebra in double, with first-order bounds on its rounding: the rounding of
/// each sum of terms (kGamma times the sum of their magnitudes) and the propagation of
/// the fit coefficients' errors (docs/davar-noise-id.md, "Precision").
Lag1Statistics quick_statistics(const WindowSums& sums, long n, long t_start, const GramConstants& g,
                                const std::array<double, 5>& head, const std::array<double, 5>& tail,
                                int max_order) {
  const double nd = static_cast<double>(n), big_t = index_offset(n, t_start);
  const double y = sums.z[0].hi, yt = sums.z[1].hi, yt2 = sums.z[2].hi, yy = sums.z[3].hi;
  const double c3 = g.c3.hi, norm1 = g.norm1.hi;
  const double zv = 2.0 * yt - big_t * y;
  const double e_zv = kGamma * (2.0 * std::fabs(yt) + big_t * std::fabs(y));
  const double zv2 = 4.0 * yt2 - 4.0 * big_t * yt + (big_t * big_t) * y;
  const double zp2 = zv2 - c3 * y;
  const double e_zp2 = kGamma * (4.0 * std::fabs(yt2) + 4.0 * big_t * std::fabs(yt) +
                                 (big_t * big_t) * std::fabs(y) + c3 * std::fabs(y));
  const double mean = y * g.inverse_n, a1 = zv * g.inverse_norm1, a2 = zp2 * g.inverse_norm2;
  const double a0 = mean - a2 * c3;
  const double e_a1 = e_zv * g.inverse_norm1 + kGamma * std::fabs(a1);
  const double e_a2 = e_zp2 * g.inverse_norm2 + kGamma * std::fabs(a2);
  const double e_a0 = kGamma * std::fabs(mean) + c3 * e_a2 + kGamma * std::fabs(a2 * c3);
  Lag1Statistics out;
  out.n = n;
  out.max_order = max_order;
  const double p0 = y * mean, p1 = zv * a1, p2 = zp2 * a2;  // projections, each >= 0
  out.squares[0] = yy - p0 - p1 - p2;
  out.squares_error[0] =
      kGamma * (yy + p0 + p1 + p2) + 2.0 * std::fabs(a1) * e_zv + 2.0 * std::fabs(a2) * e_zp2;
  const double b0 = 2.0 * a1 - 4.0 * a2, b1 = 4.0 * a2;
  const double sum_d1 = tail[4] - head[0];
  const double sum_d1v = (nd + 1.0) * tail[4] + (nd - 1.0) * head[0] - 2.0 * y;
  const double g1_at_0 = b0 - b1 * (nd - 1.0);
  const double t_g = b0 * b0 * nd + b1 * b1 * norm1 + g1_at_0 * g1_at_0;
  const double sum_g1 = b0 * b0 * nd + b1 * b1 * norm1 - g1_at_0 * g1_at_0;
  const double cross = b0 * sum_d1 + b1 * sum_d1v;
  out.squares[1] = sums.q[0].hi - 2.0 * cross + sum_g1;
  const double fit_error = e_a0 + (nd - 1.0) * (e_a1 + (nd - 1.0) * e_a2);  // |v| <= n - 1
  end_values(n, a0, a1, a2, fit_error, head, tail, out);
  // d(sum s1^2)/d(a1) = -4 sum s1, d/d(a2) = -2 sum s1 (4v - 4), bounded by Cauchy-Schwarz.
  const double s1 = out.squares[1] > 0.0 ? out.squares[1] : 0.0;
  const double e_sum_d1v = kGamma * ((nd + 1.0) * std::fabs(tail[4]) + (nd - 1.0) * std::fabs(head[0]) +
                                     2.0 * std::fabs(y));
  out.squares_error[1] =
      kGamma * (sums.q[0].hi + 2.0 * (std::fabs(b0 * sum_d1) + std::fabs(b1 * sum_d1v)) + t_g) +
      2.0 * std::fabs(b1) * e_sum_d1v +
      4.0 * (std::fabs(out.last[0] - out.first[0]) + 2.0 * fit_error) * e_a1 +
      8.0 * std::sqrt(s1 * (norm1 + nd)) * e_a2 + nd * square(2.0 * e_a1 + 4.0 * nd * e_a2);
  if (max_order < 1) return out;
  const double sum_d2 = (tail[4] - tail[3]) - (head[1] - head[0]);
  const double g2 = 8.0 * a2;
  out.squares[2] = sums.q[1].hi - 2.0 * g2 * sum_d2 + g2 * g2 * (nd - 2.0);
  out.squares_error[2] = kGamma * (sums.q[1].hi + 2.0 * std::fabs(g2 * sum_d2) + g2 * g2 * nd) +
                         16.0 * (std::fabs(out.last[1] - out.first[1]) + 4.0 * fit_error) * e_a2 +
                         64.0 * nd * e_a2 * e_a2 +
                         16.0 * kGamma * std::fabs(g2) * (std::fabs(tail[4]) + std::fabs(head[0]));
  out.squares[3] = sums.q[2].hi;
  out.squares[4] = sums.q[3].hi;
  out.squares_error[3] = kGamma * sums.q[2].hi;
  out.squares_error[4] = kGamma * sums.q[3].hi;
  return out;
}

/// delta = r1 / (1 + r1) of order d as Lag1Sums::delta computes it (noise_id.cpp), with
/// a bound on its error; NaN where the series is not above `floor` in rms (or might not
/// be, within the bound).
struct Delta {
  double value = 0.0;
  double error = 0.0;
};
Delta delta(const Lag1Statistics& s, int d, double floor) {
  const double nd = static_cast<double>(s.n - d);
  const auto k = static_cast<std::size_t>(d);
  const double total = d == 0 ? 0.0 : s.last[k - 1] - s.first[k - 1];
  const double e_total = d == 0 ? 0.0 : 2.0 * s.end_error[k - 1];
  const double mean = total / nd;
  const double lag0 = s.squares[k] - nd * mean * mean;
  // sum s_k s_{k+1} = (2 sum s^2 - first^2 - last^2 - sum (Delta s)^2) / 2
  const double ends = s.first[k] * s.first[k] + s.last[k] * s.last[k];
  const double lag = s.squares[k] - 0.5 * (ends + s.squares[k + 1]);
  const double lag1 = lag - mean * ((total - s.last[k]) + (total - s.first[k])) + (nd - 1.0) * mean * mean;
  const double e_mean_terms = (2.0 * std::fabs(mean) + 4.0) * e_total * (std::fabs(mean) + 1.0);
  const double e0 = s.squares_error[k] + kGamma * (std::fabs(s.squares[k]) + nd * mean * mean) +
                    2.0 * std::fabs(mean) * e_total;
  const double e1 = s.squares_error[k] + 0.5 * s.squares_error[k + 1] +
                    (std::fabs(s.first[k]) + std::fabs(s.last[k])) * s.end_error[k] +
                    kGamma * (std::fabs(s.squares[k]) + ends + s.squares[k + 1]) + e_mean_terms +
                    std::fabs(mean) * (std::fabs(s.first[k]) + std::fabs(s.last[k])) * kGamma;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (!(lag0 - e0 > 0.0) || !((lag0 - e0) > nd * floor * floor)) return {nan, 0.0};  // rms > floor
  const double r1 = lag1 / lag0;
  const double e_r1 = (e1 + std::fabs(r1) * e0) / (lag0 - e0);
  if (!(1.0 + r1 - e_r1 > 0.0)) return {nan, 0.0};
  const double denominator = (1.0 + r1 - e_r1) * (1.0 + r1 - e_r1);
  return {r1 / (1.0 + r1), e_r1 / denominator + kGamma * std::fabs(r1)};
}

/// Distance of delta to the nearest decision boundary of the lag-1 rule: 0.25 (the stop
/// rule) and 0.25 + 0.5 j (round(2 delta)).
double boundary_distance(double value) {
  const double u = 2.0 * value - 0.5;  // boundaries at the integers
  if (!(std::fabs(u) < 1e15)) return 0.0;  // beyond the integer conversion: not robust
  const auto nearest = static_cast<double>(static_cast<long>(u + (u >= 0.0 ? 0.5 : -0.5)));
  return 0.5 * std::fabs(u - nearest);
}

/// std::lround, without the library call where |v| < 2^52 (delta lies in (-1, 1] but
/// for degenerate series): the truncation t is exact, so is v - t, and a half rounds away
/// from zero as lround does.
long round_half_away(double v) {
  if (!(std::fabs(v) < 0x1p52)) return std::lround(v);
  const auto t = static_cast<long>(v);
  const double rest = v - static_cast<double>(t);
  if (rest >= 0.5) return t + 1;
  if (rest <= -0.5) return t - 1;
  return t;
}

/// noise_id.cpp's lag1_decision on the statistics; kAskReference where the series may be
/// constant to rounding, and, if `robust` is given, where a delta lies within its error
/// bound of a boundary (*robust set false: the caller evaluates precisely).
Reading lag1_reading(const Lag1Statistics& stats, const EstimatorTraits& family, double floor,
                     bool* robust) {
  const int dmax = family.difference.order;
  for (int d = 0;; ++d) {
    if (d > stats.max_order) return kNeedMore;
    const Delta r = delta(stats, d, floor);
    if (robust != nullptr && (std::isnan(r.value) || !(boundary_distance(r.value) > 4.0 * r.error))) {
      *robust = false;
      return kAskReference;
    }
    if (std::isnan(r.value)) return kAskReference;
    if (r.value < kStationaryDelta || d >= dmax) {
      const int p = -static_cast<int>(round_half_away(2.0 * r.value)) - 2 * d;
      return static_cast<Reading>(std::clamp(p + 2, family.min_alpha, family.max_alpha));
    }
  }
}

/// Indices 0 .. n_items - 1 grouped by key (key < n_keys), in index order within a key;
/// rebuilt in place, so that its arrays serve sweep after sweep.
struct Buckets {
  std::vector<std::size_t> offsets;  ///< items of key r: items[offsets[r] .. offsets[r + 1])
  std::vector<std::size_t> items;
  std::vector<std::size_t> next;
  void build(std::span<const long> keys, long n_keys) {
    offsets.assign(static_cast<std::size_t>(n_keys) + 1, 0);
    items.resize(keys.size());
    for (long k : keys) ++offsets[static_cast<std::size_t>(k) + 1];
    for (std::size_t r = 1; r < offsets.size(); ++r) offsets[r] += offsets[r - 1];
    next.assign(offsets.begin(), offsets.end() - 1);
    for (std::size_t i = 0; i < keys.size(); ++i) items[next[static_cast<std::size_t>(keys[i])]++] = i;
  }
  std::span<const std::size_t> of(long key) const {
    const auto r = static_cast<std::size_t>(key);
    return std::span<const std::size_t>(items).subspan(offsets[r], offsets[r + 1] - offsets[r]);
  }
};

/// What a sweep hands over for one window: its running sums read before it and at its
/// last term, n, first decimated index, and its first and last five decimated values.
struct WindowData {
  const ReadSums* before = nullptr;
  const ReadSums* after = nullptr;
  int orders = 0;
  long n = 0;
  long t_start = 0;
  std::array<double, 5> head{}, tail{};

  /// The window's sums in double-double.
  WindowSums precise_sums() const {
    WindowSums out;
    for (std::size_t j = 0; j < 4; ++j) out.z[j] = difference(after->z[j], before->z[j]);
    for (std::size_t k = 0; k < static_cast<std::size_t>(orders); ++k)
      out.q[k] = difference(after->q[k], before->q[k]);
    return out;
  }
  /// The same rounded to double (to within eps of each sum: the double evaluation's
  /// bound counts that rounding), at a fraction of the cost.
  WindowSums quick_sums() const {
    auto rounded = [](const CompensatedSum& a, const CompensatedSum& b) {
      return DoubleDouble{(a.hi - b.hi) + (a.lo - b.lo), 0.0};
    };
    WindowSums out;
    for (std::size_t j = 0; j < 4; ++j) out.z[j] = rounded(after->z[j], before->z[j]);
    for (std::size_t k = 0; k < static_cast<std::size_t>(orders); ++k)
      out.q[k] = rounded(after->q[k], before->q[k]);
    return out;
  }
};

/// Whether identify_noise reads the B1 ratio at m on a window of `length` intervals
/// (noise_id.cpp: not too short, fewer than 30 averages, 2m within the estimator's
/// stop, TOTDEV with OADEV's, and at least two terms). Then n >= 9.
bool b1_applies(long length, long m, Estimator e) {
  if (m > length / 2 || lag1_applies(length, m)) return false;
  const Estimator limit_family = e == Estimator::totdev ? Estimator::oadev : e;
  return 2 * m <= max_averaging_factor(limit_family, length + 1) && term_count(e, length + 1, m) >= 2;
}

/// The B1 reading from a window's sums over the phase as stored: the variance of the
/// n - 1 frequency averages Delta z / m over the non-overlapped Allan variance,
///   B1 = 2 (sum (Delta z)^2 - (sum Delta z)^2 / (n - 1)) / sum (Delta^2 z)^2
/// (both share the denominator m^2 (n - 2)), decided by b1_decision. The reference
/// decides where B1 reads a PM noise (R(n) needs MVAR) or lies within a bound of the
/// rounding of either path of a boundary: the sums' rounding, the centring's
/// cancellation, and the phase's own rounding (eps * max |x|) in each difference.
/// b1_decision's boundaries of recent term counts (six pow each), direct-mapped: a
/// factor's windows share one term count when their length is fixed, and meet few, again
/// and again, when an adaptive law moves it by small steps.
class B1BoundaryCache {
 public:
  const B1Boundaries& at(long n_terms) {
    Entry& e = entries_[static_cast<std::size_t>(n_terms) % entries_.size()];
    if (e.n_terms != n_terms) {
      e.n_terms = n_terms;
      e.boundaries = b1_boundaries(static_cast<double>(n_terms));
    }
    return e.boundaries;
  }

 private:
  struct Entry {
    long n_terms = -1;
    B1Boundaries boundaries{};
  };
  std::array<Entry, 64> entries_{};
};

Reading b1_reading(const WindowData& w, long length, long m, Estimator e, double scale,
                   B1BoundaryCache& boundaries) {
  const WindowSums sums = w.quick_sums();
  const double nd = static_cast<double>(w.n);
  const double q1 = sums.q[0].hi, q2 = sums.q[1].hi, s1 = w.tail[4] - w.head[0];
  const double mean_part = s1 * s1 / (nd - 1.0), centred = q1 - mean_part;
  if (!(q2 > 0.0) || !(centred > 0.0)) return kAskReference;
  const double b1 = 2.0 * centred / q2;
  const double error = kGamma * (4.0 + 2.0 * (q1 + mean_part) / centred) +
                       8.0 * kEps * scale * (std::sqrt(nd / centred) + 2.0 * std::sqrt(nd / q2));
  double margin = 0.0;
  const int alpha = b1_decision(b1, boundaries.at(term_count(e, length + 1, m)), &margin);
  if (!(margin > 4.0 * error + 1e-9)) return kAskReference;
  return alpha == 1 ? kPmByB1 : static_cast<Reading>(alpha);
}

/// A sweep's working arrays, kept by each worker from sweep to sweep: arrays of the
/// windows' count made afresh at every factor cost a clear and, on a virtual machine,
/// page faults (at step 1 about 4 MB a sweep), which took more time than the sums.
struct SweepScratch {
  std::vector<long> start_rows, end_rows, classes;
  Buckets starts, ends;
  std::vector<ResidueSums> ring;
  /// The readings before the windows in flight (first row read, last row not yet), one
  /// slot each: slots are taken at a window's first reading and given back after its
  /// last, so this holds about L / step entries (in cache) rather than one per window.
  std::vector<ReadSums> before;
  std::vector<std::size_t> slot_of;     ///< per chosen window
  std::vector<std::size_t> free_slots;  ///< slots given back, reused last in, first out

  std::size_t take_slot(std::size_t c) {
    if (free_slots.empty()) {
      free_slots.push_back(before.size());
      before.emplace_back();
    }
    slot_of[c] = free_slots.back();
    free_slots.pop_back();
    return slot_of[c];
  }
};

/// A window whose B1 reading is a PM noise, for its R(n) reading: its index and the sum
/// of its squared non-overlapped second differences (the B1 sweep's sum (Delta^2 z)^2).
struct PmWindow {
  std::size_t window = 0;
  double second_differences = 0.0;
};

/// Indices 0 .. count - 1 in ascending order of key(c), ties by index.
template <class Key>
std::vector<std::size_t> ascending_by(std::size_t count, const Key& key) {
  std::vector<std::size_t> out(count);
  for (std::size_t c = 0; c < count; ++c) out[c] = c;
  const auto before = [&](std::size_t a, std::size_t b) { return key(a) < key(b); };
  if (std::is_sorted(out.begin(), out.end(), before)) return out;  // windows in order
  std::vector<std::pair<long, std::size_t>> keyed(count);
  for (std::size_t c = 0; c < count; ++c) keyed[c] = {key(c), c};
  std::sort(keyed.begin(), keyed.end());
  for (std::size_t c = 0; c < count; ++c) out[c] = keyed[c].second;
  return out;
}

/// The rounding bound of a running-sum R(n) reading relative to the reference's
/// (docs/davar-noise-id.md, "R(n) readings"), both paths: a second difference within
/// 8 eps X (X = max |x|), S_j within eps X (4 m^2 + 8 m + (n + restart)(32 + 4 m)) (its
/// first m terms, then a third difference and an addition per step since the last
/// restart); a sum of squares of terms within e of rms r moves by at most 2 e / r +
/// (e / r)^2 relative; plus the sums' own rounding (n eps for the reference's) and the
/// B1 sweep's differences (16 eps X).
double rn_rounding(double n, double m, double restart, double sum_mod, double n_mod,
                   double sum_avar, double n_avar, double scale) {
  const double e_d = 16.0 * kEps * scale;
  const double e_s = kEps * scale * (4.0 * m * m + 8.0 * m + (n + restart) * (32.0 + 4.0 * m));
  const double r_d = e_d / std::sqrt(sum_avar / n_avar), r_s = e_s / std::sqrt(sum_mod / n_mod);
  return 2.0 * r_d + r_d * r_d + 2.0 * r_s + r_s * r_s + (2.0 * n + 16.0) * kEps;
}

/// The R(n) ratios (noise_id.cpp's b1_method after B1 read a PM noise) of the windows
/// `pm` at factor m from running sums (docs/davar-noise-id.md, "R(n) readings"): R(n) =
/// MVAR / AVAR with the non-overlapped AVAR, (sum S_j^2 / (m^2 n_mod)) / (sum (Delta^2
/// z)^2 / (n_avar)), S_j = d_j + ... + d_{j+m-1} the inner sums of the second
/// differences d_i = x[i + 2m] - 2 x[i + m] + x[i]. One pass over the phase as stored
/// keeps the running sum of S_j^2, read at each window's first term and past its last:
/// O(1) per window. on_ratio(c, ratio, rounding bound relative to the reference's ratio)
/// for each window whose sums are positive (rn_rounding). Every window of `pm` has at
/// least one MVAR term (3m points).
template <class OnRatio>
void rn_ratios_by_sums(std::span<const double> x, std::span<const DavarWindow> windows,
                       std::span<const PmWindow> pm, long m, double scale, const OnRatio& on_ratio) {
  if (pm.empty()) return;
  const auto start = [&](std::size_t c) { return windows[pm[c].window].start; };
  const auto points = [&](std::size_t c) { return windows[pm[c].window].length + 1; };
  const auto mod_end = [&](std::size_t c) { return start(c) + points(c) - 3 * m + 1; };  // S_j, j < end
  const std::vector<std::size_t> by_start = ascending_by(pm.size(), start);
  const std::vector<std::size_t> by_end = ascending_by(pm.size(), mod_end);
  std::vector<CompensatedSum> before(pm.size());
  const double* p = x.data();
  auto d2 = [p, m](long i) { return p[i + 2 * m] - 2.0 * p[i + m] + p[i]; };
  // S_j by the recurrence S_{j+1} = S_j + d_{j+m} - d_j (the reference's), restarted from
  // its m terms every `restart` steps so that its rounding stays bounded (rn_rounding).
  // The pass runs from the restart at or before the first window to the last window's end.
  const long restart = std::max<long>(1024, m);
  const long first = (start(by_start.front()) / restart) * restart, last = mod_end(by_end.back());
  const auto md = static_cast<double>(m);
  CompensatedSum sum;
  double inner = 0.0;
  std::size_t next_start = 0, next_end = 0;
  for (long j = first; j <= last; ++j) {
    for (; next_start < by_start.size() && start(by_start[next_start]) == j; ++next_start)
      before[by_start[next_start]] = sum;
    for (; next_end < by_end.size() && mod_end(by_end[next_end]) == j; ++next_end) {
      const std::size_t c = by_end[next_end];
      const double sum_mod = difference(sum, before[c]).hi, sum_avar = pm[c].second_differences;
      const auto n = static_cast<double>(points(c));
      const double n_mod = n - 3.0 * md + 1.0, n_avar = std::floor((n - 1.0) / md) - 1.0;
      if (!(sum_avar > 0.0) || !(sum_mod > 0.0)) continue;
      const double rn = sum_mod * n_avar / (md * md * n_mod * sum_avar);
      on_ratio(c, rn, rn_rounding(n, md, static_cast<double>(restart), sum_mod, n_mod, sum_avar, n_avar, scale));
    }
    if (j == last) break;
    if (j % restart == 0) {
      inner = 0.0;
      for (long k = j; k < j + m; ++k) inner += d2(k);
    } else {
      inner += d2(j + m - 1) - d2(j - 1);
    }
    sum.add(inner * inner);
  }
}

/// The decisions of rn_ratios_by_sums: kAskReference where a sum is not positive or the
/// ratio lies within four times its rounding bound (and 1e-9) of the boundary.
std::vector<Reading> rn_readings_by_sums(std::span<const double> x, std::span<const DavarWindow> windows,
                                         std::span<const PmWindow> pm, long m, double scale) {
  std::vector<Reading> out(pm.size(), kAskReference);
  const double boundary = rn_boundary(m);
  rn_ratios_by_sums(x, windows, pm, m, scale, [&](std::size_t c, double rn, double error) {
    if (!(std::fabs(rn / boundary - 1.0) > 4.0 * error + 1e-9)) return;  // the MVAR path decides
    out[c] = rn < boundary ? 2 : 1;
  });
  return out;
}

/// The readings of the windows `pm` (at factor m, each read kPmByB1) by identify_noise's
/// next step on each window's phase (noise_id.cpp, b1_method): AVAR of the window, then
/// rn_decision(MVAR / AVAR); the MVARs four windows at a time (mvar_batch.hpp), equal to
/// mvar() bit for bit. A window whose AVAR is not positive, or which has no MVAR term,
/// is left to identify_noise (kAskReference), whose fallback alpha then decides.
void rn_readings_by_mvar(std::span<const double> phase, std::span<const DavarWindow> windows,
                         std::span<const std::size_t> pm, long m, std::span<Reading> readings) {
  std::vector<std::span<const double>> stretches;
  std::vector<std::size_t> decided;
  for (const std::size_t k : pm) {
    readings[k] = kAskReference;
    const std::span<const double> x = window_phase(phase, windows[k]);
    if (term_count(Estimator::mdev, static_cast<long>(x.size()), m) < 1) continue;
    stretches.push_back(x);
    decided.push_back(k);
  }
  std::vector<double> modified(stretches.size());
  modified_variances(stretches, m, modified);
  for (std::size_t i = 0; i < decided.size(); ++i) {
    const double allan = avar(stretches[i], 1.0, m).variance;
    if (allan > 0.0) readings[decided[i]] = static_cast<Reading>(rn_decision(modified[i] / allan, m));
  }
}

/// The R(n) readings of the windows `pm` at factor m: from the running sums where they
/// vouch for themselves (rn_readings_by_sums), by the windows' own MVAR and AVAR where
/// not (rn_readings_by_mvar), and kAskReference where no MVAR term exists.
void rn_readings(std::span<const double> phase, std::span<const DavarWindow> windows,
                 std::span<const PmWindow> pm, long m, double scale, std::span<Reading> readings) {
  std::vector<PmWindow> with_terms;
  for (const PmWindow& w : pm) {
    const bool has_term = term_count(Estimator::mdev, windows[w.window].length + 1, m) >= 1;
    readings[w.window] = kAskReference;
    if (has_term) with_terms.push_back(w);
  }
  const std::vector<Reading> by_sums = rn_readings_by_sums(phase, windows, with_terms, m, scale);
  std::vector<std::size_t> unsure;
  for (std::size_t c = 0; c < with_terms.size(); ++c) {
    if (by_sums[c] == kAskReference) unsure.push_back(with_terms[c].window);
    else readings[with_terms[c].window] = by_sums[c];
  }
  // By length, then window: the MVARs go four of one length at a time, neighbours
  // (one vector) where the windows follow each other (each value is the same in any
  // grouping: only the time changes).
  std::sort(unsure.begin(), unsure.end(), [&](std::size_t a, std::size_t b) {
    return windows[a].length != windows[b].length ? windows[a].length < windows[b].length : a < b;
  });
  rn_readings_by_mvar(phase, windows, unsure, m, readings);
}

/// One sweep over the (globally detrended) phase x at factor m for the windows `chosen`:
/// the running sums of each residue class mod m (a ring of m sums) are read at every
/// window's first and last decimated index; on_window(chosen index, WindowData) follows
/// the last reading. A window's slot of `scratch.before` is written (the z sums at its
/// first reading, then each order's) before it is read, so slots are never cleared.
template <class OnWindow>
void sweep_factor(std::span<const double> x, std::span<const DavarWindow> windows,
                  std::span<const std::size_t> chosen, long m, int orders, SweepScratch& scratch,
                  const OnWindow& on_window) {
  const auto n_points = static_cast<long>(x.size());
  const long rows = (n_points - 1) / m + 1;
  // Per window, once: its first row t_s, its class s - t_s m and its last row.
  std::vector<long>& start_rows = scratch.start_rows;
  std::vector<long>& end_rows = scratch.end_rows;
  std::vector<long>& classes = scratch.classes;
  start_rows.resize(chosen.size());
  end_rows.resize(chosen.size());
  classes.resize(chosen.size());
  for (std::size_t c = 0; c < chosen.size(); ++c) {
    const DavarWindow& w = windows[chosen[c]];
    start_rows[c] = w.start / m;
    classes[c] = w.start - start_rows[c] * m;
    end_rows[c] = start_rows[c] + w.length / m;
  }
  const Buckets& starts = scratch.starts;
  const Buckets& ends = scratch.ends;
  scratch.starts.build(start_rows, rows);
  scratch.ends.build(end_rows, rows);
  std::vector<ResidueSums>& ring = scratch.ring;
  ring.assign(static_cast<std::size_t>(m), ResidueSums{});
  std::vector<ReadSums>& before = scratch.before;
  scratch.slot_of.assign(chosen.size(), 0);
  scratch.free_slots.clear();
  for (std::size_t slot = before.size(); slot-- > 0;) scratch.free_slots.push_back(slot);
  // The z sums before a window's first row are read after the row before it; before row
  // 0 they are the empty sums (the order-d sums start at row d - 1 >= 0, read below).
  if (rows > 0)
    for (std::size_t c : starts.of(0)) before[scratch.take_slot(c)].z = {};
  auto at = [&](long i) { return x[static_cast<std::size_t>(i)]; };
  for (long row = 0; row < rows; ++row) {
    const Split t(static_cast<double>(row)), t2(t.value * t.value);  // exact below 2^26 rows
    const long base = row * m, width = std::min(m, n_points - base);
    for (long r = 0; r < width; ++r) {
      ResidueSums& s = ring[static_cast<std::size_t>(r)];
      const double y = at(base + r);
      const Split split_y(y);
      s.z[0].add(y);
      s.z[1].add_product(split_y, t);
      s.z[2].add_product(split_y, t2);
      s.z[3].add_product(split_y, split_y);
      double current = y;  // Delta^d x at this point, d = 0, 1, ...
      for (int d = 1; d <= orders; ++d) {
        const auto k = static_cast<std::size_t>(d - 1);
        const double next = current - s.previous[k];
        s.previous[k] = current;
        current = next;
        // The square's own rounding (eps relative, on positive terms) is below that of
        // the differences themselves (eps of the phase): compensating the sum suffices.
        if (row >= d) s.q[k].add(current * current);
      }
    }
    // Readings before a window: the z sums through the row before its first, the order-d
    // sums through row first + d - 1 (order d starts at k = d).
    for (int d = 0; d <= orders; ++d) {
      const long first_row = row + 1 - d;
      if (first_row < 0 || first_row >= rows) continue;
      for (std::size_t c : starts.of(first_row)) {
        const ResidueSums& s = ring[static_cast<std::size_t>(classes[c])];
        if (d == 0) {
          before[scratch.take_slot(c)].z = s.z;
        } else {
          const auto k = static_cast<std::size_t>(d - 1);
          before[scratch.slot_of[c]].q[k] = s.q[k];
        }
      }
    }
    for (std::size_t c : ends.of(row)) {
      const DavarWindow& w = windows[chosen[c]];
      const ResidueSums& s = ring[static_cast<std::size_t>(classes[c])];
      WindowData data;
      data.before = &before[scratch.slot_of[c]];
      data.after = &s;
      data.orders = orders;
      data.n = end_rows[c] - start_rows[c] + 1;
      data.t_start = start_rows[c];
      for (long j = 0; j < 5; ++j) {
        data.head[static_cast<std::size_t>(j)] = at(w.start + j * m);
        data.tail[static_cast<std::size_t>(j)] = at(w.start + (data.n - 5 + j) * m);
      }
      on_window(c, data);
      scratch.free_slots.push_back(scratch.slot_of[c]);
    }
  }
}

/// The lag-1 reading of one window: in double with rounding bounds, again in
/// double-double where a delta lies within its bound of a boundary.
class Reader {
 public:
  Reader(const EstimatorTraits& family, double floor) : family_(family), floor_(floor) {}
  Reading operator()(const WindowData& w) {
    if (gram_n_ != w.n) gram_ = GramConstants(gram_n_ = w.n);
    bool robust = true;
    const WindowSums sums = w.quick_sums();
    // Most points stop at order 0 or 1 (white PM, white FM); higher orders where needed.
    Reading quick = lag1_reading(quick_statistics(sums, w.n, w.t_start, gram_, w.head, w.tail, 1),
                                 family_, floor_, &robust);
    if (quick == kNeedMore)
      quick = lag1_reading(quick_statistics(sums, w.n, w.t_start, gram_, w.head, w.tail, 4),
                           family_, floor_, &robust);
    if (robust) return quick;
    return lag1_reading(precise_statistics(w.precise_sums(), w.n, w.t_start, gram_, w.head, w.tail),
                        family_, floor_, nullptr);
  }

 private:
  const EstimatorTraits& family_;
  double floor_;
  long gram_n_ = 5;
  GramConstants gram_{5};  // of the last n seen (one n per factor for fixed windows)
};

/// The factors whose lag-1 readings the policy asks for: the grid (every factor of ms a
/// window uses) and, for the automatic policy, the octave ladder below it.
std::vector<long> factors_to_read(std::span<const long> ms, std::size_t used, bool ladder) {
  std::vector<long> out(ms.begin(), ms.begin() + static_cast<long>(used));
  if (ladder && used > 0)
    for (long p = 1; p < ms[used - 1]; p *= 2) out.push_back(p);
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

/// The number of workers parallel_for(count, threads, ...) uses.
std::size_t worker_count(std::size_t count, int threads) {
  return std::max<std::size_t>(1, std::min(static_cast<std::size_t>(std::clamp(threads, 1, 256)), count));
}

/// Runs body(k, worker) for k in [0, count) on worker_count(count, threads) workers (each
/// k once, worker < worker_count, for the worker's own scratch; the results must depend
/// on k alone, so they are the same for any thread count).
template <class Body>
void parallel_for(std::size_t count, int threads, const Body& body) {
  const std::size_t workers = worker_count(count, threads);
  if (workers == 1) {
    for (std::size_t k = 0; k < count; ++k) body(k, std::size_t{0});
    return;
  }
  std::atomic<std::size_t> next{0};
  auto work = [&](std::size_t worker) {
    for (std::size_t k; (k = next.fetch_add(1)) < count;) body(k, worker);
  };
  std::vector<std::thread> pool;
  for (std::size_t t = 1; t < workers; ++t) pool.emplace_back(work, t);
  work(0);
  for (std::thread& t : pool) t.join();
}

/// Every window's lag-1 readings at every factor of `factors` (readings[f][w]).
std::vector<std::vector<Reading>> lag1_readings(std::span<const double> phase,
                                                std::span<const DavarWindow> windows,
                                                std::span<const long> ms,
                                                std::span<const std::size_t> first_point,
                                                std::span<const long> factors, Estimator e,
                                                int threads) {
  const std::vector<double> x = without_global_quadratic(phase);
  const double scale = phase_scale(phase);  // the reference's floor is 1e-12 of max |z| in the window: bound it
  const double floor = 1e-12 * scale;
  std::vector<std::vector<Reading>> readings(factors.size());
  std::vector<SweepScratch> scratch(worker_count(factors.size(), threads));
  parallel_for(factors.size(), threads, [&](std::size_t f, std::size_t worker) {
    const long m = factors[f];
    readings[f].assign(windows.size(), kAskReference);
    // The decimated index t and t^2 must be exact doubles (t < 2^26); beyond (records
    // over 6.7e7 points at m = 1), this factor's readings come from the reference.
    if ((static_cast<long>(x.size()) - 1) / m >= (1L << 26)) return;
    std::vector<std::size_t> lag1, b1;
    for (std::size_t k = 0; k < windows.size(); ++k) {
      const std::size_t used = first_point[k + 1] - first_point[k];
      if (used == 0 || m > ms[used - 1]) continue;
      if (lag1_applies(windows[k].length, m)) lag1.push_back(k);
      else if (b1_applies(windows[k].length, m, e)) b1.push_back(k);
      else readings[f][k] = kFallback;
    }
    if (!lag1.empty()) {
      Reader read(traits(e), floor);
      sweep_factor(x, windows, lag1, m, traits(e).difference.order + 1, scratch[worker],
                   [&](std::size_t c, const WindowData& w) { readings[f][lag1[c]] = read(w); });
    }
    if (!b1.empty()) {  // B1 is not invariant to a quadratic: the phase as it is
      B1BoundaryCache boundaries;
      std::vector<PmWindow> pm;  // B1 read PM: R(n) decides
      sweep_factor(phase, windows, b1, m, 2, scratch[worker], [&](std::size_t c, const WindowData& w) {
        const Reading r = b1_reading(w, windows[b1[c]].length, m, e, scale, boundaries);
        readings[f][b1[c]] = r;
        if (r == kPmByB1) pm.push_back({b1[c], w.quick_sums().q[1].hi});
      });
      rn_readings(phase, windows, pm, m, scale, readings[f]);
    }
  });
  return readings;
}

constexpr std::size_t kNotRead = std::numeric_limits<std::size_t>::max();

/// Where each factor a window asks about sits among the factors read: the grid's ms[j]
/// and the octave ladder's 2^j, looked up once per surface instead of once per question.
struct FactorIndex {
  std::vector<std::size_t> of_grid;   ///< per j of ms: index in factors, or kNotRead
  std::vector<std::size_t> of_power;  ///< per j (2^j <= the largest factor): the same
  FactorIndex(std::span<const long> ms, std::span<const long> factors) {
    auto find = [&](long m) {
      const auto f = static_cast<std::size_t>(std::lower_bound(factors.begin(), factors.end(), m) -
                                              factors.begin());
      return f < factors.size() && factors[f] == m ? f : kNotRead;
    };
    for (const long m : ms) of_grid.push_back(find(m));
    const long largest = ms.empty() ? 0 : ms.back();
    for (long p = 1; p <= largest && p > 0; p *= 2) of_power.push_back(find(p));
  }
};

/// identify_noise(window's phase, m, e, fallback) with the lag-1 readings at hand.
class WindowIdentifier {
 public:
  WindowIdentifier(std::span<const double> x, const FactorIndex& index,
                   const std::vector<std::vector<Reading>>& readings, std::size_t window, Estimator e)
      : x_(x), index_(index), readings_(readings), window_(window), e_(e) {}

  /// At the grid's j-th factor m.
  int identify_grid(std::size_t j, long m, int fallback) const { return identify(index_.of_grid[j], m, fallback); }
  /// At the octave factor m = 2^j.
  int identify_power(std::size_t j, long m, int fallback) const {
    return identify(index_.of_power[j], m, fallback);
  }
  bool trusted(long m) const { return static_cast<long>(x_.size() - 1) / m >= kTrustedAverages; }

 private:
  /// f: the index of m among the factors read, or kNotRead.
  int identify(std::size_t f, long m, int fallback) const {
    if (f != kNotRead) {
      const Reading r = readings_[f][window_];
      if (r == kFallback) return fallback;
      if (r != kAskReference) return r;
    }
    return identify_noise(x_, m, e_, fallback).alpha;  // B1 / R(n), too short, or unsure
  }

  std::span<const double> x_;
  const FactorIndex& index_;
  const std::vector<std::vector<Reading>>& readings_;
  std::size_t window_;
  Estimator e_;
};

/// identify_alphas_carried (noise_id.cpp) on one window: alpha(m) = the reading where
/// trusted, else min(reading with the carried alpha as fallback, carried), carried =
/// alpha(the largest power of two below m), memoised along the octave ladder.
void carried_alphas(const WindowIdentifier& id, std::span<const long> own, std::span<int> out) {
  std::array<int, 64> ladder;  // alpha at 2^j, read only once known (not cleared per window)
  std::array<bool, 64> known{};
  auto octave_alpha = [&](auto& self, long p) -> int {  // p a power of two
    const auto j = static_cast<std::size_t>(std::countr_zero(static_cast<unsigned long>(p)));
    if (known[j]) return ladder[j];
    int alpha = 0;
    if (p == 1 || id.trusted(p)) {
      alpha = id.identify_power(j, p, 0);
    } else {
      const int carried = self(self, p / 2);
      alpha = std::min(id.identify_power(j, p, carried), carried);
    }
    known[j] = true;
    return ladder[j] = alpha;
  };
  for (std::size_t k = 0; k < own.size(); ++k) {
    const long m = own[k];
    if ((m & (m - 1)) == 0) {  // a power of two (std::has_single_bit calls libgcc's popcount here)
      out[k] = octave_alpha(octave_alpha, m);
    } else if (id.trusted(m)) {
      out[k] = id.identify_grid(k, m, 0);
    } else {
      const auto below = static_cast<long>(std::bit_floor(static_cast<unsigned long>(m - 1)));
      const int carried = octave_alpha(octave_alpha, below);  // the largest power of two < m
      out[k] = std::min(id.identify_grid(k, m, carried), carried);
    }
  }
}

/// Stable32's rule on one window: each tau alone, the previous alpha as fallback.
void stable32_alphas(const WindowIdentifier& id, std::span<const long> own, std::span<int> out) {
  int previous_alpha = 0;
  for (std::size_t k = 0; k < own.size(); ++k)
    out[k] = previous_alpha = id.identify_grid(k, own[k], previous_alpha);
}

}  // namespace

std::vector<int> window_alphas(std::span<const double> phase, std::span<const DavarWindow> windows,
                               std::span<const long> ms, std::span<const std::size_t> first_point,
                               Estimator e, const NoiseIdPolicy& policy, int threads) {
  GYRONOISE_EXPECTS(policy.mode != NoiseIdPolicy::Mode::per_tau);
  check_layout(windows, ms, first_point);
  std::vector<int> out(first_point.back(), policy.alpha);
  if (policy.mode == NoiseIdPolicy::Mode::fixed || windows.empty()) return out;
  for (const DavarWindow& w : windows) (void)window_phase(phase, w);  // checks the bounds
  std::size_t used = 0;
  for (std::size_t k = 0; k < windows.size(); ++k) used = std::max(used, first_point[k + 1] - first_point[k]);
  const bool automatic = policy.mode == NoiseIdPolicy::Mode::automatic;
  const std::vector<long> factors = factors_to_read(ms, used, automatic);
  const auto readings = lag1_readings(phase, windows, ms, first_point, factors, e, threads);
  const FactorIndex index(ms, factors);
  // Per window (B1 readings, where fewer than 30 averages remain, come from the reference).
  constexpr std::size_t kWindowsPerTask = 256;
  const std::size_t tasks = (windows.size() + kWindowsPerTask - 1) / kWindowsPerTask;
  parallel_for(tasks, threads, [&](std::size_t task, std::size_t) {
    const std::size_t end = std::min(windows.size(), (task + 1) * kWindowsPerTask);
    for (std::size_t k = task * kWindowsPerTask; k < end; ++k) {
      const std::span<const long> own = ms.first(first_point[k + 1] - first_point[k]);
      const WindowIdentifier id(window_phase(phase, windows[k]), index, readings, k, e);
      const std::span<int> slots = std::span<int>(out).subspan(first_point[k], own.size());
      if (automatic) carried_alphas(id, own, slots);
      else stable32_alphas(id, own, slots);
    }
  });
  return out;
}

WindowRnRatio window_rn_ratio(std::span<const double> phase, const DavarWindow& w, long m) {
  (void)window_phase(phase, w);
  GYRONOISE_EXPECTS(term_count(Estimator::mdev, w.length + 1, m) >= 1 && w.length / m >= 8);  // n >= 9, as B1 has
  const double scale = phase_scale(phase);
  const std::size_t only[] = {0};
  std::vector<PmWindow> pm;
  SweepScratch scratch;
  sweep_factor(phase, std::span<const DavarWindow>(&w, 1), only, m, 2, scratch,
               [&](std::size_t, const WindowData& d) { pm.push_back({0, d.quick_sums().q[1].hi}); });
  WindowRnRatio out{std::numeric_limits<double>::quiet_NaN(), 0.0};
  rn_ratios_by_sums(phase, std::span<const DavarWindow>(&w, 1), pm, m, scale,
                    [&](std::size_t, double rn, double error) { out = {rn, error}; });
  return out;
}

std::vector<WindowLag1Delta> window_lag1_deltas(std::span<const double> phase, const DavarWindow& w,
                                                long m, Estimator e) {
  (void)window_phase(phase, w);
  GYRONOISE_EXPECTS(lag1_applies(w.length, m));
  const std::vector<double> x = without_global_quadratic(phase);
  const std::size_t only[] = {0};
  const int dmax = traits(e).difference.order;
  std::vector<WindowLag1Delta> out;
  SweepScratch scratch;
  sweep_factor(x, std::span<const DavarWindow>(&w, 1), only, m, dmax + 1, scratch,
               [&](std::size_t, const WindowData& d) {
                 const GramConstants gram(d.n);
                 const Lag1Statistics precise =
                     precise_statistics(d.precise_sums(), d.n, d.t_start, gram, d.head, d.tail);
                 const Lag1Statistics quick =
                     quick_statistics(d.quick_sums(), d.n, d.t_start, gram, d.head, d.tail, 4);
                 for (int k = 0; k <= dmax; ++k) {
                   const Delta q = delta(quick, k, 0.0);
                   out.push_back({delta(precise, k, 0.0).value, q.value, q.error});
                 }
               });
  return out;
}

}  // namespace gyronoise::analysis::detail
