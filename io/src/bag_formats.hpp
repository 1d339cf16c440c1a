#pragma once
// The per-format readers behind io/imu_bag.hpp (internal). Each lists the
// sensor_msgs/Imu topics of a bag file and streams one topic's messages, in storage
// order, to a visitor; the common layer (imu_bag.cpp) picks the topic, keeps the axes
// and the time asked for, and applies the header-stamp fallback.
//
// Every reader throws InputError naming the file, the topic and the message index on
// a broken rule (truncated file, corrupt or CRC-failing chunk, a message that does not
// decode as sensor_msgs/Imu, an unknown topic or one of another type).
// `path` is a file; for a ROS 2 bag directory the common layer passes its storage file.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "gyronoise/core/error.hpp"
#include "gyronoise/io/imu_bag.hpp"

namespace gyronoise::io::bags {

// ROS 1 `.bag` (the reader's own walk of the format within bounds, one chunk at a time;
// the payload decoded as sensor_msgs/Imu). The topic list comes from the summary at
// index_pos, a connection without messages listed with 0. "Storage order" is rosbag's
// View order here: the bag's record time, ties in index order (docs/bags.md, "ROS 1 bags").
std::vector<ImuTopic> ros1_imu_topics(const std::string& path);
void read_ros1_imu(const std::string& path, const std::string& topic, const ImuVisitor& visit);

// ROS 2 sqlite3 `.db3` (sqlite3, read-only; the CDR payload decoded with Fast-CDR), in
// the order rosbag2 plays it: by timestamp, then id (docs/bags.md, "ROS 2 sqlite3 bags").
std::vector<ImuTopic> ros2_sqlite3_imu_topics(const std::string& path);
void read_ros2_sqlite3_imu(const std::string& path, const std::string& topic,
                           const ImuVisitor& visit);

// MCAP (ROS 2's default storage since Iron): chunked or not, chunks uncompressed, zstd
// or lz4; the channel's schema must be ros2msg sensor_msgs/msg/Imu with a CDR payload.
std::vector<ImuTopic> mcap_imu_topics(const std::string& path);
void read_mcap_imu(const std::string& path, const std::string& topic, const ImuVisitor& visit);

/// A place in a bag, for an error message: the file, the topic (empty: none yet) and
/// the message index (0-based, in the topic's storage order) when there is one.
struct BagPlace {
  const std::string& file;
  const std::string& topic;
  std::optional<std::uint64_t> message{};
};
/// The InputError of `rule` broken at `place`: "FILE: 'topic /imu0': message 17: rule"
/// (ErrorContext: source = the file, key = "topic NAME", the message in the rule).
InputError bag_error(const BagPlace& place, const std::string& rule);

/// Decodes the CDR payload of a ROS 2 sensor_msgs/msg/Imu (encapsulation header
/// included), shared by the sqlite3 and MCAP readers. Throws InputError (with `where`
/// naming file, topic and message index) when it does not decode, or when an angular
/// velocity or linear acceleration is NaN or infinite. The returned message has its
/// header stamp and values; index and receive time are the caller's.
ImuMessage decode_ros2_imu_cdr(const unsigned char* data, std::size_t size,
                               const std::string& where);
/// The same, the error naming `place` (no string built per message: the readers' form).
ImuMessage decode_ros2_imu_cdr(const unsigned char* data, std::size_t size,
                               const BagPlace& place);

}  // namespace gyronoise::io::bags
