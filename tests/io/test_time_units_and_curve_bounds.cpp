// Cases a review of the readers found after the hostile tables were written: a time
// column's unit taken from its name when it is chosen by --time-column, a time column
// whose unit is no time unit refused, spelled-out units, and a curve's EDF and record
// length bounded before they reach trigamma or a long.
#include <gtest/gtest.h>

#include <string>

#include "gyronoise/core/error.hpp"
#include "gyronoise/io/curve_reader.hpp"
#include "gyronoise/io/record_reader.hpp"

namespace {

using gyronoise::InputError;
namespace io = gyronoise::io;

std::string record_with_time(const std::string& header, long step) {
  std::string text = header + "\n";
  for (long i = 0; i < 2000; ++i) text += std::to_string(i * step) + "," + std::to_string((i * 7919) % 1000) + "\n";
  return text;
}

TEST(TimeColumnUnits, AColumnChosenByNameKeepsTheUnitItsNameEndsIn) {
  io::RecordReadOptions o;
  o.time_column = "elapsed_ms";
  const io::Record r = io::parse_record(record_with_time("elapsed_ms,x", 10), "e.csv", o);
  EXPECT_DOUBLE_EQ(r.series.sample_interval_s, 0.01);  // read as seconds before: 10 s
}

TEST(TimeColumnUnits, SpelledOutUnitsAreUnits) {
  EXPECT_DOUBLE_EQ(io::time_column_scale("time_millis").value_or(0.0), 1e-3);
  EXPECT_DOUBLE_EQ(io::time_column_scale("timestamp_micros").value_or(0.0), 1e-6);
  EXPECT_DOUBLE_EQ(io::time_column_scale("time (minutes)").value_or(0.0), 60.0);
  EXPECT_DOUBLE_EQ(io::time_column_scale("t [hr]").value_or(0.0), 3600.0);
  const io::Record r = io::parse_record(record_with_time("time_millis,x", 10), "m.csv", {});
  EXPECT_DOUBLE_EQ(r.series.sample_interval_s, 0.01);
}

TEST(TimeColumnUnits, ATimeColumnWhoseUnitIsNoTimeUnitIsRefused) {
  // Left out as a time column it became the data column (the timestamps analysed as
  // rate once --rate was given).
  io::RecordReadOptions o;
  o.sample_rate_hz = 100;
  try {
    io::parse_record(record_with_time("Time (UTC),x", 1), "u.csv", o);
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("not a time unit"), std::string::npos) << e.what();
  }
}

TEST(CurveBounds, AnEdfOutsideItsRangeIsRefusedNamingIt) {
  for (const std::string edf : {"1e307", "1e-300"}) {
    const std::string text = "tau_s,deviation [deg/h],edf\n1,1," + edf + "\n2,0.8," + edf + "\n4,0.5," + edf + "\n";
    try {
      io::parse_curve_text(text, "h.csv");
      FAIL() << edf << " accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("edf must be in [1e-3, 1e15]"), std::string::npos) << e.what();
    }
  }
}

TEST(CurveBounds, TermCountsOfARecordBeyondTheBoundAreRefusedNotWrapped) {
  // (n + 1) m overflowed a long and gave a wrong record length, silently.
  const std::string text = "tau_s,adev,n,m\n1,1e-3,2000000,10000000000000\n2,0.8e-3,999999,20000000000000\n";
  io::CurveReadOptions o;
  o.estimator = "adev";
  o.unit = "deg/h";
  try {
    io::parse_curve_text(text, "ov.csv", o);
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("more than 1e15 samples"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("ov.csv:2"), std::string::npos) << e.what();
  }
}

}  // namespace
