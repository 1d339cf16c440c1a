// One exit-code rule for every sub-command (README.md, "Exit codes"): a command-line
// value outside its option's documented range, or two options that conflict, is a
// usage error (exit 2) seen without opening a file; what only a file shows to be wrong
// is an input error (exit 1); exit 3 is never reachable from the command line. Each row
// is a command line run against every sub-command it names, with the expected exit
// code and a substring of the message.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "cli/cli_support.hpp"

namespace {

using gyronoise::test::CliRun;
using gyronoise::test::shell_quote;
using ::testing::HasSubstr;
using ::testing::Not;

namespace fs = std::filesystem;

const std::string kScenario =
    shell_quote((fs::path(GYRONOISE_SOURCE_DIR) / "scenarios" / "pid_davar_paper_static.yaml").string());
// 20 samples at 100 Hz (0.2 s), with a t_s time column.
const std::string kRecord = shell_quote(std::string(GYRONOISE_TEST_DATA_DIR) + "/records/sim_single_axis.csv");

struct Rule {
  std::vector<std::string> commands;  // the sub-commands the row applies to
  std::string args;                   // appended after the sub-command's positional argument
  int exit_code;
  std::string message;                // a substring of stderr
};

const std::vector<std::string> kAll{"simulate", "allan", "fit", "validate"};
const std::vector<std::string> kRecords{"allan", "fit"};
const std::vector<std::string> kScenarios{"simulate", "validate"};
const std::vector<std::string> kConfidence{"allan", "fit", "validate"};
const std::vector<std::string> kPlots{"simulate", "allan", "fit"};
const std::vector<std::string> kUnits{"simulate", "allan", "fit"};
const std::vector<std::string> kFitGrids{"fit", "validate"};

const std::string k400Digits(400, '9');
const std::string kLongWord(5000, 'x');

const std::vector<Rule> kRules{
    // Malformed command lines.
    {kAll, "--no-such-option", 2, "usage error: The following argument was not expected: --no-such-option"},
    {kAll, "--trials", 2, "usage error"},
    // Integers: the range, and the value quoted as typed.
    {kScenarios, "--threads 0", 2, "--threads: value '0': must be an integer in [1, 256]"},
    {kScenarios, "--threads 257", 2, "must be an integer in [1, 256]"},
    {kScenarios, "--threads 1.5", 2, "--threads: value '1.5': not an integer"},
    {{"validate"}, "--trials 0", 2, "--trials: value '0': must be an integer in [1, 10000000]"},
    {{"validate"}, "--trials 99999999999999999999", 2, "value '99999999999999999999': must be an integer"},
    {{"validate"}, "--trials " + k400Digits, 2, "... (400 bytes)': must be an integer"},
    {{"validate"}, "--reweight 0", 2, "--reweight: value '0': must be an integer in [1, 100]"},
    // Reals: not a number, not finite, out of a double's range, out of the option's range.
    {kRecords, "--rate abc", 2, "--rate: value 'abc': not a number"},
    {kRecords, "--rate ''", 2, "--rate: value '': not a number"},
    {kRecords, "--rate nan", 2, "--rate: value 'nan': not a finite number"},
    {kRecords, "--rate inf", 2, "--rate: value 'inf': not a finite number"},
    {kRecords, "--rate 0", 2, "--rate: value '0': must be in (0, 1e+09]"},
    {kRecords, "--rate -0", 2, "must be in (0, 1e+09]"},
    {kRecords, "--rate 1e308", 2, "--rate: value '1e308': must be in (0, 1e+09]"},
    {kRecords, "--rate 1e400", 2, "--rate: value '1e400': out of the range of a double"},
    {kRecords, "--rate 0x1p3", 2, "not a number"},
    {kRecords, "--rate " + kLongWord, 2, "... (5000 bytes)': not a number"},
    {kRecords, "--time-tolerance 0", 2, "--time-tolerance: value '0': must be in [1e-12, 0.5]"},
    {kScenarios, "--duration -1", 2, "--duration: value '-1': must be > 0"},
    {kScenarios, "--duration nan", 2, "not a finite number"},
    {{"fit"}, "--selection-z 0", 2, "--selection-z: value '0': must be > 0"},
    {{"validate"}, "--selection-z -1", 2, "must be > 0"},
    {{"validate"}, "--misfit-p 1", 2, "--misfit-p: value '1': must be in [0, 1)"},
    // --confidence: its usable range, the same everywhere.
    {kConfidence, "--confidence 0.9999999999999999", 2, "--confidence: value '0.9999999999999999': must be in [1e-06, 0.999999999]"},
    {kConfidence, "--confidence 0", 2, "must be in [1e-06, 0.999999999]"},
    {kConfidence, "--confidence 1", 2, "must be in [1e-06, 0.999999999]"},
    {kConfidence, "--confidence nan", 2, "not a finite number"},
    // Names: units, pictures, lists.
    {kUnits, "--units bad", 2, "--units: value 'bad'"},
    {kRecords, "--output-units bogus", 2, "--output-units: value 'bogus'"},
    {kRecords, "--output-units deg", 2, "--output-units: value 'deg': not a rate unit"},
    {kRecords, "--units deg --input-kind rate", 2, "--units"},
    {kPlots, "--plot x.jpg", 2, "--plot: value 'x.jpg'"},
    {{"allan"}, "--noise-id 5", 2, "--noise-id: value '5': expected auto, stable32 or an integer alpha in -4..2"},
    {{"fit"}, "--noise-id x", 2, "--noise-id: value 'x'"},
    {{"allan"}, "--estimator bogus", 2, "--estimator"},
    {{"validate"}, "--estimator mdev", 2, "--estimator"},
    {{"validate"}, "--methods bogus", 2, "--methods: value 'bogus'"},
    {{"validate"}, "--methods ''", 2, "--methods: value ''"},
    {{"validate"}, "--terms X", 2, "--terms: value 'X'"},
    {{"fit"}, "--terms N,N", 2, "--terms: value 'N,N': a term is listed twice"},
    // Every comma-separated list: one rule (core/text.hpp comma_list), no empty item.
    {{"fit"}, "--terms N,,B", 2, "--terms: value 'N,,B': an empty item in the comma-separated list"},
    {{"fit"}, "--terms N,", 2, "--terms: value 'N,': an empty item"},
    {{"fit"}, "--terms ' , '", 2, "an empty item"},
    {{"validate"}, "--terms N,,K", 2, "--terms: value 'N,,K': an empty item"},
    {{"validate"}, "--methods ceres,", 2, "--methods: value 'ceres,': an empty item"},
    {{"allan"}, "--estimator oadev,,mdev", 2, "--estimator: value 'oadev,,mdev': an empty item"},
    {kRecords, "--taus 0.01,,0.02", 2, "--taus: value '0.01,,0.02': an empty item"},
    {kRecords, "--taus 0.01,", 2, "--taus: value '0.01,': an empty item"},
    {{"allan"}, "--taus log:0", 2, "--taus: value 'log:0'"},
    // The fit's limit on the grid (its cost grows as the number of taus squared).
    {kFitGrids, "--taus log:1000", 2, "--taus: value 'log:1000': a fit takes at most log:100"},
    {kFitGrids, "--taus log:101", 2, "a fit takes at most log:100"},
    // --start / --end: their own rules (usage), then the record's length (input).
    {kRecords, "--end 0", 2, "--end: value '0': must be > 0"},
    {kRecords, "--start nan", 2, "--start: value 'nan': not a finite number"},
    {kRecords, "--start -1", 2, "--start: value '-1': must be >= 0"},
    {kRecords, "--end inf", 2, "--end: value 'inf': not a finite number"},
    {kRecords, "--start 0.1 --end 0.1", 2, "--end 0.1 s must be after --start 0.1 s"},
    {kRecords, "--start 0.1 --end 0.05", 2, "must be after --start"},
    {kRecords, "--start 10", 1, "'--start': value '10': must lie in [0, 0.2) s, the record's length"},
    {kRecords, "--end 10", 1, "'--end': value '10': must lie in (--start, 0.2] s, the record's length"},
    {kRecords, "--start 0.101 --end 0.109", 1, "holds no sample"},
    {kRecords, "--start 0.19999", 1, "'--start': value '0.19999': the stretch [0.19999, 0.2) s holds no sample"},
    // An empty name would silently mean the default.
    {kRecords, "--column ''", 2, "--column: value '': must not be empty"},
    {kRecords, "--time-column ''", 2, "--time-column: value '': must not be empty"},
    {{"validate"}, "--axis ''", 2, "--axis: value '': must not be empty"},
    // Values only the file can judge stay input errors.
    {kRecords, "--rate 50", 1, "--rate"},
    {kRecords, "--column nosuch", 1, "nosuch"},
};

class CliRules : public gyronoise::test::ScratchDirTest {};

std::string positional(const std::string& command) {
  return command == "simulate" || command == "validate" ? kScenario : kRecord;
}

TEST_F(CliRules, EverySubCommandAppliesTheSameExitCodeRule) {
  for (const Rule& rule : kRules) {
    for (const std::string& command : rule.commands) {
      // simulate writes nowhere but the scratch directory, even if a row were accepted.
      const std::string out = command == "simulate" ? " --out " + shell_quote((dir_ / "sim").string()) : "";
      const std::string line = shell_quote(GYRONOISE_CLI) + " " + command + " " + positional(command) + out + " " +
                               rule.args + " </dev/null";
      const CliRun r = gyronoise::test::run_shell(line, dir_);
      const std::string shown = command + " " + rule.args.substr(0, 120);
      EXPECT_EQ(r.exit_code, rule.exit_code) << shown << "\n" << r.err.substr(0, 2000);
      EXPECT_THAT(r.err, HasSubstr(rule.message)) << shown;
      EXPECT_THAT(r.err, Not(HasSubstr("internal error"))) << shown;
      // A message quotes a value cut to a readable length, never the whole of it.
      EXPECT_LT(r.err.size(), 1000u) << shown;
      EXPECT_FALSE(fs::exists(dir_ / "sim")) << shown << ": an output was written";
    }
  }
}

// An empty positional name is a malformed command line, named as such (it used to be
// "cannot open" with no name at all).
TEST_F(CliRules, AnEmptyFileNameIsAUsageError) {
  for (const std::string& command : kAll) {
    const CliRun r = gyronoise::test::run_shell(shell_quote(GYRONOISE_CLI) + " " + command + " '' </dev/null", dir_);
    EXPECT_EQ(r.exit_code, 2) << command << "\n" << r.err;
    EXPECT_THAT(r.err, HasSubstr("must not be empty")) << command;
  }
}

}  // namespace
