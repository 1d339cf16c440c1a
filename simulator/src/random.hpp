#pragma once
// Random streams of the simulator: one 64-bit master seed, and an independent stream
// for every (axis, term) derived from it, so that adding a term or an axis leaves the
// samples of every other term unchanged.
//
// Engine: xoshiro256++ (D. Blackman and S. Vigna, "Scrambled linear pseudorandom number
// generators", ACM TOMS 47(4), 2021; reference code xoshiro256plusplus.c, public domain).
// Boost 1.74 (Debian 12) has no engine of this class (boost::random::xoshiro256pp arrived
// in Boost 1.83); its fastest 64-bit engine, mt19937_64, costs 1.6 ns a draw against
// 0.8 ns here, which decides whether white + RRW + quantization reach 50 M samples/s.
// The engine models Boost's/the standard's UniformRandomBitGenerator, so every
// distribution drawn from it is a Boost.Random one (normal: boost's ziggurat).
#include <array>
#include <cstdint>
#include <limits>
#include <span>

#include <boost/random/normal_distribution.hpp>

namespace gyronoise::simulator {

/// xoshiro256++: 256-bit state, period 2^256 - 1, passes BigCrush and PractRand.
class Xoshiro256pp {
 public:
  using result_type = std::uint64_t;
  static constexpr result_type min() { return 0; }
  static constexpr result_type max() { return std::numeric_limits<result_type>::max(); }

  /// Seeds the 256-bit state from splitmix64(seed), as the authors recommend.
  explicit Xoshiro256pp(std::uint64_t seed = 0);
  /// Sets the raw state (for the reference test vectors). Not all zero.
  explicit Xoshiro256pp(const std::array<std::uint64_t, 4>& state) : s_(state) {}

  result_type operator()() {
    const std::uint64_t result = rotl(s_[0] + s_[3], 23) + s_[0];
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }
  bool operator==(const Xoshiro256pp&) const = default;

 private:
  static constexpr std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  std::array<std::uint64_t, 4> s_{};
};

/// splitmix64 finaliser (Steele, Lea and Flood 2014): a bijective 64-bit mixer.
std::uint64_t splitmix64(std::uint64_t x);

/// What a stream feeds. The values are part of the output format: never renumber.
enum class StreamTerm : std::uint32_t {
  white_angle = 1,    ///< Q: white angle error e[n]
  angle_random_walk = 2,  ///< N: white rate noise
  flicker = 3,        ///< B: white input of the flicker filter (exact or streaming)
  rate_random_walk = 4,   ///< K: walk increments and Brownian-bridge terms
  gauss_markov = 5,   ///< first-order Gauss-Markov innovations
  vibration_phase = 6,    ///< random phases of the burst sinusoids
};

/// Axis index of the stream shared by all axes of a correlated array.
inline constexpr std::uint32_t kCommonAxis = 0xFFFFFFFFu;

/// Seed of the stream of `term` on axis `axis`: splitmix64 of the mixed master seed
/// combined with the (axis, term) key. Distinct keys give statistically independent
/// streams; the value depends on nothing else (not on the other terms or axes).
std::uint64_t stream_seed(std::uint64_t master_seed, std::uint32_t axis, StreamTerm term);

/// Unit normal variates for one term of one axis, optionally correlated across axes:
/// z = sqrt(rho) * z_common + sqrt(1 - rho) * z_own, where z_common comes from the
/// term's shared stream (the same on every axis) and z_own from the axis's own stream.
/// Two axes then have correlation rho in this term. rho = 0 draws only z_own.
class NormalSource {
 public:
  NormalSource(std::uint64_t master_seed, std::uint32_t axis, StreamTerm term, double rho = 0.0);

  double operator()() {
    if (!correlated_) return normal_(own_);
    return common_weight_ * normal_(common_) + own_weight_ * normal_(own_);
  }
  /// Fills `out` with consecutive variates (the same values as repeated operator()).
  void fill(std::span<double> out);

 private:
  Xoshiro256pp own_;
  Xoshiro256pp common_;
  boost::random::normal_distribution<double> normal_{};
  bool correlated_ = false;
  double common_weight_ = 0.0;
  double own_weight_ = 1.0;
};

}  // namespace gyronoise::simulator
