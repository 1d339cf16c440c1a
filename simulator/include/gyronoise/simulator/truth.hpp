#pragma once
// The ground truth of a simulation run: what every estimator is scored against.
// Written as truth.json beside the data by gyronoise::io (keys in docs/truth-format.md).
#include <cstdint>
#include <string>
#include <vector>

#include "gyronoise/core/coefficients.hpp"
#include "gyronoise/simulator/scenario.hpp"

namespace gyronoise::simulator {

/// Exact expected ADEV of a stationary segment at one octave tau, from the exact
/// discrete forms of each generated term (not only the asymptotes): the square root of
/// the expectation of the overlapping AVAR over the segment (for exact flicker, which
/// starts from rest at the record's first sample, that of the segment's stretch).
struct ExpectedAdev {
  double tau_s = 0.0;
  long m = 0;
  double adev = 0.0;  ///< rad/s
  /// Bound on |E[OAVAR] / adev^2 - 1| of the real quantizer's dithered form
  /// (quantizer_departure_bound, expected.hpp); 0 without a quantizer.
  double quantizer_bound = 0.0;
};

/// A piece of the record over which the coefficients are constant (stationary) or
/// ramping (not stationary: no expected curve).
struct TruthSegment {
  double start_s = 0.0;
  double end_s = 0.0;
  NoiseCoefficients coefficients{};  ///< SI
  GaussMarkov gauss_markov{};
  bool stationary = true;
  bool in_burst = false;
  double vibration_amplitude = 0.0;  ///< rad/s, the burst's sinusoid (0 outside bursts)
  double vibration_frequency_hz = 0.0;
  std::vector<ExpectedAdev> expected_adev;  ///< octave taus up to the segment's N/4 (stationary only)
};

struct AxisTruth {
  std::string name;
  double bias = 0.0;  ///< rad/s
  std::vector<TruthSegment> segments;
  /// Step D of the axis's real quantizer on the integrated angle, rad (0 = none). Its
  /// white-angle equivalent D/sqrt(12) (the dithered form) is included in every
  /// expected_adev, each point with the bound of that approximation.
  double quantizer_step = 0.0;
  /// The axis's always-on sinusoids (given phases), included in every expected_adev.
  std::vector<Sinusoid> vibration;
};

/// A burst as it happened: its edges are the mutation points detection is scored on.
struct TruthBurst {
  double start_s = 0.0;
  double end_s = 0.0;
  double frequency_hz = 0.0;
  double amplitude = 0.0;  ///< rad/s
  double ramp_s = 0.0;
  std::vector<std::string> axes;  ///< the axes it acts on (all names when the scenario left it empty)
  /// The sinusoid's phase on each axis of `axes` (same order), rad: drawn uniformly in
  /// [0, 2 pi) from that axis's vibration-phase stream.
  std::vector<double> phase_rad;
};

struct Truth {
  std::string scenario_name;
  std::string generator_version;
  std::uint64_t seed = 0;
  double sample_rate_hz = 0.0;
  double duration_s = 0.0;
  std::string flicker_method;  ///< "exact" or "streaming"
  double axis_correlation = 0.0;
  std::vector<AxisTruth> axes;
  std::vector<TruthBurst> bursts;
};

}  // namespace gyronoise::simulator
