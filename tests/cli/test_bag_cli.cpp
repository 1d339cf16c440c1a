// `gyronoise allan` and `gyronoise davar` on IMU bags end to end (docs/bags.md): for each
// format and layout (ROS 1 plain and lz4-chunked; ROS 2 sqlite3 as a directory and as
// its .db3; MCAP unchunked, zstd- and lz4-chunked), the deviations of a bag's axis equal
// those of the same samples read from a CSV to the last bit; --axis gives one entry per
// axis in one JSON (six for all, in SI units), CSV gains an axis column; a gap is
// handled by the stated rule (the longest stretch); malformed bags exit 1 naming the
// file, the topic and the message index; the bag options on a CSV exit 2.
// GCC 12 warns falsely (-Wstringop-overflow, "writing 1 or more bytes into a region of
// size 0") on the MCAP test writer's first insert into its empty buffer once inlined here.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wstringop-overflow"
#endif
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli/cli_support.hpp"
#include "gyronoise/core/text.hpp"
#include "io/mcap_writer.hpp"
#include "io/ros_bag_writers.hpp"

namespace {

namespace fs = std::filesystem;
namespace mw = gyronoise::test::mcap;
using gyronoise::test::CliRun;
using gyronoise::test::ImuSeries;
using gyronoise::test::shell_quote;
using ::testing::HasSubstr;
using ::testing::Not;
using Json = nlohmann::json;

enum class Layout { ros1, ros1_lz4, ros2_dir, ros2_db3, mcap_plain, mcap_zstd, mcap_lz4 };

const char* layout_name(Layout l) {
  switch (l) {
    case Layout::ros1: return "ros1";
    case Layout::ros1_lz4: return "ros1_lz4";
    case Layout::ros2_dir: return "ros2_dir";
    case Layout::ros2_db3: return "ros2_db3";
    case Layout::mcap_plain: return "mcap_plain";
    case Layout::mcap_zstd: return "mcap_zstd";
    case Layout::mcap_lz4: return "mcap_lz4";
  }
  return "?";
}

mw::Bytes mcap_bytes(const ImuSeries& series, const mw::WriterOptions& options,
                                       const std::string& topic = "/imu0") {
  mw::Writer writer(options);
  const auto channel = writer.add_channel(writer.add_schema("sensor_msgs/msg/Imu"), topic);
  for (std::size_t i = 0; i < series.size(); ++i) {
    mw::ImuSample s;
    s.log_time_ns = static_cast<std::uint64_t>(series.receive_ns[i]);
    s.stamp_sec = static_cast<std::int32_t>(series.stamp_ns[i] / 1'000'000'000);
    s.stamp_nanosec = static_cast<std::uint32_t>(series.stamp_ns[i] % 1'000'000'000);
    for (std::size_t k = 0; k < 6; ++k) s.values[k] = series.values[k][i];
    writer.add_imu(channel, s);
  }
  return writer.finish();
}

/// Writes `series` as a bag of `layout` under `dir`; returns the path to give the CLI.
std::string write_bag(Layout layout, const fs::path& dir, const ImuSeries& series) {
  const std::string base = (dir / layout_name(layout)).string();
  switch (layout) {
    case Layout::ros1: gyronoise::test::write_ros1_bag(base + ".bag", series); return base + ".bag";
    case Layout::ros1_lz4: {
      gyronoise::test::Ros1BagOptions o;
      o.compression = rosbag::compression::LZ4;
      o.chunk_threshold = 16 * 1024;  // several chunks
      gyronoise::test::write_ros1_bag(base + ".bag", series, o);
      return base + ".bag";
    }
    case Layout::ros2_dir: gyronoise::test::write_ros2_sqlite3_bag(base, series); return base;
    case Layout::ros2_db3: return gyronoise::test::write_ros2_sqlite3_bag(base, series);
    case Layout::mcap_plain:
      mw::write_file(base + ".mcap", mcap_bytes(series, {.chunked = false, .compression = mw::Compression::none}));
      return base + ".mcap";
    case Layout::mcap_zstd:
      mw::write_file(base + ".mcap", mcap_bytes(series, {.chunked = true, .compression = mw::Compression::zstd}));
      return base + ".mcap";
    case Layout::mcap_lz4:
      mw::write_file(base + ".mcap", mcap_bytes(series, {.chunked = true, .compression = mw::Compression::lz4}));
      return base + ".mcap";
  }
  return "";
}

/// One axis of `series` (messages [first, first + count)) as a one-column CSV, each
/// value in its shortest round-trip form (read back to the same double).
std::string write_csv(const fs::path& dir, const ImuSeries& series, std::size_t axis, std::size_t first = 0,
                      std::size_t count = SIZE_MAX) {
  const std::string path = (dir / ("axis" + std::to_string(axis) + ".csv")).string();
  std::ofstream out(path);
  out << "value\n";
  const std::size_t end = std::min(series.size(), count == SIZE_MAX ? series.size() : first + count);
  for (std::size_t i = first; i < end; ++i) out << gyronoise::text::number(series.values[axis][i]) << "\n";
  return path;
}

// 4000 messages at 200 Hz: 20 s, long enough for every estimator over an octave grid.
constexpr std::size_t kMessages = 4000;
const std::string kEstimators = " -e adev,oadev,mdev,tdev,hdev,ohdev,totdev --output json";

class BagCli : public gyronoise::test::ScratchDirTest {
 protected:
  CliRun run(const std::string& args) const {
    return gyronoise::test::run_shell(shell_quote(GYRONOISE_CLI) + " " + args, dir_);
  }
  ImuSeries series_ = gyronoise::test::seeded_series(kMessages);
};

class BagLayouts : public BagCli, public ::testing::WithParamInterface<Layout> {};

TEST_P(BagLayouts, AllanOfEachGyroAxisEqualsAllanOfTheSameSamplesFromCsvToTheLastBit) {
  const std::string bag = write_bag(GetParam(), dir_, series_);
  const CliRun b = run("allan " + shell_quote(bag) + kEstimators);
  ASSERT_EQ(b.exit_code, 0) << b.err;
  EXPECT_THAT(b.err, HasSubstr("4000 messages, 200 Hz"));
  const Json bag_json = Json::parse(b.out);
  ASSERT_EQ(bag_json["axes"].size(), 3u);  // the default: gyro
  EXPECT_EQ(bag_json["topic"], "/imu0");
  EXPECT_EQ(bag_json["stamps"]["gaps"].size(), 0u);
  for (std::size_t k = 0; k < 3; ++k) {
    SCOPED_TRACE("axis " + std::to_string(k));
    const CliRun c = run("allan " + shell_quote(write_csv(dir_, series_, k)) + " --rate 200" + kEstimators);
    ASSERT_EQ(c.exit_code, 0) << c.err;
    const Json csv_json = Json::parse(c.out);
    const Json& axis = bag_json["axes"][k];
    EXPECT_EQ(axis["axis"], std::string(1, 'g') + "xyz"[k]);
    EXPECT_EQ(axis["input_unit"], "rad/s");
    EXPECT_EQ(axis["samples"], csv_json["samples"]);
    EXPECT_EQ(axis["sample_interval_s"], csv_json["sample_interval_s"]);
    // Every deviation, bound, EDF and alpha, compared as the doubles written (shortest
    // round-trip text: equal text is equal bits).
    EXPECT_EQ(axis["estimators"].dump(), csv_json["estimators"].dump());
  }
}

INSTANTIATE_TEST_SUITE_P(Formats, BagLayouts,
                         ::testing::Values(Layout::ros1, Layout::ros1_lz4, Layout::ros2_dir, Layout::ros2_db3,
                                           Layout::mcap_plain, Layout::mcap_zstd, Layout::mcap_lz4),
                         [](const auto& info) { return std::string(layout_name(info.param)); });

TEST_F(BagCli, AxisAllGivesSixEntriesInTheirSIUnits) {
  const std::string bag = write_bag(Layout::mcap_zstd, dir_, series_);
  const CliRun r = run("allan " + shell_quote(bag) + " --axis all --output json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Json j = Json::parse(r.out);
  ASSERT_EQ(j["axes"].size(), 6u);
  const char* names[] = {"gx", "gy", "gz", "ax", "ay", "az"};
  for (std::size_t k = 0; k < 6; ++k) {
    EXPECT_EQ(j["axes"][k]["axis"], names[k]);
    EXPECT_EQ(j["axes"][k]["input_unit"], k < 3 ? "rad/s" : "m/s^2");
    EXPECT_EQ(j["axes"][k]["estimators"]["oadev"]["unit"], k < 3 ? "rad/s" : "m/s^2");
  }
  // The accelerometer's white noise (0.02 m/s^2 per sample at 200 Hz) gives an OADEV at
  // tau0 near 0.02; the estimate at m = 1 has about N = 4000 terms: within 10 %.
  EXPECT_NEAR(j["axes"][3]["estimators"]["oadev"]["points"][0]["deviation"].get<double>(), 0.02, 0.002);
  const CliRun a = run("allan " + shell_quote(bag) + " --axis accel --output json");
  ASSERT_EQ(a.exit_code, 0) << a.err;
  EXPECT_EQ(Json::parse(a.out)["axes"].size(), 3u);
  EXPECT_EQ(Json::parse(a.out)["axes"][0]["estimators"].dump(), j["axes"][3]["estimators"].dump());
}

TEST_F(BagCli, CsvOutputHasAnAxisColumnAndTheTableOneBlockPerAxis) {
  const std::string bag = write_bag(Layout::ros1, dir_, series_);
  const CliRun c = run("allan " + shell_quote(bag) + " --axis gyro --output csv");
  ASSERT_EQ(c.exit_code, 0) << c.err;
  EXPECT_TRUE(c.out.starts_with("axis,estimator,unit,tau_s,")) << c.out.substr(0, 80);
  EXPECT_THAT(c.out, HasSubstr("\ngx,oadev,rad/s,0.005,"));
  EXPECT_THAT(c.out, HasSubstr("\ngz,oadev,rad/s,0.005,"));
  const CliRun t = run("allan " + shell_quote(bag) + " --axis gy");
  ASSERT_EQ(t.exit_code, 0) << t.err;
  EXPECT_THAT(t.out, HasSubstr("# ==== axis gy"));
  EXPECT_THAT(t.out, Not(HasSubstr("axis gx")));
}

TEST_F(BagCli, AGapSplitsTheBagAndTheLongestStretchIsAnalysed) {
  // Messages 1000..1049 lost: the stretches are 0..999 and 1050..3999.
  ImuSeries gappy;
  for (std::size_t i = 0; i < series_.size(); ++i) {
    if (i >= 1000 && i < 1050) continue;
    gappy.stamp_ns.push_back(series_.stamp_ns[i]);
    gappy.receive_ns.push_back(series_.receive_ns[i]);
    for (std::size_t k = 0; k < 6; ++k) gappy.values[k].push_back(series_.values[k][i]);
  }
  const std::string bag = write_bag(Layout::mcap_lz4, dir_, gappy);
  const CliRun b = run("allan " + shell_quote(bag) + " --axis gx" + kEstimators);
  ASSERT_EQ(b.exit_code, 0) << b.err;
  EXPECT_THAT(b.err, HasSubstr("1 gap (first after message 999"));
  const Json j = Json::parse(b.out);
  EXPECT_EQ(j["stamps"]["analysed"]["first"], 1000);
  EXPECT_EQ(j["stamps"]["analysed"]["count"], 2950);
  const CliRun c = run("allan " + shell_quote(write_csv(dir_, series_, 0, 1050, 2950)) + " --rate 200" + kEstimators);
  ASSERT_EQ(c.exit_code, 0) << c.err;
  EXPECT_EQ(j["axes"][0]["estimators"].dump(), Json::parse(c.out)["estimators"].dump());
}

TEST_F(BagCli, DavarOfABagGivesOneDocumentPerAxis) {
  const std::string bag = write_bag(Layout::ros2_dir, dir_, series_);
  const CliRun r = run("davar " + shell_quote(bag) + " --axis all --window 401 --output json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Json j = Json::parse(r.out);
  ASSERT_EQ(j["axes"].size(), 6u);
  EXPECT_EQ(j["axes"][5]["axis"], "az");
  EXPECT_EQ(j["axes"][5]["deviation_unit"], "m/s^2");
  // The tracks' five-term model is the gyro's: fitted on gx, not on az (docs/bags.md).
  EXPECT_TRUE(j["axes"][0].contains("tracks"));
  EXPECT_FALSE(j["axes"][5].contains("tracks"));
  // One axis of the bag equals the same samples from CSV.
  const CliRun one = run("davar " + shell_quote(bag) + " --axis gy --window 401 --output json");
  const CliRun csv = run("davar " + shell_quote(write_csv(dir_, series_, 1)) + " --rate 200 --window 401 --output json");
  ASSERT_EQ(one.exit_code, 0) << one.err;
  ASSERT_EQ(csv.exit_code, 0) << csv.err;
  EXPECT_EQ(Json::parse(one.out)["axes"][0]["surface"].dump(), Json::parse(csv.out)["surface"].dump());
}

TEST_F(BagCli, ChangesOfABagEqualsChangesOfTheSameSamplesFromCsvPerAxis) {
  // A change to see: the gyro noise of every axis triples at message 2500 (12.5 s).
  for (std::size_t k = 0; k < 3; ++k)
    for (std::size_t i = 2500; i < kMessages; ++i) series_.values[k][i] = 3.0 * series_.values[k][i] - 0.002 * (k + 1);
  for (const Layout layout : {Layout::ros1, Layout::mcap_zstd}) {
    SCOPED_TRACE(layout_name(layout));
    const std::string bag = write_bag(layout, dir_, series_);
    const CliRun b = run("changes " + shell_quote(bag) + " --output json");  // the default: gyro
    ASSERT_EQ(b.exit_code, 0) << b.err;
    const Json j = Json::parse(b.out);
    EXPECT_EQ(j["topic"], "/imu0");
    EXPECT_EQ(j["stamps"]["messages"], kMessages);
    ASSERT_EQ(j["axes"].size(), 3u);
    for (std::size_t k = 0; k < 3; ++k) {
      const CliRun c = run("changes " + shell_quote(write_csv(dir_, series_, k)) + " --rate 200 --output json");
      ASSERT_EQ(c.exit_code, 0) << c.err;
      const Json csv = Json::parse(c.out);
      const Json& axis = j["axes"][k];
      EXPECT_EQ(axis["axis"], std::string("g") + "xyz"[k]);
      EXPECT_EQ(axis["samples"], csv["samples"]);
      EXPECT_EQ(axis["sample_interval_s"].dump(), csv["sample_interval_s"].dump());
      EXPECT_EQ(axis["methods"].dump(), csv["methods"].dump()) << "axis " << k;  // every number, to the last digit
      ASSERT_GE(axis["methods"][0]["edges"].size(), 1u);                         // the change is found
    }
  }
  const std::string bag = write_bag(Layout::ros1, dir_, series_);
  const CliRun table = run("changes " + shell_quote(bag) + " --axis gz");
  ASSERT_EQ(table.exit_code, 0) << table.err;
  EXPECT_THAT(table.out, HasSubstr("# ==== axis gz"));
  EXPECT_THAT(table.out, HasSubstr("(ros1 bag), topic /imu0"));
  const CliRun csv = run("changes " + shell_quote(bag) + " --axis gyro --output csv");
  ASSERT_EQ(csv.exit_code, 0) << csv.err;
  EXPECT_THAT(csv.out, HasSubstr("axis,method,segment,"));
  EXPECT_THAT(csv.out, HasSubstr("\ngy,pelt,0,"));
  // Accelerometer axes (the segments' fit is the gyro's) and the one-record outputs with
  // several axes are usage errors.
  EXPECT_EQ(run("changes " + shell_quote(bag) + " --axis ax").exit_code, 2);
  EXPECT_EQ(run("changes " + shell_quote(bag) + " --axis all").exit_code, 2);
  const std::string picture = shell_quote((dir_ / "changes.png").string());
  EXPECT_EQ(run("changes " + shell_quote(bag) + " --plot " + picture).exit_code, 2);
  EXPECT_EQ(run("changes " + shell_quote(bag) + " --axis gx --plot " + picture).exit_code, 0);
  EXPECT_TRUE(fs::exists(dir_ / "changes.png"));
}

// ---- errors

TEST_F(BagCli, BagOptionsOnACsvAreAUsageError) {
  const std::string csv = write_csv(dir_, series_, 0);
  for (const std::string option : {"--topic /imu0", "--axis gx", "--time receive"}) {
    const CliRun r = run("allan " + shell_quote(csv) + " --rate 200 " + option);
    EXPECT_EQ(r.exit_code, 2) << option << ": " << r.err;
    EXPECT_THAT(r.err, HasSubstr("applies to bags"));
  }
  const std::string bag = write_bag(Layout::ros1, dir_, series_);
  const CliRun r = run("allan " + shell_quote(bag) + " --rate 200");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_THAT(r.err, HasSubstr("--rate applies to CSV"));
  EXPECT_EQ(run("allan " + shell_quote(bag) + " --axis gq").exit_code, 2);
}

TEST_F(BagCli, TruncatedBagsExitOneNamingTheFile) {
  for (const Layout layout : {Layout::ros1, Layout::ros2_db3, Layout::mcap_zstd}) {
    const std::string bag = write_bag(layout, dir_, series_);
    fs::resize_file(bag, fs::file_size(bag) / 2);
    const CliRun r = run("allan " + shell_quote(bag));
    EXPECT_EQ(r.exit_code, 1) << layout_name(layout) << ": " << r.err;
    EXPECT_THAT(r.err, HasSubstr(bag)) << layout_name(layout);
  }
}

TEST_F(BagCli, ACorruptChunkExitsOneNamingTheFile) {
  const std::string bag = (dir_ / "corrupt.mcap").string();
  mw::Bytes bytes = mcap_bytes(series_, {.chunked = true, .compression = mw::Compression::none,
                                         .messages_per_chunk = 100});
  bytes[bytes.size() / 2] ^= 0x5A;  // inside some chunk: the CRCs no longer match
  mw::write_file(bag, bytes);
  CliRun r = run("allan " + shell_quote(bag));
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_THAT(r.err, HasSubstr(bag));
  EXPECT_THAT(r.err, HasSubstr("CRC"));
}

TEST_F(BagCli, AnEmptyOrForeignTopicExitsOneNamingIt) {
  gyronoise::test::Ros2BagOptions o;
  o.also_sql =
      "INSERT INTO topics VALUES (2, '/imu_idle', 'sensor_msgs/msg/Imu', 'cdr', '');"
      "INSERT INTO topics VALUES (3, '/chatter', 'std_msgs/msg/String', 'cdr', '');";
  o.metadata = false;
  const std::string db3 = gyronoise::test::write_ros2_sqlite3_bag((dir_ / "b").string(), series_, o);
  CliRun r = run("allan " + shell_quote(db3) + " --topic /imu_idle");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_THAT(r.err, HasSubstr("topic /imu_idle"));
  EXPECT_THAT(r.err, HasSubstr("message 0: the topic has no messages"));
  r = run("allan " + shell_quote(db3) + " --topic /chatter");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_THAT(r.err, HasSubstr("/chatter"));
  EXPECT_THAT(r.err, HasSubstr("/imu0"));  // the Imu topics listed
  r = run("allan " + shell_quote(db3));    // two Imu topics, none chosen
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_THAT(r.err, HasSubstr("choose one with --topic"));
}

TEST_F(BagCli, AnEmptyRos1TopicExitsOneAsEmptyNotAsUnknown) {
  // A connection record without messages: "topic /imu_idle has no messages" (exit 1,
  // file and topic named), not "no such topic", as in the other formats.
  const std::string bag = write_bag(Layout::ros1, dir_, series_);
  const std::string bytes =
      gyronoise::test::with_empty_ros1_imu_connection(gyronoise::test::slurp(bag), "/imu_idle");
  std::ofstream(bag, std::ios::binary) << bytes;
  const CliRun r = run("allan " + shell_quote(bag) + " --topic /imu_idle");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_THAT(r.err, HasSubstr(bag));
  EXPECT_THAT(r.err, HasSubstr("topic /imu_idle"));
  EXPECT_THAT(r.err, HasSubstr("the topic has no messages"));
  EXPECT_EQ(run("allan " + shell_quote(bag) + " --topic /imu0 --axis gx").exit_code, 0);
}

TEST_F(BagCli, AReorderedMessageExitsOneNamingItsIndexAndTime) {
  std::swap(series_.stamp_ns[123], series_.stamp_ns[124]);
  const std::string bag = write_bag(Layout::ros1, dir_, series_);
  CliRun r = run("allan " + shell_quote(bag));
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_THAT(r.err, HasSubstr("topic /imu0"));
  EXPECT_THAT(r.err, HasSubstr("message 124"));
  // The receive times are in order: --time receive reads the bag.
  r = run("allan " + shell_quote(bag) + " --time receive --axis gx");
  EXPECT_EQ(r.exit_code, 0) << r.err;
}

TEST_F(BagCli, ZeroHeaderStampsFallBackToTheRecordTimeWithAWarning) {
  for (auto& s : series_.stamp_ns) s = 0;
  const std::string bag = write_bag(Layout::mcap_zstd, dir_, series_);
  const CliRun r = run("allan " + shell_quote(bag) + " --axis gx --output json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.err, HasSubstr("warning"));
  EXPECT_THAT(r.err, HasSubstr("header.stamp is zero"));
  EXPECT_EQ(Json::parse(r.out)["stamps"]["receive_time_fallback"], true);
}

}  // namespace
