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
  // report.html: self-contained, the five pictures inline (trial 0's surface of davar:adaptive
  // and its window trace, the traces, the tracks, the edge errors), each a PNG data URI
  // under its caption
  const std::string html = slurp(dir / "report.html");
  std::size_t pictures = 0;
  for (auto at = html.find("data:image/png;base64,"); at != std::string::npos;
       at = html.find("data:image/png;base64,", at + 1))
    ++pictures;
  EXPECT_EQ(pictures, 5u);
  for (const std::string caption :
       {"Trial 0: the DAVAR surface of davar:adaptive (overlapping deviation over time and tau, deg/h)",
        "Trial 0: the adaptive window trace of davar:adaptive (window length in samples and fluctuation index "
        "noise-ratio against time)"}) {
    const auto at = html.find("<figcaption>" + caption);
    ASSERT_NE(at, std::string::npos) << caption;
    const auto image = html.rfind("<img alt=", at);  // the figure's own picture, before its caption
    ASSERT_NE(image, std::string::npos) << caption;
    EXPECT_EQ(html.compare(html.find("src=", image), 27, "src=\"data:image/png;base64,"), 0) << caption;
    EXPECT_GT(at - image, 1000u) << caption << ": the data URI holds no picture";
  }
  EXPECT_NE(html.find("Table 2: edges"), std::string::npos);
  std::filesystem::remove_all(dir);
}

// The pictures re-simulate trial 0 for the surface; results.json does not change with them:
// the same bytes with and without --no-html. Without davar:adaptive the surface is the first
// DAVAR method's and there is no window trace (a fixed window has no fluctuation index).
TEST(ValidateDynamicCli, TheHtmlLeavesTheResultsUnchanged) {
  const auto a = scratch("html"), b = scratch("nohtml");
  const std::string common = short_vibration(a) + " --trials 2 --seed 5 --no-tracks --methods pelt,davar:1001";
  ASSERT_EQ(validate(common + " --out " + a.string()).exit_code, 0);
  ASSERT_EQ(validate(common + " --no-html --out " + b.string()).exit_code, 0);
  EXPECT_EQ(slurp(a / "results.json"), slurp(b / "results.json"));
  EXPECT_FALSE(std::filesystem::exists(b / "report.html"));
  const std::string html = slurp(a / "report.html");
  EXPECT_NE(html.find("<figcaption>Trial 0: the DAVAR surface of davar:1001"), std::string::npos);
  EXPECT_EQ(html.find("adaptive window trace"), std::string::npos);
  std::filesystem::remove_all(a);
  std::filesystem::remove_all(b);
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
