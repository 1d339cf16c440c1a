// End-to-end: `gyronoise validate` on a scenario with bursts runs the dynamic study
// (docs/dynamic-validation.md, "Running a dynamic study").
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <unistd.h>

#include "cli_support.hpp"

namespace {

using gyronoise::test::CliRun;
using gyronoise::test::run_shell;
using gyronoise::test::shell_quote;
using gyronoise::test::slurp;

const std::string kCli = GYRONOISE_CLI;
const std::filesystem::path kScenarios = std::filesystem::path(GYRONOISE_SOURCE_DIR) / "scenarios";
const std::string kVibration = (kScenarios / "pid_davar_paper_vibration.yaml").string();

/// scenarios/pid_davar_paper_vibration.yaml shortened to 100 s and its first burst
/// (40-70 s), written to `dir`.
std::string short_vibration(const std::filesystem::path& dir) {
  const auto path = dir / "short_vibration.yaml";
  std::ofstream(path) << "name: short_vibration\n"
                         "sample_rate_hz: 100\n"
                         "duration_s: 100\n"
                         "seed: 20230794\n"
                         "axes:\n"
                         "  - name: x\n"
                         "    noise: {N: 1.72 deg/sqrt(h), B: 18.89 deg/h, K: 102.28 deg/h/sqrt(h)}\n"
                         "timeline:\n"
                         "  - type: burst\n"
                         "    start_s: 40\n"
                         "    duration_s: 30\n"
                         "    frequency_hz: 60\n"
                         "    amplitude: 1.0 deg/s\n"
                         "    ramp_s: 1\n"
                         "    noise: {N: {factor: 2}, B: {factor: 2}, K: {factor: 2}}\n";
  return path.string();
}

std::filesystem::path scratch(const std::string& name) {
  return gyronoise::test::fresh_scratch("validate_dynamic_cli", name);
}

CliRun validate(const std::string& args) {
  const auto dir = scratch("io");
  CliRun r = run_shell(shell_quote(kCli) + " validate " + args + " </dev/null", dir);
  std::filesystem::remove_all(dir);
  return r;
}

}  // namespace

// The documented command on a shortened scenario: the paper's vibration scenario cut to
// 100 s (its first burst, 40-70 s), two trials. It writes report.md with Tables 2 and 3, results.json
// with every method and trial, timing.json apart.
TEST(ValidateDynamicCli, TheDocumentedCommandWritesReportAndResults) {
  const auto dir = scratch("ok");
  const CliRun r = validate(short_vibration(dir) + " --trials 2 --seed 3 --track-step 2 "
                            "--methods davar:1001,davar:3001,davar:adaptive,pelt --out " + dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("| reference | 40.50 | 69.50 |"), std::string::npos) << r.out;
  EXPECT_EQ(r.err.find('\r'), std::string::npos) << "progress bar drawn although stderr is a file";
  const auto doc = nlohmann::json::parse(slurp(dir / "results.json"));
  EXPECT_EQ(doc["format"], "gyronoise-dynamic-results");
  EXPECT_EQ(doc["options"]["trials"], 2);
  EXPECT_EQ(doc["options"]["seed"], 3);
  EXPECT_EQ(doc["reference_edges"].size(), 2u);
  ASSERT_EQ(doc["methods"].size(), 4u);
  EXPECT_EQ(doc["methods"][0]["method"], "davar:1001");
  EXPECT_EQ(doc["trials"].size(), 2u);
  const std::string report = slurp(dir / "report.md");
  EXPECT_NE(report.find("## Table 2: edges"), std::string::npos);
  EXPECT_NE(report.find("## Table 3: tracks against the truth"), std::string::npos);
  EXPECT_NE(report.find("--methods davar:1001,davar:3001,davar:adaptive,pelt"), std::string::npos);
  const auto timing = nlohmann::json::parse(slurp(dir / "timing.json"));
  EXPECT_EQ(timing["methods"].size(), 4u);
  // report.html: self-contained, the three pictures inline (trace, tracks, edge errors)
  const std::string html = slurp(dir / "report.html");
  std::size_t pictures = 0;
  for (auto at = html.find("data:image/png;base64,"); at != std::string::npos;
       at = html.find("data:image/png;base64,", at + 1))
    ++pictures;
  EXPECT_EQ(pictures, 3u);
  EXPECT_NE(html.find("Table 2: edges"), std::string::npos);
  std::filesystem::remove_all(dir);
}

// Same bytes of results.json on one thread or two.
TEST(ValidateDynamicCli, SameResultsForAnyThreadCount) {
  const auto a = scratch("t1"), b = scratch("t2");
  const std::string common = short_vibration(a) + " --trials 2 --seed 9 --no-tracks --methods davar:1001,pelt";
  ASSERT_EQ(validate(common + " --threads 1 --out " + a.string()).exit_code, 0);
  ASSERT_EQ(validate(common + " --threads 2 --out " + b.string()).exit_code, 0);
  EXPECT_EQ(slurp(a / "results.json"), slurp(b / "results.json"));
  std::filesystem::remove_all(a);
  std::filesystem::remove_all(b);
}

// A bad detector is a usage error (exit 2) seen before the scenario is read, naming it;
// fit methods on a scenario with bursts are an input error (exit 1).
TEST(ValidateDynamicCli, BadMethodsAreRefused) {
  for (const std::string bad : {"davar:1000", "davar:abc", "davar:1001,pelt,pelt", "davar:1001,kalman"}) {
    const CliRun r = validate(kVibration + " --trials 2 --methods " + bad);
    EXPECT_EQ(r.exit_code, 2) << bad << ": " << r.err;
    EXPECT_NE(r.err.find("--methods"), std::string::npos) << r.err;
  }
  const CliRun r = validate(kVibration + " --trials 2 --methods ceres");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("detectors"), std::string::npos) << r.err;
}
