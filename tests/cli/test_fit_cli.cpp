// `gyronoise fit` end to end through the built executable (GYRONOISE_CLI): exit codes,
// JSON keys, records and curve files, methods, Kalibr YAML, plot, degenerate input.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <boost/random/mersenne_twister.hpp>
#include <boost/random/normal_distribution.hpp>
#include <nlohmann/json.hpp>

#include "cli/cli_support.hpp"

namespace {

using gyronoise::test::CliRun;
using gyronoise::test::slurp;
inline std::string quoted(const std::string& s) { return gyronoise::test::shell_quote(s); }

namespace fs = std::filesystem;




constexpr double kArw = 1e-3;  // rad/sqrt(s), the white rate noise of the test record
constexpr double kRrw = 2e-4;  // rad/s^1.5: crosses the ARW at sqrt(3) N / K = 8.7 s

class FitCli : public gyronoise::test::ScratchDirTest {
 protected:
  CliRun run(const std::string& args) const {
    return gyronoise::test::run_shell(quoted(GYRONOISE_CLI) + " fit " + args, dir_);
  }

  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  /// A 600 s, 100 Hz record of white rate noise (N) plus an interval-averaged random
  /// walk (K), in rad/s, one column "rate_x_rad_s" with a time column (fixed seed).
  std::string record(bool with_rrw = true) const {
    const std::string file = path("record.csv");
    std::ofstream out(file);
    out << "t_s,rate_x_rad_s\n";
    boost::random::mt19937_64 rng(4242);
    boost::random::normal_distribution<double> gauss;
    const double tau0 = 0.01;
    double walk = 0.0;
    for (int i = 0; i < 60000; ++i) {
      const double next = walk + kRrw * std::sqrt(tau0) * gauss(rng);
      const double rrw = 0.5 * (walk + next) + kRrw * std::sqrt(tau0 / 12.0) * gauss(rng);
      walk = next;
      out << i * tau0 << "," << kArw / std::sqrt(tau0) * gauss(rng) + (with_rrw ? rrw : 0.0) << "\n";
    }
    return quoted(file);
  }

  std::string write(const std::string& name, const std::string& text) const {
    std::ofstream(path(name)) << text;
    return quoted(path(name));
  }

};

}  // namespace

TEST_F(FitCli, RecordToJson) {
  const CliRun r = run(record() + " --output json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["method"], "ceres");
  EXPECT_EQ(j["input"], "record");
  EXPECT_DOUBLE_EQ(j["confidence"].get<double>(), 0.95);
  for (const char* t : {"Q", "N", "B", "K", "R"}) ASSERT_TRUE(j["coefficients"].contains(t)) << t;
  const auto& n = j["coefficients"]["N"];
  ASSERT_TRUE(n["fitted"].get<bool>());
  // Within 5 of its standard errors (half the 95 % width / 1.96) of the truth: a failure
  // probability below 1e-6 for a calibrated interval.
  const double se = (n["si_ci_high"].get<double>() - n["si_ci_low"].get<double>()) / (2 * 1.96);
  EXPECT_NEAR(n["si_value"].get<double>(), kArw, 5 * se);
  EXPECT_EQ(n["unit"], "deg/sqrt(h)");
  EXPECT_TRUE(j["coefficients"]["K"]["fitted"].get<bool>());  // z ~ 10 on this record
  EXPECT_TRUE(j["quality"]["correlation_modelled"].get<bool>());
  EXPECT_GT(j["quality"]["p_value"].get<double>(), 0.0);
}

TEST_F(FitCli, ConfidenceSetsTheIntervalLevel) {
  const std::string rec = record();
  const auto wide = nlohmann::json::parse(run(rec + " --terms N,K --output json").out);
  const auto narrow = nlohmann::json::parse(run(rec + " --terms N,K --confidence 0.5 --output json").out);
  EXPECT_DOUBLE_EQ(narrow["confidence"].get<double>(), 0.5);
  const auto width = [](const nlohmann::json& j) {
    return j["coefficients"]["K"]["ci_high"].get<double>() - j["coefficients"]["K"]["ci_low"].get<double>();
  };
  // Wald intervals: the width scales with the normal quantile, 0.674 / 1.960.
  EXPECT_NEAR(width(narrow) / width(wide), 0.67449 / 1.95996, 1e-3);
}

TEST_F(FitCli, EveryMethodAndATermList) {
  const std::string rec = record();
  for (const char* method : {"ceres", "nlopt", "slopes", "paper", "unweighted"}) {
    const CliRun r = run(rec + " --method " + method + " --terms N,K --output json");
    ASSERT_EQ(r.exit_code, 0) << method << ": " << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["method"], method);
    EXPECT_FALSE(j["coefficients"]["B"]["fitted"].get<bool>()) << method;
    EXPECT_TRUE(j["coefficients"]["N"]["fitted"].get<bool>()) << method;
  }
}

TEST_F(FitCli, CurveFileInput) {
  // The model curve of N = 1e-3, K = 2e-4 on an octave grid of a 60001-point record,
  // with the terms averaged (n = N - 2m), in deg/h.
  std::ostringstream text;
  text << "tau_s,deviation,n\n";
  for (long m = 1; m <= 15000; m *= 2) {
    const double tau = 0.01 * static_cast<double>(m);
    const double adev = std::sqrt(kArw * kArw / tau + kRrw * kRrw * tau / 3.0);
    text << tau << "," << adev / (M_PI / 180.0 / 3600.0) << "," << 60001 - 2 * m << "\n";
  }
  const std::string curve = write("curve.csv", text.str());
  const CliRun r = run(curve + " --units deg/h --output json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["input"], "curve");
  EXPECT_EQ(j["n_phase_points"], 60001);
  // The exact curve is the mean, not the mean log, so the bias-corrected fit sits within
  // a few 1/nu of the truth: 1 % on N.
  EXPECT_NEAR(j["coefficients"]["N"]["si_value"].get<double>() / kArw, 1.0, 0.01);
  // Without a unit the curve is refused; record options do not apply to curves.
  EXPECT_EQ(run(curve).exit_code, 1);
  EXPECT_EQ(run(curve + " --units deg/h --rate 100").exit_code, 2);
}

TEST_F(FitCli, KalibrWritesNAndK) {
  const std::string rec = record();
  const std::string yaml = path("imu.yaml");
  const CliRun r = run(rec + " --terms N,K --kalibr " + quoted(yaml));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string text = slurp(yaml);
  EXPECT_NE(text.find("gyroscope_noise_density:"), std::string::npos);
  EXPECT_NE(text.find("gyroscope_random_walk:"), std::string::npos);
  // K not fitted (a white-noise record, automatic terms): refused, nothing written.
  const std::string white = record(false);
  const std::string none = path("none.yaml");
  const CliRun refused = run(white + " --kalibr " + quoted(none));
  EXPECT_EQ(refused.exit_code, 1);
  EXPECT_NE(refused.err.find("gyroscope_random_walk"), std::string::npos);
  EXPECT_FALSE(fs::exists(none));
}

TEST_F(FitCli, PlotAndOutputFile) {
  const std::string rec = record();
  const std::string png = path("fit.png"), out = path("fit.txt");
  const CliRun r = run(rec + " --plot " + quoted(png) + " -o " + quoted(out));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(r.out.empty());
  EXPECT_EQ(slurp(png).substr(1, 3), "PNG");
  EXPECT_NE(slurp(out).find("deg/sqrt(h)"), std::string::npos);
}

TEST_F(FitCli, DegenerateInputIsAClearError) {
  std::ostringstream constant;
  constant << "rate\n";
  for (int i = 0; i < 1000; ++i) constant << "0.5\n";
  const CliRun c = run(write("constant.csv", constant.str()) + " --rate 100");
  EXPECT_EQ(c.exit_code, 1);
  EXPECT_NE(c.err.find("constant"), std::string::npos) << c.err;
  EXPECT_EQ(c.out, "");
  const CliRun zeros = run(write("zeros.csv", "tau_s,deviation,edf\n1,0,10\n2,0,5\n") + " --units rad/s");
  EXPECT_EQ(zeros.exit_code, 1);
  EXPECT_NE(zeros.err.find("zeros.csv:2"), std::string::npos) << zeros.err;
  EXPECT_EQ(run(write("one.csv", "tau_s,deviation,edf\n1,1,10\n") + " --units rad/s").exit_code, 1);
  EXPECT_EQ(run(write("nan.csv", "tau_s,deviation,edf\n1,nan,10\n2,1,5\n") + " --units rad/s").exit_code, 1);
  EXPECT_EQ(run(write("mdev.csv", "estimator,tau_s,deviation,edf\nmdev,1,1,10\nmdev,2,1,5\n") + " --units rad/s").exit_code, 1);
}

TEST_F(FitCli, UsageErrors) {
  const std::string rec = record(false);
  EXPECT_EQ(run(rec + " --method magic").exit_code, 2);
  EXPECT_EQ(run(rec + " --terms N,X").exit_code, 2);
  EXPECT_EQ(run(rec + " --confidence 1.5").exit_code, 2);
  EXPECT_EQ(run(rec + " --selection-z 0").exit_code, 2);
  EXPECT_EQ(run(rec + " --ramp-model linear").exit_code, 2);
  EXPECT_EQ(run(rec + " --duration 600").exit_code, 2);
  EXPECT_EQ(run(rec + " --plot fit.jpg").exit_code, 2);
  EXPECT_EQ(run("").exit_code, 2);
}
