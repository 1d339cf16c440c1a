#include "generators.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "gyronoise/core/error.hpp"

namespace gyronoise::simulator {
namespace {

// Normals are drawn in blocks of this many samples (a stack buffer per call).
constexpr std::size_t kDrawBlock = 1024;

/// floor(x), exactly, without the libm call that std::floor costs on baseline x86-64
/// (roundsd needs SSE4.1): |x| >= 2^52 is already an integer.
inline double floor_exact(double x) {
  if (!(std::fabs(x) < 4503599627370496.0)) return x;
  const double t = static_cast<double>(static_cast<long long>(x));  // truncation toward 0
  return t > x ? t - 1.0 : t;
}

/// Calls body(out_block, coefficient, first) for consecutive blocks of out with a
/// coefficient accessor specialised for the constant case (no per-sample branch).
template <class Body>
void for_blocks(std::span<double> out, CoefficientBlock c, std::size_t per_sample, Body&& body) {
  const std::size_t block = kDrawBlock / per_sample;
  for (std::size_t begin = 0; begin < out.size(); begin += block) {
    const std::size_t count = std::min(block, out.size() - begin);
    const auto part = out.subspan(begin, count);
    if (c.values) {
      const double* v = c.values + begin;
      body(part, [v](std::size_t i) { return v[i]; });
    } else {
      const double k = c.constant;
      body(part, [k](std::size_t) { return k; });
    }
  }
}

}  // namespace

WhiteRateNoise::WhiteRateNoise(NormalSource white, double sample_rate_hz)
    : white_(std::move(white)), sqrt_fs_(std::sqrt(sample_rate_hz)) {}

void WhiteRateNoise::add(std::span<double> out, CoefficientBlock c) {
  double z[kDrawBlock];
  for_blocks(out, c, 1, [&](std::span<double> part, auto coef) {
    white_.fill(std::span<double>(z, part.size()));
    for (std::size_t i = 0; i < part.size(); ++i) part[i] += coef(i) * sqrt_fs_ * z[i];
  });
}

WhiteAngleNoise::WhiteAngleNoise(NormalSource white, double sample_rate_hz)
    : white_(std::move(white)), fs_(sample_rate_hz) {}

void WhiteAngleNoise::add(std::span<double> out, CoefficientBlock c) {
  if (out.empty()) return;
  if (!started_) {  // E[0], scaled by the first sample's coefficient
    previous_ = c[0] * white_();
    started_ = true;
  }
  double z[kDrawBlock];
  for_blocks(out, c, 1, [&](std::span<double> part, auto coef) {
    white_.fill(std::span<double>(z, part.size()));
    for (std::size_t i = 0; i < part.size(); ++i) {
      const double next = coef(i) * z[i];
      part[i] += (next - previous_) * fs_;
      previous_ = next;
    }
  });
}

RateRandomWalk::RateRandomWalk(NormalSource white, double sample_rate_hz, Sampling sampling)
    : white_(std::move(white)),
      sqrt_tau0_(std::sqrt(1.0 / sample_rate_hz)),
      sqrt_tau0_over_12_(std::sqrt(1.0 / (12.0 * sample_rate_hz))),
      sampling_(sampling) {}

void RateRandomWalk::add(std::span<double> out, CoefficientBlock c) {
  double z[kDrawBlock];
  if (sampling_ == Sampling::point) {
    for_blocks(out, c, 1, [&](std::span<double> part, auto coef) {
      white_.fill(std::span<double>(z, part.size()));
      for (std::size_t i = 0; i < part.size(); ++i) {
        part[i] += walk_;
        walk_ += coef(i) * sqrt_tau0_ * z[i];
      }
    });
    return;
  }
  // Two normals per sample, in the order (increment w[n], bridge v[n]).
  for_blocks(out, c, 2, [&](std::span<double> part, auto coef) {
    white_.fill(std::span<double>(z, 2 * part.size()));
    for (std::size_t i = 0; i < part.size(); ++i) {
      const double k = coef(i);
      const double next = walk_ + k * sqrt_tau0_ * z[2 * i];
      part[i] += 0.5 * (walk_ + next) + k * sqrt_tau0_over_12_ * z[2 * i + 1];
      walk_ = next;
    }
  });
}

RateRamp::RateRamp(double sample_rate_hz) : tau0_(1.0 / sample_rate_hz) {}

// r[n] = r[o] + (R tau0) (n - o) over each run of samples with the same R starting at o
// (a new run, and a new origin, wherever R changes), instead of a running sum: no
// loop-carried dependency (the constant case vectorises), no accumulated rounding, and
// the same value at every sample however the record is cut into blocks.
void RateRamp::begin_run_if_changed(double r, std::size_t n) {
  if (running_ && r == run_slope_) return;
  origin_rate_ = value_at(n);
  origin_ = n;
  run_slope_ = r;
  running_ = true;
}

double RateRamp::value_at(std::size_t n) const {
  if (!running_) return 0.0;
  return origin_rate_ + run_slope_ * tau0_ * static_cast<double>(n - origin_);
}

void RateRamp::add(std::span<double> out, CoefficientBlock c) {
  if (!c.values) {
    begin_run_if_changed(c.constant, position_);
    const double base = origin_rate_, step = run_slope_ * tau0_;
    const std::size_t offset = position_ - origin_;
    for (std::size_t i = 0; i < out.size(); ++i) out[i] += base + step * static_cast<double>(offset + i);
  } else {
    for (std::size_t i = 0; i < out.size(); ++i) {
      begin_run_if_changed(c.values[i], position_ + i);
      out[i] += value_at(position_ + i);
    }
  }
  position_ += out.size();
}

GaussMarkovNoise::GaussMarkovNoise(NormalSource white, double sample_rate_hz, double correlation_time_s)
    : white_(std::move(white)) {
  GYRONOISE_EXPECTS(correlation_time_s > 0.0 && sample_rate_hz > 0.0);
  const double lambda = 1.0 / (sample_rate_hz * correlation_time_s);
  phi_ = std::exp(-lambda);
  innovation_ = std::sqrt(-std::expm1(-2.0 * lambda));  // sqrt(1 - phi^2) without cancellation
  state_ = white_();                                     // stationary start, N(0, 1)
}

void GaussMarkovNoise::add(std::span<double> out, CoefficientBlock c) {
  double z[kDrawBlock];
  for_blocks(out, c, 1, [&](std::span<double> part, auto coef) {
    white_.fill(std::span<double>(z, part.size()));
    for (std::size_t i = 0; i < part.size(); ++i) {
      state_ = phi_ * state_ + innovation_ * z[i];
      part[i] += coef(i) * state_;
    }
  });
}

FlickerNoise::FlickerNoise(NormalSource white, std::size_t samples, int threads)
    : exact_(std::make_unique<ExactFlicker>(samples, white, threads)) {}

FlickerNoise::FlickerNoise(NormalSource white, const StreamingFlickerDesign& design)
    : streaming_(std::in_place, design, std::move(white)) {}

void FlickerNoise::add(std::span<double> out, CoefficientBlock c) {
  if (exact_) {
    const auto u = exact_->samples();
    GYRONOISE_EXPECTS(position_ + out.size() <= u.size());
    for (std::size_t i = 0; i < out.size(); ++i) out[i] += c[i] * u[position_ + i];
    position_ += out.size();
    return;
  }
  double u[kDrawBlock];
  for (std::size_t begin = 0; begin < out.size(); begin += kDrawBlock) {
    const std::size_t count = std::min(kDrawBlock, out.size() - begin);
    streaming_->generate(std::span<double>(u, count));
    for (std::size_t i = 0; i < count; ++i) out[begin + i] += c[begin + i] * u[i];
  }
  position_ += out.size();
}

SinusoidTerm::SinusoidTerm(const Sinusoid& s, double sample_rate_hz)
    : cycles_per_sample_(s.frequency_hz / sample_rate_hz), phase_(s.phase_rad), amplitude_(s.amplitude) {}

void SinusoidTerm::add(std::span<double> out, std::size_t first_sample, CoefficientBlock scale) const {
  const double two_pi = 2.0 * std::numbers::pi;
  for (std::size_t i = 0; i < out.size(); ++i) {
    // The phase in cycles, reduced to [0, 1) before the sine so that long records keep
    // full precision (f n / fs reaches 10^8 cycles).
    const double cycles = cycles_per_sample_ * static_cast<double>(first_sample + i);
    const double fraction = cycles - floor_exact(cycles);
    out[i] += scale[i] * amplitude_ * std::sin(two_pi * fraction + phase_);
  }
}

AngleQuantizer::AngleQuantizer(double step_rad, double sample_rate_hz)
    : inverse_step_(1.0 / step_rad), tau0_(1.0 / sample_rate_hz), step_fs_(step_rad * sample_rate_hz) {
  GYRONOISE_EXPECTS(step_rad > 0.0);
}

void AngleQuantizer::apply(std::span<double> rate) {
  for (double& y : rate) {
    angle_ += y * tau0_;
    // theta / D as theta * (1/D): a multiplication instead of a division per sample; the
    // two differ only when theta is within an ulp of a level, where either is a valid
    // quantizer decision (and this one is as deterministic).
    const double level = floor_exact(angle_ * inverse_step_);
    y = (level - previous_level_) * step_fs_;  // an exact integer times D / tau0
    previous_level_ = level;
  }
}

}  // namespace gyronoise::simulator
