// ROS 1 `.bag` (format 2.0) through rosbag_storage (docs/bags.md, "ROS 1 bags"): the
// connections give each topic's type and MD5; a topic's messages come in the order of
// rosbag's View (the bag's record time, ties in index order), and each payload is read
// as the serialised bytes of sensor_msgs/Imu and decoded here, without building the
// message (no allocation per message once the first is read).
#include <rosbag/bag.h>
#include <rosbag/exceptions.h>
#include <rosbag/query.h>
#include <rosbag/view.h>
#include <sensor_msgs/Imu.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <exception>
#include <map>
#include <string>
#include <vector>

#include "bag_formats.hpp"
#include "bag_ros1_check.hpp"
#include "gyronoise/core/text.hpp"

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
// A frame_id longer than this is not an Imu header (and its bytes are never reserved).
constexpr std::uint32_t kMaxFrameIdBytes = 1U << 16;

/// rosbag writes a message's bytes through Stream::advance; this stream keeps them in one
/// reused buffer and refuses a payload no Imu message has (before allocating for it).
class PayloadBuffer {
 public:
  void clear() { bytes_.clear(); }
  std::uint8_t* advance(std::uint32_t n) {
    if (bytes_.size() + n > kHeaderFixedBytes + kMaxFrameIdBytes + kBodyBytes)
      throw TooLarge{bytes_.size() + n};
    const std::size_t old = bytes_.size();
    bytes_.resize(old + n);
    return bytes_.data() + old;
  }
  const std::vector<std::uint8_t>& bytes() const { return bytes_; }

  struct TooLarge {
    std::size_t size;
  };

 private:
  std::vector<std::uint8_t> bytes_;
};

template <typename T>
T read_le(const std::uint8_t* p) {
  // The bag is little-endian; so is every machine this builds for (checked below).
  T value;
  std::memcpy(&value, p, sizeof value);
  return value;
}
static_assert(std::endian::native == std::endian::little,
              "the ROS 1 payload decoder reads little-endian values directly");

/// The stamp and the six values of a serialised sensor_msgs/Imu, or InputError at `place`.
ImuMessage decode_ros1_imu(const std::vector<std::uint8_t>& bytes, const BagPlace& place) {
  const auto refuse = [&](const std::string& detail) {
    return bag_error(place, "does not decode as sensor_msgs/Imu (" +
                                std::to_string(bytes.size()) + " bytes): " + detail);
  };
  if (bytes.size() < kHeaderFixedBytes + kBodyBytes) throw refuse("too short");
  const std::uint8_t* p = bytes.data();
  const auto sec = read_le<std::uint32_t>(p + 4);
  const auto nsec = read_le<std::uint32_t>(p + 8);
  const auto frame_length = read_le<std::uint32_t>(p + 12);
  if (bytes.size() != kHeaderFixedBytes + std::size_t{frame_length} + kBodyBytes)
    throw refuse("header.frame_id's length " + std::to_string(frame_length) +
                 " does not match the message's size");
  if (nsec >= 1'000'000'000U)
    throw refuse("header.stamp.nsec " + std::to_string(nsec) + " is not below 1e9");
  ImuMessage message;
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
      throw bag_error(place, std::string(names[k]) + " is " + text::number(message.values[k]) +
                                 ", not a finite number");
  return message;
}

/// Runs `body` with rosbag's exceptions (and Boost's, and the standard library's from
/// inside it) turned into InputError at `place`; InputError passes through.
template <typename Body>
auto guarded(const BagPlace& place, Body&& body) {
  try {
    return body();
  } catch (const InputError&) {
    throw;
  } catch (const rosbag::BagUnindexedException&) {
    throw bag_error(place, "the ROS 1 bag has no index (a recording cut off before its end; "
                           "`rosbag reindex` writes one)");
  } catch (const rosbag::BagIOException& e) {
    throw bag_error(place, std::string("not a readable ROS 1 bag (truncated or corrupt): ") +
                               e.what());
  } catch (const std::exception& e) {  // rosbag::BagException and what its libraries throw
    throw bag_error(place, std::string("not a readable ROS 1 bag: ") + e.what());
  }
}

struct TopicConnections {
  std::vector<const rosbag::ConnectionInfo*> connections;
};

/// Every topic of the bag with its connections (a topic may have several publishers).
std::map<std::string, TopicConnections> topics_of(rosbag::View& everything) {
  std::map<std::string, TopicConnections> topics;
  for (const rosbag::ConnectionInfo* c : everything.getConnections())
    topics[c->topic].connections.push_back(c);
  return topics;
}

bool is_imu(const TopicConnections& topic) {
  return std::all_of(topic.connections.begin(), topic.connections.end(),
                     [](const rosbag::ConnectionInfo* c) { return c->datatype == kRos1ImuType; });
}

std::vector<ImuTopic> imu_topics_of(const rosbag::Bag& bag,
                                    const std::map<std::string, TopicConnections>& topics) {
  std::vector<ImuTopic> found;
  for (const auto& [name, topic] : topics) {
    if (!is_imu(topic)) continue;
    rosbag::View view(bag, rosbag::TopicQuery(name));
    found.push_back({.name = name, .type = std::string(kRos1ImuType), .message_count = view.size()});
  }
  return found;  // std::map: name order
}

std::string listed(const std::vector<ImuTopic>& topics) {
  if (topics.empty()) return "the bag has no sensor_msgs/Imu topic";
  std::string list = "its sensor_msgs/Imu topics are";
  for (const auto& t : topics) list += " " + text::shown(t.name);
  return list;
}

/// The topic's connections are sensor_msgs/Imu with the MD5 of the type compiled here.
void check_topic(const rosbag::Bag& bag, const std::map<std::string, TopicConnections>& topics,
                 const BagPlace& place) {
  const auto it = topics.find(place.topic);
  if (it == topics.end())
    throw bag_error(place, "no such topic in the bag; " + listed(imu_topics_of(bag, topics)));
  for (const rosbag::ConnectionInfo* c : it->second.connections) {
    if (c->datatype != kRos1ImuType)
      throw bag_error(place, "the topic's type is " + text::shown(c->datatype) + ", not " +
                                 std::string(kRos1ImuType));
    if (c->md5sum != imu_md5())
      throw bag_error(place, "the topic's sensor_msgs/Imu definition has MD5 " +
                                 text::shown(c->md5sum) + ", not sensor_msgs/Imu's " +
                                 std::string(imu_md5()));
  }
}

void open_for_reading(rosbag::Bag& bag, const std::string& path, const BagPlace& place) {
  check_ros1_bag_structure(place);  // rosbag_storage would crash on a corrupt length
  guarded(place, [&] { bag.open(path, rosbag::bagmode::Read); });
}

}  // namespace

std::vector<ImuTopic> ros1_imu_topics(const std::string& path) {
  const std::string no_topic;
  const BagPlace place{path, no_topic};
  rosbag::Bag bag;
  open_for_reading(bag, path, place);
  return guarded(place, [&] {
    rosbag::View everything(bag);
    return imu_topics_of(bag, topics_of(everything));
  });
}

void read_ros1_imu(const std::string& path, const std::string& topic, const ImuVisitor& visit) {
  BagPlace place{path, topic};
  rosbag::Bag bag;
  open_for_reading(bag, path, place);
  guarded(place, [&] {
    rosbag::View everything(bag);
    check_topic(bag, topics_of(everything), place);
  });
  rosbag::View view;
  guarded(place, [&] { view.addQuery(bag, rosbag::TopicQuery(topic)); });
  if (guarded(place, [&] { return view.size(); }) == 0)
    throw bag_error(place, "the topic has no messages");
  PayloadBuffer payload;
  std::uint64_t index = 0;
  std::exception_ptr visitor_failure;  // the caller's, not the bag's: passed on as it is
  guarded(place, [&] {
    for (const rosbag::MessageInstance& m : view) {
      place.message = index;
      payload.clear();
      try {
        m.write(payload);
      } catch (const PayloadBuffer::TooLarge& large) {
        throw bag_error(place, "a payload of at least " + std::to_string(large.size) +
                                   " bytes is not a sensor_msgs/Imu");
      }
      ImuMessage message = decode_ros1_imu(payload.bytes(), place);
      message.index = index++;
      message.receive_time_ns = static_cast<std::int64_t>(m.getTime().toNSec());
      try {
        visit(message);
      } catch (...) {
        visitor_failure = std::current_exception();
        return;
      }
    }
  });
  if (visitor_failure) std::rethrow_exception(visitor_failure);
}

}  // namespace gyronoise::io::bags
