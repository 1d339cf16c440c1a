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
#include <span>
#include <thread>
#include <vector>

#include "double_double.hpp"
#include "gyronoise/analysis/noise_id.hpp"
#include "gyronoise/core/error.hpp"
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

bool lag1_applies(long length, long m) {
  return m <= length / 2 && length / m >= kMinLag1Averages;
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

/// The running sums of one residue class s mod m, read at the windows' first and last
/// decimated indices.
struct ResidueSums {
  std::array<CompensatedSum, 4> z{};
  std::array<CompensatedSum, kMaxOrders> q{};
  std::array<double, kMaxOrders> previous{};  ///< Delta^d z one decimated step back
};

/// The statistics of a decimated, quadratic-detrended series and its differences, from
/// a window's sums and its five first and last values (docs/davar-noise-id.md, "The
/// detrending algebra"), and the lag-1 decision of noise_id.cpp's lag1_decision on them.
class Lag1Statistics {
 public:
  Lag1Statistics(const WindowSums& sums, long n, long t_start, const std::array<double, 5>& head,
                 const std::array<double, 5>& tail) {
    using DD = DoubleDouble;
    const double nd = static_cast<double>(n);
    // v = 2k - (n-1), the centred index doubled (an integer), = 2t - T.
    const double big_t = static_cast<double>(2 * t_start + n - 1);
    const DD z0 = sums.z[0];
    const DD zv = sums.z[1] * 2.0 - sums.z[0] * big_t;
    const DD zv2 = sums.z[2] * 4.0 - sums.z[1] * (4.0 * big_t) + sums.z[0] * (big_t * big_t);
    // Gram polynomials of v on the n points: 1, v, v^2 - (n^2-1)/3; their squared norms
    // n, n(n^2-1)/3, 4n(n^2-1)(n^2-4)/45.
    const double n2m1 = nd * nd - 1.0;
    const DD c3 = DD{n2m1, 0.0} / 3.0;
    const DD norm1 = DD{nd, 0.0} * n2m1 / 3.0;
    const DD norm2 = DD{nd, 0.0} * n2m1 * (nd * nd - 4.0) * 4.0 / 45.0;
    const DD zp2 = zv2 - c3 * z0;
    const DD mean = z0 / nd;
    const DD a1 = zv / norm1, a2 = zp2 / norm2;
    const DD a0 = mean - a2 * c3;  // the fit: a0 + a1 v + a2 v^2
    squares_[0] = (sums.z[3] - z0 * mean - zv * a1 - zp2 * a2).hi;
    // Order 1: s1 = Delta z - g1, g1 = b0 + b1 v (the fit's first difference).
    const DD b0 = a1 * 2.0 - a2 * 4.0, b1 = a2 * 4.0;
    const DD sum_d1 = two_sum(tail[4], -head[0]);
    const DD sum_d1v = two_product(tail[4], nd + 1.0) + two_product(head[0], nd - 1.0) - z0 * 2.0;
    const DD g1_at_0 = b0 - b1 * (nd - 1.0);  // k = 0 lies outside the sum
    const DD sum_g1 = b0 * b0 * nd + b1 * b1 * norm1 - g1_at_0 * g1_at_0;
    squares_[1] = (sums.q[0] - (b0 * sum_d1 + b1 * sum_d1v) * 2.0 + sum_g1).hi;
    // Order 2: s2 = Delta^2 z - g2, g2 = 8 a2; orders 3 and 4: the fit adds nothing.
    const DD sum_d2 = two_sum(tail[4] - tail[3], -(head[1] - head[0]));
    const DD g2 = a2 * 8.0;
    squares_[2] = (sums.q[1] - g2 * sum_d2 * 2.0 + g2 * g2 * (nd - 2.0)).hi;
    squares_[3] = sums.q[2].hi;
    squares_[4] = sums.q[3].hi;
    end_values(n, a0.hi, a1.hi, a2.hi, head, tail);
    n_ = n;
  }

  /// delta = r1 / (1 + r1) of order d as Lag1Sums::delta computes it, or NaN where the
  /// series is not above `floor` in rms (the caller then asks the reference).
  double delta(int d, double floor) const {
    const double nd = static_cast<double>(n_ - d);
    const auto k = static_cast<std::size_t>(d);
    const double total = d == 0 ? 0.0 : last_[k - 1] - first_[k - 1];
    const double mean = total / nd;
    const double lag0 = squares_[k] - nd * mean * mean;
    // sum s_k s_{k+1} = (2 sum s^2 - first^2 - last^2 - sum (Delta s)^2) / 2
    const double lag = squares_[k] - 0.5 * (first_[k] * first_[k] + last_[k] * last_[k] + squares_[k + 1]);
    const double lag1 = lag - mean * ((total - last_[k]) + (total - first_[k])) + (nd - 1.0) * mean * mean;
    if (!(lag0 > 0.0) || !(std::sqrt(lag0 / nd) > floor)) return std::nan("");
    const double r1 = lag1 / lag0;
    return r1 / (1.0 + r1);
  }

 private:
  /// s_d at k = d (first) and k = n - 1 (last), d = 0 .. 4, differenced from the
  /// detrended ends as the reference differences its series.
  void end_values(long n, double a0, double a1, double a2, const std::array<double, 5>& head,
                  const std::array<double, 5>& tail) {
    const double nd = static_cast<double>(n);
    auto residual = [&](double z, double k) {
      const double v = 2.0 * k - (nd - 1.0);
      return z - (a0 + v * (a1 + v * a2));
    };
    std::array<double, 5> h{}, t{};
    for (std::size_t j = 0; j < 5; ++j) {
      h[j] = residual(head[j], static_cast<double>(j));
      t[j] = residual(tail[j], nd - 5.0 + static_cast<double>(j));
    }
    first_[0] = h[0];
    last_[0] = t[4];
    for (std::size_t d = 1; d < 5; ++d) {
      for (std::size_t k = 4; k >= d; --k) h[k] -= h[k - 1];
      for (std::size_t j = 4; j >= 1; --j) t[j] -= t[j - 1];
      first_[d] = h[d];
      last_[d] = t[4];
    }
  }

  long n_ = 0;
  std::array<double, 5> squares_{};  ///< sum of s_d^2 over k in [d, n)
  std::array<double, 5> first_{}, last_{};
};

/// noise_id.cpp's lag1_decision on the fast statistics.
Reading lag1_reading(const Lag1Statistics& stats, const EstimatorTraits& family, double floor) {
  const int dmax = family.difference.order;
  for (int d = 0;; ++d) {
    const double delta = stats.delta(d, floor);
    if (std::isnan(delta)) return kAskReference;
    if (delta < kStationaryDelta || d >= dmax) {
      const int p = -static_cast<int>(std::lround(2.0 * delta)) - 2 * d;
      return static_cast<Reading>(std::clamp(p + 2, family.min_alpha, family.max_alpha));
    }
  }
}

/// Indices 0 .. n_items - 1 grouped by key (key < n_keys), in index order within a key.
struct Buckets {
  std::vector<std::size_t> offsets;  ///< items of key r: items[offsets[r] .. offsets[r + 1])
  std::vector<std::size_t> items;
  Buckets(std::span<const long> keys, long n_keys)
      : offsets(static_cast<std::size_t>(n_keys) + 1, 0), items(keys.size()) {
    for (long k : keys) ++offsets[static_cast<std::size_t>(k) + 1];
    for (std::size_t r = 1; r < offsets.size(); ++r) offsets[r] += offsets[r - 1];
    std::vector<std::size_t> next(offsets.begin(), offsets.end() - 1);
    for (std::size_t i = 0; i < keys.size(); ++i) items[next[static_cast<std::size_t>(keys[i])]++] = i;
  }
  std::span<const std::size_t> of(long key) const {
    const auto r = static_cast<std::size_t>(key);
    return std::span<const std::size_t>(items).subspan(offsets[r], offsets[r + 1] - offsets[r]);
  }
};

/// The lag-1 readings at factor m of the windows `chosen`, from one sweep over the
/// (globally detrended) phase x: the running sums of each residue class mod m (a ring
/// of m sums) are read at every window's first and last decimated index.
void sweep_factor(std::span<const double> x, std::span<const DavarWindow> windows,
                  std::span<const std::size_t> chosen, long m, const EstimatorTraits& family,
                  double floor, std::span<Reading> out) {
  const int orders = family.difference.order + 1;
  const auto n_points = static_cast<long>(x.size());
  const long rows = (n_points - 1) / m + 1;
  std::vector<long> start_rows(chosen.size()), end_rows(chosen.size());
  for (std::size_t c = 0; c < chosen.size(); ++c) {
    const DavarWindow& w = windows[chosen[c]];
    start_rows[c] = w.start / m;
    end_rows[c] = w.start / m + w.length / m;
  }
  const Buckets starts(start_rows, rows), ends(end_rows, rows);
  std::vector<ResidueSums> ring(static_cast<std::size_t>(m));
  std::vector<ResidueSums> before(chosen.size());  // the sums read before each window
  auto at = [&](long i) { return x[static_cast<std::size_t>(i)]; };
  for (long row = 0; row < rows; ++row) {
    const double t = static_cast<double>(row), t2 = t * t;  // exact below 2^26 rows
    const long base = row * m, width = std::min(m, n_points - base);
    for (long r = 0; r < width; ++r) {
      ResidueSums& s = ring[static_cast<std::size_t>(r)];
      const double y = at(base + r);
      s.z[0].add(y);
      s.z[1].add_product(y, t);
      s.z[2].add_product(y, t2);
      s.z[3].add_product(y, y);
      double current = y;  // Delta^d x at this point, d = 0, 1, ...
      for (int d = 1; d <= orders; ++d) {
        const auto k = static_cast<std::size_t>(d - 1);
        const double next = current - s.previous[k];
        s.previous[k] = current;
        current = next;
        if (row >= d) s.q[k].add_product(current, current);
      }
    }
    // Readings before a window: the z sums through the row before its first, the order-d
    // sums through row first + d - 1 (order d starts at k = d).
    for (int d = 0; d <= orders; ++d) {
      const long first_row = row + 1 - d;
      if (first_row < 0 || first_row >= rows) continue;
      for (std::size_t c : starts.of(first_row)) {
        const ResidueSums& s = ring[static_cast<std::size_t>(windows[chosen[c]].start % m)];
        if (d == 0) {
          before[c].z = s.z;
        } else {
          const auto k = static_cast<std::size_t>(d - 1);
          before[c].q[k] = s.q[k];
        }
      }
    }
    for (std::size_t c : ends.of(row)) {
      const DavarWindow& w = windows[chosen[c]];
      const ResidueSums& s = ring[static_cast<std::size_t>(w.start % m)];
      WindowSums sums;
      for (std::size_t j = 0; j < 4; ++j) sums.z[j] = difference(s.z[j], before[c].z[j]);
      for (std::size_t k = 0; k < static_cast<std::size_t>(orders); ++k)
        sums.q[k] = difference(s.q[k], before[c].q[k]);
      const long n = w.length / m + 1;
      std::array<double, 5> head{}, tail{};
      for (long j = 0; j < 5; ++j) {
        head[static_cast<std::size_t>(j)] = at(w.start + j * m);
        tail[static_cast<std::size_t>(j)] = at(w.start + (n - 5 + j) * m);
      }
      const Lag1Statistics stats(sums, n, w.start / m, head, tail);
      out[chosen[c]] = lag1_reading(stats, family, floor);
    }
  }
}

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

/// Runs body(k) for k in [0, count) on `threads` threads (each k once; the results must
/// depend on k alone, so they are the same for any thread count).
template <class Body>
void parallel_for(std::size_t count, int threads, const Body& body) {
  const auto workers = static_cast<std::size_t>(std::clamp(threads, 1, 256));
  if (workers == 1 || count < 2) {
    for (std::size_t k = 0; k < count; ++k) body(k);
    return;
  }
  std::atomic<std::size_t> next{0};
  auto work = [&] {
    for (std::size_t k; (k = next.fetch_add(1)) < count;) body(k);
  };
  std::vector<std::thread> pool;
  for (std::size_t t = 1; t < std::min(workers, count); ++t) pool.emplace_back(work);
  work();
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
  double scale = 0.0;  // the reference's floor is 1e-12 of max |z| in the window: bound it
  for (double v : phase) scale = std::max(scale, std::fabs(v));
  const double floor = 1e-12 * scale;
  std::vector<std::vector<Reading>> readings(factors.size());
  parallel_for(factors.size(), threads, [&](std::size_t f) {
    const long m = factors[f];
    readings[f].assign(windows.size(), kAskReference);
    std::vector<std::size_t> chosen;
    for (std::size_t k = 0; k < windows.size(); ++k) {
      const std::size_t used = first_point[k + 1] - first_point[k];
      if (used > 0 && m <= ms[used - 1] && lag1_applies(windows[k].length, m)) chosen.push_back(k);
    }
    if (!chosen.empty()) sweep_factor(x, windows, chosen, m, traits(e), floor, readings[f]);
  });
  return readings;
}

/// identify_noise(window's phase, m, e, fallback) with the lag-1 readings at hand.
class WindowIdentifier {
 public:
  WindowIdentifier(std::span<const double> x, std::span<const long> factors,
                   const std::vector<std::vector<Reading>>& readings, std::size_t window, Estimator e)
      : x_(x), factors_(factors), readings_(readings), window_(window), e_(e) {}

  int identify(long m, int fallback) const {
    const auto f = static_cast<std::size_t>(
        std::lower_bound(factors_.begin(), factors_.end(), m) - factors_.begin());
    if (f < factors_.size() && factors_[f] == m) {
      const Reading r = readings_[f][window_];
      if (r != kAskReference) return r;
    }
    return identify_noise(x_, m, e_, fallback).alpha;  // B1 / R(n), too short, or unsure
  }
  bool trusted(long m) const { return static_cast<long>(x_.size() - 1) / m >= kTrustedAverages; }

 private:
  std::span<const double> x_;
  std::span<const long> factors_;
  const std::vector<std::vector<Reading>>& readings_;
  std::size_t window_;
  Estimator e_;
};

/// identify_alphas_carried (noise_id.cpp) on one window: alpha(m) = the reading where
/// trusted, else min(reading with the carried alpha as fallback, carried), carried =
/// alpha(the largest power of two below m), memoised along the octave ladder.
void carried_alphas(const WindowIdentifier& id, std::span<const long> own, std::span<int> out) {
  std::array<int, 64> ladder{};  // alpha at 2^j, once known
  std::array<bool, 64> known{};
  auto octave_alpha = [&](auto& self, long p) -> int {  // p a power of two
    const auto j = static_cast<std::size_t>(std::countr_zero(static_cast<unsigned long>(p)));
    if (known[j]) return ladder[j];
    int alpha = 0;
    if (p == 1 || id.trusted(p)) {
      alpha = id.identify(p, 0);
    } else {
      const int carried = self(self, p / 2);
      alpha = std::min(id.identify(p, carried), carried);
    }
    known[j] = true;
    return ladder[j] = alpha;
  };
  for (std::size_t k = 0; k < own.size(); ++k) {
    const long m = own[k];
    if (std::has_single_bit(static_cast<unsigned long>(m))) {
      out[k] = octave_alpha(octave_alpha, m);
    } else if (id.trusted(m)) {
      out[k] = id.identify(m, 0);
    } else {
      const auto below = static_cast<long>(std::bit_floor(static_cast<unsigned long>(m - 1)));
      const int carried = octave_alpha(octave_alpha, below);  // the largest power of two < m
      out[k] = std::min(id.identify(m, carried), carried);
    }
  }
}

/// Stable32's rule on one window: each tau alone, the previous alpha as fallback.
void stable32_alphas(const WindowIdentifier& id, std::span<const long> own, std::span<int> out) {
  int previous_alpha = 0;
  for (std::size_t k = 0; k < own.size(); ++k) out[k] = previous_alpha = id.identify(own[k], previous_alpha);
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
  // Per window (B1 readings, where fewer than 30 averages remain, come from the reference).
  constexpr std::size_t kWindowsPerTask = 256;
  const std::size_t tasks = (windows.size() + kWindowsPerTask - 1) / kWindowsPerTask;
  parallel_for(tasks, threads, [&](std::size_t task) {
    const std::size_t end = std::min(windows.size(), (task + 1) * kWindowsPerTask);
    for (std::size_t k = task * kWindowsPerTask; k < end; ++k) {
      const std::span<const long> own = ms.first(first_point[k + 1] - first_point[k]);
      const WindowIdentifier id(window_phase(phase, windows[k]), factors, readings, k, e);
      const std::span<int> slots = std::span<int>(out).subspan(first_point[k], own.size());
      if (automatic) carried_alphas(id, own, slots);
      else stable32_alphas(id, own, slots);
    }
  });
  return out;
}

}  // namespace gyronoise::analysis::detail
