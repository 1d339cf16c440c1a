// `gyronoise fit BAG --axis all --kalibr imu.yaml`: the complete Kalibr / OpenVINS
// imu.yaml of a ROS 1 bag written through rosbag (tests/io/ros_bag_writers.hpp).
//
// The bag holds Kalibr's own noise model on each of its six axes (white noise of
// density N plus a bias random walk of strength K, discretised as that model is:
// sample = b + N / sqrt(tau0) w, b += K sqrt(tau0) v; docs/units.md "Kalibr's imu.yaml"),
// with a different N and K per axis so that the largest axis of each field is known.
// The record is 2000 s at 100 Hz: the crossover of N and K, tau = sqrt(3) N / K, lies
// at 10-40 s, so both are resolved on every axis.
#include <gtest/gtest.h>

#include <boost/random/mersenne_twister.hpp>
#include <boost/random/normal_distribution.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include "cli/cli_support.hpp"
#include "io/ros_bag_writers.hpp"

namespace {

namespace fs = std::filesystem;
using gyronoise::test::CliRun;
using gyronoise::test::shell_quote;
using gyronoise::test::slurp;

constexpr double kRateHz = 100.0;
constexpr const char* kAxes[6] = {"gx", "gy", "gz", "ax", "ay", "az"};
// N (rad/sqrt(s), m/s/sqrt(s)) and K (rad/s^1.5, m/s^2.5) of each axis. Largest: gyro N
// gy, gyro K gx, accelerometer N ay, accelerometer K az (each 25 % or more above the
// next, far beyond the fit's few-percent intervals on this record).
constexpr double kN[6] = {1.0e-3, 1.5e-3, 1.2e-3, 2.0e-3, 3.0e-3, 2.4e-3};
constexpr double kK[6] = {1.5e-4, 1.0e-4, 0.7e-4, 1.6e-4, 2.0e-4, 3.2e-4};

/// Kalibr's discrete model on each axis, seeded (Boost.Random: the same bits everywhere).
gyronoise::test::ImuSeries kalibr_model_series(std::size_t n, std::uint32_t seed, bool with_random_walk = true) {
  boost::random::mt19937 engine(seed);
  boost::random::normal_distribution<double> normal(0.0, 1.0);
  gyronoise::test::ImuSeries s;
  s.stamp_ns.resize(n);
  s.receive_ns.resize(n);
  const std::int64_t t0 = 1'700'000'000'000'000'000LL;
  const std::int64_t step_ns = 10'000'000;  // 100 Hz, exact in ns
  for (std::size_t i = 0; i < n; ++i) {
    s.stamp_ns[i] = t0 + static_cast<std::int64_t>(i) * step_ns;
    s.receive_ns[i] = s.stamp_ns[i] + 200'000;
  }
  const double tau0 = 1.0 / kRateHz;
  for (std::size_t k = 0; k < 6; ++k) {
    auto& v = s.values[k];
    v.resize(n);
    double bias = k == 5 ? 9.80665 : 0.0;  // gravity on z: a constant the AVAR never sees
    for (std::size_t i = 0; i < n; ++i) {
      v[i] = bias + kN[k] / std::sqrt(tau0) * normal(engine);
      if (with_random_walk) bias += kK[k] * std::sqrt(tau0) * normal(engine);
    }
  }
  return s;
}

class KalibrBagCli : public gyronoise::test::ScratchDirTest {
 protected:
  CliRun run(const std::string& args) const {
    return gyronoise::test::run_shell(shell_quote(GYRONOISE_CLI) + " " + args, dir_);
  }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  std::string write_bag(const gyronoise::test::ImuSeries& s, const std::string& name = "static.bag") const {
    gyronoise::test::write_ros1_bag(path(name), s);
    return path(name);
  }
  /// Axis k of the series as a one-column CSV record (17 digits: the same doubles).
  std::string write_csv(const gyronoise::test::ImuSeries& s, std::size_t k) const {
    const std::string p = path(std::string(kAxes[k]) + ".csv");
    std::FILE* f = std::fopen(p.c_str(), "w");
    std::fprintf(f, "%s\n", kAxes[k]);
    for (double v : s.values[k]) std::fprintf(f, "%.17g\n", v);
    std::fclose(f);
    return p;
  }
};

const nlohmann::json& axis_json(const nlohmann::json& j, const std::string& axis) {
  for (const auto& a : j["axes"])
    if (a["axis"] == axis) return a;
  ADD_FAILURE() << "no axis " << axis;
  return j;
}

}  // namespace

TEST_F(KalibrBagCli, CompleteImuYamlOfABag) {
  const std::string bag = write_bag(kalibr_model_series(200'000, 7));
  const CliRun r = run("fit " + shell_quote(bag) + " --topic /imu0 --axis all --output json -o " +
                       shell_quote(path("fit.json")) + " --kalibr " + shell_quote(path("imu.yaml")));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(slurp(path("fit.json")));
  const std::string text = slurp(path("imu.yaml"));
  const YAML::Node y = YAML::Load(text);
  ASSERT_EQ(j["axes"].size(), 6u);
  EXPECT_EQ(j["topic"], "/imu0");
  EXPECT_EQ(j["format"], "ros1");
  EXPECT_EQ(j["stamps"]["messages"], 200'000);

  // Every axis: its sensor, its units, and N and K near the truth. The tolerance is 4
  // of the fit's own standard errors (se from its 95 % Wald interval, half-width / 1.96):
  // 12 checks at 4 sigma fail by chance with probability about 1e-3, and the seed is fixed.
  for (std::size_t k = 0; k < 6; ++k) {
    const auto& a = axis_json(j, kAxes[k]);
    const bool accel = k >= 3;
    EXPECT_EQ(a["sensor"], accel ? "accelerometer" : "gyro") << kAxes[k];
    EXPECT_EQ(a["coefficients"]["N"]["si_unit"], accel ? "m/s/sqrt(s)" : "rad/sqrt(s)");
    EXPECT_EQ(a["coefficients"]["K"]["si_unit"], accel ? "m/s^2.5" : "rad/s^1.5");
    EXPECT_EQ(a["coefficients"]["N"]["unit"], accel ? "m/s/sqrt(h)" : "deg/sqrt(h)");
    for (const auto& [term, truth] : {std::pair{"N", kN[k]}, std::pair{"K", kK[k]}}) {
      const auto& c = a["coefficients"][term];
      ASSERT_TRUE(c["fitted"].get<bool>()) << kAxes[k] << " " << term;
      EXPECT_TRUE(c["resolved"].get<bool>()) << kAxes[k] << " " << term;
      const double se = (c["si_ci_high"].get<double>() - c["si_ci_low"].get<double>()) / (2 * 1.96);
      EXPECT_NEAR(c["si_value"].get<double>(), truth, 4 * se) << kAxes[k] << " " << term;
    }
  }

  // The file: the six fields, each the largest axis's SI value (10 significant digits).
  const struct {
    const char* field;
    const char* axis;
    const char* term;
  } expected[] = {{"accelerometer_noise_density", "ay", "N"},
                  {"accelerometer_random_walk", "az", "K"},
                  {"gyroscope_noise_density", "gy", "N"},
                  {"gyroscope_random_walk", "gx", "K"}};
  for (const auto& e : expected) {
    const double fitted = axis_json(j, e.axis)["coefficients"][e.term]["si_value"].get<double>();
    EXPECT_NEAR(y[e.field].as<double>() / fitted, 1.0, 1e-9) << e.field;
    EXPECT_EQ(j["kalibr"][e.field]["axis"], e.axis) << e.field;
    EXPECT_NE(text.find(std::string("# ") + e.field + " = " + e.term + " of " + e.axis + ", the largest of"),
              std::string::npos)
        << text;
  }
  EXPECT_EQ(y["rostopic"].as<std::string>(), "/imu0");
  EXPECT_DOUBLE_EQ(y["update_rate"].as<double>(), kRateHz);
  EXPECT_EQ(y.size(), 6u);
  EXPECT_EQ(text.find("INFLATED"), std::string::npos);  // off by default

  // Inflated: the random walks times F, the densities as they were, F named.
  const CliRun inflated = run("fit " + shell_quote(bag) + " --axis all --kalibr " + shell_quote(path("imu10.yaml")) +
                              " --random-walk-inflation 10 -o " + shell_quote(path("table.txt")));
  ASSERT_EQ(inflated.exit_code, 0) << inflated.err;
  const std::string text10 = slurp(path("imu10.yaml"));
  const YAML::Node y10 = YAML::Load(text10);
  for (const char* f : {"accelerometer_random_walk", "gyroscope_random_walk"})
    EXPECT_NEAR(y10[f].as<double>() / y[f].as<double>(), 10.0, 1e-8) << f;
  for (const char* f : {"accelerometer_noise_density", "gyroscope_noise_density"})
    EXPECT_EQ(y10[f].as<double>(), y[f].as<double>()) << f;
  EXPECT_NE(text10.find("multiplied by --random-walk-inflation 10"), std::string::npos) << text10;
  // The table names every axis and the accelerometer's units.
  const std::string table = slurp(path("table.txt"));
  EXPECT_NE(table.find("# ==== axis az (accelerometer)"), std::string::npos) << table;
  EXPECT_NE(table.find("m/s/sqrt(h)"), std::string::npos) << table;
}

TEST_F(KalibrBagCli, AnAxisOfABagFitsAsTheSameSamplesFromCsv) {
  // The fit of a bag's axis is the fit of its samples: ay from the bag and from a CSV of
  // the same doubles give the same coefficients to the last bit (the accelerometer
  // record in m/s^2 through the same SI fit as a gyro's).
  const auto series = kalibr_model_series(60'000, 11);
  const std::string bag = write_bag(series);
  const std::string csv = write_csv(series, 4);
  const CliRun from_bag = run("fit " + shell_quote(bag) + " --axis ay --output json");
  const CliRun from_csv = run("fit " + shell_quote(csv) + " --rate 100 --units m/s^2 --output json");
  ASSERT_EQ(from_bag.exit_code, 0) << from_bag.err;
  ASSERT_EQ(from_csv.exit_code, 0) << from_csv.err;
  const auto b = nlohmann::json::parse(from_bag.out)["axes"][0];
  const auto c = nlohmann::json::parse(from_csv.out);
  EXPECT_EQ(c["sensor"], "accelerometer");
  EXPECT_EQ(b["coefficients"], c["coefficients"]);
  EXPECT_EQ(b["quality"], c["quality"]);
}

TEST_F(KalibrBagCli, AMissingRandomWalkIsRefusedNamingTheAxisAndNothingIsWritten) {
  // White noise only, 60 s: the automatic selection keeps no K on any axis, and the
  // file cannot have its random walks: exit 1, the axis and field named, no file.
  const std::string bag = write_bag(kalibr_model_series(6'000, 3, false));
  for (const std::string extra : {"", " --kalibr-allow-unresolved"}) {
    const CliRun r = run("fit " + shell_quote(bag) + " --axis all --kalibr " + shell_quote(path("imu.yaml")) +
                         " -o " + shell_quote(path("fit.txt")) + extra);
    EXPECT_EQ(r.exit_code, 1) << r.err;
    EXPECT_NE(r.err.find("static.bag"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("K (accelerometer_random_walk)"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("--terms"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(path("imu.yaml")));
    EXPECT_FALSE(fs::exists(path("fit.txt")));
  }
}

TEST_F(KalibrBagCli, OptionRules) {
  const std::string bag = write_bag(kalibr_model_series(3'000, 5));
  // The inflation is checked as typed (exit 2): at least 1, at most 1000, with --kalibr.
  for (const char* bad : {"0.5", "0", "-1", "nan", "1e4"}) {
    const CliRun r = run("fit " + shell_quote(bag) + " --kalibr " + shell_quote(path("a.yaml")) +
                         " --random-walk-inflation " + bad);
    EXPECT_EQ(r.exit_code, 2) << bad << ": " << r.err;
    EXPECT_NE(r.err.find("--random-walk-inflation"), std::string::npos) << r.err;
  }
  EXPECT_EQ(run("fit " + shell_quote(bag) + " --random-walk-inflation 10").exit_code, 2);
  // One picture draws one axis: several are refused before anything is fitted (exit 1).
  const CliRun plot = run("fit " + shell_quote(bag) + " --axis gyro --plot " + shell_quote(path("p.png")));
  EXPECT_EQ(plot.exit_code, 1) << plot.err;
  EXPECT_NE(plot.err.find("--plot draws one axis"), std::string::npos) << plot.err;
  EXPECT_FALSE(fs::exists(path("p.png")));
  // The fit picture draws a gyro's angular rates: an accelerometer axis is refused.
  const CliRun accel = run("fit " + shell_quote(bag) + " --axis az --plot " + shell_quote(path("p.png")));
  EXPECT_EQ(accel.exit_code, 1) << accel.err;
  EXPECT_NE(accel.err.find("accelerometer's is not drawn"), std::string::npos) << accel.err;
  EXPECT_FALSE(fs::exists(path("p.png")));
}
