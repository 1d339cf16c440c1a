// The CDR payload of a ROS 2 sensor_msgs/msg/Imu (docs/bags.md, "The CDR payload"),
// decoded with Fast-CDR, the serialiser ROS 2 itself uses; and the one form of a bag
// error message (bag_error).
#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>
#include <fastcdr/exceptions/Exception.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <string>

#include "bag_formats.hpp"
#include "gyronoise/core/text.hpp"

namespace gyronoise::io::bags {

InputError bag_error(const BagPlace& place, const std::string& rule) {
  ErrorContext context{.source = place.file};
  if (!place.topic.empty()) context.key = "topic " + place.topic;
  if (!place.message) return InputError(rule, std::move(context));
  return InputError("message " + std::to_string(*place.message) + ": " + rule,
                    std::move(context));
}

namespace {

namespace fcdr = eprosima::fastcdr;

// sensor_msgs/msg/Imu after its header: orientation (4), orientation_covariance (9),
// angular_velocity (3), angular_velocity_covariance (9), linear_acceleration (3),
// linear_acceleration_covariance (9), all float64.
constexpr std::size_t kImuDoubles = 4 + 9 + 3 + 9 + 3 + 9;
constexpr std::size_t kAngularVelocity = 4 + 9;
constexpr std::size_t kLinearAcceleration = 4 + 9 + 3 + 9;
// Serialisers may pad a sample to a multiple of 4 bytes; more left over is not an Imu.
constexpr std::size_t kMaxTrailingPadding = 3;

/// An error thrown while decoding, before the place is known to the decoder's caller.
struct DecodeFailure {
  std::string rule;
};

DecodeFailure not_an_imu(const std::string& detail) {
  return DecodeFailure{"does not decode as CDR sensor_msgs/msg/Imu: " + detail};
}

std::string_view value_name(std::size_t i) {
  static constexpr std::array<std::string_view, kImuAxes> names{
      "angular_velocity.x",    "angular_velocity.y",    "angular_velocity.z",
      "linear_acceleration.x", "linear_acceleration.y", "linear_acceleration.z"};
  return names[i];
}

/// header {stamp {int32 sec, uint32 nanosec}, string frame_id}; the frame is skipped
/// (its length is checked against what is left, so no string is built per message).
std::int64_t read_header_stamp(fcdr::Cdr& cdr) {
  std::int32_t sec = 0;
  std::uint32_t nanosec = 0;
  std::uint32_t frame_length = 0;
  cdr >> sec >> nanosec >> frame_length;
  if (nanosec >= 1'000'000'000U)
    throw not_an_imu("header.stamp.nanosec " + std::to_string(nanosec) + " is not below 1e9");
  if (!cdr.jump(frame_length))
    throw not_an_imu("header.frame_id's length " + std::to_string(frame_length) +
                     " runs past the end of the message");
  return static_cast<std::int64_t>(sec) * 1'000'000'000 + nanosec;
}

ImuMessage decode(const unsigned char* data, std::size_t size) {
  // FastBuffer takes a mutable pointer; deserialising only reads it.
  fcdr::FastBuffer buffer(reinterpret_cast<char*>(const_cast<unsigned char*>(data)), size);
  fcdr::Cdr cdr(buffer, fcdr::Cdr::DEFAULT_ENDIAN, fcdr::Cdr::DDS_CDR);
  std::array<double, kImuDoubles> doubles{};
  ImuMessage message;
  try {
    cdr.read_encapsulation();  // sets the byte order the payload declares
    message.header_stamp_ns = read_header_stamp(cdr);
    cdr.deserializeArray(doubles.data(), doubles.size());
  } catch (const fcdr::exception::Exception& e) {
    throw not_an_imu(std::string(e.what()) + " (" + std::to_string(size) + " bytes)");
  }
  const std::size_t left = size - cdr.getSerializedDataLength();
  if (left > kMaxTrailingPadding)
    throw not_an_imu(std::to_string(left) + " bytes left after its last field");
  for (std::size_t i = 0; i < 3; ++i) {
    message.values[i] = doubles[kAngularVelocity + i];
    message.values[3 + i] = doubles[kLinearAcceleration + i];
  }
  for (std::size_t i = 0; i < kImuAxes; ++i)
    if (!std::isfinite(message.values[i]))
      throw DecodeFailure{std::string(value_name(i)) + " is " + text::number(message.values[i]) +
                          ", not a finite number"};
  return message;
}

}  // namespace

ImuMessage decode_ros2_imu_cdr(const unsigned char* data, std::size_t size,
                               const BagPlace& place) {
  try {
    return decode(data, size);
  } catch (const DecodeFailure& failure) {
    throw bag_error(place, failure.rule);
  }
}

ImuMessage decode_ros2_imu_cdr(const unsigned char* data, std::size_t size,
                               const std::string& where) {
  try {
    return decode(data, size);
  } catch (const DecodeFailure& failure) {
    throw InputError(failure.rule, ErrorContext{.source = where});
  }
}

}  // namespace gyronoise::io::bags
