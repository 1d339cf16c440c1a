// Explicitly listed taus (tau_grid.hpp): computed wherever the estimator is defined
// (largest_defined_factor, estimators.hpp), with the EDF and interval of every point;
// refused beyond, naming the largest tau possible. Generated grids keep Stable32's stop.
//
// Known answers: the NBS14 10-point phase set and its published deviations at tau = 1 s
// and 2 s (NIST SP 1065, section 12; copies in tests/data/reference/nbs14/, sources in
// tests/data/README.md), to 1e-6 relative (7 published digits: rounding <= 1.7e-7).
// On 10 phase points Stable32's stop (m <= (N-2)/k) ends adev and hdev at m = 1 and
// oadev, mdev, tdev, ohdev at m = 2: tau = 2 s of adev and hdev is reachable only as a
// listed tau.
#include <gtest/gtest.h>

#include "analysis/stable32_tables.hpp"

#include <cmath>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "gyronoise/analysis/allan.hpp"
#include "gyronoise/analysis/edf.hpp"
#include "gyronoise/analysis/estimators.hpp"
#include "gyronoise/analysis/tau_grid.hpp"
#include "gyronoise/core/error.hpp"
#include "error_support.hpp"

using namespace gyronoise;
using namespace gyronoise::analysis;

namespace {

using gyronoise::test::input_error_of;

std::vector<double> nbs14_phase() {
  return gyronoise::test::read_column(gyronoise::test::reference_path("nbs14/nbs14_10_phase.txt"));
}

/// estimator -> {deviation at tau = 1 s, at tau = 2 s}, as published.
std::map<Estimator, std::vector<double>> nbs14_published() {
  std::ifstream in(gyronoise::test::reference_path("nbs14/nbs14_10_deviations.txt"));
  std::map<Estimator, std::vector<double>> out;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream s(line);
    std::string estimator;
    double tau1 = 0, tau2 = 0;
    s >> estimator >> tau1 >> tau2;
    out[parse_estimator(estimator)] = {tau1, tau2};
  }
  return out;
}


}  // namespace

TEST(ListedTaus, Nbs14TenPointAtTauTwoForEveryEstimator) {
  const auto x = nbs14_phase();
  ASSERT_EQ(x.size(), 10u);
  const auto published = nbs14_published();
  ASSERT_EQ(published.size(), 7u);
  for (const EdfModel model : {EdfModel::sampled_phase, EdfModel::stable32}) {
    for (const auto& [e, deviations] : published) {
      SCOPED_TRACE(std::string(name(e)));
      AllanOptions o;
      o.taus = TauGrid::parse("1,2");
      o.edf_model = model;
      const AllanCurve curve = allan(e, x, 1.0, o);
      ASSERT_EQ(curve.points.size(), 2u);
      for (std::size_t k = 0; k < 2; ++k) {
        const AllanPoint& p = curve.points[k];
        EXPECT_EQ(p.m, static_cast<long>(k + 1));
        EXPECT_NEAR(p.deviation, deviations[k], 1e-6 * deviations[k]) << "tau = " << p.tau_s;
        EXPECT_EQ(p.n_terms, term_count(e, 10, p.m));
        // Every point has its EDF and interval, beyond the stop rule too.
        EXPECT_TRUE(std::isfinite(p.edf) && p.edf >= 1.0) << p.edf;
        EXPECT_DOUBLE_EQ(p.edf, edf(e, p.alpha, p.m, 10, model));
        EXPECT_TRUE(std::isfinite(p.ci_low) && std::isfinite(p.ci_high));
        EXPECT_LT(p.ci_low, p.deviation);
        EXPECT_GT(p.ci_high, p.deviation);
      }
    }
  }
}

TEST(ListedTaus, GeneratedGridsKeepStable32sStop) {
  // adev and hdev stop at m = floor((10-2)/5) = 1 on 10 points, the others at 2 (totdev 4).
  const auto x = nbs14_phase();
  for (const Estimator e : kAllEstimators) {
    const AllanCurve curve = allan(e, x, 1.0, {});
    EXPECT_EQ(curve.points.back().m, max_averaging_factor(e, 10)) << name(e);
  }
}

TEST(ListedTaus, LargestDefinedFactor) {
  // Two terms for the non-overlapping estimators, one for the others; the NBS14 values.
  const std::map<Estimator, long> nbs14{{Estimator::adev, 3},  {Estimator::oadev, 4},
                                        {Estimator::mdev, 3},  {Estimator::tdev, 3},
                                        {Estimator::hdev, 2},  {Estimator::ohdev, 3},
                                        {Estimator::totdev, 4}};
  for (const auto& [e, m] : nbs14) EXPECT_EQ(largest_defined_factor(e, 10), m) << name(e);
  for (const Estimator e : kAllEstimators) {
    const long needed = (e == Estimator::adev || e == Estimator::hdev) ? 2 : 1;
    for (const long n : {1L, 2L, 3L, 4L, 7L, 10L, 11L, 1001L, 1000001L}) {
      const long m = largest_defined_factor(e, n);
      SCOPED_TRACE(std::string(name(e)) + " N = " + std::to_string(n));
      EXPECT_LT(term_count(e, n, m + 1), needed);
      if (m >= 1) {
        EXPECT_GE(term_count(e, n, m), needed);
      }
      EXPECT_GE(m, max_averaging_factor(e, n));  // never short of Stable32's stop
    }
  }
  // The 10^6-sample record of 100 Hz: m = 2^18 leaves 475,713 OADEV terms.
  EXPECT_EQ(term_count(Estimator::oadev, 1000001, 262144), 475713);
  EXPECT_EQ(averaging_factors(TauGrid::parse("2621.44"), 0.01, Estimator::oadev, 1000001),
            std::vector<long>{262144});
}

TEST(ListedTaus, BeyondTheEstimatorTheMessageNamesTheLargestTau) {
  const auto x = nbs14_phase();
  AllanOptions o;
  o.taus = TauGrid::parse("1,4");
  const std::string adev = input_error_of([&] { allan(Estimator::adev, x, 1.0, o); });
  EXPECT_NE(adev.find("too few samples for tau = 4 s (m = 4): adev needs 13 phase points = 12 "
                      "rate samples there, the record has 10 phase points; the largest tau adev "
                      "computes on this record is 3 s (m = 3)"),
            std::string::npos)
      << adev;
  o.taus = TauGrid::parse("3");
  const std::string hdev = input_error_of([&] { allan(Estimator::hdev, x, 1.0, o); });
  EXPECT_NE(hdev.find("the largest tau hdev computes on this record is 2 s (m = 2)"),
            std::string::npos)
      << hdev;
  // At the largest tau itself every estimator computes.
  for (const Estimator e : kAllEstimators) {
    AllanOptions last;
    last.taus.kind = TauGrid::Kind::list;
    last.taus.taus_s = {static_cast<double>(largest_defined_factor(e, 10))};
    EXPECT_EQ(allan(e, x, 1.0, last).points.size(), 1u) << name(e);
  }
  // The sample interval scales the named tau.
  const std::string scaled = input_error_of(
      [] { averaging_factors(TauGrid::parse("0.05"), 0.01, Estimator::oadev, 10); });
  EXPECT_NE(scaled.find("the largest tau oadev computes on this record is 0.04 s (m = 4)"),
            std::string::npos)
      << scaled;
}

// Beyond the stop rule the EDF has few terms: finite and >= 1 (the premise of the
// intervals, edf.hpp) at every m up to the last one, for every estimator, alpha, model,
// and intervals finite at the confidence range's ends.
TEST(ListedTaus, EdfAndIntervalDefinedUpToTheLastFactor) {
  for (const EdfModel model : {EdfModel::stable32, EdfModel::sampled_phase})
    for (const Estimator e : kAllEstimators) {
      const int lowest = (e == Estimator::hdev || e == Estimator::ohdev) ? -4 : -2;
      for (int alpha = 2; alpha >= lowest; --alpha)
        for (const long n : {7L, 10L, 11L, 64L, 1001L, 8193L}) {
          // The first factors past the stop, the midpoint, and the last factors.
          const long stop = max_averaging_factor(e, n), last = largest_defined_factor(e, n);
          std::set<long> ms{(stop + last) / 2};
          for (long k = 0; k <= 3; ++k) ms.insert({stop + k, last - k});
          for (const long m : ms) {
            if (m < 1 || m > last) continue;
            const double nu = edf(e, alpha, m, n, model);
            ASSERT_TRUE(std::isfinite(nu) && nu >= 1.0)
                << name(e) << " alpha " << alpha << " m " << m << " N " << n << ": " << nu;
            for (const double c : {kMinConfidence, 0.683, kMaxConfidence}) {
              const Interval i = deviation_interval(1.0, nu, c);
              ASSERT_TRUE(std::isfinite(i.low) && std::isfinite(i.high) && i.low > 0.0);
            }
          }
        }
    }
}
