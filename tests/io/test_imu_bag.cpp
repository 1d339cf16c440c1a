// The format-independent half of the bag reading (io/src/imu_bag.cpp, imu_bag_collect.hpp;
// docs/bags.md "Detection", "Topics", "Stamps"): detection by content, ROS 2 bag
// directories, the choice of the topic and its errors, the axes kept, the header-stamp
// fallback (on a fake storage, so that each rule is met alone), dispatch to the real
// readers (on bags of each format), and the stamps' rule (bag_stamps.hpp).
// GCC 12 warns falsely (-Wstringop-overflow, "writing 1 or more bytes into a region of
// size 0") on the MCAP test writer's first insert into its empty buffer once inlined here.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wstringop-overflow"
#endif
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "bag_formats.hpp"
#include "error_support.hpp"
#include "gyronoise/io/bag_stamps.hpp"
#include "gyronoise/io/imu_bag.hpp"
#include "imu_bag_collect.hpp"
#include "io/mcap_writer.hpp"
#include "io/ros_bag_writers.hpp"

namespace {

namespace fs = std::filesystem;
namespace bags = gyronoise::io::bags;
using gyronoise::InputError;
using gyronoise::io::BagFormat;
using gyronoise::io::BagReadOptions;
using gyronoise::io::BagTime;
using gyronoise::io::ImuAxis;
using gyronoise::io::ImuMessage;
using gyronoise::io::ImuTopic;
using gyronoise::test::input_error_of;

class ImuBag : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / ("gn_imubag_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  std::string write(const std::string& name, const std::string& bytes) const {
    std::ofstream(path(name), std::ios::binary) << bytes;
    return path(name);
  }
  fs::path dir_;
};

// ---- detection by content

const std::string kRos1Head = "#ROSBAG V2.0\n";
const std::string kSqliteHead = std::string("SQLite format 3\0", 16);
const std::string kMcapHead = std::string("\x89MCAP0\r\n", 8);

TEST_F(ImuBag, DetectsEachFormatByItsContentNotItsName) {
  EXPECT_EQ(gyronoise::io::detect_bag_format(write("a.csv", kRos1Head + "rest")), BagFormat::ros1);
  EXPECT_EQ(gyronoise::io::detect_bag_format(write("b.txt", kSqliteHead + "rest")), BagFormat::ros2_sqlite3);
  EXPECT_EQ(gyronoise::io::detect_bag_format(write("c.bag", kMcapHead + "rest")), BagFormat::mcap);
  // A record named like a bag, a short file, an empty one, a missing one, "-": no bag.
  EXPECT_EQ(gyronoise::io::detect_bag_format(write("d.bag", "t,gx\n0,1\n")), std::nullopt);
  EXPECT_EQ(gyronoise::io::detect_bag_format(write("e.mcap", "\x89MCA")), std::nullopt);
  EXPECT_EQ(gyronoise::io::detect_bag_format(write("f.db3", "")), std::nullopt);
  EXPECT_EQ(gyronoise::io::detect_bag_format(path("missing.bag")), std::nullopt);
  EXPECT_EQ(gyronoise::io::detect_bag_format("-"), std::nullopt);
  // ROS 1's version line must be whole: V1.2 bags are not read.
  EXPECT_EQ(gyronoise::io::detect_bag_format(write("g.bag", "#ROSBAG V1.2\n")), std::nullopt);
}

TEST_F(ImuBag, FormatNamesAreTheDocumentedOnes) {
  EXPECT_EQ(gyronoise::io::name(BagFormat::ros1), "ros1");
  EXPECT_EQ(gyronoise::io::name(BagFormat::ros2_sqlite3), "ros2-sqlite3");
  EXPECT_EQ(gyronoise::io::name(BagFormat::mcap), "mcap");
  const char* axes[] = {"gx", "gy", "gz", "ax", "ay", "az"};
  for (int k = 0; k < 6; ++k) EXPECT_EQ(gyronoise::io::name(static_cast<ImuAxis>(k)), axes[k]);
}

// ---- directories

void write_metadata(const fs::path& dir, const std::string& storage, const std::vector<std::string>& files) {
  std::ofstream out(dir / "metadata.yaml");
  out << "rosbag2_bagfile_information:\n  version: 5\n  storage_identifier: " << storage
      << "\n  relative_file_paths:\n";
  for (const auto& f : files) out << "    - " << f << "\n";
}

TEST_F(ImuBag, DirectoryFollowsItsMetadataInItsOrder) {
  write("bag_1.mcap", kMcapHead);
  write("bag_0.mcap", kMcapHead);
  write_metadata(dir_, "mcap", {"bag_1.mcap", "bag_0.mcap"});
  const auto storage = bags::bag_storage(dir_.string());
  ASSERT_TRUE(storage);
  EXPECT_EQ(storage->format, BagFormat::mcap);
  EXPECT_EQ(storage->files, (std::vector<std::string>{path("bag_1.mcap"), path("bag_0.mcap")}));
}

TEST_F(ImuBag, DirectoryMetadataMustNameExistingFilesOfItsStorage) {
  write("bag_0.db3", kMcapHead);  // an MCAP file named .db3, listed as sqlite3
  write_metadata(dir_, "sqlite3", {"bag_0.db3"});
  EXPECT_NE(input_error_of([&] { bags::bag_storage(dir_.string()); }).find("ros2-sqlite3"), std::string::npos);
  write_metadata(dir_, "sqlite3", {"bag_9.db3"});
  EXPECT_NE(input_error_of([&] { bags::bag_storage(dir_.string()); }).find("bag_9.db3"), std::string::npos);
  write_metadata(dir_, "rosbag_v2", {"bag_0.db3"});
  EXPECT_NE(input_error_of([&] { bags::bag_storage(dir_.string()); }).find("rosbag_v2"), std::string::npos);
}

TEST_F(ImuBag, DirectoryWithoutMetadataTakesItsOneStorageFileElseRefuses) {
  write("notes.txt", "hello");
  EXPECT_NE(input_error_of([&] { bags::bag_storage(dir_.string()); }).find("not a ROS 2 bag"), std::string::npos);
  write("x_0.db3", kSqliteHead);
  auto storage = bags::bag_storage(dir_.string());
  ASSERT_TRUE(storage);
  EXPECT_EQ(storage->format, BagFormat::ros2_sqlite3);
  EXPECT_EQ(storage->files, std::vector<std::string>{path("x_0.db3")});
  write("x_1.db3", kSqliteHead);  // a split bag without its metadata: no order to read in
  EXPECT_NE(input_error_of([&] { bags::bag_storage(dir_.string()); }).find("2 storage files"), std::string::npos);
}

// ---- topics, axes, times (a fake storage)

struct FakeBag {
  std::map<std::string, std::vector<std::vector<ImuMessage>>> topics;  // topic -> per file
  bags::StorageReader reader() const {
    return {[this](const std::string& file) {
              std::vector<ImuTopic> out;
              const std::size_t f = std::stoul(file);
              for (const auto& [name, files] : topics) out.push_back({name, "sensor_msgs/msg/Imu", files.at(f).size()});
              return out;
            },
            [this](const std::string& file, const std::string& topic, const gyronoise::io::ImuVisitor& visit) {
              for (const auto& m : topics.at(topic).at(std::stoul(file))) visit(m);
            }};
  }
};

ImuMessage message(std::uint64_t i, std::int64_t stamp, std::int64_t receive, double base) {
  ImuMessage m;
  m.index = i;
  m.header_stamp_ns = stamp;
  m.receive_time_ns = receive;
  for (std::size_t k = 0; k < 6; ++k) m.values[k] = base + static_cast<double>(k);
  return m;
}

gyronoise::io::ImuSamples collect(const FakeBag& bag, const BagReadOptions& o, std::size_t files = 1) {
  bags::BagStorage storage{BagFormat::mcap, {}};
  for (std::size_t f = 0; f < files; ++f) storage.files.push_back(std::to_string(f));
  return bags::collect_imu_samples("fake.mcap", storage, bag.reader(), o);
}

TEST(ImuBagTopics, TheOnlyTopicIsTheDefaultAndSeveralNeedAChoice) {
  FakeBag bag;
  bag.topics["/imu0"] = {{message(0, 10, 11, 0.0), message(1, 20, 21, 1.0)}};
  EXPECT_EQ(collect(bag, {}).topic, "/imu0");
  bag.topics["/imu1"] = {{message(0, 10, 11, 5.0)}};
  const std::string several = input_error_of([&] { collect(bag, {}); });
  EXPECT_NE(several.find("2 sensor_msgs/Imu topics"), std::string::npos) << several;
  EXPECT_NE(several.find("/imu0"), std::string::npos);
  EXPECT_NE(several.find("/imu1"), std::string::npos);
  EXPECT_NE(several.find("fake.mcap"), std::string::npos);
  BagReadOptions o;
  o.topic = "/imu1";
  EXPECT_EQ(collect(bag, o).values[0], std::vector<double>{5.0});
  o.topic = "/camera";
  const std::string unknown = input_error_of([&] { collect(bag, o); });
  EXPECT_NE(unknown.find("/camera"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("/imu0, "), std::string::npos) << unknown;  // the list of candidates
}

TEST(ImuBagTopics, NoImuTopicAndAnEmptyTopicAreRefusedNamingThem) {
  FakeBag none;
  EXPECT_NE(input_error_of([&] { collect(none, {}); }).find("no sensor_msgs/Imu topic"), std::string::npos);
  FakeBag empty;
  empty.topics["/imu0"] = {{}};
  const std::string e = input_error_of([&] { collect(empty, {}); });
  EXPECT_NE(e.find("topic /imu0"), std::string::npos) << e;
  EXPECT_NE(e.find("no messages"), std::string::npos) << e;
}

TEST(ImuBagTopics, KeepsOnlyTheAskedAxesInTheirOrder) {
  FakeBag bag;
  bag.topics["/imu0"] = {{message(0, 10, 11, 0.0), message(1, 20, 21, 100.0)}};
  BagReadOptions o;
  o.axes = {ImuAxis::gz, ImuAxis::ax};
  const auto s = collect(bag, o);
  ASSERT_EQ(s.values.size(), 2u);
  EXPECT_EQ(s.values[0], (std::vector<double>{2.0, 102.0}));  // gz is value 2
  EXPECT_EQ(s.values[1], (std::vector<double>{3.0, 103.0}));  // ax is value 3
  EXPECT_EQ(s.time_ns, (std::vector<std::int64_t>{10, 20}));
}

TEST(ImuBagTopics, ReceiveTimeOnRequestAndAsTheFallbackOfZeroStamps) {
  FakeBag bag;
  bag.topics["/imu0"] = {{message(0, 10, 11, 0.0), message(1, 20, 21, 1.0)}};
  BagReadOptions o;
  o.time = BagTime::receive;
  auto s = collect(bag, o);
  EXPECT_EQ(s.time_ns, (std::vector<std::int64_t>{11, 21}));
  EXPECT_FALSE(s.fell_back_to_receive_time);
  // Every header stamp zero: the receive times, flagged for the caller's warning.
  bag.topics["/imu0"] = {{message(0, 0, 11, 0.0), message(1, 0, 21, 1.0), message(2, 0, 31, 1.0)}};
  s = collect(bag, {});
  EXPECT_EQ(s.time_ns, (std::vector<std::int64_t>{11, 21, 31}));
  EXPECT_TRUE(s.fell_back_to_receive_time);
  // One non-zero stamp: the header stamps are kept as they are (zero ones included).
  bag.topics["/imu0"] = {{message(0, 0, 11, 0.0), message(1, 0, 21, 1.0), message(2, 30, 31, 1.0)}};
  s = collect(bag, {});
  EXPECT_EQ(s.time_ns, (std::vector<std::int64_t>{0, 0, 30}));
  EXPECT_FALSE(s.fell_back_to_receive_time);
}

TEST(ImuBagTopics, SplitBagReadsItsFilesInOrderAndAddsTheirCounts) {
  FakeBag bag;
  bag.topics["/imu0"] = {{message(0, 10, 11, 0.0)}, {message(0, 20, 21, 1.0), message(1, 30, 31, 2.0)}};
  bags::BagStorage storage{BagFormat::mcap, {"0", "1"}};
  EXPECT_EQ(bags::merged_topics(storage, bag.reader()).front().message_count, 3u);
  const auto s = collect(bag, {}, 2);
  EXPECT_EQ(s.time_ns, (std::vector<std::int64_t>{10, 20, 30}));
}

// ---- dispatch to the real readers

void write_mcap(const std::string& path, const gyronoise::test::ImuSeries& series,
                                  const gyronoise::test::mcap::WriterOptions& options) {
  namespace mw = gyronoise::test::mcap;
  mw::Writer writer(options);
  const auto channel = writer.add_channel(writer.add_schema("sensor_msgs/msg/Imu"), "/imu0");
  for (std::size_t i = 0; i < series.size(); ++i) {
    mw::ImuSample sample;
    sample.log_time_ns = static_cast<std::uint64_t>(series.receive_ns[i]);
    sample.stamp_sec = static_cast<std::int32_t>(series.stamp_ns[i] / 1'000'000'000);
    sample.stamp_nanosec = static_cast<std::uint32_t>(series.stamp_ns[i] % 1'000'000'000);
    for (std::size_t k = 0; k < 6; ++k) sample.values[k] = series.values[k][i];
    writer.add_imu(channel, sample);
  }
  mw::write_file(path, writer.finish());
}

TEST_F(ImuBag, ReadsEachFormatThroughItsReader) {
  const auto series = gyronoise::test::seeded_series(50);
  gyronoise::test::write_ros1_bag(path("r.bag"), series);
  const std::string db3 = gyronoise::test::write_ros2_sqlite3_bag(path("ros2"), series);
  write_mcap(path("m.mcap"), series, {.chunked = true, .compression = gyronoise::test::mcap::Compression::zstd});
  for (const auto& [bag, format] : std::vector<std::pair<std::string, BagFormat>>{
           {path("r.bag"), BagFormat::ros1}, {path("ros2"), BagFormat::ros2_sqlite3},
           {db3, BagFormat::ros2_sqlite3}, {path("m.mcap"), BagFormat::mcap}}) {
    SCOPED_TRACE(bag);
    EXPECT_EQ(gyronoise::io::detect_bag_format(bag), format);
    const auto topics = gyronoise::io::imu_topics(bag);
    ASSERT_EQ(topics.size(), 1u);
    EXPECT_EQ(topics.front().message_count, series.size());
    const auto s = gyronoise::io::read_imu_bag(bag, {});
    EXPECT_EQ(s.format, format);
    EXPECT_EQ(s.time_ns, series.stamp_ns);
    for (std::size_t k = 0; k < 6; ++k) EXPECT_EQ(s.values[k], series.values[k]) << "axis " << k;
  }
  EXPECT_NE(input_error_of([&] { gyronoise::io::read_imu_bag(path("nothing.bag"), {}); }).find("no such file"),
            std::string::npos);
}

// ---- stamps

using gyronoise::io::analyse_stamps;

std::vector<std::int64_t> uniform(std::size_t n, std::int64_t t0, std::int64_t step) {
  std::vector<std::int64_t> t(n);
  for (std::size_t i = 0; i < n; ++i) t[i] = t0 + static_cast<std::int64_t>(i) * step;
  return t;
}

TEST(BagStamps, UniformStampsGiveTheRateAndNoJitter) {
  const auto r = analyse_stamps(uniform(1000, 1'700'000'000'000'000'000LL, 5'000'000), "b", "/imu0");
  EXPECT_EQ(r.rate_hz, 200.0);
  EXPECT_EQ(r.sample_interval_s, 0.005);  // the same double as 1 / 200: a CSV at --rate 200 agrees
  EXPECT_EQ(r.sample_interval_s, 1.0 / 200.0);
  EXPECT_EQ(r.jitter, 0.0);
  EXPECT_TRUE(r.gaps.empty());
  EXPECT_EQ(r.first, 0u);
  EXPECT_EQ(r.count, 1000u);
}

TEST(BagStamps, JitterIsTheStepsSpreadOverTheMedianAndTheIntervalTheMeanStep) {
  // Steps alternate 4.9 ms and 5.1 ms: median 5.1 ms (the upper one of an even count is
  // a step of the record), standard deviation 0.1 ms, mean 5 ms.
  std::vector<std::int64_t> t{0};
  for (int i = 0; i < 1000; ++i) t.push_back(t.back() + (i % 2 ? 5'100'000 : 4'900'000));
  const auto r = analyse_stamps(t, "b", "/imu0");
  EXPECT_EQ(r.median_step_s, 0.0051);
  EXPECT_NEAR(r.jitter, 0.1 / 5.1, 1e-12);
  EXPECT_NEAR(r.max_jitter, 0.2 / 5.1, 1e-12);
  EXPECT_EQ(r.sample_interval_s, 0.005);
  EXPECT_TRUE(r.gaps.empty());
}

TEST(BagStamps, AGapSplitsTheRecordAndTheLongestStretchIsAnalysed) {
  auto t = uniform(300, 0, 5'000'000);
  // A gap of 10 steps after message 99 (its successors shifted): stretches 0..99, 100..299.
  for (std::size_t i = 100; i < t.size(); ++i) t[i] += 45'000'000;
  auto r = analyse_stamps(t, "b", "/imu0");
  ASSERT_EQ(r.gaps.size(), 1u);
  EXPECT_EQ(r.gaps[0].after_index, 99u);
  EXPECT_EQ(r.gaps[0].step_s, 0.05);
  EXPECT_EQ(r.stretches, 2u);
  EXPECT_EQ(r.first, 100u);
  EXPECT_EQ(r.count, 200u);
  EXPECT_EQ(r.start_s, 0.545);
  EXPECT_NE(r.summary().find("1 gap"), std::string::npos) << r.summary();
  // A step of 1.5 median steps is not a gap; just over is.
  t = uniform(300, 0, 1'000'000);
  for (std::size_t i = 150; i < t.size(); ++i) t[i] += 500'000;
  EXPECT_TRUE(analyse_stamps(t, "b", "/imu0").gaps.empty());
  for (std::size_t i = 150; i < t.size(); ++i) t[i] += 1;
  EXPECT_EQ(analyse_stamps(t, "b", "/imu0").gaps.size(), 1u);
}

TEST(BagStamps, AReorderedOrRepeatedStampIsRefusedNamingTheMessage) {
  auto t = uniform(100, 1'000'000'000, 5'000'000);
  std::swap(t[41], t[42]);
  const std::string e = input_error_of([&] { analyse_stamps(t, "bag.mcap", "/imu0"); });
  EXPECT_NE(e.find("bag.mcap"), std::string::npos) << e;
  EXPECT_NE(e.find("topic /imu0"), std::string::npos) << e;
  EXPECT_NE(e.find("message 42"), std::string::npos) << e;
  EXPECT_NE(e.find("1.205"), std::string::npos) << e;  // its stamp, s
  t = uniform(100, 0, 5'000'000);
  t[7] = t[6];
  EXPECT_NE(input_error_of([&] { analyse_stamps(t, "b", "/imu0"); }).find("message 7"), std::string::npos);
  EXPECT_THROW(analyse_stamps({5}, "b", "/imu0"), InputError);
}

}  // namespace
