// The flicker generators: the exact (Kasdin) path's start-from-rest departure computed
// exactly, the streaming filter's departure from 1/f, its stationarity and chunking.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "gyronoise/core/error.hpp"
#include "gyronoise/simulator/expected.hpp"
#include "flicker.hpp"

using namespace gyronoise::simulator;

// E[OAVAR(m)] of the Kasdin filter started from rest, over the samples [start, end) of
// its record, by brute force (no Monte Carlo, O(n) per m): with H the prefix sums of the
// taps and G(t) = H(t) - 2 H(t - m) + H(t - 2m), the window starting at i has
// E[(m (ybar_1 - ybar_0))^2] = sum_{t <= i + 2m - 1} G(t)^2. An independent check of
// kasdin_flicker_record_oavar_unit, which evaluates the same mean by quadrature.
double brute_force_record_oavar(const std::vector<double>& prefix, long m, long start, long end) {
  auto big_h = [&](long t) { return t < 0 ? 0.0 : prefix[static_cast<std::size_t>(t)]; };
  std::vector<double> cum(static_cast<std::size_t>(end) + 1, 0.0);
  for (long t = 0; t < end; ++t) {
    const double g = big_h(t) - 2.0 * big_h(t - m) + big_h(t - 2 * m);
    cum[static_cast<std::size_t>(t) + 1] = cum[static_cast<std::size_t>(t)] + g * g;
  }
  double total = 0.0;
  for (long i = start; i <= end - 2 * m; ++i) total += cum[static_cast<std::size_t>(i + 2 * m)];
  return total / static_cast<double>(end - 2 * m + 1 - start) / (2.0 * static_cast<double>(m * m));
}

std::vector<double> kasdin_prefix_sums(std::size_t n) {
  std::vector<double> h(n), prefix(n);
  kasdin_taps(h);
  double acc = 0.0;
  for (std::size_t k = 0; k < n; ++k) prefix[k] = acc += h[k];
  return prefix;
}

// The quadrature of expected.cpp against the brute force, for whole records and for
// segments that start later (bursts), at every octave m up to a quarter of the stretch.
// 1e-11 relative: the brute force's own rounding over 10^4-term sums is ~1e-13.
TEST(ExactFlicker, RecordExpectationMatchesTheBruteForceSum) {
  struct Stretch { long start, samples; };
  const Stretch cases[] = {{0, 1 << 12}, {0, 1 << 14}, {0, 3000}, {5000, 6000}, {700, 1 << 13}, {20000, 1200}};
  const auto prefix = kasdin_prefix_sums(1 << 15);
  for (const Stretch& c : cases) {
    for (long m = 1; m <= c.samples / 4; m *= 2) {
      const double brute = brute_force_record_oavar(prefix, m, c.start, c.start + c.samples);
      EXPECT_NEAR(kasdin_flicker_record_oavar_unit(m, c.start, c.samples) / brute, 1.0, 1e-11)
          << "start=" << c.start << " samples=" << c.samples << " m=" << m;
    }
  }
}

// flicker.hpp's documented size of the start-from-rest effect (what the stationary form
// would overstate): E[OAVAR] is below it by at most 0.77 % at m <= N/8 and 1.9 % at
// N/4, for N = 2^12 .. 2^24 (the departure scales with m / N).
TEST(ExactFlicker, StartFromRestDepartureIsAsDocumented) {
  for (long n : {1L << 12, 1L << 16, 1L << 20, 1L << 24}) {
    double worst_eighth = 0.0, at_quarter = 0.0;
    for (long m = 1; m <= n / 4; m *= 2) {
      const double departure = 1.0 - kasdin_flicker_record_oavar_unit(m, 0, n) / kasdin_flicker_avar_unit(m);
      EXPECT_GE(departure, 0.0) << "m=" << m;  // from rest lacks the past's low frequencies
      if (m <= n / 8) worst_eighth = std::max(worst_eighth, departure);
      else at_quarter = departure;
    }
    EXPECT_LE(worst_eighth, 0.0077) << "n=" << n;
    EXPECT_LE(at_quarter, 0.019) << "n=" << n;
    EXPECT_GT(at_quarter, 0.018) << "n=" << n;  // the effect is real, and this size
  }
}

TEST(ExactFlicker, ConsumesExactlyNDrawsAndIgnoresThreads) {
  const std::size_t n = 40000;
  NormalSource a(17, 2, StreamTerm::flicker), b(17, 2, StreamTerm::flicker);
  const ExactFlicker one(n, a, 1);
  const ExactFlicker two(n, b, 2);
  ASSERT_EQ(one.size(), n);
  const auto x = one.samples(), y = two.samples();
  for (std::size_t i = 0; i < n; ++i) ASSERT_EQ(x[i], y[i]) << i;
  NormalSource c(17, 2, StreamTerm::flicker);
  std::vector<double> skip(n);
  c.fill(skip);
  EXPECT_EQ(a(), c());  // the source advanced by exactly n draws
  // y[0] = w[0] (h[0] = 1) and y[1] = w[1] + w[0]/2: the filter really is Kasdin's.
  NormalSource d(17, 2, StreamTerm::flicker);
  const double w0 = d(), w1 = d();
  EXPECT_NEAR(x[0], w0, 1e-12);
  EXPECT_NEAR(x[1], w1 + 0.5 * w0, 1e-12);
}

TEST(KasdinTaps, Recurrence) {
  std::vector<double> h(5);
  kasdin_taps(h);
  EXPECT_EQ(h[0], 1.0);
  EXPECT_DOUBLE_EQ(h[1], 0.5);
  EXPECT_DOUBLE_EQ(h[2], 0.375);
  EXPECT_DOUBLE_EQ(h[3], 0.3125);
  EXPECT_DOUBLE_EQ(h[4], 0.2734375);
}

// The streaming filter's departure from the Kasdin curve, from the exact forms of both:
// the bound of flicker.hpp (1e-4 in ADEV) over every octave m up to the served maximum.
TEST(StreamingFlicker, DepartureFromKasdinIsBelowDocumentedBound) {
  for (long max_m : {1L << 10, 1L << 16, 1L << 20}) {
    StreamingFlickerOptions o;
    o.max_m = max_m;
    const auto design = design_streaming_flicker(o);
    EXPECT_LE(streaming_flicker_departure(design), 1e-4) << "max_m=" << max_m;
    EXPECT_LE(design.poles.size(), 40u);  // the cost per sample
  }
  // Far beyond the served range the slowest sections show (a bump, then the fall to
  // white noise): a design serving 2^10 departs by > 2 % at m = 2^22, so the bound
  // within the range is a property of the design, not of any such filter.
  StreamingFlickerOptions o;
  o.max_m = 1L << 10;
  const auto design = design_streaming_flicker(o);
  const double far = std::sqrt(streaming_flicker_avar_unit(design, 1L << 22) / kasdin_flicker_avar_unit(1L << 22));
  EXPECT_GT(std::fabs(far - 1.0), 0.02);
}

// Chunking: one call or many give the same samples.
TEST(StreamingFlicker, ChunkSizesDoNotChangeSamples) {
  const auto design = design_streaming_flicker({});
  StreamingFlicker a(design, NormalSource(5, 0, StreamTerm::flicker));
  StreamingFlicker b(design, NormalSource(5, 0, StreamTerm::flicker));
  std::vector<double> whole(10000), parts(10000);
  a.generate(whole);
  std::size_t at = 0;
  for (std::size_t size : {1ul, 999ul, 1024ul, 1025ul, 6951ul}) {
    b.generate(std::span<double>(parts.data() + at, size));
    at += size;
  }
  ASSERT_EQ(at, whole.size());
  EXPECT_EQ(parts, whole);
}

// The state starts in the stationary distribution: over 4000 seeds the mean square of
// the first sample is gamma(0) and that of sample 2000 too, each within 4 standard
// errors (gamma(0) sqrt(2 / 4000) for a Gaussian). From rest, y[0]^2 would average
// (d + sum c_i)^2, which is far smaller.
TEST(StreamingFlicker, StartsStationary) {
  StreamingFlickerOptions o;
  o.max_m = 1L << 14;
  const auto design = design_streaming_flicker(o);
  double gamma0 = design.white_part;
  for (double b : design.avar_weights) gamma0 += b;
  double h0 = design.feedthrough;
  for (double c : design.gains) h0 += c;
  const int seeds = 4000;
  double first = 0.0, later = 0.0;
  std::vector<double> y(2001);
  for (int s = 0; s < seeds; ++s) {
    StreamingFlicker g(design, NormalSource(100000 + static_cast<std::uint64_t>(s), 0, StreamTerm::flicker));
    g.generate(y);
    first += y[0] * y[0];
    later += y[2000] * y[2000];
  }
  const double tol = 4.0 * gamma0 * std::sqrt(2.0 / seeds);
  EXPECT_NEAR(first / seeds, gamma0, tol);
  EXPECT_NEAR(later / seeds, gamma0, tol);
  EXPECT_LT(h0 * h0, 0.5 * gamma0);
}

TEST(StreamingFlicker, OptionsAreValidated) {
  StreamingFlickerOptions o;
  o.step = 0.0;
  EXPECT_THROW(design_streaming_flicker(o), gyronoise::InputError);
  o = {};
  o.max_m = 0;
  EXPECT_THROW(design_streaming_flicker(o), gyronoise::InputError);
}
