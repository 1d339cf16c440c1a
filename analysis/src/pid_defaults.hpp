#pragma once
// Default gains and set-points of the PID-DAVAR law, one block per fluctuation index
// (docs/pid-davar.md, "Defaults"). Gains are in samples of window length per unit of the
// error e, applied once per analysis step (0.1 s by default).
//
// To be tuned by `gyronoise tune-pid ...` (docs/pid-tuning.md), which overwrites the
// numbers only. Until then these are HAND-CHOSEN values, from the arguments written in
// docs/pid-davar.md (the index's spread on a stationary window, the swing of the bounds,
// and the time the law should take to cross it), checked on the burst test of
// tests/analysis/test_davar_adaptive.cpp; they are not tuned against any truth.

namespace gyronoise::analysis::pid_defaults {

struct IndexDefaults {
  double kp;
  double ki;
  double kd;
  double set_point;
};

// noise_ratio: e = ln(AVAR(tau0) of the window / baseline) - set_point. The index's spread
// on a stationary window of L samples is about sqrt(3 / L) (0.055 at 1001, 0.032 at 3001);
// the set-point 0.2 (a 22 % rise in the noise level) sits beyond 3.6 of those spreads at the
// shortest window, so a quiet record lengthens the window (e about -0.2, Ki e = 4 samples
// per step) and a burst tripling the noise (index 2.2, e 2.0) shortens it by Kp * 2.0 = 600
// samples across its edge plus 40 per step inside it.
inline constexpr IndexDefaults kNoiseRatio{.kp = 300.0, .ki = 20.0, .kd = 0.0, .set_point = 0.2};

// kurtosis: e = |kurtosis - 3| - set_point (docs/pid-davar.md: vibration lowers the
// kurtosis, shocks and changes of level raise it). The sample kurtosis of n Gaussian
// samples spreads by sqrt(24 / n) (0.155 at 1001, 0.089 at 3001; mean departure 0.8 of
// that); the tolerated departure 0.25 is 1.6 spreads at the shortest window.
inline constexpr IndexDefaults kKurtosis{.kp = 100.0, .ki = 10.0, .kd = 0.0, .set_point = 0.25};

// paper (Eq. 26, sd - mean, in the record's own units): the set-point 0 is the paper's
// e(k) = eps_k as printed. The gains have the noise_ratio magnitudes; they can only be right
// for a record in units where the noise is of order 1, which is why this index is not the
// default (docs/pid-davar.md, "The indices").
inline constexpr IndexDefaults kPaper{.kp = 300.0, .ki = 20.0, .kd = 0.0, .set_point = 0.0};

}  // namespace gyronoise::analysis::pid_defaults
