// Each noise term alone, and all of them mixed: the Monte Carlo mean of the overlapping
// AVAR lies within the Monte Carlo standard errors of the truth's exact expected curve
// at every octave tau up to N/8 (3 SE simultaneous over the suite: see mc.hpp). Records
// of N = 2^14 samples at 100 Hz, 200 trials each; trial t uses seed base + t with a
// fixed base per test. Each noise curve must also resolve a 2 % AVAR error (1 % in ADEV)
// at m = 1, so that a wrong scale factor could not pass.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>

#include "gyronoise/core/noise_model.hpp"
#include "gyronoise/simulator/expected.hpp"
#include "flicker.hpp"
#include "generators.hpp"
#include "gyronoise/simulator/simulate.hpp"
#include "mc.hpp"

using namespace gyronoise;
using namespace gyronoise::simulator;

namespace {

constexpr double kRate = 100.0, kTau0 = 1.0 / kRate;
constexpr std::size_t kSamples = 1 << 14;
constexpr int kTrials = 200;

Scenario one_axis(std::size_t samples = kSamples) {
  Scenario s;
  s.sample_rate_hz = kRate;
  s.duration_s = static_cast<double>(samples) / kRate;
  s.axes = {AxisSpec{}};
  return s;
}

/// A burst over the whole record: a sinusoid with a random phase per seed.
void add_whole_record_sinusoid(Scenario& s, double f, double amplitude) {
  VibrationBurst b;
  b.start_s = 0.0;
  b.duration_s = s.duration_s;
  b.vibration = {f, amplitude, 0.0};
  s.bursts.push_back(b);
}

/// Runs the MC over simulate() and compares with the truth's exact expected ADEV.
void check_scenario(const Scenario& s, std::uint64_t base_seed, const std::string& what, bool random = true) {
  const Truth truth = make_truth(s);
  ASSERT_EQ(truth.axes.size(), 1u);
  ASSERT_EQ(truth.axes[0].segments.size(), 1u);
  const auto& curve = truth.axes[0].segments[0].expected_adev;
  const long max_m = static_cast<long>(s.sample_count()) / 8;
  ASSERT_GE(static_cast<long>(curve.size()), static_cast<long>(mc::octaves(max_m).size()));
  const auto stats = mc::monte_carlo_oavar(kTrials, kTau0, max_m, [&](int t) {
    SimulateOptions o;
    o.seed = base_seed + static_cast<std::uint64_t>(t);
    return simulate(s, o).axes[0].values;
  });
  mc::expect_within(stats, [&](long m) {
    for (const auto& p : curve)
      if (p.m == m) return p.adev * p.adev;
    ADD_FAILURE() << "no truth at m=" << m;
    return 0.0;
  }, what);
  if (random) {
    EXPECT_LT(mc::resolution(stats, 0), 0.02) << what << ": the MC cannot resolve a 2 % error at m = 1";
  }
}

}  // namespace

TEST(TermMonteCarlo, WhiteAngleQuantization) {
  Scenario s = one_axis();
  s.axes[0].coefficients.Q = 1e-5;
  check_scenario(s, 1000, "Q");
}

TEST(TermMonteCarlo, AngleRandomWalk) {
  Scenario s = one_axis();
  s.axes[0].coefficients.N = 1e-4;
  check_scenario(s, 2000, "N");
}

TEST(TermMonteCarlo, ExactFlicker) {
  Scenario s = one_axis();
  s.axes[0].coefficients.B = 1e-4;
  check_scenario(s, 3000, "B exact");
}

// The exact generator starts from rest, so over a record of N samples E[OAVAR] is below
// the stationary Kasdin form by 0.77 % at m = N/8 and 1.85 % at N/4 (expected.hpp). The
// truth's record expectation (kasdin_flicker_record_oavar_unit) must match the Monte
// Carlo at every octave, and the MC must resolve the effect: its detectable bias
// (critical_z SE, mc.hpp) is below the effect at N/8 and N/4, and the stationary form
// fails there. Short records make the MC cheap: N = 64 (the relative effect depends on
// m/N only), 250,000 trials of ExactFlicker itself (seeds 14000 + t); the expected
// separation from the stationary form is ~7.6 SE at N/8 and ~11 SE at N/4.
TEST(TermMonteCarlo, ExactFlickerRecordExpectationAtNOver8AndNOver4) {
  constexpr long n = 64;
  const auto stats = mc::monte_carlo_oavar(250000, 1.0, n / 4, [&](int t) {
    NormalSource white(14000 + static_cast<std::uint64_t>(t), 0, StreamTerm::flicker);
    const ExactFlicker flicker(n, white);
    return std::vector<double>(flicker.samples().begin(), flicker.samples().end());
  });
  mc::expect_within(stats, [](long m) { return kasdin_flicker_record_oavar_unit(m, 0, n); }, "exact flicker, N = 64");
  for (std::size_t i = stats.m.size() - 2; i < stats.m.size(); ++i) {  // m = N/8, N/4
    const long m = stats.m[i];
    const double record = kasdin_flicker_record_oavar_unit(m, 0, n), stationary = kasdin_flicker_avar_unit(m);
    EXPECT_LT(mc::resolution(stats, i), 1.0 - record / stationary) << "the MC cannot resolve the effect at m=" << m;
    EXPECT_GT(std::fabs(stats.mean[i] - stationary), mc::critical_z() * stats.se[i])
        << "the stationary form should fail at m=" << m;
  }
}

TEST(TermMonteCarlo, StreamingFlicker) {
  Scenario s = one_axis();
  s.axes[0].coefficients.B = 1e-4;
  s.flicker = FlickerMethod::streaming;
  check_scenario(s, 4000, "B streaming");
}

TEST(TermMonteCarlo, RateRandomWalk) {
  Scenario s = one_axis();
  s.axes[0].coefficients.K = 1e-5;
  check_scenario(s, 5000, "K");
}

// Deterministic: every trial gives R^2 tau^2 / 2 up to rounding (SE = 0; the floor of
// 1e-9 relative covers the double-precision phase sums).
TEST(TermMonteCarlo, RateRamp) {
  Scenario s = one_axis();
  s.axes[0].coefficients.R = 1e-6;
  check_scenario(s, 6000, "R", false);
}

TEST(TermMonteCarlo, GaussMarkov) {
  Scenario s = one_axis();
  s.axes[0].gauss_markov = {1e-3, 0.5};
  check_scenario(s, 7000, "Gauss-Markov");
}

// The real quantizer, dithered by white rate noise whose per-sample angle step
// N sqrt(tau0) = 1e-5 rad is 5 D: the characteristic function of the step at 2 pi / D is
// exp(-(2 pi 5)^2 / 2) ~ 1e-214, so the quantization error is uniform and white
// (Widrow's theorem) and the D^2/12 white-angle form is exact to that order.
TEST(TermMonteCarlo, RealQuantizerDitheredByWhiteNoise) {
  Scenario s = one_axis();
  s.axes[0].coefficients.N = 1e-4;
  s.axes[0].quantizer_step = 2e-6;
  check_scenario(s, 8000, "quantizer + N");
}

// A real quantizer that the white noise does NOT dither: the angle moves by
// N sqrt(tau0) = 0.3 D per sample. The truth keeps the dithered form and says so: its
// quantizer_bound must cover the Monte Carlo's departure from it, and that departure is
// real (the MC rejects the dithered value at m = 1). The departure is the one derived in
// expected.hpp, computed here on its own: with only white rate noise the increment over
// d samples is N(0, N^2 d tau0), rho_k(d) = exp(-2 pi^2 k^2 N^2 d tau0 / D^2), and
//   E[AVAR] = N^2 / tau + (D^2 / (4 pi^2 tau^2)) sum_k (6 - 8 rho_k(m) + 2 rho_k(2m)) / k^2,
// which the MC must match (3 SE simultaneous, mc.hpp). 2^16 samples, 100 trials, seeds
// 15000 + t; the start before the angle spreads over D (~5 samples) weighs ~1e-4 SE.
TEST(TermMonteCarlo, RealQuantizerBelowItsDitherIsBoundedAndMatchesTheExactForm) {
  const double n_coef = 1e-4, step = n_coef * std::sqrt(kTau0) / 0.3;
  Scenario s = one_axis(1 << 16);
  s.axes[0].coefficients.N = n_coef;
  s.axes[0].quantizer_step = step;
  const auto truth = make_truth(s);  // kept: curve refers into it
  const auto& curve = truth.axes[0].segments[0].expected_adev;
  const auto stats = mc::monte_carlo_oavar(100, kTau0, 8, [&](int t) {
    SimulateOptions o;
    o.seed = 15000 + static_cast<std::uint64_t>(t);
    return simulate(s, o).axes[0].values;
  });
  const double pi = std::numbers::pi;
  const auto exact = [&](long m) {
    const auto rho = [&](int k, long lag) {
      return std::exp(-2 * pi * pi * k * k * n_coef * n_coef * static_cast<double>(lag) * kTau0 / (step * step));
    };
    double sum = 0.0;
    for (int k = 1; k <= 100000; ++k) sum += (6 - 8 * rho(k, m) + 2 * rho(k, 2 * m)) / (static_cast<double>(k) * k);
    const double tau = static_cast<double>(m) * kTau0;
    return n_coef * n_coef / tau + step * step / (4 * pi * pi * tau * tau) * sum;
  };
  mc::expect_within(stats, exact, "quantizer at 0.3 D per sample, exact form");
  for (std::size_t i = 0; i < stats.m.size(); ++i) {
    const double dithered = curve[i].adev * curve[i].adev;
    EXPECT_LE(std::fabs(stats.mean[i] - dithered), curve[i].quantizer_bound * dithered + mc::critical_z() * stats.se[i])
        << "the stated bound must cover the departure at m=" << stats.m[i];
  }
  const double dithered1 = curve[0].adev * curve[0].adev;
  EXPECT_GT(std::fabs(stats.mean[0] - dithered1), mc::critical_z() * stats.se[0]) << "the dithered form should fail at m = 1";
  EXPECT_GT(curve[0].quantizer_bound, std::fabs(exact(1) / dithered1 - 1)) << "the bound is a bound";
}

// The self-dithered quantizer above (5 D per sample) and tactical_grade's (4.2 D): the
// stated bound is negligible, the dithered form exact to double precision.
TEST(TermMonteCarlo, SelfDitheredQuantizerBoundIsNegligible) {
  Scenario s = one_axis();
  s.axes[0].coefficients.N = 1e-4;
  s.axes[0].quantizer_step = 2e-6;
  const auto truth = make_truth(s);  // a range-for over a member of a temporary would dangle
  for (const auto& p : truth.axes[0].segments[0].expected_adev) EXPECT_LT(p.quantizer_bound, 1e-100) << p.m;
}

TEST(TermMonteCarlo, SinusoidWithRandomPhase) {
  Scenario s = one_axis();
  add_whole_record_sinusoid(s, 7.3, 1e-3);
  check_scenario(s, 9000, "sinusoid", false);
}

TEST(TermMonteCarlo, MixtureOfAllTerms) {
  Scenario s = one_axis();
  s.axes[0].coefficients = {2e-6, 1e-4, 5e-5, 2e-5, 1e-6};
  s.axes[0].gauss_markov = {2e-4, 0.3};
  s.axes[0].quantizer_step = 2e-6;
  s.axes[0].bias = 0.01;
  add_whole_record_sinusoid(s, 13.1, 2e-4);
  check_scenario(s, 10000, "mixture");
}

// The flicker plateau: at m = 16, 32, 64 the exact ADEV is within 0.23 % of 0.66428 B;
// the MC mean over 200 records of 2^15 samples resolves ADEV to <= 0.25 % (1 SE at
// m = 64), so the 1 % criterion has a margin of > 3 SE.
TEST(TermMonteCarlo, FlickerPlateauWithinOnePercent) {
  const double b = 1e-4;
  Scenario s = one_axis(1 << 15);
  s.axes[0].coefficients.B = b;
  const auto stats = mc::monte_carlo_oavar(kTrials, kTau0, 64, [&](int t) {
    SimulateOptions o;
    o.seed = 11000 + static_cast<std::uint64_t>(t);
    return simulate(s, o).axes[0].values;
  });
  const double plateau = model::bias_instability_factor() * b;
  for (std::size_t i = 4; i < stats.m.size(); ++i) {  // m = 16, 32, 64
    EXPECT_NEAR(std::sqrt(stats.mean[i]) / plateau, 1.0, 0.01) << "m=" << stats.m[i];
    EXPECT_LT(0.5 * stats.se[i] / stats.mean[i], 0.0033) << "MC resolution at m=" << stats.m[i];
  }
}

// RRW at m = 1 (and every octave): the interval-average generator has no spurious term,
// K^2 tau / 3 within 3 SE; the point-sampled walk, which adds K^2 tau0^2 / (6 tau) (50 %
// at m = 1), fails that same test by far and matches its own formula instead. So the
// test is able to fail.
TEST(TermMonteCarlo, RateRandomWalkHasNoSpuriousTermAtSmallTau) {
  const double k = 1e-5;
  auto run = [&](RateRandomWalk::Sampling sampling, std::uint64_t base) {
    return mc::monte_carlo_oavar(kTrials, kTau0, static_cast<long>(kSamples) / 8, [&](int t) {
      RateRandomWalk walk(NormalSource(base + static_cast<std::uint64_t>(t), 0, StreamTerm::rate_random_walk), kRate,
                          sampling);
      std::vector<double> y(kSamples, 0.0);
      walk.add(y, CoefficientBlock::fixed(k));
      return y;
    });
  };
  const auto exact = run(RateRandomWalk::Sampling::interval_average, 12000);
  mc::expect_within(exact, [&](long m) { return rate_random_walk_avar(k, m, kTau0); }, "interval average");

  const auto point = run(RateRandomWalk::Sampling::point, 13000);
  mc::expect_within(point, [&](long m) { return point_sampled_rate_random_walk_avar(k, m, kTau0); }, "point");
  const double ideal = rate_random_walk_avar(k, 1, kTau0);
  EXPECT_GT(std::fabs(point.mean[0] - ideal), 10.0 * point.se[0])
      << "the point-sampled walk must fail the no-spurious-term test at m = 1";
  EXPECT_NEAR(point.mean[0] / ideal, 1.5, 0.05);
}
