#pragma once
// The noise type (alpha) behind each DAVAR point, chosen exactly as allan() chooses it on
// the window's own phase (NoiseIdPolicy: automatic, stable32, fixed). Internal to the
// DAVAR engine (davar.cpp); docs/davar-noise-id.md, "Noise types per window".
#include <cstddef>
#include <span>
#include <vector>

#include "gyronoise/analysis/allan.hpp"
#include "gyronoise/analysis/davar.hpp"

namespace gyronoise::analysis::detail {

/// For window k, the factors ms[0 .. first_point[k + 1] - first_point[k]) (a prefix of the
/// ascending ms: the window's own grid); the result holds one alpha per point in the
/// surface's layout, result[first_point[k] + j] for window k and factor ms[j].
/// The fast path: O(1) per (window, factor) for the lag-1 and B1 readings, from running
/// sums over the phase (one sweep per factor, every difference order at once); the R(n)
/// readings (B1 said PM) and any reading it cannot vouch for come from identify_noise on
/// the window. Equal to window_alphas_reference on every point but where a lag-1 or B1
/// statistic lies within rounding of a decision boundary. `threads` in [1, 256]; the result is the same
/// for every value. Preconditions: every window lies in `phase`; ms ascending, >= 1.
std::vector<int> window_alphas(std::span<const double> phase, std::span<const DavarWindow> windows,
                               std::span<const long> ms, std::span<const std::size_t> first_point,
                               Estimator e, const NoiseIdPolicy& policy, int threads);

/// The reference: identify_alphas_carried (automatic), identify_noise tau by tau with the
/// previous alpha as fallback (stable32), or the fixed alpha, on each window's phase slice.
std::vector<int> window_alphas_reference(std::span<const double> phase,
                                         std::span<const DavarWindow> windows,
                                         std::span<const long> ms,
                                         std::span<const std::size_t> first_point, Estimator e,
                                         const NoiseIdPolicy& policy);

/// The R(n) ratio MVAR / AVAR (non-overlapped) of window w at factor m as the fast path
/// reads it from running sums over the record's phase, and its rounding bound relative to
/// the reference's mvar() / avar() on the window (for the precision tests); ratio NaN
/// where a sum is not positive. Preconditions: w lies in `phase`, one MVAR term at least.
struct WindowRnRatio {
  double ratio = 0.0;
  double bound = 0.0;
};
WindowRnRatio window_rn_ratio(std::span<const double> phase, const DavarWindow& w, long m);

/// The lag-1 statistic delta of window w at factor m (the lag-1 method must apply:
/// length / m >= 30), orders d = 0 .. dmax, as the fast path computes it: in
/// double-double, and in double with its error bound (for the precision tests).
struct WindowLag1Delta {
  double precise = 0.0;
  double quick = 0.0;
  double quick_error = 0.0;
};
std::vector<WindowLag1Delta> window_lag1_deltas(std::span<const double> phase, const DavarWindow& w,
                                                long m, Estimator e);

}  // namespace gyronoise::analysis::detail
