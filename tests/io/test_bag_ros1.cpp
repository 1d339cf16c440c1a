// The ROS 1 bag reader (io/src/bag_ros1.cpp, docs/bags.md "ROS 1 bags"): bags written
// through rosbag::Bag (uncompressed, bz2, lz4 chunks) read back to the last bit, in the
// bag's time order; the payload decoder agrees with rosbag's own instantiate<> on every
// message; every malformed bag is an InputError naming the file (and the topic and the
// message index where there is one), never a crash.
#include <gtest/gtest.h>
#include <rosbag/view.h>
#include <sensor_msgs/MagneticField.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "bag_formats.hpp"
#include "error_support.hpp"
#include "file_support.hpp"
#include "io/ros_bag_writers.hpp"

/// A message that calls itself sensor_msgs/Imu but has another definition (and MD5).
struct OtherImu {
  std::uint32_t value = 7;
};

namespace ros::message_traits {
template <>
struct MD5Sum<OtherImu> {
  static const char* value() { return "0123456789abcdef0123456789abcdef"; }
  static const char* value(const OtherImu&) { return value(); }
};
template <>
struct DataType<OtherImu> {
  static const char* value() { return "sensor_msgs/Imu"; }
  static const char* value(const OtherImu&) { return value(); }
};
template <>
struct Definition<OtherImu> {
  static const char* value() { return "uint32 value\n"; }
  static const char* value(const OtherImu&) { return value(); }
};
}  // namespace ros::message_traits

namespace ros::serialization {
template <>
struct Serializer<OtherImu> {
  template <typename Stream, typename T>
  inline static void allInOne(Stream& stream, T m) {
    stream.next(m.value);
  }
  ROS_DECLARE_ALLINONE_SERIALIZER
};
}  // namespace ros::serialization

namespace {

namespace fs = std::filesystem;
namespace bags = gyronoise::io::bags;
using gyronoise::io::ImuMessage;
using gyronoise::test::ImuSeries;
using gyronoise::test::input_error_of;
using gyronoise::test::Ros1BagOptions;
using gyronoise::test::seeded_series;
using gyronoise::test::write_ros1_bag;

class Ros1Bag : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("gn_ros1_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  fs::path dir_;
};

std::vector<ImuMessage> read_all(const std::string& path, const std::string& topic = "/imu0") {
  std::vector<ImuMessage> messages;
  bags::read_ros1_imu(path, topic, [&](const ImuMessage& m) { messages.push_back(m); });
  return messages;
}

void expect_equals_series(const std::vector<ImuMessage>& read, const ImuSeries& written) {
  ASSERT_EQ(read.size(), written.size());
  for (std::size_t i = 0; i < read.size(); ++i) {
    ASSERT_EQ(read[i].index, i);
    ASSERT_EQ(read[i].header_stamp_ns, written.stamp_ns[i]) << i;
    ASSERT_EQ(read[i].receive_time_ns, written.receive_ns[i]) << i;
    for (std::size_t k = 0; k < 6; ++k)  // to the last bit: EQ on doubles on purpose
      ASSERT_EQ(read[i].values[k], written.values[k][i]) << "message " << i << " value " << k;
  }
}

TEST_F(Ros1Bag, EveryCompressionReadsBackToTheLastBit) {
  const auto series = seeded_series(5000);
  for (const auto compression : {rosbag::compression::Uncompressed, rosbag::compression::BZ2,
                                 rosbag::compression::LZ4}) {
    const auto bag = path("c" + std::to_string(static_cast<int>(compression)) + ".bag");
    // 64 KiB chunks: about 30 of them, so chunk boundaries are crossed.
    write_ros1_bag(bag, series, Ros1BagOptions{.compression = compression, .chunk_threshold = 65536});
    SCOPED_TRACE(bag);
    expect_equals_series(read_all(bag), series);
  }
}

TEST_F(Ros1Bag, ThePayloadDecoderAgreesWithInstantiate) {
  auto series = seeded_series(3000, 400.0, 99);
  series.frame_id = std::string(37, 'x');  // an odd length: nothing is aligned
  const auto bag = path("agree.bag");
  write_ros1_bag(bag, series);
  const auto read = read_all(bag);
  rosbag::Bag reference(bag, rosbag::bagmode::Read);
  rosbag::View view(reference, rosbag::TopicQuery("/imu0"));
  std::size_t i = 0;
  for (const rosbag::MessageInstance& m : view) {
    const auto imu = m.instantiate<gyronoise::test::Ros1Imu>();
    ASSERT_TRUE(imu);
    ASSERT_LT(i, read.size());
    EXPECT_EQ(read[i].header_stamp_ns, static_cast<std::int64_t>(imu->header.stamp.toNSec()));
    EXPECT_EQ(read[i].receive_time_ns, static_cast<std::int64_t>(m.getTime().toNSec()));
    const std::array<double, 6> expected{imu->angular_velocity.x,    imu->angular_velocity.y,
                                         imu->angular_velocity.z,    imu->linear_acceleration.x,
                                         imu->linear_acceleration.y, imu->linear_acceleration.z};
    for (std::size_t k = 0; k < 6; ++k) EXPECT_EQ(read[i].values[k], expected[k]) << i;
    ++i;
  }
  EXPECT_EQ(i, read.size());
}

TEST_F(Ros1Bag, MessagesComeInTheBagsTimeOrder) {
  // Written with record times out of order: rosbag's View (and so the reader) gives
  // them sorted by record time; the header stamps travel with their messages.
  auto series = seeded_series(4);
  std::swap(series.receive_ns[1], series.receive_ns[2]);
  const auto bag = path("order.bag");
  write_ros1_bag(bag, series);
  const auto read = read_all(bag);
  ASSERT_EQ(read.size(), 4U);
  EXPECT_EQ(read[1].header_stamp_ns, series.stamp_ns[2]);
  EXPECT_EQ(read[2].header_stamp_ns, series.stamp_ns[1]);
  EXPECT_EQ(read[1].values[0], series.values[0][2]);
  EXPECT_LT(read[1].receive_time_ns, read[2].receive_time_ns);
}

auto magnetic_field() {
  sensor_msgs::MagneticField_<gyronoise::test::Ros1Allocator<void>> m;
  m.header.stamp.fromSec(1.0);
  m.magnetic_field.x = 2e-5;
  return m;
}

/// A bag with /imu0 (100), /imu1 (7) and /mag (3, sensor_msgs/MagneticField).
std::string several_topics(const std::string& bag) {
  const auto extra = seeded_series(7, 100.0, 5);
  write_ros1_bag(bag, seeded_series(100), Ros1BagOptions{.also = [&](rosbag::Bag& b) {
    for (std::size_t i = 0; i < extra.size(); ++i)
      b.write("/imu1", ros::Time().fromNSec(static_cast<std::uint64_t>(extra.receive_ns[i])),
              gyronoise::test::imu_ros1(extra, i));
    for (int i = 0; i < 3; ++i) b.write("/mag", ros::Time(1700000000 + i, 0), magnetic_field());
  }});
  return bag;
}

TEST_F(Ros1Bag, TheImuTopicsAreListedWithTheirCounts) {
  const auto topics = bags::ros1_imu_topics(several_topics(path("topics.bag")));
  ASSERT_EQ(topics.size(), 2U);
  EXPECT_EQ(topics[0].name, "/imu0");
  EXPECT_EQ(topics[0].type, "sensor_msgs/Imu");
  EXPECT_EQ(topics[0].message_count, 100U);
  EXPECT_EQ(topics[1].name, "/imu1");
  EXPECT_EQ(topics[1].message_count, 7U);
  EXPECT_EQ(read_all(path("topics.bag"), "/imu1").size(), 7U);
}

TEST_F(Ros1Bag, AnotherTypeOnTheTopicIsRefused) {
  const auto bag = several_topics(path("type.bag"));
  const auto message = input_error_of([&] { read_all(bag, "/mag"); });
  EXPECT_NE(message.find(bag), std::string::npos) << message;
  EXPECT_NE(message.find("topic /mag"), std::string::npos) << message;
  EXPECT_NE(message.find("sensor_msgs/MagneticField"), std::string::npos) << message;
}

TEST_F(Ros1Bag, AnImuOfAnotherDefinitionIsRefused) {
  const auto bag = path("md5.bag");
  write_ros1_bag(bag, seeded_series(3), Ros1BagOptions{.also = [](rosbag::Bag& b) {
    b.write("/fake", ros::Time(1700000000, 0), OtherImu{});
  }});
  const auto message = input_error_of([&] { read_all(bag, "/fake"); });
  EXPECT_NE(message.find(bag), std::string::npos) << message;
  EXPECT_NE(message.find("topic /fake"), std::string::npos) << message;
  EXPECT_NE(message.find("MD5 0123456789abcdef0123456789abcdef"), std::string::npos) << message;
}

TEST_F(Ros1Bag, AnUnknownTopicIsRefusedListingTheImuTopics) {
  const auto bag = several_topics(path("unknown.bag"));
  const auto message = input_error_of([&] { read_all(bag, "/imu9"); });
  EXPECT_NE(message.find(bag), std::string::npos) << message;
  EXPECT_NE(message.find("topic /imu9"), std::string::npos) << message;
  EXPECT_NE(message.find("/imu0 /imu1"), std::string::npos) << message;
  EXPECT_EQ(message.find("/mag"), std::string::npos) << message;
}

TEST_F(Ros1Bag, ANonBagFileIsRefused) {
  const auto csv = path("record.csv");
  std::ofstream(csv) << "t,gx\n0,1\n";
  for (const auto& file : {csv, path("missing.bag")}) {
    const auto message = input_error_of([&] { bags::ros1_imu_topics(file); });
    EXPECT_NE(message.find(file), std::string::npos) << message;
    EXPECT_NE(input_error_of([&] { read_all(file); }), "");
  }
}

/// Writes the first `size` bytes of `from` to `to`.
void write_prefix(const std::string& from, const std::string& to, std::size_t size) {
  const auto bytes = gyronoise::test::slurp(from);
  std::ofstream(to, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(size));
}

TEST_F(Ros1Bag, ATruncatedBagIsRefusedWhereverItIsCut) {
  const auto whole = path("whole.bag");
  write_ros1_bag(whole, seeded_series(3000), Ros1BagOptions{.chunk_threshold = 65536});
  const auto size = fs::file_size(whole);
  for (const std::size_t cut : {std::size_t{0}, std::size_t{5}, std::size_t{13}, std::size_t{100},
                                std::size_t{4200}, size / 3, size / 2, size - 300, size - 1}) {
    const auto cut_bag = path("cut.bag");
    write_prefix(whole, cut_bag, cut);
    SCOPED_TRACE("cut at " + std::to_string(cut) + " of " + std::to_string(size));
    const auto message = input_error_of([&] { read_all(cut_bag); });
    EXPECT_NE(message.find(cut_bag), std::string::npos) << message;
    EXPECT_NE(message.find("not a readable ROS 1 bag"), std::string::npos) << message;
    EXPECT_NE(input_error_of([&] { bags::ros1_imu_topics(cut_bag); }), "");
  }
}

/// The offset of the n-th (0-based) occurrence of `needle` in `haystack`.
std::size_t nth(const std::string& haystack, const std::string& needle, std::size_t n) {
  std::size_t at = haystack.find(needle);
  for (std::size_t i = 0; i < n && at != std::string::npos; ++i) at = haystack.find(needle, at + 1);
  return at;
}

TEST_F(Ros1Bag, ACorruptPayloadIsRefusedNamingTheMessage) {
  const auto bag = path("payload.bag");
  write_ros1_bag(bag, seeded_series(50));
  auto bytes = gyronoise::test::slurp(bag);
  // Uncompressed: message 17's frame_id is "\x08\0\0\0imu_link" in the file; its length
  // made 9 no longer matches the payload's size.
  const auto at = nth(bytes, std::string("\x08\0\0\0imu_link", 12), 17);
  ASSERT_NE(at, std::string::npos);
  bytes[at] = '\x09';
  std::ofstream(bag, std::ios::binary) << bytes;
  const auto message = input_error_of([&] { read_all(bag); });
  EXPECT_NE(message.find(bag), std::string::npos) << message;
  EXPECT_NE(message.find("topic /imu0"), std::string::npos) << message;
  EXPECT_NE(message.find("message 17:"), std::string::npos) << message;
  EXPECT_NE(message.find("frame_id"), std::string::npos) << message;
}

TEST_F(Ros1Bag, ANonFiniteValueIsRefusedNamingTheMessage) {
  auto series = seeded_series(30);
  series.values[4][22] = std::numeric_limits<double>::quiet_NaN();
  const auto bag = path("nan.bag");
  write_ros1_bag(bag, series);
  const auto message = input_error_of([&] { read_all(bag); });
  EXPECT_NE(message.find("message 22: linear_acceleration.y"), std::string::npos) << message;
}

TEST_F(Ros1Bag, ACorruptCompressedChunkIsRefused) {
  const auto series = seeded_series(3000);
  for (const auto compression : {rosbag::compression::BZ2, rosbag::compression::LZ4}) {
    const auto bag = path("chunk" + std::to_string(static_cast<int>(compression)) + ".bag");
    write_ros1_bag(bag, series, Ros1BagOptions{.compression = compression, .chunk_threshold = 65536});
    auto bytes = gyronoise::test::slurp(bag);
    // Overwrite 64 bytes inside the first chunk's compressed data (the bag header record
    // takes the first 4 KiB; the first chunk follows with its connection record).
    for (std::size_t i = 0; i < 64; ++i) bytes[4096 + 600 + i] = static_cast<char>(0xA5 ^ i);
    std::ofstream(bag, std::ios::binary) << bytes;
    SCOPED_TRACE(bag);
    const auto message = input_error_of([&] { read_all(bag); });
    EXPECT_NE(message.find(bag), std::string::npos) << message;
    EXPECT_NE(message.find("the record at byte 4117: a"), std::string::npos) << message;
    EXPECT_NE(message.find("chunk does not decompress"), std::string::npos) << message;
  }
}

TEST_F(Ros1Bag, GarbageAnywhereIsRefusedOrReadWithoutACrash) {
  // rosbag_storage trusts the lengths and index offsets of a bag and crashes on corrupt
  // ones; the structure check before it must stop each. 16 bytes of garbage at 150
  // places spread over the file, in every compression: an InputError naming the file,
  // or (garbage over a payload's unread fields, which no checksum covers) a read.
  const auto series = seeded_series(2000);
  for (const auto compression : {rosbag::compression::Uncompressed, rosbag::compression::BZ2,
                                 rosbag::compression::LZ4}) {
    const auto bag = path("garbage.bag");
    write_ros1_bag(bag, series, Ros1BagOptions{.compression = compression, .chunk_threshold = 32768});
    const auto clean = gyronoise::test::slurp(bag);
    std::size_t refused = 0;
    for (std::size_t k = 0; k < 150; ++k) {
      auto bytes = clean;
      const std::size_t at = (k * 7919 * 131) % (bytes.size() - 16);  // spread, fixed
      for (std::size_t i = 0; i < 16; ++i) bytes[at + i] = static_cast<char>(0xFF - 13 * i);
      std::ofstream(bag, std::ios::binary) << bytes;
      SCOPED_TRACE("compression " + std::to_string(static_cast<int>(compression)) +
                   ", garbage at " + std::to_string(at));
      const auto message = input_error_of([&] { read_all(bag); });
      if (!message.empty()) {
        ++refused;
        EXPECT_NE(message.find(bag), std::string::npos) << message;
      }
    }
    // Compressed, almost every place is inside a chunk and breaks it; uncompressed, the
    // lengths, index entries and the six values are a fair share of the bytes.
    EXPECT_GT(refused, compression == rosbag::compression::Uncompressed ? 10U : 100U);
  }
}

}  // namespace
