#pragma once
// A simulation scenario: what to generate, for how long, and what happens when.
// Everything is SI (rad, s, Hz); the YAML reader (gyronoise::io) converts the file's
// units at the edge. validate() enforces the rules that do not depend on the file.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "gyronoise/core/coefficients.hpp"

namespace gyronoise::simulator {

/// How one coefficient changes during an event.
struct Change {
  enum class Mode { keep, factor, absolute };
  Mode mode = Mode::keep;
  double value = 0.0;  ///< the factor (dimensionless), or the absolute value in SI
  double apply(double baseline) const;
};

/// Changes of the five coefficients and of the Gauss-Markov sigma during an event.
struct CoefficientChange {
  std::array<Change, 5> terms{};  ///< indexed by NoiseTerm (Q, N, B, K, R)
  Change gauss_markov_sigma{};
  bool changes_anything() const;
};

/// A sinusoidal rate vibration y = amplitude * sin(2 pi f t + phase).
struct Sinusoid {
  double frequency_hz = 0.0;
  double amplitude = 0.0;   ///< rad/s
  double phase_rad = 0.0;
};

/// A scripted vibration burst, the mutation points detection is scored against.
struct VibrationBurst {
  double start_s = 0.0;
  double duration_s = 0.0;
  Sinusoid vibration{};          ///< phase_rad ignored: drawn from the axis's vibration stream
  CoefficientChange noise{};     ///< noise levels during the burst (relative to baseline)
  double ramp_s = 0.0;           ///< linear ramp in and out (0 = abrupt edges), s
  std::vector<std::string> axes; ///< axes affected; empty = all
};

/// A permanent change of coefficients from time_s on (abrupt, or ramped over ramp_s).
struct CoefficientStep {
  double time_s = 0.0;
  double ramp_s = 0.0;
  CoefficientChange change{};
  std::vector<std::string> axes;
};

/// One gyro axis: its baseline noise and deterministic parts.
struct AxisSpec {
  std::string name = "x";
  NoiseCoefficients coefficients{};  ///< baseline, SI
  GaussMarkov gauss_markov{};
  double bias = 0.0;                  ///< constant rate offset, rad/s
  /// Step D (rad) of a real quantizer applied to the integrated angle (0 = none).
  /// Independent of coefficients.Q, which is generated as white angle noise.
  double quantizer_step = 0.0;
  std::vector<Sinusoid> vibration;    ///< always-on vibrations
};

enum class FlickerMethod {
  exact,      ///< Kasdin-Walter fractional integration by FFT over the whole record
  streaming,  ///< bank of first-order Gauss-Markov processes (approximate, constant memory)
};

struct Scenario {
  std::string name;
  std::string description;
  double sample_rate_hz = 100.0;
  double duration_s = 600.0;
  std::uint64_t seed = 1;
  FlickerMethod flicker = FlickerMethod::exact;
  std::vector<AxisSpec> axes{AxisSpec{}};
  /// Correlation coefficient of each noise term between any two axes (an array of
  /// gyros on one board): 0 = independent, in [0, 1).
  double axis_correlation = 0.0;
  std::vector<VibrationBurst> bursts;
  std::vector<CoefficientStep> steps;

  std::size_t sample_count() const;  ///< round(duration_s * sample_rate_hz)
  /// Throws InputError naming the field for a rule broken (negative coefficient, an
  /// event outside the record, overlapping bursts on one axis, unknown axis name, a
  /// value or count above its bound in limits.hpp, ...). An empty name is allowed here
  /// (library use); a non-empty one must pass validate_scenario_name().
  void validate() const;
};

/// A scenario name names the default output directory out/<name>, so it must be a
/// single file-name component: not empty, not '.' or '..', no '/' or '\\', printable,
/// at most 128 bytes. Throws InputError with key "name".
void validate_scenario_name(const std::string& name);

}  // namespace gyronoise::simulator
