#pragma once
// The streaming flicker generator's design and its exact Allan variance: what the
// expected AVAR of a streaming-flicker record (expected.hpp) is computed from. The
// generator itself is internal to the simulator (src/flicker.hpp).
//
// Streaming: constant memory, one normal per sample. The fractional integrator has the
// exact Stieltjes representation (|z| = 1, z != 1)
//   (1 - z^-1)^(-1/2) = (1/pi) int_0^inf u^(-1/2) / (1 + u) * 1 / (1 - z^-1 / (1 + u)) du,
// a continuum of first-order Gauss-Markov (AR(1)) sections with poles 1/(1 + u). The
// trapezoid rule in ln u with step h (nodes u_i = u_min e^(i h) up to u_max) turns it into
// a bank of AR(1) sections with geometric time constants, all driven by the SAME white
// input; the rule converges like exp(-pi^2 / h) (the integrand is analytic in a strip of
// half-width pi/2). The part below u_min is one slow section, (2/pi) sqrt(u_l) / (zeta +
// u_l/3) with u_l = u_min e^(-h/2) (matching the missing integral to second order in
// u_l/zeta, zeta = 1 - z^-1), and the part above u_max a feed-through (2/pi)/sqrt(u_h).
// Its state starts in the exact stationary distribution, so the generated process is
// stationary Gaussian with a rational spectrum whose Allan variance is known exactly
// (streaming_flicker_avar_unit). A bank of INDEPENDENT Gauss-Markov processes (the
// textbook variant) needs one normal per section per sample and ripples by ~1 %.
//
// Measured departure |ADEV_streaming / ADEV_Kasdin - 1| over octave m in [1, max_m]
// (defaults h = 1, u_min = 1e-3 / max_m, u_max = 1e4), from the exact forms of both
// (streaming_flicker_departure(); test StreamingFlicker.DepartureFromKasdinIsBelow...):
//   max_m = 2^10: 9.9e-5 (25 sections)    max_m = 2^20: 9.9e-5 (31 sections)
//   max_m = 2^16: 9.8e-5 (29 sections)    max_m = 10^7: 8.8e-5 (34 sections)
//   max_m = 10^8: 7.9e-5 (36 sections)
// Beyond max_m the slowest sections show: for max_m = 2^10 the ADEV ratio is 1.0009 at
// 2^16, 1.012 at 2^20, 1.046 at 2^22, then falls (0.94 at 2^24, 0.57 at 2^26). The
// simulator designs for max_m = the record length, so every tau of a record is served.
#include <vector>

namespace gyronoise::simulator {

struct StreamingFlickerOptions {
  long max_m = 1L << 20;     ///< largest averaging factor served, samples (>= 1)
  double step = 1.0;         ///< node spacing h in ln u (> 0, <= 2)
  double low_margin = 1e-3;  ///< u_min = low_margin / max_m (> 0, <= 1)
  double u_max = 1e4;        ///< fastest section's u (> 1)
  /// Throws InputError naming the option for a value out of range.
  void validate() const;
};

/// The filter: y[n] = feedthrough w[n] + sum_i x_i[n], x_i[n] = pole_i x_i[n-1] + gain_i w[n].
struct StreamingFlickerDesign {
  std::vector<double> poles;    ///< p_i = 1 / (1 + u_i)
  std::vector<double> lambdas;  ///< -ln p_i = ln(1 + u_i)
  std::vector<double> gains;    ///< c_i
  std::vector<double> u;        ///< u_i (p_i = 1/(1+u_i), kept for stable 1 - p_i p_j)
  double feedthrough = 0.0;     ///< d
  long max_m = 0;
  // The exact autocovariance gamma(k) = sum_j avar_weights_j p_j^k (k >= 1),
  // gamma(0) = sum_j avar_weights_j + white_part (see streaming_flicker_avar_unit).
  std::vector<double> avar_weights;
  double white_part = 0.0;
  /// F (row-major, sections x sections) with F F^T the stationary state covariance
  /// S_ij = c_i c_j / (1 - p_i p_j): the initial state is F z, z ~ N(0, I).
  std::vector<double> initial_factor;
  bool operator==(const StreamingFlickerDesign&) const = default;
};

StreamingFlickerDesign design_streaming_flicker(const StreamingFlickerOptions& options = {});

/// Exact AVAR of the design's stationary output at averaging factor m (unit input):
/// white_part / m + sum_j avar_weights_j * ar1_avar_unit(lambda_j, m).
double streaming_flicker_avar_unit(const StreamingFlickerDesign& design, long m);

/// max over octave m in [1, design.max_m] of |ADEV_design(m) / ADEV_Kasdin(m) - 1|.
double streaming_flicker_departure(const StreamingFlickerDesign& design);

}  // namespace gyronoise::simulator
