#pragma once
// Covariance of the Allan-family variance estimates of ONE record at several averaging
// factors, under the five-term noise model. Used by the fit to turn its per-point
// weights into honest intervals: neighbouring taus of one record are strongly
// correlated (for the overlapping ADEV on an octave grid: about 0.4 for white PM,
// 0.5 for white FM, 0.7 for flicker FM and 0.9 for random-walk FM), so treating the
// points of a curve as independent makes intervals far too narrow.
//
// Model. An estimator at averaging factor m is the mean of n_m squared d-th differences
// z_m[i] = sum_p a_p x[i + p] of the phase x (d = 2: Allan, taps 1,-2,1 at 0, m, 2m;
// d = 3: Hadamard, taps 1,-3,3,-1). For Gaussian noise Cov(z^2, z'^2) = 2 Cov(z, z')^2,
// so
//   Cov(s_m, s_k) = 2 / (n_m n_k) * sum_L count(L) C(L)^2 / (norm_m norm_k),
//   C(L) = Cov(z_m[i], z_k[i + L]) = sum_{p,q} a_p b_q G(L + q - p),
// where G is the generalized autocovariance of phase (valid for filters that annihilate
// linear trends), and count(L) the number of index pairs at lag L. The noise terms are
// independent, so G = sum_t c_t^2 G_t, and Cov(s_m, s_k) is a quadratic form in the c_t^2
// whose coefficients (one per pair of terms) depend only on the estimator, N and the m's.
// These tables are computed once per (estimator, N, m list) and cached.
//
// Phase kernels per unit coefficient, lag h in samples (x in rad, tau0 in s):
//   white PM (Q):   G = Q^2 delta(h)                       (x = white angle error)
//   white FM (N):   G = -N^2 tau0 |h| / 2                  (x = random walk, var N^2 tau0 per step)
//   flicker FM (B): G = B^2 tau0^2 h^2 ln|h| / (2 pi)       (h^2 terms are annihilated)
//   RW FM (K):      G = K^2 tau0^3 |h|^3 / 12               (x = integrated Brownian rate)
// Each reproduces its IEEE Std 952 Allan variance exactly (3Q^2/tau^2, N^2/tau,
// (2 ln2/pi) B^2, K^2 tau/3); the flicker and RW FM kernels are those of C. A. Greenhall
// and W. J. Riley (PTTI 2003, eq. 7) up to normalisation.
//
// Rate ramp (analysis::RampModel). By default it is represented by the RW FM kernel with
// K_eq^2 = 1.5 R^2 tau_max, the RW FM level with the ramp's Allan variance at the
// largest tau (conservative: a random walk is not taken for a precise ramp). As a
// deterministic trend: a rate R t adds R t^2 / 2 to the phase, so every second
// difference at factor m gets the same constant d_m = R (m tau0)^2 (and third
// differences nothing). With z = d + e, e Gaussian, Cov(z^2, z'^2) = 2 C^2 + 4 d d' C, so
//   Cov(s_m, s_k) is proportional to 2 sum_L count(L) C(L)^2 + 4 d_m d_k sum_L count(L) C(L),
// the second sum linear in the c_t^2 (Var of the sum of the differences, which for the
// overlapping estimators telescopes to a few end terms but is not negligible at the
// largest m, where n_m is only about N / 2). A model with the ramp alone (no noise)
// would scatter nothing; it falls back to the RW FM equivalent.
//
// Estimators: exact for oadev and ohdev (overlapping, all index pairs counted);
// adev and hdev (non-overlapping) use count(L) exact on the diagonal and the uniform
// lattice approximation count = g sqrt(n_m n_k / (m k)) at lags in g Z, g = gcd(m, k),
// off it; mdev, tdev and totdev are approximated by the oadev structure at the same m
// (their correlations are of the same kind; stated in the README).
//
// Numerics: sums over lags run exactly over short pieces between the kinks of C (at
// L = p - q) and by Gauss-Legendre quadrature with the Euler-Maclaurin end correction on
// long ones (exact for the polynomial kernels up to O(1/length^2)); flicker tails are
// truncated at 64 filter spans (relative error < 1e-5). Tested against brute-force sums
// and Monte Carlo records (tests/analysis/test_fit_correlation.cpp).
// (No Eigen in this header: the tests include it without the analysis' private deps.)
#include <array>
#include <memory>
#include <span>
#include <vector>

#include "gyronoise/analysis/estimators.hpp"

namespace gyronoise::analysis::fit_detail {

/// Noise kernels of the correlation model, in NoiseTerm order without rate ramp.
enum class Kernel { white_pm, white_fm, flicker_fm, rw_fm };
inline constexpr int kKernels = 4;
inline constexpr int kKernelPairs = 10;  ///< unordered pairs (t <= u)

/// What the scatter depends on: the kernels' weights c_t^2 tau0^p_t (phase^2 per
/// kernel unit) and the ramp's second difference per m^2, R tau0^2 (rad).
struct ScatterWeights {
  std::array<double, kKernels> kernel{};
  double ramp = 0.0;
};

class CorrelationTable {
 public:
  /// Builds the tables for estimator e, n_phase_points N and ascending averaging
  /// factors m (each >= 1); n_terms[j] is the number of squared differences averaged at
  /// m[j] (> 0). Cost O(M^2) pair sums; use `cached` to share them.
  CorrelationTable(Estimator e, long n_phase_points, std::span<const long> m,
                   std::span<const long> n_terms);

  /// Shared, thread-safe cache of tables keyed by (e, N, m, n_terms).
  static std::shared_ptr<const CorrelationTable> cached(Estimator e, long n_phase_points,
                                                        std::span<const long> m,
                                                        std::span<const long> n_terms);

  std::size_t size() const { return m_.size(); }

  /// Correlation matrix (unit diagonal, row-major M x M, written to `rho` of size M^2)
  /// of the variance estimates for kernel weights from kernel_weights(). Requires a
  /// positive variance at every point (some weight > 0).
  void correlation(const ScatterWeights& weights, std::span<double> rho) const;

  /// The exact-model EDF 2 E[s]^2 / Var(s) of point j for the given weights, where
  /// E[s] is the model variance (used to cross-check the Greenhall-Riley EDF).
  double model_edf(std::size_t j, const ScatterWeights& weights, double model_avar, double tau0) const;



 private:
  Estimator estimator_;
  long n_phase_points_;
  std::vector<long> m_;
  std::vector<long> n_terms_;
  int order_ = 2;  ///< difference order d
  /// pair_[j * M + k][pair index] = sum_L count(L) C_t(L) C_u(L), j <= k.
  std::vector<std::array<double, kKernelPairs>> pair_;
  /// linear_[j * M + k][t] = sum_L count(L) C_t(L) (the ramp's cross term).
  std::vector<std::array<double, kKernels>> linear_;
  /// Unnormalised Cov(s_j, s_k): 2 sum count C^2 + 4 d_j d_k sum count C.
  double covariance_sum(std::size_t j, std::size_t k, const ScatterWeights& w,
                        const std::array<double, kKernelPairs>& pair_weights) const;
};

/// Kernel weights c_t^2 tau0^p_t and the ramp's R tau0^2 for coefficients c (SI: Q, N,
/// B, K, R). The ramp is folded into RW FM at tau_max unless deterministic_ramp (and
/// some noise is present): see above and analysis::RampModel.
ScatterWeights scatter_weights(const std::array<double, 5>& squared_coefficients, double tau0,
                               double tau_max, bool deterministic_ramp);

/// Index of the unordered kernel pair (t, u) in the tables.
int kernel_pair_index(int t, int u);

}  // namespace gyronoise::analysis::fit_detail
