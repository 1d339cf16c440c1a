#pragma once
// PID-DAVAR (the seed paper, section 4): a window length moved at every analysis step by
// an incremental PID law (its Eq. 25) driven by a fluctuation index of the current window.
// The paper gives no gains, set-point, bounds, initial length or step; each choice here is
// named, justified and configurable (docs/pid-davar.md), and the shipped gains come from
// the tuning documented there (docs/pid-tuning.md).
//
// Per analysis step k = 0, 1, ... at analysis sample c_k = c_0 + k * step
// (docs/pid-davar.md, "One step"):
//   1. the current window: length L_{k-1} (L_{-1} = L0) placed at c_k;
//   2. index(k) of the current window's samples, from running sums;
//   3. e(k) = index(k) - set_point (kurtosis: |index(k) - 3| - set_point, see below);
//   4. Du(k) = Kp (e(k) - e(k-1)) + Ki e(k) + Kd (e(k) - 2 e(k-1) + e(k-2)), e(-1) = e(-2) = 0
//      (the paper's eps_0 = 0);
//   5. u_k = clamp(u_{k-1} - Du(k), min, max), u_{-1} = L0: more fluctuation, shorter window;
//   6. L_k = the odd integer nearest u_k; the DAVAR window at c_k has length L_k.
// The continuous state u keeps increments smaller than one sample (the integral action of
// a quiet record) instead of rounding them away; clamping the state is the anti-windup.
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "gyronoise/analysis/davar.hpp"
#include "gyronoise/core/error.hpp"

namespace gyronoise::analysis {

/// The fluctuation index of a window's samples (rate samples, or the rate of an angle record).
enum class FluctuationIndex {
  paper,     ///< Eq. 26 as printed: standard deviation (n - 1) minus mean (neither bias- nor scale-invariant)
  /// the fourth standardised moment m4 / m2^2 (3 for Gaussian noise), what the seed's results
  /// (Figure 6) use. Shocks raise it, but a sinusoidal vibration LOWERS it (a sinusoid alone
  /// has 1.5), so the law is driven by the departure |kurtosis - 3| (docs/pid-davar.md).
  kurtosis,
  /// this project's index: ln(AVAR(tau0) of the window / the record's baseline), AVAR(tau0)
  /// = half the mean squared first difference; the baseline is the median of the same
  /// statistic over the record's non-overlapping blocks of min_length samples. Invariant to the
  /// gyro's bias and scale; 0 where the window is as noisy as the record is typically.
  noise_ratio,
};
std::string_view name(FluctuationIndex i);                     ///< "paper", "kurtosis", "noise-ratio"
FluctuationIndex parse_fluctuation_index(std::string_view text);  ///< throws InputError

/// Gains of the incremental law, in samples of window length per unit of the error e.
struct PidGains {
  double kp = 0.0;
  double ki = 0.0;
  double kd = 0.0;
};

/// The gains' text form "KP,KI,KD" (`gyronoise davar --pid`, the Python pid string): three
/// finite decimal numbers. Throws InputError naming `where` with the whole text when it
/// does not hold three items, or with the item that is not a finite number.
PidGains parse_pid_gains(std::string_view text, const ErrorContext& where);
/// One gain's text (an item of parse_pid_gains, a string in Python's tuple form): a decimal
/// number (std::from_chars, no sign '+', no spaces), finite. Throws InputError naming `where`.
double parse_pid_gain(std::string_view text, const ErrorContext& where);
/// A gain given as a number: throws InputError naming `where` and the value when it is
/// not finite (the rule parse_pid_gain applies to text).
void check_pid_gain(double gain, const ErrorContext& where);

/// An empty field takes its default (docs/pid-davar.md, "Defaults"); a given one is checked.
struct AdaptiveWindowOptions {
  /// Default noise_ratio: the one index invariant to bias and scale.
  FluctuationIndex index = FluctuationIndex::noise_ratio;
  /// Default: default_gains(index), hand-chosen until tuned (analysis/src/pid_defaults.hpp:
  /// at 100 Hz the window is at its shortest by the time the analysis time reaches a burst
  /// that triples the noise, and back at its longest about 50 s after the burst).
  std::optional<PidGains> gains;
  /// In the units of e: the index's units; for kurtosis the tolerated departure
  /// |kurtosis - 3|. Default: default_set_point(index), a few spreads of the index on a
  /// stationary window above its typical value (the paper index: 0, as printed).
  std::optional<double> set_point;
  /// L0, sample intervals, odd. Default: max_length (start long: a record is quiet until
  /// its index says otherwise).
  std::optional<long> initial_length;
  /// Bounds, odd, 3 <= min <= L0 <= max; defaults 10 s and 30 s (the seed's 1001 and 3001 at
  /// 100 Hz), widened to include a given L0, cut to the record.
  std::optional<long> min_length;
  std::optional<long> max_length;
  /// Samples between analysis times, >= 1. Default 0.1 s: consecutive windows share more
  /// than 99 % of their samples, a finer step adds little.
  std::optional<long> step;
  /// Default inside: every window centred on its analysis time (docs/pid-davar.md, "Ends").
  WindowPlacement placement = WindowPlacement::inside;
  /// Throws InputError naming the option ("gains", "set_point", "window_bounds", "step",
  /// "initial_length") and the value: gains not finite, an even bound, min > max, ...
  void validate() const;
};

PidGains default_gains(FluctuationIndex i);
double default_set_point(FluctuationIndex i);
/// The options with every empty field filled for a record of n_intervals samples at tau0
/// (docs/pid-davar.md); the result passes validate(). Throws InputError when a given
/// length does not fit the record or the given values contradict each other.
AdaptiveWindowOptions resolved(AdaptiveWindowOptions options, long n_intervals, double tau0);

/// The law of resolved options in words, the "rule" the CLI's and Python's outputs state:
/// "adaptive (PID-DAVAR, index kurtosis, gains 20, 400, 0, set-point 0.3, L0 3001, bounds
/// 1001 .. 3001 samples)".
std::string describe_law(const AdaptiveWindowOptions& resolved);

/// The window chosen at each analysis time and the index that moved it.
struct AdaptiveTrace {
  std::vector<DavarWindow> windows;  ///< the DAVAR window at each analysis time (length L_k)
  /// The current window the index was computed on (length L_{k-1} placed at the same time).
  std::vector<DavarWindow> index_windows;
  std::vector<double> index;  ///< the fluctuation index of index_windows[k]
  AdaptiveWindowOptions options;  ///< as resolved() filled them
  double baseline = 0.0;  ///< noise_ratio: the record's baseline AVAR(tau0) (squared rate units); else 0
};

/// Runs the PID law over the record's samples (rate samples; for an angle record, its
/// first differences over tau0). From running sums (compensated, recentred when the
/// window's mean drifts): the work per step is the samples entering and leaving the window.
/// Placement (docs/pid-davar.md, "Ends of the record"): inside, analysis times from
/// (L0 - 1) / 2 while a window of min_length fits, a longer window clamped to the longest
/// odd one centred there; shifted, every step from sample 0 to the last, windows moved
/// inwards. The windows feed davar() (davar.hpp) unchanged.
/// Throws InputError when the options are invalid, the record is shorter than the
/// initial window, or a window (kurtosis, noise_ratio) or the baseline does not vary.
AdaptiveTrace adaptive_windows(std::span<const double> samples, double tau0,
                               const AdaptiveWindowOptions& options);

/// The index of fixed windows of one length (fixed_windows' output for that length, step
/// and placement): the law with zero gains and L0 = min = max = length is exactly a fixed
/// window and gives the index from running sums; where its windows are not these (another
/// placement rule), each window's index is computed directly. The one home of the rule
/// for `gyronoise davar` and the Python module. Throws InputError as adaptive_windows.
std::vector<double> fixed_window_index(std::span<const double> samples, double tau0,
                                       const std::vector<DavarWindow>& windows, FluctuationIndex index,
                                       long length, long step, WindowPlacement placement);

/// The rate samples an angle record's index is computed on: its first differences over
/// tau0 (empty for fewer than two readings).
std::vector<double> angle_rate_samples(std::span<const double> angle, double tau0);

/// The noise_ratio baseline: the median, over the non-overlapping blocks of block_length
/// samples (the remainder dropped), of each block's AVAR(tau0) = half its mean squared first
/// difference. Throws InputError when the median is zero (the record mostly constant).
double noise_baseline(std::span<const double> samples, long block_length);

/// The index of one window computed directly (two passes) from its samples: the tests'
/// and the benchmark's reference. `baseline` is noise_ratio's (noise_baseline), unused by
/// the others. Throws InputError where the index is undefined (a constant window).
double fluctuation_index(FluctuationIndex i, std::span<const double> window_samples,
                         double baseline = 1.0);

}  // namespace gyronoise::analysis
