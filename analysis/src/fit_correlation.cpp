// Covariance of Allan-family variance estimates across averaging factors (see
// fit_correlation.hpp for the model, its sources and its approximations).
#include "fit_correlation.hpp"

#include <algorithm>
#include <cmath>
#include <mutex>
#include <numbers>
#include <numeric>
#include <utility>

#include "gyronoise/core/error.hpp"

namespace gyronoise::analysis::fit_detail {
namespace {

constexpr int kMaxOrder = 3;
/// Pieces with at most this many lattice points are summed exactly.
constexpr long kExactPoints = 24;
/// Flicker tails are followed to this many filter spans (C^2 falls as L^-4 for d = 2,
/// so the neglected tail is below 64^-3 ~ 4e-6 of the sum).
constexpr long kTailSpans = 64;

// 8-point Gauss-Legendre nodes and weights on [-1, 1] (Abramowitz & Stegun 25.4.30);
// exact for polynomials of degree <= 15, which covers count(L) C_t C_u of the
// polynomial kernels (degree <= 7) with room for the smooth flicker pieces.
constexpr std::array<double, 4> kGaussNodes{0.1834346424956498, 0.5255324099163290,
                                            0.7966664774136267, 0.9602898564975363};
constexpr std::array<double, 4> kGaussWeights{0.3626837833783620, 0.3137066458778873,
                                              0.2223810344533745, 0.1012285362903763};

/// Taps of the d-th difference: (-1)^(d-p) C(d, p), p = 0..d.
std::array<double, kMaxOrder + 1> difference_taps(int d) {
  std::array<double, kMaxOrder + 1> taps{};
  double c = 1.0;
  for (int p = 0; p <= d; ++p) {
    taps[static_cast<std::size_t>(p)] = (((d - p) % 2) ? -1.0 : 1.0) * c;
    c = c * (d - p) / (p + 1);
  }
  return taps;
}

/// C_t(L) of the three continuous kernels (white FM, flicker FM, RW FM), per unit weight.
struct ContinuousC {
  double white_fm = 0.0;
  double flicker_fm = 0.0;
  double rw_fm = 0.0;
};

/// One pair of filters: averaging factors m (first) and k (second), order d.
class PairGeometry {
 public:
  PairGeometry(int order, long m, long k)
      : d_(order), m_(m), k_(k), taps_(difference_taps(order)) {}

  long support_low() const { return -d_ * k_; }
  long support_high() const { return d_ * m_; }
  long span() const { return d_ * std::max(m_, k_); }

  /// The lags at which some kernel argument L + q k - p m vanishes (kinks of C).
  std::vector<long> kinks() const {
    std::vector<long> out;
    for (int p = 0; p <= d_; ++p)
      for (int q = 0; q <= d_; ++q) out.push_back(p * m_ - q * k_);
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return out;
  }

  ContinuousC continuous(double lag, bool polynomial_inside) const {
    ContinuousC c;
    for (int p = 0; p <= d_; ++p) {
      for (int q = 0; q <= d_; ++q) {
        const double w = taps_[static_cast<std::size_t>(p)] * taps_[static_cast<std::size_t>(q)];
        const double h = lag + static_cast<double>(q * k_ - p * m_);
        const double a = std::fabs(h);
        if (polynomial_inside) {
          c.white_fm += w * (-0.5 * a);
          c.rw_fm += w * (a * a * a / 12.0);
        }
        if (a > 0.0) c.flicker_fm += w * (h * h * std::log(a));
      }
    }
    c.flicker_fm /= 2.0 * std::numbers::pi;
    return c;
  }

  /// C of white PM at an integer lag: the taps whose positions coincide.
  double white_pm(long lag) const {
    double c = 0.0;
    for (int p = 0; p <= d_; ++p)
      for (int q = 0; q <= d_; ++q)
        if (lag + q * k_ - p * m_ == 0)
          c += taps_[static_cast<std::size_t>(p)] * taps_[static_cast<std::size_t>(q)];
    return c;
  }

  bool inside_polynomial_support(double lag) const {
    return lag >= static_cast<double>(support_low()) && lag <= static_cast<double>(support_high());
  }

 private:
  int d_;
  long m_, k_;
  std::array<double, kMaxOrder + 1> taps_;
};

/// count(L): index pairs (i, i') with i' - i = L, as a function of a real lag.
class PairCount {
 public:
  /// Overlapping estimators: i in [0, n1), i + L in [0, n2).
  static PairCount overlapping_pairs(long n1, long n2) { return {true, n1, n2, 1, 0.0, 1.0}; }
  /// Non-overlapping: lattice g; exact on the diagonal (same m), uniform off it.
  static PairCount lattice(long n1, long n2, long m, long k) {
    const long g = std::gcd(m, k);
    const double uniform = static_cast<double>(g) *
                           std::sqrt(static_cast<double>(n1) * static_cast<double>(n2) /
                                     (static_cast<double>(m) * static_cast<double>(k)));
    return {false, n1, n2, g, m == k ? 0.0 : uniform, static_cast<double>(m)};
  }

  long step() const { return step_; }
  /// Lags where count(L) has a kink.
  std::vector<long> kinks() const {
    if (overlapping_) return {0, n2_ - n1_};
    return {0};
  }
  long lowest_lag() const { return overlapping_ ? -(n1_ - 1) : -(n1_ - 1) * static_cast<long>(stride_); }
  long highest_lag() const { return overlapping_ ? n2_ - 1 : (n2_ - 1) * static_cast<long>(stride_); }

  double operator()(double lag) const {
    if (overlapping_) {
      const double n1 = static_cast<double>(n1_), n2 = static_cast<double>(n2_);
      return std::max(0.0, std::min(n1, n2 - lag) - std::max(0.0, -lag));
    }
    if (uniform_ > 0.0) return uniform_;
    return std::max(0.0, static_cast<double>(n1_) - std::fabs(lag) / stride_);  // diagonal
  }

 private:
  PairCount(bool ov, long n1, long n2, long step, double uniform, double stride)
      : overlapping_(ov), n1_(n1), n2_(n2), step_(step), uniform_(uniform), stride_(stride) {}
  bool overlapping_;
  long n1_, n2_, step_;
  double uniform_;
  double stride_;
};

/// Accumulates sum_L count(L) C_t(L) C_u(L) over lattice lags for one pair.
class PairSummer {
 public:
  PairSummer(const PairGeometry& geometry, const PairCount& count)
      : geometry_(geometry), count_(count) {}

  /// Fills the quadratic sums (returned) and the linear ones (linear()).
  std::array<double, kKernelPairs> run() {
    sums_.fill(0.0);
    linear_.fill(0.0);
    const long g = count_.step();
    const long lo = std::max(count_.lowest_lag(), geometry_.support_low() - kTailSpans * geometry_.span());
    const long hi = std::min(count_.highest_lag(), geometry_.support_high() + kTailSpans * geometry_.span());
    std::vector<long> cuts = geometry_.kinks();
    for (long c : count_.kinks()) cuts.push_back(c);
    add_tail_cuts(cuts, g);
    cuts.push_back(lo);
    cuts.push_back(hi + g);
    std::sort(cuts.begin(), cuts.end());
    cuts.erase(std::unique(cuts.begin(), cuts.end()), cuts.end());
    for (std::size_t i = 0; i + 1 < cuts.size(); ++i) {
      const long a = std::max(cuts[i], lo);
      const long b = std::min(cuts[i + 1], hi + g);
      if (b > a) sum_piece(a, b);
    }
    add_white_pm(lo, hi);
    return sums_;
  }
  /// sum_L count(L) C_t(L) per kernel t, after run().
  const std::array<double, kKernels>& linear() const { return linear_; }

 private:
  /// Geometric cut points into the flicker tails, so that each tail piece is smooth
  /// on its own scale (ends at 1, 4, 16, 64 filter spans).
  void add_tail_cuts(std::vector<long>& cuts, long g) const {
    const long span = geometry_.span();
    for (long w = span; w <= kTailSpans * span; w *= 4) {
      cuts.push_back(round_to(geometry_.support_high() + w, g));
      cuts.push_back(round_to(geometry_.support_low() - w, g));
    }
  }
  static long round_to(long v, long g) { return (v / g) * g; }

  /// Adds f at one lag with weight `weight` (1 for an exact lattice point).
  void add(double lag, double weight) {
    const bool inside = geometry_.inside_polynomial_support(lag);
    const ContinuousC c = geometry_.continuous(lag, inside);
    const double w = weight * count_(lag);
    if (w == 0.0) return;
    const std::array<double, 3> v{c.white_fm, c.flicker_fm, c.rw_fm};
    for (int t = 0; t < 3; ++t) linear_[static_cast<std::size_t>(t + 1)] += w * v[static_cast<std::size_t>(t)];
    for (int t = 0; t < 3; ++t)
      for (int u = t; u < 3; ++u)
        sums_[static_cast<std::size_t>(kernel_pair_index(t + 1, u + 1))] +=
            w * v[static_cast<std::size_t>(t)] * v[static_cast<std::size_t>(u)];
  }

  /// Lattice lags a, a + g, ..., b - g: exactly when few, else by Gregory's form of the
  /// Euler-Maclaurin formula with differences up to the second,
  ///   sum_{z=0}^{n} f(a + g z) = (1/g) int_a^b f + (f(a) + f(b)) / 2
  ///       - (Df(a) - Nf(b)) / 12 + (D^2 f(a) + N^2 f(b)) / 24 - ...,
  /// (D, N forward and backward differences of step g), minus f(b); the integral by
  /// 8-point Gauss-Legendre. f is smooth inside a piece (the kinks are cut points).
  void sum_piece(long a, long b) {
    const long g = count_.step();
    const long points = (b - a) / g;
    if (points <= kExactPoints) {
      for (long lag = a; lag < b; lag += g) add(static_cast<double>(lag), 1.0);
      return;
    }
    const double half = 0.5 * static_cast<double>(b - a);
    const double mid = 0.5 * static_cast<double>(a + b);
    const double scale = half / static_cast<double>(g);
    for (std::size_t i = 0; i < kGaussNodes.size(); ++i) {
      add(mid - half * kGaussNodes[i], scale * kGaussWeights[i]);
      add(mid + half * kGaussNodes[i], scale * kGaussWeights[i]);
    }
    const double x0 = static_cast<double>(a), x1 = static_cast<double>(b);
    const double h = static_cast<double>(g);
    add(x0, 0.5 + 1.0 / 12.0 + 1.0 / 24.0);
    add(x0 + h, -1.0 / 12.0 - 2.0 / 24.0);
    add(x0 + 2.0 * h, 1.0 / 24.0);
    add(x1, -0.5 + 1.0 / 12.0 + 1.0 / 24.0);
    add(x1 - h, -1.0 / 12.0 - 2.0 / 24.0);
    add(x1 - 2.0 * h, 1.0 / 24.0);
  }

  /// White PM is a delta kernel: its C is non-zero only at the kink lags, where its
  /// products with itself and with the continuous kernels are added exactly.
  void add_white_pm(long lo, long hi) {
    for (long lag : geometry_.kinks()) {
      if (lag < lo || lag > hi) continue;
      const double cq = geometry_.white_pm(lag);
      const double w = count_(static_cast<double>(lag));
      if (cq == 0.0 || w == 0.0) continue;
      const double x = static_cast<double>(lag);
      const ContinuousC c = geometry_.continuous(x, geometry_.inside_polynomial_support(x));
      linear_[0] += w * cq;
      sums_[static_cast<std::size_t>(kernel_pair_index(0, 0))] += w * cq * cq;
      sums_[static_cast<std::size_t>(kernel_pair_index(0, 1))] += w * cq * c.white_fm;
      sums_[static_cast<std::size_t>(kernel_pair_index(0, 2))] += w * cq * c.flicker_fm;
      sums_[static_cast<std::size_t>(kernel_pair_index(0, 3))] += w * cq * c.rw_fm;
    }
  }

  const PairGeometry& geometry_;
  const PairCount& count_;
  std::array<double, kKernelPairs> sums_{};
  std::array<double, kKernels> linear_{};
};

/// Normalisation of each estimator: s = sum z^2 / (n D m^2 tau0^2), D = 2 or 6.
double difference_norm(int d) { return d == 2 ? 2.0 : 6.0; }

struct CacheKey {
  Estimator estimator;
  long n;
  std::vector<long> m, n_terms;
  bool operator==(const CacheKey&) const = default;
};

}  // namespace

int kernel_pair_index(int t, int u) {
  if (t > u) std::swap(t, u);
  return t * kKernels - t * (t - 1) / 2 + (u - t);
}

CorrelationTable::CorrelationTable(Estimator e, long n_phase_points, std::span<const long> m,
                                   std::span<const long> n_terms)
    : estimator_(e),
      n_phase_points_(n_phase_points),
      m_(m.begin(), m.end()),
      n_terms_(n_terms.begin(), n_terms.end()),
      order_(traits(e).difference.order) {
  GYRONOISE_EXPECTS(m.size() == n_terms.size() && !m.empty());
  for (std::size_t j = 0; j < m.size(); ++j) {
    GYRONOISE_EXPECTS(m[j] >= 1 && n_terms[j] >= 1);
    if (j > 0) GYRONOISE_EXPECTS(m[j] > m[j - 1]);
  }
  const std::size_t M = m_.size();
  pair_.assign(M * M, {});
  linear_.assign(M * M, {});
  for (std::size_t j = 0; j < M; ++j) {
    for (std::size_t k = j; k < M; ++k) {
      const PairGeometry geometry(order_, m_[j], m_[k]);
      const PairCount count = traits(e).difference.overlapping
                                  ? PairCount::overlapping_pairs(n_terms_[j], n_terms_[k])
                                  : PairCount::lattice(n_terms_[j], n_terms_[k], m_[j], m_[k]);
      PairSummer summer(geometry, count);
      pair_[j * M + k] = summer.run();
      pair_[k * M + j] = pair_[j * M + k];
      linear_[j * M + k] = linear_[k * M + j] = summer.linear();
    }
  }
}

std::shared_ptr<const CorrelationTable> CorrelationTable::cached(Estimator e, long n_phase_points,
                                                                 std::span<const long> m,
                                                                 std::span<const long> n_terms) {
  static std::mutex mutex;
  static std::vector<std::pair<CacheKey, std::shared_ptr<const CorrelationTable>>> cache;
  constexpr std::size_t kCapacity = 32;
  CacheKey key{e, n_phase_points, {m.begin(), m.end()}, {n_terms.begin(), n_terms.end()}};
  {
    std::lock_guard lock(mutex);
    for (const auto& [k, table] : cache)
      if (k == key) return table;
  }
  // Built outside the lock; two threads may build the same table, with identical results.
  auto table = std::make_shared<const CorrelationTable>(e, n_phase_points, m, n_terms);
  std::lock_guard lock(mutex);
  if (cache.size() >= kCapacity) cache.erase(cache.begin());
  cache.emplace_back(std::move(key), table);
  return table;
}

namespace {
/// w_t w_u for each unordered pair, doubled off the diagonal: the quadratic form
/// sum_{t,u} w_t w_u P_tu over ordered pairs is then a dot product with the table entry.
std::array<double, kKernelPairs> pair_weights(const std::array<double, kKernels>& w) {
  std::array<double, kKernelPairs> out{};
  for (int t = 0; t < kKernels; ++t)
    for (int u = t; u < kKernels; ++u)
      out[static_cast<std::size_t>(kernel_pair_index(t, u))] =
          (t == u ? 1.0 : 2.0) * w[static_cast<std::size_t>(t)] * w[static_cast<std::size_t>(u)];
  return out;
}
double dot(const std::array<double, kKernelPairs>& a, const std::array<double, kKernelPairs>& b) {
  double s = 0.0;
  for (std::size_t i = 0; i < kKernelPairs; ++i) s += a[i] * b[i];
  return s;
}
}  // namespace

double CorrelationTable::covariance_sum(std::size_t j, std::size_t k, const ScatterWeights& w,
                                        const std::array<double, kKernelPairs>& pw) const {
  const std::size_t M = m_.size();
  const double quadratic = 2.0 * dot(pair_[j * M + k], pw);
  if (w.ramp == 0.0 || order_ != 2) return quadratic;  // third differences annihilate the ramp
  double linear = 0.0;
  for (std::size_t t = 0; t < kKernels; ++t) linear += linear_[j * M + k][t] * w.kernel[t];
  if (j == k) linear = std::max(linear, 0.0);  // a variance; rounding may leave it at -0
  const double d_j = w.ramp * static_cast<double>(m_[j]) * static_cast<double>(m_[j]);
  const double d_k = w.ramp * static_cast<double>(m_[k]) * static_cast<double>(m_[k]);
  return quadratic + 4.0 * d_j * d_k * linear;
}

void CorrelationTable::correlation(const ScatterWeights& w, std::span<double> rho) const {
  const std::size_t M = m_.size();
  GYRONOISE_EXPECTS(rho.size() == M * M);
  // Cov(s_j, s_k) is proportional to covariance_sum / (n_j n_k m_j^2 m_k^2); the common
  // factors cancel in the correlation, and so does the per-point factor 1 / (n_j m_j^2).
  const auto pw = pair_weights(w.kernel);
  std::vector<double> sd(M);
  for (std::size_t j = 0; j < M; ++j) {
    const double q = covariance_sum(j, j, w, pw);
    GYRONOISE_EXPECTS(q > 0.0);
    sd[j] = std::sqrt(q);
  }
  for (std::size_t j = 0; j < M; ++j) {
    rho[j * M + j] = 1.0;
    for (std::size_t k = j + 1; k < M; ++k) {
      const double r = covariance_sum(j, k, w, pw) / (sd[j] * sd[k]);
      rho[j * M + k] = rho[k * M + j] = r;
    }
  }
}

double CorrelationTable::model_edf(std::size_t j, const ScatterWeights& w, double model_avar, double tau0) const {
  const double n = static_cast<double>(n_terms_[j]);
  const double m = static_cast<double>(m_[j]);
  const double norm = difference_norm(order_) * m * m * tau0 * tau0;
  const double var = covariance_sum(j, j, w, pair_weights(w.kernel)) / (n * n * norm * norm);
  GYRONOISE_EXPECTS(var > 0.0);
  return 2.0 * model_avar * model_avar / var;
}

ScatterWeights scatter_weights(const std::array<double, 5>& a, double tau0, double tau_max,
                               bool deterministic_ramp) {
  // a = squared coefficients in NoiseTerm order (Q, N, B, K, R); see the header.
  ScatterWeights w;
  w.kernel = {a[0], a[1] * tau0, a[2] * tau0 * tau0, a[3] * tau0 * tau0 * tau0};
  const bool noise = w.kernel[0] > 0.0 || w.kernel[1] > 0.0 || w.kernel[2] > 0.0 || w.kernel[3] > 0.0;
  if (deterministic_ramp && noise) {
    w.ramp = std::sqrt(a[4]) * tau0 * tau0;  // phase R t^2 / 2: second difference R (m tau0)^2
  } else {
    // The RW FM level with the ramp's Allan variance at tau_max (a ramp alone would
    // scatter nothing: its variance estimates would be exact).
    w.kernel[3] += 1.5 * a[4] * tau_max * tau0 * tau0 * tau0;
  }
  return w;
}

}  // namespace gyronoise::analysis::fit_detail
