// The ROS 2 sqlite3 bag reader (io/src/bag_ros2_sqlite.cpp, docs/bags.md "ROS 2 sqlite3
// bags"): bags written with rosbag2's schema and Fast-CDR payloads read back to the last
// bit, ordered by timestamp then id; every malformed bag is an InputError naming the file
// (and the topic and the message index where there is one), never a crash.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "bag_formats.hpp"
#include "error_support.hpp"
#include "file_support.hpp"
#include "io/bag_reader_support.hpp"
#include "io/ros_bag_writers.hpp"

namespace {

namespace fs = std::filesystem;
namespace bags = gyronoise::io::bags;
namespace fcdr = eprosima::fastcdr;
using gyronoise::io::ImuMessage;
using gyronoise::test::expect_equals_series;
using gyronoise::test::ImuSeries;
using gyronoise::test::input_error_of;
using gyronoise::test::Ros2BagOptions;
using gyronoise::test::seeded_series;
using gyronoise::test::write_ros2_sqlite3_bag;

class Ros2SqliteBag : public gyronoise::test::BagReaderTest {};

std::vector<ImuMessage> read_all(const std::string& path, const std::string& topic = "/imu0") {
  std::vector<ImuMessage> messages;
  bags::read_ros2_sqlite3_imu(path, topic, [&](const ImuMessage& m) { messages.push_back(m); });
  return messages;
}


void expect_names(const std::string& message, const std::string& file, const std::string& topic,
                  const std::string& rule) {
  EXPECT_NE(message.find(file), std::string::npos) << message;
  EXPECT_NE(message.find("topic " + topic), std::string::npos) << message;
  EXPECT_NE(message.find(rule), std::string::npos) << message;
}

TEST_F(Ros2SqliteBag, BothByteOrdersReadBackToTheLastBit) {
  const auto series = seeded_series(5000);
  for (const auto order : {fcdr::Cdr::LITTLE_ENDIANNESS, fcdr::Cdr::BIG_ENDIANNESS}) {
    const auto db3 = write_ros2_sqlite3_bag(path("bag" + std::to_string(order)), series,
                                            Ros2BagOptions{.order = order});
    SCOPED_TRACE(db3);
    expect_equals_series(read_all(db3), series);
  }
}

TEST_F(Ros2SqliteBag, PerMessageZstdCompressionReadsBackToTheLastBit) {
  const auto series = seeded_series(2000);
  const auto db3 = write_ros2_sqlite3_bag(path("zstd"), series, Ros2BagOptions{.zstd_messages = true});
  expect_equals_series(read_all(db3), series);
}

TEST_F(Ros2SqliteBag, ABrokenZstdPayloadIsRefusedNamingTheMessage) {
  // Message 9's frame cut after its header: it states its size but does not decompress.
  const auto db3 = write_ros2_sqlite3_bag(
      path("zstd_cut"), seeded_series(20),
      Ros2BagOptions{.zstd_messages = true,
                     .also_sql = "UPDATE messages SET data = substr(data, 1, 12) WHERE id = 10;"});
  expect_names(input_error_of([&] { read_all(db3); }), db3, "/imu0",
               "message 9: its zstd-compressed payload does not decompress");
}

TEST_F(Ros2SqliteBag, MessagesComeOrderedByTimestampThenId) {
  // Rows stored out of time order, and two with one timestamp: read as rosbag2 plays
  // them, by timestamp, ties by id (the row written first first).
  auto series = seeded_series(5);
  std::swap(series.receive_ns[1], series.receive_ns[3]);
  series.receive_ns[4] = series.receive_ns[2];
  const auto db3 = write_ros2_sqlite3_bag(path("order"), series);
  const auto read = read_all(db3);
  ASSERT_EQ(read.size(), 5U);
  const std::vector<std::size_t> expected_rows{0, 3, 2, 4, 1};
  for (std::size_t i = 0; i < read.size(); ++i) {
    EXPECT_EQ(read[i].index, i);
    EXPECT_EQ(read[i].header_stamp_ns, series.stamp_ns[expected_rows[i]]) << i;
    EXPECT_EQ(read[i].values[3], series.values[3][expected_rows[i]]) << i;
  }
}

/// A bag with /imu0 (100), /imu1 (7 rows copied from /imu0), /mag (another type, 3
/// rows), /imu_empty (Imu, no messages) and /imu_json (Imu in another serialisation).
std::string several_topics(const std::string& dir) {
  return write_ros2_sqlite3_bag(
      dir, seeded_series(100),
      Ros2BagOptions{
          .also_sql =
              "INSERT INTO topics VALUES (2, '/imu1', 'sensor_msgs/msg/Imu', 'cdr', '');"
              "INSERT INTO messages (topic_id, timestamp, data)"
              " SELECT 2, timestamp, data FROM messages WHERE topic_id = 1 AND id <= 7;"
              "INSERT INTO topics VALUES (3, '/mag', 'sensor_msgs/msg/MagneticField', 'cdr', '');"
              "INSERT INTO messages (topic_id, timestamp, data)"
              " SELECT 3, timestamp, data FROM messages WHERE topic_id = 1 AND id <= 3;"
              "INSERT INTO topics VALUES (4, '/imu_empty', 'sensor_msgs/msg/Imu', 'cdr', '');"
              "INSERT INTO topics VALUES (5, '/imu_json', 'sensor_msgs/msg/Imu', 'json', '');"});
}

TEST_F(Ros2SqliteBag, TheImuTopicsAreListedWithTheirCounts) {
  const auto db3 = several_topics(path("topics"));
  const auto topics = bags::ros2_sqlite3_imu_topics(db3);
  ASSERT_EQ(topics.size(), 4U);
  EXPECT_EQ(topics[0].name, "/imu0");
  EXPECT_EQ(topics[0].type, "sensor_msgs/msg/Imu");
  EXPECT_EQ(topics[0].message_count, 100U);
  EXPECT_EQ(topics[1].name, "/imu1");
  EXPECT_EQ(topics[1].message_count, 7U);
  EXPECT_EQ(topics[2].name, "/imu_empty");
  EXPECT_EQ(topics[2].message_count, 0U);
  EXPECT_EQ(topics[3].name, "/imu_json");
  EXPECT_EQ(read_all(db3, "/imu1").size(), 7U);
}


TEST_F(Ros2SqliteBag, AnotherTypeOrSerialisationOnTheTopicIsRefused) {
  const auto db3 = several_topics(path("type"));
  expect_names(input_error_of([&] { read_all(db3, "/mag"); }), db3, "/mag",
               "sensor_msgs/msg/MagneticField");
  expect_names(input_error_of([&] { read_all(db3, "/imu_json"); }), db3, "/imu_json",
               "serialization_format is json");
}

TEST_F(Ros2SqliteBag, ATopicWithNoMessagesIsRefused) {
  const auto db3 = several_topics(path("empty"));
  expect_names(input_error_of([&] { read_all(db3, "/imu_empty"); }), db3, "/imu_empty",
               "no messages");
}

TEST_F(Ros2SqliteBag, AnUnknownTopicIsRefusedListingTheImuTopics) {
  const auto db3 = several_topics(path("unknown"));
  const auto message = input_error_of([&] { read_all(db3, "/imu9"); });
  expect_names(message, db3, "/imu9", "/imu0 /imu1 /imu_empty /imu_json");
  EXPECT_EQ(message.find("/mag"), std::string::npos) << message;
}

TEST_F(Ros2SqliteBag, ANonBagFileIsRefused) {
  const auto csv = path("record.csv");
  std::ofstream(csv) << "t,gx\n0,1\n";
  // An SQLite database that is no rosbag2 bag.
  const auto other = write_ros2_sqlite3_bag(
      path("other"), seeded_series(1),
      Ros2BagOptions{.also_sql = "DROP TABLE messages; CREATE TABLE messages(x INTEGER);"});
  for (const auto& [file, rule] :
       std::vector<std::pair<std::string, std::string>>{{csv, "not an SQLite database"},
                                                        {path("missing.db3"), "cannot be opened"},
                                                        {other, "not a ROS 2 sqlite3 bag"}}) {
    const auto listing = input_error_of([&] { bags::ros2_sqlite3_imu_topics(file); });
    EXPECT_NE(listing.find(file), std::string::npos) << listing;
    EXPECT_NE(listing.find(rule), std::string::npos) << listing;
    const auto reading = input_error_of([&] { read_all(file); });
    EXPECT_NE(reading.find(rule), std::string::npos) << reading;
  }
}

TEST_F(Ros2SqliteBag, ATruncatedBagIsRefusedWhereverItIsCut) {
  const auto whole = write_ros2_sqlite3_bag(path("whole"), seeded_series(3000));
  const auto bytes = gyronoise::test::slurp(whole);
  for (const std::size_t cut : {std::size_t{0}, std::size_t{10}, std::size_t{100}, std::size_t{4096},
                                std::size_t{5000}, bytes.size() / 3, bytes.size() / 2,
                                bytes.size() - 4096, bytes.size() - 1}) {
    const auto cut_db3 = path("cut.db3");
    std::ofstream(cut_db3, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(cut));
    SCOPED_TRACE("cut at " + std::to_string(cut) + " of " + std::to_string(bytes.size()));
    const auto message = input_error_of([&] { read_all(cut_db3); });
    EXPECT_NE(message.find(cut_db3), std::string::npos) << message;
  }
}

TEST_F(Ros2SqliteBag, ACorruptPayloadIsRefusedNamingTheMessage) {
  const auto db3 = write_ros2_sqlite3_bag(
      path("payload"), seeded_series(50),
      Ros2BagOptions{.also_sql = "UPDATE messages SET data = substr(data, 1, 40) WHERE id = 18;"});
  const auto message = input_error_of([&] { read_all(db3); });
  expect_names(message, db3, "/imu0", "message 17: does not decode");
}

TEST_F(Ros2SqliteBag, ANonFiniteValueIsRefusedNamingTheMessage) {
  auto series = seeded_series(30);
  series.values[1][12] = std::numeric_limits<double>::infinity();
  const auto db3 = write_ros2_sqlite3_bag(path("inf"), series);
  expect_names(input_error_of([&] { read_all(db3); }), db3, "/imu0",
               "message 12: angular_velocity.y is inf");
}

TEST_F(Ros2SqliteBag, CorruptPagesAreRefusedOrReadWithoutACrash) {
  const auto whole = write_ros2_sqlite3_bag(path("pages"), seeded_series(3000));
  const auto clean = gyronoise::test::slurp(whole);
  // Garbage over 512 bytes at several places of the file. SQLite keeps no checksums, so
  // garbage over a payload's orientation or covariances cannot be seen; what must hold
  // is that nothing crashes and any error is an InputError naming the file (another
  // exception fails the test), and that garbage over the schema page (the first
  // b-tree page, from byte 100) is refused.
  for (const std::size_t at : {std::size_t{100}, std::size_t{4096}, clean.size() / 4,
                               clean.size() / 2, clean.size() - 4096}) {
    auto bytes = clean;
    for (std::size_t i = 0; i < 512; ++i) bytes[at + i] = static_cast<char>(0x5A ^ (i * 7));
    std::ofstream(whole, std::ios::binary) << bytes;
    SCOPED_TRACE("garbage at " + std::to_string(at));
    const auto message = input_error_of([&] { read_all(whole); });
    if (at == 100) {
      EXPECT_NE(message, "");
    }
    if (!message.empty()) {
      EXPECT_NE(message.find(whole), std::string::npos) << message;
    }
  }
}

}  // namespace
