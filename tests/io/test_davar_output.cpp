// The DAVAR writers (io/davar_output.hpp) on a hand-built report: column names with
// their units, one row per point / window, conventional units of the coefficients,
// empty CSV cells and JSON nulls (never "nan") where a window has no value, the
// summary's counts, and the refusal of a non-finite number.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "gyronoise/core/units.hpp"
#include "gyronoise/io/davar_output.hpp"

namespace {

using namespace gyronoise;
using ::testing::HasSubstr;

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

/// Two windows of 7 samples at 10 Hz (taus m = 1, 2), from sample 100 of the file
/// (time offset 10 s). Window 0 fits N and B, N resolved and B not; window 1 fails.
io::DavarReport report() {
  io::DavarReport r;
  r.source = "rec.csv";
  r.data_column = "rate_x_rad_s";
  r.input_unit = "rad/s";
  r.samples = 20;
  r.sample_interval_s = 0.1;
  r.time_offset_s = 10.0;
  r.window_rule = "fixed, 7 samples (0.7 s)";
  r.step_samples = 5;
  std::vector<analysis::AllanPoint> points;
  for (int k = 0; k < 2; ++k)
    for (long m : {1L, 2L})
      points.push_back({.tau_s = 0.1 * static_cast<double>(m), .m = m, .n_terms = 7 - 2 * m + 1,
                                  .deviation = 2.0 / static_cast<double>(m), .ci_low = 1.0, .ci_high = 3.0,
                                  .edf = 4.5, .alpha = 0});
  r.surface = analysis::DavarSurface::from_points(
      analysis::Estimator::oadev, {{.centre = 3, .start = 0, .length = 7}, {.centre = 8, .start = 5, .length = 7}},
      {0, 2, 4}, points, std::nullopt, 0.1);
  r.deviation_unit = "deg/h";
  r.index_name = "kurtosis";
  r.index = {3.1, 2.9};
  analysis::CoefficientTracks t;
  t.terms = {NoiseTerm::N, NoiseTerm::B};
  analysis::TrackPoint fitted;
  auto& n = fitted.terms[static_cast<std::size_t>(NoiseTerm::N)];
  n = {.term = NoiseTerm::N, .fitted = true, .value = units::arw_from_deg_per_sqrt_h(1.5),
       .ci_low = units::arw_from_deg_per_sqrt_h(1.0), .ci_high = units::arw_from_deg_per_sqrt_h(2.0),
       .has_interval = true, .z_score = 5, .resolved = true};
  auto& b = fitted.terms[static_cast<std::size_t>(NoiseTerm::B)];
  b = {.term = NoiseTerm::B, .fitted = true, .value = units::bias_from_deg_per_h(10.0), .ci_low = 0.0,
       .ci_high = units::bias_from_deg_per_h(40.0), .has_interval = true, .z_score = 0.5, .resolved = false};
  fitted.chi2_per_dof = 1.25;
  analysis::TrackPoint failed;
  failed.ok = false;
  failed.failure = "too few taus";
  t.points = {fitted, failed};
  r.tracks = t;
  return r;
}

TEST(DavarOutput, SurfaceCsvOneRowPerPointWithUnits) {
  const auto lines = lines_of(io::davar_surface_csv(report()));
  ASSERT_EQ(lines.size(), 5u);
  EXPECT_EQ(lines[0], "t_s,window_samples,tau_s,m,n,deviation [deg/h],ci_low [deg/h],ci_high [deg/h],edf,alpha");
  EXPECT_EQ(lines[1], "10.3,7,0.1,1,6,2,1,3,4.5,0");  // t = 10 s + centre 3 * 0.1 s
  EXPECT_EQ(lines[4], "10.8,7,0.2,2,4,1,1,3,4.5,0");
}

TEST(DavarOutput, WindowsCsvHasIndexAndCentre) {
  const auto lines = lines_of(io::davar_windows_csv(report()));
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[0], "t_s,window_samples,index,window_centre_s");
  EXPECT_EQ(lines[1], "10.3,7,3.1,10.3");
}

TEST(DavarOutput, TracksCsvInConventionalUnitsWithEmptyCells) {
  const auto lines = lines_of(io::davar_tracks_csv(report()));
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[0],
            "t_s,window_s,N [deg/sqrt(h)],N_ci_low [deg/sqrt(h)],N_ci_high [deg/sqrt(h)],N_resolved,"
            "B [deg/h],B_ci_low [deg/h],B_ci_high [deg/h],B_resolved,fit_ok,chi2_per_dof");
  // Conventional units through core/coefficients.hpp (round trip of the SI value).
  EXPECT_THAT(lines[1], HasSubstr(",1,10,0,40,0,1,1.25"));
  EXPECT_THAT(lines[1], ::testing::StartsWith("10.3,0.7000000000000001,1.5,1,2,1,"));  // window_s = 7 * 0.1 exactly
  EXPECT_EQ(lines[2], "10.8,0.7000000000000001,,,,,,,,,0,");  // the failed window: empty, never nan
}

TEST(DavarOutput, JsonHasColumnsAndNulls) {
  const auto j = nlohmann::json::parse(io::davar_json(report()));
  EXPECT_EQ(j.at("surface").at("deviation").size(), 4u);
  EXPECT_EQ(j.at("windows").at("index")[1], 2.9);
  EXPECT_EQ(j.at("index"), "kurtosis");
  const auto& n = j.at("tracks").at("terms").at("N");
  EXPECT_EQ(n.at("unit"), "deg/sqrt(h)");
  EXPECT_NEAR(n.at("value")[0].get<double>(), 1.5, 1e-12);
  EXPECT_TRUE(n.at("value")[1].is_null());
  EXPECT_EQ(j.at("tracks").at("terms").at("B").at("resolved")[0], false);
  EXPECT_EQ(j.at("tracks").at("fit_ok")[1], false);
}

TEST(DavarOutput, TableCountsResolvedWindows) {
  const std::string t = io::davar_table(report());
  EXPECT_THAT(t, HasSubstr("2 analysis times every 5 samples (0.5 s), t = 10.3 .. 10.8 s"));
  EXPECT_THAT(t, HasSubstr("1 of 2 windows could not be fitted"));
  EXPECT_THAT(t, HasSubstr("1 of 1 windows"));  // N: resolved in its one fitted window
  EXPECT_THAT(t, HasSubstr("0 of 1 windows"));  // B: fitted, not resolved
}

TEST(DavarOutput, RefusesANonFiniteNumber) {
  io::DavarReport r = report();
  r.surface.deviation(0, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(io::davar_surface_csv(r), std::logic_error);
  r = report();
  r.index.pop_back();  // the parts disagree in size
  EXPECT_THROW(io::davar_json(r), std::logic_error);
}

}  // namespace
