// The fit's p-value for the methods that do not model the taus' correlation (slopes,
// paper, unweighted), and the fit's limit on the number of points (analysis/fit.hpp,
// kMaxFitPoints).
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include <boost/math/distributions/chi_squared.hpp>
#include <boost/math/special_functions/digamma.hpp>
#include <boost/math/special_functions/trigamma.hpp>

#include "gyronoise/analysis/fit.hpp"
#include "gyronoise/core/error.hpp"
#include "gyronoise/core/noise_model.hpp"

using namespace gyronoise;
using namespace gyronoise::analysis;

namespace {

/// An ARW + RRW curve on `points` log-spaced taus, each point's deviation multiplied
/// by exp(scatter * (-1)^j) so that the chi2 grows with `scatter`; record facts unknown
/// (each point states its EDF), which leaves the points independent.
FitInput curve(std::size_t points, double scatter) {
  NoiseCoefficients c;
  c.N = 3e-4;
  c.K = 2e-6;
  FitInput in;
  for (std::size_t j = 0; j < points; ++j) {
    AllanPoint p;
    p.tau_s = 0.01 * std::pow(10.0, 6.0 * static_cast<double>(j) / static_cast<double>(points));
    p.deviation = model::adev(c, p.tau_s) * std::exp(j % 2 == 0 ? scatter : -scatter);
    p.edf = 50.0;
    in.points.push_back(p);
  }
  return in;
}

/// P(chi2_dof >= x), stated independently of the fit.
double upper_tail(double x, int dof) {
  return boost::math::cdf(boost::math::complement(boost::math::chi_squared(dof), x));
}

struct PValueCase {
  FitMethod method;
  double scatter;
};

class FitPValue : public ::testing::TestWithParam<PValueCase> {};

TEST_P(FitPValue, IsTheChiSquareTailOfTheReportedChi2) {
  const auto [method, scatter] = GetParam();
  FitOptions o;
  o.method = method;
  o.terms = std::vector<NoiseTerm>{NoiseTerm::N, NoiseTerm::K};
  const FitResult r = fit(curve(14, scatter), o);
  ASSERT_EQ(r.degrees_of_freedom, 12);
  EXPECT_DOUBLE_EQ(r.chi2_expected, 12.0);
  EXPECT_GT(r.chi2, 0.0);
  EXPECT_NEAR(r.p_value, upper_tail(r.chi2, 12), 1e-12 * upper_tail(r.chi2, 12) + 1e-300);
  EXPECT_LT(r.p_value, 1.0) << "the old constant";
  if (scatter >= 0.3) {
    EXPECT_LT(r.p_value, 1e-6) << "chi2 " << r.chi2 << " on 12 dof is improbable";
  }
}

INSTANTIATE_TEST_SUITE_P(Methods, FitPValue,
                         ::testing::Values(PValueCase{FitMethod::slopes, 0.05}, PValueCase{FitMethod::slopes, 0.5},
                                           PValueCase{FitMethod::paper, 0.05}, PValueCase{FitMethod::paper, 0.5},
                                           PValueCase{FitMethod::unweighted, 0.05},
                                           PValueCase{FitMethod::unweighted, 0.5}));

TEST(FitPValue, KnownChi2OfAnExactCurve) {
  // unweighted recovers an exact curve exactly, so each residual is the log-chi-square
  // bias alone, b = psi(nu/2) - ln(nu/2), weighted by 1/trigamma(nu/2): chi2 = M b^2 /
  // trigamma(nu/2) is known in closed form, and so is its p-value on M - 2 dof.
  FitOptions o;
  o.method = FitMethod::unweighted;
  o.terms = std::vector<NoiseTerm>{NoiseTerm::N, NoiseTerm::K};
  const FitResult r = fit(curve(14, 0.0), o);
  const double b = boost::math::digamma(25.0) - std::log(25.0);
  const double chi2 = 14.0 * b * b / boost::math::trigamma(25.0);
  EXPECT_NEAR(r.chi2, chi2, 1e-6 * chi2);
  EXPECT_NEAR(r.p_value, upper_tail(chi2, 12), 1e-9);
  EXPECT_GT(r.p_value, 0.999);  // a perfect fit: chi2 = 0.14 on 12 dof
}

class FitPointLimit : public ::testing::TestWithParam<FitMethod> {};

TEST_P(FitPointLimit, TakesUpToTheLimitAndRefusesMoreNamingIt) {
  FitOptions o;
  o.method = GetParam();
  o.terms = std::vector<NoiseTerm>{NoiseTerm::N, NoiseTerm::K};
  EXPECT_NO_THROW(fit(curve(kMaxFitPoints, 0.0), o));
  try {
    fit(curve(kMaxFitPoints + 1, 0.0), o);
    FAIL() << "a curve of " << kMaxFitPoints + 1 << " points was fitted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.context().key, "points");
    EXPECT_EQ(e.context().value, std::to_string(kMaxFitPoints + 1));
    EXPECT_NE(e.rule().find("at most " + std::to_string(kMaxFitPoints)), std::string::npos) << e.what();
  }
}

// ceres and nlopt on 1000 independent points are quick too (no correlation table
// without the record facts); the table's cost at the limit is measured in the report.
INSTANTIATE_TEST_SUITE_P(Methods, FitPointLimit,
                         ::testing::Values(FitMethod::ceres, FitMethod::slopes, FitMethod::paper,
                                           FitMethod::unweighted));

}  // namespace

// The grids a fit takes (check_fit_grid, the one rule of `fit --taus`, `validate --taus`
// and Python's taus): log:K up to kMaxFitPointsPerDecade, up to kMaxFitPoints listed taus;
// a refused grid is named by the caller's context, quoted as "log:K" or "M taus".
TEST(FitGrid, TakesTheLimitsAndRefusesPastThemNamingTheCaller) {
  const ErrorContext where{.source = "--taus"};
  EXPECT_NO_THROW(check_fit_grid(TauGrid::parse("log:" + std::to_string(kMaxFitPointsPerDecade)), where));
  EXPECT_NO_THROW(check_fit_grid(TauGrid::parse("octave"), where));
  EXPECT_NO_THROW(check_fit_grid(TauGrid::parse("all"), where));  // taus decided by the record, limited by fit()
  std::string listed;
  for (std::size_t i = 1; i <= kMaxFitPoints + 1; ++i) {
    if (i > 1) listed += ',';
    listed += std::to_string(i);
  }
  const auto refusal = [&](const std::string& grid) -> ErrorContext {
    try {
      check_fit_grid(TauGrid::parse(grid), where);
    } catch (const InputError& e) {
      return e.context();
    }
    return {.value = "accepted"};
  };
  EXPECT_EQ(refusal("log:" + std::to_string(kMaxFitPointsPerDecade + 1)).value,
            "log:" + std::to_string(kMaxFitPointsPerDecade + 1));
  const ErrorContext too_many = refusal(listed);
  EXPECT_EQ(too_many.source, "--taus");
  EXPECT_EQ(too_many.value, std::to_string(kMaxFitPoints + 1) + " taus");
  listed.resize(listed.rfind(','));  // kMaxFitPoints taus
  EXPECT_NO_THROW(check_fit_grid(TauGrid::parse(listed), where));
}
