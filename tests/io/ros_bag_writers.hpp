#pragma once
// Test writers of ROS bags through the formats' own libraries (header-only: tests are
// globbed as test_*.cpp): a CDR sensor_msgs/msg/Imu through Fast-CDR, a ROS 1 bag through
// rosbag::Bag, a ROS 2 sqlite3 bag through sqlite3 with rosbag2's schema. Each takes an
// ImuSeries (times and six value vectors) so that a test, another format's test or a
// benchmark writes the same record in every format.
#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>

#include <boost/random/mersenne_twister.hpp>
#include <boost/random/normal_distribution.hpp>

#include <array>
#include <cstdint>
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

}  // namespace gyronoise::test
