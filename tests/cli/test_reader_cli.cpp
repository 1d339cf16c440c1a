// The record and curve readers' rules end to end, over `allan` and `fit` alike: one
// table row per hostile input, with the exit code the rule gives (1 input, 2 usage,
// never 3) and a part of the message.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "cli/cli_support.hpp"

namespace {

using gyronoise::test::CliRun;
using ::testing::HasSubstr;

struct ReaderCase {
  const char* name;
  const char* file;     // written into the scratch directory ("" = none)
  std::string bytes;
  const char* options;  // after FILE
  int exit_code;
  const char* expected;  // part of stderr (errors) or stdout (success)
};

// n rows of noise "t<sep>rate" at 100 Hz; decimal commas when asked.
std::string noise_rows(int n, const char* header, char sep, bool decimal_comma, double time_unit = 1.0) {
  std::string out = std::string(header) + "\n";
  char line[96];
  for (int k = 0; k < n; ++k) {
    std::snprintf(line, sizeof line, "%.10g%c%.8f\n", 0.01 * k / time_unit, sep,
                  1e-3 * std::sin(12.9898 * k) * std::cos(78.233 * k));
    std::string text = line;
    if (decimal_comma)
      for (std::size_t i = text.find(sep) + 1; i < text.size(); ++i)
        if (text[i] == '.') text[i] = ',';
    out += text;
  }
  return out;
}

std::string f64(const std::vector<double>& v) {
  return std::string(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(double));
}

std::vector<ReaderCase> cases() {
  std::vector<double> denormals, noise;
  for (int i = 0; i < 2000; ++i) {
    denormals.push_back(4.9e-324 * (1 + i % 5));
    noise.push_back(std::sin(12.9898 * i) * std::cos(78.233 * i));
  }
  std::string constant = "rate\n";
  for (int i = 0; i < 2000; ++i) constant += "0.001\n";
  return {
      {"decimal_comma_refused", "dc.csv", noise_rows(2000, "t;rate", ';', true), "", 1, "--decimal-comma"},
      {"decimal_comma_read", "dc.csv", noise_rows(2000, "t;rate", ';', true), "--decimal-comma", 0, "2000 samples"},
      {"decimal_comma_single_column", "dc.txt", "0,0013568\n0,0014102\n0,0012999\n0,0013\n0,0011\n0,0012\n",
       "--column 2 --rate 100", 1, "dc.txt:1: value '0,0013568'"},
      {"time_in_ms", "t.csv", noise_rows(2000, "t_ms,rate_x_rad_s", ',', false, 1e-3), "", 0, "tau0 = 0.01 s"},
      {"time_in_ns", "t.csv", noise_rows(2000, "timestamp_ns,rate_x_rad_s", ',', false, 1e-9), "", 0,
       "tau0 = 0.01 s"},
      {"two_time_columns", "t.csv", "t_s,time,rate\n0,0,1\n1,1,2\n2,2,1\n3,3,2\n4,4,1\n5,5,3\n", "", 1,
       "ambiguous time column"},
      {"two_rate_columns", "r.csv", "t_s,rate,rate\n0,1,2\n1,2,3\n2,1,1\n3,2,2\n4,1,1\n5,3,3\n", "--column rate", 1,
       "(column 2) and 'rate' (column 3)"},
      {"constant_record", "c.csv", constant, "--rate 100", 1, "a constant rate signal (every sample 0.001)"},
      {"denormal_record", "d.f64", f64(denormals), "--rate 100", 1, "lost in rounding"},
      {"rate_beyond_its_range", "x.f64", f64(noise), "--rate 1e308", 2, "--rate"},
      {"three_samples", "s.txt", "0.1\n0.3\n0.2\n", "--rate 10", 1,
       "oadev needs at least 5 rate samples (this record has 3)"},
      {"gzip", "g.csv", std::string("\x1f\x8b\x08\0\0\0\0\0\0\x03junk", 14), "", 1, "gzip-compressed"},
      {"utf16", "u.csv", std::string("\xFF\xFEt\0_\0s\0,\0r\0\n\0", 14), "", 1, "UTF-16 text"},
      {"dev_zero", "", "", "/dev/zero --rate 1", 1, "binary data"},
      {"directory", "", "", "/tmp --rate 1", 1, "is a directory"},
      {"decimal_comma_on_f64", "x.f64", f64(noise), "--rate 1 --decimal-comma", 2, "--decimal-comma"},
  };
}

class ReaderCli : public gyronoise::test::ScratchDirTest,
                  public ::testing::WithParamInterface<std::tuple<const char*, ReaderCase>> {};

TEST_P(ReaderCli, ExitCodeAndMessage) {
  const auto& [command, c] = GetParam();
  std::string file;
  if (std::strlen(c.file) > 0) {
    file = (dir_ / c.file).string();
    std::ofstream(file, std::ios::binary) << c.bytes;
  }
  std::string cmd = gyronoise::test::shell_quote(GYRONOISE_CLI) + " " + command + " ";
  if (!file.empty()) cmd += gyronoise::test::shell_quote(file) + " ";
  cmd += c.options;
  const CliRun r = gyronoise::test::run_shell(cmd, dir_);
  EXPECT_EQ(r.exit_code, c.exit_code) << r.err;
  if (c.exit_code == 0) {
    if (std::string(command) == "allan") EXPECT_THAT(r.out, HasSubstr(c.expected));
  } else {
    EXPECT_THAT(r.err, HasSubstr(c.expected));
    EXPECT_THAT(r.err, ::testing::Not(HasSubstr("internal error")));
    EXPECT_LT(r.err.size(), 600u);
  }
}

INSTANTIATE_TEST_SUITE_P(Table, ReaderCli,
                         ::testing::Combine(::testing::Values("allan", "fit"), ::testing::ValuesIn(cases())),
                         [](const ::testing::TestParamInfo<std::tuple<const char*, ReaderCase>>& p) {
                           return std::string(std::get<0>(p.param)) + "_" + std::get<1>(p.param).name;
                         });

// A curve file without its deviation or tau column is named as a curve missing it, not
// read as a record.
TEST(ReaderCliCurve, MissingColumnIsNamed) {
  const auto dir = std::filesystem::temp_directory_path() / ("gyronoise_reader_cli_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  for (const auto& [header, missing] : {std::pair{"estimator,unit,tau_s,m,n,ci_low", "deviation"},
                                        std::pair{"estimator,unit,m,n,deviation", "tau_s"}}) {
    const auto file = dir / "curve.csv";
    std::ofstream(file) << header << "\noadev,rad/s,1,1,99,0.5\n";
    const CliRun r = gyronoise::test::run_shell(gyronoise::test::shell_quote(GYRONOISE_CLI) + " fit " +
                                                    gyronoise::test::shell_quote(file.string()),
                                                dir);
    EXPECT_EQ(r.exit_code, 1) << r.err;
    EXPECT_THAT(r.err, HasSubstr(std::string("missing column '") + missing + "'"));
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
