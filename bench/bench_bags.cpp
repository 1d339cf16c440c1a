// IMU bags read and analysed: a 3 h static record at 200 Hz (2.16 million
// sensor_msgs/Imu messages) as a ROS 1 .bag (rosbag::Bag, uncompressed), a ROS 2 sqlite3
// bag directory (rosbag2's schema, CDR through Fast-CDR) and a ROS 2 MCAP file (zstd
// chunks of 2000 messages), each written once into a temporary directory by the tests'
// writers (tests/io/ros_bag_writers.hpp, mcap_writer.hpp), and removed at exit.
//
//   BM_BagAllAxes/{ros1,ros2-sqlite3,mcap}  what `gyronoise allan BAG --axis all` does
//       (docs/bags.md): io::read_imu_bag (six axes), io::analyse_stamps, per axis the
//       phase and analysis::allan(oadev, octave grid, automatic noise id, 68.3 %), and
//       io::format_allan_bag (JSON). Requirement (issue 13): at most 3 s each.
//   BM_Ros1ThroughRosbagStorage  the ROS 1 bag read through rosbag_storage's View
//       instead (each message instantiated), then the same analysis: the reference the
//       ROS 1 reader's own walk replaced (time, and memory: rosbag's in-memory index).
//   BM_ReferenceF64AllAxes  the same six axes' samples from six raw float64 files
//       (io::read_record f64, the project's fastest record path) through the same
//       analysis: the price of the bag formats over the samples alone.
// After the runs the program prints each figure beside the reference and the peak
// memory of one bag run (VmHWM after resetting it through /proc/self/clear_refs, minus
// the resident set before) against the six axes' samples plus their times
// (2.16e6 * 7 * 8 bytes = 121 MB).
// Run: build/release/bench/bench_bags [--benchmark_filter=...]
#include <benchmark/benchmark.h>
#include <malloc.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "bench_support.hpp"
#include "gyronoise/analysis/allan.hpp"
#include "gyronoise/analysis/phase.hpp"
#include "gyronoise/core/text.hpp"
#include "gyronoise/io/allan_output.hpp"
#include "gyronoise/io/bag_stamps.hpp"
#include "gyronoise/io/imu_bag.hpp"
#include "gyronoise/io/record_reader.hpp"
#include "io/mcap_writer.hpp"
#include "io/ros_bag_writers.hpp"

#include <rosbag/view.h>

namespace {

namespace fs = std::filesystem;
using namespace gyronoise;

constexpr std::size_t kMessages = 2'160'000;  // 3 h at 200 Hz
constexpr double kRateHz = 200.0;

class BagFiles {
 public:
  BagFiles() {
    dir_ = fs::temp_directory_path() / ("gyronoise_bench_bags." + std::to_string(::getpid()));
    fs::create_directories(dir_);
    const test::ImuSeries series = test::seeded_series(kMessages, kRateHz);
    test::write_ros1_bag(ros1(), series);
    test::write_ros2_sqlite3_bag(ros2(), series);
    write_mcap(series);
    for (std::size_t k = 0; k < io::kImuAxes; ++k)
      std::ofstream(f64(k), std::ios::binary)
          .write(reinterpret_cast<const char*>(series.values[k].data()),
                 static_cast<std::streamsize>(kMessages * sizeof(double)));
  }
  ~BagFiles() {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  std::string ros1() const { return (dir_ / "static.bag").string(); }
  std::string ros2() const { return (dir_ / "static_ros2").string(); }
  std::string mcap() const { return (dir_ / "static.mcap").string(); }
  std::string f64(std::size_t k) const { return (dir_ / ("axis" + std::to_string(k) + ".f64")).string(); }
  std::string bag(int which) const { return which == 0 ? ros1() : which == 1 ? ros2() : mcap(); }

 private:
  void write_mcap(const test::ImuSeries& series) const {
    namespace mw = test::mcap;
    mw::Writer writer({.chunked = true, .compression = mw::Compression::zstd, .messages_per_chunk = 2000});
    const auto channel = writer.add_channel(writer.add_schema("sensor_msgs/msg/Imu"), "/imu0");
    for (std::size_t i = 0; i < series.size(); ++i) {
      mw::ImuSample s;
      s.log_time_ns = static_cast<std::uint64_t>(series.receive_ns[i]);
      s.stamp_sec = static_cast<std::int32_t>(series.stamp_ns[i] / 1'000'000'000);
      s.stamp_nanosec = static_cast<std::uint32_t>(series.stamp_ns[i] % 1'000'000'000);
      for (std::size_t k = 0; k < 6; ++k) s.values[k] = series.values[k][i];
      writer.add_imu(channel, s);
    }
    mw::write_file(mcap(), writer.finish());
  }
  fs::path dir_;
};

const BagFiles& files() {
  static const BagFiles f;
  return f;
}

io::AllanReport axis_report(const TimeSeries& s, const std::string& source) {
  const std::vector<double> x = analysis::record_phase(s, source);
  analysis::AllanOptions options;  // octave, 0.683, automatic noise id
  options.validate();
  io::AllanReport report;
  report.source = source;
  report.data_column = s.name;
  report.input_unit = std::string(s.unit.symbol);
  report.samples = static_cast<long>(s.values.size());
  report.sample_interval_s = s.sample_interval_s;
  report.curves.push_back({analysis::allan(analysis::Estimator::oadev, x, s.sample_interval_s, s.rate_unit(), options),
                           std::string(s.unit.symbol)});
  return report;
}

// The pipeline of cli/record_options.cpp (load_axes) and cli/cmd_allan.cpp for
// `gyronoise allan BAG --axis all --output json`.
std::string analyse_samples(io::ImuSamples samples, const std::string& path) {
  io::BagAllanReport bag;
  bag.source = path;
  bag.format = std::string(io::name(samples.format));
  bag.topic = samples.topic;
  bag.stamps = io::analyse_stamps(samples.time_ns, path, samples.topic);
  std::vector<std::int64_t>().swap(samples.time_ns);
  for (std::size_t k = 0; k < samples.axes.size(); ++k) {
    TimeSeries s;
    s.values = std::move(samples.values[k]);
    s.values.erase(s.values.begin(), s.values.begin() + static_cast<std::ptrdiff_t>(bag.stamps.first));
    s.values.resize(bag.stamps.count);
    s.sample_interval_s = bag.stamps.sample_interval_s;
    s.unit = io::is_gyro(samples.axes[k]) ? units::find_unit("rad/s", units::Dimension::rate)
                                          : units::find_unit("m/s^2", units::Dimension::acceleration);
    s.name = std::string(io::name(samples.axes[k]));
    bag.axes.push_back({s.name, axis_report(s, path)});
  }
  return io::format_allan_bag(bag, io::AllanOutputFormat::json);
}

std::string bag_pipeline(const std::string& path) { return analyse_samples(io::read_imu_bag(path, {}), path); }

// The ROS 1 reference: the same bag read through rosbag_storage's View (what read ROS 1
// bags before the reader's own walk; each message instantiated as sensor_msgs/Imu), the
// header stamps and six axes into the same vectors, then the same analysis.
std::string rosbag_storage_pipeline(const std::string& path) {
  rosbag::Bag reader(path, rosbag::bagmode::Read);
  rosbag::View view(reader, rosbag::TopicQuery("/imu0"));
  io::ImuSamples samples;
  samples.source = path;
  samples.topic = "/imu0";
  samples.axes = {io::ImuAxis::gx, io::ImuAxis::gy, io::ImuAxis::gz, io::ImuAxis::ax, io::ImuAxis::ay, io::ImuAxis::az};
  samples.values.assign(io::kImuAxes, {});
  for (auto& v : samples.values) v.reserve(view.size());
  samples.time_ns.reserve(view.size());
  for (const rosbag::MessageInstance& m : view) {
    const auto imu = m.instantiate<test::Ros1Imu>();
    samples.time_ns.push_back(static_cast<std::int64_t>(imu->header.stamp.toNSec()));
    const std::array<double, 6> v{imu->angular_velocity.x,    imu->angular_velocity.y,    imu->angular_velocity.z,
                                  imu->linear_acceleration.x, imu->linear_acceleration.y, imu->linear_acceleration.z};
    for (std::size_t k = 0; k < 6; ++k) samples.values[k].push_back(v[k]);
  }
  return analyse_samples(std::move(samples), path);
}

std::string f64_pipeline() {
  io::RecordReadOptions read;
  read.format = io::RecordFormat::f64;
  read.sample_rate_hz = kRateHz;
  std::string out;
  for (std::size_t k = 0; k < io::kImuAxes; ++k) {
    io::Record record = io::read_record(files().f64(k), read);
    if (k >= 3) record.series.unit = units::find_unit("m/s^2", units::Dimension::acceleration);
    out += io::format_allan_json(axis_report(record.series, record.info.source));
  }
  return out;
}

const char* kFormatNames[] = {"ros1", "ros2-sqlite3", "mcap"};

void BM_BagAllAxes(benchmark::State& state) {
  const std::string path = files().bag(static_cast<int>(state.range(0)));
  state.SetLabel(kFormatNames[state.range(0)]);
  for (auto _ : state) benchmark::DoNotOptimize(bag_pipeline(path).size());
  state.counters["messages"] = static_cast<double>(kMessages);
}

void BM_Ros1ThroughRosbagStorage(benchmark::State& state) {
  const std::string path = files().ros1();
  for (auto _ : state) benchmark::DoNotOptimize(rosbag_storage_pipeline(path).size());
}

void BM_ReferenceF64AllAxes(benchmark::State& state) {
  files();
  for (auto _ : state) benchmark::DoNotOptimize(f64_pipeline().size());
}

BENCHMARK(BM_BagAllAxes)->ArgName("format")->DenseRange(0, 2)->Unit(benchmark::kMillisecond)->Iterations(1)->UseRealTime();
BENCHMARK(BM_Ros1ThroughRosbagStorage)->Unit(benchmark::kMillisecond)->Iterations(1)->UseRealTime();
BENCHMARK(BM_ReferenceF64AllAxes)->Unit(benchmark::kMillisecond)->Iterations(1)->UseRealTime();

// ---- peak memory of one bag run

long status_kib(const char* key) {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line))
    if (line.starts_with(key)) return std::stol(line.substr(std::string(key).size()));
  return -1;
}

/// VmHWM - VmRSS before, over one pipeline run; -1 where the peak cannot be reset.
double peak_rss_delta_mb(const std::string& path, std::string (*pipeline)(const std::string&) = bag_pipeline) {
  malloc_trim(0);
  const long before = status_kib("VmRSS:");
  if (!std::ofstream("/proc/self/clear_refs").write("5", 1)) return -1;  // resets VmHWM
  benchmark::DoNotOptimize(pipeline(path).size());
  return static_cast<double>(status_kib("VmHWM:") - before) / 1024.0;
}

}  // namespace

int main(int argc, char** argv) {
  // A fixed mmap threshold (glibc raises it after a large free, keeping the next large
  // vectors in the heap): each run's sample vectors are then fresh mappings, returned at
  // their end, so that the peak RSS delta of a run measures that run.
  mallopt(M_MMAP_THRESHOLD, 1 << 20);
  return bench::run_benchmarks(argc, argv, 0, [] { files(); }, [](const bench::SummaryReporter& r) {
    const double reference = r.get("BM_ReferenceF64AllAxes/iterations:1/real_time");
    const double samples_mb = static_cast<double>(kMessages) * 7 * 8 / 1e6;
    std::printf("\nIMU bags, 3 h at 200 Hz (%zu messages), all six axes, OADEV octave:\n", kMessages);
    std::printf("  reference: six f64 files   %s s\n", text::fixed(reference, 3).c_str());
    for (int f = 0; f < 3; ++f) {
      const double t = r.get("BM_BagAllAxes/format:" + std::to_string(f) + "/iterations:1/real_time");
      std::printf("  %-13s %s s (target <= 3 s; %s x the reference), peak RSS delta %s MB (six axes + times: %s MB)\n",
                  kFormatNames[f], text::fixed(t, 3).c_str(), text::fixed(t / reference, 2).c_str(),
                  text::fixed(peak_rss_delta_mb(files().bag(f)), 1).c_str(), text::fixed(samples_mb, 1).c_str());
    }
    const double rosbag = r.get("BM_Ros1ThroughRosbagStorage/iterations:1/real_time");
    std::printf("  ROS 1 through rosbag_storage's View (the reference of the ROS 1 reader): %s s, peak RSS delta %s MB\n",
                text::fixed(rosbag, 3).c_str(),
                text::fixed(peak_rss_delta_mb(files().ros1(), rosbag_storage_pipeline), 1).c_str());
  });
}
