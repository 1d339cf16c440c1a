// The single-run confidence intervals of the Allan engine (analysis::allan, OADEV, 68.3 %)
// cover the simulator's exact truth at close to their nominal rate at every tau of the
// octave grid (m = 1 .. 1024 on 8192 samples, down to 8 tau-averages), for white,
// flicker and random-walk rate noise, with the true noise type (NoiseIdPolicy::fixed:
// the EDF and the truth are both under test) and with the default automatic
// identification (identify_alphas_carried, noise_id.hpp; per-tau table in
// docs/validation.md, "Allan intervals at every tau").
//
// Tolerance: over T = 600 independent records the number of intervals that cover the
// truth at one tau is binomial(T, p), p = 0.683 nominal, standard deviation
// sigma = sqrt(p (1 - p) / T) = 0.019. Checked together: 6 curves x 11 taus, and per
// curve two pooled rates (all taus; the taus with fewer than kTrustedAverages
// averages, where the identification is carried over), 78 comparisons at the 3-sigma
// false-alarm rate in all (Bonferroni: |rate - p| <= 4.14 of its standard error). A
// pooled rate's standard error is measured, not assumed: the taus of one record are
// correlated, so it is the standard deviation over the records of each record's
// fraction of covering taus, over sqrt(T). The seeds (31000.., 32000.., 33000..) are
// the ones this test had before it covered every tau.
#include <gtest/gtest.h>

#include <cmath>

#include <boost/math/distributions/normal.hpp>

#include "gyronoise/analysis/noise_id.hpp"
#include "simulator/coverage_support.hpp"

using namespace gyronoise;

namespace {

constexpr int kTrials = 600;
constexpr long kSamples = 8192;
constexpr double kNominal = 0.683;
constexpr int kComparisons = 78;

double critical_z() {
  return boost::math::quantile(boost::math::normal(), 1.0 - 0.0027 / (2.0 * kComparisons));
}

/// Rate at which the intervals at the taus `in` cover, with its measured standard error.
struct Pooled {
  double rate = 0.0, se = 0.0;
};
Pooled pooled(const coverage::Tally& t, const std::function<bool(long m)>& in) {
  std::vector<double> per_record;
  for (const auto& hits : t.hits) {
    double sum = 0.0, count = 0.0;
    for (std::size_t i = 0; i < t.ms.size(); ++i)
      if (in(t.ms[i])) sum += hits[i], count += 1.0;
    per_record.push_back(sum / count);
  }
  double mean = 0.0, m2 = 0.0;
  for (const double v : per_record) mean += v;
  mean /= static_cast<double>(per_record.size());
  for (const double v : per_record) m2 += (v - mean) * (v - mean);
  const double n = static_cast<double>(per_record.size());
  return {mean, std::sqrt(m2 / (n - 1.0) / n)};
}

void check_coverage(const coverage::NoiseCase& noise, bool automatic, std::uint64_t base_seed) {
  analysis::AllanOptions options;
  options.confidence = kNominal;
  if (!automatic) {
    options.noise.mode = analysis::NoiseIdPolicy::Mode::fixed;
    options.noise.alpha = noise.alpha;
  }
  const std::string what = std::string(noise.name) + (automatic ? ", alpha identified" : ", alpha known");
  const auto t = coverage::tally(noise, analysis::Estimator::oadev, options, kSamples, kTrials, base_seed);
  ASSERT_EQ(t.ms.back(), 1024) << "every octave tau up to the estimator's stop";
  const double z = critical_z();
  const double sigma = std::sqrt(kNominal * (1 - kNominal) / kTrials);
  for (std::size_t i = 0; i < t.ms.size(); ++i)
    EXPECT_NEAR(static_cast<double>(t.covered[i]) / kTrials, kNominal, z * sigma)
        << what << ": m = " << t.ms[i];
  const Pooled all = pooled(t, [](long) { return true; });
  EXPECT_NEAR(all.rate, kNominal, z * all.se) << what << ": pooled over every tau";
  const Pooled long_taus = pooled(t, [](long m) { return kSamples / m < analysis::kTrustedAverages; });
  EXPECT_NEAR(long_taus.rate, kNominal, z * long_taus.se) << what << ": pooled over m >= N/128";
}

}  // namespace

TEST(AllanIntervals, CoverWhiteNoiseTruth) {
  check_coverage(coverage::kWhite, false, 31000);
  check_coverage(coverage::kWhite, true, 31000);
}
TEST(AllanIntervals, CoverFlickerTruth) {
  check_coverage(coverage::kFlicker, false, 32000);
  check_coverage(coverage::kFlicker, true, 32000);
}
TEST(AllanIntervals, CoverRandomWalkTruth) {
  check_coverage(coverage::kRandomWalk, false, 33000);
  check_coverage(coverage::kRandomWalk, true, 33000);
}
