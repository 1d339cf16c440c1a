// Prints the per-tau coverage of the Allan engine's 68.3 % OADEV and ADEV intervals
// under the default identification (NoiseIdPolicy::automatic), Stable32's per-tau rule
// (Mode::stable32, the default before) and the true alpha, with the alphas the default
// used: the table of docs/validation.md, "Allan intervals at every tau".
// Disabled (it is a measurement, not a check); run it with
//   build/release/tests/test_simulator --gtest_also_run_disabled_tests
//       --gtest_filter='AllanCoverageTable.*'
// Environment: GYRONOISE_COVERAGE_TRIALS (default 400), GYRONOISE_COVERAGE_SAMPLES
// (default 8192).
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <string>

#include "simulator/coverage_support.hpp"

namespace {

long env_or(const char* name, long fallback) {
  const char* text = std::getenv(name);
  return text ? std::strtol(text, nullptr, 10) : fallback;
}

std::string alpha_mix(const std::array<int, 7>& counts, int trials) {
  std::string out;
  for (int a = 2; a >= -4; --a) {
    const int c = counts[static_cast<std::size_t>(a + 4)];
    if (c == 0) continue;
    char buf[32];
    std::snprintf(buf, sizeof buf, "%s%d:%.0f%%", out.empty() ? "" : " ", a, 100.0 * c / trials);
    out += buf;
  }
  return out;
}

void print(gyronoise::analysis::Estimator e, const coverage::NoiseCase& noise, std::uint64_t seed,
           bool one_alpha = true) {
  using namespace gyronoise::analysis;
  const int trials = static_cast<int>(env_or("GYRONOISE_COVERAGE_TRIALS", 400));
  const long samples = env_or("GYRONOISE_COVERAGE_SAMPLES", 8192);
  AllanOptions automatic;
  AllanOptions stable32;
  stable32.noise.mode = NoiseIdPolicy::Mode::stable32;
  AllanOptions known;
  known.noise.mode = NoiseIdPolicy::Mode::fixed;
  known.noise.alpha = noise.alpha;
  const auto a = coverage::tally(noise, e, automatic, samples, trials, seed);
  const auto s = coverage::tally(noise, e, stable32, samples, trials, seed);
  auto k = coverage::tally(noise, e, known, samples, trials, seed);
  if (!one_alpha) k.covered.assign(k.covered.size(), -trials);  // printed as negative: none
  std::printf("\n%s, %s, %ld samples, %d records (seeds %llu..)\n", std::string(name(e)).c_str(),
              noise.name, samples, trials, static_cast<unsigned long long>(seed));
  std::printf("| m | averages | default | Stable32's rule | alpha known | alphas of the default | alphas of Stable32's rule |\n");
  std::printf("|---|---|---|---|---|---|---|\n");
  const auto rate = [trials](int covered) { return static_cast<double>(covered) / trials; };
  for (std::size_t i = 0; i < a.ms.size(); ++i)
    std::printf("| %ld | %ld | %.3f | %.3f | %.3f | %s | %s |\n", a.ms[i], samples / a.ms[i],
                rate(a.covered[i]), rate(s.covered[i]), rate(k.covered[i]),
                alpha_mix(a.alphas[i], trials).c_str(), alpha_mix(s.alphas[i], trials).c_str());
}

}  // namespace

TEST(AllanCoverageTable, DISABLED_Print) {
  using gyronoise::analysis::Estimator;
  for (const Estimator e : {Estimator::oadev, Estimator::adev}) {
    print(e, coverage::kWhite, 41000);
    print(e, coverage::kFlicker, 42000);
    print(e, coverage::kRandomWalk, 43000);
    print(e, coverage::kWhiteThenRandomWalk, 44000, false);
  }
}
