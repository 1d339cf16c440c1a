// IMU bags, the part common to the formats (io/imu_bag.hpp, docs/bags.md "Detection",
// "Topics"): detection by content, ROS 2 bag directories, the choice of the topic and
// the collection of its messages. The per-format readers are bag_formats.hpp's.
#include <sys/stat.h>

#include <algorithm>
#include <array>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "bag_formats.hpp"
#include "gyronoise/core/error.hpp"
#include "gyronoise/core/system_memory.hpp"
#include "gyronoise/core/text.hpp"
#include "gyronoise/io/imu_bag.hpp"
#include "imu_bag_collect.hpp"
#include "input_text.hpp"

namespace gyronoise::io {

std::string_view name(BagFormat format) {
  switch (format) {
    case BagFormat::ros1: return "ros1";
    case BagFormat::ros2_sqlite3: return "ros2-sqlite3";
    case BagFormat::mcap: return "mcap";
  }
  return "?";
}

std::string_view name(ImuAxis axis) {
  static constexpr std::array<std::string_view, kImuAxes> kNames{"gx", "gy", "gz", "ax", "ay", "az"};
  return kNames.at(static_cast<std::size_t>(axis));
}

namespace bags {
namespace {

namespace fs = std::filesystem;

// The first bytes of each format: ROS 1's version line, SQLite's 16-byte header string
// (the ROS 2 sqlite3 storage is a SQLite database), MCAP's 8-byte magic.
constexpr std::string_view kRos1Magic{"#ROSBAG V2.0\n"};
constexpr std::string_view kSqliteMagic{"SQLite format 3\0", 16};
constexpr std::string_view kMcapMagic{"\x89MCAP0\r\n", 8};

std::optional<BagFormat> content_format(std::ifstream& in) {
  std::array<char, 16> head{};
  in.read(head.data(), head.size());
  const std::string_view got(head.data(), static_cast<std::size_t>(in.gcount()));
  if (got.starts_with(kRos1Magic)) return BagFormat::ros1;
  if (got.starts_with(kSqliteMagic)) return BagFormat::ros2_sqlite3;
  if (got.starts_with(kMcapMagic)) return BagFormat::mcap;
  return std::nullopt;
}

/// The format of a regular file by its first bytes; nullopt for any other content.
std::optional<BagFormat> file_format(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(std::string("cannot be opened: ") + std::strerror(errno), {.source = path});
  return content_format(in);
}

BagFormat storage_identifier_format(const std::string& id, const std::string& metadata) {
  if (id == "sqlite3") return BagFormat::ros2_sqlite3;
  if (id == "mcap") return BagFormat::mcap;
  throw InputError("unknown storage; this reader knows sqlite3 and mcap",
                   {.source = metadata, .key = "storage_identifier", .value = id});
}

/// The storage files a directory's metadata.yaml lists (rosbag2_bagfile_information:
/// storage_identifier, relative_file_paths), each checked to exist and to be of the
/// format it names.
BagStorage storage_from_metadata(const fs::path& dir, const fs::path& metadata_path) {
  const std::string metadata = metadata_path.string();
  YAML::Node info;
  try {
    info = YAML::LoadFile(metadata)["rosbag2_bagfile_information"];
  } catch (const YAML::Exception& e) {
    throw InputError(std::string("is not readable YAML: ") + e.what(), {.source = metadata});
  }
  if (!info || !info["storage_identifier"])
    throw InputError("a ROS 2 bag's metadata needs rosbag2_bagfile_information.storage_identifier",
                     {.source = metadata});
  BagStorage storage;
  storage.format = storage_identifier_format(info["storage_identifier"].as<std::string>(""), metadata);
  const YAML::Node paths = info["relative_file_paths"];
  if (!paths || !paths.IsSequence() || paths.size() == 0)
    throw InputError("lists no storage file (relative_file_paths)", {.source = metadata});
  for (const auto& node : paths) {
    const fs::path file = dir / node.as<std::string>("");
    if (!fs::is_regular_file(file))
      throw InputError("a storage file it lists is missing",
                       {.source = metadata, .key = "relative_file_paths", .value = node.as<std::string>("")});
    const auto format = file_format(file.string());
    if (format != storage.format)
      throw InputError(std::string("is not of the storage metadata.yaml names (") + std::string(name(storage.format)) +
                           ")",
                       {.source = file.string()});
    storage.files.push_back(file.string());
  }
  return storage;
}

/// A directory without metadata.yaml: its one .db3 or .mcap file (by content).
BagStorage storage_from_listing(const fs::path& dir) {
  std::vector<fs::path> candidates;
  for (const auto& entry : fs::directory_iterator(dir)) {
    const auto ext = entry.path().extension().string();
    if (entry.is_regular_file() && (ext == ".db3" || ext == ".mcap")) candidates.push_back(entry.path());
  }
  std::sort(candidates.begin(), candidates.end());
  if (candidates.empty())
    throw InputError("is a directory but not a ROS 2 bag: it holds no metadata.yaml and no .db3 or .mcap file",
                     {.source = dir.string()});
  if (candidates.size() > 1)
    throw InputError("holds " + std::to_string(candidates.size()) +
                         " storage files and no metadata.yaml to order them; give one file, or the bag's "
                         "metadata.yaml",
                     {.source = dir.string()});
  const auto format = file_format(candidates.front().string());
  if (!format) throw InputError("is neither a SQLite database nor an MCAP file", {.source = candidates.front().string()});
  return BagStorage{*format, {candidates.front().string()}};
}

bool is_regular(const std::string& path) {
  struct stat st{};
  return ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

std::string topic_list(const std::vector<ImuTopic>& topics) {
  std::string out;
  for (const auto& t : topics) out += (out.empty() ? "" : ", ") + text::shown(t.name);
  return out;
}

/// The times kept while reading: the asked time of every message; when header stamps
/// are asked, the receive times too for as long as every header stamp seen is zero
/// (the fallback), dropped at the first non-zero stamp, so that the normal case holds
/// one time per message.
struct TimeCollector {
  BagTime asked;
  std::vector<std::int64_t> chosen;
  std::vector<std::int64_t> receive_backup;
  bool all_header_zero = true;

  void add(const ImuMessage& m) {
    if (asked == BagTime::receive) {
      chosen.push_back(m.receive_time_ns);
      return;
    }
    chosen.push_back(m.header_stamp_ns);
    if (!all_header_zero) return;
    if (m.header_stamp_ns != 0) {
      all_header_zero = false;
      std::vector<std::int64_t>().swap(receive_backup);
    } else {
      receive_backup.push_back(m.receive_time_ns);
    }
  }
  /// True when header stamps were asked and all were zero: the receive times are used.
  bool finish() {
    if (asked != BagTime::header || !all_header_zero || chosen.empty()) return false;
    chosen.swap(receive_backup);
    return true;
  }
};

}  // namespace

StorageReader storage_reader(BagFormat format) {
  switch (format) {
    case BagFormat::ros1: return {ros1_imu_topics, read_ros1_imu};
    case BagFormat::ros2_sqlite3: return {ros2_sqlite3_imu_topics, read_ros2_sqlite3_imu};
    case BagFormat::mcap: return {mcap_imu_topics, read_mcap_imu};
  }
  GYRONOISE_EXPECTS(false);
  return {};
}

std::optional<BagStorage> bag_storage(const std::string& path) {
  if (path == "-") return std::nullopt;
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (ec) return std::nullopt;  // missing or unreachable: the record reader reports it
  if (fs::is_directory(status)) {
    const fs::path metadata = fs::path(path) / "metadata.yaml";
    return fs::is_regular_file(metadata) ? storage_from_metadata(path, metadata) : storage_from_listing(path);
  }
  if (!is_regular(path)) return std::nullopt;  // a FIFO or device: read once, as a record
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;                 // unreadable: the record reader reports it
  const auto format = content_format(in);
  if (!format) return std::nullopt;
  return BagStorage{*format, {path}};
}

std::vector<ImuTopic> merged_topics(const BagStorage& storage, const StorageReader& reader) {
  std::map<std::string, ImuTopic> by_name;
  for (const auto& file : storage.files) {
    for (const auto& topic : reader.topics(file)) {
      auto [it, fresh] = by_name.try_emplace(topic.name, topic);
      if (!fresh) it->second.message_count += topic.message_count;
    }
  }
  std::vector<ImuTopic> topics;
  for (auto& [name, topic] : by_name) topics.push_back(std::move(topic));
  return topics;
}

const ImuTopic& choose_topic(const std::vector<ImuTopic>& topics, const std::string& asked,
                             const std::string& source) {
  if (topics.empty())
    throw InputError("holds no sensor_msgs/Imu topic", {.source = source, .key = "--topic", .value = asked});
  const ImuTopic* chosen = nullptr;
  if (asked.empty()) {
    if (topics.size() > 1)
      throw InputError("holds " + std::to_string(topics.size()) + " sensor_msgs/Imu topics: " + topic_list(topics) +
                           "; choose one with --topic",
                       {.source = source, .key = "--topic"});
    chosen = &topics.front();
  } else {
    const auto it = std::find_if(topics.begin(), topics.end(), [&](const ImuTopic& t) { return t.name == asked; });
    if (it == topics.end())
      throw InputError("is not a sensor_msgs/Imu topic of this bag (it is missing or of another type); its "
                       "Imu topics: " + topic_list(topics),
                       {.source = source, .key = "--topic", .value = asked});
    chosen = &*it;
  }
  if (chosen->message_count == 0) throw bag_error({source, chosen->name, 0}, "the topic has no messages");
  return *chosen;
}

ImuSamples collect_imu_samples(const std::string& source, const BagStorage& storage, const StorageReader& reader,
                               const BagReadOptions& options) {
  GYRONOISE_EXPECTS(!options.axes.empty());
  const std::vector<ImuTopic> topics = merged_topics(storage, reader);
  const ImuTopic& topic = choose_topic(topics, options.topic, source);

  // One time and the kept axes per message, 8 bytes each, checked before reserving.
  const std::uint64_t count = topic.message_count;
  const std::uint64_t per_message = 8 * (options.axes.size() + 1);
  if (count > UINT64_MAX / per_message)
    throw bag_error({source, topic.name}, "states an impossible message count");
  detail::check_memory_for(static_cast<std::size_t>(count * per_message),
                           "the " + std::to_string(count) + " messages' times and " +
                               std::to_string(options.axes.size()) + " axes",
                           source);

  ImuSamples samples;
  samples.source = source;
  samples.format = storage.format;
  samples.topic = topic.name;
  samples.axes = options.axes;
  samples.values.assign(options.axes.size(), {});
  for (auto& v : samples.values) {
    v.reserve(count);
    system::advise_huge_pages(v.data(), count * sizeof(double));
  }
  TimeCollector times{options.time, {}, {}, true};
  times.chosen.reserve(count);

  // A split bag's files are read in their order: the sample index of a message (what
  // the stamp rules name) counts on across them.
  for (const auto& file : storage.files) {
    reader.read(file, topic.name, [&](const ImuMessage& m) {
      times.add(m);
      for (std::size_t k = 0; k < options.axes.size(); ++k)
        samples.values[k].push_back(m.values[static_cast<std::size_t>(options.axes[k])]);
    });
  }
  if (times.chosen.empty()) throw bag_error({source, topic.name, 0}, "the topic has no messages");
  samples.fell_back_to_receive_time = times.finish();
  samples.time_ns = std::move(times.chosen);
  return samples;
}

}  // namespace bags

std::optional<BagFormat> detect_bag_format(const std::string& path) {
  const auto storage = bags::bag_storage(path);
  if (!storage) return std::nullopt;
  return storage->format;
}

namespace {
bags::BagStorage bag_or_refuse(const std::string& path) {
  auto storage = bags::bag_storage(path);
  if (storage) return *std::move(storage);
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw InputError("no such file or directory", {.source = path});
  throw InputError("is not a bag (ROS 1 .bag, ROS 2 .db3 or .mcap, or a ROS 2 bag directory)", {.source = path});
}
}  // namespace

std::vector<ImuTopic> imu_topics(const std::string& path) {
  const auto storage = bag_or_refuse(path);
  return bags::merged_topics(storage, bags::storage_reader(storage.format));
}

ImuSamples read_imu_bag(const std::string& path, const BagReadOptions& options) {
  const auto storage = bag_or_refuse(path);
  return bags::collect_imu_samples(path, storage, bags::storage_reader(storage.format), options);
}

}  // namespace gyronoise::io
