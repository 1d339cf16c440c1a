// Outputs named through the process's own descriptors, and run directories whose files
// a symlink makes one: cases a review found after the output-safety tests were written.
// `-o /dev/stdout >> log` must append to the log (following the link would have replaced
// it); `-o /dev/fd/1 | cat` must reach the pipe; two run files made one by a symlink, an
// empty --out and a name too long for its temporary are refused before the work.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "cli/cli_support.hpp"

namespace {

namespace fs = std::filesystem;
using gyronoise::test::CliRun;
using gyronoise::test::shell_quote;
using gyronoise::test::slurp;
using ::testing::HasSubstr;

const std::string kRecord = shell_quote(std::string(GYRONOISE_TEST_DATA_DIR) + "/records/sim_single_axis.csv");
const std::string kScenario =
    shell_quote((fs::path(GYRONOISE_SOURCE_DIR) / "scenarios" / "quantization_dominated.yaml").string());

class InheritedOutputsCli : public gyronoise::test::ScratchDirTest {
 protected:
  CliRun run(const std::string& line) {
    return gyronoise::test::run_shell("cd " + shell_quote(dir_.string()) + " && " + line, dir_);
  }
  const std::string cli_ = shell_quote(GYRONOISE_CLI);
};

TEST_F(InheritedOutputsCli, DevStdoutAppendsToTheRedirectedFile) {
  for (const std::string name : {"/dev/stdout", "/dev/fd/1", "/proc/self/fd/1"}) {
    SCOPED_TRACE(name);
    std::ofstream(dir_ / "log.txt") << "precious\n";
    // In a group: run_shell's own redirection of stdout follows the command.
    const CliRun r = run("{ " + cli_ + " allan " + kRecord + " -o " + name + " >> log.txt; }");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const std::string log = slurp(dir_ / "log.txt");
    EXPECT_EQ(log.rfind("precious\n", 0), 0u) << "the log was replaced";
    EXPECT_THAT(log, HasSubstr("gyronoise allan"));
    EXPECT_TRUE(fs::is_regular_file(dir_ / "log.txt"));
  }
}

TEST_F(InheritedOutputsCli, DevFdOfAPipeIsWrittenAsAStream) {
  const CliRun r = run("{ " + cli_ + " allan " + kRecord + " -o /dev/fd/1 | cat; }");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("gyronoise allan"));
}

TEST_F(InheritedOutputsCli, ADescriptorThatIsNotOpenIsRefused) {
  const CliRun r = run(cli_ + " allan " + kRecord + " -o /dev/fd/9");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_THAT(r.err, HasSubstr("descriptor 9, which is not open"));
}

TEST_F(InheritedOutputsCli, RunFilesMadeOneBySymlinkAreRefusedAndNothingIsWritten) {
  fs::create_directories(dir_ / "r");
  fs::create_symlink("data.csv", dir_ / "r" / "truth.json");
  const CliRun r = run(cli_ + " simulate " + kScenario + " --duration 20 -o r");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_THAT(r.err, HasSubstr("name the same file"));
  EXPECT_FALSE(fs::exists(dir_ / "r" / "data.csv"));
  fs::create_directories(dir_ / "v");
  fs::create_symlink("results.json", dir_ / "v" / "report.md");
  const CliRun v = run(cli_ + " validate " + kScenario + " --trials 2 --duration 200 --methods slopes -o v");
  EXPECT_EQ(v.exit_code, 1) << v.err;
  EXPECT_FALSE(fs::exists(dir_ / "v" / "results.json"));
}

TEST_F(InheritedOutputsCli, AnEmptyOutIsAUsageError) {
  for (const std::string command : {"simulate", "validate"}) {
    const CliRun r = run(cli_ + " " + command + " " + kScenario + " -o ''");
    EXPECT_EQ(r.exit_code, 2) << command << ": " << r.err;
    EXPECT_THAT(r.err, HasSubstr("must not be empty"));
  }
}

TEST_F(InheritedOutputsCli, ANameWithNoRoomForItsTemporaryIsRefusedBeforeTheWork) {
  std::ofstream(dir_ / "k.yaml") << "old\n";
  const std::string name(250, 'n');
  const CliRun r = run(cli_ + " fit " + kRecord + " --kalibr k.yaml -o " + name);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_THAT(r.err, HasSubstr("leaves no room for the name of its temporary"));
  EXPECT_EQ(slurp(dir_ / "k.yaml"), "old\n") << "an output was written before the refusal";
}

TEST_F(InheritedOutputsCli, AHugePathIsQuotedCut) {
  const CliRun r = run(cli_ + " allan " + kRecord + " -o " + std::string(5000, 'a') + "/x");
  EXPECT_EQ(r.exit_code, 1) << r.err.substr(0, 400);
  EXPECT_LT(r.err.size(), 1000u);
}

}  // namespace
