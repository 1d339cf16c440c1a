// `gyronoise allan` end to end, through the built executable (GYRONOISE_CLI): exit
// codes, a known answer (Stable32's PHASE.DAT table), output units, error messages,
// atomic outputs, standard input, plots and --help.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli/cli_support.hpp"

namespace {

using gyronoise::test::CliRun;
using gyronoise::test::slurp;
using gyronoise::test::shell_quote;

namespace fs = std::filesystem;
using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::Not;




class AllanCli : public gyronoise::test::ScratchDirTest {
 protected:
  // Runs `gyronoise allan <args>` through the shell; `prefix` may set variables or a pipe.
  CliRun run(const std::string& args, const std::string& prefix = "") const {
    return gyronoise::test::run_shell(prefix + shell_quote(GYRONOISE_CLI) + " allan " + args, dir_);
  }

};

std::string ref(const std::string& name) {
  return shell_quote(std::string(GYRONOISE_TEST_DATA_DIR) + "/reference/" + name);
}
std::string rec(const std::string& name) {
  return shell_quote(std::string(GYRONOISE_TEST_DATA_DIR) + "/records/" + name);
}

const std::string kPhaseDat = ref("stable32-phasedat/PHASE.DAT") + " --input-kind angle --units 1 --rate 1";

// Stable32's octave table: rows "AF Tau # Alpha Min Sigma Max" after '#' comments.
struct Stable32Row {
  long m;
  long n;
  int alpha;
  double low, sigma, high;
};
std::vector<Stable32Row> stable32_table(const std::string& file) {
  std::ifstream in(std::string(GYRONOISE_TEST_DATA_DIR) + "/reference/" + file);
  std::vector<Stable32Row> rows;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream s(line);
    Stable32Row r{};
    double tau = 0;
    s >> r.m >> tau >> r.n >> r.alpha >> r.low >> r.sigma >> r.high;
    rows.push_back(r);
  }
  return rows;
}

// Every file in a directory, to check that nothing (no temporary) was left behind.
std::vector<std::string> listing(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  return names;
}

TEST_F(AllanCli, PhaseDatOadevMatchesStable32) {
  const CliRun r = run(kPhaseDat + " --estimator oadev --output json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const auto& oadev = j.at("estimators").at("oadev");
  EXPECT_EQ(oadev.at("unit"), "1");
  const auto& points = oadev.at("points");
  const auto& first = points.at(0);
  EXPECT_EQ(first.at("m"), 1);
  EXPECT_EQ(first.at("tau_s"), 1.0);
  // Stable32 prints five significant digits: 2.9223e-01 is exact to 5e-6 absolute.
  EXPECT_NEAR(first.at("deviation").get<double>(), 2.9223e-01, 1e-4);
  // The whole octave table: deviation to 1e-4 relative (five printed digits), the term
  // count exactly, as the reference README prescribes.
  const auto table = stable32_table("stable32-phasedat/phase_dat_oadev_octave.txt");
  ASSERT_EQ(points.size(), table.size());
  for (std::size_t i = 0; i < table.size(); ++i) {
    EXPECT_EQ(points[i].at("m").get<long>(), table[i].m);
    EXPECT_EQ(points[i].at("n").get<long>(), table[i].n);
    EXPECT_NEAR(points[i].at("deviation").get<double>() / table[i].sigma, 1.0, 1e-4) << "m=" << table[i].m;
  }
}

TEST_F(AllanCli, PinkFrequencyAsRateMatchesStable32) {
  // The same reader path a gyro rate record takes: a single-column frequency file with
  // '#' comments, read as rate data. Deviation to 1e-4 relative (five printed digits),
  // term count and identified alpha exactly.
  const CliRun r = run(ref("stable32-pink-frequency/pink_frequency.txt") +
                       " --input-kind rate --units 1 --rate 1 --output json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("samples"), 10000);
  const auto& points = j.at("estimators").at("oadev").at("points");
  const auto table = stable32_table("stable32-pink-frequency/s32_oadev_octave.txt");
  ASSERT_EQ(points.size(), table.size());
  for (std::size_t i = 0; i < table.size(); ++i) {
    EXPECT_EQ(points[i].at("m").get<long>(), table[i].m);
    EXPECT_EQ(points[i].at("n").get<long>(), table[i].n);
    EXPECT_EQ(points[i].at("alpha").get<int>(), table[i].alpha) << "m=" << table[i].m;
    EXPECT_NEAR(points[i].at("deviation").get<double>() / table[i].sigma, 1.0, 1e-4) << "m=" << table[i].m;
  }
}

TEST_F(AllanCli, SeveralEstimatorsEachWithItsUnit) {
  const CliRun r = run(kPhaseDat + " --estimator oadev,mdev,tdev --output json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j.at("estimators").size(), 3u);
  EXPECT_EQ(j["estimators"]["mdev"]["unit"], "1");
  EXPECT_EQ(j["estimators"]["tdev"]["unit"], "s");  // phase of fractional frequency
  for (const auto& [name, entry] : j["estimators"].items())
    for (const auto& p : entry["points"]) {
      EXPECT_TRUE(std::isfinite(p["deviation"].get<double>())) << name;
      EXPECT_LE(p["ci_low"].get<double>(), p["deviation"].get<double>()) << name;
      EXPECT_GE(p["ci_high"].get<double>(), p["deviation"].get<double>()) << name;
      EXPECT_GT(p["edf"].get<double>(), 0.0) << name;
    }
}

TEST_F(AllanCli, SimulatorCsvWithNoFlagsAndOutputUnits) {
  const CliRun plain = run(rec("sim_single_axis.csv") + " --estimator oadev,tdev --output json");
  ASSERT_EQ(plain.exit_code, 0) << plain.err;
  const CliRun deg_h = run(rec("sim_single_axis.csv") +
                        " --estimator oadev,tdev --output json --output-units deg/h");
  ASSERT_EQ(deg_h.exit_code, 0) << deg_h.err;
  const auto a = nlohmann::json::parse(plain.out);
  const auto b = nlohmann::json::parse(deg_h.out);
  EXPECT_EQ(a["input_unit"], "rad/s");
  EXPECT_EQ(a["sample_interval_s"].get<double>(), 0.01);
  EXPECT_EQ(a["estimators"]["oadev"]["unit"], "rad/s");
  EXPECT_EQ(a["estimators"]["tdev"]["unit"], "rad");
  EXPECT_EQ(b["estimators"]["oadev"]["unit"], "deg/h");
  EXPECT_EQ(b["estimators"]["tdev"]["unit"], "deg");
  const double rad_s_to_deg_h = 180.0 / std::numbers::pi * 3600.0;
  const double rad_to_deg = 180.0 / std::numbers::pi;
  const auto& pa = a["estimators"]["oadev"]["points"];
  const auto& pb = b["estimators"]["oadev"]["points"];
  ASSERT_EQ(pa.size(), pb.size());
  ASSERT_GE(pa.size(), 2u);
  for (std::size_t i = 0; i < pa.size(); ++i)
    for (const char* key : {"deviation", "ci_low", "ci_high"})
      EXPECT_NEAR(pb[i][key].get<double>() / pa[i][key].get<double>(), rad_s_to_deg_h, 1e-12 * rad_s_to_deg_h);
  EXPECT_NEAR(b["estimators"]["tdev"]["points"][0]["deviation"].get<double>() /
                  a["estimators"]["tdev"]["points"][0]["deviation"].get<double>(),
              rad_to_deg, 1e-12 * rad_to_deg);
  // An angle unit is never an output unit (a rate unit is): usage, named.
  const CliRun bad = run(rec("sim_single_axis.csv") + " --output-units deg");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_THAT(bad.err, AllOf(HasSubstr("--output-units"), HasSubstr("'deg'")));
}

TEST_F(AllanCli, StandardInputGivesTheSameResult) {
  const CliRun file = run(rec("sim_three_axis.csv") + " --column rate_z_deg_s --output csv");
  const CliRun pipe = run("- --column rate_z_deg_s --output csv", "cat " + rec("sim_three_axis.csv") + " | ");
  ASSERT_EQ(file.exit_code, 0) << file.err;
  ASSERT_EQ(pipe.exit_code, 0) << pipe.err;
  EXPECT_EQ(file.out, pipe.out);
  EXPECT_THAT(file.out, HasSubstr("oadev,deg/s,"));
}

TEST_F(AllanCli, F64FileAndStandardInput) {
  // 4096 samples of a deterministic sequence, written as raw little-endian float64.
  std::vector<double> v(4096);
  for (std::size_t k = 0; k < v.size(); ++k)
    v[k] = 1e-3 * std::sin(0.37 * static_cast<double>(k)) + 1e-4 * std::cos(2.9 * static_cast<double>(k * k % 977));
  const fs::path f64 = dir_ / "rate.f64";
  std::ofstream(f64, std::ios::binary)
      .write(reinterpret_cast<const char*>(v.data()), static_cast<std::streamsize>(v.size() * sizeof(double)));
  const CliRun file = run(shell_quote(f64.string()) + " --rate 200 --units deg/s --output json");
  ASSERT_EQ(file.exit_code, 0) << file.err;
  const CliRun pipe = run("- --format f64 --rate 200 --units deg/s --output json",
                          "cat " + shell_quote(f64.string()) + " | ");
  ASSERT_EQ(pipe.exit_code, 0) << pipe.err;
  auto a = nlohmann::json::parse(file.out);
  auto b = nlohmann::json::parse(pipe.out);
  EXPECT_EQ(a["sample_interval_s"].get<double>(), 1.0 / 200.0);
  EXPECT_EQ(a["estimators"]["oadev"]["unit"], "deg/s");
  EXPECT_EQ(b["source"], "-");
  a.erase("source");
  b.erase("source");
  EXPECT_EQ(a, b);
  // Without --rate the sample rate is unknown: bad input, named.
  const CliRun no_rate = run(shell_quote(f64.string()));
  EXPECT_EQ(no_rate.exit_code, 1);
  EXPECT_THAT(no_rate.err, AllOf(HasSubstr("rate.f64"), HasSubstr("--rate")));
}

TEST_F(AllanCli, TableNamesTheUnit) {
  const CliRun r = run(rec("sim_single_axis.csv") + " --output-units deg/s");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, AllOf(HasSubstr("deviation [deg/s]"), HasSubstr("tau [s]"),
                           HasSubstr("sim_single_axis.csv")));
}

TEST_F(AllanCli, ExitCodes) {
  EXPECT_EQ(run(kPhaseDat).exit_code, 0);
  // 1: bad input.
  EXPECT_EQ(run(rec("bad_nan.csv")).exit_code, 1);
  EXPECT_EQ(run(rec("bad_empty.csv")).exit_code, 1);
  EXPECT_EQ(run(rec("sim_single_axis.csv") + " --column nope").exit_code, 1);
  EXPECT_EQ(run(rec("no_such_file.csv")).exit_code, 1);
  // 2: bad usage (an unknown unit name on the command line too; in a header it is input).
  EXPECT_EQ(run(rec("sim_single_axis.csv") + " --units parsec").exit_code, 2);
  EXPECT_EQ(run("").exit_code, 2);  // no FILE
  EXPECT_EQ(run(kPhaseDat + " --output xml").exit_code, 2);
  EXPECT_EQ(run(kPhaseDat + " --estimator adev,foo").exit_code, 2);
  EXPECT_EQ(run(kPhaseDat + " --taus sometimes").exit_code, 2);
  EXPECT_EQ(run(kPhaseDat + " --confidence 1.5").exit_code, 2);
  EXPECT_EQ(run(kPhaseDat + " --noise-id 7").exit_code, 2);
  EXPECT_EQ(run(kPhaseDat + " --plot out.jpg").exit_code, 2);
  EXPECT_EQ(run(kPhaseDat + " --no-such-option").exit_code, 2);
  EXPECT_EQ(run(kPhaseDat + " --rate -3").exit_code, 2);
}

TEST_F(AllanCli, ErrorNamesFileLineAndValue) {
  const CliRun r = run(rec("bad_non_numeric.csv"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.err, AllOf(HasSubstr("bad_non_numeric.csv:5"), HasSubstr("'12.5abc'")));
  EXPECT_TRUE(r.out.empty());
  const CliRun t = run(rec("bad_non_uniform.csv"));
  EXPECT_EQ(t.exit_code, 1);
  EXPECT_THAT(t.err, AllOf(HasSubstr("bad_non_uniform.csv:9"), HasSubstr("step 0.02 s")));
}

TEST_F(AllanCli, TooFewSamplesForTheTausAskedFor) {
  // oadev on 1001 points: m = 500 leaves one term, 600 none.
  EXPECT_EQ(run(kPhaseDat + " --taus 1,10,500").exit_code, 0);
  const CliRun r = run(kPhaseDat + " --taus 1,10,600");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.err, AllOf(HasSubstr("PHASE.DAT"), HasSubstr("too few samples"),
                           HasSubstr("the largest tau oadev computes on this record is 500 s")));
}

// NBS14's 10-point phase set (NIST SP 1065 section 12; tests/data/reference/nbs14/):
// tau = 2 s, listed, is computed for every estimator although Stable32's stop ends adev
// and hdev at tau = 1 s on 10 points; the published deviations to 1e-6 relative.
TEST_F(AllanCli, ListedTauBeyondStable32sStopMatchesNbs14) {
  const std::string nbs14 = ref("nbs14/nbs14_10_phase.txt") + " --input-kind angle --units 1 --rate 1";
  // Published rows "estimator tau1 tau2" (tests/data/reference/nbs14/nbs14_10_deviations.txt).
  std::vector<std::pair<std::string, double>> published;
  std::ifstream table(std::string(GYRONOISE_TEST_DATA_DIR) + "/reference/nbs14/nbs14_10_deviations.txt");
  for (std::string line; std::getline(table, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream row(line);
    std::string estimator;
    double at_one = 0, at_two = 0;
    row >> estimator >> at_one >> at_two;
    published.emplace_back(estimator, at_two);
  }
  ASSERT_EQ(published.size(), 7u);
  for (const auto& [estimator, at_two] : published) {
    const CliRun r = run(nbs14 + " --taus 1,2 --estimator " + estimator + " --output json");
    ASSERT_EQ(r.exit_code, 0) << estimator << ": " << r.err;
    const auto points = nlohmann::json::parse(r.out).at("estimators").at(estimator).at("points");
    ASSERT_EQ(points.size(), 2u) << estimator;
    EXPECT_NEAR(points[1].at("deviation").get<double>(), at_two, 1e-6 * at_two) << estimator;
    EXPECT_GT(points[1].at("ci_high").get<double>(), at_two) << estimator;
    EXPECT_LT(points[1].at("ci_low").get<double>(), at_two) << estimator;
  }
  // The default octave grid keeps Stable32's stop: adev gives tau = 1 s only.
  const CliRun octave = run(nbs14 + " --estimator adev --output json");
  ASSERT_EQ(octave.exit_code, 0) << octave.err;
  EXPECT_EQ(nlohmann::json::parse(octave.out).at("estimators").at("adev").at("points").size(), 1u);
  // Past the last term: exit 1, naming the file, the tau and the largest tau possible.
  const CliRun beyond = run(nbs14 + " --taus 1,4 --estimator adev");
  EXPECT_EQ(beyond.exit_code, 1);
  EXPECT_THAT(beyond.err, AllOf(HasSubstr("nbs14_10_phase.txt"), HasSubstr("tau = 4 s"),
                                HasSubstr("the largest tau adev computes on this record is 3 s")));
  EXPECT_TRUE(beyond.out.empty());
}

// --noise-id stable32 identifies each tau alone, as Stable32 does: on PHASE.DAT's
// all-tau TOTDEV run it reads flicker PM (alpha 1) at m = 485..499 as Stable32's table
// does, where the default, with fewer than 128 averages there, keeps the shorter taus' 0.
TEST_F(AllanCli, NoiseIdStable32KeepsStable32sPerTauReading) {
  const std::string args = kPhaseDat + " --estimator totdev --taus all --output json";
  const CliRun s = run(args + " --noise-id stable32 --edf-model stable32");
  ASSERT_EQ(s.exit_code, 0) << s.err;
  const CliRun d = run(args);
  ASSERT_EQ(d.exit_code, 0) << d.err;
  const auto stable32 = nlohmann::json::parse(s.out).at("estimators").at("totdev").at("points");
  const auto carried = nlohmann::json::parse(d.out).at("estimators").at("totdev").at("points");
  ASSERT_EQ(stable32.size(), carried.size());
  int checked = 0;
  for (std::size_t i = 0; i < stable32.size(); ++i) {
    const long m = stable32[i].at("m").get<long>();
    if (m < 478 || m > 499) continue;
    EXPECT_EQ(stable32[i].at("alpha").get<int>(), 1) << "m = " << m;
    EXPECT_EQ(carried[i].at("alpha").get<int>(), 0) << "m = " << m;
    ++checked;
  }
  EXPECT_EQ(checked, 4);
  EXPECT_EQ(run(kPhaseDat + " --noise-id stable31").exit_code, 2);
}

TEST_F(AllanCli, NoPartialOutputAfterAnError) {
  const fs::path out = dir_ / "result.json";
  const fs::path png = dir_ / "plot.png";
  // Bad input: nothing written.
  CliRun r = run(rec("bad_nan.csv") + " --output json -o " + shell_quote(out.string()) + " --plot " +
              shell_quote(png.string()));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_TRUE(listing(dir_).empty()) << ::testing::PrintToString(listing(dir_));
  // Good input but gnuplot missing: neither the result nor the plot appears, and an
  // existing result file is left untouched.
  std::ofstream(out) << "previous";
  r = run(kPhaseDat + " --output json -o " + shell_quote(out.string()) + " --plot " +
              shell_quote(png.string()),
          "GYRONOISE_GNUPLOT=/nonexistent/gnuplot ");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.err, AllOf(HasSubstr("plot.png"), HasSubstr("gnuplot not found")));
  EXPECT_EQ(slurp(out), "previous");
  EXPECT_EQ(listing(dir_), std::vector<std::string>{"result.json"});
  // A gnuplot that fails (exit status 1), or exits 0 without drawing: the same.
  r = run(kPhaseDat + " -o " + shell_quote(out.string()) + " --plot " + shell_quote(png.string()),
          "GYRONOISE_GNUPLOT=false ");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.err, AllOf(HasSubstr("plot.png"), HasSubstr("gnuplot failed (exit status 1)")));
  r = run(kPhaseDat + " -o " + shell_quote(out.string()) + " --plot " + shell_quote(png.string()),
          "GYRONOISE_GNUPLOT=cat ");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.err, AllOf(HasSubstr("plot.png"), HasSubstr("gnuplot drew nothing")));
  EXPECT_EQ(slurp(out), "previous");
  EXPECT_EQ(listing(dir_), std::vector<std::string>{"result.json"});
  // Success: the file holds the result and nothing goes to standard output.
  r = run(kPhaseDat + " --output json -o " + shell_quote(out.string()));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(r.out.empty());
  EXPECT_TRUE(nlohmann::json::accept(slurp(out)));
  EXPECT_EQ(listing(dir_), std::vector<std::string>{"result.json"});
}

TEST_F(AllanCli, PlotPngAndSvg) {
  const fs::path png = dir_ / "allan.png";
  const fs::path svg = dir_ / "allan.svg";
  CliRun r = run(kPhaseDat + " --estimator adev,oadev,mdev,tdev --plot " + shell_quote(png.string()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string bytes = slurp(png);
  ASSERT_GT(bytes.size(), 1000u);
  EXPECT_EQ(bytes.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  r = run(rec("sim_single_axis.csv") + " --plot " + shell_quote(svg.string()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string text = slurp(svg);
  // A rad/s record is drawn in deg/h, the unit of the fit picture (plots::default_deviation_unit).
  EXPECT_THAT(text, AllOf(HasSubstr("<svg"), HasSubstr("OADEV [deg/h]"), HasSubstr("deviation [deg/h]")));
  EXPECT_EQ(listing(dir_).size(), 2u);
}

TEST_F(AllanCli, HelpListsEveryOptionWithDefaults) {
  const CliRun help = run("--help");
  ASSERT_EQ(help.exit_code, 0) << help.err;
  for (const char* option :
       {"FILE", "--format", "--rate", "--column", "--time-column", "--time-tolerance", "--input-kind",
        "--units", "--output-units", "--estimator", "--taus", "--confidence", "--noise-id",
        "--output", "--out", "--plot"})
    EXPECT_THAT(help.out, HasSubstr(option)) << option;
  for (const char* text : {"Hz", "=oadev", "=octave", "=0.683", "=auto", "=table", "=rate",
                           "rad/s", "deg/h", "adev, oadev, mdev, tdev, hdev, ohdev, totdev"})
    EXPECT_THAT(help.out, HasSubstr(text)) << text;
}

}  // namespace
