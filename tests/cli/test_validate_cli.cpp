// End-to-end: `gyronoise validate` exit codes, outputs and determinism.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <utility>
#include <vector>
#include <unistd.h>

#include "cli_support.hpp"

namespace {

using gyronoise::test::CliRun;
using gyronoise::test::run_shell;
using gyronoise::test::shell_quote;
using gyronoise::test::slurp;

const std::string kCli = GYRONOISE_CLI;
const std::filesystem::path kScenarios = std::filesystem::path(GYRONOISE_SOURCE_DIR) / "scenarios";

std::filesystem::path scratch(const std::string& name) { return gyronoise::test::fresh_scratch("validate_cli", name); }

/// Runs the CLI with `args` (shell words), stdin closed, capturing stdout and stderr.
CliRun validate(const std::string& args) {
  const auto dir = scratch("io");
  CliRun r = run_shell(shell_quote(kCli) + " validate " + args + " </dev/null", dir);
  std::filesystem::remove_all(dir);
  return r;
}

const std::string kPaper = (kScenarios / "pid_davar_paper_static.yaml").string();

}  // namespace

TEST(ValidateCli, WritesResultsAndReportAndPrintsTheTables) {
  const auto dir = scratch("ok");
  const CliRun r = validate(kPaper + " --trials 3 --duration 60 --methods ceres,slopes --seed 5 --out " + dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("| Truth | 1.72 | 18.89 | 102.3 |"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("### ceres"), std::string::npos);
  EXPECT_EQ(r.err.find('\r'), std::string::npos) << "progress bar drawn although stderr is a file";
  const auto doc = nlohmann::json::parse(slurp(dir / "results.json"));
  EXPECT_EQ(doc["format"], "gyronoise-validation-results");
  EXPECT_EQ(doc["options"]["trials"], 3);
  EXPECT_EQ(doc["options"]["seed"], 5);
  EXPECT_EQ(doc["scenario"]["duration_s"], 60.0);
  EXPECT_EQ(doc["trials"].size(), 3u);
  EXPECT_EQ(doc["methods"].size(), 2u);
  const std::string report = slurp(dir / "report.md");
  EXPECT_NE(report.find("# Validation of the noise-coefficient estimators"), std::string::npos);
  EXPECT_NE(report.find("--trials 3"), std::string::npos);
  // Nothing but the two outputs is left in the directory (temporaries renamed).
  long files = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir)) ++files;
  EXPECT_EQ(files, 2);
  std::filesystem::remove_all(dir);
}

TEST(ValidateCli, SameSeedSameResultsJsonForOneAndTwoThreads) {
  const auto a = scratch("t1"), b = scratch("t2");
  const std::string common = kPaper + " --trials 4 --duration 60 --methods ceres --seed 11";
  ASSERT_EQ(validate(common + " --threads 1 --out " + a.string()).exit_code, 0);
  ASSERT_EQ(validate(common + " --threads 2 --out " + b.string()).exit_code, 0);
  EXPECT_EQ(slurp(a / "results.json"), slurp(b / "results.json"));
  std::filesystem::remove_all(a);
  std::filesystem::remove_all(b);
}

TEST(ValidateCli, BadInputExitsOneWithAClearMessage) {
  CliRun r = validate("/nonexistent/scenario.yaml --trials 2");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("/nonexistent/scenario.yaml"), std::string::npos) << r.err;
  // A scenario with bursts runs the dynamic study (test_validate_dynamic_cli.cpp); fit
  // methods cannot score it.
  r = validate((kScenarios / "pid_davar_paper_vibration.yaml").string() + " --trials 2 --methods ceres");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("stationary"), std::string::npos) << r.err;
}

TEST(ValidateCli, OptionValuesOutsideTheirRangeAreUsage) {
  // Seen without opening the scenario: exit 2, naming the option and the value
  // (tests/cli/test_cli_rules.cpp holds the rule for every sub-command).
  for (const auto& [args, named] : std::vector<std::pair<std::string, std::string>>{
           {" --trials 0", "--trials: value '0'"},
           {" --trials 2 --methods ceres,bogus", "bogus"},
           {" --trials 2 --terms N,X", "--terms: value 'N,X'"},
           {" --trials 2 --selection-z 0", "--selection-z: value '0'"},
           {" --trials 2 --misfit-p 1.5", "--misfit-p: value '1.5'"},
           // The rules Python's validate() applies through validation::validation_options
           // (study_args.hpp): the fit's estimators and grids, the usable confidence range,
           // the choices (python/tests/test_core_validate.py checks the two side by side).
           {" --trials 2 --estimator mdev", "--estimator: mdev"},
           {" --trials 2 --taus log:200", "--taus: value 'log:200'"},
           {" --trials 2 --confidence 1e-7", "--confidence: value '1e-7'"},
           {" --trials 2 --ramp-model linear", "--ramp-model: linear"},
           {" --trials 2 --tau-correlation none", "--tau-correlation: none"}}) {
    const CliRun r = validate(kPaper + args);
    EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.err;
    EXPECT_NE(r.err.find(named), std::string::npos) << r.err;
  }
}

TEST(ValidateCli, FitOptionsReachTheFitAndTheRecord) {
  // The fit options of the study are recorded in results.json and in report.md's
  // command line; a stricter selection gives a different study (fewer terms kept).
  const auto a = scratch("z1"), b = scratch("z3");
  const std::string common = kPaper + " --trials 6 --duration 120 --methods ceres --seed 3";
  ASSERT_EQ(validate(common + " --out " + a.string()).exit_code, 0);
  ASSERT_EQ(validate(common + " --selection-z 3 --ramp-model deterministic --tau-correlation ignored --misfit-p 0.05 --out " +
                     b.string()).exit_code, 0);
  const auto da = nlohmann::json::parse(slurp(a / "results.json"));
  const auto db = nlohmann::json::parse(slurp(b / "results.json"));
  EXPECT_EQ(da["options"]["selection_z"], 1.0);
  EXPECT_EQ(da["options"]["ramp_model"], "rw-fm");
  EXPECT_EQ(db["options"]["selection_z"], 3.0);
  EXPECT_EQ(db["options"]["ramp_model"], "deterministic");
  EXPECT_EQ(db["options"]["tau_correlation"], "ignored");
  EXPECT_EQ(db["options"]["misfit_p_value"], 0.05);
  EXPECT_NE(slurp(b / "report.md").find("--selection-z 3"), std::string::npos);
  EXPECT_NE(da["methods"], db["methods"]);
  std::filesystem::remove_all(a);
  std::filesystem::remove_all(b);
}

TEST(ValidateCli, BadUsageExitsTwo) {
  EXPECT_EQ(validate("").exit_code, 2);                       // no scenario
  EXPECT_EQ(validate(kPaper + " --trials abc").exit_code, 2);  // not a number
  EXPECT_EQ(validate(kPaper + " --no-such-option").exit_code, 2);
}
