// The shared text rules as the command line meets them (ARCHITECTURE.md, "Inputs are
// bounded and named"): every comma-separated option follows core/text.hpp's
// comma_list (items trimmed; an empty item is a usage error, in test_cli_rules.cpp),
// and an Allan curve is read by the record reader's delimited-text rules.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <tuple>
#include <vector>

#include "cli/cli_support.hpp"

namespace {

using gyronoise::test::CliRun;
using gyronoise::test::shell_quote;
using ::testing::HasSubstr;

namespace fs = std::filesystem;

// 20 samples at 100 Hz, with a t_s time column.
const std::string kRecord = shell_quote(std::string(GYRONOISE_TEST_DATA_DIR) + "/records/sim_single_axis.csv");

class CliTextRules : public gyronoise::test::ScratchDirTest {
 protected:
  CliRun run(const std::string& command, const std::string& input, const std::string& args) const {
    return gyronoise::test::run_shell(shell_quote(GYRONOISE_CLI) + " " + command + " " + input + " " + args +
                                          " </dev/null",
                                      dir_);
  }

  /// An OADEV curve of white rate noise N = 1e-3 rad/sqrt(s) and a random walk
  /// K = 2e-4 rad/s^1.5 (the model's own values, no noise: the fit recovers them),
  /// tau0 = 0.01 s, N = 60001 phase points; cells separated by `sep`.
  std::string curve(const std::string& name, char sep, const std::string& deviation_header) const {
    const fs::path file = dir_ / name;
    std::ofstream out(file);
    out << "# written by the test\n" << "tau_s" << sep << deviation_header << sep << "n\n";
    for (long m = 1; m <= 1024; m *= 2) {
      const double tau = 0.01 * static_cast<double>(m);
      const double avar = 1e-6 / tau + 4e-8 * tau / 3.0;
      out << tau << sep << std::sqrt(avar) << sep << 60001 - 2 * m << "\n";
    }
    return shell_quote(file.string());
  }
};

TEST_F(CliTextRules, ListItemsAreTrimmed) {
  // The same list with blanks around its items gives the same output, byte for byte.
  struct Case {
    std::string command, input, plain, spaced;
  };
  const std::string data = curve("c.csv", ',', "deviation [rad/s]");
  const std::vector<Case> cases{
      {"allan", kRecord, "--estimator oadev,mdev", "--estimator ' oadev , mdev '"},
      {"allan", kRecord, "--taus 0.01,0.02", "--taus '0.01, 0.02'"},
      {"fit", data, "--terms N,K", "--terms 'N, K'"},
  };
  for (const Case& c : cases) {
    const CliRun plain = run(c.command, c.input, c.plain);
    const CliRun spaced = run(c.command, c.input, c.spaced);
    EXPECT_EQ(plain.exit_code, 0) << c.plain << "\n" << plain.err;
    EXPECT_EQ(spaced.exit_code, 0) << c.spaced << "\n" << spaced.err;
    EXPECT_FALSE(plain.out.empty());
    EXPECT_EQ(spaced.out, plain.out) << c.spaced;
  }
}

TEST_F(CliTextRules, FitReadsACurveInEveryLayoutARecordMayHave) {
  // One curve written with ',', ';' and blanks, its unit in each header form of a
  // record's column names: the same fit, byte for byte.
  const CliRun reference = run("fit", curve("comma.csv", ',', "deviation [rad/s]"), "--terms N,K --output json");
  ASSERT_EQ(reference.exit_code, 0) << reference.err;
  EXPECT_THAT(reference.out, HasSubstr("\"N\""));
  for (const auto& [name, sep, header] : std::vector<std::tuple<std::string, char, std::string>>{
           {"semicolon.csv", ';', "deviation [rad/s]"},
           {"blanks.txt", ' ', "deviation_rad_s"},
           {"tabs.txt", '\t', "oadev(rad/s)"}}) {
    const CliRun r = run("fit", curve(name, sep, header), "--terms N,K --output json");
    EXPECT_EQ(r.exit_code, 0) << name << "\n" << r.err;
    // The source's name differs; everything else is the same.
    std::string out = r.out;
    const std::string from = name, to = "comma.csv";
    for (std::size_t at = out.find(from); at != std::string::npos; at = out.find(from, at + to.size()))
      out.replace(at, from.size(), to);
    EXPECT_EQ(out, reference.out) << name;
  }
}

}  // namespace
