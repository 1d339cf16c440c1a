// Allan curve files for `gyronoise fit`: columns, units, record facts, bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "gyronoise/core/error.hpp"
#include "gyronoise/core/units.hpp"
#include "gyronoise/io/curve_reader.hpp"

using namespace gyronoise;
using gyronoise::io::CurveReadOptions;
using gyronoise::io::parse_curve_text;

namespace {

CurveReadOptions in_unit(std::string unit) {
  CurveReadOptions o;
  o.unit = std::move(unit);
  return o;
}

/// The InputError of parsing `text`, or a failure if it parses.
InputError error_of(const std::string& text, const CurveReadOptions& o = in_unit("rad/s")) {
  try {
    parse_curve_text(text, "c.csv", o);
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "parsed without error:\n" << text;
  return InputError("none");
}

}  // namespace

TEST(CurveReader, CsvWithTermCountsGivesTheRecordLength) {
  // OADEV terms n = N - 2m: N = 1001 phase points, tau0 = 0.01 s (the smallest tau).
  const auto c = parse_curve_text("tau_s,deviation,n\n0.01,2.0,999\n0.02,1.5,997\n0.04,1.0,993\n", "c.csv",
                                  in_unit("deg/h"));
  ASSERT_EQ(c.input.points.size(), 3u);
  EXPECT_EQ(c.input.n_phase_points, 1001);
  EXPECT_DOUBLE_EQ(c.input.tau0, 0.01);
  EXPECT_EQ(c.input.points[2].m, 4);
  EXPECT_EQ(c.input.points[2].n_terms, 993);
  EXPECT_DOUBLE_EQ(c.input.points[0].deviation, units::bias_from_deg_per_h(2.0));  // SI
  EXPECT_EQ(c.unit, "deg/h");
  EXPECT_EQ(c.input.estimator, analysis::Estimator::oadev);
}

TEST(CurveReader, ReadsTheAllanCommandsCsv) {
  // `gyronoise allan --output csv`: estimator and unit columns, two estimators.
  const std::string text =
      "estimator,unit,tau_s,m,n,deviation,ci_low,ci_high,edf,alpha\n"
      "oadev,rad/s,0.1,1,98,0.01,0.009,0.011,80,0\n"
      "oadev,rad/s,0.2,2,96,0.007,0.006,0.008,40,0\n"
      "mdev,rad/s,0.1,1,98,0.01,0.009,0.011,80,0\n"
      "mdev,rad/s,0.2,2,95,0.006,0.005,0.007,30,0\n";
  EXPECT_NE(error_of(text, {}).rule().find("several estimators"), std::string::npos);
  CurveReadOptions o;
  o.estimator = "mdev";
  const auto c = parse_curve_text(text, "a.csv", o);
  ASSERT_EQ(c.input.points.size(), 2u);
  EXPECT_EQ(c.input.estimator, analysis::Estimator::mdev);
  EXPECT_DOUBLE_EQ(c.input.points[1].deviation, 0.006);
  EXPECT_DOUBLE_EQ(c.input.points[1].edf, 30.0);
  EXPECT_DOUBLE_EQ(c.input.tau0, 0.1);                 // tau / m
  EXPECT_EQ(c.input.n_phase_points, 95 + 3 * 2 - 1);   // mdev: n = N - 3m + 1
  EXPECT_TRUE(c.has_edf);
}

TEST(CurveReader, WhitespaceTextWithUnitInHeaderCommentsCrlfAndBom) {
  const auto c = parse_curve_text("\xEF\xBB\xBF# a curve\r\ntau deviation[deg/s] edf\r\n\r\n1 0.5 100\r\n# x\r\n2 0.4 50\r\n",
                                  "c.txt", {});
  ASSERT_EQ(c.input.points.size(), 2u);
  EXPECT_DOUBLE_EQ(c.input.points[1].deviation, 0.4 * units::degree);
  EXPECT_EQ(c.input.n_phase_points, 0);  // edf only: record length unknown, EDFs as given
  EXPECT_EQ(c.input.tau0, 0.0);
}

TEST(CurveReader, DurationGivesTheRecordLength) {
  CurveReadOptions o = in_unit("rad/s");
  o.duration_s = 600.0;
  const auto c = parse_curve_text("tau_s,deviation\n0.01,1e-3\n0.02,7e-4\n", "c.csv", o);
  EXPECT_EQ(c.input.n_phase_points, 60001);  // 60000 rate samples -> 60001 phase points
  EXPECT_DOUBLE_EQ(c.input.tau0, 0.01);
  EXPECT_EQ(c.input.points[1].edf, 0.0);  // computed by the fit
}

TEST(CurveReader, TheUnitMustBeStatedOnceAndBeARate) {
  EXPECT_NE(error_of("tau_s,deviation,edf\n1,1,10\n2,1,5\n", {}).rule().find("not stated"), std::string::npos);
  EXPECT_NE(error_of("tau_s,deviation [deg/h],edf\n1,1,10\n2,1,5\n", in_unit("rad/s")).rule().find("two different units"),
            std::string::npos);
  // An angle unit given to --units is wrong on the command line alone: a usage error.
  try {
    parse_curve_text("tau_s,deviation,edf\n1,1,10\n2,1,5\n", "c.csv", in_unit("rad"));
    ADD_FAILURE() << "--units rad accepted";
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("--units: value 'rad'"), std::string::npos) << e.what();
  }
  EXPECT_THROW(parse_curve_text("estimator,tau_s,deviation,edf\ntdev,1,1,10\ntdev,2,1,5\n", "c", in_unit("rad/s")),
               InputError);
}

TEST(CurveReader, WithoutWeightsOrLengthItRefuses) {
  EXPECT_NE(error_of("tau_s,deviation\n1,1\n2,0.7\n").rule().find("--duration"), std::string::npos);
}

TEST(CurveReader, BadRowsNameTheLine) {
  const InputError nan = error_of("tau_s,deviation,edf\n1,1,10\n2,nan,5\n");
  EXPECT_EQ(nan.context().line, 3);
  EXPECT_EQ(nan.context().key, "deviation");
  const InputError zero = error_of("tau_s,deviation,edf\n1,0,10\n2,1,5\n");
  EXPECT_EQ(zero.context().line, 2);
  EXPECT_NE(zero.rule().find("constant signal"), std::string::npos);
  EXPECT_EQ(error_of("tau_s,deviation,edf\n1,1,10\n1,1,5\n").context().line, 3);   // not increasing
  EXPECT_EQ(error_of("tau_s,deviation,edf\n1,1,10\n2,1\n").context().line, 3);     // short row
  EXPECT_EQ(error_of("tau_s,deviation,edf\n1,1,10\n2,1,-5\n").context().key, "edf");
  EXPECT_EQ(error_of("tau_s,deviation,n\n0.01,1,99\n0.02,1,50\n").context().key, "n");  // N disagrees
  EXPECT_THROW(parse_curve_text("", "c", in_unit("rad/s")), InputError);
  EXPECT_THROW(parse_curve_text("tau_s,deviation\n", "c", in_unit("rad/s")), InputError);
  EXPECT_THROW(parse_curve_text("tau_s,value\n1,1\n", "c", in_unit("rad/s")), InputError);
  EXPECT_THROW(parse_curve_text("tau_s,deviation,tau\n1,1,1\n", "c", in_unit("rad/s")), InputError);
}

TEST(CurveReader, TellsCurvesFromRecords) {
  EXPECT_TRUE(io::looks_like_curve("# c\ntau_s,deviation,n\n1,2,3\n"));
  EXPECT_TRUE(io::looks_like_curve("tau adev\n1 2\n"));
  EXPECT_FALSE(io::looks_like_curve("t_s,rate_x_rad_s\n0,1\n"));
  EXPECT_FALSE(io::looks_like_curve("0.1\n0.2\n"));
}

// Hostile curve files, one row each: the text and a part of the message it must give.
TEST(CurveReader, HostileCurvesAreNamed) {
  struct Row {
    const char* what;
    std::string text;
    std::string expected;
  };
  const std::vector<Row> rows{
      {"no deviation column", "estimator,unit,tau_s,m,n,ci_low\noadev,rad/s,1,1,99,0.5\n",
       "missing column 'deviation'"},
      {"no tau column", "estimator,unit,m,n,deviation\noadev,rad/s,1,99,0.5\n", "missing column 'tau_s'"},
      {"UTF-16", std::string("\xFF\xFEt\0a\0u\0", 8), "UTF-16 text: convert it to UTF-8"},
      {"gzip", std::string("\x1f\x8b\x08\0\0\0", 6), "gzip-compressed"},
      {"binary", std::string("tau_s,deviation,edf\n1,\0\x01,2\n", 26), "binary data"},
      {"out of range number", "tau_s,deviation,edf\n1,1e999,2\n", "not a finite number (NaN, infinite and out-of-range values"},
      {"hex float", "tau_s,deviation,edf\n1,0x1p3,2\n", "value '0x1p3': not a number"},
      {"decimal comma", "tau_s deviation edf\n1 0,01 2\n", "a decimal comma"},
      {"long junk cell", "tau_s,deviation,edf\n1," + std::string(5000, 'z') + ",2\n", "zzz..."},
  };
  for (const Row& r : rows) {
    try {
      parse_curve_text(r.text, "c.csv", in_unit("rad/s"));
      ADD_FAILURE() << r.what << ": parsed";
    } catch (const InputError& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find(r.expected), std::string::npos) << r.what << ": " << m;
      EXPECT_NE(m.find("c.csv"), std::string::npos) << r.what << ": " << m;
      EXPECT_LT(m.size(), 400u) << r.what;
    }
  }
}

TEST(CurveReader, CrOnlyLineEndsAreRead) {
  const auto c = parse_curve_text("tau_s,deviation,edf\r1,1,10\r2,0.7,5\r", "c.csv", in_unit("rad/s"));
  EXPECT_EQ(c.input.points.size(), 2u);
}

TEST(CurveReader, ACurveMissingAColumnIsStillACurve) {
  // So that `gyronoise fit` names the missing column instead of reading it as a record.
  EXPECT_TRUE(io::looks_like_curve("estimator,unit,tau_s,m,n\noadev,rad/s,1,1,99\n"));
  EXPECT_TRUE(io::looks_like_curve("estimator,unit,deviation\noadev,rad/s,1\n"));
  // A deviation-like name alone is a record's column: `fit` of a record with a column
  // named sigma or dev must read the record.
  EXPECT_FALSE(io::looks_like_curve("t,gx,sigma\n0,1,2\n"));
  EXPECT_FALSE(io::looks_like_curve("time,dev\n0,1\n"));
}

TEST(CurveReader, DirectoryAndDevZeroAreNamed) {
  EXPECT_THROW(io::read_curve_file("/tmp"), InputError);
  try {
    io::read_curve_file("/dev/zero", in_unit("rad/s"));
    ADD_FAILURE() << "/dev/zero parsed";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("binary data"), std::string::npos) << e.what();
  }
}

// Seeded random mutations of a good curve: a curve or an InputError, never another
// exception (an internal error, exit 3, in the CLI).
TEST(CurveReader, MutationsOnlyGiveInputErrors) {
  const std::string seed =
      "# gyronoise allan\nestimator,unit,tau_s,m,n,deviation,ci_low,ci_high,edf,alpha\n"
      "oadev,rad/s,0.01,1,998,0.01,0.009,0.011,500,0\noadev,rad/s,0.02,2,996,0.007,0.006,0.008,300,0\n"
      "oadev,rad/s,0.04,4,992,0.005,0.004,0.006,200,0\n";
  const std::string alphabet = std::string("0123456789.,;-+eE \t\r\n#xn") + std::string(1, '\0') + "\xFF";
  std::mt19937_64 rng(20261216);
  const auto pick = [&](std::size_t n) { return static_cast<std::size_t>(rng() % n); };
  int parsed = 0;
  for (int i = 0; i < 3000; ++i) {
    std::string text = seed;
    for (std::size_t k = 0, edits = 1 + pick(5); k < edits && !text.empty(); ++k) {
      const std::size_t at = pick(text.size());
      const char c = alphabet[pick(alphabet.size())];
      switch (pick(3)) {
        case 0: text[at] = c; break;
        case 1: text.insert(text.begin() + static_cast<std::ptrdiff_t>(at), c); break;
        default: text.erase(at, 1 + pick(6)); break;
      }
    }
    try {
      const auto c = parse_curve_text(text, "m.csv", pick(2) ? in_unit("rad/s") : CurveReadOptions{});
      ++parsed;
      for (const auto& p : c.input.points) ASSERT_TRUE(std::isfinite(p.deviation) && p.deviation > 0.0);
    } catch (const InputError&) {
    } catch (const std::exception& e) {
      ADD_FAILURE() << "exception " << e.what();
    }
  }
  EXPECT_GT(parsed, 0);
}
