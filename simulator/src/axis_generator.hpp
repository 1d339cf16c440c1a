#pragma once
// One axis of a scenario as a sequential sample producer: every term's generator with
// its own stream, the coefficient envelope, the fixed order in which the terms are
// summed, and the quantizer last. fill() may be called with any chunk sizes: the
// samples depend only on the scenario, the seed and the axis index.
#include <array>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "generators.hpp"
#include "gyronoise/simulator/scenario.hpp"
#include "schedule.hpp"

namespace gyronoise::simulator::detail {

/// The phase of each burst of the scenario on `axis` (0 for bursts not on it): uniform
/// in [0, 2 pi), drawn in scenario order from the axis's vibration-phase stream.
std::vector<double> burst_phases(const Scenario& scenario, std::size_t axis);

/// The streaming flicker filter the simulator uses for a record of n samples: it
/// serves every averaging factor up to n.
StreamingFlickerDesign streaming_design_for(std::size_t samples);

class AxisGenerator {
 public:
  /// scenario: validated, overrides applied. threads: for the exact flicker's FFTs.
  AxisGenerator(const Scenario& scenario, std::size_t axis, int threads);
  /// The next out.size() samples (rad/s). Precondition: position() + out.size() <= samples.
  void fill(std::span<double> out);
  std::size_t position() const { return position_; }
  const AxisSchedule& schedule() const { return schedule_; }

 private:
  void fill_block(std::span<double> out);
  CoefficientBlock coefficient(std::size_t level, std::size_t first, std::size_t count);
  void add_burst_vibration(std::span<double> out, std::size_t first);

  double sample_rate_hz_;
  std::size_t samples_;
  AxisSchedule schedule_;
  double bias_;
  std::optional<FlickerNoise> flicker_;
  std::optional<WhiteAngleNoise> white_angle_;
  std::optional<WhiteRateNoise> white_rate_;
  std::optional<RateRandomWalk> rate_walk_;
  std::optional<RateRamp> ramp_;
  std::optional<GaussMarkovNoise> gauss_markov_;
  std::vector<SinusoidTerm> vibrations_;    ///< always on
  std::vector<SinusoidTerm> burst_terms_;   ///< one per schedule burst
  std::optional<AngleQuantizer> quantizer_;
  std::size_t position_ = 0;
  std::array<std::vector<double>, kLevelCount> coefficients_;  ///< per-sample, for ramps
  std::vector<double> weights_;
};

}  // namespace gyronoise::simulator::detail
