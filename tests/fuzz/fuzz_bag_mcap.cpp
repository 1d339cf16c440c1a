// Fuzz target: the MCAP reader (io/src/bag_mcap.cpp; docs/bags.md "MCAP"), through a file
// as the common layer calls it. Bit 0 of the first input byte chooses the call: the
// topic list (bags::mcap_imu_topics) or the read of topic "/imu" (bags::read_mcap_imu);
// the rest is the file's content. Seeds: small files of tests/io/mcap_writer.hpp, every
// layout and compression (corpus/fuzz_bag_mcap/).
#include <cmath>
#include <cstdint>
#include <string>

#include "bag_formats.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  gyronoise::fuzz::Input input;
  if (!gyronoise::fuzz::split_input(data, size, input)) return 0;
  const auto path = gyronoise::fuzz::scratch_dir().write("bag.mcap", input.content).string();
  gyronoise::fuzz::read_or_refuse([&] {
    if ((input.options & 1u) != 0) {
      for (const auto& topic : gyronoise::io::bags::mcap_imu_topics(path))
        gyronoise::fuzz::require(topic.type == "sensor_msgs/msg/Imu" && !topic.name.empty(),
                                 "a listed topic is a sensor_msgs/msg/Imu");
      return;
    }
    std::uint64_t expected_index = 0;
    gyronoise::io::bags::read_mcap_imu(path, "/imu", [&](const gyronoise::io::ImuMessage& m) {
      gyronoise::fuzz::require(m.index == expected_index++, "messages indexed 0, 1, ... in file order");
      gyronoise::fuzz::require(m.receive_time_ns >= 0, "receive time at or after the epoch");
      for (const double v : m.values) gyronoise::fuzz::require(std::isfinite(v), "values finite");
    });
    gyronoise::fuzz::require(expected_index > 0, "an accepted topic has messages");
  });
  return 0;
}
