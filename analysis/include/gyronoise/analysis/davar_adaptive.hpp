#pragma once
// PID-DAVAR (the seed paper, section 4): a window length moved at every analysis step by
// an incremental PID law (its Eq. 25) driven by a fluctuation index of the current window.
// The paper gives no gains, set-point, bounds, initial length or step; each choice here is
// named, justified and configurable (docs/pid-davar.md), and the shipped gains come from
// the tuning documented there.
#include <span>
#include <string_view>
#include <vector>

#include "gyronoise/analysis/davar.hpp"

namespace gyronoise::analysis {

/// The fluctuation index of a window's samples (rate samples, or the rate of an angle record).
enum class FluctuationIndex {
  paper,     ///< Eq. 26 as printed: standard deviation minus mean (neither bias- nor scale-invariant)
  kurtosis,  ///< the fourth standardised moment, what the seed's results (Figure 6) use
  /// this project's index, invariant to the gyro's bias and scale (docs/pid-davar.md)
  noise_ratio,
};
std::string_view name(FluctuationIndex i);                     ///< "paper", "kurtosis", "noise-ratio"
FluctuationIndex parse_fluctuation_index(std::string_view text);  ///< throws InputError

/// Gains of the incremental law, in samples of window length per unit of the index.
struct PidGains {
  double kp = 0.0;
  double ki = 0.0;
  double kd = 0.0;
};

struct AdaptiveWindowOptions {
  FluctuationIndex index = FluctuationIndex::noise_ratio;
  PidGains gains{};          ///< default: the tuned defaults of `index` (default_gains)
  double set_point = 0.0;    ///< in index units; default: default_set_point(index)
  long initial_length = 0;   ///< L0, sample intervals, odd (0: the default of docs/pid-davar.md)
  long min_length = 0;       ///< bounds, odd, 3 <= min <= L0 <= max (0: defaults)
  long max_length = 0;
  long step = 0;             ///< samples between analysis times, >= 1 (0: default)
  WindowPlacement placement = WindowPlacement::inside;
  /// Throws InputError naming the option ("gains", "set_point", "window_bounds", "step",
  /// "initial_length") and the value: gains not finite, an even bound, min > max, ...
  void validate() const;
};

PidGains default_gains(FluctuationIndex i);
double default_set_point(FluctuationIndex i);
/// The options with every 0 / default field filled for a record of n_intervals samples
/// at tau0 (documented in docs/pid-davar.md); the result passes validate().
AdaptiveWindowOptions resolved(AdaptiveWindowOptions options, long n_intervals, double tau0);

/// The window chosen at each analysis time and the index that moved it.
struct AdaptiveTrace {
  std::vector<DavarWindow> windows;
  std::vector<double> index;  ///< the fluctuation index of the window at each analysis time
};

/// Runs the PID law over the record's samples (rate samples; for an angle record, its
/// first differences over tau0). O(1) per step from running sums that stay accurate on
/// long records and large offsets. The windows feed davar() (davar.hpp) unchanged.
/// Throws InputError when the options are invalid or the record is shorter than the
/// initial window.
AdaptiveTrace adaptive_windows(std::span<const double> samples, double tau0,
                               const AdaptiveWindowOptions& options);

/// The index of one window computed directly from its samples (the tests' reference).
double fluctuation_index(FluctuationIndex i, std::span<const double> window_samples);

}  // namespace gyronoise::analysis
