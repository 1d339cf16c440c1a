// End-to-end: hostile scenarios and overrides through `gyronoise simulate` and
// `gyronoise validate`, one row per case, with the exit code of the rule (2: the command
// line alone is wrong; 1: a file, or the environment, broke a rule) and what the
// message must name. Every run is under `ulimit -v 4000000`: a case that allocated
// instead of refusing would fail with exit 3 (std::bad_alloc), not take the machine.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "cli/cli_support.hpp"

namespace {

namespace fs = std::filesystem;
using gyronoise::test::CliRun;
using gyronoise::test::shell_quote;

const fs::path kScenarios = fs::path(GYRONOISE_SOURCE_DIR) / "scenarios";

struct CliCase {
  const char* name;
  std::string args;      ///< after the executable; {S} = the paper's static scenario, {D} = the scratch dir
  std::string file;      ///< written to {D}/case.yaml when not empty
  int exit_code;
  std::vector<std::string> says;  ///< parts of stderr
};

std::ostream& operator<<(std::ostream& out, const CliCase& c) { return out << c.name; }

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  for (auto at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size()))
    text.replace(at, from.size(), to);
  return text;
}

const std::string kSmall =
    "name: small\nsample_rate_hz: 100\nduration_s: 10\nseed: 1\naxes:\n  - name: x\n    noise: {N: 1 deg/sqrt(h)}\n";

class ScenarioLimitsCli : public gyronoise::test::ScratchDirTest,
                          public ::testing::WithParamInterface<CliCase> {};

TEST_P(ScenarioLimitsCli, ExitCodeAndMessage) {
  const CliCase& c = GetParam();
  if (!c.file.empty()) std::ofstream(dir_ / "case.yaml") << c.file;
  std::string args = replaced(c.args, "{S}", shell_quote((kScenarios / "pid_davar_paper_static.yaml").string()));
  args = replaced(args, "{D}", shell_quote(dir_.string()));
  // From the scratch directory, so that a default out/<name> lands (or escapes) there.
  const CliRun r = gyronoise::test::run_shell(
      "cd " + shell_quote(dir_.string()) + " && " + gyronoise::test::address_space_limit(4000000) +
          shell_quote(GYRONOISE_CLI) + " " + args, dir_);
  EXPECT_EQ(r.exit_code, c.exit_code) << r.err;
  for (const std::string& part : c.says) EXPECT_NE(r.err.find(part), std::string::npos) << part << " in: " << r.err;
  EXPECT_LT(r.err.size(), 1500u) << "a readable message, not the input: " << r.err.substr(0, 300);
  EXPECT_EQ(r.err.find("internal error"), std::string::npos) << r.err;
  // A refused run writes nothing: no out/ directory, nothing above the scratch directory.
  if (c.exit_code != 0) EXPECT_FALSE(fs::exists(dir_ / "out")) << r.err;
  EXPECT_FALSE(fs::exists(dir_.parent_path() / "escaped"));
}

INSTANTIATE_TEST_SUITE_P(
    Cases, ScenarioLimitsCli,
    ::testing::Values(
        CliCase{"SimulateSeedMinusOne", "simulate {S} --seed -1", "", 2, {"--seed", "'-1'", "below 2^64"}},
        CliCase{"SimulateSeed2To64", "simulate {S} --seed 18446744073709551616", "", 2, {"'18446744073709551616'"}},
        CliCase{"SimulateSeedHex", "simulate {S} --seed 0x10", "", 2, {"--seed"}},
        CliCase{"ValidateSeedMinusOne", "validate {S} --seed -1 --trials 1", "", 2, {"--seed", "'-1'"}},
        CliCase{"ValidateDurationMinusOne", "validate {S} --duration -1 --trials 1", "", 2, {"--duration", "'-1'"}},
        CliCase{"ValidateDurationNan", "validate {S} --duration nan --trials 1", "", 2, {"--duration"}},
        CliCase{"SimulateDurationTooLongForMemory", "simulate {S} --duration 1e9", "", 1,
                {"--duration", "100000000000 samples", "bytes", "available"}},
        CliCase{"ValidateDurationTooLongForMemory", "validate {S} --duration 1e9 --trials 4 --threads 2", "", 1,
                {"--duration", "2 runs at once", "bytes"}},
        CliCase{"SimulateRecordTooLargeForMemory", "simulate {D}/case.yaml",
                replaced(kSmall, "sample_rate_hz: 100\nduration_s: 10", "sample_rate_hz: 1e6\nduration_s: 1e6"), 1,
                {"case.yaml:3", "'duration_s'", "1000000000000 samples", "bytes"}},
        CliCase{"SimulateAboveTheSampleRateBound", "simulate {D}/case.yaml",
                replaced(kSmall, "sample_rate_hz: 100", "sample_rate_hz: 1e12"), 1,
                {"case.yaml:2", "'sample_rate_hz'", "at most 1e9 Hz"}},
        CliCase{"ValidateRecordTooLargeForMemory", "validate {D}/case.yaml --trials 2",
                replaced(kSmall, "duration_s: 10", "duration_s: 1e9"), 1, {"case.yaml:3", "'duration_s'", "bytes"}},
        CliCase{"SimulateNameTraversal", "simulate {D}/case.yaml", replaced(kSmall, "name: small", "name: ../../escaped"),
                1, {"case.yaml:1", "'name'", "single file-name component"}},
        CliCase{"SimulateNameAbsolute", "simulate {D}/case.yaml", replaced(kSmall, "name: small", "name: /tmp/escaped"), 1,
                {"'name'", "'/'"}},
        CliCase{"SimulateB1e300", "simulate {D}/case.yaml",
                replaced(kSmall, "{N: 1 deg/sqrt(h)}", "{N: 1 deg/sqrt(h), B: 1e300 deg/h}"), 1,
                {"case.yaml:7", "'axes[0].noise.B'", "at most 1e6 rad/s"}},
        CliCase{"SimulateADirectory", "simulate {D}", "", 1, {"is a directory"}},
        CliCase{"SimulateAOneLineCsv", "simulate {D}/case.yaml", std::string(1'700'000, '7') + "\n", 1,
                {"(1700000 bytes)", "expected a mapping"}},
        CliCase{"SimulateUtf16", "simulate {D}/case.yaml", std::string("\xff\xfe" "n\0a\0", 6), 1, {"UTF-16"}},
        CliCase{"SimulateGzip", "simulate {D}/case.yaml", std::string("\x1f\x8b\x08\0", 4), 1, {"gzip"}},
        CliCase{"SimulateLargestSeed", "simulate {D}/case.yaml --seed 18446744073709551615 --out {D}/ok", kSmall, 0, {}}),
    [](const ::testing::TestParamInfo<CliCase>& p) { return std::string(p.param.name); });

// A record that is fine by every bound but not for the memory this process may use:
// refused naming the limit, before it is allocated (it would be exit 3, bad_alloc).
TEST(ScenarioLimitsCliMemory, AnAddressSpaceLimitIsNamed) {
  GYRONOISE_SKIP_WITHOUT_ADDRESS_SPACE_LIMIT();
  const fs::path dir = fs::temp_directory_path() / ("gyronoise_memory_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  // 10^8 samples with exact flicker: 0.8 GB of record and 2.4 GB of FFT buffers.
  std::ofstream(dir / "big.yaml") << replaced(replaced(kSmall, "duration_s: 10", "duration_s: 1e6"),
                                              "{N: 1 deg/sqrt(h)}", "{N: 1 deg/sqrt(h), B: 1 deg/h}");
  const CliRun r = gyronoise::test::run_shell("ulimit -v 1000000 && " + shell_quote(GYRONOISE_CLI) + " simulate " +
                                                  shell_quote((dir / "big.yaml").string()) + " --out " +
                                                  shell_quote((dir / "o").string()),
                                              dir);
  fs::remove_all(dir);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("RLIMIT_AS"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("100000000 samples"), std::string::npos) << r.err;
}

}  // namespace
