// The ROS 1 bag reader (io/src/bag_ros1.cpp, docs/bags.md "ROS 1 bags"): bags written
// through rosbag::Bag (uncompressed, bz2, lz4 chunks) read back to the last bit, in the
// bag's time order; the payload decoder agrees with rosbag's own instantiate<> on every
// message; every malformed bag is an InputError naming the file (and the topic and the
// message index where there is one), never a crash.
#include <gtest/gtest.h>
#include <rosbag/view.h>
#include <sensor_msgs/MagneticField.h>
#include <unistd.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <boost/make_shared.hpp>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "bag_formats.hpp"
#include "error_support.hpp"
#include "file_support.hpp"
#include "io/bag_reader_support.hpp"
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
using gyronoise::test::expect_equals_series;
using gyronoise::test::ImuSeries;
using gyronoise::test::input_error_of;
using gyronoise::test::Ros1BagOptions;
using gyronoise::test::seeded_series;
using gyronoise::test::write_ros1_bag;

class Ros1Bag : public gyronoise::test::BagReaderTest {};

std::vector<ImuMessage> read_all(const std::string& path, const std::string& topic = "/imu0") {
  std::vector<ImuMessage> messages;
  bags::read_ros1_imu(path, topic, [&](const ImuMessage& m) { messages.push_back(m); });
  return messages;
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

// ---- rosbag_storage as the reference: its View over a topic, message by message

/// The topic's messages as rosbag_storage's View gives them, each instantiated as a
/// sensor_msgs/Imu (the independent reference of the reader's order, times and values).
std::vector<ImuMessage> read_through_rosbag(const std::string& path, const std::string& topic) {
  rosbag::Bag bag(path, rosbag::bagmode::Read);
  rosbag::View view(bag, rosbag::TopicQuery(topic));
  std::vector<ImuMessage> messages;
  for (const rosbag::MessageInstance& m : view) {
    const auto imu = m.instantiate<gyronoise::test::Ros1Imu>();
    if (!imu) throw std::runtime_error("reference: not an Imu");
    ImuMessage message;
    message.index = messages.size();
    message.receive_time_ns = static_cast<std::int64_t>(m.getTime().toNSec());
    message.header_stamp_ns = static_cast<std::int64_t>(imu->header.stamp.toNSec());
    message.values = {imu->angular_velocity.x,    imu->angular_velocity.y,    imu->angular_velocity.z,
                      imu->linear_acceleration.x, imu->linear_acceleration.y, imu->linear_acceleration.z};
    messages.push_back(message);
  }
  return messages;
}

void expect_bit_identical(const std::vector<ImuMessage>& read, const std::vector<ImuMessage>& reference) {
  ASSERT_EQ(read.size(), reference.size());
  for (std::size_t i = 0; i < read.size(); ++i) {
    ASSERT_EQ(read[i].index, reference[i].index);
    ASSERT_EQ(read[i].receive_time_ns, reference[i].receive_time_ns) << "message " << i;
    ASSERT_EQ(read[i].header_stamp_ns, reference[i].header_stamp_ns) << "message " << i;
    for (std::size_t k = 0; k < 6; ++k)
      ASSERT_EQ(std::bit_cast<std::uint64_t>(read[i].values[k]), std::bit_cast<std::uint64_t>(reference[i].values[k]))
          << "message " << i << " value " << k;
  }
}

/// One message of a planned bag: its topic, record time, the Imu of series message
/// `i`, and its publisher (callerid; two publishers of one topic are two connections).
struct Planned {
  std::string topic;
  std::int64_t receive_ns = 0;
  std::size_t i = 0;
  std::string callerid;
};

void write_planned(const std::string& path, const ImuSeries& series, const std::vector<Planned>& plan,
                   rosbag::compression::CompressionType compression) {
  rosbag::Bag bag(path, rosbag::bagmode::Write);
  bag.setCompression(compression);
  bag.setChunkThreshold(16 * 1024);  // many chunks: about 45 messages each
  using gyronoise::test::Ros1Imu;
  for (const Planned& p : plan) {
    const ros::Time time = ros::Time().fromNSec(static_cast<std::uint64_t>(p.receive_ns));
    if (p.topic == "/mag") {
      bag.write(p.topic, time, magnetic_field());
    } else if (p.callerid.empty()) {
      bag.write(p.topic, time, gyronoise::test::imu_ros1(series, p.i));
    } else {
      auto header = boost::make_shared<ros::M_string>();
      (*header)["callerid"] = p.callerid;
      (*header)["type"] = ros::message_traits::DataType<Ros1Imu>::value();
      (*header)["md5sum"] = ros::message_traits::MD5Sum<Ros1Imu>::value();
      (*header)["message_definition"] = ros::message_traits::Definition<Ros1Imu>::value();
      bag.write(p.topic, time, gyronoise::test::imu_ros1(series, p.i), header);
    }
  }
  bag.close();
}

/// The layouts the reference test writes, 3000 messages of /imu0 each (and more topics
/// in the last): record times in order; in threes of equal times (ties inside chunks
/// and across their boundaries); out of order across chunks (the first 500 messages
/// recorded after all others, one tie across far-apart chunks, one swap inside a
/// chunk: the chunks' time ranges overlap, so the reader sorts); several topics
/// interleaved, /imu0 from two publishers in turn, /imu1 and /mag between.
std::vector<std::pair<std::string, std::vector<Planned>>> reference_layouts() {
  constexpr std::size_t n = 3000;
  constexpr std::int64_t t0 = 1'700'000'000'000'000'000LL, step = 5'000'000;
  std::vector<std::pair<std::string, std::vector<Planned>>> layouts;
  std::vector<Planned> in_order, ties, out_of_order, several;
  for (std::size_t i = 0; i < n; ++i) {
    const auto k = static_cast<std::int64_t>(i);
    in_order.push_back({"/imu0", t0 + k * step, i, ""});
    ties.push_back({"/imu0", t0 + (k / 3) * 3 * step, i, ""});
    out_of_order.push_back({"/imu0", i < 500 ? t0 + (3000 + k) * step : t0 + k * step, i, ""});
    several.push_back({"/imu0", t0 + k * step, i, i % 2 ? "/driver_b" : "/driver_a"});
    if (i % 3 == 0) several.push_back({"/imu1", t0 + k * step + 1000, (i * 7) % n, ""});
    if (i % 10 == 0) several.push_back({"/mag", t0 + k * step + 2000, 0, ""});
  }
  out_of_order[2900].receive_ns = out_of_order[100].receive_ns;  // a tie, 2800 messages apart
  std::swap(out_of_order[1200].receive_ns, out_of_order[1201].receive_ns);
  layouts.push_back({"in_order", in_order});
  layouts.push_back({"ties", ties});
  layouts.push_back({"out_of_order", out_of_order});
  layouts.push_back({"several_topics", several});
  return layouts;
}

TEST_F(Ros1Bag, EveryLayoutReadsAsRosbagsViewToTheLastBit) {
  // The reader replaces rosbag_storage: for each layout and compression, its topic list
  // and every Imu topic's messages (order, record time, header stamp, six values, by
  // their bits) equal what rosbag_storage's View gives.
  const auto series = seeded_series(3000, 200.0, 41);
  for (const auto& [name, plan] : reference_layouts()) {
    for (const auto compression : {rosbag::compression::Uncompressed, rosbag::compression::BZ2,
                                   rosbag::compression::LZ4}) {
      const auto bag = path(name + "_" + std::to_string(static_cast<int>(compression)) + ".bag");
      write_planned(bag, series, plan, compression);
      SCOPED_TRACE(bag);
      const auto topics = bags::ros1_imu_topics(bag);
      ASSERT_EQ(topics.size(), name == "several_topics" ? 2U : 1U);
      for (const auto& topic : topics) {
        SCOPED_TRACE(topic.name);
        const auto reference = read_through_rosbag(bag, topic.name);
        EXPECT_EQ(topic.message_count, reference.size());
        expect_bit_identical(read_all(bag, topic.name), reference);
      }
    }
  }
}

TEST_F(Ros1Bag, OutOfOrderChunksNameABadMessageByItsIndexInRosbagsOrder) {
  // Chunks out of time order: the reader keeps and sorts the messages, and a message
  // that does not decode is named by its index in the sorted order (rosbag's View's),
  // found here through rosbag_storage itself.
  auto series = seeded_series(3000, 200.0, 41);
  series.values[0][10] = std::numeric_limits<double>::infinity();  // written 11th, read much later
  const auto bag = path("late_bad.bag");
  write_planned(bag, series, reference_layouts()[2].second, rosbag::compression::LZ4);
  const auto reference = read_through_rosbag(bag, "/imu0");
  const auto bad = std::find_if(reference.begin(), reference.end(),
                                [](const ImuMessage& m) { return std::isinf(m.values[0]); });
  ASSERT_NE(bad, reference.end());
  ASSERT_GT(bad->index, 2000U);
  const auto message = input_error_of([&] { read_all(bag); });
  EXPECT_NE(message.find("message " + std::to_string(bad->index) + ": angular_velocity.x is inf"), std::string::npos)
      << message;
}

TEST_F(Ros1Bag, AChunkInfoThatMiscountsItsChunkIsRefused) {
  const auto bag = path("miscount.bag");
  write_ros1_bag(bag, seeded_series(500), Ros1BagOptions{.chunk_threshold = 16384});
  auto bytes = gyronoise::test::slurp(bag);
  // The last chunk info's data: (conn 0, count); one more message than its chunk holds.
  std::uint32_t count = 0;
  std::memcpy(&count, bytes.data() + bytes.size() - 4, 4);
  ++count;
  std::memcpy(bytes.data() + bytes.size() - 4, &count, 4);
  std::ofstream(bag, std::ios::binary) << bytes;
  EXPECT_EQ(bags::ros1_imu_topics(bag).front().message_count, 501U);  // the summary alone believes it
  const auto message = input_error_of([&] { read_all(bag); });
  EXPECT_NE(message.find(bag), std::string::npos) << message;
  EXPECT_NE(message.find("index data do not list the messages its chunk info counts"), std::string::npos) << message;
}

TEST_F(Ros1Bag, ABagWithoutAnIndexIsRefusedAsSuch) {
  const auto bag = path("unindexed.bag");
  write_ros1_bag(bag, seeded_series(100));
  auto bytes = gyronoise::test::slurp(bag);
  const auto at = bytes.find("index_pos=");
  ASSERT_NE(at, std::string::npos);
  std::memset(bytes.data() + at + 10, 0, 8);  // rosbag's header while recording
  std::ofstream(bag, std::ios::binary) << bytes;
  for (const auto& message : {input_error_of([&] { read_all(bag); }), input_error_of([&] { bags::ros1_imu_topics(bag); })}) {
    EXPECT_NE(message.find(bag), std::string::npos) << message;
    EXPECT_NE(message.find("no index"), std::string::npos) << message;
  }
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

TEST_F(Ros1Bag, AnImuTopicWithNoMessagesIsListedAndRefusedAsEmpty) {
  // A connection record without messages (another writer's: rosbag writes a connection
  // with its first message). rosbag_storage hides such a connection; this reader lists
  // its topic with 0 messages, and reading it is "the topic has no messages", naming the
  // file and the topic, as the other formats do.
  const auto bag = path("empty.bag");
  write_ros1_bag(bag, seeded_series(20));
  const auto bytes = gyronoise::test::with_empty_ros1_imu_connection(gyronoise::test::slurp(bag), "/imu_empty");
  std::ofstream(bag, std::ios::binary) << bytes;
  const auto topics = bags::ros1_imu_topics(bag);
  ASSERT_EQ(topics.size(), 2U);
  EXPECT_EQ(topics[0].name, "/imu0");
  EXPECT_EQ(topics[0].message_count, 20U);
  EXPECT_EQ(topics[1].name, "/imu_empty");
  EXPECT_EQ(topics[1].message_count, 0U);
  EXPECT_EQ(read_all(bag).size(), 20U);  // the bag with the extra connection reads
  for (const auto& message : {input_error_of([&] { read_all(bag, "/imu_empty"); }),
                              input_error_of([&] { gyronoise::io::read_imu_bag(bag, {.topic = "/imu_empty"}); })}) {
    EXPECT_NE(message.find(bag), std::string::npos) << message;
    EXPECT_NE(message.find("topic /imu_empty"), std::string::npos) << message;
    EXPECT_NE(message.find("the topic has no messages"), std::string::npos) << message;
  }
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
