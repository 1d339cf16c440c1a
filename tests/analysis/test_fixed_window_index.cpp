// analysis::fixed_window_index and angle_rate_samples (davar_adaptive.hpp): the index of
// fixed windows that `gyronoise davar` and the Python module both report.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <span>
#include <vector>

#include "analysis/noise_support.hpp"
#include "gyronoise/analysis/davar.hpp"
#include "gyronoise/analysis/davar_adaptive.hpp"

namespace ga = gyronoise::analysis;
namespace gt = gyronoise::test;

namespace {

std::span<const double> samples_of(const std::vector<double>& y, const ga::DavarWindow& w) {
  const auto first = static_cast<std::size_t>(w.start);
  return std::span<const double>(y).subspan(first, std::min(static_cast<std::size_t>(w.length), y.size() - first));
}

// Every placement and index: the running-sum path (inside) and the direct path (shifted)
// both equal the two-pass index of each window. Tolerance: the running sums are
// compensated, so their error is a few ulps of the window's moments; 1e-9 relative (1e-9
// absolute for the noise ratio, a logarithm near 0) is far above that and far below the
// index's own spread between neighbouring windows (~1e-2).
TEST(FixedWindowIndex, EqualsTheDirectIndexOfEveryWindow) {
  gt::Rng rng(812);
  const std::vector<double> y = gt::white(20'000, rng);
  const long length = 1001;
  const long step = 37;
  for (const auto placement : {ga::WindowPlacement::inside, ga::WindowPlacement::shifted})
    for (const auto index : {ga::FluctuationIndex::noise_ratio, ga::FluctuationIndex::kurtosis,
                             ga::FluctuationIndex::paper}) {
      const auto windows = ga::fixed_windows(static_cast<long>(y.size()), length, step, placement);
      const std::vector<double> got = ga::fixed_window_index(y, 0.01, windows, index, length, step, placement);
      ASSERT_EQ(got.size(), windows.size());
      const double baseline = index == ga::FluctuationIndex::noise_ratio ? ga::noise_baseline(y, length) : 1.0;
      for (std::size_t k = 0; k < windows.size(); ++k) {
        const double direct = ga::fluctuation_index(index, samples_of(y, windows[k]), baseline);
        const double scale = index == ga::FluctuationIndex::noise_ratio ? 1.0 : std::fabs(direct);
        ASSERT_NEAR(got[k], direct, 1e-9 * scale) << "window " << k << ", index " << ga::name(index);
      }
    }
}

TEST(FixedWindowIndex, AngleRateSamplesAreFirstDifferencesOverTau0) {
  const std::vector<double> angle{0.0, 0.5, 0.25, 1.25};
  EXPECT_EQ(ga::angle_rate_samples(angle, 0.5), (std::vector<double>{1.0, -0.5, 2.0}));
  EXPECT_TRUE(ga::angle_rate_samples(std::vector<double>{1.0}, 0.5).empty());
}

}  // namespace
