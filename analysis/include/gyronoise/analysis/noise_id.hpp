#pragma once
// Power-law noise identification by the lag-1 autocorrelation method
// (W. J. Riley and C. A. Greenhall, "Power law noise identification using the lag 1
// autocorrelation", 18th EFTF, 2004), as Stable32 uses it for its Alpha column.
// alpha is the exponent of the frequency PSD S_y(f) ~ f^alpha:
//   +2 white PM, +1 flicker PM, 0 white FM, -1 flicker FM, -2 random-walk FM.
// For gyros: 0 = angle random walk, -1 = bias instability, -2 = rate random walk,
// +2 = quantization (white angle noise).
//
// The procedure (it reproduces every Alpha of Stable32 1.60's octave tables of PHASE.DAT
// for all seven estimators and of its pink-noise OADEV table, and of its all-tau
// tables but for one TOTDEV stretch, see 3.):
//  1. Lag-1 method, when the record holds at least 30 tau-averages (floor((N-1)/m)):
//     on the phase decimated by m, z = x[0], x[m], x[2m], ..., less its least-squares
//     quadratic (frequency offset and drift are not noise), compute the lag-1
//     autocorrelation r1 and delta = r1 / (1 + r1); while delta >= 0.25 and fewer than
//     dmax differences were taken (dmax = 2 Allan family and totdev, 3 Hadamard),
//     difference z and repeat; then alpha = 2 - round(2 delta) - 2 d (d differences),
//     clamped to the estimator's range.
//  2. Otherwise the B1 bias ratio (Barnes 1969, as given in NIST SP 1065): B1 = the sample
//     variance of the floor((N-1)/m) non-overlapped tau-averages of frequency over the
//     non-overlapped Allan variance at m, against the expectation
//     B1(n, mu) = n (1 - n^mu) / (2 (n - 1) (1 - 2^mu)) for mu = -2, -1, 0, 1
//     (alpha = PM, 0, -1, -2), with decision boundaries at the geometric means of
//     adjacent expectations. Stable32 evaluates B1(n, mu) at n = the estimator's term
//     count (its "#" column, term_count()), not at the number of averages: that is what
//     its overlapped tables require (it makes B1 read random-walk FM as flicker FM for
//     the overlapped estimators far more often than n would). PM is split by R(n) = MVAR/AVAR against
//     1/m (white PM) and 3 ln(256/27) / (2 (1.038 + 3 ln(pi m))) (flicker PM, f_h =
//     1/(2 tau0)), boundary at their geometric mean (from the AVAR and MVAR power-law
//     responses of IEEE Std 1139 / NIST SP 1065).
//     AVAR does not converge for alpha <= -3, so B1 never returns those.
//  3. B1 is used only while 2m <= max_averaging_factor(e, N) (for totdev: that of
//     oadev, whose noise identification Stable32's TOTDEV tables share), i.e. while at
//     least twice the estimator's minimum number of tau-averages remain; beyond, the
//     caller's fallback_alpha (in a run: the previous point's alpha) is returned.
//     This is Stable32's behaviour as read off its tables: it reproduces every octave
//     table and every all-tau table but one stretch of the TOTDEV all-tau table
//     (m = 149..239 of 1001 points, where Stable32 still used B1 although its octave
//     TOTDEV run did not at m = 128: no rule of m and N alone reproduces both).
// The engine's default (identify_alphas_carried below) uses this procedure only where
// at least kTrustedAverages tau-averages remain and carries the shorter taus' alpha
// beyond; Stable32's per-tau use of it is NoiseIdPolicy::Mode::stable32 (allan.hpp).
// Caveat (shared with Stable32): on tau-averaged flicker noise the lag-1 rule is biased,
// because decimated continuous flicker is not the discrete fractionally integrated noise
// it assumes -- Stable32's pink-FM table reads alpha = -2 at m = 2..32, and simulated
// flicker FM is read as -2 in 10-40 % of records at m = 4..16 (test_noise_id.cpp). For a
// gyro: bias instability can be reported as rate random walk; a fit should iterate on
// its model's own alpha (NoiseIdPolicy::per_tau) rather than trust these.
#include <span>
#include <vector>

#include "gyronoise/analysis/estimators.hpp"

namespace gyronoise::analysis {

/// Which rule decided an alpha.
enum class NoiseIdMethod {
  lag1_autocorrelation,  ///< Riley & Greenhall 2004
  b1_ratio,              ///< B1 bias ratio (an FM noise)
  b1_ratio_rn,           ///< B1 said PM; R(n) = MVAR/AVAR chose white or flicker PM
  fallback,              ///< neither applies: fallback_alpha returned
};

struct NoiseIdResult {
  int alpha = 0;
  NoiseIdMethod method = NoiseIdMethod::fallback;
  double statistic = 0.0;  ///< delta (lag-1), B1, or R(n) (b1_ratio_rn); 0 for fallback
  int differences = 0;     ///< lag-1: number of differences d taken
};

/// Identifies alpha at averaging factor m from phase data x (any unit; the rule is
/// scale-free), for estimator e (which sets the differencing limit: 2 for the Allan
/// family and totdev, 3 for Hadamard, and the B1 limit). Returns a value in [-2, 2]
/// (or [-4, 2] for Hadamard) rounded as Stable32 does. When too few points remain for
/// the lag-1 method it falls back as Stable32 does (the B1 bias ratio); `fallback_alpha`
/// is returned only if neither method applies (or if the data are constant).
/// Precondition: m >= 1.
int identify_alpha(std::span<const double> x, long m, Estimator e, int fallback_alpha = 0);

/// As identify_alpha, also reporting the method and its statistic.
NoiseIdResult identify_noise(std::span<const double> x, long m, Estimator e,
                             int fallback_alpha = 0);

/// Fewest tau-averages (floor((N-1)/m)) at which identify_noise's reading is trusted on
/// its own by identify_alphas_carried. At 128 averages simulated white FM is misread in
/// 3 % of 8192-sample records, at 64 in 10 %, at 32 in 24 % (docs/validation.md,
/// "Allan intervals at every tau").
inline constexpr long kTrustedAverages = 128;

/// The engine's default noise types (NoiseIdPolicy::Mode::automatic), one per factor of
/// ms (ascending): where at least kTrustedAverages tau-averages remain, identify_noise's
/// own reading; at longer taus the reading carried over from shorter ones, as
///   alpha(m) = min(identify_noise(x, m, e, a), a),  a = alpha(the largest power of two < m),
/// computed along the octave ladder whatever the grid (so a listed tau gets the alpha it
/// has on the octave grid). Why a minimum: in a sum of power-law noises the dominant
/// term's alpha can only fall as tau grows (a term in f^alpha contributes ~ tau^(-1-alpha)
/// to the Allan variance, or tau^-2 for the PM noises), so a higher reading at a tau with
/// few averages is the identifier's noise; such misreadings of white FM as PM, and of
/// random-walk FM as flicker or white FM by B1, raised the EDF exactly in the records
/// whose estimate was off, and the 68.3 % intervals covered in only 59-67 % of them at
/// m >= N/32. Band-limited noise (Gauss-Markov) whose alpha does rise with tau gets the
/// lower alpha, i.e. a smaller EDF: a wider interval, never a narrower one.
std::vector<int> identify_alphas_carried(std::span<const double> x, std::span<const long> ms,
                                         Estimator e);

}  // namespace gyronoise::analysis
