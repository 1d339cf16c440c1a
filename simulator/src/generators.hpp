#pragma once
// The generator of each noise term, as a unit process scaled by a per-sample
// coefficient (the envelope of bursts, steps and ramps). Each is a sequential state
// machine: producing a record in chunks of any sizes gives the same samples as in one
// go. Each ADDS its samples to the caller's buffer (rate samples in rad/s, the mean
// rate over each sample interval), so that terms sum in a fixed order.
//
// How a time-varying coefficient c[n] enters (design note: within a segment of
// constant coefficients each term is then exactly the stationary process its
// expected AVAR assumes; see expected.hpp):
//   white rate N:   y[n] = c[n] sqrt(fs) w[n]
//   white angle Q:  E[n+1] = c[n] e[n+1], y[n] = (E[n+1] - E[n]) fs   (the angle error is scaled)
//   RRW K:          increments and bridge terms scaled by c[n] (the walk stays continuous)
//   ramp R:         r[n+1] = r[n] + c[n] tau0, y[n] = r[n] (as r[o] + c tau0 (n - o) per run of equal c)
//   Gauss-Markov:   y[n] = c[n] x[n] with x a unit AR(1)               (the output is scaled)
//   flicker B:      y[n] = c[n] u[n] with u unit flicker               (the output is scaled:
//                   increments of u are stationary, so c u is stationary within a segment
//                   of constant c, not across segments)
#include <cstddef>
#include <memory>
#include <optional>
#include <span>

#include "flicker.hpp"
#include "random.hpp"
#include "gyronoise/simulator/scenario.hpp"

namespace gyronoise::simulator {

/// The coefficient of each sample of a block: an array, or one value for all.
struct CoefficientBlock {
  const double* values = nullptr;  ///< per sample, or null for `constant`
  double constant = 0.0;
  static CoefficientBlock fixed(double v) { return {nullptr, v}; }
  double operator[](std::size_t i) const { return values ? values[i] : constant; }
};

/// Angle random walk: white rate noise, AVAR = N^2 / tau.
class WhiteRateNoise {
 public:
  WhiteRateNoise(NormalSource white, double sample_rate_hz);
  void add(std::span<double> out, CoefficientBlock n_rad_per_sqrt_s);

 private:
  NormalSource white_;
  double sqrt_fs_;
};

/// Quantization as white angle noise e[n] ~ N(0, Q^2): AVAR = 3 Q^2 / tau^2.
class WhiteAngleNoise {
 public:
  WhiteAngleNoise(NormalSource white, double sample_rate_hz);
  void add(std::span<double> out, CoefficientBlock q_rad);

 private:
  NormalSource white_;
  double fs_;
  bool started_ = false;
  double previous_ = 0.0;  ///< E[n], rad
};

/// Rate random walk. interval_average: the exact mean of a Wiener rate over each
/// sample interval, y[n] = (b[n] + b[n+1]) / 2 + K sqrt(tau0 / 12) v[n] (the Brownian-
/// bridge part), AVAR = K^2 tau / 3 at every m. point: y[n] = b[n], which adds a
/// spurious K^2 tau0^2 / (6 tau) (kept to show the difference; not used by simulate()).
class RateRandomWalk {
 public:
  enum class Sampling { interval_average, point };
  RateRandomWalk(NormalSource white, double sample_rate_hz, Sampling sampling = Sampling::interval_average);
  void add(std::span<double> out, CoefficientBlock k_rad_per_s15);

 private:
  NormalSource white_;
  double sqrt_tau0_, sqrt_tau0_over_12_;
  Sampling sampling_;
  double walk_ = 0.0;  ///< b[n], rad/s
};

/// Rate ramp: y[n] = R n tau0 for constant R; AVAR = R^2 tau^2 / 2.
class RateRamp {
 public:
  explicit RateRamp(double sample_rate_hz);
  void add(std::span<double> out, CoefficientBlock r_rad_per_s2);

 private:
  void begin_run_if_changed(double r, std::size_t n);
  double value_at(std::size_t n) const;  ///< r[n], rad/s (n inside the current run)

  double tau0_;
  std::size_t position_ = 0;   ///< index of the next sample
  bool running_ = false;
  double run_slope_ = 0.0;     ///< R of the current run, rad/s^2
  std::size_t origin_ = 0;     ///< first sample of the run
  double origin_rate_ = 0.0;   ///< r[origin_], rad/s
};

/// First-order Gauss-Markov, exact AR(1): x[n] = phi x[n-1] + sqrt(1 - phi^2) w[n],
/// phi = exp(-tau0 / T), started from its stationary N(0, 1); y[n] = sigma[n] x[n].
class GaussMarkovNoise {
 public:
  GaussMarkovNoise(NormalSource white, double sample_rate_hz, double correlation_time_s);
  void add(std::span<double> out, CoefficientBlock sigma_rad_per_s);

 private:
  NormalSource white_;
  double phi_, innovation_;
  double state_;
};

/// Flicker (bias instability B), exact or streaming (flicker.hpp): y[n] = B[n] u[n].
/// Exact holds the whole record's unit flicker (computed at construction).
class FlickerNoise {
 public:
  /// Exact Kasdin flicker for a record of `samples` samples.
  FlickerNoise(NormalSource white, std::size_t samples, int threads);
  /// Streaming flicker with the given design.
  FlickerNoise(NormalSource white, const StreamingFlickerDesign& design);
  void add(std::span<double> out, CoefficientBlock b_rad_per_s);

 private:
  std::unique_ptr<ExactFlicker> exact_;
  std::optional<StreamingFlicker> streaming_;
  std::size_t position_ = 0;
};

/// A sinusoid y = a[n] sin(2 pi f t_n + phase), t_n = n / fs, point-sampled (so a
/// frequency above fs/2 aliases, as it does in a real sampled gyro).
class SinusoidTerm {
 public:
  SinusoidTerm(const Sinusoid& s, double sample_rate_hz);
  /// Adds the samples first_sample .. first_sample + out.size() - 1, amplitude scaled by `scale`.
  void add(std::span<double> out, std::size_t first_sample, CoefficientBlock scale) const;

 private:
  double cycles_per_sample_, phase_, amplitude_;
};

/// A real quantizer of step D on the integrated angle theta[n+1] = theta[n] + tau0 y[n]:
/// y_q[n] = (D floor(theta[n+1] / D) - D floor(theta[n] / D)) / tau0. Applied in place to
/// the sum of all other terms (it is not additive).
class AngleQuantizer {
 public:
  AngleQuantizer(double step_rad, double sample_rate_hz);
  void apply(std::span<double> rate);

 private:
  double inverse_step_, tau0_, step_fs_;
  double angle_ = 0.0;          ///< theta[n], rad
  double previous_level_ = 0.0;  ///< floor(theta[n] / D)
};

}  // namespace gyronoise::simulator
