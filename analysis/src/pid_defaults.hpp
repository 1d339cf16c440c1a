#pragma once
// Default gains and set-points of the PID-DAVAR law, one block per fluctuation index
// (docs/pid-davar.md, "Defaults"). Gains are in samples of window length per unit of the
// error e, applied once per analysis step (0.1 s by default).
//
// TUNED with NLopt against the simulator's truth on the training scenarios
// scenarios/training/*.yaml (never scored), by the command of docs/pid-tuning.md s.4:
//   gyronoise tune-pid --index all --scenarios scenarios/training/*.yaml
//     --held-out scenarios/pid_davar_paper_vibration.yaml --fixed 10,20,30
// (defaults --trials 3 --seed 20261222 --max-factor 256 --max-evaluations 240; gains and
// set-point searched from the hand-chosen values of docs/pid-davar.md). The objective is
// the mean squared log error of the DAVAR surface at octave taus to 256 samples against
// the truth at each analysis time (docs/pid-tuning.md s.2); each line below gives it for
// the hand-chosen start and the tuned values, on the training set and on the scored
// paper scenario, which the tuning did not see. tests/regression/
// test_pid_tuning_reproduce.cpp re-runs the tuning and checks these numbers.

namespace gyronoise::analysis::pid_defaults {

struct IndexDefaults {
  double kp;
  double ki;
  double kd;
  double set_point;
};

// noise_ratio: e = ln(AVAR(tau0) of the window / baseline) - set_point. Hand-chosen start
// {300, 20, 0, 0.2}. Tuned: mostly integral action, the set-point a 7 % rise of the noise:
// on a quiet record Ki e = -60 samples per step (the window grows back from 1001 to 3001 in
// about 3.5 s); a burst tripling the noise (index 2.2) takes it to its lower bound in a step.
// Objective: training 0.1115 -> 0.08978, paper scenario 0.08955 -> 0.07605 (a fixed 10 s /
// 20 s / 30 s window: 0.1277 / 0.139 / 0.1831 training, 0.1239 / 0.1082 / 0.1346 paper).
inline constexpr IndexDefaults kNoiseRatio{.kp = 12.0994, .ki = 850.426, .kd = 5.0131, .set_point = 0.0712171};

// kurtosis: e = |kurtosis - 3| - set_point (docs/pid-davar.md: vibration lowers the
// kurtosis, shocks and changes of level raise it). Hand-chosen start {100, 10, 0, 0.25}.
// Tuned: mostly integral action, the tolerated departure 0.31 (2 spreads sqrt(24 / n) of
// the sample kurtosis at 1001 samples). Objective: training 0.09512 -> 0.07885, paper
// scenario 0.08513 -> 0.0718, the best of the three indices on both.
inline constexpr IndexDefaults kKurtosis{.kp = 1.06143, .ki = 153.641, .kd = 1.11774, .set_point = 0.311827};

// paper (Eq. 26, sd - mean, in the record's own units): hand-chosen start {300, 20, 0, 0}, the
// paper's e(k) = eps_k as printed. Tuned in rad/s (the simulator's records): proportional
// action, the window following L0 - Kp (e - e0); the set-point hardly matters (e stays
// positive on a zero-mean gyro and the integral term moves the window by 0.06 samples per
// step). Its gains hold only for records in rad/s, which is why this index is not the
// default (docs/pid-davar.md, "The indices"). Objective: training 0.1745 -> 0.1153, paper
// scenario 0.1225 -> 0.1042.
inline constexpr IndexDefaults kPaper{.kp = 58173.8, .ki = 0.237238, .kd = 889.808, .set_point = -0.239275};

}  // namespace gyronoise::analysis::pid_defaults
