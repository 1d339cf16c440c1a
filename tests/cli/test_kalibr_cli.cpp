// `gyronoise fit --kalibr`: only coefficients the record resolves reach the Kalibr /
// OpenVINS / VINS-Mono YAML, whose readers take them as measured. An unresolved N or K
// (a weighted fit's z = a / se(a) < 2, the fit's "weakly supported" term) is refused
// (exit 1, the coefficient named, no file written or replaced) unless
// --kalibr-allow-unresolved asks for its one-sided upper bound, written with a
// comment saying it is a bound.
//
// The unresolved case is the shipped scenario pid_davar_paper_static (the seed paper's
// gyro, 600 s at 100 Hz, its own seed): docs/validation.md finds K unresolved on such
// records by every method; the resolved case is an exact model curve of N and K over a
// 60001-point record, where both are fixed to well under 1 %.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>

#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include "cli/cli_support.hpp"

namespace {

namespace fs = std::filesystem;
using gyronoise::test::CliRun;
using gyronoise::test::shell_quote;
using gyronoise::test::slurp;

const fs::path kScenarios = fs::path(GYRONOISE_SOURCE_DIR) / "scenarios";
constexpr const char* kPrevious = "previous contents\n";

class KalibrCli : public gyronoise::test::ScratchDirTest {
 protected:
  CliRun run(const std::string& args) const {
    return gyronoise::test::run_shell(shell_quote(GYRONOISE_CLI) + " " + args, dir_);
  }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  /// The shipped 600 s record, simulated from its scenario into dir_/static.
  std::string shipped_record() const {
    const CliRun r = run("simulate " + shell_quote((kScenarios / "pid_davar_paper_static.yaml").string()) +
                         " --out " + shell_quote(path("static")));
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return path("static/data.csv");
  }

  /// The scenario's true K in deg/h/sqrt(h), from the truth.json simulate wrote.
  double shipped_true_k() const {
    const auto truth = nlohmann::json::parse(slurp(path("static/truth.json")));
    return truth["axes"][0]["segments"][0]["K_deg_per_h_sqrt_h"].get<double>();
  }

  /// The exact OADEV model curve of N = 1e-3 rad/sqrt(s), K = 2e-4 rad/s^1.5 on an
  /// octave grid of a 60001-point record at 100 Hz, in rad/s.
  std::string resolved_curve() const {
    std::ostringstream text;
    text << "tau_s,deviation,n\n";
    for (long m = 1; m <= 15000; m *= 2) {
      const double tau = 0.01 * static_cast<double>(m);
      text << tau << "," << std::sqrt(1e-6 / tau + 4e-8 * tau / 3.0) << "," << 60001 - 2 * m << "\n";
    }
    std::ofstream(path("curve.csv")) << text.str();
    return path("curve.csv");
  }

  /// The fit's own JSON of the same input, to compare the YAML against.
  nlohmann::json fit_json(const std::string& input, const std::string& extra = "") const {
    const CliRun r = run("fit " + shell_quote(input) + extra + " --output json");
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return nlohmann::json::parse(r.out);
  }

  bool temporaries_left() const {
    for (const auto& e : fs::directory_iterator(dir_))
      if (e.path().filename().string().find("gyronoise-tmp") != std::string::npos) return true;
    return false;
  }
};

}  // namespace

TEST_F(KalibrCli, AnUnresolvedCoefficientIsRefusedAndNothingIsReplaced) {
  const std::string record = shipped_record();
  const nlohmann::json j = fit_json(record);
  const auto& k = j["coefficients"]["K"];
  ASSERT_TRUE(k["fitted"].get<bool>());
  // The premise, from the fit's own output: K is kept but weakly supported here.
  ASSERT_LT(k["z_score"].get<double>(), 2.0);
  ASSERT_GE(j["coefficients"]["N"]["z_score"].get<double>(), 2.0);

  // Both outputs exist already: a refusal must leave them as they were.
  std::ofstream(path("kalibr.yaml")) << kPrevious;
  std::ofstream(path("fit.json")) << kPrevious;
  const CliRun r = run("fit " + shell_quote(record) + " --output json -o " + shell_quote(path("fit.json")) +
                       " --kalibr " + shell_quote(path("kalibr.yaml")));
  EXPECT_EQ(r.exit_code, 1) << r.err;
  for (const char* said : {"data.csv", "'K (gyroscope_random_walk)'", "does not resolve K", "z = ",
                           "deg/h/sqrt(h)", "--kalibr-allow-unresolved", "nothing was written"})
    EXPECT_NE(r.err.find(said), std::string::npos) << "missing '" << said << "' in: " << r.err;
  EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "one line: " << r.err;
  EXPECT_EQ(slurp(path("kalibr.yaml")), kPrevious);
  EXPECT_EQ(slurp(path("fit.json")), kPrevious);
  EXPECT_FALSE(temporaries_left());

  // A new name is not created either.
  const CliRun fresh = run("fit " + shell_quote(record) + " --kalibr " + shell_quote(path("new.yaml")));
  EXPECT_EQ(fresh.exit_code, 1);
  EXPECT_FALSE(fs::exists(path("new.yaml")));
  EXPECT_TRUE(fresh.out.empty()) << "no table printed after a refusal";
}

TEST_F(KalibrCli, AllowedAnUnresolvedCoefficientIsWrittenAsItsUpperBound) {
  const std::string record = shipped_record();
  const nlohmann::json j = fit_json(record);
  std::ofstream(path("kalibr.yaml")) << kPrevious;
  const CliRun r =
      run("fit " + shell_quote(record) + " --kalibr " + shell_quote(path("kalibr.yaml")) + " --kalibr-allow-unresolved");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string text = slurp(path("kalibr.yaml"));
  const YAML::Node y = YAML::Load(text);
  // K (unresolved): the its 95 % one-sided upper bound, not the estimate; N (resolved):
  // its estimate. The YAML holds 10 significant digits.
  const auto& k = j["coefficients"]["K"];
  EXPECT_NEAR(y["gyroscope_random_walk"].as<double>() / k["si_ci_high"].get<double>(), 1.0, 1e-9);
  EXPECT_GT(k["si_ci_high"].get<double>(), k["si_value"].get<double>());
  EXPECT_NEAR(y["gyroscope_noise_density"].as<double>() / j["coefficients"]["N"]["si_value"].get<double>(), 1.0, 1e-9);
  // The comment says so, naming the field; only K gets one.
  EXPECT_NE(text.find("# gyroscope_random_walk is NOT an estimate"), std::string::npos) << text;
  EXPECT_EQ(text.find("gyroscope_noise_density is NOT"), std::string::npos) << text;
  EXPECT_NE(text.find("its 95 % one-sided upper bound"), std::string::npos) << text;
  // Independent of the fit: the bound written lies above the scenario's true K (a
  // filter given it overstates the random walk, the safe side); the estimate alone is
  // what the refusal guards against handing over.
  EXPECT_GT(k["ci_high"].get<double>(), shipped_true_k());
}

TEST_F(KalibrCli, ResolvedCoefficientsAreWrittenAsEstimates) {
  const std::string curve = resolved_curve();
  const nlohmann::json j = fit_json(curve, " --units rad/s");
  for (const char* t : {"N", "K"}) ASSERT_GE(j["coefficients"][t]["z_score"].get<double>(), 2.0) << t;
  for (const std::string flag : {"", " --kalibr-allow-unresolved"}) {
    const CliRun r = run("fit " + shell_quote(curve) + " --units rad/s --kalibr " + shell_quote(path("k.yaml")) + flag);
    ASSERT_EQ(r.exit_code, 0) << flag << ": " << r.err;
    const std::string text = slurp(path("k.yaml"));
    const YAML::Node y = YAML::Load(text);
    EXPECT_NEAR(y["gyroscope_noise_density"].as<double>() / j["coefficients"]["N"]["si_value"].get<double>(), 1.0,
                1e-9);
    EXPECT_NEAR(y["gyroscope_random_walk"].as<double>() / j["coefficients"]["K"]["si_value"].get<double>(), 1.0, 1e-9);
    // Independent of the fit's output: the exact curve's truth lies inside each 95 %
    // interval (the bias-corrected fit of a mean curve sits about 1/nu of its
    // longest-tau points above it: 2.8 % for K here, well within its interval).
    for (const auto& [t, truth] : {std::pair{"N", 1e-3}, std::pair{"K", 2e-4}}) {
      EXPECT_LE(j["coefficients"][t]["si_ci_low"].get<double>(), truth) << t;
      EXPECT_GE(j["coefficients"][t]["si_ci_high"].get<double>(), truth) << t;
    }
    EXPECT_EQ(text.find("NOT an estimate"), std::string::npos) << text;
  }
}

TEST_F(KalibrCli, AllowUnresolvedWithoutKalibrIsAUsageError) {
  const CliRun r = run("fit " + shell_quote(resolved_curve()) + " --units rad/s --kalibr-allow-unresolved");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("--kalibr"), std::string::npos) << r.err;
}
