#pragma once
// Coverage of the Allan engine's single-record confidence intervals against the
// simulator's exact truth, per tau over independent records (used by
// test_coverage.cpp, and by its disabled table printer whose output is in
// docs/validation.md, "Allan intervals at every tau").
#include <array>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "gyronoise/analysis/allan.hpp"
#include "gyronoise/analysis/phase.hpp"
#include "gyronoise/simulator/simulate.hpp"

namespace coverage {

/// One pure power-law rate noise (exactly one coefficient non-zero) and its alpha.
struct NoiseCase {
  const char* name;
  double n = 0.0, b = 0.0, k = 0.0;  ///< SI: rad/s/sqrt(Hz), rad/s, rad/s^1.5
  int alpha = 0;
};

inline const NoiseCase kWhite{"white FM (N)", 1e-4, 0, 0, 0};
inline const NoiseCase kFlicker{"flicker FM (B)", 0, 1e-4, 0, -1};
inline const NoiseCase kRandomWalk{"random-walk FM (K)", 0, 0, 1e-5, -2};
/// White FM crossing over to random-walk FM at tau = 0.64 s (m = 64 at 100 Hz), as a
/// gyro's ARW gives way to its rate random walk; no single alpha (alpha unused).
inline const NoiseCase kWhiteThenRandomWalk{"white FM then random-walk FM (N, K)", 1e-4, 0, 2.7e-4, 0};

/// Per averaging factor: how many of `trials` intervals covered the truth, and how
/// often each alpha (index alpha + 4, -4 .. 2) was used for the EDF.
struct Tally {
  std::vector<long> ms;
  std::vector<int> covered;
  std::vector<std::array<int, 7>> alphas;
  std::vector<std::vector<bool>> hits;  ///< [trial][tau]: the interval covered the truth
  int trials = 0;
};

/// OADEV or ADEV (whose expectation is the AVAR truth.json gives) over `trials`
/// records of `samples` rate samples at 100 Hz, seeds base_seed + t, with `options`
/// (taus: octave up to the estimator's stop).
inline Tally tally(const NoiseCase& noise, gyronoise::analysis::Estimator e,
                   const gyronoise::analysis::AllanOptions& options, long samples, int trials,
                   std::uint64_t base_seed) {
  using namespace gyronoise;
  simulator::Scenario s;
  s.sample_rate_hz = 100;
  s.duration_s = static_cast<double>(samples) / s.sample_rate_hz;
  s.axes = {simulator::AxisSpec{}};
  s.axes[0].coefficients.N = noise.n;
  s.axes[0].coefficients.B = noise.b;
  s.axes[0].coefficients.K = noise.k;
  const auto truth = simulator::make_truth(s).axes[0].segments[0].expected_adev;
  Tally out;
  out.trials = trials;
  for (int t = 0; t < trials; ++t) {
    simulator::SimulateOptions o;
    o.seed = base_seed + static_cast<std::uint64_t>(t);
    const auto y = simulator::simulate(s, o).axes[0].values;
    const auto x = analysis::phase_from_rate(y, 0.01);
    const auto curve = analysis::allan(e, x, 0.01, options);
    if (t == 0) {
      for (const auto& p : curve.points) out.ms.push_back(p.m);
      out.covered.assign(out.ms.size(), 0);
      out.alphas.assign(out.ms.size(), {});
    }
    out.hits.emplace_back(out.ms.size(), false);
    for (std::size_t i = 0; i < out.ms.size(); ++i) {
      const auto& p = curve.points.at(i);
      double exact = -1.0;
      for (const auto& point : truth)
        if (point.m == p.m) exact = point.adev;
      if (exact <= 0.0) throw std::logic_error("no truth at m = " + std::to_string(p.m));
      const bool hit = p.ci_low <= exact && exact <= p.ci_high;
      out.covered[i] += hit;
      out.hits.back()[i] = hit;
      out.alphas[i].at(static_cast<std::size_t>(p.alpha + 4)) += 1;
    }
  }
  return out;
}

}  // namespace coverage
