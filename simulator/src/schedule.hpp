#pragma once
// The coefficient envelope of one axis: its baseline, changed by the steps (abrupt or
// ramped) and by the bursts (with ramps in and out), and the partition of the record
// into segments at every event edge. One object serves both the generator (which
// coefficient each sample gets) and the truth (segments and their coefficients), so
// the two cannot disagree.
#include <array>
#include <cstddef>
#include <optional>
#include <vector>

#include "gyronoise/simulator/scenario.hpp"

namespace gyronoise::simulator::detail {

/// The levels an event can change: the five coefficients (NoiseTerm order) and the
/// Gauss-Markov sigma. SI.
inline constexpr std::size_t kGaussMarkovLevel = 5;
inline constexpr std::size_t kLevelCount = 6;
using Levels = std::array<double, kLevelCount>;

/// A burst as it acts on one axis (its sinusoid with the drawn phase).
struct AxisBurst {
  std::size_t index = 0;  ///< in Scenario::bursts
  double start_s = 0.0, end_s = 0.0, ramp_s = 0.0;
  Sinusoid vibration{};
  CoefficientChange noise{};
};

struct ScheduleSegment {
  double start_s = 0.0, end_s = 0.0;
  std::size_t begin = 0, end = 0;  ///< samples n with start_s <= n / fs < end_s
  bool stationary = true;          ///< no coefficient and no burst amplitude ramps in it
  Levels levels{};                 ///< at the midpoint (constant when stationary)
  int burst = -1;                  ///< index in AxisSchedule::bursts() of the burst it lies in, or -1
  double burst_weight = 0.0;       ///< the burst's weight at the midpoint (1 when stationary)
};

class AxisSchedule {
 public:
  /// burst_phases: the phase of each burst of the scenario on this axis (indexed by
  /// burst; ignored for bursts that do not act on the axis).
  AxisSchedule(const Scenario& scenario, std::size_t axis, const std::vector<double>& burst_phases);

  /// The levels at time t (s), and the weight in [0, 1] of the burst active at t.
  Levels levels_at(double t) const;
  double burst_weight_at(double t, int* burst) const;
  const std::vector<ScheduleSegment>& segments() const { return segments_; }
  const std::vector<AxisBurst>& bursts() const { return bursts_; }
  /// True if the level is non-zero anywhere in the record (absent terms draw nothing).
  bool present(std::size_t level) const { return present_[level]; }
  double sample_time(std::size_t n) const { return static_cast<double>(n) / sample_rate_hz_; }

 private:
  struct AxisStep {
    double time_s, ramp_s;
    CoefficientChange change;
    double end_s() const { return time_s + ramp_s; }
  };
  Levels base_at(double t) const;
  /// Index of the step that has not ended at t (the first with end > t), or
  /// steps_.size(); steps do not overlap (validated), so their ends are in order too.
  std::size_t step_at(double t) const;
  /// Index of the burst that contains t, or -1 (bursts do not overlap on an axis).
  int burst_at(double t) const;
  bool in_ramp(double t) const;
  std::size_t first_sample_at_or_after(double t) const;

  double sample_rate_hz_;
  std::size_t samples_;
  Levels baseline_{};
  std::vector<AxisStep> steps_;     ///< in time order
  /// after_steps_[k]: the levels once steps 0 .. k-1 have acted (after_steps_[0] is the
  /// baseline), so that the level at any time is one search away (O(log events)).
  std::vector<Levels> after_steps_;
  std::vector<AxisBurst> bursts_;   ///< in time order
  std::vector<ScheduleSegment> segments_;
  std::array<bool, kLevelCount> present_{};
};

/// Applies a change to every level.
Levels apply(const CoefficientChange& change, const Levels& levels);

}  // namespace gyronoise::simulator::detail
