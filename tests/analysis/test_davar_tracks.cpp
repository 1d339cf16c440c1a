// Coefficient tracks (analysis::coefficient_tracks, docs/davar-tracks.md): the warm
// start changes nothing but speed, a step in N is followed with the lag a centred
// window implies, short windows do not resolve B or K, threads change no bit, bad
// options are InputErrors. Surfaces are built here the plain way, allan() on each
// window's phase slice (what davar_reference does), so these tests need no engine.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "gyronoise/analysis/allan.hpp"
#include "gyronoise/analysis/davar_tracks.hpp"
#include "gyronoise/core/error.hpp"
#include "noise_support.hpp"

using namespace gyronoise;
using namespace gyronoise::analysis;

namespace {

constexpr double kTau0 = 0.01;  // 100 Hz
const units::Unit& rad_per_s() { return units::si_unit(units::Dimension::rate); }

/// Centred windows of `length` rate samples every `step` samples, wholly inside a record
/// of n rate samples (phase points [start, start + length]).
std::vector<DavarWindow> centred_windows(long n, long length, long step) {
  std::vector<DavarWindow> w;
  const long half = (length - 1) / 2;
  for (long c = half; c + half < n; c += step) w.push_back({.centre = c, .start = c - half, .length = length});
  return w;
}

/// The octave averaging factors up to floor(L / 3) (the seed's Eq. 14), as listed taus.
TauGrid octave_to_third(long length) {
  TauGrid g;
  g.kind = TauGrid::Kind::list;
  for (long m = 1; m <= length / 3; m *= 2) g.taus_s.push_back(static_cast<double>(m) * kTau0);
  return g;
}

/// The plain surface: allan() on each window's phase.
DavarSurface plain_surface(const std::vector<double>& phase, const std::vector<DavarWindow>& windows) {
  DavarSurface s;
  s.estimator = Estimator::oadev;
  s.windows = windows;
  s.rate_unit = rad_per_s();
  s.tau0_s = kTau0;
  s.first_point.push_back(0);
  std::vector<AllanPoint> points;
  for (const auto& w : windows) {
    AllanOptions o;
    o.taus = octave_to_third(w.length);
    const std::span<const double> slice(phase.data() + w.start, static_cast<std::size_t>(w.length + 1));
    const AllanCurve c = allan(Estimator::oadev, slice, kTau0, rad_per_s(), o);
    points.insert(points.end(), c.points.begin(), c.points.end());
    s.first_point.push_back(points.size());
  }
  return DavarSurface::from_points(s.estimator, s.windows, s.first_point, points, s.rate_unit, s.tau0_s);
}

/// White FM rate samples with N (rad/sqrt(s)) = n_before up to sample `step_at`, n_after
/// from there: sample standard deviation N / sqrt(tau0).
std::vector<double> white_fm_phase(long n, double n_before, double n_after, long step_at, unsigned seed) {
  test::Rng rng(seed);
  std::vector<double> y = test::white(n, rng);
  for (long i = 0; i < n; ++i) y[static_cast<std::size_t>(i)] *= (i < step_at ? n_before : n_after) / std::sqrt(kTau0);
  std::vector<double> x = test::integrate(y);
  for (auto& v : x) v *= kTau0;  // phase in rad: the running sum of rate * tau0
  return x;
}

const TermEstimate& term(const TrackPoint& p, NoiseTerm t) { return p.terms[static_cast<std::size_t>(t)]; }

}  // namespace

// Every window's track point is plain fit() of that window's curve (cold, the shared
// cache) with the resolved rule applied: the warm start and the per-call cache change
// nothing beyond the solver's tolerance. Ceres stops at a relative cost change of 1e-13;
// along a weakly determined term the cost is flat (quadratic in the distance d from the
// optimum, 0.5 (d / se)^2), so the stop leaves d ~ sqrt(2e-13 cost) se ~ 1e-6 se at
// most (cost ~ a few): compared to the larger of value and upper bound (>= se / 2 or
// so), 1e-6 relative. Observed: 1.8e-7 (printed).
TEST(DavarTracks, EqualPlainFitPerWindow) {
  const long n = 20000;
  const auto phase = white_fm_phase(n, 1e-3, 1e-3, n, 7);
  const DavarSurface surface = plain_surface(phase, centred_windows(n, 1001, 50));
  const TrackOptions options;
  const CoefficientTracks tracks = coefficient_tracks(surface, options);
  ASSERT_EQ(tracks.points.size(), surface.windows.size());
  FitOptions plain;
  plain.terms = options.terms;
  double largest = 0.0;  // the largest difference seen, relative to its scale (reported)
  for (std::size_t k = 0; k < surface.windows.size(); ++k) {
    const FitResult f = fit(fit_input(surface.curve(k)), plain);
    const TrackPoint& p = tracks.points[k];
    ASSERT_TRUE(p.ok) << p.failure;
    EXPECT_NEAR(p.chi2_per_dof, f.chi2_per_dof, 1e-6 * std::max(1.0, f.chi2_per_dof)) << "window " << k;
    for (auto t : {NoiseTerm::N, NoiseTerm::B, NoiseTerm::K}) {
      const TermEstimate& a = term(p, t);
      const TermEstimate& b = f[t];
      ASSERT_TRUE(a.fitted);
      const double scale = std::max({b.value, b.ci_high, 1e-30});
      largest = std::max(largest, std::fabs(a.value - b.value) / scale);
      EXPECT_NEAR(a.value, b.value, 1e-6 * scale) << "window " << k << " term " << symbol(t);
      EXPECT_NEAR(a.z_score, b.z_score, 1e-6 * std::max(1.0, b.z_score)) << "window " << k << " term " << symbol(t);
      EXPECT_EQ(a.resolved, b.has_interval && b.z_score >= 2.0) << "window " << k << " term " << symbol(t);
      if (a.resolved) {
        EXPECT_NEAR(a.ci_low, b.ci_low, 1e-6 * scale);
        EXPECT_NEAR(a.ci_high, b.ci_high, 1e-6 * scale);
      } else {
        EXPECT_EQ(a.ci_low, 0.0);
        EXPECT_GE(a.ci_high, a.value);
      }
    }
  }
  RecordProperty("largest_relative_difference", std::to_string(largest));
  std::printf("largest relative difference from plain fit(): %.3g\n", largest);
  // One window length, one grid: one table built, every other window a hit.
  EXPECT_EQ(tracks.cache.lookups, surface.windows.size());
  EXPECT_EQ(tracks.cache.built, 1u);
}

// A white FM record whose N doubles at the middle. Away from the step (the window wholly
// on one side) the N track covers the truth at the nominal rate; across it, the centred
// window of L samples at centre c holds a fraction f = (c - t0) / L + 1/2 of the new
// noise, so its short-tau AVAR (which fixes N) is ((1 - f) N1^2 + f N2^2) / tau, and the
// track reaches the midpoint level (N1 + N2) / 2 = 1.5 N1 where 1 + 3 f = 2.25, f = 5/12:
// at c = t0 - L / 12 (docs/davar-tracks.md, "The lag of a track"). The track starts to
// move L / 2 before the step and settles L / 2 after it.
TEST(DavarTracks, StepInNFollowedWithTheWindowsLag) {
  const long n = 120000, length = 1001, step = 25, t0 = n / 2;
  const double n1 = 1e-3, n2 = 2e-3;
  const auto phase = white_fm_phase(n, n1, n2, t0, 11);
  const DavarSurface surface = plain_surface(phase, centred_windows(n, length, step));
  TrackOptions options;
  options.threads = 2;
  const CoefficientTracks tracks = coefficient_tracks(surface, options);

  long away = 0, missed = 0, in_transition = 0, above_mid = 0;
  const double mid = 0.5 * (n1 + n2);
  for (std::size_t k = 0; k < surface.windows.size(); ++k) {
    const TrackPoint& p = tracks.points[k];
    ASSERT_TRUE(p.ok) << p.failure;
    const TermEstimate& e = term(p, NoiseTerm::N);
    const long c = surface.windows[k].centre;
    const long half = (length - 1) / 2;
    if (c + half < t0 || c - half >= t0) {
      const double truth = c < t0 ? n1 : n2;
      ++away;
      EXPECT_TRUE(e.resolved) << "window " << k;
      if (!(e.ci_low <= truth && truth <= e.ci_high)) ++missed;
    } else {
      ++in_transition;
      if (e.value >= mid) ++above_mid;
    }
  }
  // Coverage: the windows overlap, so only about (record / L) of them are independent;
  // the miss fraction's standard error is then sqrt(p (1 - p) L / (windows' span)).
  // Allowed: 5 % + 4 standard errors (the lower side is not tested: too few windows).
  const double miss = static_cast<double>(missed) / static_cast<double>(away);
  const double independent = static_cast<double>(away * step) / static_cast<double>(length);
  EXPECT_LT(miss, 0.05 + 4.0 * std::sqrt(0.05 * 0.95 / independent)) << missed << " of " << away;

  // The crossing, estimated from the count of transition windows above the midpoint
  // (robust to the track's noise): c_x = (t0 + L/2) - count * step.
  const double crossing = static_cast<double>(t0 + length / 2) - static_cast<double>(above_mid * step);
  const double expected = static_cast<double>(t0) - static_cast<double>(length) / 12.0;
  // The track's noise: N fitted to about 3 % (EDF ~ L at the shortest taus, widened by
  // the N-B-K collinearity) against a slope dN/dc = (N2^2 - N1^2) / (2 N L) ~ N1 / L, so
  // each window's crossing scatters by ~0.045 L; the count averages ~L / (step) windows
  // that are correlated over ~L / step, leaving about that. 0.15 L is over 3 of them.
  std::printf("miss %.4f of %ld windows (allowed %.4f); crossing %.1f, expected %.1f (step at %ld)\n", miss, away,
              0.05 + 4.0 * std::sqrt(0.05 * 0.95 / independent), crossing, expected, t0);
  EXPECT_NEAR(crossing, expected, 0.15 * static_cast<double>(length))
      << in_transition << " transition windows, " << above_mid << " above the midpoint";
  EXPECT_LT(std::fabs(crossing - static_cast<double>(t0)), 0.5 * static_cast<double>(length));
}

// On a white FM record, a 10 s window (1001 samples at 100 Hz) has no information on B
// or K: they stay unresolved (z < 2, one-sided bound) in nearly every window. Under the
// null a = 0 the estimate of a is about normal around 0, clipped at 0, so z >= 2 has a
// chance of about 2.3 %; over ~n / L = 30 independent windows the fraction's standard
// error is sqrt(0.023 * 0.977 / 30) = 0.027: allowed 0.023 + 4 x 0.027 = 0.13.
TEST(DavarTracks, ShortWindowsDoNotResolveBOrK) {
  const long n = 30000, length = 1001;
  const auto phase = white_fm_phase(n, 1e-3, 1e-3, n, 23);
  const DavarSurface surface = plain_surface(phase, centred_windows(n, length, 50));
  const CoefficientTracks tracks = coefficient_tracks(surface);
  long b = 0, k = 0, nn = 0;
  for (const auto& p : tracks.points) {
    ASSERT_TRUE(p.ok);
    b += term(p, NoiseTerm::B).resolved;
    k += term(p, NoiseTerm::K).resolved;
    nn += term(p, NoiseTerm::N).resolved;
    for (auto t : {NoiseTerm::B, NoiseTerm::K}) {
      if (!term(p, t).resolved) {
        EXPECT_EQ(term(p, t).ci_low, 0.0);
      }
    }
  }
  const double windows = static_cast<double>(tracks.points.size());
  EXPECT_LT(static_cast<double>(b) / windows, 0.13);
  EXPECT_LT(static_cast<double>(k) / windows, 0.13);
  EXPECT_EQ(nn, static_cast<long>(tracks.points.size()));  // N is what the window does resolve
}

// Automatic terms (terms = nullopt): each window selects its own model, cold, equal to
// plain fit() with automatic terms; on white FM N is kept and resolved in every window.
TEST(DavarTracks, AutomaticTermsPerWindow) {
  const long n = 10000;
  const auto phase = white_fm_phase(n, 1e-3, 1e-3, n, 31);
  const DavarSurface surface = plain_surface(phase, centred_windows(n, 1001, 200));
  TrackOptions options;
  options.terms.reset();
  const CoefficientTracks tracks = coefficient_tracks(surface, options);
  EXPECT_EQ(tracks.terms.size(), 5u);
  for (std::size_t k = 0; k < tracks.points.size(); ++k) {
    const TrackPoint& p = tracks.points[k];
    ASSERT_TRUE(p.ok) << p.failure;
    EXPECT_TRUE(term(p, NoiseTerm::N).fitted && term(p, NoiseTerm::N).resolved) << k;
    const FitResult f = fit(fit_input(surface.curve(k)), FitOptions{});
    for (auto t : kAllTerms) {
      EXPECT_EQ(term(p, t).fitted, f[t].fitted) << k << " " << symbol(t);
      EXPECT_NEAR(term(p, t).value, f[t].value, 1e-6 * std::max({f[t].value, f[t].ci_high, 1e-30}));
    }
  }
}

// Fixed chunk boundaries: 1, 2 and 3 threads give the same bits.
TEST(DavarTracks, ThreadCountGivesIdenticalBits) {
  const long n = 30000;
  const auto phase = white_fm_phase(n, 1e-3, 2e-3, n / 2, 5);
  const DavarSurface surface = plain_surface(phase, centred_windows(n, 801, 50));
  ASSERT_GT(surface.windows.size(), 3 * kTrackChunkWindows);
  TrackOptions options;
  const CoefficientTracks one = coefficient_tracks(surface, options);
  for (int threads : {2, 3}) {
    options.threads = threads;
    const CoefficientTracks other = coefficient_tracks(surface, options);
    ASSERT_EQ(other.points.size(), one.points.size());
    for (std::size_t w = 0; w < one.points.size(); ++w) {
      const TrackPoint& a = one.points[w];
      const TrackPoint& b = other.points[w];
      EXPECT_EQ(std::memcmp(&a.chi2_per_dof, &b.chi2_per_dof, sizeof(double)), 0);
      EXPECT_EQ(std::memcmp(&a.p_value, &b.p_value, sizeof(double)), 0);
      for (std::size_t t = 0; t < 5; ++t) {
        EXPECT_EQ(std::memcmp(&a.terms[t].value, &b.terms[t].value, sizeof(double)), 0) << w;
        EXPECT_EQ(std::memcmp(&a.terms[t].ci_low, &b.terms[t].ci_low, sizeof(double)), 0) << w;
        EXPECT_EQ(std::memcmp(&a.terms[t].ci_high, &b.terms[t].ci_high, sizeof(double)), 0) << w;
        EXPECT_EQ(a.terms[t].resolved, b.terms[t].resolved) << w;
      }
    }
  }
}

// Window lengths changing at every step (three lengths in turn): each table is built once.
TEST(DavarTracks, TablesCachedByWindowLength) {
  const long n = 12000;
  const auto phase = white_fm_phase(n, 1e-3, 1e-3, n, 3);
  std::vector<DavarWindow> windows;
  const long lengths[] = {601, 801, 1001};
  for (long c = 600, i = 0; c + 600 < n; c += 40, ++i) {
    const long l = lengths[i % 3];
    windows.push_back({.centre = c, .start = c - (l - 1) / 2, .length = l});
  }
  const DavarSurface surface = plain_surface(phase, windows);
  const CoefficientTracks tracks = coefficient_tracks(surface);
  EXPECT_EQ(tracks.cache.lookups, windows.size());
  EXPECT_EQ(tracks.cache.built, 3u);
  EXPECT_DOUBLE_EQ(tracks.cache.hit_rate(), 1.0 - 3.0 / static_cast<double>(windows.size()));
}

// A window whose curve cannot be fitted (a constant stretch: zero deviations) is flagged
// with the rule it broke, no NaN; its neighbours are fitted (the next one cold).
TEST(DavarTracks, UnfittableWindowFlagged) {
  const long n = 8000;
  const auto phase = white_fm_phase(n, 1e-3, 1e-3, n, 9);
  DavarSurface surface = plain_surface(phase, centred_windows(n, 1001, 100));
  const std::size_t bad = 3;
  for (std::size_t j = 0; j < surface.count(bad); ++j) surface.deviation(bad, j) = 0.0;
  const CoefficientTracks tracks = coefficient_tracks(surface);
  for (std::size_t k = 0; k < tracks.points.size(); ++k) {
    const TrackPoint& p = tracks.points[k];
    EXPECT_EQ(p.ok, k != bad) << k;
    for (const auto& t : p.terms) {
      EXPECT_TRUE(std::isfinite(t.value) && std::isfinite(t.ci_low) && std::isfinite(t.ci_high));
    }
  }
  EXPECT_NE(tracks.points[bad].failure.find("deviation"), std::string::npos) << tracks.points[bad].failure;
  EXPECT_FALSE(term(tracks.points[bad], NoiseTerm::N).fitted);
}

namespace {
void expect_input_error(const DavarSurface& s, const TrackOptions& o, const std::string& key) {
  try {
    coefficient_tracks(s, o);
    ADD_FAILURE() << "no InputError for key " << key;
  } catch (const InputError& e) {
    EXPECT_EQ(e.context().key, key) << e.what();
  }
}
}  // namespace

TEST(DavarTracks, BadOptionsAreInputErrors) {
  const long n = 4000;
  const auto phase = white_fm_phase(n, 1e-3, 1e-3, n, 1);
  const DavarSurface surface = plain_surface(phase, centred_windows(n, 1001, 500));
  TrackOptions o;
  o.fit.method = FitMethod::slopes;
  expect_input_error(surface, o, "method");
  o = {};
  o.fit.method = FitMethod::unweighted;
  expect_input_error(surface, o, "method");
  o = {};
  o.threads = 0;
  expect_input_error(surface, o, "threads");
  o.threads = 257;
  expect_input_error(surface, o, "threads");
  o = {};
  o.terms = std::vector<NoiseTerm>{};
  expect_input_error(surface, o, "terms");
  o = {};
  o.fit.confidence = 1.0;
  expect_input_error(surface, o, "confidence");
  DavarSurface no_unit = surface;
  no_unit.rate_unit.reset();
  expect_input_error(no_unit, {}, "unit");
  DavarSurface dimensionless = surface;
  dimensionless.rate_unit = units::si_unit(units::Dimension::dimensionless);
  expect_input_error(dimensionless, {}, "unit");
  DavarSurface hadamard = surface;
  hadamard.estimator = Estimator::ohdev;
  expect_input_error(hadamard, {}, "estimator");
}
