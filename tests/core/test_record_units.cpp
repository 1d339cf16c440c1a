// The units a record's results come out in (core/units.hpp, core/time_series.hpp): the
// rate unit of an angle unit per second, the angle unit a rate unit integrates to, and a
// record's rate unit, for every unit of the table that has them.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "gyronoise/core/time_series.hpp"
#include "gyronoise/core/units.hpp"

using namespace gyronoise;

namespace {

struct RecordUnitCase {
  SampleKind kind;
  std::string unit;       // the samples' unit
  std::string rate_unit;  // TimeSeries::rate_unit()
};

TEST(RecordUnits, RateUnitOfARecordIsItsPhasePerSecond) {
  const std::vector<RecordUnitCase> cases{
      {SampleKind::rate, "rad/s", "rad/s"},   {SampleKind::rate, "deg/h", "deg/h"},
      {SampleKind::rate, "1", "1"},           {SampleKind::angle, "rad", "rad/s"},
      {SampleKind::angle, "deg", "deg/s"},    {SampleKind::angle, "arcsec", "arcsec/s"},
      {SampleKind::angle, "urad", "urad/s"},  {SampleKind::angle, "s", "1"},
  };
  for (const auto& c : cases) {
    TimeSeries s;
    s.kind = c.kind;
    s.unit = units::find_unit(c.unit);
    const units::Unit& rate = s.rate_unit();
    EXPECT_EQ(rate.symbol, c.rate_unit) << c.unit;
    // One SI factor takes the phase (unit * s for rate samples) and the deviations to SI.
    EXPECT_EQ(rate.to_si, s.unit.to_si) << c.unit;
  }
}

TEST(RecordUnits, AngleUnitOfARateUnitIsWhatItIntegratesTo) {
  const std::vector<std::pair<std::string, std::string>> cases{
      {"rad/s", "rad"}, {"deg/s", "deg"}, {"deg/h", "deg"}, {"arcsec/s", "arcsec"},
      {"urad/s", "urad"}, {"mrad/s", "rad"}, {"1", "s"},
  };
  for (const auto& [rate, angle] : cases) EXPECT_EQ(units::angle_unit_of_rate(units::find_unit(rate)).symbol, angle) << rate;
}

TEST(RecordUnits, RateUnitOfAnAngleUnitRoundTrips) {
  for (const auto symbol : units::symbols(units::Dimension::angle)) {
    const units::Unit& angle = units::find_unit(symbol);
    EXPECT_EQ(units::angle_unit_of_rate(units::rate_unit_of_angle(angle)).symbol, symbol);
  }
  EXPECT_EQ(units::rate_unit_of_angle(units::find_unit("s")).symbol, "1");
  EXPECT_THROW(units::rate_unit_of_angle(units::find_unit("rad/s")), std::logic_error);
  EXPECT_THROW(units::angle_unit_of_rate(units::find_unit("rad")), std::logic_error);
}

}  // namespace
