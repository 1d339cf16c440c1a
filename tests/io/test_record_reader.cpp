// Record readers: every format, column choice by name and index, units from the column
// name, in-memory (stdin-like) input, and every bad-input rule with its file, line and
// value in the message. Expected sample values are recomputed here from the decimal
// text of the files with strtod, independently of the reader's from_chars path.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <bit>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "gyronoise/core/error.hpp"
#include "gyronoise/io/record_reader.hpp"

namespace gyronoise::io {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;

std::string data(const std::string& name) {
  return std::string(GYRONOISE_TEST_DATA_DIR) + "/records/" + name;
}

// The numbers of one column of a small CSV/text file, parsed with strtod.
std::vector<double> column_by_strtod(const std::string& path, std::size_t column, char sep,
                                     bool skip_first_content_line) {
  std::ifstream in(path);
  std::string line;
  std::vector<double> out;
  bool first = true;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (first && skip_first_content_line) {
      first = false;
      continue;
    }
    first = false;
    std::vector<std::string> cells;
    std::string cell;
    std::istringstream ss(line);
    if (sep == ',') {
      while (std::getline(ss, cell, ',')) cells.push_back(cell);
    } else {
      while (ss >> cell) cells.push_back(cell);
    }
    out.push_back(std::strtod(cells.at(column).c_str(), nullptr));
  }
  return out;
}

// Runs f, expects an InputError, returns its message.
template <class F>
std::string input_error_of(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no InputError thrown";
  return {};
}

std::filesystem::path temp_file(const std::string& name, const std::string& bytes) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("gyronoise_test_record_reader." + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto path = dir / name;
  std::ofstream(path, std::ios::binary) << bytes;
  return path;
}

std::string f64_bytes(const std::vector<double>& v) {
  static_assert(std::endian::native == std::endian::little, "test writes little-endian bytes");
  return std::string(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(double));
}

// ------------------------------------------------------------------ good files

TEST(RecordReader, SimulatorCsvNeedsNoFlags) {
  const Record r = read_record(data("sim_single_axis.csv"), {});
  EXPECT_EQ(r.info.format, RecordFormat::csv);
  EXPECT_EQ(r.info.time_column, "t_s");
  EXPECT_EQ(r.info.data_column, "rate_x_rad_s");
  EXPECT_EQ(r.info.first_data_line, 2);
  EXPECT_EQ(r.info.unit_origin, RecordInfo::UnitOrigin::column_name);
  EXPECT_EQ(r.series.unit.symbol, "rad/s");
  EXPECT_EQ(r.series.kind, SampleKind::rate);
  EXPECT_EQ(r.series.name, "rate_x_rad_s");
  // tau0 is the mean step of decimal timestamps k * 0.01: exact to a few ulp.
  EXPECT_NEAR(r.series.sample_interval_s, 0.01, 1e-15);
  EXPECT_EQ(r.series.values, column_by_strtod(data("sim_single_axis.csv"), 1, ',', true));
}

TEST(RecordReader, ColumnByNameAndByIndexAgree) {
  RecordReadOptions by_name;
  by_name.data_column = "rate_y_deg_s";
  RecordReadOptions by_index;
  by_index.data_column = "3";  // 1-based: t_s, x, y, z
  const Record a = read_record(data("sim_three_axis.csv"), by_name);
  const Record b = read_record(data("sim_three_axis.csv"), by_index);
  EXPECT_EQ(a.series.values, b.series.values);
  EXPECT_EQ(a.series.values, column_by_strtod(data("sim_three_axis.csv"), 2, ',', true));
  EXPECT_EQ(a.series.unit.symbol, "deg/s");
  EXPECT_EQ(b.info.data_column, "rate_y_deg_s");
}

TEST(RecordReader, DefaultDataColumnIsFirstNonTimeColumn) {
  const Record r = read_record(data("sim_three_axis.csv"), {});
  EXPECT_EQ(r.info.data_column, "rate_x_deg_s");
  EXPECT_EQ(r.series.values, column_by_strtod(data("sim_three_axis.csv"), 1, ',', true));
}

TEST(RecordReader, Stable32SingleColumnWithCommentsNeedsRate) {
  RecordReadOptions o;
  o.sample_rate_hz = 4.0;
  const Record r = read_record(data("stable32_single_column.txt"), o);
  EXPECT_EQ(r.info.format, RecordFormat::text);
  EXPECT_TRUE(r.info.time_column.empty());
  EXPECT_EQ(r.series.values.size(), 20u);
  EXPECT_EQ(r.series.values, column_by_strtod(data("stable32_single_column.txt"), 0, ' ', false));
  EXPECT_EQ(r.series.sample_interval_s, 0.25);
  EXPECT_EQ(r.series.unit.symbol, "rad/s");  // the documented default for rate records
  EXPECT_EQ(r.info.unit_origin, RecordInfo::UnitOrigin::default_unit);

  const std::string msg = input_error_of([] { read_record(data("stable32_single_column.txt"), {}); });
  EXPECT_THAT(msg, AllOf(HasSubstr("stable32_single_column.txt"), HasSubstr("--rate")));
}

TEST(RecordReader, WhitespaceTextWithHeader) {
  RecordReadOptions o;
  o.data_column = "gyro_y_deg_h";
  const Record r = read_record(data("text_header.txt"), o);
  EXPECT_EQ(r.info.time_column, "time");
  EXPECT_EQ(r.series.unit.symbol, "deg/h");
  EXPECT_NEAR(r.series.sample_interval_s, 0.25, 1e-15);
  EXPECT_EQ(r.series.values, column_by_strtod(data("text_header.txt"), 2, ' ', true));
}

TEST(RecordReader, HeaderlessTextOfSeveralColumnsNeedsColumnIndex) {
  const std::string msg = input_error_of([] { read_record(data("text_two_columns_no_header.txt"), {}); });
  EXPECT_THAT(msg, AllOf(HasSubstr("text_two_columns_no_header.txt"), HasSubstr("--column"),
                         HasSubstr("no header")));
  RecordReadOptions o;
  o.data_column = "2";
  o.time_column = "1";
  const Record r = read_record(data("text_two_columns_no_header.txt"), o);
  EXPECT_NEAR(r.series.sample_interval_s, 0.1, 1e-15);
  EXPECT_EQ(r.info.data_column, "column 2");
  EXPECT_EQ(r.series.values, column_by_strtod(data("text_two_columns_no_header.txt"), 1, ' ', false));
  // A name cannot be used without a header.
  o.data_column = "rate";
  EXPECT_THAT(input_error_of([&] { read_record(data("text_two_columns_no_header.txt"), o); }),
              AllOf(HasSubstr("no header"), HasSubstr("'rate'")));
}

TEST(RecordReader, CrlfBomQuotedHeaderAndBracketUnit) {
  const Record r = read_record(data("crlf_bom.csv"), {});
  EXPECT_EQ(r.info.time_column, "time_s");
  EXPECT_EQ(r.info.data_column, "rate [deg/h]");
  EXPECT_EQ(r.series.unit.symbol, "deg/h");
  EXPECT_EQ(r.series.values.size(), 20u);
  EXPECT_NEAR(r.series.sample_interval_s, 0.01, 1e-15);
}

TEST(RecordReader, UnitOptionOverridesColumnName) {
  RecordReadOptions o;
  o.unit = "deg/h";
  const Record r = read_record(data("sim_single_axis.csv"), o);
  EXPECT_EQ(r.series.unit.symbol, "deg/h");
  EXPECT_EQ(r.info.unit_origin, RecordInfo::UnitOrigin::option);
}

TEST(RecordReader, AngleRecordUnits) {
  RecordReadOptions o;
  o.kind = SampleKind::angle;
  o.sample_rate_hz = 1.0;
  o.unit = "1";  // phase of fractional frequency: seconds
  const Record r = parse_record("0\n1e-9\n3e-9\n2e-9\n", "-", o);
  EXPECT_EQ(r.series.kind, SampleKind::angle);
  EXPECT_EQ(r.series.unit.symbol, "s");
  o.unit = "arcsec";
  EXPECT_EQ(parse_record("0\n1\n3\n2\n", "-", o).series.unit.symbol, "arcsec");
  o.unit = "";
  EXPECT_EQ(parse_record("0\n1\n3\n2\n", "-", o).series.unit.symbol, "rad");
}

TEST(RecordReader, InMemoryInputSniffsCsvOrText) {
  RecordReadOptions o;
  const Record csv = parse_record("t_s,rate_x_deg_s\n0,1\n0.5,+2\n1.0,-3e-1\n", "-", o);
  EXPECT_EQ(csv.info.format, RecordFormat::csv);
  EXPECT_EQ(csv.series.values, (std::vector<double>{1.0, 2.0, -0.3}));
  EXPECT_EQ(csv.series.sample_interval_s, 0.5);
  o.sample_rate_hz = 2.0;
  const Record text = parse_record("  1.5\t\n-2\n\n3\n", "-", o);
  EXPECT_EQ(text.info.format, RecordFormat::text);
  EXPECT_EQ(text.series.values, (std::vector<double>{1.5, -2.0, 3.0}));
}

TEST(RecordReader, RateAgreesWithTimeColumnOrIsRejected) {
  RecordReadOptions o;
  o.sample_rate_hz = 100.0;
  EXPECT_NEAR(read_record(data("sim_single_axis.csv"), o).series.sample_interval_s, 0.01, 1e-15);
  o.sample_rate_hz = 50.0;
  EXPECT_THAT(input_error_of([&] { read_record(data("sim_single_axis.csv"), o); }),
              AllOf(HasSubstr("--rate"), HasSubstr("50"), HasSubstr("0.01")));
  o.time_column = "none";
  const Record r = read_record(data("sim_single_axis.csv"), o);
  EXPECT_EQ(r.series.sample_interval_s, 0.02);
  EXPECT_TRUE(r.info.time_column.empty());
}

TEST(RecordReader, TimeToleranceIsRelativeToTheMedianStep) {
  // Steps of 1 s with one step off by 1e-5 relative: rejected at the default 1e-6,
  // accepted at 1e-4.
  const std::string text = "t_s,rate_x_rad_s\n0,1\n1,2\n2.00001,3\n3.00001,4\n4.00001,5\n";
  RecordReadOptions o;
  EXPECT_THAT(input_error_of([&] { parse_record(text, "jitter.csv", o); }),
              AllOf(HasSubstr("jitter.csv:4"), HasSubstr("non-uniform")));
  o.time_tolerance = 1e-4;
  EXPECT_NEAR(parse_record(text, "jitter.csv", o).series.sample_interval_s, 1.0, 1e-5);
}

TEST(RecordReader, IrregularButValidRowsGiveTheSameSamples) {
  // Rows with '+' signs, blanks, tabs and CRLF take the general parser; plain rows the
  // single-pass one. Both must give exactly the strtod values.
  const std::string text =
      "t_s,rate_x_rad_s\n0,1.25\n0.5,+2.5\r\n 1.0 ,\t-3e-1 \n# note\n1.5,4\n2.0,+0.125\n";
  const Record r = parse_record(text, "mixed.csv", {});
  EXPECT_EQ(r.series.values, (std::vector<double>{1.25, 2.5, -0.3, 4.0, 0.125}));
  EXPECT_EQ(r.series.sample_interval_s, 0.5);
  RecordReadOptions o;
  o.data_column = "2";
  o.time_column = "none";
  o.sample_rate_hz = 1.0;
  const Record w = parse_record("1 \t 7.5  10\n2 +8 11\n3\t9\t12\n", "mixed.txt", o);
  EXPECT_EQ(w.series.values, (std::vector<double>{7.5, 8.0, 9.0}));
}

TEST(RecordReader, NonUniformStepAfterTheFirstThousandIsFound) {
  // The expected step is fixed by the first 1000 steps; later steps are checked as
  // they are read. Row k (from 0) is on line k + 2; the step into row 1200 is 2x.
  std::string text = "t_s,rate_x_rad_s\n";
  double t = 0.0;
  for (int k = 0; k < 1500; ++k) {
    t += (k == 1200 ? 0.02 : (k == 0 ? 0.0 : 0.01));
    text += std::to_string(t) + ",1\n";
  }
  EXPECT_THAT(input_error_of([&] { parse_record(text, "long.csv", {}); }),
              AllOf(HasSubstr("long.csv:1202"), HasSubstr("from line 1201"), HasSubstr("step 0.02 s")));
}

TEST(RecordReader, ExpectedStepIsTheMedianNotTheFirstStep) {
  // A bad first step is blamed itself, not every step after it.
  const std::string text = "t_s,rate_x_rad_s\n0,1\n0.5,1\n1.5,1\n2.5,1\n3.5,1\n";
  EXPECT_THAT(input_error_of([&] { parse_record(text, "first.csv", {}); }),
              AllOf(HasSubstr("first.csv:3"), HasSubstr("step 0.5 s from line 2"),
                    HasSubstr("median) step 1 s"), HasSubstr("-50%")));
}

// 4000 rows "t,value" at 100 Hz; row `glitch` (if >= 0) broken in the given way.
std::string rows_with_glitch(int glitch, char kind) {
  std::string text = "# split test\nt_s,rate_x_rad_s\n";
  char buf[64];
  for (int k = 0; k < 4000; ++k) {
    double t = k * 0.01;
    std::string value = std::to_string(std::sin(0.1 * k));
    if (k == glitch && kind == 'u') t += 0.005;        // non-uniform
    if (k == glitch && kind == 'm') t -= 0.02;         // non-monotonic
    if (k == glitch && kind == 'n') value = "1.0x";    // non-numeric
    if (k == glitch && kind == 'c') value += ",7";     // extra cell
    std::snprintf(buf, sizeof buf, "%.3f,", t);
    text += buf + value + "\n";
    if (k % 777 == 0) text += "# comment\n\n";
  }
  return text;
}

TEST(RecordReader, TwoThreadParseMatchesSequential) {
  // parallel_min_bytes = 0 splits even this small input (the rows after the first 1001
  // are cut near their middle, about row 2500): samples, interval and every error
  // message must be those of the sequential read, for errors on either side of the cut
  // and on the step across it.
  RecordReadOptions sequential;
  sequential.parser_threads = 1;
  RecordReadOptions parallel;
  parallel.parallel_min_bytes = 0;
  const Record a = parse_record(rows_with_glitch(-1, ' '), "split.csv", sequential);
  const Record b = parse_record(rows_with_glitch(-1, ' '), "split.csv", parallel);
  EXPECT_EQ(a.series.values, b.series.values);
  EXPECT_EQ(a.series.sample_interval_s, b.series.sample_interval_s);
  EXPECT_EQ(a.info.first_data_line, b.info.first_data_line);
  auto error_of = [](const std::string& text, const RecordReadOptions& o) -> std::string {
    try {
      parse_record(text, "split.csv", o);
    } catch (const InputError& e) {
      return e.what();
    }
    return "no error";
  };
  for (char kind : {'u', 'm', 'n', 'c'})
    for (int glitch = 2480; glitch <= 2520; ++glitch) {
      const std::string text = rows_with_glitch(glitch, kind);
      const std::string expected = error_of(text, sequential);
      EXPECT_THAT(expected, HasSubstr("split.csv:")) << kind << " at row " << glitch;
      EXPECT_EQ(error_of(text, parallel), expected) << kind << " at row " << glitch;
    }
}

TEST(RecordReader, F64RoundTripsAndNeedsRate) {
  const std::vector<double> v{0.25, -1.5, 3.0e-7, 1e300, -0.0};
  const auto path = temp_file("ok.f64", f64_bytes(v));
  RecordReadOptions o;
  o.sample_rate_hz = 200.0;
  o.unit = "deg/s";
  const Record r = read_record(path.string(), o);
  EXPECT_EQ(r.info.format, RecordFormat::f64);
  EXPECT_EQ(r.series.values, v);
  EXPECT_EQ(r.series.sample_interval_s, 1.0 / 200.0);
  EXPECT_EQ(r.series.unit.symbol, "deg/s");
  // The same bytes from memory (stdin) with an explicit format.
  o.format = RecordFormat::f64;
  EXPECT_EQ(parse_record(f64_bytes(v), "-", o).series.values, v);
  o.sample_rate_hz = 0.0;
  EXPECT_THAT(input_error_of([&] { read_record(path.string(), o); }), HasSubstr("--rate"));
}

TEST(UnitFromColumnName, DocumentedRule) {
  auto sym = [](std::string_view n) {
    const auto u = unit_from_column_name(n);
    return u ? std::string(u->symbol) : std::string("<none>");
  };
  EXPECT_EQ(sym("rate_x_rad_s"), "rad/s");
  EXPECT_EQ(sym("rate_z_deg_s"), "deg/s");
  EXPECT_EQ(sym("gyro_x_deg_h"), "deg/h");
  EXPECT_EQ(sym("gyro_x_deg_hr"), "deg/h");
  EXPECT_EQ(sym("x_dps"), "deg/s");
  EXPECT_EQ(sym("rate_urad_s"), "urad/s");
  EXPECT_EQ(sym("angle_x_rad"), "rad");
  EXPECT_EQ(sym("gyro [deg/h]"), "deg/h");
  EXPECT_EQ(sym("arw (deg/sqrt(h))"), "deg/sqrt(h)");
  EXPECT_EQ(sym("phase_s"), "s");
  EXPECT_EQ(sym("rate_x"), "<none>");
  EXPECT_EQ(sym("value"), "<none>");
}

TEST(TimeColumnName, UnitsAreSecondsPerUnit) {
  struct Row {
    const char* name;
    double scale;
  };
  for (const Row& r : {Row{"t", 1.0}, Row{"t_s", 1.0}, Row{"t_ms", 1e-3}, Row{"time_ms", 1e-3},
                       Row{"time_us", 1e-6}, Row{"timestamp_ns", 1e-9}, Row{"stamp_ns", 1e-9},
                       Row{"time [s]", 1.0}, Row{"time (ms)", 1e-3}, Row{"Time [us]", 1e-6},
                       Row{"t_min", 60.0}, Row{"time_h", 3600.0}, Row{"time_utc_ms", 1e-3},
                       Row{"timestamp", 1.0}, Row{"time_utc", 1.0}})
    EXPECT_EQ(time_column_scale(r.name), std::optional<double>(r.scale)) << r.name;
  for (const char* no : {"rate_ms", "x_time", "t0", "time [deg]", "stamp_x", "tau"})
    EXPECT_FALSE(time_column_scale(no).has_value()) << no;
}

TEST(TimeColumnName, DocumentedRule) {
  for (const char* yes : {"t", "T", "t_s", "time", "Time", "time_s", "timestamp", "time [s]"})
    EXPECT_TRUE(is_time_column_name(yes)) << yes;
  for (const char* no : {"rate_x_rad_s", "tau", "t0", "x_time", "theta"})
    EXPECT_FALSE(is_time_column_name(no)) << no;
}

// ------------------------------------------------------------------ bad input

TEST(RecordReaderErrors, EmptyFile) {
  EXPECT_THAT(input_error_of([] { read_record(data("bad_empty.csv"), {}); }),
              AllOf(HasSubstr("bad_empty.csv"), HasSubstr("empty")));
  EXPECT_THAT(input_error_of([] { read_record(data("bad_only_comments.txt"), {}); }),
              AllOf(HasSubstr("bad_only_comments.txt"), HasSubstr("no samples")));
  EXPECT_THAT(input_error_of([] { read_record(data("bad_header_only.csv"), {}); }),
              AllOf(HasSubstr("bad_header_only.csv"), HasSubstr("no data rows")));
  RecordReadOptions o;
  o.sample_rate_hz = 1.0;
  o.format = RecordFormat::f64;
  EXPECT_THAT(input_error_of([&] { parse_record("", "-", o); }), HasSubstr("empty"));
}

TEST(RecordReaderErrors, NonNumericCellNamesLineColumnAndValue) {
  EXPECT_THAT(input_error_of([] { read_record(data("bad_non_numeric.csv"), {}); }),
              AllOf(HasSubstr("bad_non_numeric.csv:5"), HasSubstr("'rate_x_rad_s'"),
                    HasSubstr("'12.5abc'"), HasSubstr("not a number")));
  EXPECT_THAT(input_error_of([] { read_record(data("bad_empty_cell.csv"), {}); }),
              AllOf(HasSubstr("bad_empty_cell.csv:4"), HasSubstr("empty cell")));
}

TEST(RecordReaderErrors, NanAndInfAreRejected) {
  EXPECT_THAT(input_error_of([] { read_record(data("bad_nan.csv"), {}); }),
              AllOf(HasSubstr("bad_nan.csv:8"), HasSubstr("'NaN'"), HasSubstr("finite")));
  RecordReadOptions o;
  o.sample_rate_hz = 1.0;
  EXPECT_THAT(input_error_of([&] { read_record(data("bad_inf.txt"), o); }),
              AllOf(HasSubstr("bad_inf.txt:5"), HasSubstr("'inf'"), HasSubstr("finite")));
  // Out of the range of a double counts as infinite, too.
  EXPECT_THAT(input_error_of([&] { parse_record("1\n2\n1e400\n", "big.txt", o); }),
              AllOf(HasSubstr("big.txt:3"), HasSubstr("'1e400'")));
}

TEST(RecordReaderErrors, RowWithMissingCell) {
  EXPECT_THAT(input_error_of([] { read_record(data("bad_short_row.csv"), {}); }),
              AllOf(HasSubstr("bad_short_row.csv:6"), HasSubstr("1 cell(s), expected 2")));
}

TEST(RecordReaderErrors, NonUniformTimestampsSayByHowMuch) {
  EXPECT_THAT(input_error_of([] { read_record(data("bad_non_uniform.csv"), {}); }),
              AllOf(HasSubstr("bad_non_uniform.csv:9"), HasSubstr("non-uniform"),
                    HasSubstr("step 0.02"), HasSubstr("from line 8"), HasSubstr("median) step 0.01")));
}

TEST(RecordReaderErrors, NonMonotonicTimestamps) {
  EXPECT_THAT(input_error_of([] { read_record(data("bad_non_monotonic.csv"), {}); }),
              AllOf(HasSubstr("bad_non_monotonic.csv:6"), HasSubstr("must increase"),
                    HasSubstr("'0.025'"), HasSubstr("after t = 0.03 s on line 5")));
}

TEST(RecordReaderErrors, UnknownColumnListsTheColumns) {
  RecordReadOptions o;
  o.data_column = "rate_w_rad_s";
  EXPECT_THAT(input_error_of([&] { read_record(data("sim_three_axis.csv"), o); }),
              AllOf(HasSubstr("sim_three_axis.csv"), HasSubstr("'rate_w_rad_s'"),
                    HasSubstr("unknown column"), HasSubstr("rate_z_deg_s")));
  o.data_column = "5";
  EXPECT_THAT(input_error_of([&] { read_record(data("sim_three_axis.csv"), o); }),
              AllOf(HasSubstr("'5'"), HasSubstr("out of range"), HasSubstr("4 column(s)")));
  o.data_column = "0";
  EXPECT_THAT(input_error_of([&] { read_record(data("sim_three_axis.csv"), o); }),
              HasSubstr("numbered from 1"));
  o.data_column = "";
  o.time_column = "clock";
  EXPECT_THAT(input_error_of([&] { read_record(data("sim_three_axis.csv"), o); }),
              AllOf(HasSubstr("--time-column"), HasSubstr("'clock'")));
}

TEST(RecordReaderErrors, UnknownOrMismatchedUnit) {
  // --units (and --input-kind) are the command line's: a wrong one is a usage error.
  const auto usage_error_of = [](const RecordReadOptions& o) -> std::string {
    try {
      read_record(data("sim_single_axis.csv"), o);
    } catch (const UsageError& e) {
      return e.what();
    }
    ADD_FAILURE() << "no UsageError thrown";
    return {};
  };
  RecordReadOptions o;
  o.unit = "furlong/fortnight";
  EXPECT_THAT(usage_error_of(o), AllOf(HasSubstr("--units"), HasSubstr("'furlong/fortnight'"), HasSubstr("unknown unit")));
  o.unit = "deg";  // an angle unit for a rate record
  EXPECT_THAT(usage_error_of(o), AllOf(HasSubstr("--units"), HasSubstr("'deg'"), HasSubstr("angle")));
  EXPECT_THAT(input_error_of([] { read_record(data("bad_angle_column_as_rate.csv"), {}); }),
              AllOf(HasSubstr("bad_angle_column_as_rate.csv"), HasSubstr("'angle_x_rad'"),
                    HasSubstr("--input-kind")));
}

TEST(RecordReader, TimeColumnInMillisecondsIsConverted) {
  // bad_time_ms.csv steps by 10 ms: its time column is read in ms and converted.
  const Record r = read_record(data("bad_time_ms.csv"), {});
  EXPECT_EQ(r.info.time_column, "time_ms");
  EXPECT_EQ(r.info.data_column, "rate_x_rad_s");
  EXPECT_NEAR(r.series.sample_interval_s, 0.01, 1e-15);
}

TEST(RecordReaderErrors, TooFewSamples) {
  RecordReadOptions o;
  o.sample_rate_hz = 1.0;
  EXPECT_THAT(input_error_of([&] { parse_record("1.0\n", "one.txt", o); }),
              AllOf(HasSubstr("one.txt"), HasSubstr("too few samples: a rate record needs at least 2 "
                                                    "samples (this record has 1); the estimators need "
                                                    "adev 6, oadev 5")));
  o.kind = SampleKind::angle;
  EXPECT_THAT(input_error_of([&] { parse_record("1.0\n2.0\n", "two.txt", o); }),
              AllOf(HasSubstr("two.txt"), HasSubstr("at least 3")));
}

TEST(RecordReaderErrors, MissingFileAndDirectory) {
  EXPECT_THAT(input_error_of([] { read_record(data("no_such_file.csv"), {}); }),
              AllOf(HasSubstr("no_such_file.csv"), HasSubstr("cannot open")));
  EXPECT_THAT(input_error_of([] { read_record(std::string(GYRONOISE_TEST_DATA_DIR), {}); }),
              HasSubstr("directory"));
}

TEST(RecordReaderErrors, F64SizeAndNonFinite) {
  RecordReadOptions o;
  o.sample_rate_hz = 1.0;
  const auto odd = temp_file("odd.f64", std::string(12, '\0'));
  EXPECT_THAT(input_error_of([&] { read_record(odd.string(), o); }),
              AllOf(HasSubstr("odd.f64"), HasSubstr("12 bytes"), HasSubstr("8 bytes")));
  const auto nan = temp_file("nan.f64", f64_bytes({1.0, 2.0, std::numeric_limits<double>::quiet_NaN(), 4.0}));
  EXPECT_THAT(input_error_of([&] { read_record(nan.string(), o); }),
              AllOf(HasSubstr("nan.f64"), HasSubstr("sample 3 (byte offset 16)"), HasSubstr("finite")));
  o.data_column = "2";
  EXPECT_THAT(input_error_of([&] { read_record(odd.string(), o); }), HasSubstr("one column"));
}

TEST(RecordReaderErrors, BinaryGarbageIsQuotedSafely) {
  RecordReadOptions o;
  o.sample_rate_hz = 1.0;
  const std::string garbage = "1.0\n\x01\x02\xff\xfe" + std::string(200, 'x') + "\n";
  const std::string msg = input_error_of([&] { parse_record(garbage, "bin.txt", o); });
  EXPECT_THAT(msg, AllOf(HasSubstr("bin.txt:2"), HasSubstr("binary data"), HasSubstr("byte 0x01 at offset 4")));
  EXPECT_LT(msg.size(), 200u);
}

TEST(RecordReaderErrors, OptionsAreValidated) {
  // Option values wrong in themselves are usage errors (exit 2).
  const auto usage_error_of = [](const RecordReadOptions& o) -> std::string {
    try {
      o.validate();
    } catch (const UsageError& e) {
      return e.what();
    }
    ADD_FAILURE() << "no UsageError thrown";
    return {};
  };
  RecordReadOptions o;
  o.sample_rate_hz = -5.0;
  EXPECT_THAT(usage_error_of(o), HasSubstr("--rate"));
  o.sample_rate_hz = 0.0;
  o.time_tolerance = 0.0;
  EXPECT_THAT(usage_error_of(o), HasSubstr("--time-tolerance"));
  EXPECT_THAT(input_error_of([] { parse_record_format("xls"); }), HasSubstr("'xls'"));
}

TEST(RecordReader, UnknownUnitInTheColumnNameIsRefusedNotDefaulted) {
  // "x [furlong]" says the data have a unit the reader does not know: reading them as the
  // default rad/s would be wrong by an unknown factor. Refused, naming the unit; --units
  // overrides the column name.
  const std::string text = "time [s],x [furlong]\n0,1\n0.01,2\n0.02,1.5\n0.03,1.2\n0.04,3\n";
  const auto path = temp_file("furlong.csv", text);
  EXPECT_THAT(input_error_of([&] { read_record(path, {}); }),
              AllOf(HasSubstr("furlong.csv"), HasSubstr("'furlong'"), HasSubstr("not a known unit"),
                    HasSubstr("--units")));
  RecordReadOptions o;
  o.unit = "deg/h";
  EXPECT_EQ(read_record(path, o).series.unit.symbol, "deg/h");
  // An underscore that is no unit stays a plain name (the default unit, as before).
  const auto plain = temp_file("plain.csv", "time,gyro_x\n0,1\n0.01,2\n0.02,1.5\n0.03,1.2\n0.04,3\n");
  EXPECT_EQ(read_record(plain, {}).info.unit_origin, RecordInfo::UnitOrigin::default_unit);
}

TEST(RecordReader, QuotedNumbersAreNumbers) {
  // Spreadsheets and pandas' QUOTE_ALL quote every cell: "0.01","2" is the row 0.01, 2.
  const auto quoted = temp_file("quoted.csv", "\"time\",\"x\"\n\"0\",\"1\"\n\"0.01\",\"2\"\n\"0.02\",\"1.5\"\n\"0.03\",\"1.25\"\n");
  const Record r = read_record(quoted, {});
  EXPECT_EQ(r.series.values, (std::vector<double>{1, 2, 1.5, 1.25}));
  EXPECT_EQ(r.series.sample_interval_s, 0.01);
  // A quote that is not a pair around the whole cell is still no number.
  const auto broken = temp_file("broken.csv", "time,x\n0,1\n0.01,\"2\n0.02,1.5\n0.03,1.25\n");
  EXPECT_THAT(input_error_of([&] { read_record(broken, {}); }), HasSubstr("broken.csv:3"));
}

TEST(RecordReader, TimeColumnWithoutUnitPastSecondsAsksForTheUnit) {
  // rostopic echo -p writes "%time" in ns since 1970 and no unit: read as seconds it would
  // give a sample interval of 10^7 s. Refused with the unit its magnitude suggests;
  // --time-unit reads it; seconds since 1970 (1.7e9) are plausible seconds and accepted.
  std::string ns = "%time,field.x\n", s = "time,x\n", ms = "t_ms,x\n";
  for (int i = 0; i < 8; ++i) {
    const std::string x = std::to_string(1 + (i * 7) % 5);
    ns += std::to_string(1734567890000000000LL + 10000000LL * i) + "," + x + "\n";
    s += std::to_string(1734567890.0 + 0.01 * i) + "," + x + "\n";
    ms += std::to_string(10 * i) + "," + x + "\n";
  }
  const auto ros = temp_file("ros.csv", ns);
  EXPECT_THAT(input_error_of([&] { read_record(ros, {}); }),
              AllOf(HasSubstr("ros.csv:2"), HasSubstr("'%time'"), HasSubstr("--time-unit ns")));
  RecordReadOptions o;
  o.time_unit = "ns";
  // A double holds 1.7e18 to 256 ns: over 7 steps the mean step is off by up to 256/7 ns.
  EXPECT_NEAR(read_record(ros, o).series.sample_interval_s, 0.01, 256e-9 / 7);
  EXPECT_NEAR(read_record(temp_file("epoch_s.csv", s), {}).series.sample_interval_s, 0.01, 1e-6);
  // --time-unit overrides the unit the name states.
  const auto named = temp_file("t_ms.csv", ms);
  EXPECT_NEAR(read_record(named, {}).series.sample_interval_s, 0.01, 1e-12);
  o.time_unit = "s";
  EXPECT_NEAR(read_record(named, o).series.sample_interval_s, 10.0, 1e-9);
  o.time_unit = "fortnight";
  try {
    o.validate();
    ADD_FAILURE() << "--time-unit fortnight accepted";
  } catch (const UsageError& e) {
    EXPECT_THAT(std::string(e.what()), AllOf(HasSubstr("--time-unit"), HasSubstr("'fortnight'")));
  }
}

}  // namespace
}  // namespace gyronoise::io
