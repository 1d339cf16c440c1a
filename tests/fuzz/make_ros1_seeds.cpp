// Writes the seed corpus of fuzz_bag_ros1 (corpus/fuzz_bag_ros1/): small ROS 1 bags by
// rosbag::Bag through tests/io/ros_bag_writers.hpp, each as two seeds, the option byte 0
// (read /imu0) and 1 (the topic list) before the bag's bytes. Not part of any build: run
//   g++ -std=c++20 -O1 -Itests -isystem /usr/include/pluginlib -isystem /usr/include/class_loader \
//       -isystem /usr/include/rcutils -isystem /usr/include/rcpputils -isystem /usr/include/ament_index_cpp \
//       tests/fuzz/make_ros1_seeds.cpp -o /tmp/make_ros1_seeds -lrosbag_storage -lroslz4 \
//       -lroscpp_serialization -lrostime -lcpp_common -lconsole_bridge -lfastcdr -lsqlite3 -lzstd \
//       -lboost_filesystem
//   /tmp/make_ros1_seeds tests/fuzz/corpus/fuzz_bag_ros1
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "io/ros_bag_writers.hpp"

namespace {

namespace fs = std::filesystem;
using gyronoise::test::ImuSeries;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void write_seeds(const fs::path& dir, const std::string& name, const std::string& bag) {
  for (const char option : {'\0', '\1'}) {
    std::ofstream out(dir / ("seed_" + name + (option ? "_topics" : "_read")), std::ios::binary);
    out.put(option);
    out << bag;
  }
}

std::string bag_bytes(const ImuSeries& series, const gyronoise::test::Ros1BagOptions& options) {
  const fs::path file = fs::temp_directory_path() / "make_ros1_seeds.bag";
  gyronoise::test::write_ros1_bag(file.string(), series, options);
  std::string bytes = slurp(file);
  fs::remove(file);
  return bytes;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_ros1_seeds DIR\n");
    return 2;
  }
  const fs::path dir = argv[1];
  fs::create_directories(dir);
  namespace compression = rosbag::compression;
  const ImuSeries series = gyronoise::test::seeded_series(8);
  // Chunks of about two messages: several chunks, with their index data, in a small file.
  write_seeds(dir, "plain", bag_bytes(series, {.chunk_threshold = 600}));
  write_seeds(dir, "bz2", bag_bytes(series, {.compression = compression::BZ2, .chunk_threshold = 600}));
  write_seeds(dir, "lz4", bag_bytes(series, {.compression = compression::LZ4, .chunk_threshold = 600}));
  const ImuSeries other = gyronoise::test::seeded_series(3, 100.0, 5);
  write_seeds(dir, "two_topics", bag_bytes(series, {.chunk_threshold = 600, .also = [&](rosbag::Bag& b) {
    for (std::size_t i = 0; i < other.size(); ++i)
      b.write("/imu1", ros::Time().fromNSec(static_cast<std::uint64_t>(other.receive_ns[i])),
              gyronoise::test::imu_ros1(other, i));
  }}));
  write_seeds(dir, "empty_connection",
              gyronoise::test::with_empty_ros1_imu_connection(bag_bytes(series, {.chunk_threshold = 600}), "/imu_idle"));
  ImuSeries late = series;  // the first two messages recorded last: chunks out of time order
  late.receive_ns[0] += 10'000'000'000LL;
  late.receive_ns[1] += 10'000'000'000LL;
  write_seeds(dir, "out_of_order", bag_bytes(late, {.chunk_threshold = 600}));
  return 0;
}
