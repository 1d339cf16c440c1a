#pragma once
// The Allan-family estimators, on phase data x[0..N-1] with sample interval tau0 and
// averaging factor m (tau = m tau0). Results are variances in (phase unit / s)^2, i.e.
// in the squared rate unit of the record; TVAR is in the squared phase unit.
//
// Formulas (NIST SP 1065, W. J. Riley 2008, section 5; IEEE Std 1139-2008):
//   avar   (5.2)  non-overlapping: x decimated by m, sum (x[i+2]-2x[i+1]+x[i])^2 / (2 tau^2 (n-2))
//                 == the seed paper's Eqs. (1)-(2) on cluster means of rate data
//   oavar  (5.4)  sum_{i=0}^{N-2m-1} (x[i+2m]-2x[i+m]+x[i])^2 / (2 tau^2 (N-2m))
//   mvar   (5.9)  sum_j (sum_{i=j}^{j+m-1} (x[i+2m]-2x[i+m]+x[i]))^2 / (2 m^2 tau^2 (N-3m+1))
//   tvar   (5.11) tau^2 / 3 * mvar
//   hvar   (5.13) non-overlapping third differences of x decimated by m / (6 tau^2 (n-3))
//   ohvar  (5.15) sum_{i=0}^{N-3m-1} (x[i+3m]-3x[i+2m]+3x[i+m]-x[i])^2 / (6 tau^2 (N-3m))
//   totvar (5.22) sum_{i=1}^{N-2} (x*[i-m]-2x[i]+x*[i+m])^2 / (2 tau^2 (N-2)), x* the
//                 record extended by reflection at both ends: x*[-j] = 2x[0]-x[j],
//                 x*[N-1+j] = 2x[N-1]-x[N-1-j] (indexed virtually, never copied)
// n = floor((N-1)/m) + 1 is the number of decimated points. Every function is O(N)
// per m, allocates nothing of the record's size, never accumulates in float, and sums
// in fixed chunks of 4096 terms (8 interleaved accumulators each) combined in chunk
// order, so results are bit-identical for any thread count. MVAR keeps its inner sum
// as a running sum (updated by the third difference), restarted directly at the start
// of each fixed segment of max(4096, m rounded up to 4096) terms.
//
// A result that is not finite (NaN or infinity in x, or overflow) throws InputError.
#include <span>
#include <string_view>
#include <vector>

namespace gyronoise::analysis {

enum class Estimator { adev, oadev, mdev, tdev, hdev, ohdev, totdev };

inline constexpr Estimator kAllEstimators[] = {Estimator::adev,  Estimator::oadev,
                                               Estimator::mdev,  Estimator::tdev,
                                               Estimator::hdev,  Estimator::ohdev,
                                               Estimator::totdev};

/// A variance of finite differences of phase as Greenhall & Riley (PTTI 2003) describe
/// it, which is what its EDF depends on (edf.hpp, greenhall_edf).
struct FiniteDifference {
  int order = 2;             ///< d: 1 first difference, 2 Allan type, 3 Hadamard type
  bool modified = false;     ///< phase averaged over tau (F = 1) rather than sampled (F = m)
  bool overlapping = true;   ///< terms at stride tau0 (S = m) rather than tau (S = 1)
};

/// Which EDF formula an estimator takes (edf.hpp).
enum class EdfFamily {
  greenhall,  ///< Greenhall & Riley 2003 from the estimator's FiniteDifference
  total,      ///< TOTDEV: NIST SP 1065 Table 11 (b N/m - c) for the FM noises
};

/// Everything the layers ask about an estimator, answered by one table
/// (estimators.cpp): ask traits(e) rather than comparing estimators by hand.
struct EstimatorTraits {
  Estimator estimator;
  std::string_view name;        ///< "oadev"
  std::string_view title;       ///< "overlapping Allan deviation"
  FiniteDifference difference;  ///< order 2 (Allan type) or 3 (Hadamard type), modified, overlap
  long stop_divisor;            ///< k of Stable32's stop rule m <= (N-2)/k (max_averaging_factor)
  int min_alpha;                ///< lowest power-law alpha it measures (noise id, EDF)
  int max_alpha;                ///< highest (white PM, +2, for all)
  EdfFamily edf_family;
  bool time_deviation;          ///< its result is a phase (angle) deviation: TDEV
};

/// The traits of e (a reference into a static table).
const EstimatorTraits& traits(Estimator e);

/// "adev", "oadev", ...; parse throws InputError naming the value and the choices.
std::string_view name(Estimator e);
Estimator parse_estimator(std::string_view text);
/// Parses "oadev,mdev" into a list (no duplicates).
std::vector<Estimator> parse_estimators(std::string_view comma_separated);
/// Human title, e.g. "overlapping Allan deviation".
std::string_view title(Estimator e);
/// True for TDEV, whose result is a phase (angle) deviation rather than a rate one.
bool is_time_deviation(Estimator e);

/// A variance with the number of terms averaged (Stable32's "#" column).
struct VarianceEstimate {
  double variance = 0.0;
  long n_terms = 0;
};

VarianceEstimate avar(std::span<const double> x, double tau0, long m);
VarianceEstimate oavar(std::span<const double> x, double tau0, long m);
VarianceEstimate mvar(std::span<const double> x, double tau0, long m);
VarianceEstimate tvar(std::span<const double> x, double tau0, long m);
VarianceEstimate hvar(std::span<const double> x, double tau0, long m);
VarianceEstimate ohvar(std::span<const double> x, double tau0, long m);
VarianceEstimate totvar(std::span<const double> x, double tau0, long m);

/// Dispatch by estimator. Preconditions (GYRONOISE_EXPECTS): tau0 > 0 and finite,
/// m >= 1 and term_count(e, x.size(), m) >= 1. Generated grids keep m <=
/// max_averaging_factor(e, x.size()); listed taus go up to largest_defined_factor (NIST's
/// NBS14 10-point set is published at m = 2, beyond Stable32's stop for adev and hdev).
/// The per-estimator functions above have the same preconditions.
VarianceEstimate variance(Estimator e, std::span<const double> x, double tau0, long m);

/// Stable32's "#" column: the number of terms estimator e averages at factor m on
/// N phase points; 0 when m < 1 or when no term fits.
///   adev n-2, oadev N-2m, mdev/tdev N-3m+1, hdev n-3, ohdev N-3m,
///   totdev N-2 (for 2m <= N-1), with n = floor((N-1)/m) + 1.
long term_count(Estimator e, long n_phase_points, long m);

/// Stable32's largest averaging factor for N phase points: the largest m with
/// k m < N - 1, i.e. floor((N-2)/k), with k = 5 (adev, hdev), 4 (oadev, mdev, tdev,
/// ohdev), 2 (totdev): "N/5, N/4, N/2" counted on the N-1 frequency intervals, strict.
/// (Stable32's PHASE.DAT ADEV table, N = 1001, stops at m = 197 although m = 200 is on
/// its grid, which rules out floor(N/5) = 200.) Such an m always leaves terms
/// (term_count >= 1). 0 when no factor fits (N < k + 2, e.g. adev on 3 points).
long max_averaging_factor(Estimator e, long n_phase_points);

/// The largest averaging factor at which estimator e is defined on N phase points: the
/// largest m leaving at least two terms for the non-overlapping estimators (adev, hdev,
/// whose single term would be one difference of the decimated record) and at least one
/// for the others (term_count). Generated grids stop at max_averaging_factor (Stable32's
/// rule); an explicitly listed tau is computed up to this factor (tau_grid.hpp). 0 when
/// none fits. E.g. N = 10 (NBS14): adev 3, oadev 4, mdev 3, tdev 3, hdev 2, ohdev 3,
/// totdev 4.
long largest_defined_factor(Estimator e, long n_phase_points);

/// The fewest phase points estimator e can analyse: k + 2 (max_averaging_factor >= 1),
/// i.e. 7 for adev and hdev, 6 for oadev, mdev, tdev and ohdev, 4 for totdev. A record
/// of M rate samples gives M + 1 phase points, one of M angle samples M.
long minimum_phase_points(Estimator e);

/// Options of the batch function `variances`.
struct BatchOptions {
  /// Worker threads, >= 1 (default 1). Results are bit-identical for every value.
  /// Two threads help when both cores are free (the blocked OADEV pass is about half
  /// compute); on a loaded machine one is as fast.
  int threads = 1;
  /// Throws InputError (key "threads") if threads < 1 or > 256.
  void validate() const;
};

/// Estimator e at every averaging factor in ms (any order, repeats allowed; each must
/// satisfy the preconditions of `variance`). Result i belongs to ms[i] and is
/// bit-identical to variance(e, x, tau0, ms[i]). For oadev and ohdev every factor is
/// evaluated in one cache-blocked pass over x: each 4096-term chunk is computed for
/// all m while that part of x is in cache, and runs of doubling factors (m, 2m, 4m,
/// 8m, as on an octave grid) share their loads. An octave OADEV of 1e7 points then
/// costs about as much as 2-3 single passes instead of 22 (bench/bench_allan.cpp).
/// The other estimators run one O(N) pass per m. Chunks are spread over
/// options.threads threads. Throws InputError for a bad options.threads.
std::vector<VarianceEstimate> variances(Estimator e, std::span<const double> x, double tau0,
                                        std::span<const long> ms,
                                        const BatchOptions& options = {});

}  // namespace gyronoise::analysis
