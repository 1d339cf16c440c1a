// `gyronoise davar` end to end, through the built executable (GYRONOISE_CLI): the bad
// inputs (usage exit 2, input exit 1, each naming the option and the value), the CSV and
// JSON columns and units, the --out files, a whole-record window against `gyronoise allan`,
// the pictures with a truth, and determinism across thread counts.
//
// The record: the seed's vibration experiment (scenarios/pid_davar_paper_vibration.yaml)
// shortened to 120 s with its first burst only, at 40-70 s: 12,000 samples at 100 Hz.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli/cli_support.hpp"

namespace {

using gyronoise::test::CliRun;
using gyronoise::test::shell_quote;
using gyronoise::test::slurp;
using ::testing::AllOf;
using ::testing::HasSubstr;
namespace fs = std::filesystem;

constexpr const char* kScenario = R"(name: davar_cli
sample_rate_hz: 100
duration_s: 120
seed: 20230794
flicker: exact
axes:
  - name: x
    noise:
      N: 1.72 deg/sqrt(h)
      B: 18.89 deg/h
      K: 102.28 deg/h/sqrt(h)
timeline:
  - type: burst
    start_s: 40
    duration_s: 30
    frequency_hz: 60
    amplitude: 1.0 deg/s
    ramp_s: 1
    noise:
      N: {factor: 2}
      B: {factor: 2}
      K: {factor: 2}
)";

class DavarCli : public gyronoise::test::ScratchDirTest {
 protected:
  void SetUp() override {
    ScratchDirTest::SetUp();
    std::ofstream(dir_ / "scenario.yaml") << kScenario;
    const CliRun sim = tool("simulate " + path("scenario.yaml") + " --out " + shell_quote(run_dir().string()));
    ASSERT_EQ(sim.exit_code, 0) << sim.err;
  }
  CliRun tool(const std::string& args, const std::string& prefix = "") const {
    return gyronoise::test::run_shell(prefix + shell_quote(GYRONOISE_CLI) + " " + args, dir_);
  }
  CliRun davar(const std::string& args) const { return tool("davar " + record() + " " + args); }
  fs::path run_dir() const { return dir_ / "run"; }
  std::string record() const { return shell_quote((run_dir() / "data.csv").string()); }
  std::string truth() const { return shell_quote((run_dir() / "truth.json").string()); }
  std::string path(const std::string& name) const { return shell_quote((dir_ / name).string()); }
};

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

std::vector<std::string> cells_of(const std::string& line) {
  std::vector<std::string> cells;
  std::istringstream in(line);
  for (std::string cell; std::getline(in, cell, ',');) cells.push_back(cell);
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

std::vector<std::string> listing(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

// -------- bad input

TEST_F(DavarCli, UsageErrorsNameTheOptionAndTheValue) {
  struct Case {
    std::string args, option, value;
  };
  const std::vector<Case> cases{
      {"--window 1000", "--window", "1000"},             // even
      {"--window 3", "--window", "3"},                   // shorter than the estimators take
      {"--window 10.5", "--window", "10.5"},             // not a whole count
      {"--window -3s", "--window", "-3s"},
      {"--step 0", "--step", "0"},
      {"--pid 1,2", "--pid", "1,2"},                     // not three
      {"--pid 1,nan,2", "--pid", "nan"},                 // not finite
      {"--pid 1,inf,2", "--pid", "inf"},
      {"--window-bounds 3001,1001", "--window-bounds", "3001,1001"},  // min > max
      {"--window-bounds 1000,3001", "--window-bounds", "1000"},       // even
      {"--initial-window 2000", "--initial-window", "2000"},
      {"--tracks N,X", "--tracks", "X"},
      {"--tracks N,N", "--tracks", "N"},
      {"--estimator adev", "--estimator", "adev"},
      {"--placement middle", "--placement", "middle"},
  };
  for (const auto& c : cases) {
    const CliRun r = davar(c.args);
    EXPECT_EQ(r.exit_code, 2) << c.args << "\n" << r.err;
    EXPECT_THAT(r.err, AllOf(HasSubstr(c.option), HasSubstr(c.value))) << c.args;
  }
}

TEST_F(DavarCli, OptionsThatConflictAreUsageErrors) {
  for (const std::string args : {"--window 1001 --pid 1,2,3", "--window 1001 --set-point 0.1",
                                 "--window 1001 --window-bounds 1001,3001", "--tracks none --plot-tracks x.png",
                                 "--estimator ohdev --tracks N,B,K", "--plot-surface a.png --plot-heatmap a.png"}) {
    const CliRun r = davar(args);
    EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.err;
    EXPECT_THAT(r.err, HasSubstr("usage error")) << args;
  }
}

TEST_F(DavarCli, InputErrorsNameTheFileTheOptionAndTheValue) {
  // A window longer than the record (12,000 samples), seconds that round below the
  // shortest window, a step below one sample interval.
  for (const auto& [args, option, value] :
       std::vector<std::tuple<std::string, std::string, std::string>>{{"--window 20001", "--window", "20001"},
                                                                      {"--window 300s", "--window", "300s"},
                                                                      {"--window 0.02s", "--window", "0.02s"},
                                                                      {"--window 1001 --step 0.001s", "--step", "0.001s"}}) {
    const CliRun r = davar(args);
    EXPECT_EQ(r.exit_code, 1) << args << "\n" << r.err;
    EXPECT_THAT(r.err, AllOf(HasSubstr("data.csv"), HasSubstr(option), HasSubstr(value))) << args;
  }
}

TEST_F(DavarCli, RefusesATruthOfAnotherRecord) {
  // Another rate: the same samples read at 50 Hz.
  CliRun r = davar("--window 1001 --tracks none --time-column none --rate 50 --truth " + truth());
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_THAT(r.err, AllOf(HasSubstr("truth.json"), HasSubstr("sample_rate_hz"), HasSubstr("100")));
  // Another duration: the first 60 s of the record with the truth of 120 s.
  const std::string text = slurp(run_dir() / "data.csv");
  std::ofstream(dir_ / "short.csv") << text.substr(0, text.find("\n60,") + 1);
  r = tool("davar " + path("short.csv") + " --window 1001 --tracks none --truth " + truth());
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_THAT(r.err, AllOf(HasSubstr("truth.json"), HasSubstr("duration_s"), HasSubstr("120")));
}

// -------- outputs

TEST_F(DavarCli, SurfaceCsvHasTheColumnsWithTheUnit) {
  const CliRun r = davar("--window 1001 --step 100 --tracks none --output csv --output-units deg/h");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto lines = lines_of(r.out);
  ASSERT_GT(lines.size(), 2u);
  EXPECT_EQ(lines[0], "t_s,window_samples,tau_s,m,n,deviation [deg/h],ci_low [deg/h],ci_high [deg/h],edf,alpha");
  // Windows of 1001 samples every 100 samples, inside the 12,000-sample record: centres
  // 500, 600, ..., 11400 (the last whose window ends by sample 11999): 110 windows, each with
  // the octave taus up to floor(1001 / 3) = 333 samples: m = 1 .. 256, 9 taus.
  EXPECT_EQ(lines.size(), 1u + 110u * 9u);
  const auto first = cells_of(lines[1]);
  ASSERT_EQ(first.size(), 10u);
  EXPECT_EQ(first[0], "5");
  EXPECT_EQ(first[1], "1001");
  EXPECT_EQ(first[3], "1");
  EXPECT_EQ(first[4], "1000");  // n = L - 2m + 1 overlapping terms
  const auto last = cells_of(lines.back());
  EXPECT_EQ(last[0], "114");
  EXPECT_EQ(last[3], "256");
}

TEST_F(DavarCli, JsonHoldsEveryPartInColumns) {
  const CliRun r = davar("--window 10s --step 1s --output json --output-units deg/h");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("deviation_unit"), "deg/h");
  EXPECT_EQ(j.at("estimator"), "oadev");
  EXPECT_EQ(j.at("window").at("step_samples"), 100);
  EXPECT_THAT(j.at("window").at("rule").get<std::string>(), HasSubstr("1001 samples"));  // 10 s -> 1001
  const std::size_t windows = j.at("windows").at("t_s").size();
  EXPECT_EQ(windows, 110u);
  EXPECT_EQ(j.at("windows").at("index").size(), windows);
  const std::size_t points = j.at("surface").at("deviation").size();
  EXPECT_EQ(points, windows * 9);
  for (const char* column : {"t_s", "window_samples", "tau_s", "m", "n", "ci_low", "ci_high", "edf", "alpha"})
    EXPECT_EQ(j.at("surface").at(column).size(), points) << column;
  const auto& tracks = j.at("tracks");
  for (const char* term : {"N", "B", "K"}) {
    const auto& t = tracks.at("terms").at(term);
    EXPECT_EQ(t.at("value").size(), windows) << term;
    EXPECT_EQ(t.at("resolved").size(), windows) << term;
  }
  EXPECT_EQ(tracks.at("terms").at("N").at("unit"), "deg/sqrt(h)");
  EXPECT_EQ(tracks.at("terms").at("K").at("unit"), "deg/h/sqrt(h)");
}

TEST_F(DavarCli, TableSummarisesWindowsTausAndTracks) {
  const CliRun r = davar("--window 1001 --step 100");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, AllOf(HasSubstr("110 analysis times every 100 samples"), HasSubstr("t = 5 .. 114 s"),
                           HasSubstr("deviation over the windows, per tau"), HasSubstr("deg/sqrt(h)"),
                           HasSubstr("of 110 windows")));
}

TEST_F(DavarCli, OutDirectoryFilesAreCompleteAndReplaceOldOnes) {
  const fs::path out = dir_ / "out";
  fs::create_directories(out);
  std::ofstream(out / "surface.csv") << "old\n";
  std::ofstream(out / "notes.txt") << "kept\n";
  const CliRun r = davar("--window 1001 --step 100 --out " + shell_quote(out.string()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // Nothing else in the directory: no temporary left.
  EXPECT_EQ(listing(out), (std::vector<std::string>{"davar.json", "notes.txt", "surface.csv", "tracks.csv", "windows.csv"}));
  EXPECT_EQ(slurp(out / "notes.txt"), "kept\n");
  EXPECT_EQ(lines_of(slurp(out / "surface.csv")).size(), 1u + 110u * 9u);
  const auto windows = lines_of(slurp(out / "windows.csv"));
  ASSERT_EQ(windows.size(), 111u);
  EXPECT_EQ(windows[0], "t_s,window_samples,index,window_centre_s");
  const auto tracks = lines_of(slurp(out / "tracks.csv"));
  ASSERT_EQ(tracks.size(), 111u);
  EXPECT_EQ(tracks[0],
            "t_s,window_s,N [deg/sqrt(h)],N_ci_low [deg/sqrt(h)],N_ci_high [deg/sqrt(h)],N_resolved,"
            "B [deg/h],B_ci_low [deg/h],B_ci_high [deg/h],B_resolved,"
            "K [deg/h/sqrt(h)],K_ci_low [deg/h/sqrt(h)],K_ci_high [deg/h/sqrt(h)],K_resolved,fit_ok,chi2_per_dof");
  for (std::size_t i = 1; i < tracks.size(); ++i) {
    EXPECT_EQ(cells_of(tracks[i]).size(), 16u) << tracks[i];
    EXPECT_EQ(tracks[i].find("nan"), std::string::npos) << tracks[i];
  }
  const auto j = nlohmann::json::parse(slurp(out / "davar.json"));
  EXPECT_EQ(j.at("windows").at("t_s").size(), 110u);
  // A run that fails after the checks (a truth of another rate) leaves the files as they are.
  const std::string before = slurp(out / "surface.csv");
  const CliRun bad = davar("--window 1001 --step 50 --time-column none --rate 50 --truth " + truth() + " --out " +
                           shell_quote(out.string()));
  EXPECT_EQ(bad.exit_code, 1) << bad.err;
  EXPECT_EQ(slurp(out / "surface.csv"), before);
}

TEST_F(DavarCli, WholeRecordWindowEqualsAllanOadev) {
  // 2001 samples: one window of L = 2001 sample intervals covers the whole record.
  const std::string text = slurp(run_dir() / "data.csv");
  std::size_t end = 0;
  for (int line = 0; line < 2002; ++line) end = text.find('\n', end) + 1;
  std::ofstream(dir_ / "whole.csv") << text.substr(0, end);
  const CliRun d = tool("davar " + path("whole.csv") + " --window 2001 --tracks none --output json");
  const CliRun a = tool("allan " + path("whole.csv") + " --estimator oadev --output json");
  ASSERT_EQ(d.exit_code, 0) << d.err;
  ASSERT_EQ(a.exit_code, 0) << a.err;
  const auto dj = nlohmann::json::parse(d.out);
  const auto& s = dj.at("surface");
  const auto aj = nlohmann::json::parse(a.out);  // held: a reference into a temporary dangles
  const auto& points = aj.at("estimators").at("oadev").at("points");
  ASSERT_EQ(dj.at("windows").at("t_s").size(), 1u);
  // davar's octave grid stops at floor(L / 3) = 667 samples (m <= 512); allan's at
  // Stable32's floor((N - 2) / 5) = 399 (m <= 256): the common taus are allan's.
  ASSERT_GE(s.at("m").size(), points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const auto& p = points[i];
    EXPECT_EQ(s["m"][i].get<long>(), p["m"].get<long>());
    EXPECT_EQ(s["n"][i].get<long>(), p["n"].get<long>());
    EXPECT_EQ(s["alpha"][i].get<int>(), p["alpha"].get<int>()) << "m=" << p["m"];
    // The engine equals allan() to 1e-12 relative (docs/davar.md); the text round-trips.
    for (const char* key : {"deviation", "ci_low", "ci_high", "edf"})
      EXPECT_NEAR(s[key][i].get<double>() / p[key].get<double>(), 1.0, 1e-12) << key << " m=" << p["m"];
  }
}

TEST_F(DavarCli, DrawsEveryPictureWithTheTruth) {
  const fs::path pics = dir_ / "pics";
  const CliRun r = davar("--truth " + truth() + " --plots " + shell_quote(pics.string()) + " --plot-window " +
                         path("window.svg"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(listing(pics), (std::vector<std::string>{"davar-heatmap.png", "davar-surface.png", "davar-tracks.png"}));
  for (const auto& name : listing(pics)) {
    const std::string png = slurp(pics / name);
    EXPECT_GT(png.size(), 5000u) << name;
    EXPECT_EQ(png.substr(1, 3), "PNG") << name;
  }
  EXPECT_THAT(slurp(dir_ / "window.svg"), HasSubstr("<svg"));
}

TEST_F(DavarCli, SameResultForOneAndTwoThreads) {
  const CliRun one = davar("--window 1001 --step 50 --out " + path("one") + " --threads 1");
  const CliRun two = davar("--window 1001 --step 50 --out " + path("two") + " --threads 2");
  ASSERT_EQ(one.exit_code, 0) << one.err;
  ASSERT_EQ(two.exit_code, 0) << two.err;
  EXPECT_EQ(one.out, two.out);
  for (const char* file : {"surface.csv", "windows.csv", "tracks.csv", "davar.json"})
    EXPECT_EQ(slurp(dir_ / "one" / file), slurp(dir_ / "two" / file)) << file;
  // The adaptive window too.
  const CliRun a1 = davar("--output json --threads 1");
  const CliRun a2 = davar("--output json --threads 2");
  ASSERT_EQ(a1.exit_code, 0) << a1.err;
  EXPECT_EQ(a1.out, a2.out);
}

TEST_F(DavarCli, AdaptiveWindowsStayOddWithinTheirBounds) {
  const CliRun r = davar("--window-bounds 5s,20s --initial-window 20s --tracks none --output json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  long shortest = 1 << 30, longest = 0;
  for (const auto& w : j.at("windows").at("window_samples")) {
    const long L = w.get<long>();
    EXPECT_EQ(L % 2, 1);
    shortest = std::min(shortest, L);
    longest = std::max(longest, L);
  }
  EXPECT_GE(shortest, 501);  // 5 s -> 501 samples
  EXPECT_LE(longest, 2001);  // 20 s -> 2001 samples
  EXPECT_LT(shortest, longest);  // the burst at 40-70 s shortens it
}

TEST_F(DavarCli, FixedWindowIndexEqualsADirectKurtosis) {
  // The index column of fixed windows (read from the PID's running sums with zero gains)
  // against the kurtosis m4 / m2^2 of each window's samples computed here in two passes.
  const CliRun r = davar("--window 1001 --step 1000 --index kurtosis --tracks none --out " + path("k"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::vector<double> samples;
  const auto record = lines_of(slurp(run_dir() / "data.csv"));
  for (std::size_t i = 1; i < record.size(); ++i) samples.push_back(std::stod(cells_of(record[i])[1]));
  const auto windows = lines_of(slurp(dir_ / "k" / "windows.csv"));
  ASSERT_EQ(windows.size(), 1u + 11u);  // centres 500, 1500, ..., 10500
  for (std::size_t k = 1; k < windows.size(); ++k) {
    const auto cells = cells_of(windows[k]);
    const long centre = std::lround(std::stod(cells[0]) / 0.01);
    const long first = centre - 500;
    double mean = 0, m2 = 0, m4 = 0;
    for (long i = first; i <= centre + 500; ++i) mean += samples[static_cast<std::size_t>(i)] / 1001.0;
    for (long i = first; i <= centre + 500; ++i) {
      const double d = samples[static_cast<std::size_t>(i)] - mean;
      m2 += d * d / 1001.0;
      m4 += d * d * d * d / 1001.0;
    }
    // Two summation orders of 1001 terms: agreement to ~1e-13 relative; 1e-10 is loose.
    EXPECT_NEAR(std::stod(cells[2]) / (m4 / (m2 * m2)), 1.0, 1e-10) << windows[k];
  }
}

TEST_F(DavarCli, HelpStatesUnitsAndWhereTheDefaultsComeFrom) {
  const CliRun r = tool("davar --help");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, AllOf(HasSubstr("docs/pid-davar.md"), HasSubstr("nearest odd"), HasSubstr("--window-bounds"),
                           HasSubstr("deg/h"), HasSubstr("Default N,B,K")));
}

}  // namespace
