// The MCAP reader alone (docs/bags.md "MCAP", docs/performance.md "MCAP reader"): a 3 h
// static bag at 200 Hz, 2.16 million sensor_msgs/msg/Imu messages, written once per
// compression (chunks of 2000 messages, CRCs, a summary) by the tests' writer, then
// listed and read into the six axes and the stamps, as the common layer keeps them.
// Reference in the same process: the uncompressed file walked with no check at all
// (record lengths trusted, the six doubles copied from their fixed CDR offsets): the
// floor of any reader of that file; the difference is what the checks, the CRCs and
// Fast-CDR cost.
#include <benchmark/benchmark.h>
#include <fcntl.h>
#include <sys/mman.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <map>
#include <span>
#include <string>
#include <vector>

#include "bag_formats.hpp"
#include "io/mcap_writer.hpp"

namespace {

namespace mw = gyronoise::test::mcap;
constexpr std::size_t kMessages = 3 * 3600 * 200;

std::filesystem::path scratch() {
  std::error_code error;
  return std::filesystem::is_directory("/dev/shm", error) ? std::filesystem::path("/dev/shm")
                                                          : std::filesystem::temp_directory_path();
}

/// The bag of one compression, written on first use and removed at exit.
const std::string& bag(mw::Compression compression) {
  struct Files {
    std::map<int, std::string> paths;
    ~Files() {
      for (const auto& [c, p] : paths) std::filesystem::remove(p);
    }
  };
  static Files files;
  auto& path = files.paths[static_cast<int>(compression)];
  if (!path.empty()) return path;
  path = (scratch() / ("gyronoise_bench_mcap_" + std::to_string(::getpid()) + "_" +
                       std::to_string(static_cast<int>(compression)) + ".mcap"))
             .string();
  mw::Writer writer({.chunked = true, .compression = compression, .messages_per_chunk = 2000,
                     .crcs = true, .message_index = true, .summary = true});
  const auto channel = writer.add_channel(writer.add_schema("sensor_msgs/msg/Imu"), "/imu0");
  mw::ImuSample s;
  for (std::size_t i = 0; i < kMessages; ++i) {
    s.log_time_ns = 1'700'000'000'000'000'000ULL + i * 5'000'000ULL;
    s.stamp_sec = static_cast<std::int32_t>(1'700'000'000 + i / 200);
    s.stamp_nanosec = static_cast<std::uint32_t>((i % 200) * 5'000'000);
    // Static-IMU-like values: a small offset and deterministic fine-grained noise.
    for (std::size_t k = 0; k < 6; ++k)
      s.values[k] = 1e-3 * static_cast<double>(k) +
                    1e-6 * static_cast<double>((i * 2654435761ULL >> (3 * k)) % 4096);
    writer.add_imu(channel, s);
  }
  mw::write_file(path, writer.finish());
  return path;
}

struct Axes {
  std::vector<double> time;
  std::vector<std::vector<double>> values = std::vector<std::vector<double>>(6);
  void reserve(std::size_t n) {
    time.reserve(n);
    for (auto& v : values) v.reserve(n);
  }
};

void BM_McapRead(benchmark::State& state, mw::Compression compression) {
  const std::string& path = bag(compression);
  for (auto _ : state) {
    Axes axes;
    const auto topics = gyronoise::io::bags::mcap_imu_topics(path);
    axes.reserve(topics.at(0).message_count);
    gyronoise::io::bags::read_mcap_imu(path, "/imu0", [&](const gyronoise::io::ImuMessage& m) {
      axes.time.push_back(static_cast<double>(m.header_stamp_ns) * 1e-9);
      for (std::size_t k = 0; k < 6; ++k) axes.values[k].push_back(m.values[k]);
    });
    benchmark::DoNotOptimize(axes.values[5].data());
    if (axes.time.size() != kMessages) state.SkipWithError("wrong message count");
  }
  state.counters["messages"] = static_cast<double>(kMessages);
  state.counters["file_MB"] = static_cast<double>(std::filesystem::file_size(path)) / 1e6;
}
BENCHMARK_CAPTURE(BM_McapRead, none, mw::Compression::none)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_McapRead, zstd, mw::Compression::zstd)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_McapRead, lz4, mw::Compression::lz4)->Unit(benchmark::kMillisecond)->UseRealTime();

// The unchecked floor: the whole file mapped, records walked trusting every
// length, the Imu values copied from their offsets in this writer's CDR (frame_id
// "imu_link": header 12 + 9 bytes, padded to 24; then orientation 32 and its
// covariance 72 bytes before angular_velocity, 24 + 72 more before linear_acceleration).
void BM_Reference_UncheckedWalk(benchmark::State& state) {
  const std::string& path = bag(mw::Compression::none);
  for (auto _ : state) {
    // Mapped as the reader maps it (MAP_POPULATE): the same cost of getting the bytes.
    const std::size_t size = std::filesystem::file_size(path);
    const int fd = ::open(path.c_str(), O_RDONLY);
    void* map = ::mmap(nullptr, size, PROT_READ, MAP_PRIVATE | MAP_POPULATE, fd, 0);
    ::close(fd);
    if (map == MAP_FAILED) {
      state.SkipWithError("mmap failed");
      return;
    }
    const std::span<const unsigned char> file(static_cast<const unsigned char*>(map), size);
    Axes axes;
    axes.reserve(kMessages);
    const auto u64 = [&](std::size_t at) {
      std::uint64_t v = 0;
      std::memcpy(&v, file.data() + at, 8);
      return v;
    };
    const auto walk = [&](std::size_t pos, std::size_t end, auto&& self) -> void {
      while (pos + 9 <= end) {
        const unsigned char op = file[pos];
        const std::size_t length = u64(pos + 1);
        const std::size_t body = pos + 9;
        if (op == 0x06) {  // Chunk: 28 bytes of fields, the compression string, the records
          const std::size_t name = u64(body + 28) & 0xffffffffU;
          self(body + 32 + name + 8, body + 32 + name + 8 + u64(body + 32 + name), self);
        } else if (op == 0x05) {  // Message: 22 bytes, then 4 of encapsulation
          const unsigned char* cdr = file.data() + body + 22 + 4;
          std::int32_t sec = 0;
          std::uint32_t nsec = 0;
          std::memcpy(&sec, cdr, 4);
          std::memcpy(&nsec, cdr + 4, 4);
          axes.time.push_back(static_cast<double>(std::int64_t{sec} * 1'000'000'000 + nsec) * 1e-9);
          double v[6];
          std::memcpy(v, cdr + 24 + 104, 24);
          std::memcpy(v + 3, cdr + 24 + 104 + 96, 24);
          for (std::size_t k = 0; k < 6; ++k) axes.values[k].push_back(v[k]);
        } else if (op == 0x0F) {
          return;  // DataEnd
        }
        pos = body + length;
      }
    };
    walk(8, file.size(), walk);
    ::munmap(map, size);
    benchmark::DoNotOptimize(axes.values[5].data());
    if (axes.time.size() != kMessages) state.SkipWithError("wrong message count");
  }
}
BENCHMARK(BM_Reference_UncheckedWalk)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
