// io::write_run over io::RecordBlocks (a record written block by block as it is
// generated): the bytes of write_run of the whole record for any block size, a
// non-finite sample in a late block refused with nothing changed, the blocks of a
// simulator::RecordStream, and the disk-space check's need.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "gyronoise/core/error.hpp"
#include "gyronoise/core/units.hpp"
#include "gyronoise/io/output_run.hpp"
#include "gyronoise/io/record_writer.hpp"
#include "gyronoise/simulator/record_stream.hpp"
#include "gyronoise/simulator/simulate.hpp"
#include "file_support.hpp"

namespace {

using gyronoise::test::slurp;
using gyronoise::test::entries;

namespace fs = std::filesystem;
namespace io = gyronoise::io;
namespace units = gyronoise::units;
namespace sim = gyronoise::simulator;
using gyronoise::InputError;
using gyronoise::TimeSeries;

TimeSeries axis(const std::string& name, std::size_t n, double scale) {
  TimeSeries s;
  s.name = name;
  s.sample_interval_s = 0.01;
  for (std::size_t i = 0; i < n; ++i) s.values.push_back(scale * std::sin(0.37 * static_cast<double>(i)) / 3.0);
  return s;
}

sim::Truth small_truth() {
  sim::Truth t;
  t.scenario_name = "blocks";
  t.generator_version = "test";
  t.sample_rate_hz = 100;
  t.duration_s = 1;
  t.flicker_method = "none";
  return t;
}

/// `axes` handed out `block` samples at a time.
io::RecordBlocks blocks_of(const std::vector<TimeSeries>& axes, std::size_t block) {
  io::RecordBlocks b;
  for (const auto& a : axes) {
    TimeSeries layout = a;
    layout.values.clear();
    b.layout.push_back(layout);
  }
  b.samples = axes.front().values.size();
  auto position = std::make_shared<std::size_t>(0);
  b.next = [&axes, block, position](std::vector<TimeSeries>& out) {
    const std::size_t count = std::min(block, axes.front().values.size() - *position);
    for (std::size_t a = 0; a < axes.size(); ++a)
      out[a].values.assign(axes[a].values.begin() + static_cast<std::ptrdiff_t>(*position),
                           axes[a].values.begin() + static_cast<std::ptrdiff_t>(*position + count));
    *position += count;
    return count;
  };
  return b;
}

class OutputRunBlocks : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("gyronoise_blocks_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "whole");
    fs::create_directories(dir_ / "blocks");
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(OutputRunBlocks, SameBytesAsTheWholeRecordForAnyBlockSize) {
  const std::vector<std::vector<TimeSeries>> records{{axis("x", 1000, 1e-3)},
                                                     {axis("x", 1000, 1e-3), axis("y", 1000, 2e5), axis("z", 1000, 1)}};
  for (const auto& axes : records)
    for (const auto format : {io::RecordWriteFormat::csv, io::RecordWriteFormat::f64})
      for (const char* unit : {"rad/s", "deg/h"}) {
        if (format == io::RecordWriteFormat::f64 && std::string(unit) != "rad/s") continue;
        const units::Unit& u = units::find_unit(unit, units::Dimension::rate);
        const io::RecordFiles whole = io::write_run(dir_ / "whole", axes, format, u, small_truth());
        for (const std::size_t block : {std::size_t{1}, std::size_t{7}, std::size_t{999}, std::size_t{1000}, std::size_t{5000}}) {
          SCOPED_TRACE(std::to_string(axes.size()) + " axes, " + whole.format + ", " + unit + ", block " + std::to_string(block));
          const io::RecordFiles blocks = io::write_run(dir_ / "blocks", blocks_of(axes, block), format, u, small_truth());
          EXPECT_EQ(blocks, whole);
          ASSERT_EQ(entries(dir_ / "blocks"), entries(dir_ / "whole"));
          for (const auto& name : entries(dir_ / "whole"))
            EXPECT_TRUE(slurp(dir_ / "blocks" / name) == slurp(dir_ / "whole" / name)) << name;
          EXPECT_NO_THROW(io::check_run_directory(dir_ / "blocks"));
        }
        fs::remove_all(dir_ / "whole");
        fs::remove_all(dir_ / "blocks");
        fs::create_directories(dir_ / "whole");
        fs::create_directories(dir_ / "blocks");
      }
}

// A sample that cannot be written in a late block: refused naming its index in the
// record (not in the block), the temporaries gone, the previous run unchanged.
TEST_F(OutputRunBlocks, ANonFiniteSampleInALateBlockChangesNothing) {
  const fs::path run = dir_ / "blocks";
  const auto& rad_s = units::si_unit(units::Dimension::rate);
  io::write_run(run, std::vector<TimeSeries>{axis("x", 50, 1e-3)}, io::RecordWriteFormat::f64, rad_s, small_truth());
  const std::string data = slurp(run / "data.f64"), truth = slurp(run / "truth.json");
  for (const double bad : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    std::vector<TimeSeries> axes{axis("x", 10000, 1e-3)};
    axes[0].values[9123] = bad;
    std::string message;
    try {
      io::write_run(run, blocks_of(axes, 1000), io::RecordWriteFormat::f64, rad_s, small_truth());
    } catch (const InputError& e) {
      message = e.what();
    }
    EXPECT_NE(message.find("sample 9123"), std::string::npos) << message;
    EXPECT_EQ(entries(run), (std::vector<std::string>{"data.f64", "truth.json"}));
    EXPECT_TRUE(slurp(run / "data.f64") == data);
    EXPECT_EQ(slurp(run / "truth.json"), truth);
  }
}

// The blocks of a RecordStream give the run simulate() + write_run give.
TEST_F(OutputRunBlocks, RecordStreamBlocksGiveTheSimulatedRun) {
  sim::Scenario s;
  s.name = "stream";
  s.sample_rate_hz = 100;
  s.duration_s = 123.45;
  s.seed = 3;
  s.flicker = sim::FlickerMethod::streaming;
  sim::AxisSpec x;
  x.name = "x";
  x.coefficients.N = 1e-4;
  x.coefficients.B = 1e-5;
  x.quantizer_step = 1e-6;
  s.axes = {x};
  const auto& rad_s = units::si_unit(units::Dimension::rate);
  const sim::SimulationResult whole = sim::simulate(s);
  io::write_run(dir_ / "whole", whole.axes, io::RecordWriteFormat::csv, rad_s, whole.truth);
  sim::RecordStream stream(s);
  io::write_run(dir_ / "blocks", io::record_blocks(stream, 1001), io::RecordWriteFormat::csv, rad_s, stream.truth());
  EXPECT_EQ(slurp(dir_ / "blocks" / "data.csv"), slurp(dir_ / "whole" / "data.csv"));
  EXPECT_EQ(slurp(dir_ / "blocks" / "truth.json"), slurp(dir_ / "whole" / "truth.json"));
}

// f64: exactly the bytes written; csv: an upper bound of them, within a factor 2.
TEST_F(OutputRunBlocks, RecordBytesBound) {
  const std::vector<TimeSeries> axes{axis("x", 1000, 1e-3), axis("y", 1000, -2e5)};
  const auto& rad_s = units::si_unit(units::Dimension::rate);
  const io::RecordFiles f64 = io::write_run(dir_ / "whole", axes, io::RecordWriteFormat::f64, rad_s, small_truth());
  std::uint64_t bytes = 0;
  for (const auto& f : f64.files) bytes += *f.size_bytes;
  EXPECT_EQ(io::record_bytes_bound(axes, 1000, io::RecordWriteFormat::f64, rad_s), bytes);
  const io::RecordFiles csv = io::write_run(dir_ / "blocks", axes, io::RecordWriteFormat::csv, rad_s, small_truth());
  const std::uint64_t bound = io::record_bytes_bound(axes, 1000, io::RecordWriteFormat::csv, rad_s);
  EXPECT_GE(bound, *csv.files.front().size_bytes);
  EXPECT_LE(bound, *csv.files.front().size_bytes * 2);
}

}  // namespace
