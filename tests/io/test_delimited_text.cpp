// The one delimited-text layer under the record and curve readers (io/src/delimited_text.hpp):
// the same header line, separator, comment or quote gives the same reading in both.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "gyronoise/core/error.hpp"
#include "gyronoise/io/curve_reader.hpp"
#include "gyronoise/io/record_reader.hpp"

using namespace gyronoise;

namespace {

/// The unit the record reader gives a data column so named (rate record, no --units).
std::string record_unit(const std::string& column) {
  io::RecordReadOptions o;
  o.sample_rate_hz = 10.0;
  o.format = io::RecordFormat::csv;
  const io::Record r = io::parse_record("\"" + column + "\"\n1\n2\n3\n", "r.csv", o);
  return std::string(r.series.unit.symbol);
}

/// The unit the curve reader gives a deviation column so named (tau column "tau_s").
std::string curve_unit(const std::string& column) {
  const io::CurveFile c = io::parse_curve_text("tau_s,\"" + column + "\",n\n1,0.5,98\n2,0.4,96\n", "c.csv");
  return c.unit;
}

}  // namespace

TEST(DelimitedText, BothReadersTakeTheSameUnitFromAHeaderName) {
  // Each written form of a unit at the end of a header name (the rule of
  // io::unit_from_column_name), read by both readers from the same name.
  struct Case {
    std::string record_column, curve_column, unit;
  };
  const std::vector<Case> cases{
      {"gyro [deg/h]", "deviation [deg/h]", "deg/h"},
      {"gyro (deg/h)", "deviation (deg/h)", "deg/h"},
      {"gyro_deg_h", "deviation_deg_h", "deg/h"},
      {"gyro_rad_s", "oadev_rad_s", "rad/s"},
      {"gyro (deg/s)", "adev (deg/s)", "deg/s"},
      {"gyro_dps", "sigma_dps", "deg/s"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.curve_column);
    EXPECT_EQ(record_unit(c.record_column), c.unit);
    // The curve keeps the unit as stated; it must name the same unit as the record's.
    EXPECT_EQ(std::string(units::find_unit(curve_unit(c.curve_column)).symbol), c.unit);
  }
}

TEST(DelimitedText, CurveReadsEveryLayoutARecordMayHave) {
  // Separators, comments, blank lines, CRLF and BOM, quoted header names: one rule.
  const std::vector<std::string> layouts{
      "tau_s,deviation [deg/h],n\n1,0.5,98\n2,0.4,96\n",
      "tau_s;deviation [deg/h];n\n1;0.5;98\n2;0.4;96\n",
      "tau_s\tdeviation_deg_h\tn\n1\t0.5\t98\n2\t0.4\t96\n",
      "tau_s  deviation(deg/h)  n\n 1  0.5  98\n2 0.4 96\n",
      "\xEF\xBB\xBF# a comment\r\n\r\n\"tau_s\",\"deviation (deg/h)\",\"n\"\r\n  # another\r\n1,0.5,98\r\n2,0.4,96\r\n",
      "tau_s,deviation [deg/h],n\r1,0.5,98\r2,0.4,96\r",
  };
  for (const auto& text : layouts) {
    SCOPED_TRACE(text);
    const io::CurveFile c = io::parse_curve_text(text, "c.csv");
    ASSERT_EQ(c.input.points.size(), 2u);
    EXPECT_EQ(std::string(units::find_unit(c.unit).symbol), "deg/h");
    EXPECT_EQ(c.input.points[1].n_terms, 96);
    EXPECT_EQ(c.input.n_phase_points, 100);  // oadev n = N - 2m
    EXPECT_DOUBLE_EQ(c.input.points[1].deviation, units::to_si(0.4, units::find_unit("deg/h")));
  }
}

TEST(DelimitedText, CurveHeaderRecognisedInEveryLayout) {
  // `fit` tells a curve from a record by its header, with the same splitting.
  for (const std::string header : {"tau_s,deviation", "tau_s;deviation", "tau_s deviation", "\"tau\";\"oadev\"",
                                   "# note\ntau_s\tsigma"})
    EXPECT_TRUE(io::looks_like_curve(header + "\n1 1\n")) << header;
  for (const std::string header : {"t,gx,sigma", "time;rate_deg_h", "t gx"})
    EXPECT_FALSE(io::looks_like_curve(header + "\n1 1\n")) << header;
}

TEST(DelimitedText, UnknownBracketUnitIsNamedByTheCurveReader) {
  // A bracket that holds no known unit: the curve needs the unit, so it is refused
  // with the unit as written.
  try {
    io::parse_curve_text("tau_s,deviation [furlong/h],n\n1,0.5,98\n", "c.csv");
    FAIL() << "parsed";
  } catch (const InputError& e) {
    EXPECT_EQ(e.context().value, "furlong/h");
    EXPECT_EQ(e.context().line, 1);
  }
}

TEST(DelimitedText, NumberCellsFollowOneRule) {
  // A leading '+', out-of-range and non-finite values: the same in both readers.
  io::RecordReadOptions o;
  o.sample_rate_hz = 1.0;
  EXPECT_DOUBLE_EQ(io::parse_record("x\n+1.5\n2\n3\n", "r.csv", o).series.values[0], 1.5);
  EXPECT_DOUBLE_EQ(io::parse_curve_text("tau_s,deviation,n\n1,+1.5,98\n", "c.csv", {.unit = "rad/s"})
                       .input.points[0]
                       .deviation,
                   1.5);
  for (const std::string bad : {"1e999", "inf", "nan"}) {
    std::string record_rule, curve_rule;
    try {
      io::parse_record("x\n" + bad + "\n2\n3\n", "r.csv", o);
    } catch (const InputError& e) {
      record_rule = e.rule();
    }
    try {
      io::parse_curve_text("tau_s,deviation,n\n1," + bad + ",98\n", "c.csv", {.unit = "rad/s"});
    } catch (const InputError& e) {
      curve_rule = e.rule();
    }
    EXPECT_EQ(record_rule.substr(0, 19), "not a finite number") << bad;
    EXPECT_EQ(curve_rule.substr(0, 19), "not a finite number") << bad;
  }
}
