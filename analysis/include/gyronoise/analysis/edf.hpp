#pragma once
// Equivalent degrees of freedom and confidence intervals.
// EDF: C. A. Greenhall and W. J. Riley, "Uncertainty of stability variances based on
// finite differences", 35th PTTI, 2003 (the algorithm Stable32 uses) for adev, oadev,
// mdev, tdev, hdev, ohdev; totdev from NIST SP 1065 Table 11 (Howe's b(T/tau) - c form).
// Interval (NIST SP 1065 eq. 5.46):
//   nu s^2 / chi2_{1-p/2}(nu) <= sigma^2 <= nu s^2 / chi2_{p/2}(nu),  p = 1 - confidence,
// with chi-square quantiles from Boost.Math.
#include "gyronoise/analysis/estimators.hpp"

namespace gyronoise::analysis {

/// The phase model behind the EDF of the FM noises (alpha <= 0) at small m.
///  stable32:      [GR03] exactly: the unmodified variances take phase averaged over
///                 tau0 (F = m) while m (d + 1) <= 100, the modified ones a continuous
///                 average over tau (F = 1). Reproduces Stable32's bounds.
///  sampled_phase: point samples of phase (F = infinity; the modified filter as the mean
///                 of m samples), which is what integrating rate samples gives. Exact for
///                 such records: for white FM OADEV on 1025 points the EDF at m = 1 is
///                 682 (Stable32: 801), at m = 4 it is 354 (Stable32: 314). Identical
///                 to stable32 for m >= 34 (unmodified) and for the PM noises.
enum class EdfModel { stable32, sampled_phase };

/// EDF of estimator e at averaging factor m on N phase points for power-law noise alpha
/// (S_y(f) ~ f^alpha: +2 white PM ... -2 random-walk FM; down to -4 for hdev/ohdev).
/// adev: d = 2 unmodified non-overlapped; oadev: d = 2 overlapped; mdev, tdev: d = 2
/// modified overlapped; hdev/ohdev: d = 3 non-overlapped/overlapped; totdev: SP 1065
/// Table 11 (b N/m - c) for alpha <= 0, the oadev EDF for the PM noises.
/// Preconditions: m >= 1 and term_count(e, N, m) >= 1. Throws std::logic_error for an
/// alpha the estimator cannot measure (e.g. alpha < -2 for the Allan family). Always
/// finite and > 0.
double edf(Estimator e, int alpha, long m, long n_phase_points);

/// As above under the given phase model (the overload above is EdfModel::stable32).
double edf(Estimator e, int alpha, long m, long n_phase_points, EdfModel model);

/// The Greenhall-Riley algorithm for a general finite-difference variance, described
/// by `difference` (estimators.hpp): its order d (1 first difference, 2 Allan,
/// 3 Hadamard), `modified` (phase averaged over tau, F = 1) or not (F = m),
/// `overlapping` (stride tau0, S = m) or not (stride tau, S = 1); e.g.
/// greenhall_edf(alpha, {.order = 2, .modified = false, .overlapping = true}, m, n) for
/// OADEV, or traits(e).difference for estimator e. Requires 2 >= alpha > 1 - 2d and
/// N >= m (d + 1/F) phase points.
/// Follows the paper's case split (J_max = 100, Tables 1-3) so that it reproduces
/// Stable32 (model stable32); the white-PM unmodified case is exact in closed form for
/// every r.
double greenhall_edf(int alpha, FiniteDifference difference, long m, long n_phase_points,
                     EdfModel model = EdfModel::stable32);

struct Interval {
  double low = 0.0;
  double high = 0.0;
};

/// The usable range of confidence levels, [1e-6, 1 - 1e-9] (what every --confidence
/// accepts). Every EDF the engine computes is >= 1: a mean of squared Gaussian
/// differences of one variance has nu = 2 E^2 / Var >= 1 (Cauchy-Schwarz), and TOTDEV's
/// b N/m - c is >= 1.5 at its largest m. For nu >= 1 and a confidence in this range both
/// chi-square quantiles are finite and > 0 (at nu = 1, 1 - 1e-9: chi2_{p/2} = 3.9e-19,
/// an upper bound 1.6e9 times the deviation); below 1e-6 the interval has no width
/// worth printing, and past 1 - 1e-9 its upper end grows without use (tested at both
/// ends for nu from 1 to 1e12 in tests/analysis/test_edf.cpp).
inline constexpr double kMinConfidence = 1e-6;
inline constexpr double kMaxConfidence = 1.0 - 1e-9;

/// Two-sided interval on a DEVIATION (not variance) with EDF nu > 0 at `confidence`
/// in (0, 1), e.g. 0.683 for Stable32's default. Throws InputError (key "confidence")
/// for a confidence outside (0, 1), and InputError (key "edf") when an EDF below 1
/// (only a curve file can state one) leaves the upper bound beyond the range of a
/// double. low <= deviation <= high. Never throws from Boost.Math: the upper quantile
/// is taken as a complement (1 - p/2 would round to 1 near confidence 1), and past
/// nu = 1e8 (where Boost's series stop converging, e.g. at 1e12) both quantiles come
/// from the Wilson-Hilferty cube, exact there to 6e-12 relative.
Interval deviation_interval(double deviation, double nu, double confidence);

}  // namespace gyronoise::analysis
