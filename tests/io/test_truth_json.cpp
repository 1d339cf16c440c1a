// truth.json: every key docs/truth-format.md lists is there, in SI and conventional
// units, and write -> read gives back the same Truth bit for bit.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#include "gyronoise/core/coefficients.hpp"
#include "gyronoise/core/error.hpp"
#include "gyronoise/core/units.hpp"
#include "gyronoise/io/scenario_yaml.hpp"
#include "gyronoise/io/truth_json.hpp"
#include "gyronoise/simulator/simulate.hpp"

namespace {

namespace fs = std::filesystem;
namespace units = gyronoise::units;
using gyronoise::InputError;
using gyronoise::io::RecordFiles;
using gyronoise::io::truth_from_json;
using gyronoise::io::truth_to_json;
using gyronoise::simulator::Truth;

/// A truth with every field set to a value that is not its default, and numbers whose
/// decimal text is long (1/3, pi), so that a lossy writer would be caught.
Truth sample_truth() {
  Truth t;
  t.scenario_name = "sample";
  t.generator_version = "gyronoise-sim 9.9.9";
  t.seed = 18446744073709551615ULL;  // beyond 2^53: must not go through a double
  t.sample_rate_hz = 100.0;
  t.duration_s = 600.0;
  t.flicker_method = "streaming";
  t.axis_correlation = 1.0 / 3.0;
  gyronoise::simulator::AxisTruth axis;
  axis.name = "x";
  axis.bias = -units::degree / 7.0;
  axis.quantizer_step = units::arcsec / 10.0;
  for (int k = 0; k < 2; ++k) {
    gyronoise::simulator::TruthSegment seg;
    seg.start_s = k * 40.0;
    seg.end_s = (k + 1) * 40.0;
    seg.coefficients = {1e-7 / 3.0, units::arw_from_deg_per_sqrt_h(1.72),
                        units::bias_from_deg_per_h(18.89), units::rrw_from_deg_per_h_sqrt_h(102.28),
                        units::ramp_from_deg_per_h2(60.0 + k)};
    seg.gauss_markov = {units::bias_from_deg_per_h(3.0), 100.0 / 7.0};
    seg.stationary = k == 0;
    seg.in_burst = k == 1;
    seg.vibration_amplitude = k * units::degree;
    seg.vibration_frequency_hz = k * 60.0;
    if (seg.stationary)
      for (long m = 1; m <= 1024; m *= 2)
        seg.expected_adev.push_back({static_cast<double>(m) / 100.0, m, std::sqrt(2.0) / static_cast<double>(m),
                                     1e-151 / static_cast<double>(m) / 3.0});
    axis.segments.push_back(seg);
  }
  t.axes.push_back(axis);
  t.bursts.push_back({40.0, 80.0, 60.0, units::degree, 0.5, {"x"}});
  return t;
}

void expect_equal(const Truth& a, const Truth& b) {
  EXPECT_EQ(a.scenario_name, b.scenario_name);
  EXPECT_EQ(a.generator_version, b.generator_version);
  EXPECT_EQ(a.seed, b.seed);
  EXPECT_EQ(a.sample_rate_hz, b.sample_rate_hz);
  EXPECT_EQ(a.duration_s, b.duration_s);
  EXPECT_EQ(a.flicker_method, b.flicker_method);
  EXPECT_EQ(a.axis_correlation, b.axis_correlation);
  ASSERT_EQ(a.axes.size(), b.axes.size());
  for (std::size_t i = 0; i < a.axes.size(); ++i) {
    EXPECT_EQ(a.axes[i].name, b.axes[i].name);
    EXPECT_EQ(a.axes[i].bias, b.axes[i].bias);
    EXPECT_EQ(a.axes[i].quantizer_step, b.axes[i].quantizer_step);
    ASSERT_EQ(a.axes[i].segments.size(), b.axes[i].segments.size());
    for (std::size_t k = 0; k < a.axes[i].segments.size(); ++k) {
      const auto& s = a.axes[i].segments[k];
      const auto& r = b.axes[i].segments[k];
      EXPECT_EQ(s.start_s, r.start_s);
      EXPECT_EQ(s.end_s, r.end_s);
      EXPECT_EQ(s.coefficients, r.coefficients);  // exact, every bit
      EXPECT_EQ(s.gauss_markov, r.gauss_markov);
      EXPECT_EQ(s.stationary, r.stationary);
      EXPECT_EQ(s.in_burst, r.in_burst);
      EXPECT_EQ(s.vibration_amplitude, r.vibration_amplitude);
      EXPECT_EQ(s.vibration_frequency_hz, r.vibration_frequency_hz);
      ASSERT_EQ(s.expected_adev.size(), r.expected_adev.size());
      for (std::size_t j = 0; j < s.expected_adev.size(); ++j) {
        EXPECT_EQ(s.expected_adev[j].tau_s, r.expected_adev[j].tau_s);
        EXPECT_EQ(s.expected_adev[j].m, r.expected_adev[j].m);
        EXPECT_EQ(s.expected_adev[j].adev, r.expected_adev[j].adev);
        EXPECT_EQ(s.expected_adev[j].quantizer_bound, r.expected_adev[j].quantizer_bound);
      }
    }
  }
  ASSERT_EQ(a.bursts.size(), b.bursts.size());
  for (std::size_t i = 0; i < a.bursts.size(); ++i) {
    EXPECT_EQ(a.bursts[i].start_s, b.bursts[i].start_s);
    EXPECT_EQ(a.bursts[i].end_s, b.bursts[i].end_s);
    EXPECT_EQ(a.bursts[i].frequency_hz, b.bursts[i].frequency_hz);
    EXPECT_EQ(a.bursts[i].amplitude, b.bursts[i].amplitude);
    EXPECT_EQ(a.bursts[i].ramp_s, b.bursts[i].ramp_s);
    EXPECT_EQ(a.bursts[i].axes, b.bursts[i].axes);
  }
}

TEST(TruthJson, RoundTripsBitForBit) {
  const Truth t = sample_truth();
  const RecordFiles record{"csv", "rad/s", {{"x", "data.csv", "rate_x_rad_s"}}};
  const auto back = truth_from_json(truth_to_json(t, &record), "mem");
  expect_equal(t, back.truth);
  ASSERT_TRUE(back.record.has_value());
  EXPECT_EQ(*back.record, record);
  EXPECT_FALSE(truth_from_json(truth_to_json(t), "mem").record.has_value());
}

TEST(TruthJson, HoldsEveryDocumentedKey) {
  const auto j = nlohmann::json::parse(truth_to_json(sample_truth()));
  for (const char* key : {"sample_rate_hz", "duration_s", "seed", "scenario_name", "generator_version",
                          "axes", "bursts", "flicker_method", "axis_correlation"})
    EXPECT_TRUE(j.contains(key)) << key;
  const auto& seg = j["axes"][0]["segments"][0];
  for (const char* key : {"start_s", "end_s", "Q_rad", "N_rad_per_sqrt_s", "B_rad_per_s",
                          "K_rad_per_s_sqrt_s", "R_rad_per_s2", "N_deg_per_sqrt_h", "B_deg_per_h",
                          "K_deg_per_h_sqrt_h", "R_deg_per_h2", "expected_adev"})
    EXPECT_TRUE(seg.contains(key)) << key;
  // Conventional values are the SI ones converted (Table 3 of the seed paper).
  EXPECT_NEAR(seg["N_deg_per_sqrt_h"].get<double>(), 1.72, 1e-12);
  EXPECT_NEAR(seg["B_deg_per_h"].get<double>(), 18.89, 1e-12);
  EXPECT_NEAR(seg["K_deg_per_h_sqrt_h"].get<double>(), 102.28, 1e-11);
  EXPECT_NEAR(seg["R_deg_per_h2"].get<double>(), 60.0, 1e-12);
  const auto& adev = seg["expected_adev"][0];
  for (const char* key : {"tau_s", "m", "adev_rad_per_s"}) EXPECT_TRUE(adev.contains(key)) << key;
  const auto& burst = j["bursts"][0];
  for (const char* key : {"start_s", "end_s", "frequency_hz"}) EXPECT_TRUE(burst.contains(key)) << key;
  EXPECT_TRUE(j["seed"].is_number_unsigned());
  EXPECT_EQ(j["seed"].get<std::uint64_t>(), 18446744073709551615ULL);
}

// An axis with a real quantizer names the approximation its expected ADEV makes (the
// dithered form) and each point its bound (docs/truth-format.md); an axis without one
// has neither key. From the simulator: tactical_grade's self-dithered quantizer (4.2 D of
// white angle noise per sample) is bounded below 1e-100 at every tau.
TEST(TruthJson, QuantizerModelAndBoundOnlyWhereThereIsAQuantizer) {
  const auto j = nlohmann::json::parse(truth_to_json(sample_truth()));
  const auto& axis = j["axes"][0];
  EXPECT_EQ(axis["quantizer_model"], "dithered");
  EXPECT_EQ(axis["quantizer_step_rad"].get<double>(), units::arcsec / 10.0);
  EXPECT_TRUE(axis["segments"][0]["expected_adev"][0].contains("quantizer_bound_rel"));

  Truth plain = sample_truth();
  plain.axes[0].quantizer_step = 0.0;
  const auto p = nlohmann::json::parse(truth_to_json(plain));
  EXPECT_FALSE(p["axes"][0].contains("quantizer_model"));
  EXPECT_FALSE(p["axes"][0].contains("quantizer_step_rad"));
  EXPECT_FALSE(p["axes"][0]["segments"][0]["expected_adev"][0].contains("quantizer_bound_rel"));

  const auto scenario = gyronoise::io::read_scenario_file(fs::path(GYRONOISE_SOURCE_DIR) / "scenarios/tactical_grade.yaml");
  const auto t = nlohmann::json::parse(truth_to_json(gyronoise::simulator::make_truth(scenario)));
  const auto& points = t["axes"][0]["segments"][0]["expected_adev"];
  ASSERT_FALSE(points.empty());
  for (const auto& point : points) {
    EXPECT_GE(point["quantizer_bound_rel"].get<double>(), 0.0);
    EXPECT_LT(point["quantizer_bound_rel"].get<double>(), 1e-100) << point["m"];
  }
}

TEST(TruthJson, OutputIsDeterministic) {
  EXPECT_EQ(truth_to_json(sample_truth()), truth_to_json(sample_truth()));
}

TEST(TruthJson, FileRoundTripIsAtomic) {
  const fs::path dir = fs::temp_directory_path() / ("gyronoise_truth_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path path = dir / "truth.json";
  gyronoise::io::write_truth_json(path, sample_truth());
  expect_equal(sample_truth(), gyronoise::io::read_truth_json(path).truth);
  std::size_t entries = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++entries;
  EXPECT_EQ(entries, 1u) << "no temporary left beside truth.json";
  fs::remove_all(dir);
}

TEST(TruthJson, SimulatorTruthOfThePaperScenarioRoundTrips) {
  const auto scenario = gyronoise::io::read_scenario_file(fs::path(GYRONOISE_SOURCE_DIR) /
                                                          "scenarios/pid_davar_paper_vibration.yaml");
  const Truth t = gyronoise::simulator::make_truth(scenario);
  ASSERT_EQ(t.bursts.size(), 3u);
  EXPECT_EQ(t.scenario_name, "pid_davar_paper_vibration");
  EXPECT_FALSE(t.generator_version.empty());
  expect_equal(t, truth_from_json(truth_to_json(t), "mem").truth);
}

// --- Errors --------------------------------------------------------------------------

std::string edited(const std::function<void(nlohmann::ordered_json&)>& edit) {
  auto j = nlohmann::ordered_json::parse(truth_to_json(sample_truth()));
  edit(j);
  return j.dump(2);
}

std::string error_of(const std::string& text) {
  try {
    truth_from_json(text, "truth.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(TruthJsonErrors, MissingKeyNamesItsPath) {
  const auto msg = error_of(edited([](auto& j) { j["axes"][0]["segments"][1].erase("B_rad_per_s"); }));
  EXPECT_NE(msg.find("/axes/0/segments/1/B_rad_per_s"), std::string::npos) << msg;
  EXPECT_NE(msg.find("missing"), std::string::npos) << msg;
}

TEST(TruthJsonErrors, WrongTypeNamesItsPath) {
  const auto msg = error_of(edited([](auto& j) { j["bursts"][0]["start_s"] = "forty"; }));
  EXPECT_NE(msg.find("/bursts/0/start_s"), std::string::npos) << msg;
}

TEST(TruthJsonErrors, ConventionalValueThatDisagreesWithSi) {
  const auto msg = error_of(edited([](auto& j) { j["axes"][0]["segments"][0]["N_deg_per_sqrt_h"] = 1.8; }));
  EXPECT_NE(msg.find("N_deg_per_sqrt_h"), std::string::npos) << msg;
  EXPECT_NE(msg.find("disagrees"), std::string::npos) << msg;
}

TEST(TruthJsonErrors, UnknownVersionAndSyntaxErrors) {
  EXPECT_NE(error_of(edited([](auto& j) { j["format_version"] = 99; })).find("version"), std::string::npos);
  EXPECT_NE(error_of(edited([](auto& j) { j["format"] = "other"; })).find("format"), std::string::npos);
  // A syntax error names its line: the third line here.
  const auto msg = error_of("{\n  \"format\": \"gyronoise-truth\",\n  \"seed\": ,\n}");
  EXPECT_NE(msg.find("truth.json:3"), std::string::npos) << msg;
}

}  // namespace
