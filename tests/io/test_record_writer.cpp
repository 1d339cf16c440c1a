// Simulated-record writers: exact header, lossless numbers, byte-identical output, and
// files that io::read_record reads back as they are (units from the column name).
#include <gtest/gtest.h>
#include <unistd.h>

#include <bit>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "gyronoise/core/error.hpp"
#include "gyronoise/core/units.hpp"
#include "gyronoise/io/record_reader.hpp"
#include "gyronoise/io/record_writer.hpp"
#include "file_support.hpp"

namespace {

using gyronoise::test::slurp;

namespace fs = std::filesystem;
namespace units = gyronoise::units;
using gyronoise::TimeSeries;
namespace io = gyronoise::io;

/// Values with long decimal expansions and both signs, so a lossy format shows.
TimeSeries series(const std::string& name, double scale, std::size_t n = 257) {
  TimeSeries s;
  s.name = name;
  s.sample_interval_s = 0.01;
  for (std::size_t i = 0; i < n; ++i)
    s.values.push_back(scale * (static_cast<double>(i % 17) - 8.0) / 3.0 + scale * 1e-9 / 7.0);
  return s;
}

class TempDir {
 public:
  TempDir() : path_(fs::temp_directory_path() / ("gyronoise_rw_" + std::to_string(::getpid()) + "_" +
                                                 std::to_string(counter_++))) {
    fs::create_directories(path_);
  }
  ~TempDir() { fs::remove_all(path_); }
  const fs::path& path() const { return path_; }

 private:
  static inline int counter_ = 0;
  fs::path path_;
};

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

TEST(RecordWriter, ColumnSuffixIsTheCanonicalSymbolWithUnderscores) {
  EXPECT_EQ(io::unit_column_suffix(units::find_unit("rad/s")), "rad_s");
  EXPECT_EQ(io::unit_column_suffix(units::find_unit("deg/s")), "deg_s");
  EXPECT_EQ(io::unit_column_suffix(units::find_unit("dps")), "deg_s");  // alias -> canonical
  EXPECT_EQ(io::unit_column_suffix(units::find_unit("deg/hr")), "deg_h");
  EXPECT_EQ(io::rate_column_name("x", units::find_unit("urad/s")), "rate_x_urad_s");
  // Every rate unit's suffix is read back as that unit by the record reader.
  for (auto symbol : units::symbols(units::Dimension::rate)) {
    const auto& unit = units::find_unit(symbol);
    const auto back = io::unit_from_column_name(io::rate_column_name("x", unit));
    ASSERT_TRUE(back.has_value()) << symbol;
    EXPECT_EQ(back->symbol, unit.symbol);
  }
}

TEST(RecordWriter, CsvHeaderAndNumbersAreExact) {
  TempDir dir;
  const std::vector<TimeSeries> axes{series("x", 1e-3), series("y", -2e-4)};
  io::write_csv_record(dir.path() / "data.csv", axes, units::find_unit("rad/s"));
  const auto lines = lines_of(slurp(dir.path() / "data.csv"));
  ASSERT_EQ(lines.size(), axes[0].values.size() + 1);
  EXPECT_EQ(lines[0], "t_s,rate_x_rad_s,rate_y_rad_s");
  EXPECT_EQ(lines[8].rfind("0.07,", 0), 0u) << "t = n / fs prints the decimal time: " << lines[8];
  for (std::size_t n = 0; n < axes[0].values.size(); ++n) {
    std::istringstream row(lines[n + 1]);
    std::string t, x, y;
    std::getline(row, t, ',');
    std::getline(row, x, ',');
    std::getline(row, y, ',');
    EXPECT_EQ(std::strtod(t.c_str(), nullptr), static_cast<double>(n) / 100.0);
    EXPECT_EQ(std::strtod(x.c_str(), nullptr), axes[0].values[n]) << "row " << n;  // bit-exact
    EXPECT_EQ(std::strtod(y.c_str(), nullptr), axes[1].values[n]) << "row " << n;
  }
}

TEST(RecordWriter, CsvInOtherUnitsIsConvertedAndSaysSo) {
  TempDir dir;
  const std::vector<TimeSeries> axes{series("z", 1e-3)};
  const auto& deg_h = units::find_unit("deg/h");
  io::write_csv_record(dir.path() / "data.csv", axes, deg_h);
  const auto lines = lines_of(slurp(dir.path() / "data.csv"));
  EXPECT_EQ(lines[0], "t_s,rate_z_deg_h");
  // The record reader takes the unit from the header and gives the values back in it.
  const io::Record r = io::read_record((dir.path() / "data.csv").string(), {});
  EXPECT_EQ(r.series.unit.symbol, "deg/h");
  ASSERT_EQ(r.series.values.size(), axes[0].values.size());
  for (std::size_t n = 0; n < r.series.values.size(); ++n)
    EXPECT_DOUBLE_EQ(units::to_si(r.series.values[n], deg_h), axes[0].values[n]);
  EXPECT_NEAR(r.series.sample_rate_hz(), 100.0, 1e-9);
}

TEST(RecordWriter, OutputIsByteIdenticalForIdenticalSamples) {
  TempDir a, b;
  const std::vector<TimeSeries> axes{series("x", 1e-3), series("y", 3e-3)};
  io::write_record(a.path(), axes, io::RecordWriteFormat::csv, units::find_unit("deg/s"));
  io::write_record(b.path(), axes, io::RecordWriteFormat::csv, units::find_unit("deg/s"));
  EXPECT_EQ(slurp(a.path() / "data.csv"), slurp(b.path() / "data.csv"));
}

TEST(RecordWriter, F64IsLittleEndianFloat64InRadPerSecond) {
  TempDir dir;
  const TimeSeries x = series("x", 1e-3);
  io::write_f64_record(dir.path() / "x.f64", x);
  const std::string bytes = slurp(dir.path() / "x.f64");
  ASSERT_EQ(bytes.size(), x.values.size() * 8);
  for (std::size_t n = 0; n < x.values.size(); ++n) {
    std::uint64_t word = 0;
    for (int b = 7; b >= 0; --b)  // little-endian: byte 0 is the least significant
      word = (word << 8) | static_cast<unsigned char>(bytes[n * 8 + static_cast<std::size_t>(b)]);
    EXPECT_EQ(std::bit_cast<double>(word), x.values[n]);
  }
  io::RecordReadOptions options;
  options.sample_rate_hz = 100.0;
  const io::Record r = io::read_record((dir.path() / "x.f64").string(), options);
  EXPECT_EQ(r.series.values, x.values);
}

TEST(RecordWriter, F64WritesOneFilePerAxis) {
  TempDir one, three;
  const auto rad_s = units::find_unit("rad/s");
  const auto single = io::write_record(one.path(), std::vector{series("x", 1.0)},
                                       io::RecordWriteFormat::f64, rad_s);
  ASSERT_EQ(single.files.size(), 1u);
  EXPECT_EQ(single.files[0].path, "data.f64");
  EXPECT_TRUE(fs::exists(one.path() / "data.f64"));
  const auto multi = io::write_record(
      three.path(), std::vector{series("x", 1.0), series("y", 2.0), series("z", 3.0)},
      io::RecordWriteFormat::f64, rad_s);
  ASSERT_EQ(multi.files.size(), 3u);
  for (const char* axis : {"x", "y", "z"})
    EXPECT_TRUE(fs::exists(three.path() / ("data_" + std::string(axis) + ".f64"))) << axis;
  EXPECT_EQ(multi.format, "f64");
  EXPECT_EQ(multi.unit, "rad/s");
}

TEST(RecordWriter, CsvRecordFilesNameTheColumns) {
  TempDir dir;
  const auto rec = io::write_record(dir.path(), std::vector{series("x", 1.0), series("y", 2.0)},
                                    io::RecordWriteFormat::csv, units::find_unit("deg/s"));
  ASSERT_EQ(rec.files.size(), 2u);
  EXPECT_EQ(rec.files[1].path, "data.csv");
  EXPECT_EQ(rec.files[1].column, "rate_y_deg_s");
  EXPECT_EQ(rec.unit, "deg/s");
}

TEST(RecordWriter, UnwritablePathThrowsAndLeavesNothing) {
  TempDir dir;
  EXPECT_THROW(io::write_csv_record(dir.path() / "missing_subdir" / "data.csv",
                                    std::vector{series("x", 1.0)}, units::find_unit("rad/s")),
               gyronoise::InputError);
  EXPECT_TRUE(fs::is_empty(dir.path()));
}

}  // namespace
