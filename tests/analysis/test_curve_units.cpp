// A curve carries its unit and record facts (analysis::AllanCurve), and fit_input() is
// the one road from a curve to the fit's SI input (ARCHITECTURE.md, "Units"): the same
// record written in any rate unit, or as angle, gives the same SI fit input and the same
// coefficients; a curve of unknown or unfit unit is refused.
//
// Tolerances: the records in the other units are the SI samples divided by the unit's
// SI factor, so each value carries one rounding (2^-53 relative); the estimators' sums
// keep that order over 2*10^4 samples, hence 1e-12 relative on the SI points. The fit's
// coefficients then agree to the solver's own precision, taken as 1e-6 relative.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "gyronoise/analysis/allan.hpp"
#include "gyronoise/analysis/fit.hpp"
#include "gyronoise/analysis/phase.hpp"
#include "gyronoise/core/error.hpp"

using namespace gyronoise;
using namespace gyronoise::analysis;

namespace {

constexpr double kTau0 = 0.01;  // s

/// 2*10^4 rate samples at 100 Hz of white FM (N = 1e-3 rad/sqrt(s)) and a random walk
/// (K = 1e-4 rad/s^1.5), rad/s, fixed seed.
const TimeSeries& si_record() {
  static const TimeSeries s = [] {
    std::mt19937_64 rng(20261216);
    std::normal_distribution<double> gauss;
    TimeSeries r;
    r.sample_interval_s = kTau0;
    double walk = 0.0;
    for (int i = 0; i < 20000; ++i) {
      walk += 1e-4 * std::sqrt(kTau0) * gauss(rng);
      r.values.push_back(1e-3 / std::sqrt(kTau0) * gauss(rng) + walk);
    }
    return r;
  }();
  return s;
}

TimeSeries in_rate_unit(const std::string& symbol) {
  TimeSeries s = si_record();
  s.unit = units::find_unit(symbol);
  for (double& v : s.values) v = units::from_si(v, s.unit);
  return s;
}

/// The same record as integrated angle in `symbol` (an angle unit).
TimeSeries as_angle(const std::string& symbol) {
  TimeSeries s = si_record();
  s.kind = SampleKind::angle;
  s.unit = units::find_unit(symbol);
  double angle = 0.0;
  std::vector<double> values{0.0};
  for (double v : si_record().values) values.push_back(angle += units::from_si(v * kTau0, s.unit));
  s.values = values;
  return s;
}

AllanCurve curve_of(const TimeSeries& s, Estimator e = Estimator::oadev) {
  return allan(e, record_phase(s, "test"), s.sample_interval_s, s.rate_unit(), {});
}

void expect_same_input(const FitInput& a, const FitInput& b) {
  ASSERT_EQ(a.points.size(), b.points.size());
  EXPECT_EQ(a.estimator, b.estimator);
  EXPECT_EQ(a.n_phase_points, b.n_phase_points);
  EXPECT_EQ(a.tau0, b.tau0);
  for (std::size_t j = 0; j < a.points.size(); ++j) {
    EXPECT_EQ(a.points[j].m, b.points[j].m);
    EXPECT_NEAR(a.points[j].deviation, b.points[j].deviation, 1e-12 * b.points[j].deviation) << j;
    EXPECT_NEAR(a.points[j].ci_high, b.points[j].ci_high, 1e-12 * b.points[j].ci_high) << j;
    EXPECT_EQ(a.points[j].edf, b.points[j].edf) << j;
  }
}

TEST(CurveUnits, AllanCarriesTheRecordsUnitAndFacts) {
  const TimeSeries s = in_rate_unit("deg/h");
  const std::vector<double> x = record_phase(s, "test");
  const AllanCurve c = allan(Estimator::oadev, x, kTau0, s.rate_unit(), {});
  ASSERT_TRUE(c.rate_unit.has_value());
  EXPECT_EQ(c.rate_unit->symbol, "deg/h");
  EXPECT_EQ(c.tau0_s, kTau0);
  EXPECT_EQ(c.n_phase_points, static_cast<long>(x.size()));
  // Told no unit, the curve has none (and cannot be fitted: below).
  EXPECT_FALSE(allan(Estimator::oadev, x, kTau0, {}).rate_unit.has_value());
}

TEST(CurveUnits, EveryRateUnitGivesTheSameSiFitInput) {
  const FitInput reference = fit_input(curve_of(si_record()));
  for (const char* unit : {"rad/s", "deg/s", "deg/h", "arcsec/s", "urad/s", "mrad/s"}) {
    SCOPED_TRACE(unit);
    expect_same_input(fit_input(curve_of(in_rate_unit(unit))), reference);
  }
  for (const char* unit : {"rad", "deg", "arcsec", "urad"}) {
    SCOPED_TRACE(unit);
    expect_same_input(fit_input(curve_of(as_angle(unit))), fit_input(curve_of(as_angle("rad"))));
  }
}

TEST(CurveUnits, TheFitOfADegPerHourRecordIsInSi) {
  const FitOptions o{.terms = std::vector{NoiseTerm::N, NoiseTerm::K}};
  const FitResult si = fit(fit_input(curve_of(si_record())), o);
  const AllanCurve deg_h = curve_of(in_rate_unit("deg/h"));
  const FitResult converted = fit(fit_input(deg_h), o);
  for (NoiseTerm t : {NoiseTerm::N, NoiseTerm::K}) {
    EXPECT_NEAR(converted[t].value, si[t].value, 1e-6 * si[t].value) << symbol(t);
    EXPECT_NEAR(converted[t].ci_high, si[t].ci_high, 1e-6 * si[t].ci_high) << symbol(t);
  }
  // What a caller got by handing the deg/h points over as they are: every coefficient
  // 1 / (deg/h in rad/s) = 2.06e5 times too large. fit_input() is what prevents it.
  const FitResult raw = fit({deg_h.points, deg_h.estimator, deg_h.n_phase_points, deg_h.tau0_s}, o);
  const double factor = 1.0 / units::find_unit("deg/h").to_si;
  EXPECT_NEAR(raw[NoiseTerm::N].value / si[NoiseTerm::N].value, factor, 1e-6 * factor);
}

TEST(CurveUnits, InUnitConvertsEveryEstimatorByTheUnitsRatio) {
  for (Estimator e : {Estimator::oadev, Estimator::mdev, Estimator::tdev, Estimator::totdev}) {
    SCOPED_TRACE(std::string(name(e)));
    const AllanCurve rad_s = curve_of(si_record(), e);
    const AllanCurve deg_h = in_unit(rad_s, units::find_unit("deg/h"));
    EXPECT_EQ(deg_h.rate_unit->symbol, "deg/h");
    const double factor = 1.0 / units::find_unit("deg/h").to_si;
    for (std::size_t j = 0; j < rad_s.points.size(); ++j) {
      EXPECT_NEAR(deg_h.points[j].deviation, rad_s.points[j].deviation * factor, 1e-15 * deg_h.points[j].deviation);
      EXPECT_NEAR(deg_h.points[j].ci_low, rad_s.points[j].ci_low * factor, 1e-15 * deg_h.points[j].ci_low);
      EXPECT_EQ(deg_h.points[j].edf, rad_s.points[j].edf);
    }
    const AllanCurve back = in_unit(deg_h, units::find_unit("rad/s"));
    for (std::size_t j = 0; j < rad_s.points.size(); ++j)
      EXPECT_NEAR(back.points[j].deviation, rad_s.points[j].deviation, 1e-15 * rad_s.points[j].deviation);
  }
}

/// The InputError's key and rule of `work`.
template <class Work>
std::string refusal(Work work) {
  try {
    work();
  } catch (const InputError& e) {
    EXPECT_EQ(e.context().key, "unit");
    return e.rule();
  }
  ADD_FAILURE() << "not refused";
  return "";
}

TEST(CurveUnits, AnUnknownOrUnfitUnitIsRefused) {
  const std::vector<double> x = record_phase(si_record(), "test");
  const AllanCurve unknown = allan(Estimator::oadev, x, kTau0, {});
  EXPECT_NE(refusal([&] { fit_input(unknown); }).find("unit is unknown"), std::string::npos);
  EXPECT_NE(refusal([&] { in_unit(unknown, units::find_unit("deg/h")); }).find("unit is unknown"), std::string::npos);

  TimeSeries fractional = si_record();
  fractional.unit = units::find_unit("1");
  EXPECT_NE(refusal([&] { fit_input(curve_of(fractional)); }).find("dimensionless"), std::string::npos);
  EXPECT_NE(refusal([&] { in_unit(curve_of(fractional), units::find_unit("rad/s")); }).find("another dimension"),
            std::string::npos);
  EXPECT_NE(refusal([&] { allan(Estimator::oadev, x, kTau0, units::find_unit("deg"), {}); }).find("rate unit"),
            std::string::npos);
}

}  // namespace
