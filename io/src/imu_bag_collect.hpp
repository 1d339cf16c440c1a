#pragma once
// The format-independent half of read_imu_bag (imu_bag.cpp; internal): a bag's storage
// files, the choice of its Imu topic, and the collection of one topic's messages into
// ImuSamples (the axes asked for, the time asked for, the header-stamp fallback).
// The format readers are reached through StorageReader, so that the rules here can be
// tested on a fake storage as well as on the real readers of bag_formats.hpp.
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "gyronoise/io/imu_bag.hpp"

namespace gyronoise::io::bags {

/// The two operations of one storage format (bag_formats.hpp).
struct StorageReader {
  std::function<std::vector<ImuTopic>(const std::string& file)> topics;
  std::function<void(const std::string& file, const std::string& topic, const ImuVisitor& visit)> read;
};

/// The reader of a format: bags::ros1_imu_topics / read_ros1_imu, and so on.
StorageReader storage_reader(BagFormat format);

/// A bag as stored: its format and its storage files, in reading order (a file bag:
/// the file itself; a ROS 2 directory: the files its metadata.yaml lists, in that
/// order, else its one .db3 or .mcap file).
struct BagStorage {
  BagFormat format = BagFormat::ros1;
  std::vector<std::string> files;
};

/// The storage of `path`, or nullopt when it is no bag (detect_bag_format's rules).
/// Throws InputError when the path cannot be read or is a directory that is not a
/// usable ROS 2 bag (no storage file, several without a metadata.yaml, a listed file
/// missing or of another format than metadata.yaml names).
std::optional<BagStorage> bag_storage(const std::string& path);

/// The Imu topics of all files of a bag, merged by name (counts added), in name order.
std::vector<ImuTopic> merged_topics(const BagStorage& storage, const StorageReader& reader);

/// The topic read_imu_bag reads: options' topic when it is one of `topics`, else the
/// only one; InputError naming `source` otherwise (no Imu topic; an unknown name or one
/// of another type, listing the Imu topics; several and none asked, listing them; a
/// topic with no messages).
const ImuTopic& choose_topic(const std::vector<ImuTopic>& topics, const std::string& asked,
                             const std::string& source);

/// Reads the chosen topic of every file (message indices continue across the files of
/// a split bag) into ImuSamples, keeping options.axes and options.time.
ImuSamples collect_imu_samples(const std::string& source, const BagStorage& storage,
                               const StorageReader& reader, const BagReadOptions& options);

}  // namespace gyronoise::io::bags
