#pragma once
// Test writers of ROS bags through the formats' own libraries (header-only: tests are
// globbed as test_*.cpp): a CDR sensor_msgs/msg/Imu through Fast-CDR, a ROS 1 bag through
// rosbag::Bag, a ROS 2 sqlite3 bag through sqlite3 with rosbag2's schema. Each takes an
// ImuSeries (times and six value vectors) so that a test, another format's test or a
// benchmark writes the same record in every format.
#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>
#include <sqlite3.h>
#include <zstd.h>

#include <memory>

namespace gyronoise::test {
/// ROS 1's generated messages name `ContainerAllocator::template rebind<char>::other`,
/// which C++20 removed from std::allocator: their types are used with this one, which
/// has it back (the messages' MD5, definition and serialisation are the same).
template <class T>
struct Ros1Allocator : std::allocator<T> {
  Ros1Allocator() = default;
  template <class U>
  Ros1Allocator(const Ros1Allocator<U>&) noexcept {}
  template <class U>
  struct rebind {
    using other = Ros1Allocator<U>;
  };
};
}  // namespace gyronoise::test

#include <rosbag/bag.h>
#include <sensor_msgs/Imu.h>

#include <boost/random/mersenne_twister.hpp>
#include <boost/random/normal_distribution.hpp>

#include <array>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace gyronoise::test {

/// What a test bag holds: per message its header stamp and receive time (ns) and the
/// six values gx gy gz (rad/s), ax ay az (m/s^2).
struct ImuSeries {
  std::vector<std::int64_t> stamp_ns;
  std::vector<std::int64_t> receive_ns;
  std::array<std::vector<double>, 6> values;
  std::string frame_id = "imu_link";

  std::size_t size() const { return stamp_ns.size(); }
};

/// A simulator-like static record: white noise of a MEMS gyro (0.003 rad/s per sample) and
/// accelerometer (0.02 m/s^2, gravity on z), at `rate_hz` from t0, receive times `latency_ns`
/// after the stamps. Seeded, so each call with the same arguments gives the same bits.
inline ImuSeries seeded_series(std::size_t n, double rate_hz = 200.0, std::uint32_t seed = 13,
                               std::int64_t t0_ns = 1'700'000'000'123'456'789LL,
                               std::int64_t latency_ns = 350'000) {
  boost::random::mt19937 engine(seed);
  boost::random::normal_distribution<double> gyro(0.0, 0.003), accel(0.0, 0.02);
  ImuSeries series;
  series.stamp_ns.resize(n);
  series.receive_ns.resize(n);
  for (auto& axis : series.values) axis.resize(n);
  const double step_ns = 1e9 / rate_hz;
  for (std::size_t i = 0; i < n; ++i) {
    series.stamp_ns[i] = t0_ns + static_cast<std::int64_t>(static_cast<double>(i) * step_ns);
    series.receive_ns[i] = series.stamp_ns[i] + latency_ns;
    for (std::size_t k = 0; k < 3; ++k) series.values[k][i] = 0.001 * static_cast<double>(k + 1) + gyro(engine);
    for (std::size_t k = 3; k < 6; ++k)
      series.values[k][i] = (k == 5 ? 9.80665 : 0.0) + accel(engine);
  }
  return series;
}

/// The CDR bytes (encapsulation header first) of sensor_msgs/msg/Imu message i of
/// `series`, through Fast-CDR in the byte order asked for. Orientation and the
/// covariances carry recognisable filler values (a decoder that reads the wrong field
/// would be caught).
inline std::vector<unsigned char> imu_cdr(
    const ImuSeries& series, std::size_t i,
    eprosima::fastcdr::Cdr::Endianness order = eprosima::fastcdr::Cdr::LITTLE_ENDIANNESS) {
  namespace fcdr = eprosima::fastcdr;
  fcdr::FastBuffer buffer;  // grows as needed
  fcdr::Cdr cdr(buffer, order, fcdr::Cdr::DDS_CDR);
  cdr.serialize_encapsulation();
  const std::int64_t stamp = series.stamp_ns[i];
  const auto sec = static_cast<std::int32_t>(stamp / 1'000'000'000);
  const auto nanosec = static_cast<std::uint32_t>(stamp % 1'000'000'000);
  cdr << sec << nanosec << series.frame_id;
  std::array<double, 4> orientation{0.0, 0.0, 0.0, 1.0};
  std::array<double, 9> covariance{-1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0};
  cdr.serializeArray(orientation.data(), orientation.size());
  cdr.serializeArray(covariance.data(), covariance.size());
  for (std::size_t k = 0; k < 3; ++k) cdr << series.values[k][i];
  cdr.serializeArray(covariance.data(), covariance.size());
  for (std::size_t k = 3; k < 6; ++k) cdr << series.values[k][i];
  cdr.serializeArray(covariance.data(), covariance.size());
  const auto* bytes = reinterpret_cast<const unsigned char*>(buffer.getBuffer());
  return {bytes, bytes + cdr.getSerializedDataLength()};
}

// ---- ROS 1 ---------------------------------------------------------------------------

using Ros1Imu = sensor_msgs::Imu_<Ros1Allocator<void>>;

/// Message i of `series` as a ROS 1 sensor_msgs/Imu, with the same filler values as imu_cdr.
inline Ros1Imu imu_ros1(const ImuSeries& series, std::size_t i) {
  Ros1Imu m;
  m.header.seq = static_cast<std::uint32_t>(i);
  m.header.stamp.fromNSec(static_cast<std::uint64_t>(series.stamp_ns[i]));
  m.header.frame_id = series.frame_id;
  m.orientation.w = 1.0;
  const std::array<double, 9> covariance{-1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0};
  for (std::size_t k = 0; k < 9; ++k)
    m.orientation_covariance[k] = m.angular_velocity_covariance[k] =
        m.linear_acceleration_covariance[k] = covariance[k];
  m.angular_velocity.x = series.values[0][i];
  m.angular_velocity.y = series.values[1][i];
  m.angular_velocity.z = series.values[2][i];
  m.linear_acceleration.x = series.values[3][i];
  m.linear_acceleration.y = series.values[4][i];
  m.linear_acceleration.z = series.values[5][i];
  return m;
}

struct Ros1BagOptions {
  std::string topic = "/imu0";
  rosbag::compression::CompressionType compression = rosbag::compression::Uncompressed;
  std::uint32_t chunk_threshold = 768 * 1024;  // rosbag's default
  /// Writes more into the open bag after the series (other topics, other types).
  std::function<void(rosbag::Bag&)> also;
};

/// A ROS 1 bag of `series` on one topic through rosbag::Bag; the record time of message
/// i is series.receive_ns[i].
inline void write_ros1_bag(const std::string& path, const ImuSeries& series,
                           const Ros1BagOptions& options = {}) {
  rosbag::Bag bag(path, rosbag::bagmode::Write);
  bag.setCompression(options.compression);
  bag.setChunkThreshold(options.chunk_threshold);
  for (std::size_t i = 0; i < series.size(); ++i) {
    ros::Time receive;
    receive.fromNSec(static_cast<std::uint64_t>(series.receive_ns[i]));
    bag.write(options.topic, receive, imu_ros1(series, i));
  }
  if (options.also) options.also(bag);
  bag.close();
}

/// Bytes of the ROS 1 format by hand, for what rosbag::Bag does not write: a record's
/// header fields (uint32 length, "name=value" each) and a record (uint32 header length,
/// the header, uint32 data length, the data), little-endian.
inline std::string ros1_fields(const std::vector<std::string>& fields) {
  std::string out;
  for (const auto& f : fields) {
    const auto n = static_cast<std::uint32_t>(f.size());
    out.append(reinterpret_cast<const char*>(&n), 4).append(f);
  }
  return out;
}
inline std::string ros1_record(const std::string& header, const std::string& data) {
  const auto h = static_cast<std::uint32_t>(header.size());
  const auto d = static_cast<std::uint32_t>(data.size());
  return std::string(reinterpret_cast<const char*>(&h), 4) + header +
         std::string(reinterpret_cast<const char*>(&d), 4) + data;
}

namespace detail {
/// Where the value of the bag header's field `name` is in `bag` (the first "name=").
inline std::size_t ros1_header_field_at(const std::string& bag, const std::string& name) {
  const auto at = bag.find(name + "=");
  if (at == std::string::npos) throw std::runtime_error("test writer: no bag header field " + name);
  return at + name.size() + 1;
}
}  // namespace detail

/// `bag` (the bytes of a ROS 1 bag rosbag::Bag wrote) with one more connection, on
/// `topic`, of sensor_msgs/Imu and without messages: rosbag writes a connection with its
/// first message only, so this is done by hand. The connection record goes first at
/// index_pos (connections come before the chunk infos there) and the bag header's
/// conn_count grows by one.
inline std::string with_empty_ros1_imu_connection(std::string bag, const std::string& topic) {
  std::uint64_t index_pos = 0;
  std::memcpy(&index_pos, bag.data() + detail::ros1_header_field_at(bag, "index_pos"), 8);
  const std::size_t count_at = detail::ros1_header_field_at(bag, "conn_count");
  std::uint32_t conn_count = 0;
  std::memcpy(&conn_count, bag.data() + count_at, 4);
  const std::uint32_t id = conn_count;  // ids are 0 .. conn_count - 1
  const std::string header = ros1_fields(
      {std::string("op=\x07", 4), "conn=" + std::string(reinterpret_cast<const char*>(&id), 4), "topic=" + topic});
  const std::string data =
      ros1_fields({"topic=" + topic, "type=sensor_msgs/Imu",
                   "md5sum=" + std::string(ros::message_traits::MD5Sum<Ros1Imu>::value()),
                   "message_definition=" + std::string(ros::message_traits::Definition<Ros1Imu>::value())});
  bag.insert(static_cast<std::size_t>(index_pos), ros1_record(header, data));
  ++conn_count;
  std::memcpy(bag.data() + count_at, &conn_count, 4);
  return bag;
}

// ---- ROS 2 sqlite3 ---------------------------------------------------------------------

struct Ros2BagOptions {
  std::string topic = "/imu0";
  std::string type = "sensor_msgs/msg/Imu";
  std::string serialization_format = "cdr";
  eprosima::fastcdr::Cdr::Endianness order = eprosima::fastcdr::Cdr::LITTLE_ENDIANNESS;
  /// Also write the bag directory's metadata.yaml (rosbag2's version 5 layout).
  bool metadata = true;
  /// rosbag2's per-message compression: each payload one zstd frame.
  bool zstd_messages = false;
  /// Runs more SQL on the open database after the series (other topics, broken rows).
  std::string also_sql;
};

namespace detail {
inline void sql(sqlite3* db, const std::string& statement) {
  char* message = nullptr;
  if (sqlite3_exec(db, statement.c_str(), nullptr, nullptr, &message) != SQLITE_OK) {
    const std::string text = message ? message : "?";
    sqlite3_free(message);
    throw std::runtime_error("test writer: " + text + " in: " + statement);
  }
}

inline void write_metadata(const std::filesystem::path& dir, const std::string& file,
                           const ImuSeries& series, const Ros2BagOptions& o) {
  const std::int64_t start = series.size() ? series.receive_ns.front() : 0;
  const std::int64_t duration = series.size() ? series.receive_ns.back() - start : 0;
  std::ofstream out(dir / "metadata.yaml");
  out << "rosbag2_bagfile_information:\n"
      << "  version: 5\n  storage_identifier: sqlite3\n"
      << "  duration:\n    nanoseconds: " << duration << "\n"
      << "  starting_time:\n    nanoseconds_since_epoch: " << start << "\n"
      << "  message_count: " << series.size() << "\n"
      << "  topics_with_message_count:\n"
      << "    - topic_metadata:\n"
      << "        name: " << o.topic << "\n        type: " << o.type << "\n"
      << "        serialization_format: " << o.serialization_format << "\n"
      << "        offered_qos_profiles: \"\"\n"
      << "      message_count: " << series.size() << "\n"
      << "  compression_format: " << (o.zstd_messages ? "zstd" : "\"\"")
      << "\n  compression_mode: " << (o.zstd_messages ? "MESSAGE" : "\"\"") << "\n"
      << "  relative_file_paths:\n    - " << file << "\n"
      << "  files:\n    - path: " << file << "\n"
      << "      starting_time:\n        nanoseconds_since_epoch: " << start << "\n"
      << "      duration:\n        nanoseconds: " << duration << "\n"
      << "      message_count: " << series.size() << "\n";
}
}  // namespace detail

/// A ROS 2 sqlite3 bag directory `dir` (created) holding `dir`/<name>_0.db3 with rosbag2's
/// schema (topics, messages with the CDR payloads through Fast-CDR, the timestamp index)
/// and its metadata.yaml; the record time of message i is series.receive_ns[i]. Returns the
/// .db3 path.
inline std::string write_ros2_sqlite3_bag(const std::string& dir, const ImuSeries& series,
                                          const Ros2BagOptions& o = {}) {
  namespace fs = std::filesystem;
  fs::create_directories(dir);
  const std::string file = fs::path(dir).filename().string() + "_0.db3";
  const std::string db_path = (fs::path(dir) / file).string();
  fs::remove(db_path);
  sqlite3* db = nullptr;
  if (sqlite3_open(db_path.c_str(), &db) != SQLITE_OK)
    throw std::runtime_error("test writer: cannot create " + db_path);
  try {
    detail::sql(db,
                "CREATE TABLE schema(schema_version INTEGER PRIMARY KEY, ros_distro TEXT NOT NULL);"
                "INSERT INTO schema VALUES (3, 'humble');"
                "CREATE TABLE topics(id INTEGER PRIMARY KEY, name TEXT NOT NULL, type TEXT NOT NULL,"
                " serialization_format TEXT NOT NULL, offered_qos_profiles TEXT NOT NULL);"
                "CREATE TABLE messages(id INTEGER PRIMARY KEY, topic_id INTEGER NOT NULL,"
                " timestamp INTEGER NOT NULL, data BLOB NOT NULL);"
                "CREATE INDEX timestamp_idx ON messages (timestamp ASC);");
    sqlite3_stmt* topic = nullptr;
    sqlite3_prepare_v2(db, "INSERT INTO topics VALUES (1, ?, ?, ?, '')", -1, &topic, nullptr);
    sqlite3_bind_text(topic, 1, o.topic.c_str(), -1, SQLITE_TRANSIENT);
    sqlite3_bind_text(topic, 2, o.type.c_str(), -1, SQLITE_TRANSIENT);
    sqlite3_bind_text(topic, 3, o.serialization_format.c_str(), -1, SQLITE_TRANSIENT);
    const int topic_rc = sqlite3_step(topic);
    sqlite3_finalize(topic);
    if (topic_rc != SQLITE_DONE) throw std::runtime_error("test writer: topic row");
    detail::sql(db, "BEGIN");
    sqlite3_stmt* insert = nullptr;
    sqlite3_prepare_v2(db, "INSERT INTO messages (topic_id, timestamp, data) VALUES (1, ?, ?)", -1,
                       &insert, nullptr);
    for (std::size_t i = 0; i < series.size(); ++i) {
      auto bytes = imu_cdr(series, i, o.order);
      if (o.zstd_messages) {
        std::vector<unsigned char> frame(ZSTD_compressBound(bytes.size()));
        const std::size_t n = ZSTD_compress(frame.data(), frame.size(), bytes.data(), bytes.size(), 3);
        if (ZSTD_isError(n)) throw std::runtime_error("test writer: zstd");
        frame.resize(n);
        bytes = std::move(frame);
      }
      sqlite3_bind_int64(insert, 1, series.receive_ns[i]);
      sqlite3_bind_blob(insert, 2, bytes.data(), static_cast<int>(bytes.size()), SQLITE_TRANSIENT);
      if (sqlite3_step(insert) != SQLITE_DONE) throw std::runtime_error("test writer: message row");
      sqlite3_reset(insert);
    }
    sqlite3_finalize(insert);
    detail::sql(db, "COMMIT");
    if (!o.also_sql.empty()) detail::sql(db, o.also_sql);
  } catch (...) {
    sqlite3_close(db);
    throw;
  }
  sqlite3_close(db);
  if (o.metadata) detail::write_metadata(dir, file, series, o);
  return db_path;
}

}  // namespace gyronoise::test
