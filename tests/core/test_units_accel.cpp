// The accelerometer's units (docs/units.md, "Accelerometers"): each conventional unit
// against its definition, every alias, the integrated (velocity) unit, and the gyro
// table left as it was; then the coefficients' units and names per sensor kind.
#include <gtest/gtest.h>

#include <string>
#include <string_view>
#include <vector>

#include "gyronoise/core/coefficients.hpp"
#include "gyronoise/core/error.hpp"
#include "gyronoise/core/units.hpp"

using namespace gyronoise;
using namespace gyronoise::units;

namespace {
constexpr double kG = 9.80665;  // standard gravity, m/s^2 (stated in units.hpp)
double conv(double v, const char* from, const char* to) { return convert(v, find_unit(from), find_unit(to)); }
}  // namespace

TEST(UnitsAccel, StandardGravityIsTheConventionalValue) {
  EXPECT_EQ(standard_gravity, 9.80665);
  EXPECT_DOUBLE_EQ(conv(1.0, "g", "m/s^2"), kG);
  EXPECT_DOUBLE_EQ(conv(1.0, "mg", "m/s^2"), 1e-3 * kG);
  EXPECT_DOUBLE_EQ(conv(1.0, "ug", "m/s^2"), 1e-6 * kG);
  EXPECT_DOUBLE_EQ(conv(1000.0, "ug", "mg"), 1.0);
  EXPECT_DOUBLE_EQ(conv(3600.0, "m/s/h", "m/s^2"), 1.0);
}

TEST(UnitsAccel, VelocityRandomWalkByHand) {
  // 1 ug/sqrt(Hz) = 9.80665e-6 m/s^2 * sqrt(s) = 9.80665e-6 m/s/sqrt(s); one sqrt(h) is
  // 60 sqrt(s), so in m/s/sqrt(h) it is 9.80665e-6 * 60 = 5.88399e-4.
  EXPECT_DOUBLE_EQ(conv(1.0, "ug/sqrt(Hz)", "m/s/sqrt(s)"), 9.80665e-6);
  EXPECT_DOUBLE_EQ(conv(1.0, "ug/sqrt(Hz)", "m/s/sqrt(h)"), 5.88399e-4);
  EXPECT_DOUBLE_EQ(conv(100.0, "ug/sqrt(Hz)", "m/s/sqrt(h)"), 0.0588399);
  // Back: 1 m/s/sqrt(h) = 1/60 m/s/sqrt(s) = 1 / 5.88399e-4 ug/sqrt(Hz) = 1699.527...
  EXPECT_DOUBLE_EQ(conv(1.0, "m/s/sqrt(h)", "ug/sqrt(Hz)"), 1.0 / 60.0 / 9.80665e-6);
  EXPECT_NEAR(conv(1.0, "m/s/sqrt(h)", "ug/sqrt(Hz)"), 1699.527, 5e-4);
  // m/s^2/sqrt(Hz) is m/s/sqrt(s) numerically (the same SI dimension), mg/sqrt(Hz) 1000 ug/sqrt(Hz).
  EXPECT_EQ(conv(0.0123, "m/s^2/sqrt(Hz)", "m/s/sqrt(s)"), 0.0123);
  EXPECT_DOUBLE_EQ(conv(1.0, "mg/sqrt(Hz)", "ug/sqrt(Hz)"), 1000.0);
}

TEST(UnitsAccel, AccelerationRandomWalkAndRampByHand) {
  // 1 m/s/h/sqrt(h) = 1 m/s / 3600 s / 60 sqrt(s) = 1/216000 m/s^2.5.
  EXPECT_DOUBLE_EQ(conv(1.0, "m/s/h/sqrt(h)", "m/s^2.5"), 1.0 / 216000.0);
  EXPECT_EQ(conv(0.5, "m/s^3/sqrt(Hz)", "m/s^2.5"), 0.5);
  EXPECT_DOUBLE_EQ(conv(1.0, "ug/sqrt(s)", "m/s^2.5"), 1e-6 * kG);
  // 1 m/s/h^2 = 1 / 3600^2 m/s^3.
  EXPECT_DOUBLE_EQ(conv(1.0, "m/s/h^2", "m/s^3"), 1.0 / (3600.0 * 3600.0));
}

TEST(UnitsAccel, EveryAliasIsFoundWithItsDimension) {
  const struct {
    std::string_view alias, canonical;
    Dimension dimension;
  } cases[] = {
      {"m/s", "m/s", Dimension::velocity},
      {"m/s^2", "m/s^2", Dimension::acceleration},
      {"m/s2", "m/s^2", Dimension::acceleration},
      {"m/s/s", "m/s^2", Dimension::acceleration},
      {"mps2", "m/s^2", Dimension::acceleration},
      {"g", "g", Dimension::acceleration},
      {"mg", "mg", Dimension::acceleration},
      {"ug", "ug", Dimension::acceleration},
      {"m/s/h", "m/s/h", Dimension::acceleration},
      {"m/s/sqrt(s)", "m/s/sqrt(s)", Dimension::velocity_random_walk},
      {"m/s^1.5", "m/s/sqrt(s)", Dimension::velocity_random_walk},
      {"m/s/sqrt(h)", "m/s/sqrt(h)", Dimension::velocity_random_walk},
      {"m/s/sqrt(hr)", "m/s/sqrt(h)", Dimension::velocity_random_walk},
      {"m/s^2/sqrt(Hz)", "m/s^2/sqrt(Hz)", Dimension::velocity_random_walk},
      {"ug/sqrt(Hz)", "ug/sqrt(Hz)", Dimension::velocity_random_walk},
      {"mg/sqrt(Hz)", "mg/sqrt(Hz)", Dimension::velocity_random_walk},
      {"m/s^2.5", "m/s^2.5", Dimension::acceleration_random_walk},
      {"m/s^2/sqrt(s)", "m/s^2.5", Dimension::acceleration_random_walk},
      {"m/s^3/sqrt(Hz)", "m/s^3/sqrt(Hz)", Dimension::acceleration_random_walk},
      {"m/s/h/sqrt(h)", "m/s/h/sqrt(h)", Dimension::acceleration_random_walk},
      {"ug/sqrt(s)", "ug/sqrt(s)", Dimension::acceleration_random_walk},
      {"m/s^3", "m/s^3", Dimension::acceleration_ramp},
      {"m/s/h^2", "m/s/h^2", Dimension::acceleration_ramp},
  };
  for (const auto& c : cases) {
    const Unit& u = find_unit(c.alias);
    EXPECT_EQ(u.symbol, c.canonical) << c.alias;
    EXPECT_EQ(u.dimension, c.dimension) << c.alias;
    EXPECT_EQ(&find_unit(c.alias, c.dimension), &u) << c.alias;
  }
}

TEST(UnitsAccel, RoundTripsThroughSi) {
  for (auto d : {Dimension::velocity, Dimension::acceleration, Dimension::velocity_random_walk,
                 Dimension::acceleration_random_walk, Dimension::acceleration_ramp}) {
    EXPECT_EQ(si_unit(d).to_si, 1.0);
    for (auto symbol : symbols(d)) {
      const Unit& u = find_unit(symbol, d);
      const double v = 0.7315;
      EXPECT_DOUBLE_EQ(from_si(to_si(v, u), u), v) << symbol;
      EXPECT_DOUBLE_EQ(convert(convert(v, u, si_unit(d)), si_unit(d), u), v) << symbol;
    }
  }
}

TEST(UnitsAccel, AccelerationIntegratesToVelocity) {
  EXPECT_EQ(integrated(Dimension::acceleration), Dimension::velocity);
  EXPECT_TRUE(is_sensor_rate(Dimension::acceleration));
  EXPECT_TRUE(is_sensor_rate(Dimension::rate));
  EXPECT_FALSE(is_sensor_rate(Dimension::dimensionless));
  EXPECT_FALSE(is_sensor_rate(Dimension::velocity));
  for (auto symbol : symbols(Dimension::acceleration))
    EXPECT_EQ(angle_unit_of_rate(find_unit(symbol)).symbol, "m/s") << symbol;
  EXPECT_EQ(rate_unit_of_angle(find_unit("m/s")).symbol, "m/s^2");
}

TEST(UnitsAccel, DimensionsDoNotMix) {
  // An accelerometer unit is not a gyro unit: asked for the wrong dimension, or
  // converted across, it is refused with the dimension's name.
  EXPECT_THROW((void)find_unit("m/s^2", Dimension::rate), InputError);
  EXPECT_THROW((void)find_unit("deg/h", Dimension::acceleration), InputError);
  try {
    (void)convert(1.0, find_unit("mg"), find_unit("deg/h"));
    FAIL() << "mg -> deg/h converted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("acceleration"), std::string::npos) << e.what();
  }
  try {
    (void)find_unit("m/s^2", Dimension::velocity_random_walk);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("ug/sqrt(Hz)"), std::string::npos) << e.what();
  }
}

TEST(UnitsAccel, GyroSymbolsUnchanged) {
  // The gyro rows keep their symbols in their order (listed in --help and messages).
  const std::vector<std::string_view> rate{"rad/s", "deg/s", "deg/h", "arcsec/s", "urad/s", "mrad/s"};
  EXPECT_EQ(symbols(Dimension::rate), rate);
  const std::vector<std::string_view> arw{"rad/sqrt(s)", "deg/sqrt(h)", "deg/sqrt(s)", "deg/h/sqrt(Hz)",
                                          "rad/s/sqrt(Hz)"};
  EXPECT_EQ(symbols(Dimension::arw), arw);
}

// ---- Coefficients per sensor kind (core/coefficients.hpp) ----

TEST(CoefficientsAccel, UnitsAndNamesPerKind) {
  const struct {
    NoiseTerm term;
    std::string_view si, conventional, long_name;
  } accel[] = {
      {NoiseTerm::Q, "m/s", "m/s", "velocity quantization"},
      {NoiseTerm::N, "m/s/sqrt(s)", "m/s/sqrt(h)", "velocity random walk"},
      {NoiseTerm::B, "m/s^2", "mg", "bias instability"},
      {NoiseTerm::K, "m/s^2.5", "m/s/h/sqrt(h)", "acceleration random walk"},
      {NoiseTerm::R, "m/s^3", "m/s/h^2", "acceleration ramp"},
  };
  for (const auto& c : accel) {
    EXPECT_EQ(si_unit_symbol(SensorKind::accelerometer, c.term), c.si);
    EXPECT_EQ(conventional_unit_symbol(SensorKind::accelerometer, c.term), c.conventional);
    EXPECT_EQ(long_name(SensorKind::accelerometer, c.term), c.long_name);
    // Both units are of the term's dimension, the SI one with factor 1.
    const Dimension d = dimension(SensorKind::accelerometer, c.term);
    EXPECT_EQ(find_unit(c.si, d).to_si, 1.0);
    EXPECT_NO_THROW((void)find_unit(c.conventional, d));
  }
  EXPECT_EQ(name(SensorKind::gyro), "gyro");
  EXPECT_EQ(name(SensorKind::accelerometer), "accelerometer");
  EXPECT_EQ(sensor_kind(Dimension::acceleration), SensorKind::accelerometer);
  EXPECT_EQ(sensor_kind(Dimension::rate), SensorKind::gyro);
  EXPECT_EQ(sensor_kind(Dimension::dimensionless), std::nullopt);
  EXPECT_EQ(rate_dimension(SensorKind::accelerometer), Dimension::acceleration);
}

TEST(CoefficientsAccel, GyroIsTheDefault) {
  for (auto t : kAllTerms) {
    EXPECT_EQ(si_unit_symbol(t), si_unit_symbol(SensorKind::gyro, t));
    EXPECT_EQ(conventional_unit_symbol(t), conventional_unit_symbol(SensorKind::gyro, t));
    EXPECT_EQ(long_name(t), long_name(SensorKind::gyro, t));
    EXPECT_EQ(dimension(t), dimension(SensorKind::gyro, t));
    EXPECT_EQ(to_conventional(t, 1e-4), to_conventional(SensorKind::gyro, t, 1e-4));
  }
  EXPECT_EQ(conventional_unit_symbol(NoiseTerm::N), "deg/sqrt(h)");
}

TEST(CoefficientsAccel, ConversionsByHand) {
  // N = 1e-3 m/s/sqrt(s) is 1e-3 * 60 = 0.06 m/s/sqrt(h) (102 ug/sqrt(Hz)).
  EXPECT_DOUBLE_EQ(to_conventional(SensorKind::accelerometer, NoiseTerm::N, 1e-3), 0.06);
  // B = 9.80665e-4 m/s^2 is 0.1 mg.
  EXPECT_DOUBLE_EQ(to_conventional(SensorKind::accelerometer, NoiseTerm::B, 9.80665e-4), 0.1);
  // K = 1e-5 m/s^2.5 is 1e-5 * 216000 = 2.16 m/s/h/sqrt(h).
  EXPECT_DOUBLE_EQ(to_conventional(SensorKind::accelerometer, NoiseTerm::K, 1e-5), 2.16);
  // R = 1e-7 m/s^3 is 1e-7 * 3600^2 = 1.296 m/s/h^2.
  EXPECT_DOUBLE_EQ(to_conventional(SensorKind::accelerometer, NoiseTerm::R, 1e-7), 1.296);
  for (auto t : kAllTerms)
    EXPECT_DOUBLE_EQ(from_conventional(SensorKind::accelerometer, t,
                                       to_conventional(SensorKind::accelerometer, t, 3.25e-4)),
                     3.25e-4);
}
