// Scenario files: every shipped scenario reads and validates; every kind of mistake
// gives an InputError naming the file, the key and the line.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "gyronoise/core/coefficients.hpp"
#include "gyronoise/core/error.hpp"
#include "gyronoise/core/units.hpp"
#include "gyronoise/io/scenario_yaml.hpp"
#include "gyronoise/simulator/simulate.hpp"

namespace {

namespace fs = std::filesystem;
using gyronoise::InputError;
using gyronoise::io::parse_scenario_yaml;
using gyronoise::io::read_scenario_file;
using gyronoise::simulator::Change;
using gyronoise::simulator::Scenario;
namespace units = gyronoise::units;

const fs::path kScenarios = fs::path(GYRONOISE_SOURCE_DIR) / "scenarios";
const fs::path kBad = fs::path(GYRONOISE_TEST_DATA_DIR) / "scenarios";

std::vector<fs::path> shipped_scenarios() {
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(kScenarios))
    if (entry.path().extension() == ".yaml") files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  return files;
}

TEST(ScenarioYaml, EveryShippedScenarioReadsAndValidates) {
  const auto files = shipped_scenarios();
  ASSERT_GE(files.size(), 8u);  // scenarios/README.md, "Shipped scenarios": paper static (+2 h), vibration, five others
  for (const auto& file : files) {
    SCOPED_TRACE(file.string());
    Scenario s;
    ASSERT_NO_THROW(s = read_scenario_file(file));
    EXPECT_EQ(s.name, file.stem().string()) << "name key and file name should agree";
    EXPECT_FALSE(s.description.empty());
    EXPECT_GT(s.sample_count(), 0u);
  }
}

TEST(ScenarioYaml, EveryShippedScenarioHasATruthCoveringTheRecord) {
  for (const auto& file : shipped_scenarios()) {
    SCOPED_TRACE(file.string());
    const Scenario s = read_scenario_file(file);
    const auto truth = gyronoise::simulator::make_truth(s);
    ASSERT_EQ(truth.axes.size(), s.axes.size());
    EXPECT_EQ(truth.bursts.size(), s.bursts.size());
    for (const auto& axis : truth.axes) {
      ASSERT_FALSE(axis.segments.empty());
      EXPECT_EQ(axis.segments.front().start_s, 0.0);
      EXPECT_EQ(axis.segments.back().end_s, s.duration_s);
    }
  }
}

TEST(ScenarioYaml, PaperStaticHasTable3CoefficientsInSi) {
  const Scenario s = read_scenario_file(kScenarios / "pid_davar_paper_static.yaml");
  EXPECT_DOUBLE_EQ(s.sample_rate_hz, 100.0);
  EXPECT_DOUBLE_EQ(s.duration_s, 600.0);
  ASSERT_EQ(s.axes.size(), 1u);
  const auto& c = s.axes[0].coefficients;
  EXPECT_DOUBLE_EQ(c.N, units::arw_from_deg_per_sqrt_h(1.72));
  EXPECT_DOUBLE_EQ(c.B, units::bias_from_deg_per_h(18.89));
  EXPECT_DOUBLE_EQ(c.K, units::rrw_from_deg_per_h_sqrt_h(102.28));
  EXPECT_EQ(c.Q, 0.0);
  EXPECT_EQ(c.R, 0.0);
  EXPECT_TRUE(s.bursts.empty());
  const Scenario long_one = read_scenario_file(kScenarios / "pid_davar_paper_static_2h.yaml");
  EXPECT_DOUBLE_EQ(long_one.duration_s, 7200.0);
  EXPECT_EQ(long_one.axes[0].coefficients, c);
}

TEST(ScenarioYaml, PaperVibrationHasTheSeedsBursts) {
  const Scenario s = read_scenario_file(kScenarios / "pid_davar_paper_vibration.yaml");
  ASSERT_EQ(s.bursts.size(), 3u);
  const double start[] = {40, 230, 460}, duration[] = {30, 50, 50}, freq[] = {60, 65, 70};
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_DOUBLE_EQ(s.bursts[i].start_s, start[i]);
    EXPECT_DOUBLE_EQ(s.bursts[i].duration_s, duration[i]);
    EXPECT_DOUBLE_EQ(s.bursts[i].vibration.frequency_hz, freq[i]);
    EXPECT_DOUBLE_EQ(s.bursts[i].vibration.amplitude, units::degree);  // 1 deg/s
    const auto& n = s.bursts[i].noise.terms[static_cast<std::size_t>(gyronoise::NoiseTerm::N)];
    EXPECT_EQ(n.mode, Change::Mode::factor);
    EXPECT_DOUBLE_EQ(n.value, 2.0);
  }
}

TEST(ScenarioYaml, BothQuantityFormsAndAllEventKindsConvertToSi) {
  const Scenario s = read_scenario_file(kScenarios / "three_axis.yaml");
  ASSERT_EQ(s.axes.size(), 3u);
  // z is written as {value, unit} maps, x as strings: same conversion.
  EXPECT_DOUBLE_EQ(s.axes[2].coefficients.N, units::arw_from_deg_per_sqrt_h(0.35));
  EXPECT_DOUBLE_EQ(s.axes[0].coefficients.N, units::arw_from_deg_per_sqrt_h(0.30));
  EXPECT_DOUBLE_EQ(s.axes[0].gauss_markov.sigma, units::bias_from_deg_per_h(2));
  EXPECT_DOUBLE_EQ(s.axes[0].gauss_markov.correlation_time, 60.0);
  EXPECT_DOUBLE_EQ(s.axes[1].bias, -0.1 * units::degree);
  ASSERT_EQ(s.axes[1].vibration.size(), 1u);
  EXPECT_DOUBLE_EQ(s.axes[1].vibration[0].phase_rad, 1.2);
  EXPECT_EQ(s.flicker, gyronoise::simulator::FlickerMethod::streaming);
  EXPECT_DOUBLE_EQ(s.axis_correlation, 0.3);

  ASSERT_EQ(s.bursts.size(), 1u);
  EXPECT_EQ(s.bursts[0].axes, (std::vector<std::string>{"x", "y"}));
  EXPECT_EQ(s.bursts[0].noise.gauss_markov_sigma.mode, Change::Mode::factor);
  ASSERT_EQ(s.steps.size(), 2u);
  const auto& step_b = s.steps[0].change.terms[static_cast<std::size_t>(gyronoise::NoiseTerm::B)];
  EXPECT_EQ(step_b.mode, Change::Mode::absolute);
  EXPECT_DOUBLE_EQ(step_b.value, units::bias_from_deg_per_h(15));
  EXPECT_DOUBLE_EQ(s.steps[0].time_s, 900.0);
  EXPECT_DOUBLE_EQ(s.steps[0].ramp_s, 60.0);
  // type: ramp is a step spread over [start_s, start_s + duration_s].
  EXPECT_DOUBLE_EQ(s.steps[1].time_s, 1200.0);
  EXPECT_DOUBLE_EQ(s.steps[1].ramp_s, 300.0);
  EXPECT_TRUE(s.steps[1].axes.empty());
}

TEST(ScenarioYaml, QuantizerAndRampTermsUseTheirDimensions) {
  const Scenario t = read_scenario_file(kScenarios / "tactical_grade.yaml");
  EXPECT_DOUBLE_EQ(t.axes[0].quantizer_step, 0.1 * units::arcsec);
  const Scenario q = read_scenario_file(kScenarios / "quantization_dominated.yaml");
  EXPECT_DOUBLE_EQ(q.axes[0].coefficients.Q, units::angle_from_arcsec(0.5));
  const Scenario r = read_scenario_file(kScenarios / "rate_ramp.yaml");
  EXPECT_DOUBLE_EQ(r.axes[0].coefficients.R, units::ramp_from_deg_per_h2(60));
}

TEST(ScenarioYaml, NameDefaultsToTheFileStem) {
  const Scenario s = parse_scenario_yaml(
      "sample_rate_hz: 10\nduration_s: 60\nseed: 3\naxes:\n  - name: x\n    noise: {N: 1 deg/sqrt(h)}\n",
      "some/dir/my_gyro.yaml");
  EXPECT_EQ(s.name, "my_gyro");
  EXPECT_EQ(s.seed, 3u);
}

TEST(ScenarioYaml, OverridesReplaceSeedAndDuration) {
  gyronoise::io::ScenarioOverrides o;
  o.seed = 18446744073709551615ULL;  // the largest seed must survive
  o.duration_s = 10.0;
  const Scenario s = read_scenario_file(kScenarios / "pid_davar_paper_static.yaml", o);
  EXPECT_EQ(s.seed, 18446744073709551615ULL);
  EXPECT_DOUBLE_EQ(s.duration_s, 10.0);
}

// --- Errors -------------------------------------------------------------------------

/// The 1-based line holding "# ERROR HERE" in a bad file.
long marked_line(const fs::path& file) {
  std::ifstream in(file);
  std::string line;
  for (long n = 1; std::getline(in, line); ++n)
    if (line.find("# ERROR HERE") != std::string::npos) return n;
  ADD_FAILURE() << "no '# ERROR HERE' mark in " << file;
  return -1;
}

struct BadCase {
  const char* file;
  const char* key;    ///< YAML path the error must name
  const char* rule;   ///< a fragment of the rule
};

class BadScenario : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadScenario, ErrorNamesFileKeyAndLine) {
  const BadCase& c = GetParam();
  const fs::path file = kBad / c.file;
  try {
    read_scenario_file(file);
    FAIL() << "no error for " << c.file;
  } catch (const InputError& e) {
    SCOPED_TRACE(e.what());
    EXPECT_EQ(e.context().source, file.string());
    EXPECT_EQ(e.context().line, marked_line(file));
    EXPECT_EQ(e.context().key, c.key);
    EXPECT_NE(e.rule().find(c.rule), std::string::npos) << "rule fragment: " << c.rule;
    // The message carries the position in the compiler-like form file:line.
    EXPECT_NE(std::string(e.what()).find(file.string() + ":" + std::to_string(marked_line(file))),
              std::string::npos);
  }
}

INSTANTIATE_TEST_SUITE_P(
    EveryKind, BadScenario,
    ::testing::Values(
        BadCase{"unknown_key.yaml", "flickr", "unknown key"},
        BadCase{"unknown_key_nested.yaml", "axes[0].noise.ARW", "unknown key"},
        BadCase{"missing_unit.yaml", "axes[0].noise.B", "missing unit"},
        BadCase{"wrong_unit.yaml", "axes[0].noise.B", "not a unit of angular rate"},
        BadCase{"unknown_unit.yaml", "axes[0].noise.K", "not a unit of rate random walk"},
        BadCase{"negative_coefficient.yaml", "axes[0].noise.B", "must be >= 0"},
        BadCase{"event_outside.yaml", "timeline[0].duration_s", "after the end of the record"},
        BadCase{"overlapping_bursts.yaml", "timeline[1].start_s", "overlaps bursts[0]"},
        BadCase{"missing_key.yaml", "timeline[0].duration_s", "missing required key"},
        BadCase{"duplicate_key.yaml", "axes[0].noise.N", "duplicate key"},
        BadCase{"unit_in_seconds_key.yaml", "timeline[0].start_s", "plain number"},
        BadCase{"unknown_event_type.yaml", "timeline[0].type", "unknown event type"},
        BadCase{"bad_axis_name.yaml", "axes[0].name", "letters and digits"},
        BadCase{"step_outside.yaml", "timeline[0].time_s", "after the end of the record"},
        BadCase{"ramp_outside.yaml", "timeline[0].duration_s", "ends after the end of the record"},
        BadCase{"negative_factor.yaml", "timeline[0].noise.N", "must be >= 0"},
        BadCase{"unknown_axis_in_event.yaml", "timeline[0].axes[1]", "unknown axis name"},
        BadCase{"gauss_markov_without_time.yaml", "axes[0].gauss_markov.correlation_time_s",
                "must be > 0 when gauss_markov.sigma > 0"}),
    [](const auto& test_info) { return fs::path(test_info.param.file).stem().string(); });

TEST(ScenarioYamlErrors, SyntaxErrorGivesTheLine) {
  const fs::path file = kBad / "syntax_error.yaml";
  try {
    read_scenario_file(file);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.context().line, marked_line(file)) << e.what();
    EXPECT_NE(std::string(e.what()).find("YAML syntax error"), std::string::npos);
  }
}

TEST(ScenarioYamlErrors, MissingFileNamesIt) {
  try {
    read_scenario_file(kBad / "no_such_file.yaml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_file.yaml"), std::string::npos);
  }
}

TEST(ScenarioYamlErrors, EmptyTextIsAnError) {
  EXPECT_THROW(parse_scenario_yaml("", "empty.yaml"), InputError);
  EXPECT_THROW(parse_scenario_yaml("# only a comment\n", "empty.yaml"), InputError);
}

TEST(ScenarioYamlErrors, NumbersMustBeFiniteAndSeedsIntegers) {
  const std::string head = "sample_rate_hz: 100\nduration_s: 600\n";
  const std::string axes = "axes:\n  - name: x\n    noise: {N: 1 deg/sqrt(h)}\n";
  EXPECT_THROW(parse_scenario_yaml(head + "seed: -1\n" + axes, "s.yaml"), InputError);
  EXPECT_THROW(parse_scenario_yaml(head + "seed: 1.5\n" + axes, "s.yaml"), InputError);
  EXPECT_THROW(parse_scenario_yaml(head + "seed: 18446744073709551616\n" + axes, "s.yaml"),
               InputError);
  EXPECT_THROW(parse_scenario_yaml("sample_rate_hz: .nan\nduration_s: 600\nseed: 1\n" + axes, "s.yaml"),
               InputError);
  EXPECT_THROW(parse_scenario_yaml("sample_rate_hz: inf\nduration_s: 600\nseed: 1\n" + axes, "s.yaml"),
               InputError);
  EXPECT_THROW(parse_scenario_yaml(head + "seed: 1\naxes:\n  - name: x\n    noise: {N: nan deg/sqrt(h)}\n",
                                   "s.yaml"),
               InputError);
}

TEST(ScenarioYamlErrors, ChangeIsAFactorOrAnAbsoluteValue) {
  const std::string head =
      "sample_rate_hz: 100\nduration_s: 600\nseed: 1\naxes:\n  - name: x\n    noise: {N: 1 deg/sqrt(h)}\n"
      "timeline:\n  - type: step\n    time_s: 10\n    noise:\n";
  const auto n_change = [&](const std::string& line) {
    return parse_scenario_yaml(head + "      N: " + line + "\n", "s.yaml").steps.at(0).change.terms[1];
  };
  EXPECT_EQ(n_change("{factor: 2}").mode, Change::Mode::factor);
  EXPECT_EQ(n_change("{value: 2, unit: deg/sqrt(h)}").mode, Change::Mode::absolute);
  EXPECT_DOUBLE_EQ(n_change("2 deg/sqrt(h)").value, units::arw_from_deg_per_sqrt_h(2));
  for (const char* bad : {"{fator: 2}", "{factor: 2, unit: deg/sqrt(h)}", "{factor: 2 x}", "2"}) {
    try {
      n_change(bad);
      ADD_FAILURE() << "accepted " << bad;
    } catch (const InputError& e) {
      EXPECT_EQ(e.context().line, 11) << bad << ": " << e.what();
      EXPECT_EQ(e.context().key.rfind("timeline[0].noise.N", 0), 0u) << bad << ": " << e.what();
    }
  }
}

TEST(ScenarioYamlErrors, DurationOverrideThatCutsABurstSaysSo) {
  gyronoise::io::ScenarioOverrides o;
  o.duration_s = 10.0;
  try {
    read_scenario_file(kScenarios / "pid_davar_paper_vibration.yaml", o);
    FAIL() << "a 10 s record cannot hold the burst at 40 s";
  } catch (const InputError& e) {
    EXPECT_NE(e.rule().find("overridden to 10 s"), std::string::npos) << e.what();
    EXPECT_GT(e.context().line, 0) << e.what();
  }
}

}  // namespace
