// The CDR decoder of ROS 2 sensor_msgs/msg/Imu (io/src/ros2_imu_cdr.cpp): what Fast-CDR
// serialises, in either byte order, decodes to the same bits; a cut, padded or non-finite
// payload is refused with an InputError naming the file, the topic and the message.
#include <gtest/gtest.h>

#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "bag_formats.hpp"
#include "io/ros_bag_writers.hpp"

namespace {

namespace bags = gyronoise::io::bags;
namespace fcdr = eprosima::fastcdr;
using gyronoise::InputError;
using gyronoise::test::imu_cdr;
using gyronoise::test::seeded_series;

const std::string kFile = "record.db3";
const std::string kTopic = "/imu0";

void expect_decodes_to_written(fcdr::Cdr::Endianness order) {
  const auto series = seeded_series(200);
  for (std::size_t i = 0; i < series.size(); ++i) {
    const auto bytes = imu_cdr(series, i, order);
    const auto message =
        bags::decode_ros2_imu_cdr(bytes.data(), bytes.size(), bags::BagPlace{kFile, kTopic, i});
    EXPECT_EQ(message.header_stamp_ns, series.stamp_ns[i]) << i;
    for (std::size_t k = 0; k < 6; ++k)  // to the last bit: EQ on doubles on purpose
      EXPECT_EQ(message.values[k], series.values[k][i]) << "message " << i << " value " << k;
  }
}

TEST(Ros2ImuCdr, LittleEndianDecodesToTheWrittenBits) {
  expect_decodes_to_written(fcdr::Cdr::LITTLE_ENDIANNESS);
}

TEST(Ros2ImuCdr, BigEndianDecodesToTheWrittenBits) {
  expect_decodes_to_written(fcdr::Cdr::BIG_ENDIANNESS);
}

TEST(Ros2ImuCdr, BothByteOrdersDiffer) {
  // The big-endian payload is really another byte sequence (the test above is not vacuous).
  const auto series = seeded_series(1);
  EXPECT_NE(imu_cdr(series, 0, fcdr::Cdr::LITTLE_ENDIANNESS),
            imu_cdr(series, 0, fcdr::Cdr::BIG_ENDIANNESS));
}

TEST(Ros2ImuCdr, LongAndEmptyFrameIdsAreSkipped) {
  for (const auto& frame : {std::string(), std::string(300, 'f')}) {
    auto series = seeded_series(3);
    series.frame_id = frame;
    const auto bytes = imu_cdr(series, 2);
    const auto message = bags::decode_ros2_imu_cdr(bytes.data(), bytes.size(), "x");
    EXPECT_EQ(message.values[4], series.values[4][2]);
  }
}

std::string error_of(const std::vector<unsigned char>& bytes, std::uint64_t index = 7) {
  try {
    bags::decode_ros2_imu_cdr(bytes.data(), bytes.size(), bags::BagPlace{kFile, kTopic, index});
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

void expect_names_the_place(const std::string& message) {
  EXPECT_NE(message.find(kFile), std::string::npos) << message;
  EXPECT_NE(message.find(kTopic), std::string::npos) << message;
  EXPECT_NE(message.find("message 7"), std::string::npos) << message;
}

TEST(Ros2ImuCdr, EveryCutPayloadIsRefused) {
  const auto whole = imu_cdr(seeded_series(1), 0);
  for (std::size_t cut = 0; cut < whole.size(); ++cut) {
    const std::vector<unsigned char> part(whole.begin(), whole.begin() + cut);
    const auto message = error_of(part);
    expect_names_the_place(message);
    EXPECT_NE(message.find("does not decode"), std::string::npos) << cut << ": " << message;
  }
}

TEST(Ros2ImuCdr, TrailingBytesBeyondPaddingAreRefused) {
  auto bytes = imu_cdr(seeded_series(1), 0);
  bytes.resize(bytes.size() + 3);
  EXPECT_EQ(error_of(bytes), "(no error)");  // CDR padding to 4 bytes
  bytes.resize(bytes.size() + 5);
  const auto message = error_of(bytes);
  expect_names_the_place(message);
  EXPECT_NE(message.find("8 bytes left"), std::string::npos) << message;
}

TEST(Ros2ImuCdr, AFrameLengthPastTheEndIsRefused) {
  auto bytes = imu_cdr(seeded_series(1), 0);
  const std::uint32_t huge = 0xFFFFFFF0U;  // little-endian, after the 4+8 header bytes
  std::memcpy(bytes.data() + 12, &huge, sizeof huge);
  const auto message = error_of(bytes);
  expect_names_the_place(message);
  EXPECT_NE(message.find("frame_id"), std::string::npos) << message;
}

TEST(Ros2ImuCdr, NonFiniteRatesAndAccelerationsAreRefused) {
  for (std::size_t k = 0; k < 6; ++k) {
    for (const double bad : {std::numeric_limits<double>::quiet_NaN(),
                             -std::numeric_limits<double>::infinity()}) {
      auto series = seeded_series(1);
      series.values[k][0] = bad;
      const auto message = error_of(imu_cdr(series, 0));
      expect_names_the_place(message);
      EXPECT_NE(message.find(k < 3 ? "angular_velocity" : "linear_acceleration"),
                std::string::npos)
          << message;
    }
  }
}

TEST(Ros2ImuCdr, TheStringPlaceIsQuoted) {
  const std::vector<unsigned char> empty;
  try {
    bags::decode_ros2_imu_cdr(empty.data(), empty.size(), "bag.mcap, topic /imu, message 3");
    FAIL() << "an empty payload decoded";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bag.mcap, topic /imu, message 3"), std::string::npos);
  }
}

}  // namespace
