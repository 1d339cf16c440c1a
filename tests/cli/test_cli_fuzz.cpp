// A seeded, bounded fuzz of every sub-command's option parser: random and boundary
// values (empty, '-', huge, 1e309, nan, inf, -0, 0x1p3, 309-digit integers, UTF-8 and
// control characters, very long strings, random bytes) given to random options of
// simulate, allan, fit and validate. Whatever the value, the tool must answer with
// exit 0, 1 or 2: never 3 (an internal error) and never a signal. Fixed seed, a few
// hundred runs on tiny inputs, so that it stays well under a minute in Release.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "cli/cli_support.hpp"

namespace {

using gyronoise::test::CliRun;
using gyronoise::test::shell_quote;
using ::testing::Not;
using ::testing::HasSubstr;

namespace fs = std::filesystem;

constexpr std::uint64_t kSeed = 20261216;
constexpr int kRuns = 320;

// 2 Hz for 20 s: 40 samples, so that an accepted command line finishes in milliseconds.
constexpr const char* kTinyScenario = R"(name: tiny
sample_rate_hz: 2
duration_s: 20
seed: 7
axes:
  - name: x
    noise:
      N: 1.72 deg/sqrt(h)
      K: 102.28 deg/h/sqrt(h)
)";

struct Command {
  std::string name;
  std::vector<std::string> options;  // options taking a value
  std::vector<std::string> flags;    // options taking none
};

const std::vector<Command> kCommands{
    {"simulate", {"--seed", "--duration", "--format", "--units", "--plot", "--threads"}, {}},
    {"allan",
     {"--start", "--end", "--format", "--rate", "--column", "--time-column", "--time-tolerance", "--input-kind",
      "--units", "--output-units", "--estimator", "--taus", "--confidence", "--edf-model", "--noise-id", "--output",
      "--plot"},
     {}},
    {"fit",
     {"--start", "--end", "--format", "--rate", "--column", "--time-column", "--time-tolerance", "--input-kind",
      "--units", "--output-units", "--input", "--estimator", "--taus", "--noise-id", "--method", "--terms",
      "--selection-z", "--ramp-model", "--confidence", "--tau-correlation", "--duration", "--tau0", "--output",
      "--plot"},
     {"--cross-check"}},
    {"validate",
     {"--trials", "--threads", "--seed", "--methods", "--duration", "--estimator", "--taus", "--terms", "--axis",
      "--confidence", "--reweight", "--misfit-p", "--selection-z", "--tau-correlation", "--ramp-model"},
     {"--no-trials", "--no-progress"}},
};

/// The boundary values every option is tried with, besides random strings.
std::vector<std::string> boundary_values() {
  return {"",       "-",          "--",          "0",           "-0",         "1",         "-1",
          "2",      "0.5",        "1e-9",        "1e308",       "1e309",      "-1e309",    "1e-400",
          "nan",    "-nan",       "inf",         "-inf",        "0x1p3",      "0x10",      "010",
          "+5",     " 1",         "1 ",          "1,2",         "abc",        "auto",      "all",
          "octave", "decade",     "log:1000",    "log:0",       "log:-1",     "log:",      "0.01,0.02",
          "N,B,K",  "N,N",        "truth",       "ceres",       "paper,slopes", "oadev",   "tdev",
          "rad/s",  "deg/h",      "deg",         "1",           "x.png",      "x.jpg",     "x.svg",
          "none",   "t_s",        "rate_x_rad_s", "3",          "\xC3\xA9\xC2\xB0\xC2\xB5", "\x01\x02\x7F",
          "\t",     "\xFF\xFE",   std::string(309, '9'),         "-" + std::string(309, '9'),
          "18446744073709551616", "9223372036854775808", "1" + std::string(400, '0'), std::string(4000, 'x'),
          "0." + std::string(500, '0') + "1"};
}

/// Plausible values of each option, so that the fuzz also gets past the parser and
/// into the readers and the analysis with the hostile values given to other options.
const std::map<std::string, std::vector<std::string>> kPlausible{
    {"--start", {"0", "0.05"}},           {"--end", {"0.15", "0.2"}},
    {"--format", {"auto", "csv", "text"}}, {"--rate", {"100"}},
    {"--column", {"rate_x_rad_s", "2"}},  {"--time-column", {"t_s", "none", "1"}},
    {"--time-tolerance", {"1e-6"}},       {"--input-kind", {"rate", "angle"}},
    {"--units", {"rad/s", "deg/h"}},      {"--output-units", {"deg/h"}},
    {"--estimator", {"oadev", "adev"}},   {"--taus", {"octave", "all", "log:10"}},
    {"--confidence", {"0.95", "0.683"}},  {"--edf-model", {"stable32"}},
    {"--noise-id", {"0", "auto"}},        {"--output", {"json", "csv"}},
    {"--plot", {"p.svg"}},                {"--input", {"record"}},
    {"--method", {"slopes", "unweighted", "paper"}}, {"--terms", {"N,K", "auto"}},
    {"--selection-z", {"2"}},             {"--ramp-model", {"deterministic"}},
    {"--tau-correlation", {"ignored"}},   {"--duration", {"30"}},
    {"--tau0", {"0.01"}},                 {"--seed", {"5"}},
    {"--threads", {"2"}},                 {"--methods", {"slopes", "unweighted,paper"}},
    {"--axis", {"x"}},                    {"--reweight", {"3"}},
    {"--misfit-p", {"0.05"}},             {"--trials", {"2"}},
};

std::string random_text(std::mt19937_64& rng) {
  static const std::string alphabet = "0123456789.eE+-,:/ _xXnaNifINFpP\t\x01\x7F\xC3\xA9";
  std::uniform_int_distribution<int> length(0, 24);
  std::uniform_int_distribution<std::size_t> pick(0, alphabet.size() - 1);
  std::string s;
  for (int n = length(rng); n > 0; --n) s += alphabet[pick(rng)];
  return s;
}

/// Valid values that would only make the run long (many trials, a long record, a
/// large seed is cheap): the resource limits are another test's concern.
bool costly(const std::string& option, const std::string& value) {
  if (option != "--trials" && option != "--duration" && option != "--threads") return false;
  double v = 0.0;
  const char* first = value.data() + (value.starts_with('+') ? 1 : 0);
  const auto [ptr, ec] = std::from_chars(first, value.data() + value.size(), v);
  if (ec != std::errc{} || ptr != value.data() + value.size() || !std::isfinite(v)) return false;
  if (option == "--trials") return v > 3;
  if (option == "--threads") return v > 4;
  return v > 200;  // --duration, s: 2 Hz x 200 s is still tiny
}

class CliFuzz : public gyronoise::test::ScratchDirTest {};

TEST_F(CliFuzz, NoOptionValueReachesAnInternalErrorOrASignal) {
  const fs::path scenario = dir_ / "tiny.yaml";
  std::ofstream(scenario) << kTinyScenario;
  const std::string record = shell_quote(std::string(GYRONOISE_TEST_DATA_DIR) + "/records/sim_single_axis.csv");
  const std::vector<std::string> boundary = boundary_values();

  std::mt19937_64 rng(kSeed);
  std::uniform_int_distribution<int> option_count(1, 3);
  std::uniform_int_distribution<int> coin(0, 3);
  int accepted = 0, input_errors = 0, usage_errors = 0;
  for (int run = 0; run < kRuns; ++run) {
    const Command& c = kCommands[static_cast<std::size_t>(run) % kCommands.size()];
    const bool scenario_input = c.name == "simulate" || c.name == "validate";
    std::string line = shell_quote(GYRONOISE_CLI) + " " + c.name + " " +
                       (scenario_input ? shell_quote(scenario.string()) : record);
    if (c.name == "simulate") line += " --out " + shell_quote((dir_ / "sim").string());
    if (c.name == "validate") line += " --trials 2";
    std::string shown;
    for (int k = option_count(rng); k > 0; --k) {
      const std::string& option =
          c.options[std::uniform_int_distribution<std::size_t>(0, c.options.size() - 1)(rng)];
      const int kind = coin(rng);  // 0 random text, 1 boundary value, 2 and 3 a plausible one
      const auto& plausible = kPlausible.at(option);
      std::string value =
          kind == 0   ? random_text(rng)
          : kind == 1 ? boundary[std::uniform_int_distribution<std::size_t>(0, boundary.size() - 1)(rng)]
                      : plausible[std::uniform_int_distribution<std::size_t>(0, plausible.size() - 1)(rng)];
      if (option == "--trials" && c.name == "validate") continue;  // given once above
      if (costly(option, value)) value = "1";
      line += " " + option + " " + shell_quote(value);
      shown += " " + option + " '" + value.substr(0, 40) + "'";
    }
    if (!c.flags.empty() && coin(rng) == 0) line += " " + c.flags.front();
    // Plots and outputs stay in the scratch directory.
    const CliRun r = gyronoise::test::run_shell("cd " + shell_quote(dir_.string()) + " && " + line + " </dev/null", dir_);
    ASSERT_TRUE(r.exit_code == 0 || r.exit_code == 1 || r.exit_code == 2)
        << "run " << run << ": " << c.name << shown << "\nexit " << r.exit_code << "\n" << r.err.substr(0, 2000);
    EXPECT_THAT(r.err, Not(HasSubstr("internal error"))) << c.name << shown;
    EXPECT_LT(r.err.size(), 2000u) << c.name << shown << ": a message must cut what it quotes";
    (r.exit_code == 0 ? accepted : r.exit_code == 1 ? input_errors : usage_errors)++;
  }
  std::printf("%d runs: %d exit 0, %d exit 1, %d exit 2\n", kRuns, accepted, input_errors, usage_errors);
  // The fuzz reaches past the parser too, not only into usage errors.
  EXPECT_GT(accepted + input_errors, kRuns / 20) << accepted << " accepted, " << input_errors << " input errors";
  EXPECT_GT(usage_errors, kRuns / 4);
}

}  // namespace
