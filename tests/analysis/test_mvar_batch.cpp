// modified_variances (analysis/src/mvar_batch.hpp): MVAR of many stretches of one record,
// four at a time interleaved, must equal mvar() on each stretch bit for bit: the DAVAR
// noise types' R(n) readings replace identify_noise's own mvar() call with it, and
// their decisions (rn below or above a boundary) are only the reference's if the values
// are. Equality is exact (==), so one rounding done in another order fails the test.
#include <gtest/gtest.h>

#include <boost/random/mersenne_twister.hpp>
#include <boost/random/normal_distribution.hpp>
#include <boost/random/uniform_int_distribution.hpp>
#include <cstddef>
#include <span>
#include <vector>

#include "gyronoise/analysis/estimators.hpp"
#include "mvar_batch.hpp"

namespace ga = gyronoise::analysis;

namespace {

/// Phase of white FM plus a large offset and slope (the cancellations a real gyro's phase
/// brings), fixed seed.
std::vector<double> test_phase(std::size_t n, unsigned seed) {
  boost::random::mt19937 gen(seed);
  boost::random::normal_distribution<double> normal(0.0, 1.0);
  std::vector<double> x(n, 0.0);
  for (std::size_t i = 1; i < n; ++i) x[i] = x[i - 1] + 3.0 + normal(gen);
  for (std::size_t i = 0; i < n; ++i) x[i] += 1e5;
  return x;
}

/// Checks modified_variances against mvar() on every stretch.
void expect_equal_to_mvar(const std::vector<std::span<const double>>& stretches, long m) {
  std::vector<double> batch(stretches.size());
  ga::detail::modified_variances(stretches, m, batch);
  for (std::size_t k = 0; k < stretches.size(); ++k)
    EXPECT_EQ(batch[k], ga::mvar(stretches[k], 1.0, m).variance)
        << "stretch " << k << " of " << stretches[k].size() << " points, m = " << m;
}

}  // namespace

TEST(MvarBatch, EqualsMvarOnStretchesOfOneLength) {
  const std::vector<double> x = test_phase(20'000, 11u);
  const std::span<const double> all(x);
  for (const long m : {1L, 2L, 3L, 7L, 8L, 9L, 64L, 100L, 333L}) {
    std::vector<std::span<const double>> stretches;  // 13 of 1,002 points: 3 batches and one alone
    for (std::size_t k = 0; k < 13; ++k) stretches.push_back(all.subspan(17 * k + (k % 3), 1002));
    expect_equal_to_mvar(stretches, m);
  }
}

TEST(MvarBatch, EqualsMvarOnNeighbouringWindows) {
  // Stretches starting at consecutive points (the four chains in one vector's lanes),
  // then a gap, so that both kernels run.
  const std::vector<double> x = test_phase(20'000, 15u);
  const std::span<const double> all(x);
  for (const long m : {1L, 2L, 7L, 8L, 9L, 64L, 100L, 333L, 1000L}) {
    std::vector<std::span<const double>> stretches;
    for (std::size_t k = 0; k < 8; ++k) stretches.push_back(all.subspan(500 + k, 3001));
    for (std::size_t k = 0; k < 4; ++k) stretches.push_back(all.subspan(4000 + 2 * k, 3001));
    expect_equal_to_mvar(stretches, m);
  }
}

TEST(MvarBatch, EqualsMvarOnMixedLengthsAndLongStretches) {
  const std::vector<double> x = test_phase(30'000, 12u);
  const std::span<const double> all(x);
  boost::random::mt19937 gen(13u);
  boost::random::uniform_int_distribution<long> length(3 * 50, 6'000), start(0, 23'000);
  std::vector<std::span<const double>> stretches;
  for (int k = 0; k < 60; ++k) {  // runs of 1 to 6 equal lengths, some over 4,096 terms
    const auto n = static_cast<std::size_t>(length(gen));
    for (int r = 0; r <= k % 6; ++r)
      stretches.push_back(all.subspan(static_cast<std::size_t>(start(gen)), n));
  }
  for (const long m : {1L, 5L, 16L, 50L}) expect_equal_to_mvar(stretches, m);
}

TEST(MvarBatch, EqualsMvarWhereMvarHasOneTerm) {
  const std::vector<double> x = test_phase(1'000, 14u);
  const std::span<const double> all(x);
  std::vector<std::span<const double>> stretches;
  for (std::size_t k = 0; k < 8; ++k) stretches.push_back(all.subspan(k, 3 * 40));  // 3m points
  expect_equal_to_mvar(stretches, 40);
}
