// The complete Kalibr / OpenVINS imu.yaml of six axes (io/fit_output.hpp): the four
// numbers in Kalibr's units, the largest axis chosen and named, the unresolved rule per
// number, the random-walk inflation named in the comment; the accelerometer's units
// in the fit's JSON and table; and the fit of a simulated acceleration record.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include "gyronoise/analysis/allan.hpp"
#include "gyronoise/analysis/fit.hpp"
#include "gyronoise/analysis/phase.hpp"
#include "gyronoise/core/coefficients.hpp"
#include "gyronoise/core/error.hpp"
#include "gyronoise/io/curve_reader.hpp"
#include "gyronoise/io/fit_output.hpp"
#include "gyronoise/simulator/simulate.hpp"

using namespace gyronoise;

namespace {

/// An axis with N and K fitted with 10 % intervals, z 12 (resolved), B fitted.
io::AxisFit axis(const std::string& name, SensorKind sensor, double n, double k) {
  io::AxisFit a;
  a.axis = name;
  io::FitReport& r = a.report;
  r.source = "static.bag";
  r.sensor = sensor;
  r.points = 3;
  r.n_phase_points = 2'160'001;
  r.sample_interval_s = 0.005;
  r.taus_s = {0.005, 0.01, 0.02};
  analysis::FitResult& f = r.result;
  f.method = analysis::FitMethod::ceres;
  f.confidence = 0.95;
  for (auto t : kAllTerms) f.terms[static_cast<std::size_t>(t)].term = t;
  auto set = [&](NoiseTerm t, double v) {
    auto& e = f.terms[static_cast<std::size_t>(t)];
    e.fitted = true;
    e.value = v;
    e.ci_low = 0.9 * v;
    e.ci_high = 1.1 * v;
    e.has_interval = true;
    e.z_score = 12.0;
  };
  set(NoiseTerm::N, n);
  set(NoiseTerm::K, k);
  set(NoiseTerm::B, 3.0 * n);
  f.chi2 = 1.0;
  f.degrees_of_freedom = 1;
  f.chi2_per_dof = 1.0;
  f.chi2_expected = 1.0;
  f.p_value = 0.3;
  f.residuals = {0.0, 0.0, 0.0};
  return a;
}

/// Six axes: gyro N 1.0..1.2e-4 rad/sqrt(s), K 2.0..2.3e-6 rad/s^1.5 (gz, gy largest);
/// accelerometer N 1.5..1.9e-3 m/s/sqrt(s) (ay largest), K 4.0..4.4e-5 m/s^2.5 (az).
std::vector<io::AxisFit> six_axes() {
  return {axis("gx", SensorKind::gyro, 1.0e-4, 2.0e-6),          axis("gy", SensorKind::gyro, 1.1e-4, 2.3e-6),
          axis("gz", SensorKind::gyro, 1.2e-4, 2.1e-6),          axis("ax", SensorKind::accelerometer, 1.5e-3, 4.0e-5),
          axis("ay", SensorKind::accelerometer, 1.9e-3, 4.1e-5), axis("az", SensorKind::accelerometer, 1.7e-3, 4.4e-5)};
}

io::KalibrImuOptions options() { return {.rostopic = "/imu0"}; }

analysis::TermEstimate& term(io::AxisFit& a, NoiseTerm t) { return a.report.result.terms[static_cast<std::size_t>(t)]; }

void make_unresolved(io::AxisFit& a, NoiseTerm t, double upper_bound) {
  auto& e = term(a, t);
  e.resolved = false;
  e.z_score = 1.2;
  e.ci_low = 0.0;
  e.ci_high = upper_bound;
}

}  // namespace

TEST(KalibrImu, WritesTheSixFieldsWithTheLargestAxis) {
  // Kalibr reads noise densities in unit/sqrt(Hz) and random walks in unit/s/sqrt(Hz):
  // numerically N and K in SI (docs/units.md), so the written numbers are the largest
  // axes' SI values themselves.
  const auto axes = six_axes();
  const std::string text = io::kalibr_imu_yaml(axes, options());
  const YAML::Node y = YAML::Load(text);
  EXPECT_DOUBLE_EQ(y["accelerometer_noise_density"].as<double>(), 1.9e-3);  // ay
  EXPECT_DOUBLE_EQ(y["accelerometer_random_walk"].as<double>(), 4.4e-5);    // az
  EXPECT_DOUBLE_EQ(y["gyroscope_noise_density"].as<double>(), 1.2e-4);      // gz
  EXPECT_DOUBLE_EQ(y["gyroscope_random_walk"].as<double>(), 2.3e-6);        // gy
  EXPECT_EQ(y["rostopic"].as<std::string>(), "/imu0");
  EXPECT_DOUBLE_EQ(y["update_rate"].as<double>(), 200.0);  // 1 / 0.005 s
  EXPECT_EQ(y.size(), 6u);
  // The choice is stated with every axis's value.
  EXPECT_NE(text.find("# accelerometer_noise_density = N of ay, the largest of ax 0.0015, ay 0.0019, az 0.0017 "
                      "m/s^2/sqrt(Hz)"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("gyroscope_random_walk = K of gy"), std::string::npos) << text;
  EXPECT_NE(text.find("m/s^3/sqrt(Hz)"), std::string::npos);
  EXPECT_NE(text.find("rad/s^2/sqrt(Hz)"), std::string::npos);
  EXPECT_EQ(text.find("INFLATED"), std::string::npos);  // off by default

  // The field order is Kalibr's: accelerometer, gyroscope, rostopic, update_rate.
  std::vector<std::string> keys;
  for (const auto& kv : y) keys.push_back(kv.first.as<std::string>());
  const std::vector<std::string> expected{"accelerometer_noise_density", "accelerometer_random_walk",
                                          "gyroscope_noise_density",     "gyroscope_random_walk",
                                          "rostopic",                    "update_rate"};
  EXPECT_EQ(keys, expected);
}

TEST(KalibrImu, TheGivenRateWins) {
  auto o = options();
  o.update_rate_hz = 199.5;
  EXPECT_DOUBLE_EQ(YAML::Load(io::kalibr_imu_yaml(six_axes(), o))["update_rate"].as<double>(), 199.5);
}

TEST(KalibrImu, InflationMultipliesTheRandomWalksOnlyAndIsNamed) {
  auto o = options();
  o.random_walk_inflation = 10.0;
  const std::string text = io::kalibr_imu_yaml(six_axes(), o);
  const YAML::Node y = YAML::Load(text);
  EXPECT_DOUBLE_EQ(y["accelerometer_random_walk"].as<double>(), 4.4e-4);
  EXPECT_DOUBLE_EQ(y["gyroscope_random_walk"].as<double>(), 2.3e-5);
  EXPECT_DOUBLE_EQ(y["accelerometer_noise_density"].as<double>(), 1.9e-3);  // not inflated
  EXPECT_DOUBLE_EQ(y["gyroscope_noise_density"].as<double>(), 1.2e-4);
  EXPECT_NE(text.find("INFLATED: multiplied by --random-walk-inflation 10"), std::string::npos) << text;
  EXPECT_NE(text.find("accelerometer_random_walk = 4.4e-05 m/s^3/sqrt(Hz)"), std::string::npos) << text;  // measured
  // Out of range: below 1 would deflate; refused naming the option.
  for (double bad : {0.5, 0.0, -2.0, 1e9}) {
    o.random_walk_inflation = bad;
    EXPECT_THROW((void)io::kalibr_imu_yaml(six_axes(), o), InputError) << bad;
  }
}

TEST(KalibrImu, AnUnresolvedAxisRefusesUnlessItCannotBeTheLargest) {
  // az's accelerometer K is unresolved with an upper bound 9e-5 above the largest
  // resolved axis (ay 4.1e-5 after az is out): the largest is not known, refused.
  auto axes = six_axes();
  make_unresolved(axes[5], NoiseTerm::K, 9e-5);
  try {
    (void)io::kalibr_imu_yaml(axes, options());
    FAIL() << "not refused";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("az K (accelerometer_random_walk)"), std::string::npos) << what;
    EXPECT_NE(what.find("static.bag"), std::string::npos) << what;
    EXPECT_NE(what.find("acceleration random walk"), std::string::npos) << what;
    EXPECT_NE(what.find("--kalibr-allow-unresolved"), std::string::npos) << what;
    EXPECT_NE(what.find("m/s/h/sqrt(h)"), std::string::npos) << what;  // the conventional unit
  }
  // Allowed, its bound competes and wins, marked in the comment and the JSON.
  auto o = options();
  o.unresolved = io::UnresolvedKalibr::upper_bound;
  const std::string text = io::kalibr_imu_yaml(axes, o);
  EXPECT_DOUBLE_EQ(YAML::Load(text)["accelerometer_random_walk"].as<double>(), 9e-5);
  EXPECT_NE(text.find("# accelerometer_random_walk is NOT an estimate: K of az"), std::string::npos) << text;
  const auto fields = io::kalibr_fields(axes, o);
  ASSERT_EQ(fields.size(), 4u);
  EXPECT_EQ(fields[1].axis, "az");
  EXPECT_TRUE(fields[1].upper_bound);

  // An unresolved axis whose bound is below a resolved axis's estimate cannot be the
  // largest: the file is written from the resolved axes, no flag needed.
  axes = six_axes();
  make_unresolved(axes[0], NoiseTerm::N, 1.05e-4);  // gx: bound below gz's 1.2e-4
  const YAML::Node y = YAML::Load(io::kalibr_imu_yaml(axes, options()));
  EXPECT_DOUBLE_EQ(y["gyroscope_noise_density"].as<double>(), 1.2e-4);

  // Each of the four numbers keeps the rule: a single unresolved axis of a sensor refuses.
  for (std::size_t i : {0u, 3u})
    for (NoiseTerm t : {NoiseTerm::N, NoiseTerm::K}) {
      auto one = six_axes();
      for (std::size_t j = i; j < i + 3; ++j) make_unresolved(one[j], t, 0.5 * term(one[j], t).value);
      EXPECT_THROW((void)io::kalibr_imu_yaml(one, options()), InputError) << i << " " << symbol(t);
    }
}

TEST(KalibrImu, AnUnfittedCoefficientIsRefusedNamingTheAxis) {
  auto axes = six_axes();
  term(axes[1], NoiseTerm::K).fitted = false;
  try {
    (void)io::kalibr_imu_yaml(axes, options());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("gy K (gyroscope_random_walk)"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("--terms"), std::string::npos) << e.what();
  }
}

TEST(KalibrImu, OnlyGyroAxesGiveTheGyroFieldsAndSaySo) {
  auto axes = six_axes();
  axes.resize(3);
  const std::string text = io::kalibr_imu_yaml(axes, options());
  const YAML::Node y = YAML::Load(text);
  EXPECT_FALSE(y["accelerometer_noise_density"]);
  EXPECT_DOUBLE_EQ(y["gyroscope_noise_density"].as<double>(), 1.2e-4);
  EXPECT_NE(text.find("No accelerometer axis was fitted"), std::string::npos) << text;
}

TEST(KalibrImu, AxesJsonNamesAccelerometerUnitsAndTheChoice) {
  auto o = options();
  o.random_walk_inflation = 2.0;
  const auto axes = six_axes();
  const auto fields = io::kalibr_fields(axes, o);
  const auto j = nlohmann::json::parse(io::format_axes_fit_json(axes, {.source = "static.bag", .format = "ros1", .topic = "/imu0"}, &fields));
  EXPECT_EQ(j["topic"], "/imu0");
  EXPECT_EQ(j["format"], "ros1");
  ASSERT_EQ(j["axes"].size(), 6u);
  EXPECT_EQ(j["axes"][2]["topic"], "/imu0");
  const auto& ax = j["axes"][3];
  EXPECT_EQ(ax["axis"], "ax");
  EXPECT_EQ(ax["sensor"], "accelerometer");
  EXPECT_EQ(ax["coefficients"]["N"]["unit"], "m/s/sqrt(h)");
  EXPECT_EQ(ax["coefficients"]["N"]["si_unit"], "m/s/sqrt(s)");
  // 1.5e-3 m/s/sqrt(s) * 60 sqrt(s)/sqrt(h) = 0.09 m/s/sqrt(h)
  EXPECT_DOUBLE_EQ(ax["coefficients"]["N"]["value"].get<double>(), 0.09);
  EXPECT_EQ(ax["coefficients"]["B"]["unit"], "mg");
  EXPECT_EQ(ax["coefficients"]["K"]["unit"], "m/s/h/sqrt(h)");
  EXPECT_EQ(j["axes"][0]["coefficients"]["N"]["unit"], "deg/sqrt(h)");
  const auto& k = j["kalibr"]["gyroscope_random_walk"];
  EXPECT_EQ(k["axis"], "gy");
  EXPECT_DOUBLE_EQ(k["estimate_si"].get<double>(), 2.3e-6);
  EXPECT_DOUBLE_EQ(k["value"].get<double>(), 4.6e-6);
  EXPECT_EQ(k["inflation"], 2.0);
  EXPECT_EQ(k["candidates"].size(), 3u);
  EXPECT_DOUBLE_EQ(k["candidates"][1]["ci_high"].get<double>(), 1.1 * 2.3e-6);
  EXPECT_EQ(j["kalibr"]["gyroscope_noise_density"]["inflation"], 1.0);
}

TEST(KalibrImu, AccelerometerTableNamesItsUnits) {
  const auto axes = six_axes();
  const std::string t = io::format_axes_fit_table(axes, {.source = "static.bag", .format = "ros1", .topic = "/imu0"});
  EXPECT_NE(t.find("# ==== axis ay (accelerometer)"), std::string::npos) << t;
  EXPECT_NE(t.find("# gyronoise fit: static.bag (ros1 bag), topic /imu0"), std::string::npos) << t;
  EXPECT_NE(t.find("m/s/sqrt(h)"), std::string::npos);
  EXPECT_NE(t.find("mg"), std::string::npos);
  EXPECT_NE(t.find("m/s^2.5"), std::string::npos);
  EXPECT_NE(t.find("# ==== axis gx (gyro)"), std::string::npos);
}

TEST(KalibrImu, OneGyroRecordKeepsItsFileAndInflationIsNamedThere) {
  // The gyro-only file of one record: inflation 1 is the default file exactly.
  const io::AxisFit gx = axis("gx", SensorKind::gyro, 5e-4, 2e-5);
  EXPECT_EQ(io::kalibr_yaml(gx.report), io::kalibr_yaml(gx.report, io::UnresolvedKalibr::refuse, 1.0));
  const std::string inflated = io::kalibr_yaml(gx.report, io::UnresolvedKalibr::refuse, 10.0);
  EXPECT_DOUBLE_EQ(YAML::Load(inflated)["gyroscope_random_walk"].as<double>(), 2e-4);
  EXPECT_DOUBLE_EQ(YAML::Load(inflated)["gyroscope_noise_density"].as<double>(), 5e-4);
  EXPECT_NE(inflated.find("--random-walk-inflation 10"), std::string::npos) << inflated;
}

TEST(KalibrImu, SimulatedAccelerationRecordFitsInSiAndReportsAccelerometerUnits) {
  // The simulator is unit-agnostic: its rate noise in SI, called m/s^2, is an
  // accelerometer's record with N in m/s/sqrt(s), B in m/s^2, K in m/s^2.5. 4000 s at
  // 100 Hz: the N/B/K crossovers (N^2/tau = (0.664 B)^2 at 36 s, K^2 tau/3 = (0.664 B)^2
  // at 33 s... B's plateau spans roughly 10..300 s) all lie inside the record.
  namespace sim = gyronoise::simulator;
  sim::Scenario s;
  s.sample_rate_hz = 100.0;
  s.duration_s = 4000.0;
  s.seed = 2026;
  s.axes[0].name = "ax";
  s.axes[0].coefficients = {.N = 2e-3, .B = 5e-4, .K = 3e-5};
  const sim::SimulationResult run = sim::simulate(s);
  TimeSeries accel = run.axes[0];
  accel.unit = units::find_unit("m/s^2");
  analysis::AllanOptions ao;
  const auto fit_of = [&](const TimeSeries& series) {
    const std::vector<double> phase = analysis::record_phase(series, "simulated");
    const analysis::AllanCurve curve =
        analysis::allan(analysis::Estimator::oadev, phase, series.sample_interval_s, series.rate_unit(), ao);
    const analysis::FitInput input = analysis::fit_input(curve);
    analysis::FitOptions fo;
    fo.terms = std::vector{NoiseTerm::N, NoiseTerm::B, NoiseTerm::K};
    return std::pair{input, analysis::fit_record(input, phase, fo)};
  };
  const auto [input, result] = fit_of(accel);
  EXPECT_EQ(input.sensor, SensorKind::accelerometer);
  // The same samples called rad/s fit to the same numbers, bit for bit: the fit is the
  // one SI computation for both sensors.
  const auto [gyro_input, gyro_result] = fit_of(run.axes[0]);
  EXPECT_EQ(gyro_input.sensor, SensorKind::gyro);
  for (auto t : {NoiseTerm::N, NoiseTerm::B, NoiseTerm::K}) {
    EXPECT_EQ(result[t].value, gyro_result[t].value) << symbol(t);
    EXPECT_EQ(result[t].ci_high, gyro_result[t].ci_high) << symbol(t);
  }
  // Recovered: each truth within 1.5 half-widths of its 95 % interval (about 2.9 of the
  // fit's standard errors; three terms miss by chance with probability about 1 %, and
  // the seed is fixed).
  for (auto t : {NoiseTerm::N, NoiseTerm::B, NoiseTerm::K}) {
    const auto& e = result[t];
    ASSERT_TRUE(e.fitted && e.has_interval) << symbol(t);
    const double half = 0.5 * (e.ci_high - e.ci_low);
    EXPECT_NEAR(e.value, s.axes[0].coefficients[t], 1.5 * half) << symbol(t);
  }
  // The report names the accelerometer's units: N in m/s/sqrt(h) (x 60), B in mg.
  io::FitReport report;
  report.source = "simulated";
  report.sensor = input.sensor;
  report.result = result;
  const auto j = nlohmann::json::parse(io::format_fit_json(report));
  EXPECT_EQ(j["sensor"], "accelerometer");
  EXPECT_EQ(j["coefficients"]["N"]["unit"], "m/s/sqrt(h)");
  EXPECT_DOUBLE_EQ(j["coefficients"]["N"]["value"].get<double>(), 60.0 * result[NoiseTerm::N].value);
  EXPECT_EQ(j["coefficients"]["B"]["unit"], "mg");
  EXPECT_DOUBLE_EQ(j["coefficients"]["B"]["value"].get<double>(), result[NoiseTerm::B].value / 9.80665e-3);
  EXPECT_EQ(j["coefficients"]["K"]["si_unit"], "m/s^2.5");
  // Dimensionless data has no sensor: refused, naming the unit.
  TimeSeries fractional = run.axes[0];
  fractional.unit = units::find_unit("1");
  const std::vector<double> phase = analysis::record_phase(fractional, "x");
  EXPECT_THROW((void)analysis::fit_input(analysis::allan(analysis::Estimator::oadev, phase, 0.01, fractional.rate_unit(), ao)),
               InputError);
}

TEST(KalibrImu, CurveFileInAccelerationUnitsIsAnAccelerometerCurve) {
  // A curve file's deviation in mg: converted to m/s^2 (x 9.80665e-3) and marked as an
  // accelerometer's; in deg/h it stays a gyro's; a velocity is not a deviation unit.
  const std::string text = "tau_s,deviation,n\n0.01,2.0,1000\n0.02,1.5,998\n";
  io::CurveReadOptions o;
  o.unit = "mg";
  const io::CurveFile accel = io::parse_curve_text(text, "curve.csv", o);
  EXPECT_EQ(accel.input.sensor, SensorKind::accelerometer);
  EXPECT_DOUBLE_EQ(accel.input.points[0].deviation, 2.0 * 9.80665e-3);
  o.unit = "deg/h";
  EXPECT_EQ(io::parse_curve_text(text, "curve.csv", o).input.sensor, SensorKind::gyro);
  const std::string in_header = "tau_s,deviation [m/s^2],n\n0.01,2.0,1000\n0.02,1.5,998\n";
  EXPECT_EQ(io::parse_curve_text(in_header, "curve.csv").input.sensor, SensorKind::accelerometer);
  const std::string velocity = "tau_s,deviation [m/s],n\n0.01,2.0,1000\n0.02,1.5,998\n";
  EXPECT_THROW((void)io::parse_curve_text(velocity, "curve.csv"), InputError);
}
