// Fuzz target: the ROS 1 bag reader (io/src/bag_ros1*.cpp; docs/bags.md "ROS 1 bags"),
// through a file as the common layer calls it. Bit 0 of the first input byte chooses the
// call: the topic list (bags::ros1_imu_topics) or the read of topic "/imu0"
// (bags::read_ros1_imu); the rest is the file's content. Seeds: small bags written by
// rosbag::Bag through tests/io/ros_bag_writers.hpp (make_ros1_seeds.cpp: uncompressed,
// bz2 and lz4 chunks, two topics, a connection without messages, chunks out of time
// order; corpus/fuzz_bag_ros1/).
#include <cmath>
#include <cstdint>
#include <string>

#include "bag_formats.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  gyronoise::fuzz::Input input;
  if (!gyronoise::fuzz::split_input(data, size, input)) return 0;
  const auto path = gyronoise::fuzz::scratch_dir().write("imu.bag", input.content).string();
  gyronoise::fuzz::read_or_refuse([&] {
    if ((input.options & 1u) != 0) {
      for (const auto& topic : gyronoise::io::bags::ros1_imu_topics(path))
        gyronoise::fuzz::require(topic.type == "sensor_msgs/Imu", "a listed topic is a sensor_msgs/Imu");
      return;
    }
    std::uint64_t expected_index = 0;
    std::int64_t last_receive = INT64_MIN;
    gyronoise::io::bags::read_ros1_imu(path, "/imu0", [&](const gyronoise::io::ImuMessage& m) {
      gyronoise::fuzz::require(m.index == expected_index++, "messages indexed 0, 1, ... in the View's order");
      gyronoise::fuzz::require(m.receive_time_ns >= last_receive, "messages in record-time order");
      last_receive = m.receive_time_ns;
      for (const double v : m.values) gyronoise::fuzz::require(std::isfinite(v), "values finite");
    });
    gyronoise::fuzz::require(expected_index > 0, "an accepted topic has messages");
  });
  return 0;
}
