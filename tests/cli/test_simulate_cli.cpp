// End-to-end tests of `gyronoise simulate`: files, exact header, determinism, exit
// codes, and no partial output after a failure.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "gyronoise/io/record_reader.hpp"
#include "gyronoise/io/truth_json.hpp"

#include "cli/cli_support.hpp"
#include "file_support.hpp"

namespace {

using gyronoise::test::entries;

using gyronoise::test::CliRun;
using gyronoise::test::slurp;
using gyronoise::test::shell_quote;

namespace fs = std::filesystem;

const fs::path kScenarios = fs::path(GYRONOISE_SOURCE_DIR) / "scenarios";
const fs::path kBad = fs::path(GYRONOISE_TEST_DATA_DIR) / "scenarios";




class SimulateCli : public gyronoise::test::ScratchDirTest {
 protected:
  /// Runs the gyronoise executable with `args` (already shell-quoted where needed).
  CliRun run(const std::string& args) const {
    return gyronoise::test::run_shell(shell_quote(GYRONOISE_CLI) + " " + args, dir_);
  }

  std::string scenario(const char* name) const { return shell_quote((kScenarios / name).string()); }
  std::string out_dir(const char* name) const { return shell_quote((dir_ / name).string()); }
};

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

TEST_F(SimulateCli, PaperStaticTenSecondsWritesDataAndTruth) {
  const CliRun r = run("simulate " + scenario("pid_davar_paper_static.yaml") + " --duration 10 --out " +
                    out_dir("a"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(entries(dir_ / "a"), (std::vector<std::string>{"data.csv", "truth.json"}));
  const auto lines = lines_of(slurp(dir_ / "a" / "data.csv"));
  ASSERT_EQ(lines.size(), 1001u);  // header + 10 s * 100 Hz
  EXPECT_EQ(lines[0], "t_s,rate_x_rad_s");
  EXPECT_EQ(lines[1].rfind("0,", 0), 0u) << lines[1];

  const auto truth = gyronoise::io::read_truth_json(dir_ / "a" / "truth.json");
  EXPECT_EQ(truth.truth.scenario_name, "pid_davar_paper_static");
  EXPECT_EQ(truth.truth.duration_s, 10.0);
  EXPECT_EQ(truth.truth.sample_rate_hz, 100.0);
  EXPECT_EQ(truth.truth.seed, 20230792u);
  ASSERT_TRUE(truth.record.has_value());
  EXPECT_EQ(truth.record->files.at(0).column, "rate_x_rad_s");

  // The record reader takes the file as it is (time column, unit from the header).
  const auto record = gyronoise::io::read_record((dir_ / "a" / "data.csv").string(), {});
  EXPECT_EQ(record.series.values.size(), 1000u);
  EXPECT_EQ(record.series.unit.symbol, "rad/s");
  EXPECT_NEAR(record.series.sample_rate_hz(), 100.0, 1e-9);
}

TEST_F(SimulateCli, TwoRunsAreByteIdenticalAndTheSeedMatters) {
  const std::string base = "simulate " + scenario("pid_davar_paper_static.yaml") + " --duration 10 --out ";
  ASSERT_EQ(run(base + out_dir("a")).exit_code, 0);
  ASSERT_EQ(run(base + out_dir("b") + " --threads 2").exit_code, 0);
  EXPECT_EQ(slurp(dir_ / "a" / "data.csv"), slurp(dir_ / "b" / "data.csv"));
  EXPECT_EQ(slurp(dir_ / "a" / "truth.json"), slurp(dir_ / "b" / "truth.json"));
  ASSERT_EQ(run(base + out_dir("c") + " --seed 7").exit_code, 0);
  EXPECT_NE(slurp(dir_ / "a" / "data.csv"), slurp(dir_ / "c" / "data.csv"));
  EXPECT_EQ(gyronoise::io::read_truth_json(dir_ / "c" / "truth.json").truth.seed, 7u);
}

TEST_F(SimulateCli, UnitsChangeTheValuesAndTheHeader) {
  const std::string base = "simulate " + scenario("pid_davar_paper_static.yaml") + " --duration 2 --out ";
  ASSERT_EQ(run(base + out_dir("rad")).exit_code, 0);
  const CliRun r = run(base + out_dir("deg") + " --units deg/s");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto rad = lines_of(slurp(dir_ / "rad" / "data.csv"));
  const auto deg = lines_of(slurp(dir_ / "deg" / "data.csv"));
  EXPECT_EQ(deg[0], "t_s,rate_x_deg_s");
  ASSERT_EQ(rad.size(), deg.size());
  const double v_rad = std::strtod(rad[5].substr(rad[5].find(',') + 1).c_str(), nullptr);
  const double v_deg = std::strtod(deg[5].substr(deg[5].find(',') + 1).c_str(), nullptr);
  EXPECT_NEAR(v_deg, v_rad * 180.0 / 3.14159265358979323846, 1e-12 * std::abs(v_deg));
}

TEST_F(SimulateCli, F64WritesOneColumnPerAxisFile) {
  const CliRun r = run("simulate " + scenario("pid_davar_paper_static.yaml") + " --duration 3 --format f64 --out " +
                    out_dir("f"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(entries(dir_ / "f"), (std::vector<std::string>{"data.f64", "truth.json"}));
  EXPECT_EQ(fs::file_size(dir_ / "f" / "data.f64"), 300u * 8u);

  // Several axes: one file each. A small three-axis scenario written here.
  const fs::path yaml = dir_ / "three.yaml";
  std::ofstream(yaml) << "sample_rate_hz: 50\nduration_s: 2\nseed: 9\naxes:\n"
                      << "  - {name: x, noise: {N: 1 deg/sqrt(h)}}\n"
                      << "  - {name: y, noise: {N: 2 deg/sqrt(h)}}\n"
                      << "  - {name: z, noise: {N: 3 deg/sqrt(h)}}\n";
  const CliRun three = run("simulate " + shell_quote(yaml.string()) + " --format f64 --out " + out_dir("g"));
  ASSERT_EQ(three.exit_code, 0) << three.err;
  EXPECT_EQ(entries(dir_ / "g"),
            (std::vector<std::string>{"data_x.f64", "data_y.f64", "data_z.f64", "truth.json"}));
  const CliRun csv = run("simulate " + shell_quote(yaml.string()) + " --out " + out_dir("h"));
  ASSERT_EQ(csv.exit_code, 0) << csv.err;
  EXPECT_EQ(lines_of(slurp(dir_ / "h" / "data.csv")).at(0), "t_s,rate_x_rad_s,rate_y_rad_s,rate_z_rad_s");
}

/// The result table of `gyronoise allan`: its lines that are not '#' comments.
std::vector<std::string> table_rows(const std::string& out) {
  std::vector<std::string> rows;
  for (const auto& line : lines_of(out))
    if (!line.empty() && line.front() != '#') rows.push_back(line);
  return rows;
}

TEST_F(SimulateCli, AllanReadsTheFilesAsTheyAre) {
  // The same run written as CSV and as f64 must give the same Allan table: the CSV
  // numbers are exact and its header names the unit, so nothing else is needed.
  const std::string base = "simulate " + scenario("pid_davar_paper_static.yaml") + " --duration 20 --out ";
  ASSERT_EQ(run(base + out_dir("c")).exit_code, 0);
  ASSERT_EQ(run(base + out_dir("f") + " --format f64").exit_code, 0);
  const CliRun csv = run("allan " + shell_quote((dir_ / "c" / "data.csv").string()));
  ASSERT_EQ(csv.exit_code, 0) << csv.err;
  const CliRun f64 = run("allan " + shell_quote((dir_ / "f" / "data.f64").string()) + " --rate 100");
  ASSERT_EQ(f64.exit_code, 0) << f64.err;
  const auto rows = table_rows(csv.out);
  EXPECT_GE(rows.size(), 8u) << csv.out;
  EXPECT_EQ(rows, table_rows(f64.out));
}

TEST_F(SimulateCli, BadScenarioExitsOneWithTheLineAndWritesNothing) {
  const fs::path bad = kBad / "missing_unit.yaml";
  const CliRun r = run("simulate " + shell_quote(bad.string()) + " --out " + out_dir("x"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find(bad.string() + ":9:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("axes[0].noise.B"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "x")) << "nothing is created for a bad scenario";
}

TEST_F(SimulateCli, BadUsageExitsTwo) {
  const std::string s = scenario("pid_davar_paper_static.yaml");
  EXPECT_EQ(run("simulate").exit_code, 2);                                 // no scenario
  EXPECT_EQ(run("simulate " + s + " --no-such-option").exit_code, 2);
  EXPECT_EQ(run("simulate " + s + " --format xml").exit_code, 2);
  EXPECT_EQ(run("simulate " + s + " --duration -5").exit_code, 2);
  EXPECT_EQ(run("simulate " + s + " --seed banana").exit_code, 2);
  EXPECT_EQ(run("simulate " + s + " --units deg/s --format f64").exit_code, 2);
  EXPECT_TRUE(entries(dir_).empty()) << "bad usage writes nothing";
}

TEST_F(SimulateCli, UnknownUnitIsUsageLikeAllans) {
  // An unknown unit name on the command line is usage, exit 2 (as `allan --units
  // parsec`), naming the option and the value; the output directory stays empty.
  const auto r = run("simulate " + scenario("pid_davar_paper_static.yaml") + " --units furlong/s");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--units"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("furlong/s"), std::string::npos) << r.err;
  EXPECT_TRUE(entries(dir_).empty());
}

TEST_F(SimulateCli, FailedWriteLeavesNoPartialFiles) {
  // data.csv cannot be renamed into place: a directory of that name is in the way.
  fs::create_directories(dir_ / "o" / "data.csv");
  const CliRun r = run("simulate " + scenario("pid_davar_paper_static.yaml") + " --duration 2 --out " +
                    out_dir("o"));
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_EQ(entries(dir_ / "o"), (std::vector<std::string>{"data.csv"})) << "no temporary, no truth.json";
  EXPECT_TRUE(fs::is_directory(dir_ / "o" / "data.csv"));
}

TEST_F(SimulateCli, PlotIsAPngAndAFailedPlotWritesNothing) {
  const fs::path png = dir_ / "signal.png";
  const CliRun r = run("simulate " + scenario("pid_davar_paper_vibration.yaml") + " --out " + out_dir("v") +
                    " --plot " + shell_quote(png.string()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string bytes = slurp(png);
  ASSERT_GT(bytes.size(), 8u);
  EXPECT_EQ(bytes.substr(1, 3), "PNG");
  const auto truth = gyronoise::io::read_truth_json(dir_ / "v" / "truth.json").truth;
  ASSERT_EQ(truth.bursts.size(), 3u);
  EXPECT_EQ(truth.bursts[1].start_s, 230.0);
  EXPECT_EQ(truth.bursts[1].frequency_hz, 65.0);

  // A plot into a missing directory fails first: no data are written either.
  const CliRun bad = run("simulate " + scenario("pid_davar_paper_static.yaml") + " --duration 2 --out " +
                      out_dir("w") + " --plot " + shell_quote((dir_ / "nodir" / "p.png").string()));
  EXPECT_EQ(bad.exit_code, 1) << bad.err;
  EXPECT_TRUE(entries(dir_ / "w").empty());
}

}  // namespace
