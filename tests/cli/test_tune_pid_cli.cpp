// End-to-end: `gyronoise tune-pid` outputs and exit codes (docs/pid-tuning.md).
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <unistd.h>

#include "cli_support.hpp"

namespace {

using gyronoise::test::CliRun;
using gyronoise::test::run_shell;
using gyronoise::test::shell_quote;
using gyronoise::test::slurp;

const std::string kCli = GYRONOISE_CLI;
const std::filesystem::path kScenarios = std::filesystem::path(GYRONOISE_SOURCE_DIR) / "scenarios";
const std::string kTraining = (kScenarios / "training" / "seed_gyro_short_bursts.yaml").string();
const std::string kPaper = (kScenarios / "pid_davar_paper_vibration.yaml").string();

std::filesystem::path scratch(const std::string& name) { return gyronoise::test::fresh_scratch("tune_pid_cli", name); }

CliRun tune(const std::string& args) {
  const auto dir = scratch("io");
  CliRun r = run_shell(shell_quote(kCli) + " tune-pid " + args + " </dev/null", dir);
  std::filesystem::remove_all(dir);
  return r;
}

}  // namespace

// A small tuning (one record, taus to 32 samples, 20 evaluations): the block to paste, the
// JSON result with the command line, the held-out score and a fixed-window baseline.
TEST(TunePidCli, PrintsTheDefaultsBlockAndWritesTheResult) {
  const auto dir = scratch("ok");
  const std::string json = (dir / "tuning.json").string();
  const CliRun r = tune("--index kurtosis --scenarios " + shell_quote(kTraining) + " --held-out " + shell_quote(kPaper) +
                        " --trials 1 --max-factor 32 --max-evaluations 20 --fixed 10 --out " + shell_quote(json));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("inline constexpr IndexDefaults kKurtosis{.kp = "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("// Tuned by: gyronoise tune-pid --index kurtosis"), std::string::npos) << r.out;
  const nlohmann::json doc = nlohmann::json::parse(slurp(json));
  EXPECT_EQ(doc["command"].get<std::string>().rfind("gyronoise tune-pid --index kurtosis --scenarios ", 0), 0u);
  ASSERT_EQ(doc["results"].size(), 1u);
  const nlohmann::json& res = doc["results"][0];
  EXPECT_EQ(res["index"], "kurtosis");
  EXPECT_LE(res["objective_tuned"].get<double>(), res["objective_start"].get<double>());
  EXPECT_LE(res["evaluations"].get<long>(), 21);
  EXPECT_EQ(res["search"].size(), 4u);  // kp, ki, kd, set_point
  ASSERT_EQ(res["held_out"].size(), 1u);
  EXPECT_EQ(res["held_out"][0]["scenario"], "pid_davar_paper_vibration");
  EXPECT_GT(res["held_out"][0]["objective_tuned"].get<double>(), 0.0);
  ASSERT_EQ(doc["fixed"].size(), 1u);
  EXPECT_EQ(doc["fixed"][0]["window_s"].get<double>(), 10.0);
  EXPECT_NE(r.err.find("kurtosis: training objective"), std::string::npos) << r.err;
  std::filesystem::remove_all(dir);
}

TEST(TunePidCli, RefusesAHeldOutScenarioThatIsATrainingOne) {
  const CliRun r = tune("--index kurtosis --scenarios " + shell_quote(kTraining) + " --held-out " + shell_quote(kTraining) +
                        " --trials 1 --max-evaluations 20");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("must not be a training scenario"), std::string::npos) << r.err;
}

TEST(TunePidCli, BadOptionsAreUsageErrors) {
  for (const std::string args : {"--index bogus --scenarios " + kTraining, "--scenarios " + kTraining + " --max-evaluations 5",
                                 "--scenarios " + kTraining + " --fixed 0", "--scenarios " + kTraining + " --trials 0",
                                 "--scenarios " + kTraining + " --max-factor 0", std::string("--index kurtosis")}) {
    const CliRun r = tune(args);
    EXPECT_EQ(r.exit_code, 2) << args << ": " << r.err;
  }
}
