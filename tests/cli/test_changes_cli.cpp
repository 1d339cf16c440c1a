// `gyronoise changes` end to end, through the built executable (GYRONOISE_CLI): on a
// simulated burst record the edges are found and their intervals cover the truth's
// reference edges, --truth scores them, every output format parses with its units, the
// picture is drawn, the result is the same for any thread count, and bad input exits 1
// (input) or 2 (usage) naming the option or file and the value.
//
// The record: 120 s at 100 Hz of the seed's gyro (N 1.72 deg/sqrt(h)) with one burst at
// 40-70 s (1 s ramps, N x 2 = variance x 4, and a 60 Hz tone): a strong change, found by
// every method. The intervals are 95 % ones: whether they cover the truth is counted over
// ten seeds with a binomial tolerance (IntervalsCoverTheTruthOverTenSeeds), never read off
// one seed's record (a 95 % interval misses on one seed in twenty).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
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

constexpr const char* kScenario = R"(name: changes_cli
sample_rate_hz: 100
duration_s: DURATION
seed: 20230794
axes:
  - name: x
    noise:
      N: 1.72 deg/sqrt(h)
      B: 18.89 deg/h
timeline:
  - type: burst
    start_s: 40
    duration_s: 30
    frequency_hz: 60
    amplitude: 0.05 deg/s
    ramp_s: 1
    noise:
      N: {factor: 2}
)";

std::string scenario(int duration_s) {
  std::string s = kScenario;
  s.replace(s.find("DURATION"), 8, std::to_string(duration_s));
  return s;
}

class ChangesCli : public gyronoise::test::ScratchDirTest {
 protected:
  void SetUp() override {
    ScratchDirTest::SetUp();
    simulate("scenario.yaml", 120, run_dir());
  }
  void simulate(const std::string& name, int duration_s, const fs::path& out) const {
    std::ofstream(dir_ / name) << scenario(duration_s);
    const CliRun sim = tool("simulate " + path(name) + " --out " + shell_quote(out.string()));
    ASSERT_EQ(sim.exit_code, 0) << sim.err;
  }
  CliRun tool(const std::string& args) const {
    return gyronoise::test::run_shell(shell_quote(GYRONOISE_CLI) + " " + args, dir_);
  }
  CliRun changes(const std::string& args) const { return tool("changes " + record() + " " + args); }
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

std::size_t cells_in(const std::string& line) {
  std::size_t n = 1;
  for (char c : line) n += c == ',' ? 1 : 0;
  return n;
}

/// The reference edges: the burst's start + half its ramp and its end - half its ramp.
constexpr double kOnset = 40.5, kRest = 69.5;

TEST_F(ChangesCli, EdgesAreFoundAndTheirIntervalsCoverTheTruth) {
  const CliRun r = changes("--method pelt,binseg,davar:1001,davar:adaptive --truth " + truth() + " --output json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["methods"].size(), 4u);
  for (const auto& m : j["methods"]) {
    const std::string method = m["method"];
    SCOPED_TRACE(method);
    ASSERT_EQ(m["edges"].size(), 2u);
    const auto& on = m["edges"][0];
    const auto& off = m["edges"][1];
    EXPECT_EQ(on["direction"], "onset");
    EXPECT_EQ(off["direction"], "rest");
    // The contrast of N x 2: a variance ratio near 4 (the tone adds to it).
    EXPECT_GT(on["contrast"].get<double>(), 2.5);
    EXPECT_LT(off["contrast"].get<double>(), 1 / 2.5);
    const bool segmentation = method == "pelt" || method == "binseg";
    // Segmentation edges within 0.5 s (the issue's F1 margin; this record's errors are
    // 0.16-0.21 s), each inside its interval; a DAVAR trace's edges within 1 s (its
    // windows are 10 s long or more, docs/changes-davar.md). Whether the intervals cover
    // the truth: IntervalsCoverTheTruthOverTenSeeds.
    const double tolerance = segmentation ? 0.5 : 1.0;
    EXPECT_NEAR(on["time_s"].get<double>(), kOnset, tolerance);
    EXPECT_NEAR(off["time_s"].get<double>(), kRest, tolerance);
    if (segmentation)
      for (const auto& e : {on, off}) {
        EXPECT_LE(e["ci_low_s"].get<double>(), e["time_s"].get<double>());
        EXPECT_GE(e["ci_high_s"].get<double>(), e["time_s"].get<double>());
      }
    const auto& score = m["score"];
    EXPECT_EQ(score["reference_edges"], 2);
    EXPECT_EQ(score["matches"].size(), 2u);
    EXPECT_DOUBLE_EQ(score["margins"][3]["margin_s"].get<double>(), 1.0);
    EXPECT_DOUBLE_EQ(score["margins"][3]["f1"].get<double>(), 1.0);
    // Three segments; the burst's N above the static ones' (N x 2 and the tone).
    ASSERT_EQ(m["segments"].size(), 3u);
    const auto n_of = [&](int k) { return m["segments"][k]["N_deg_per_sqrt_h"]["value"].get<double>(); };
    EXPECT_GT(n_of(1), 1.5 * n_of(0));
    EXPECT_GT(n_of(1), 1.5 * n_of(2));
  }
}

/// Intervals that miss the truth, counted over records of several seeds.
struct Misses {
  int edges = 0, edge_misses = 0, segments = 0, segment_misses = 0;
};

/// The coverage of the 95 % intervals, counted over ten seeds rather than read off one.
/// Per method, 20 edge intervals (two edges a record) and 20 N intervals (the two static
/// segments a record). At the nominal coverage the misses of 20 intervals are
/// Binomial(20, 0.05): mean 1, standard deviation sqrt(20 * 0.05 * 0.95) = 0.97, so the
/// test allows mean + 3 sd, 4 misses; 5 or more happen with probability 0.26 % per count
/// (pelt and binseg mostly find the same intervals, so about that for the test). An
/// interval that covers 72 % (the abrupt model's on these ramped edges, docs/changes.md
/// "Ramped edges") misses 5 or more with probability 0.70. Measured on seeds 1-100: edges
/// 97.5 % (pelt, 195 of 200), N 96.5 %. Each record takes well under a second.
TEST_F(ChangesCli, IntervalsCoverTheTruthOverTenSeeds) {
  constexpr int kSeeds = 10;
  constexpr int kAllowedMisses = 4;
  constexpr double kTrueN = 1.72;
  std::map<std::string, Misses> count;
  for (int seed = 1; seed <= kSeeds; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const fs::path out = dir_ / ("seed" + std::to_string(seed));
    const CliRun sim = tool("simulate " + path("scenario.yaml") + " --seed " + std::to_string(seed) + " --out " +
                            shell_quote(out.string()));
    ASSERT_EQ(sim.exit_code, 0) << sim.err;
    const CliRun r = tool("changes " + shell_quote((out / "data.csv").string()) + " --method pelt,binseg --output json");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto result = nlohmann::json::parse(r.out);
    for (const auto& m : result["methods"]) {
      Misses& c = count[m["method"].get<std::string>()];
      // Each reference edge against the nearest edge found (binseg finds a third one in
      // about 1 % of the records); a reference with no edge found at all counts as missed.
      for (const double reference : {kOnset, kRest}) {
        ++c.edges;
        const nlohmann::json* nearest = nullptr;
        for (const auto& e : m["edges"])
          if (!nearest || std::abs(e["time_s"].get<double>() - reference) <
                              std::abs((*nearest)["time_s"].get<double>() - reference))
            nearest = &e;
        const bool covered = nearest && (*nearest)["ci_low_s"].get<double>() <= reference &&
                             reference <= (*nearest)["ci_high_s"].get<double>();
        c.edge_misses += covered ? 0 : 1;
      }
      // The first and last segments are static: N is the scenario's.
      const auto& segments = m["segments"];
      ASSERT_FALSE(segments.empty());
      for (const auto* s : {&segments.front(), &segments.back()}) {
        ++c.segments;
        const auto& n = (*s)["N_deg_per_sqrt_h"];
        const bool covered =
            n.is_object() && n["ci_low"].get<double>() <= kTrueN && kTrueN <= n["ci_high"].get<double>();
        c.segment_misses += covered ? 0 : 1;
      }
    }
  }
  ASSERT_EQ(count.size(), 2u);
  for (const auto& [method, c] : count) {
    SCOPED_TRACE(method);
    EXPECT_EQ(c.edges, 2 * kSeeds);
    EXPECT_EQ(c.segments, 2 * kSeeds);
    EXPECT_LE(c.edge_misses, kAllowedMisses);
    EXPECT_LE(c.segment_misses, kAllowedMisses);
  }
}

TEST_F(ChangesCli, AStretchIsScoredOnTheRecordsTimeAxis) {
  // --start / --end: times stay the file's, the truth's edges inside the stretch count.
  const CliRun whole = changes("--output json");
  const CliRun cut = changes("--start 30 --end 100 --output json --truth " + truth());
  ASSERT_EQ(whole.exit_code, 0) << whole.err;
  ASSERT_EQ(cut.exit_code, 0) << cut.err;
  const auto w = nlohmann::json::parse(whole.out)["methods"][0];
  const auto c = nlohmann::json::parse(cut.out)["methods"][0];
  ASSERT_EQ(c["edges"].size(), 2u);
  for (int k : {0, 1})
    EXPECT_NEAR(c["edges"][k]["time_s"].get<double>(), w["edges"][k]["time_s"].get<double>(), 0.1);
  EXPECT_DOUBLE_EQ(c["segments"][0]["start_s"].get<double>(), 30.0);
  EXPECT_DOUBLE_EQ(c["segments"][2]["end_s"].get<double>(), 100.0);
  EXPECT_EQ(c["score"]["reference_edges"], 2);
  EXPECT_EQ(c["score"]["matches"].size(), 2u);
  // A stretch holding only the onset: one reference edge.
  const CliRun early = changes("--end 60 --output json --truth " + truth());
  ASSERT_EQ(early.exit_code, 0) << early.err;
  EXPECT_EQ(nlohmann::json::parse(early.out)["methods"][0]["score"]["reference_edges"], 1);
}

TEST_F(ChangesCli, StepsOfATruthAreReferenceEdges) {
  // A ramped step up (40-42 s: its reference at 41 s) and an abrupt step down at 80 s.
  std::ofstream(dir_ / "steps.yaml") << R"(name: steps
sample_rate_hz: 100
duration_s: 120
seed: 5
axes:
  - name: x
    noise:
      N: 1.72 deg/sqrt(h)
timeline:
  - type: step
    time_s: 40
    ramp_s: 2
    noise:
      N: {factor: 2}
  - type: step
    time_s: 80
    noise:
      N: {factor: 0.5}
)";
  const CliRun sim = tool("simulate " + path("steps.yaml") + " --out " + path("steps"));
  ASSERT_EQ(sim.exit_code, 0) << sim.err;
  const CliRun r = tool("changes " + path("steps/data.csv") + " --output json --truth " + path("steps/truth.json"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto score = nlohmann::json::parse(r.out)["methods"][0]["score"];
  ASSERT_EQ(score["reference_edges"], 2);
  ASSERT_EQ(score["matches"].size(), 2u);
  EXPECT_DOUBLE_EQ(score["matches"][0]["reference_s"].get<double>(), 41.0);
  EXPECT_EQ(score["matches"][0]["direction"], "onset");
  EXPECT_DOUBLE_EQ(score["matches"][1]["reference_s"].get<double>(), 80.0);
  EXPECT_EQ(score["matches"][1]["direction"], "rest");
  for (const auto& m : score["matches"]) EXPECT_LT(std::abs(m["error_s"].get<double>()), 0.5);
}

TEST_F(ChangesCli, StaticSegmentsGiveTheTruthsN) {
  const CliRun r = changes("--output json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const auto& segments = j["methods"][0]["segments"];
  ASSERT_EQ(segments.size(), 3u);
  for (int k : {0, 2}) {
    const auto& n = segments[k]["N_deg_per_sqrt_h"];
    ASSERT_TRUE(n.is_object()) << segments[k].dump();
    EXPECT_TRUE(n["resolved"].get<bool>());
    // 40-50 s of white noise fix N to about 1 % (the EDF of its tau0 point is ~4000):
    // within 0.05 (3 standard errors) of 1.72, inside its interval. Whether the 95 %
    // intervals cover 1.72: IntervalsCoverTheTruthOverTenSeeds.
    EXPECT_NEAR(n["value"].get<double>(), 1.72, 0.05);
    EXPECT_LE(n["ci_low"].get<double>(), n["value"].get<double>());
    EXPECT_GE(n["ci_high"].get<double>(), n["value"].get<double>());
    EXPECT_GT(segments[k]["fit_samples"].get<long>(), 3900);
  }
}

TEST_F(ChangesCli, EveryOutputFormatParses) {
  const CliRun table = changes("--method pelt,davar:1001 --truth " + truth());
  ASSERT_EQ(table.exit_code, 0) << table.err;
  EXPECT_THAT(table.out, AllOf(HasSubstr("# method pelt, penalty"), HasSubstr("# method davar:1001"),
                               HasSubstr("N [deg/sqrt(h)]"), HasSubstr("F1"), HasSubstr("onset")));
  const CliRun csv = changes("--method pelt,davar:1001 --output csv --truth " + truth());
  ASSERT_EQ(csv.exit_code, 0) << csv.err;
  const auto lines = lines_of(csv.out);
  ASSERT_EQ(lines.size(), 1u + 3u + 3u);
  EXPECT_THAT(lines[0], AllOf(HasSubstr("start_s,end_s"), HasSubstr("B [deg/h]"), HasSubstr("reference_s")));
  for (const auto& line : lines) EXPECT_EQ(cells_in(line), cells_in(lines[0])) << line;
  EXPECT_THAT(csv.out, ::testing::Not(HasSubstr("nan")));
  const CliRun out = changes("--output json -o " + path("changes.json"));
  ASSERT_EQ(out.exit_code, 0) << out.err;
  EXPECT_TRUE(out.out.empty());
  const auto j = nlohmann::json::parse(slurp(dir_ / "changes.json"));
  EXPECT_EQ(j["methods"][0]["method"], "pelt");
  EXPECT_FALSE(j.contains("truth"));
}

TEST_F(ChangesCli, SameBytesForAnyThreadCount) {
  const CliRun one = changes("--method pelt,davar:adaptive --output json --threads 1");
  const CliRun two = changes("--method pelt,davar:adaptive --output json --threads 2");
  ASSERT_EQ(one.exit_code, 0) << one.err;
  EXPECT_EQ(one.out, two.out);
}

TEST_F(ChangesCli, DimensionlessDataIsSegmentedWithoutCoefficients) {
  const CliRun r = changes("--units 1 --output json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const auto& m = j["methods"][0];
  EXPECT_EQ(m["edges"].size(), 2u);
  for (const auto& s : m["segments"]) {
    EXPECT_FALSE(s["fit_ok"].get<bool>());
    EXPECT_TRUE(s["N_deg_per_sqrt_h"].is_null());
    EXPECT_THAT(s["failure"].get<std::string>(), HasSubstr("dimensionless"));
  }
}

TEST_F(ChangesCli, DrawsThePicture) {
  const CliRun r = changes("--method pelt,binseg --truth " + truth() + " --plot " + path("changes.png"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string png = slurp(dir_ / "changes.png");
  ASSERT_GT(png.size(), 1000u);
  EXPECT_EQ(png.substr(1, 3), "PNG");
}

TEST_F(ChangesCli, UsageErrorsNameTheOptionAndTheValue) {
  struct Case {
    std::string args, option, value;
  };
  const std::vector<Case> cases{
      {"--method kalman", "--method", "kalman"},
      {"--method pelt,pelt", "--method", "pelt"},
      {"--method davar:1000", "--method", "davar:1000"},
      {"--penalty 0", "--penalty", "0"},
      {"--penalty aic", "--penalty", "aic"},
      {"--min-segment 0", "--min-segment", "0"},
      {"--min-segment -1", "--min-segment", "-1"},
      {"--output xml", "--output", "xml"},
      {"--plot x.gif", "--plot", "x.gif"},
      {"-o " + path("same.png") + " --plot " + path("same.png"), "--out", "same.png"},
  };
  for (const auto& c : cases) {
    const CliRun r = changes(c.args);
    EXPECT_EQ(r.exit_code, 2) << c.args << "\n" << r.err;
    EXPECT_THAT(r.err, AllOf(HasSubstr(c.option), HasSubstr(c.value))) << c.args;
  }
}

TEST_F(ChangesCli, InputErrorsNameTheFileAndTheValue) {
  // --min-segment past the record: two segments of 61 s do not fit in 120 s.
  CliRun r = changes("--min-segment 61");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_THAT(r.err, AllOf(HasSubstr("--min-segment"), HasSubstr("61"), HasSubstr("data.csv")));
  // A truth of another duration.
  simulate("short.yaml", 100, dir_ / "short");
  r = changes("--truth " + shell_quote((dir_ / "short" / "truth.json").string()));
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_THAT(r.err, AllOf(HasSubstr("duration_s"), HasSubstr("100"), HasSubstr("truth.json")));
  // A window longer than the record.
  r = changes("--method davar:20001");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_THAT(r.err, AllOf(HasSubstr("--method"), HasSubstr("davar:20001")));
  // A record shorter than two minimum segments (2 blocks of 10 samples each).
  std::ofstream(dir_ / "tiny.csv") << "t,x\n0,1\n0.01,2\n0.02,1.5\n0.03,0.5\n0.04,1\n0.05,3\n0.06,2\n";
  r = tool("changes " + path("tiny.csv"));
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_THAT(r.err, AllOf(HasSubstr("tiny.csv"), HasSubstr("too short")));
  // Nothing was written by a refused run.
  r = changes("--min-segment 61 -o " + path("never.txt"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_FALSE(fs::exists(dir_ / "never.txt"));
}

}  // namespace
