#include "random.hpp"

#include <cmath>

#include "gyronoise/core/error.hpp"

namespace gyronoise::simulator {

std::uint64_t splitmix64(std::uint64_t x) {
  // Steele, Lea and Flood, "Fast splittable pseudorandom number generators", OOPSLA 2014.
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

Xoshiro256pp::Xoshiro256pp(std::uint64_t seed) {
  // The authors' recommended seeding: consecutive splitmix64 outputs. They cannot all
  // be zero (splitmix64 is a bijection of a counter).
  for (auto& word : s_) {
    word = splitmix64(seed);
    seed += 0x9E3779B97F4A7C15ULL;
  }
}

std::uint64_t stream_seed(std::uint64_t master_seed, std::uint32_t axis, StreamTerm term) {
  const std::uint64_t key = (static_cast<std::uint64_t>(axis) << 32) | static_cast<std::uint32_t>(term);
  // Mixing the master seed first keeps nearby master seeds (1, 2, 3...) far apart; the
  // key is mixed separately so that (seed, key) pairs do not collide by xor symmetry.
  return splitmix64(splitmix64(master_seed) ^ splitmix64(key ^ 0xD1B54A32D192ED03ULL));
}

NormalSource::NormalSource(std::uint64_t master_seed, std::uint32_t axis, StreamTerm term, double rho)
    : own_(stream_seed(master_seed, axis, term)), common_(stream_seed(master_seed, kCommonAxis, term)) {
  GYRONOISE_EXPECTS(rho >= 0.0 && rho < 1.0);
  GYRONOISE_EXPECTS(axis != kCommonAxis);
  correlated_ = rho > 0.0;
  common_weight_ = std::sqrt(rho);
  own_weight_ = std::sqrt(1.0 - rho);
}

// flatten: inline Boost's ziggurat (and the engine) into the loop; called out of line
// the draw costs ~1.5x more, and the normals are most of the simulator's time.
__attribute__((flatten)) void NormalSource::fill(std::span<double> out) {
  if (!correlated_) {
    for (double& z : out) z = normal_(own_);
    return;
  }
  for (double& z : out) z = common_weight_ * normal_(common_) + own_weight_ * normal_(own_);
}

}  // namespace gyronoise::simulator
