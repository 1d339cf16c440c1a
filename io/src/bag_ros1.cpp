// ROS 1 `.bag` (format 2.0) read by its own walk (docs/bags.md, "ROS 1 bags"), not
// through rosbag_storage: rosbag's Bag::open keeps the whole index in memory (about 68
// bytes a message), this reader one chunk at a time. The topics and their message
// counts come from the summary at index_pos (connections, chunk infos); a topic's
// messages come in the order of rosbag's View over it (record time, ties in index
// order), each payload decoded as the serialised bytes of sensor_msgs/Imu.
#include <sensor_msgs/Imu.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "bag_formats.hpp"
#include "bag_ros1_walk.hpp"
#include "gyronoise/core/text.hpp"
#include "input_text.hpp"

namespace gyronoise::io::bags {

namespace {

constexpr std::string_view kRos1ImuType = "sensor_msgs/Imu";

std::string_view imu_md5() { return ros::message_traits::MD5Sum<sensor_msgs::Imu>::value(); }

// The ROS 1 serialisation of sensor_msgs/Imu (little-endian, no padding): header
// {uint32 seq, time stamp {uint32 sec, uint32 nsec}, string frame_id (uint32 length +
// bytes)}, then 4 + 9 + 3 + 9 + 3 + 9 float64 (orientation, its covariance, angular
// velocity, its covariance, linear acceleration, its covariance).
constexpr std::size_t kHeaderFixedBytes = 4 + 4 + 4 + 4;
constexpr std::size_t kBodyBytes = (4 + 9 + 3 + 9 + 3 + 9) * 8;
constexpr std::size_t kAngularVelocityOffset = (4 + 9) * 8;
constexpr std::size_t kLinearAccelerationOffset = (4 + 9 + 3 + 9) * 8;

template <typename T>
T read_le(const std::uint8_t* p) {
  // The bag is little-endian; so is every machine this builds for (checked below).
  T value;
  std::memcpy(&value, p, sizeof value);
  return value;
}
static_assert(std::endian::native == std::endian::little,
              "the ROS 1 payload decoder reads little-endian values directly");

/// The stamp and the six values of a serialised sensor_msgs/Imu into `message`; the
/// rule broken when the bytes are none (empty when they decode).
std::string decode_ros1_imu(const ros1::ChunkBytes payload, ImuMessage& message) {
  const auto refuse = [&](const std::string& detail) {
    return "does not decode as sensor_msgs/Imu (" + std::to_string(payload.size) + " bytes): " + detail;
  };
  if (payload.size < kHeaderFixedBytes + kBodyBytes) return refuse("too short");
  const std::uint8_t* p = payload.data;
  const auto sec = read_le<std::uint32_t>(p + 4);
  const auto nsec = read_le<std::uint32_t>(p + 8);
  const auto frame_length = read_le<std::uint32_t>(p + 12);
  if (payload.size != kHeaderFixedBytes + std::size_t{frame_length} + kBodyBytes)
    return refuse("header.frame_id's length " + std::to_string(frame_length) +
                  " does not match the message's size");
  if (nsec >= 1'000'000'000U) return refuse("header.stamp.nsec " + std::to_string(nsec) + " is not below 1e9");
  message.header_stamp_ns = static_cast<std::int64_t>(sec) * 1'000'000'000 + nsec;
  const std::uint8_t* body = p + kHeaderFixedBytes + frame_length;
  static constexpr std::array<std::string_view, kImuAxes> names{
      "angular_velocity.x",    "angular_velocity.y",    "angular_velocity.z",
      "linear_acceleration.x", "linear_acceleration.y", "linear_acceleration.z"};
  for (std::size_t k = 0; k < 3; ++k) {
    message.values[k] = read_le<double>(body + kAngularVelocityOffset + 8 * k);
    message.values[3 + k] = read_le<double>(body + kLinearAccelerationOffset + 8 * k);
  }
  for (std::size_t k = 0; k < kImuAxes; ++k)
    if (!std::isfinite(message.values[k]))
      return std::string(names[k]) + " is " + text::number(message.values[k]) + ", not a finite number";
  return {};
}

std::string not_readable(const std::string& rule) {
  return "not a readable ROS 1 bag (truncated or corrupt): " + rule;
}

/// Runs `body` with a broken rule of the format turned into the bag error of `place`
/// (the file, and the topic; no message index: the rule names the byte offset).
template <typename Body>
auto named(const BagPlace& place, Body&& body) {
  try {
    return body();
  } catch (const ros1::Broken& b) {
    throw bag_error({place.file, place.topic}, not_readable(b.rule));
  }
}

/// Each topic's connections (a topic may have several publishers), by name.
using Topics = std::map<std::string, std::vector<const ros1::Connection*>>;

Topics topics_of(const ros1::Summary& summary) {
  Topics topics;
  for (const ros1::Connection& c : summary.connections) topics[c.topic].push_back(&c);
  return topics;
}

bool is_imu(const std::vector<const ros1::Connection*>& connections) {
  return std::all_of(connections.begin(), connections.end(),
                     [](const ros1::Connection* c) { return c->type == kRos1ImuType; });
}

/// The messages of the connections in `wanted`, by the chunk infos' counts.
std::uint64_t message_count(const ros1::Summary& summary, const std::vector<std::uint32_t>& wanted) {
  std::uint64_t count = 0;
  for (const ros1::ChunkInfo& chunk : summary.chunks)
    for (const auto& c : chunk.counts)
      if (std::binary_search(wanted.begin(), wanted.end(), c.connection)) count += c.messages;
  return count;
}

std::vector<std::uint32_t> connection_ids(const std::vector<const ros1::Connection*>& connections) {
  std::vector<std::uint32_t> ids;
  for (const ros1::Connection* c : connections) ids.push_back(c->id);
  std::sort(ids.begin(), ids.end());
  return ids;
}

std::vector<ImuTopic> imu_topics_of(const ros1::Summary& summary) {
  std::vector<ImuTopic> found;
  for (const auto& [name, connections] : topics_of(summary)) {
    if (!is_imu(connections)) continue;
    found.push_back({.name = name,
                     .type = std::string(kRos1ImuType),
                     .message_count = message_count(summary, connection_ids(connections))});
  }
  return found;  // std::map: name order
}

std::string listed(const std::vector<ImuTopic>& topics) {
  if (topics.empty()) return "the bag has no sensor_msgs/Imu topic";
  std::string list = "its sensor_msgs/Imu topics are";
  for (const auto& t : topics) list += " " + text::shown(t.name);
  return list;
}

/// The topic's connections, checked to be sensor_msgs/Imu with the MD5 of the type
/// compiled here, as sorted ids.
std::vector<std::uint32_t> imu_connections(const ros1::Summary& summary, const BagPlace& place) {
  const Topics topics = topics_of(summary);
  const auto it = topics.find(place.topic);
  if (it == topics.end()) throw bag_error(place, "no such topic in the bag; " + listed(imu_topics_of(summary)));
  for (const ros1::Connection* c : it->second) {
    if (c->type != kRos1ImuType)
      throw bag_error(place, "the topic's type is " + text::shown(c->type) + ", not " + std::string(kRos1ImuType));
    if (c->md5 != imu_md5())
      throw bag_error(place, "the topic's sensor_msgs/Imu definition has MD5 " + text::shown(c->md5) +
                                 ", not sensor_msgs/Imu's " + std::string(imu_md5()));
  }
  return connection_ids(it->second);
}

/// True when the chunks holding the topic follow one another in record time (each
/// ends no later than the next begins), so that rosbag's order, a stable sort of all
/// of the topic's index entries by time, is each chunk's entries sorted in turn.
bool chunks_in_time_order(const ros1::Summary& summary, const std::vector<std::uint32_t>& wanted) {
  std::optional<std::int64_t> end_before;
  for (const ros1::ChunkInfo& chunk : summary.chunks) {
    const bool holds = std::any_of(chunk.counts.begin(), chunk.counts.end(), [&](const auto& c) {
      return c.messages > 0 && std::binary_search(wanted.begin(), wanted.end(), c.connection);
    });
    if (!holds) continue;
    if (chunk.start_ns > chunk.end_ns || (end_before && *end_before > chunk.start_ns)) return false;
    end_before = chunk.end_ns;
  }
  return true;
}

/// The topic's messages handed to the visitor in rosbag's View order: chunk by chunk
/// when the chunks are in time order (the rule), else all kept and sorted at the end.
class TopicReader {
 public:
  TopicReader(BagPlace& place, std::vector<std::uint32_t> wanted, bool streaming, std::uint64_t count,
              const ImuVisitor& visit)
      : place_(place), wanted_(std::move(wanted)), streaming_(streaming), visit_(visit) {
    if (streaming_) return;
    detail::check_memory_for(static_cast<std::size_t>(count) * sizeof(Kept),
                             "the " + std::to_string(count) + " messages of a bag whose chunks are out of time order",
                             place.file);
    kept_.reserve(static_cast<std::size_t>(count));
  }

  void chunk(const ros1::Chunk& chunk) {
    selected_.clear();
    for (const ros1::IndexEntry& e : chunk.index)
      if (std::binary_search(wanted_.begin(), wanted_.end(), e.connection)) selected_.push_back(e);
    const auto by_time = [](const ros1::IndexEntry& a, const ros1::IndexEntry& b) { return a.time_ns < b.time_ns; };
    if (!std::is_sorted(selected_.begin(), selected_.end(), by_time))
      std::stable_sort(selected_.begin(), selected_.end(), by_time);
    for (const ros1::IndexEntry& e : selected_) {
      ImuMessage message;
      message.receive_time_ns = e.time_ns;
      const std::string failure = decode_ros1_imu(ros1::message_at(chunk, e.offset), message);
      if (streaming_) {
        emit(message, failure);
      } else {
        keep(message, failure);
      }
    }
  }

  /// After the walk: the kept messages sorted (stably: ties stay in index order) and emitted.
  void finish() {
    if (streaming_) return;
    std::stable_sort(kept_.begin(), kept_.end(),
                     [](const Kept& a, const Kept& b) { return a.message.receive_time_ns < b.message.receive_time_ns; });
    for (const Kept& k : kept_) emit(k.message, k.sequence == failed_sequence_ ? failure_ : std::string());
  }

 private:
  struct Kept {
    ImuMessage message;
    std::uint64_t sequence = 0;  ///< in file order
  };

  void emit(ImuMessage message, const std::string& failure) {
    place_.message = next_index_;
    if (!failure.empty()) throw bag_error(place_, failure);
    if (last_time_ && message.receive_time_ns < *last_time_)
      throw bag_error(place_, "its record time " + std::to_string(message.receive_time_ns) +
                                  " ns is before the previous message's, in a chunk its chunk info does not "
                                  "place there (corrupt chunk info)");
    last_time_ = message.receive_time_ns;
    message.index = next_index_++;
    visit_(message);
    place_.message.reset();
  }

  /// Keeps a message for the sort; of the messages that do not decode, the first in
  /// the sorted order is remembered (the error names it at its index there).
  void keep(const ImuMessage& message, const std::string& failure) {
    const std::uint64_t sequence = kept_.size();
    kept_.push_back({message, sequence});
    if (failure.empty()) return;
    if (!failed_sequence_ || message.receive_time_ns < failed_time_) {
      failed_sequence_ = sequence;
      failed_time_ = message.receive_time_ns;
      failure_ = failure;
    }
  }

  BagPlace& place_;
  std::vector<std::uint32_t> wanted_;
  bool streaming_;
  const ImuVisitor& visit_;
  std::vector<ros1::IndexEntry> selected_;
  std::uint64_t next_index_ = 0;
  std::optional<std::int64_t> last_time_;
  std::vector<Kept> kept_;
  std::optional<std::uint64_t> failed_sequence_;
  std::int64_t failed_time_ = 0;
  std::string failure_;
};

}  // namespace

std::vector<ImuTopic> ros1_imu_topics(const std::string& path) {
  const std::string no_topic;
  const BagPlace place{path, no_topic};
  ros1::MappedFile file(place);
  return imu_topics_of(named(place, [&] { return ros1::read_summary(file); }));
}

void read_ros1_imu(const std::string& path, const std::string& topic, const ImuVisitor& visit) {
  BagPlace place{path, topic};
  ros1::MappedFile file(place);
  const ros1::Summary summary = named(place, [&] { return ros1::read_summary(file); });
  std::vector<std::uint32_t> wanted = imu_connections(summary, place);
  const std::uint64_t count = message_count(summary, wanted);
  if (count == 0) throw bag_error(place, "the topic has no messages");
  const bool streaming = chunks_in_time_order(summary, wanted);
  TopicReader reader(place, std::move(wanted), streaming, count, visit);
  named(place, [&] { ros1::walk(file, summary, [&](const ros1::Chunk& c) { reader.chunk(c); }); });
  reader.finish();
}

}  // namespace gyronoise::io::bags
