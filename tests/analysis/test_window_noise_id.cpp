// The noise type behind each DAVAR point (analysis/src/window_noise_id.hpp): the fast
// path (running sums over the record, O(1) per window and factor) against the reference
// (each window's phase handed to identify_alphas_carried / identify_noise).
//
// Where they may differ, and why (docs/davar-noise-id.md, "Precision"): both compute the
// same lag-1 statistic delta, in different orders of rounding. A point can differ only
// where some delta the decision reads lies within rounding of a decision boundary
// (0.25 for the stop rule; 0.25 + 0.5 j for round(2 delta)). Each test therefore counts,
// window by window, the windows whose alphas differ and requires each one to hold a
// factor whose delta, computed here directly in long double, lies within kBoundary of a
// boundary; the counts are printed and must stay rare. (The fast path hands a B1 reading
// within its rounding bound of a boundary to the reference, so B1 readings may not
// differ at all: a difference they caused would count as unexplained.)
//
// Generators (tau0 = 1, fixed seeds, Boost.Random): white noise w; flicker by the
// Kasdin & Walter (1992) filter (1 - z^-1)^(-1/2), truncated at 4096 taps (a flicker
// spectrum over the taus these windows reach); integration by cumulative sums.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include <boost/random/uniform_int_distribution.hpp>

#include "analysis/noise_support.hpp"
#include "gyronoise/analysis/davar.hpp"
#include "gyronoise/analysis/estimators.hpp"
#include "gyronoise/analysis/noise_id.hpp"
#include "noise_identifier.hpp"
#include "window_noise_id.hpp"

using namespace gyronoise::analysis;
using gyronoise::test::integrate;
using gyronoise::test::Rng;
using gyronoise::test::white;

namespace {

/// |delta - boundary| below which the two paths may decide differently: the statistics
/// agree to ~1e-12 (sums in double-double; the reference's own rounding is ~1e-13 of the
/// series' range over its rms on these records), so 1e-9 leaves a wide margin.
constexpr double kBoundary = 1e-9;

std::vector<double> flicker(long n, Rng& rng) {
  const std::vector<double> w = white(n, rng);
  constexpr long kTaps = 4096;
  std::vector<double> h(kTaps);
  h[0] = 1.0;
  for (long k = 1; k < kTaps; ++k) h[k] = h[k - 1] * (static_cast<double>(k) - 0.5) / static_cast<double>(k);
  std::vector<double> out(static_cast<std::size_t>(n), 0.0);
  for (long i = 0; i < n; ++i) {
    double s = 0.0;
    for (long k = 0; k <= std::min(i, kTaps - 1); ++k) s += h[k] * w[i - k];
    out[i] = s;
  }
  return out;
}

std::vector<double> trim(std::vector<double> x, long n) {
  x.resize(static_cast<std::size_t>(n));
  return x;
}

std::vector<double> plus(std::vector<double> a, const std::vector<double>& b, double scale) {
  for (std::size_t i = 0; i < a.size(); ++i) a[i] += scale * b[i];
  return a;
}

/// Phase records of n + 1 points.
std::vector<double> white_fm(long n, Rng& rng) { return integrate(white(n, rng)); }
std::vector<double> white_pm(long n, Rng& rng) { return white(n + 1, rng); }
std::vector<double> flicker_fm(long n, Rng& rng) { return integrate(flicker(n, rng)); }
std::vector<double> random_walk_fm(long n, Rng& rng) { return integrate(trim(integrate(white(n, rng)), n)); }
std::vector<double> mixture(long n, Rng& rng) {
  // white PM (quantisation) + white FM (ARW) + flicker FM + RWFM, each dominant somewhere.
  std::vector<double> x = white_pm(n, rng);
  x = plus(x, white_fm(n, rng), 0.3);
  x = plus(x, flicker_fm(n, rng), 0.05);
  return plus(x, random_walk_fm(n, rng), 1e-4);
}

/// A surface layout: windows, the global ascending factors and each window's prefix.
struct Layout {
  std::vector<DavarWindow> windows;
  std::vector<long> ms;
  std::vector<std::size_t> first_point{0};
};

/// Octave factors up to floor(L_max / 3); each window takes those up to floor(L / 3).
std::vector<long> octave(long max_m) {
  std::vector<long> out;
  for (long m = 1; m <= max_m; m *= 2) out.push_back(m);
  return out;
}

Layout layout(std::vector<DavarWindow> windows, std::vector<long> ms) {
  Layout out{std::move(windows), std::move(ms), {0}};
  for (const DavarWindow& w : out.windows) {
    const auto own = static_cast<std::size_t>(
        std::upper_bound(out.ms.begin(), out.ms.end(), w.length / 3) - out.ms.begin());
    out.first_point.push_back(out.first_point.back() + own);
  }
  return out;
}

/// `count` windows of random odd lengths in [min_length, max_length] at random places.
std::vector<DavarWindow> random_windows(long n_intervals, long count, long min_length, long max_length,
                                        Rng& rng) {
  boost::random::uniform_int_distribution<long> half(min_length / 2, max_length / 2);
  std::vector<DavarWindow> out;
  for (long k = 0; k < count; ++k) {
    const long length = 2 * half(rng) + 1;
    boost::random::uniform_int_distribution<long> start(0, n_intervals - length);
    const long s = start(rng);
    out.push_back({s + length / 2, s, length});
  }
  return out;
}

/// Windows of `length` at every start (step 1) wholly inside n_intervals (the engine's
/// fixed_windows lives in davar.cpp; this is its "inside" placement, written out).
std::vector<DavarWindow> fixed_windows_for_test(long n_intervals, long length) {
  std::vector<DavarWindow> out;
  for (long s = 0; s + length <= n_intervals; ++s) out.push_back({s + length / 2, s, length});
  return out;
}

/// Distance of delta to the nearest decision boundary (0.25 + 0.5 j).
double boundary_distance(long double delta) {
  const long double j = std::round((delta - 0.25L) / 0.5L);
  return static_cast<double>(std::fabs(delta - (0.25L + 0.5L * j)));
}

/// The lag-1 deltas of orders 0 .. dmax of window x at factor m, computed directly in
/// long double (decimate, subtract the least-squares quadratic by Gram polynomials,
/// difference, lag-1 autocorrelation about the mean); the least distance to a boundary.
/// A direct reading of order d: delta, and the rounding both paths are entitled to.
/// Either path starts from the phase as stored: a term's rounding is ~eps * max |z|, and
/// d differences amplify it up to 2^d, so delta (a ratio of sums of squares about the
/// rms of s_d) is good to ~2^d * eps * max |z| / rms(s_d), times a margin of 8.
struct DirectDelta {
  double delta = 0.0;
  double tolerance = 0.0;
};

/// The lag-1 deltas of orders 0 .. dmax of window x at factor m, computed directly in
/// long double (decimate, subtract the least-squares quadratic by Gram polynomials,
/// difference, lag-1 autocorrelation about the mean); NaN for a constant series.
std::vector<DirectDelta> direct_deltas(std::span<const double> x, long m, int dmax) {
  const long n = static_cast<long>(x.size() - 1) / m + 1;
  std::vector<long double> z(static_cast<std::size_t>(n));
  long double scale = 0.0L;
  for (long k = 0; k < n; ++k) {
    z[k] = x[static_cast<std::size_t>(k * m)];
    scale = std::max(scale, std::fabs(z[k]));
  }
  const long double c = 0.5L * static_cast<long double>(n - 1);
  long double s2 = 0.0L;  // sum (k - c)^2
  for (long k = 0; k < n; ++k) s2 += (k - c) * (k - c);
  const long double mean_p2 = s2 / static_cast<long double>(n);
  long double a0 = 0, a1 = 0, a2 = 0, n1 = 0, n2 = 0;
  for (long k = 0; k < n; ++k) {
    const long double u = k - c, p2 = u * u - mean_p2;
    a0 += z[k];
    a1 += z[k] * u;
    n1 += u * u;
    a2 += z[k] * p2;
    n2 += p2 * p2;
  }
  a0 /= static_cast<long double>(n);
  a1 /= n1;
  a2 /= n2;
  for (long k = 0; k < n; ++k) {
    const long double u = k - c;
    z[k] -= a0 + a1 * u + a2 * (u * u - mean_p2);
  }
  std::vector<DirectDelta> out;
  for (int d = 0; d <= dmax; ++d) {
    if (d > 0) {
      for (long k = n - 1; k >= d; --k) z[k] -= z[k - 1];
    }
    const long count = n - d;
    long double mean = 0.0L;
    for (long k = d; k < n; ++k) mean += z[k];
    mean /= static_cast<long double>(count);
    long double lag0 = 0.0L, lag1 = 0.0L;
    for (long k = d; k < n; ++k) lag0 += (z[k] - mean) * (z[k] - mean);
    for (long k = d + 1; k < n; ++k) lag1 += (z[k] - mean) * (z[k - 1] - mean);
    const long double r1 = lag1 / lag0;
    const double rms = static_cast<double>(std::sqrt(lag0 / static_cast<long double>(count)));
    const double eps = std::numeric_limits<double>::epsilon();
    out.push_back({lag0 > 0.0L ? static_cast<double>(r1 / (1.0L + r1)) : std::nan(""),
                   8.0 * std::ldexp(eps, d) * static_cast<double>(scale) / rms});
  }
  return out;
}

/// Whether window x holds a factor (its own or the octave ladder below) read by the
/// lag-1 method whose delta lies within kBoundary (or the rounding the stored phase
/// allows, if larger) of a boundary.
bool near_a_boundary(std::span<const double> x, long max_m, Estimator e) {
  const long length = static_cast<long>(x.size()) - 1;
  for (long m = 1; m <= max_m; ++m) {
    if (m > length / 2 || length / m < 30) break;
    for (const DirectDelta& d : direct_deltas(x, m, traits(e).difference.order))
      if (!std::isnan(d.delta) && boundary_distance(d.delta) < std::max(kBoundary, d.tolerance)) return true;
  }
  return false;
}

struct Comparison {
  long points = 0;
  long differing_windows = 0;
  long unexplained_windows = 0;
};

/// Fast against reference on every point of the layout.
Comparison compare(const std::vector<double>& phase, const Layout& l, Estimator e,
                   const NoiseIdPolicy& policy, int threads = 1) {
  const std::vector<int> fast =
      detail::window_alphas(phase, l.windows, l.ms, l.first_point, e, policy, threads);
  const std::vector<int> reference =
      detail::window_alphas_reference(phase, l.windows, l.ms, l.first_point, e, policy);
  EXPECT_EQ(fast.size(), reference.size());
  Comparison out;
  out.points = static_cast<long>(fast.size());
  for (std::size_t k = 0; k < l.windows.size(); ++k) {
    bool differs = false;
    for (std::size_t p = l.first_point[k]; p < l.first_point[k + 1]; ++p) differs |= fast[p] != reference[p];
    if (!differs) continue;
    ++out.differing_windows;
    const DavarWindow& w = l.windows[k];
    const std::span<const double> x(phase.data() + w.start, static_cast<std::size_t>(w.length) + 1);
    const long max_m = l.first_point[k + 1] > l.first_point[k] ? l.ms[l.first_point[k + 1] - l.first_point[k] - 1] : 0;
    if (!near_a_boundary(x, max_m, e)) {
      ++out.unexplained_windows;
      ADD_FAILURE() << "window " << k << " (start " << w.start << ", length " << w.length
                    << ") differs with no delta within rounding of a boundary";
    }
  }
  std::printf("    %ld points, %zu windows, %ld differing (all at a boundary: %s)\n", out.points,
              l.windows.size(), out.differing_windows, out.unexplained_windows == 0 ? "yes" : "NO");
  return out;
}

NoiseIdPolicy automatic() { return {}; }
NoiseIdPolicy stable32() { return {.mode = NoiseIdPolicy::Mode::stable32}; }

using Generator = std::vector<double> (*)(long, Rng&);

void check_all(Generator make, unsigned seed) {
  Rng rng(seed);
  const long n = 12000;
  const std::vector<double> phase = make(n, rng);
  const Layout random = layout(random_windows(n, 150, 61, 4001, rng), octave(4001 / 3));
  const Layout listed = layout(random_windows(n, 80, 201, 3001, rng), {1, 3, 5, 7, 10, 20, 33, 50, 100, 300, 1000});
  for (Estimator e : {Estimator::oadev, Estimator::ohdev}) {
    for (const NoiseIdPolicy& policy : {automatic(), stable32()}) {
      for (const Layout* l : {&random, &listed}) {
        const Comparison c = compare(phase, *l, e, policy);
        EXPECT_EQ(c.unexplained_windows, 0);
        // Boundary coincidences are rare: at most 2 % of windows (a delta within 1e-9 of
        // a boundary has probability ~1e-8 per reading).
        EXPECT_LE(c.differing_windows, static_cast<long>(l->windows.size()) / 50);
      }
    }
  }
}

}  // namespace

TEST(WindowNoiseId, WhiteFm) { check_all(white_fm, 11); }
TEST(WindowNoiseId, WhitePm) { check_all(white_pm, 12); }
TEST(WindowNoiseId, FlickerFm) { check_all(flicker_fm, 13); }
TEST(WindowNoiseId, RandomWalkFm) { check_all(random_walk_fm, 14); }
TEST(WindowNoiseId, Mixture) { check_all(mixture, 15); }

TEST(WindowNoiseId, FixedPolicyGivesItsAlphaEverywhere) {
  Rng rng(16);
  const std::vector<double> phase = white_fm(5000, rng);
  const Layout l = layout(random_windows(5000, 20, 101, 2001, rng), octave(2001 / 3));
  const NoiseIdPolicy fixed{.mode = NoiseIdPolicy::Mode::fixed, .alpha = -1};
  const std::vector<int> fast = detail::window_alphas(phase, l.windows, l.ms, l.first_point, Estimator::oadev, fixed, 2);
  ASSERT_EQ(fast.size(), l.first_point.back());
  for (int a : fast) EXPECT_EQ(a, -1);
  EXPECT_EQ(fast, detail::window_alphas_reference(phase, l.windows, l.ms, l.first_point, Estimator::oadev, fixed));
}

// Fixed windows at step 1, the layout the DAVAR engine uses most.
TEST(WindowNoiseId, FixedWindowsEveryStep) {
  Rng rng(17);
  const long n = 6000;
  const std::vector<double> phase = mixture(n, rng);
  for (long length : {301L, 1001L}) {
    const Layout l = layout(fixed_windows_for_test(n, length), octave(length / 3));
    const Comparison c = compare(phase, l, Estimator::oadev, automatic());
    EXPECT_EQ(c.unexplained_windows, 0);
    EXPECT_LE(c.differing_windows, static_cast<long>(l.windows.size()) / 50);
  }
}

// Same alphas for any thread count (each factor's readings depend on it alone).
TEST(WindowNoiseId, ThreadCountDoesNotChangeTheResult) {
  Rng rng(18);
  const std::vector<double> phase = mixture(8000, rng);
  const Layout l = layout(random_windows(8000, 200, 61, 3001, rng), octave(1000));
  const auto one = detail::window_alphas(phase, l.windows, l.ms, l.first_point, Estimator::ohdev, automatic(), 1);
  for (int threads : {2, 3, 7})
    EXPECT_EQ(one, detail::window_alphas(phase, l.windows, l.ms, l.first_point, Estimator::ohdev, automatic(), threads));
}

// A stretch of constant phase (a gyro at rest reading exactly zero): the lag-1 rule
// sees a constant series and falls back; the fast path hands such windows to the
// reference, which decides as allan() does.
TEST(WindowNoiseId, ConstantStretchFallsBackAsTheReferenceDoes) {
  Rng rng(19);
  std::vector<double> phase = white_fm(6000, rng);
  for (std::size_t i = 2000; i <= 4000; ++i) phase[i] = phase[2000];
  const Layout l = layout(random_windows(6000, 120, 101, 1501, rng), octave(500));
  for (const NoiseIdPolicy& policy : {automatic(), stable32()}) {
    const Comparison c = compare(phase, l, Estimator::oadev, policy);
    EXPECT_EQ(c.differing_windows, 0);
  }
}

// The fast statistic against a direct long-double computation, on windows spread over a
// record (the last window included: the largest indices, the most cancellation in the
// running sums): delta in double-double within 1e-11 or the rounding the stored phase
// allows either path (DirectDelta::tolerance); the double evaluation within its own
// stated bound of the double-double one (the bound decides when double-double is
// needed, so it must hold).
void check_precision(const std::vector<double>& phase, long windows, long length, unsigned seed) {
  Rng rng(seed);
  const long n = static_cast<long>(phase.size()) - 1;
  std::vector<DavarWindow> ws = random_windows(n, windows, length, length, rng);
  ws.push_back({n - length / 2 - 1, n - length, length});
  long checked = 0, bounded_by_phase = 0;
  for (const DavarWindow& w : ws) {
    const std::span<const double> x(phase.data() + w.start, static_cast<std::size_t>(w.length) + 1);
    for (long m = 1; length / m >= 30; m *= 3) {
      for (Estimator e : {Estimator::ohdev}) {  // orders 0 .. 3: oadev's 0 .. 2 and one more
        const auto fast = detail::window_lag1_deltas(phase, w, m, e);
        const auto direct = direct_deltas(x, m, traits(e).difference.order);
        ASSERT_EQ(fast.size(), direct.size());
        for (std::size_t d = 0; d < fast.size(); ++d) {
          const double tolerance = std::max(1e-11, direct[d].tolerance);
          bounded_by_phase += direct[d].tolerance > 1e-11;
          EXPECT_NEAR(fast[d].precise, direct[d].delta, tolerance) << "start " << w.start << " m " << m << " d " << d;
          EXPECT_LE(std::fabs(fast[d].quick - fast[d].precise), fast[d].quick_error + 1e-15)
              << "start " << w.start << " m " << m << " d " << d;
          ++checked;
        }
      }
    }
  }
  std::printf("    %ld deltas checked, %ld with a tolerance above 1e-11 set by the phase's rounding\n",
              checked, bounded_by_phase);
  EXPECT_GT(checked, 150);
}

TEST(WindowNoiseId, PrecisionOnAMillionSamples) {
  Rng rng(20);
  const long n = 1'000'000;
  check_precision(white_fm(n, rng), 10, 3001, 21);
  check_precision(random_walk_fm(n, rng), 10, 3001, 22);
}

/// White FM and white PM on a rate bias of 100 noise units per sample and a drift of the
/// rate: the phase reaches ~1e8 noise units at 10^6 samples, so both paths' deltas carry
/// the phase's own rounding (~eps * 1e8 against an rms of order 1; DirectDelta).
std::vector<double> biased(long n, Rng& rng) {
  std::vector<double> x = plus(white_fm(n, rng), white_pm(n, rng), 1.0);
  for (long i = 0; i <= n; ++i) {
    const double t = static_cast<double>(i);
    x[static_cast<std::size_t>(i)] += 100.0 * t + 1e-5 * t * t;
  }
  return x;
}

TEST(WindowNoiseId, HugeBiasAndDrift) {
  Rng rng(23);
  const long n = 1'000'000;
  const std::vector<double> phase = biased(n, rng);
  check_precision(phase, 10, 2001, 24);
  const Layout l = layout(random_windows(n, 120, 301, 20001, rng), octave(20001 / 3));
  for (const NoiseIdPolicy& policy : {automatic(), stable32()}) {
    const Comparison c = compare(phase, l, Estimator::oadev, policy, 2);
    EXPECT_EQ(c.unexplained_windows, 0);
    EXPECT_LE(c.differing_windows, 3);
  }
}

TEST(WindowNoiseId, MillionSamplesAgainstTheReference) {
  Rng rng(25);
  const long n = 1'000'000;
  const std::vector<double> phase = mixture(n, rng);
  const Layout l = layout(random_windows(n, 150, 301, 30001, rng), octave(30001 / 3));
  for (Estimator e : {Estimator::oadev, Estimator::ohdev}) {
    const Comparison c = compare(phase, l, e, automatic(), 2);
    EXPECT_EQ(c.unexplained_windows, 0);
    EXPECT_LE(c.differing_windows, 3);
  }
}

// The R(n) readings where B1 reads a PM noise: the fast path reads R(n) = MVAR / AVAR from
// running sums and, within its rounding bound of rn_boundary, hands the window to the
// windows' own MVAR and AVAR (docs/davar-noise-id.md, "R(n) readings"). Here a mixture of
// white and flicker PM is tuned by bisection on the flicker's weight until the
// reference's R(n) straddles the boundary at two adjacent weights (within 1e-10, inside
// the sums' bound of 1e-9 at least): the reference's alphas there differ (2 below, 1
// above) and the fast path must give each, which only the MVAR path's exact value can
// promise. Two weights well clear of the boundary (0 and 10) are read from the sums.
// (Checked by mutation: an MVAR path that always answers 1 fails the first loop, a
// sums path with its decision swapped fails the second.)
TEST(WindowNoiseId, RnReadingAtItsBoundaryAgreesWithTheReference) {
  Rng rng(26);
  const long n = 600, m = 25;  // 600 / 25 = 24 averages: fewer than 30, so B1 then R(n)
  const std::vector<double> w = white_pm(n, rng), f = flicker(n + 1, rng);
  auto record = [&](double weight) { return plus(w, f, weight); };
  auto reference = [&](double weight) { return identify_noise(record(weight), m, Estimator::oadev, 0); };
  double low = 0.0, high = 10.0;
  ASSERT_EQ(reference(low).method, NoiseIdMethod::b1_ratio_rn);
  ASSERT_EQ(reference(high).method, NoiseIdMethod::b1_ratio_rn);
  ASSERT_EQ(reference(low).alpha, 2);
  ASSERT_EQ(reference(high).alpha, 1);
  for (int step = 0; step < 80 && std::nextafter(low, high) < high; ++step) {
    const double mid = 0.5 * (low + high);
    (reference(mid).alpha == 2 ? low : high) = mid;
  }
  const double boundary = rn_boundary(m);
  const Layout l = layout({{n / 2, 0, n}}, {m});
  for (const double weight : {low, high}) {
    const NoiseIdResult r = reference(weight);
    ASSERT_EQ(r.method, NoiseIdMethod::b1_ratio_rn);
    EXPECT_LT(std::fabs(r.statistic / boundary - 1.0), 1e-10) << "weight " << weight;
    const std::vector<double> phase = record(weight);
    const auto fast = detail::window_alphas(phase, l.windows, l.ms, l.first_point, Estimator::oadev, stable32(), 1);
    EXPECT_EQ(fast, std::vector<int>{r.alpha}) << "weight " << weight;
  }
  EXPECT_EQ(reference(low).alpha, 2);
  EXPECT_EQ(reference(high).alpha, 1);
  for (const double weight : {0.0, 10.0}) {  // clear of the boundary: the sums decide
    const std::vector<double> phase = record(weight);
    const auto fast = detail::window_alphas(phase, l.windows, l.ms, l.first_point, Estimator::oadev, stable32(), 1);
    EXPECT_EQ(fast, std::vector<int>{reference(weight).alpha}) << "weight " << weight;
  }
}

// The R(n) ratio from running sums carries a rounding bound (rn_rounding) that decides
// when the windows' own MVAR and AVAR must be read instead: the bound must cover the
// difference between the sums' ratio and the reference's mvar() / avar() on the window,
// both paths' rounding included. On a phase with a large bias and drift (~1e8 noise
// units at the end, so that the second differences lose ~1e-8 of their value to the
// phase's own rounding) every one of 300 random windows and factors in the R(n) range
// (8 to 29 averages) must lie within its bound. The check has power: the largest
// difference seen must be far above zero (a bound of 0, or one that left out the
// phase's rounding, fails: checked by mutation, with the phase's terms of rn_rounding
// set to 0 the sums' own (2n + 16) eps leaves most windows uncovered), and the bound
// must stay small enough for the sums to decide (its median below 1e-4). Measured:
// largest difference 1.5e-10, median bound 1.1e-5 (the bound is safe by about 1e5).
TEST(WindowNoiseId, RnRoundingBoundCoversTheReferenceRatio) {
  Rng rng(27);
  const long n = 200'000;
  const std::vector<double> phase = biased(n, rng);
  boost::random::uniform_int_distribution<long> pick_length(300, 6000);
  long covered = 0, count = 0;
  double largest = 0.0;
  std::vector<double> bounds;
  for (int k = 0; k < 300; ++k) {
    const long length = pick_length(rng);
    boost::random::uniform_int_distribution<long> pick_start(0, n - length), pick_m(length / 29, length / 8);
    const DavarWindow w{.centre = 0, .start = pick_start(rng), .length = length};
    const long m = std::max(1L, pick_m(rng));
    if (length / m < 8 || term_count(Estimator::mdev, length + 1, m) < 1) continue;
    const std::span<const double> x(phase.data() + w.start, static_cast<std::size_t>(length) + 1);
    const double reference = mvar(x, 1.0, m).variance / avar(x, 1.0, m).variance;
    const detail::WindowRnRatio fast = detail::window_rn_ratio(phase, w, m);
    ASSERT_TRUE(std::isfinite(fast.ratio)) << "window " << k;
    const double difference = std::fabs(fast.ratio / reference - 1.0);
    ++count;
    covered += difference <= fast.bound ? 1 : 0;
    largest = std::max(largest, difference);
    bounds.push_back(fast.bound);
    EXPECT_LE(difference, fast.bound) << "window " << k << ": L " << length << ", m " << m;
  }
  ASSERT_GT(count, 250);
  EXPECT_EQ(covered, count);
  EXPECT_GT(largest, 1e-11);
  std::nth_element(bounds.begin(), bounds.begin() + static_cast<long>(bounds.size() / 2), bounds.end());
  EXPECT_LT(bounds[bounds.size() / 2], 1e-4);
  std::printf("R(n) by sums: %ld windows, largest difference %.3g, median bound %.3g\n", count, largest,
              bounds[bounds.size() / 2]);
}
