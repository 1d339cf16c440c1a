// Hostile record inputs, one table row each: the file's bytes and name, the options,
// and what must happen: read (with the samples' count, interval and first value), an
// InputError (exit 1) or a UsageError (exit 2), with a part of the message. Messages
// must also stay readable: short, no raw control bytes.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "gyronoise/analysis/allan.hpp"
#include "gyronoise/analysis/phase.hpp"
#include "gyronoise/core/error.hpp"
#include "gyronoise/io/record_reader.hpp"

namespace gyronoise::io {
namespace {

using ::testing::HasSubstr;

enum class Outcome { read, input_error, usage_error };

struct Hostile {
  const char* name;                // test row, also the file's stem
  const char* extension;           // ".csv", ".txt", ".f64", ...
  std::string bytes;               // the file's content
  std::function<void(RecordReadOptions&)> options;
  Outcome outcome;
  std::string expected;            // part of the message (errors)
  std::size_t samples = 0;         // read: sample count
  double tau0 = 0.0;               // read: sample interval, s
  double first = 0.0;              // read: first sample
  double tau_tolerance = 1e-9;     // read: relative
};

// n rows "t<sep>value" of times k * step (written in the given scale) and values.
std::string rows(int n, double step, const char* sep, double scale = 1.0) {
  std::string out;
  char line[96];
  for (int k = 0; k < n; ++k) {
    std::snprintf(line, sizeof line, "%.10g%s%.10g\n", k * step / scale, sep, 1e-3 * std::sin(0.7 * k + 0.3));
    out += line;
  }
  return out;
}

std::string lines_of(int n, const char* text) {
  std::string out;
  for (int k = 0; k < n; ++k) out += text;
  return out;
}

std::string repeat(std::size_t n, char c) { return std::string(n, c); }

// Bytes for a failure message: printable, and not too many.
std::string shown_for_test(const std::string& bytes) {
  std::string out;
  for (const char c : bytes.substr(0, 300)) {
    const auto u = static_cast<unsigned char>(c);
    out += u >= 0x20 && u < 0x7f ? std::string(1, c) : "\\x" + std::to_string(u);
  }
  return out;
}

const auto none = [](RecordReadOptions&) {};
const auto at_rate = [](RecordReadOptions& o) { o.sample_rate_hz = 100.0; };
const auto decimal_comma = [](RecordReadOptions& o) {
  o.decimal_comma = true;
  o.sample_rate_hz = 100.0;
};

const double kFirst = 1e-3 * std::sin(0.3);

std::vector<Hostile> table() {
  std::vector<Hostile> t;
  // 1. Decimal commas.
  t.push_back({"decimal_comma_single_column", ".txt", "0,0013568\n0,0014102\n0,0012999\n", at_rate,
               Outcome::input_error, ".txt:1: value '0,0013568'"});
  t.push_back({"decimal_comma_single_column_named", ".txt", "0,0013568\n0,0014102\n", at_rate,
               Outcome::input_error, "--decimal-comma"});
  t.push_back({"decimal_comma_after_a_header", ".txt", "rate\n0,0013568\n0,0014102\n0,0012999\n", at_rate,
               Outcome::input_error, ":2: value '0,0013568': the values are written with a decimal comma"});
  t.push_back({"decimal_comma_semicolon_csv", ".csv", "t;rate\n0;0,0013\n0,01;0,0014\n0,02;0,0012\n", none,
               Outcome::input_error, "--decimal-comma"});
  t.push_back({"decimal_comma_semicolon_csv_read", ".csv", "t;rate\n0;0,0013\n0,01;0,0014\n0,02;0,0012\n",
               [](RecordReadOptions& o) { o.decimal_comma = true; }, Outcome::read, "", 3, 0.01, 0.0013});
  t.push_back({"decimal_comma_headerless_semicolon", ".txt", "0;0,0013\n0,01;0,0014\n", none,
               Outcome::input_error, "decimal comma"});
  t.push_back({"decimal_comma_blank_separated", ".txt", "0,001 0,0013\n0,002 0,0014\n", none,
               Outcome::input_error, "decimal comma"});
  t.push_back({"decimal_comma_blank_separated_read", ".txt", "0,001 0,0013\n0,002 0,0014\n0,003 0,0015\n",
               [](RecordReadOptions& o) {
                 o.decimal_comma = true;
                 o.data_column = "2";
                 o.sample_rate_hz = 1000.0;
               },
               Outcome::read, "", 3, 1e-3, 0.0013});
  t.push_back({"decimal_comma_with_exponent", ".txt", "rate\n1,5e-3\n1,6e-3\n", at_rate, Outcome::input_error,
               "decimal comma"});
  t.push_back({"integer_csv_is_not_decimal_comma", ".csv", "1,5\n2,6\n3,7\n",
               [](RecordReadOptions& o) {
                 o.data_column = "2";
                 o.sample_rate_hz = 1.0;
               },
               Outcome::read, "", 3, 1.0, 5.0});
  t.push_back({"decimal_comma_on_f64", ".f64", std::string(16, '\0'), decimal_comma, Outcome::usage_error,
               "--decimal-comma"});
  // 2. Time columns in other units, and ambiguous ones.
  t.push_back({"time_ms", ".csv", "t_ms,rate_x_rad_s\n" + rows(20, 0.01, ",", 1e-3), none, Outcome::read, "",
               20, 0.01, kFirst});
  t.push_back({"time_underscore_ms", ".csv", "time_ms,rate\n" + rows(20, 0.01, ",", 1e-3), none, Outcome::read,
               "", 20, 0.01, kFirst});
  t.push_back({"time_us", ".csv", "time_us,rate\n" + rows(20, 0.001, ",", 1e-6), none, Outcome::read, "", 20,
               0.001, kFirst});
  t.push_back({"timestamp_ns", ".csv", "timestamp_ns,rate\n" + rows(20, 0.005, ",", 1e-9), none, Outcome::read,
               "", 20, 0.005, kFirst});
  t.push_back({"stamp_ns", ".csv", "stamp_ns,rate\n" + rows(20, 0.005, ",", 1e-9), none, Outcome::read, "", 20,
               0.005, kFirst});
  t.push_back({"time_bracket_s", ".csv", "time [s],rate\n" + rows(20, 0.1, ","), none, Outcome::read, "", 20, 0.1,
               kFirst});
  t.push_back({"time_paren_ms", ".csv", "time (ms),rate\n" + rows(20, 0.1, ",", 1e-3), none, Outcome::read, "", 20,
               0.1, kFirst});
  t.push_back({"t_s", ".csv", "t_s,rate\n" + rows(20, 0.1, ","), none, Outcome::read, "", 20, 0.1, kFirst});
  t.push_back({"time_in_minutes", ".csv", "t_min,rate\n" + rows(20, 60.0, ",", 60.0), none, Outcome::read, "", 20,
               60.0, kFirst});
  t.push_back({"two_time_columns", ".csv", "t_s,time,rate\n0,0,1\n1,1,2\n", none, Outcome::input_error,
               "ambiguous time column: 't_s' (column 1) and 'time' (column 2)"});
  t.push_back({"two_time_columns_names_the_option", ".csv", "t_s,time,rate\n0,0,1\n1,1,2\n", none,
               Outcome::input_error, "--time-column"});
  t.push_back({"two_time_columns_one_chosen", ".csv", "t_s,time,rate\n0,5,1\n1,6,2\n2,7,3\n",
               [](RecordReadOptions& o) { o.time_column = "t_s"; }, Outcome::read, "", 3, 1.0, 1.0});
  t.push_back({"two_time_columns_none_used", ".csv", "t_s,time,rate\n0,5,1\n1,6,2\n2,7,3\n",
               [](RecordReadOptions& o) {
                 o.time_column = "none";
                 o.sample_rate_hz = 2.0;
               },
               Outcome::read, "", 3, 0.5, 1.0});
  // 3. Two columns of one name.
  t.push_back({"two_rate_columns", ".csv", "t_s,rate,rate\n0,1,2\n1,3,4\n",
               [](RecordReadOptions& o) { o.data_column = "rate"; }, Outcome::input_error,
               "'rate' (column 2) and 'rate' (column 3)"});
  // 5. Encodings, line ends, compression, delimiters.
  t.push_back({"cr_only_line_ends", ".csv", "t_s,rate\r0,1\r0.5,2\r1,3\r", none, Outcome::read, "", 3, 0.5, 1.0});
  t.push_back({"crlf_line_ends", ".csv", "t_s,rate\r\n0,1\r\n0.5,2\r\n1,3\r\n", none, Outcome::read, "", 3, 0.5,
               1.0});
  t.push_back({"utf8_bom", ".csv", "\xEF\xBB\xBFt_s,rate\n0,1\n0.5,2\n", none, Outcome::read, "", 2, 0.5, 1.0});
  t.push_back({"utf16_le_bom", ".csv", std::string("\xFF\xFEt\0_\0s\0,\0r\0\n\0", 14), none, Outcome::input_error,
               "UTF-16 text: convert it to UTF-8"});
  t.push_back({"utf16_be_bom", ".txt", std::string("\xFE\xFF\0t\0_\0s\0\n", 10), none, Outcome::input_error,
               "UTF-16"});
  t.push_back({"utf16_without_bom", ".txt", std::string("r\0a\0t\0e\0\n\0" "1\0\n\0" "2\0\n\0", 18), none,
               Outcome::input_error, "UTF-16"});
  t.push_back({"gzip", ".csv", std::string("\x1f\x8b\x08\0\0\0\0\0\0\x03", 10) + "junk", none, Outcome::input_error,
               "gzip-compressed"});
  t.push_back({"xz", ".csv", "\xFD" "7zXZ" + std::string(1, '\0') + "junk", none, Outcome::input_error, "xz-compressed"});
  t.push_back({"zip", ".csv", "PK\x03\x04junk", none, Outcome::input_error, "zip archive"});
  t.push_back({"binary_with_nul", ".txt", "1.0\n2.0\n" + std::string("\0\x07\x80", 3), at_rate, Outcome::input_error,
               "binary data, not text: byte 0x00 at offset 8"});
  t.push_back({"binary_control_bytes", ".csv", "t_s,rate\n\x01\x02\x03,4\n", none, Outcome::input_error,
               ":2: binary data"});
  t.push_back({"tab_separated_csv", ".csv", "t_s\trate\n0\t1\n0.5\t2\n1\t3\n", none, Outcome::read, "", 3, 0.5, 1.0});
  t.push_back({"semicolon_csv", ".csv", "t_s;rate\n0;1\n0.5;2\n1;3\n", none, Outcome::read, "", 3, 0.5, 1.0});
  t.push_back({"semicolon_txt", ".txt", "t_s;rate\n0;1\n0.5;2\n1;3\n", none, Outcome::read, "", 3, 0.5, 1.0});
  t.push_back({"semicolon_forced_text", ".txt", "rate\n0;1\n0.5;2\n",
               [](RecordReadOptions& o) {
                 o.format = RecordFormat::text;
                 o.sample_rate_hz = 1.0;
               },
               Outcome::input_error, "separated by ';'"});
  t.push_back({"non_utf8_name_is_escaped", ".csv", "t_s,ra\xFFte\n0,1\n1,2\n",
               [](RecordReadOptions& o) { o.data_column = "nosuch"; }, Outcome::input_error, "ra\\xFFte"});
  t.push_back({"utf8_name_is_kept", ".csv", "t_s,rate [\xC2\xB0/s]\n0,1\n1,2\n",
               [](RecordReadOptions& o) { o.data_column = "nosuch"; }, Outcome::input_error,
               "rate [\xC2\xB0/s]"});
  // 6. Sizes and counts.
  t.push_back({"empty_file", ".csv", "", none, Outcome::input_error, "the file is empty"});
  t.push_back({"only_header", ".csv", "t_s,rate\n", none, Outcome::input_error, "no data rows"});
  t.push_back({"only_comments", ".txt", "# a\n\n# b\n", at_rate, Outcome::input_error, "only blank lines"});
  t.push_back({"one_sample", ".txt", "1.0\n", at_rate, Outcome::input_error, "needs at least 2 samples (this record has 1)"});
  t.push_back({"nan_text", ".txt", "rate\n1\nnan\n", at_rate, Outcome::input_error, "finite"});
  t.push_back({"inf_text", ".txt", "rate\n1\n-inf\n", at_rate, Outcome::input_error, "finite"});
  t.push_back({"huge_exponent", ".txt", "rate\n1\n1e999\n", at_rate, Outcome::input_error, "1e999"});
  t.push_back({"hex_float", ".txt", "rate\n1\n0x1p3\n", at_rate, Outcome::input_error, "'0x1p3': not a number"});
  t.push_back({"trailing_junk", ".txt", "rate\n1\n1.5abc\n", at_rate, Outcome::input_error, "'1.5abc': not a number"});
  t.push_back({"differing_cell_counts", ".csv", "t_s,rate\n0,1\n1,2,3\n", none, Outcome::input_error,
               ":3: value '1,2,3': row has 3 cell(s), expected 2"});
  t.push_back({"decimal_comma_in_a_comma_csv_row", ".csv", "t_s,rate\n0,0,0013\n", none, Outcome::input_error,
               "--decimal-comma"});
  t.push_back({"very_long_line", ".txt", "rate\n1\n" + repeat(1'000'000, '7') + "x\n", at_rate,
               Outcome::input_error, "not a number"});
  t.push_back({"header_of_a_million_characters", ".csv", repeat(1'000'000, 'h') + ",t_s\n1,0\n2,1\n",
               [](RecordReadOptions& o) { o.data_column = "nosuch"; }, Outcome::input_error, "hhhh..."});
  t.push_back({"f64_size_not_multiple_of_8", ".f64", std::string(12, '\0'), at_rate, Outcome::input_error,
               "not a whole number of float64 samples"});
  // 8. The sample rate: a value of its own range, and times that stay finite.
  t.push_back({"rate_1e308", ".f64", std::string(32, '\0'), [](RecordReadOptions& o) { o.sample_rate_hz = 1e308; },
               Outcome::usage_error, "--rate"});
  t.push_back({"rate_1e_minus_300", ".f64", std::string(32, '\0'),
               [](RecordReadOptions& o) { o.sample_rate_hz = 1e-300; }, Outcome::usage_error, "--rate"});
  t.push_back({"rate_nan", ".txt", "1\n2\n", [](RecordReadOptions& o) { o.sample_rate_hz = std::nan(""); },
               Outcome::usage_error, "--rate"});
  t.push_back({"time_step_too_small", ".csv", "t_s,rate\n0,1\n1e-15,2\n2e-15,3\n", none, Outcome::input_error,
               "outside [1e-12, 1e+09] s"});
  t.push_back({"time_tolerance_zero", ".txt", "1\n2\n",
               [](RecordReadOptions& o) {
                 o.sample_rate_hz = 1.0;
                 o.time_tolerance = 0.0;
               },
               Outcome::usage_error, "--time-tolerance"});
  // Cases beyond the table of docs/reliability.md, "Where each case is tested".
  {
    std::string epoch = "timestamp_ns,rate\n";
    for (int k = 0; k < 50; ++k)
      epoch += std::to_string(1'700'000'000'000'000'000LL + 1'000'000LL * k) + "," + std::to_string(k % 3) + "\n";
    // 1.7e18 ns parse to doubles 256 ns apart: over 49 ms the mean step is good to ~5e-6.
    t.push_back({"epoch_timestamps_in_ns", ".csv", epoch, none, Outcome::read, "", 50, 1e-3, 0.0, 1e-5});
  }
  t.push_back({"bom_and_cr_only", ".csv", "\xEF\xBB\xBFt_s;rate\r0;1\r0.5;2\r1;3\r", none, Outcome::read, "", 3, 0.5,
               1.0});
  t.push_back({"column_index_overflow", ".csv", "t_s,rate\n0,1\n1,2\n",
               [](RecordReadOptions& o) { o.data_column = "99999999999999999999999"; }, Outcome::input_error,
               "column index out of range"});
  t.push_back({"column_index_zero", ".csv", "t_s,rate\n0,1\n1,2\n", [](RecordReadOptions& o) { o.data_column = "0"; },
               Outcome::input_error, "column index out of range"});
  t.push_back({"f64_that_is_text", ".f64", "t_s,rate\n0,1\n1,2\n0.5,30\n", at_rate, Outcome::input_error,
               "text, not raw float64"});
  t.push_back({"f64_that_is_gzip", ".f64", std::string("\x1f\x8b\x08\0\0\0\0\0", 8), at_rate, Outcome::input_error,
               "not raw float64 but gzip-compressed"});
  t.push_back({"whitespace_only", ".txt", "  \n\t\n \r\n", at_rate, Outcome::input_error, "only blank lines"});
  t.push_back({"quoted_header_names", ".csv", "\"t_s\",\"rate\"\n0,1\n1,2\n", none, Outcome::read, "", 2, 1.0, 1.0});
  t.push_back({"time_named_with_a_non_time_unit_is_data", ".csv", "time [deg],rate\n0,1\n1,2\n", at_rate,
               Outcome::input_error, "'time [deg]': the column name gives the unit deg (angle)"});
  t.push_back({"negative_time_step", ".csv", "t_s,rate\n1,1\n0,2\n", none, Outcome::input_error,
               "timestamps must increase"});
  return t;
}

class HostileRecord : public ::testing::TestWithParam<Hostile> {};

std::filesystem::path write_file(const Hostile& h) {
  const auto dir = std::filesystem::temp_directory_path() / ("gyronoise_hostile." + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto path = dir / (std::string(h.name) + h.extension);
  std::ofstream(path, std::ios::binary) << h.bytes;
  return path;
}

// A message a person can read: bounded, and no raw control byte.
void expect_readable(const std::string& message) {
  EXPECT_LT(message.size(), 600u) << message.substr(0, 600);
  for (const char c : message)
    EXPECT_FALSE(static_cast<unsigned char>(c) < 0x20) << "raw control byte in: " << message.substr(0, 200);
}

TEST_P(HostileRecord, BehavesAsTheTableSays) {
  const Hostile& h = GetParam();
  const auto path = write_file(h);
  RecordReadOptions o;
  h.options(o);
  try {
    const Record r = read_record(path.string(), o);
    ASSERT_EQ(h.outcome, Outcome::read) << "read, expected an error with: " << h.expected;
    EXPECT_EQ(r.series.values.size(), h.samples);
    EXPECT_NEAR(r.series.sample_interval_s, h.tau0, h.tau_tolerance * h.tau0);
    ASSERT_FALSE(r.series.values.empty());
    EXPECT_NEAR(r.series.values.front(), h.first, 1e-9 * std::abs(h.first));  // %.10g text
  } catch (const InputError& e) {
    EXPECT_EQ(h.outcome, Outcome::input_error) << e.what();
    EXPECT_THAT(e.what(), HasSubstr(h.expected));
    EXPECT_THAT(e.what(), HasSubstr(std::string(h.name)));  // the file is named
    expect_readable(e.what());
  } catch (const UsageError& e) {
    EXPECT_EQ(h.outcome, Outcome::usage_error) << e.what();
    EXPECT_THAT(e.what(), HasSubstr(h.expected));
    expect_readable(e.what());
  }
  std::filesystem::remove(path);
}

INSTANTIATE_TEST_SUITE_P(Table, HostileRecord, ::testing::ValuesIn(table()),
                         [](const ::testing::TestParamInfo<Hostile>& p) { return std::string(p.param.name); });

// Inputs that are not regular files.
TEST(HostileRecordSource, DirectoryIsNamed) {
  try {
    read_record(std::filesystem::temp_directory_path().string(), {});
    ADD_FAILURE() << "a directory was read";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("is a directory"));
  }
}

// Runs f in a child process whose address space is limited to what it uses now plus
// `headroom` bytes; returns the child's exit code: 0 read, 1 InputError, 2 UsageError,
// 3 anything else (e.g. std::bad_alloc), 4 killed.
int in_limited_child(std::size_t headroom, const std::function<void()>& f) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::ifstream statm("/proc/self/statm");
    std::size_t pages = 0;
    statm >> pages;
    const auto used = pages * static_cast<std::size_t>(::sysconf(_SC_PAGESIZE));
    const rlimit limit{used + headroom, used + headroom};
    ::setrlimit(RLIMIT_AS, &limit);
    int code = 3;
    try {
      f();
      code = 0;
    } catch (const InputError&) {
      code = 1;
    } catch (const UsageError&) {
      code = 2;
    } catch (...) {
      code = 3;
    }
    ::_exit(code);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 4;
}

TEST(HostileRecordSource, DevZeroAsTextStopsAtOnce) {
  if (!std::filesystem::exists("/dev/zero")) GTEST_SKIP() << "no /dev/zero";
  RecordReadOptions o;
  o.sample_rate_hz = 1.0;
  EXPECT_EQ(in_limited_child(std::size_t{256} << 20, [&] { read_record("/dev/zero", o); }), 1);
  try {
    read_record("/dev/zero", o);
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("binary data"));
  }
}

TEST(HostileRecordSource, DevZeroAsFloat64IsBoundedByMemory) {
  if (!std::filesystem::exists("/dev/zero")) GTEST_SKIP() << "no /dev/zero";
  RecordReadOptions o;
  o.sample_rate_hz = 1.0;
  o.format = RecordFormat::f64;
  // 256 MiB of room: the stream stops at half of it, an InputError, never bad_alloc.
  EXPECT_EQ(in_limited_child(std::size_t{256} << 20, [&] { read_record("/dev/zero", o); }), 1);
}

TEST(HostileRecordSource, SampleVectorIsCheckedAgainstMemoryBeforeAllocating) {
  // 16 MiB of "0\n" lines: 8 Mi samples, a 64 MiB sample vector, with 40 MiB of room
  // besides the mapped file. Refused up front with the bytes needed (exit code 1 only
  // for that message), not std::bad_alloc (3).
  const Hostile h{"many_lines", ".txt", lines_of(8 << 20, "0\n"), none, Outcome::input_error, ""};
  const auto path = write_file(h);
  RecordReadOptions o;
  o.sample_rate_hz = 1.0;
  const int code = in_limited_child((std::size_t{16} + 40) << 20, [&] {
    try {
      read_record(path.string(), o);
    } catch (const InputError& e) {
      const std::string m = e.what();
      if (m.find(" bytes of memory, and ") == std::string::npos) ::_exit(5);
      throw;
    }
  });
  EXPECT_EQ(code, 1);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace gyronoise::io

namespace gyronoise::io {
namespace {

// Seeded random mutations of good records: whatever the bytes, the reader gives a
// record without NaN or infinity, or an InputError / UsageError; never another
// exception (which the CLI would report as an internal error, exit 3).
TEST(HostileRecordMutations, OnlyInputOrUsageErrors) {
  const std::vector<std::string> seeds{
      "t_s,rate_x_rad_s\n" + rows(40, 0.01, ","),
      "t_ms;rate\n" + rows(40, 0.01, ";", 1e-3),
      "# comment\nrate\n" + rows(40, 0.01, " "),
      rows(40, 0.01, "\t"),
      "0,0013\n0,0014\n0,0012\n0,0011\n0,0013\n0,0016\n",
  };
  const std::string alphabet = std::string("0123456789.,;-+eE \t\r\n#\"xn") + std::string(1, '\0') + "\xFF\xFE\x1f\x8b";
  std::mt19937_64 rng(20261216);
  const auto pick = [&](std::size_t n) { return static_cast<std::size_t>(rng() % n); };
  long runs = 0, read = 0;
  for (int i = 0; i < 3000; ++i) {
    std::string bytes = seeds[pick(seeds.size())];
    const std::size_t edits = 1 + pick(6);
    for (std::size_t k = 0; k < edits && !bytes.empty(); ++k) {
      const std::size_t at = pick(bytes.size());
      const char c = alphabet[pick(alphabet.size())];
      switch (pick(4)) {
        case 0: bytes[at] = c; break;
        case 1: bytes.insert(bytes.begin() + static_cast<std::ptrdiff_t>(at), c); break;
        case 2: bytes.erase(at, 1 + pick(8)); break;
        default: bytes.insert(at, std::string(1 + pick(300), c)); break;
      }
    }
    RecordReadOptions o;
    o.sample_rate_hz = pick(2) ? 100.0 : 0.0;
    o.decimal_comma = pick(4) == 0;
    if (pick(3) == 0) o.data_column = std::to_string(1 + pick(3));
    if (pick(5) == 0) o.time_column = pick(2) ? "none" : "1";
    if (pick(4) == 0) o.kind = SampleKind::angle;
    const char* names[] = {"m.csv", "m.txt", "m.f64", "-"};
    const std::string source = names[pick(4)];
    ++runs;
    try {
      const Record r = parse_record(bytes, source, o);
      ++read;
      for (const double v : r.series.values) ASSERT_TRUE(std::isfinite(v)) << bytes;
      ASSERT_TRUE(std::isfinite(r.series.sample_interval_s) && r.series.sample_interval_s > 0.0);
      // And what allan and fit do next: the record's checks, then an estimator.
      analysis::check_record_length(analysis::Estimator::oadev, r.series, source);
      const std::vector<double> x = analysis::record_phase(r.series, source);
      const analysis::AllanCurve curve = analysis::allan(analysis::Estimator::oadev, x, r.series.sample_interval_s, {});
      for (const auto& p : curve.points) ASSERT_TRUE(std::isfinite(p.deviation) && p.deviation > 0.0) << shown_for_test(bytes);
    } catch (const InputError&) {
    } catch (const UsageError&) {
    } catch (const std::exception& e) {
      ADD_FAILURE() << "exception " << e.what() << " for " << shown_for_test(bytes);
    }
  }
  EXPECT_EQ(runs, 3000);
  EXPECT_GT(read, 0);  // some mutations still read: the test exercises both paths
}

}  // namespace
}  // namespace gyronoise::io
