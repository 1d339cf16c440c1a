// The one record-loading path of the analysing commands (cli/record_options.hpp,
// LoadedRecord) and the units that travel with a curve, end to end: allan and fit name
// the same file and context for the same broken rule; a record in deg/h fits to the same
// SI coefficients as the same record in rad/s; both pictures of a record draw their
// deviations in one unit (deg/h unless --output-units says otherwise).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli/cli_support.hpp"

namespace {

using gyronoise::test::CliRun;
using gyronoise::test::shell_quote;
using gyronoise::test::slurp;
using ::testing::AllOf;
using ::testing::HasSubstr;

constexpr double kTau0 = 0.01;                    // s
constexpr double kDegPerHour = 3.14159265358979323846 / 180.0 / 3600.0;  // rad/s

class RecordUnitsCli : public gyronoise::test::ScratchDirTest {
 protected:
  CliRun run(const std::string& args) const {
    return gyronoise::test::run_shell(shell_quote(GYRONOISE_CLI) + " " + args, dir_);
  }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  /// 20,000 samples at 100 Hz of white rate noise (N = 1e-3 rad/sqrt(s)) and a random
  /// walk (K = 2e-4 rad/s^1.5), written in `unit` ("rad_s" or "deg_h", named by the
  /// column) from the same draws (fixed seed).
  std::string record(const std::string& unit) const {
    const std::string file = path("record_" + unit + ".csv");
    std::ofstream out(file);
    out.precision(17);
    out << "t_s,rate_x_" << unit << "\n";
    std::mt19937_64 rng(77);
    std::normal_distribution<double> gauss;
    const double scale = unit == "deg_h" ? 1.0 / kDegPerHour : 1.0;
    double walk = 0.0;
    for (int i = 0; i < 20000; ++i) {
      walk += 2e-4 * std::sqrt(kTau0) * gauss(rng);
      out << i * kTau0 << "," << scale * (1e-3 / std::sqrt(kTau0) * gauss(rng) + walk) << "\n";
    }
    return shell_quote(file);
  }
};

TEST_F(RecordUnitsCli, AllanAndFitNameTheSameContextForTheSameRule) {
  const std::string rec = record("rad_s");
  struct Case {
    std::string options;  // after "COMMAND FILE"
    std::vector<std::string> message;
  };
  const std::vector<Case> cases{
      // A listed tau past the record (200 s of data): the analysis's rule, named by file and estimator.
      {"--taus 1,100000", {"record_rad_s.csv", "[oadev, 20000 samples]"}},
      // --start beyond the record's length: the stretch, named by file and option.
      {"--start 1000", {"record_rad_s.csv", "--start", "the record's length"}},
  };
  for (const char* command : {"allan", "fit"})
    for (const Case& c : cases) {
      SCOPED_TRACE(std::string(command) + " " + c.options);
      const CliRun r = run(std::string(command) + " " + rec + " " + c.options);
      EXPECT_EQ(r.exit_code, 1) << r.err;
      for (const std::string& part : c.message) EXPECT_THAT(r.err, HasSubstr(part));
      EXPECT_EQ(r.out, "");
    }
}

TEST_F(RecordUnitsCli, ConstantRecordRefusedAlikeByAllanAndFit) {
  const std::string file = path("constant.csv");
  {
    std::ofstream out(file);
    out << "rate\n";
    for (int i = 0; i < 1000; ++i) out << "0.5\n";
  }
  for (const char* command : {"allan", "fit"}) {
    const CliRun r = run(std::string(command) + " " + shell_quote(file) + " --rate 100");
    EXPECT_EQ(r.exit_code, 1) << command;
    EXPECT_THAT(r.err, AllOf(HasSubstr("constant.csv"), HasSubstr("constant"))) << command;
  }
}

TEST_F(RecordUnitsCli, ADegPerHourRecordFitsToTheSameSiCoefficients) {
  const auto fit_json = [&](const std::string& rec) {
    const CliRun r = run("fit " + rec + " --terms N,K --output json");
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return nlohmann::json::parse(r.out);
  };
  const auto si = fit_json(record("rad_s"));
  const auto deg_h = fit_json(record("deg_h"));
  for (const char* term : {"N", "K"}) {
    SCOPED_TRACE(term);
    const double a = si["coefficients"][term]["si_value"].get<double>();
    const double b = deg_h["coefficients"][term]["si_value"].get<double>();
    // The deg/h file holds the rad/s values times 2.06e5 to 17 digits: the same record
    // up to rounding, so the same coefficients to the solver's precision.
    EXPECT_NEAR(b, a, 1e-6 * a);
    EXPECT_EQ(si["coefficients"][term]["unit"], deg_h["coefficients"][term]["unit"]);
  }
}

TEST_F(RecordUnitsCli, ADimensionlessRecordIsNotFitted) {
  const CliRun r = run("fit " + record("rad_s") + " --units 1");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.err, AllOf(HasSubstr("record_rad_s.csv"), HasSubstr("dimensionless"), HasSubstr("'1'")));
}

TEST_F(RecordUnitsCli, BothPicturesOfARecordDrawOneUnit) {
  struct Case {
    std::string options;
    std::string allan_label, fit_label;
  };
  const std::vector<Case> cases{
      {"", "OADEV [deg/h]", "OADEV [deg/h]"},  // the coefficients' conventional unit
      {"--output-units deg/s", "OADEV [deg/s]", "OADEV [deg/s]"},
      {"--output-units rad/s", "OADEV [rad/s]", "OADEV [rad/s]"},
  };
  for (const std::string unit : {"rad_s", "deg_h"}) {
    const std::string rec = record(unit);
    for (const Case& c : cases) {
      SCOPED_TRACE(unit + " " + c.options);
      const std::string allan_svg = path("allan.svg"), fit_svg = path("fit.svg");
      ASSERT_EQ(run("allan " + rec + " " + c.options + " --plot " + shell_quote(allan_svg)).exit_code, 0);
      ASSERT_EQ(run("fit " + rec + " " + c.options + " --plot " + shell_quote(fit_svg)).exit_code, 0);
      EXPECT_THAT(slurp(allan_svg), HasSubstr(c.allan_label));
      EXPECT_THAT(slurp(fit_svg), HasSubstr(c.fit_label));
    }
  }
}

TEST_F(RecordUnitsCli, TdevIsDrawnInTheAngleUnitOfThePicturesRateUnit) {
  const std::string svg = path("tdev.svg");
  ASSERT_EQ(run("allan " + record("rad_s") + " -e oadev,tdev --plot " + shell_quote(svg)).exit_code, 0);
  EXPECT_THAT(slurp(svg), AllOf(HasSubstr("OADEV [deg/h]"), HasSubstr("TDEV [deg]"), HasSubstr("deviation [deg/h; TDEV: deg]")));
}

TEST_F(RecordUnitsCli, TheTablesStayInTheRecordsUnit) {
  // Only the pictures change unit: the table and CSV report in the record's unit (or
  // --output-units), as before.
  const CliRun r = run("allan " + record("rad_s") + " --output csv");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("oadev,rad/s,"));
}

}  // namespace
