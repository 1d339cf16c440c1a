#pragma once
// IMU records in robotics bags (docs/bags.md): sensor_msgs/Imu messages of one topic,
// read from a ROS 1 `.bag`, a ROS 2 sqlite3 `.db3` or a ROS 2 / plain `.mcap` file, or
// from a ROS 2 bag directory (its metadata.yaml and storage files).
//
// The format is recognised by content (the "#ROSBAG V2.0" line, the SQLite header, the
// MCAP magic), not by the file's name; a directory is a ROS 2 bag.
//
// Values are SI as the message defines them: angular velocity in rad/s, linear
// acceleration in m/s^2, times in s (ROS's sec + nsec * 1e-9, kept exact as integer
// nanoseconds until the conversion). Messages are returned in storage order, as read;
// what to do with reordered stamps and gaps is the caller's rule (analyse_stamps).
//
// Errors: every rule broken throws InputError naming the file, the topic and the
// message index (0-based, in the topic's storage order) where there is one: a file of
// no known bag format, a truncated file, a corrupt or CRC-failing chunk, a topic that
// is not sensor_msgs/Imu, a topic with no messages, an unknown topic (the message lists
// the Imu topics found), several Imu topics and none chosen (listing them).
// Sizes are checked before allocating (the message count against the memory).
#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace gyronoise::io {

enum class BagFormat { ros1, ros2_sqlite3, mcap };
/// "ros1", "ros2-sqlite3", "mcap".
std::string_view name(BagFormat format);

/// The bag format of a path by its content (a directory: the storage its metadata.yaml
/// names, else the one .db3 or .mcap file inside); nullopt when the path is none of
/// them (a CSV record, "-", a FIFO, a path that does not exist or cannot be opened: the
/// record reader reports those). Throws InputError for a directory that is not a usable
/// ROS 2 bag (no storage file in it, several
/// without a metadata.yaml to order them, a listed file missing or of another format).
std::optional<BagFormat> detect_bag_format(const std::string& path);

/// The six values of one Imu message, in this order.
enum class ImuAxis { gx, gy, gz, ax, ay, az };
inline constexpr std::size_t kImuAxes = 6;
/// "gx" ... "az".
std::string_view name(ImuAxis axis);
/// True for gx, gy, gz (angular velocity, rad/s); false for ax, ay, az (m/s^2).
inline bool is_gyro(ImuAxis axis) { return static_cast<int>(axis) < 3; }

/// Which time a message is given: its header.stamp, or the time the bag recorded it.
enum class BagTime { header, receive };

/// One topic of a bag whose type is sensor_msgs/Imu (ROS 1 "sensor_msgs/Imu", ROS 2
/// "sensor_msgs/msg/Imu").
struct ImuTopic {
  std::string name;
  std::string type;
  std::uint64_t message_count = 0;
};

/// One message as a format reader hands it over.
struct ImuMessage {
  std::uint64_t index = 0;            ///< 0-based, in the topic's storage order
  std::int64_t receive_time_ns = 0;   ///< the bag's record time
  std::int64_t header_stamp_ns = 0;   ///< header.stamp (sec * 1e9 + nanosec)
  std::array<double, kImuAxes> values{};  ///< gx gy gz (rad/s), ax ay az (m/s^2)
};
using ImuVisitor = std::function<void(const ImuMessage&)>;

struct BagReadOptions {
  /// Topic to read; empty: the only sensor_msgs/Imu topic (else an error listing them).
  std::string topic;
  /// Axes kept; the others are not stored (memory: these axes' samples plus a constant).
  std::vector<ImuAxis> axes{ImuAxis::gx, ImuAxis::gy, ImuAxis::gz,
                            ImuAxis::ax, ImuAxis::ay, ImuAxis::az};
  BagTime time = BagTime::header;
};

/// What was read: the chosen time of each message and the kept axes' values.
struct ImuSamples {
  std::string source;                 ///< the path given
  BagFormat format = BagFormat::ros1;
  std::string topic;
  std::vector<ImuAxis> axes;          ///< as BagReadOptions::axes
  /// Chosen time of each message, integer ns as stored (exact; storage order). Seconds
  /// are formed by the caller where needed (analyse_stamps works on these integers).
  std::vector<std::int64_t> time_ns;
  std::vector<std::vector<double>> values;  ///< values[k] is axis axes[k], SI
  /// True when BagTime::header was asked but every header stamp was zero, so the
  /// receive times were used instead (the caller warns).
  bool fell_back_to_receive_time = false;
};

/// The sensor_msgs/Imu topics of a bag, in name order.
std::vector<ImuTopic> imu_topics(const std::string& path);

/// Reads one Imu topic of a bag (see the file comment for the errors).
ImuSamples read_imu_bag(const std::string& path, const BagReadOptions& options);

}  // namespace gyronoise::io
