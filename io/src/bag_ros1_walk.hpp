#pragma once
// A ROS 1 bag (format 2.0) read within bounds (docs/bags.md, "ROS 1 bags"; internal to
// the io library): its summary (the bag header, and at index_pos the connection and
// chunk info records rosbag writes there), and one walk over every record of the file
// that checks the structure and hands over each chunk's records, decompressed, with the
// index entries that follow it, one chunk's buffer at a time.
//
// Errors: Broken (bag_ros1_records.hpp) naming the rule and the byte offset of the
// record; the caller turns it into the bag error of its place.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "bag_ros1_records.hpp"

namespace gyronoise::io::bags::ros1 {

/// A connection record of the index section: a topic's publisher and its type.
struct Connection {
  std::uint32_t id = 0;
  std::string topic;
  std::string type;  ///< the connection header's "type", e.g. sensor_msgs/Imu
  std::string md5;   ///< the connection header's "md5sum"
};

/// A chunk info record: where the chunk is, the range of its messages' record times
/// (ns) and the number of messages of each connection in it.
struct ChunkInfo {
  std::uint64_t position = 0;
  std::int64_t start_ns = 0, end_ns = 0;
  struct Count {
    std::uint32_t connection = 0;
    std::uint32_t messages = 0;
  };
  std::vector<Count> counts;
};

/// What rosbag reads when it opens a bag: the bag header's index_pos, conn_count and
/// chunk_count, then that many connection and chunk info records at index_pos.
struct Summary {
  std::uint64_t index_pos = 0;
  std::vector<Connection> connections;
  std::vector<ChunkInfo> chunks;
};

/// The summary of `file`, every record of it read within bounds. Broken when the file
/// does not start with the version line and a bag header, when index_pos is 0 (the bag
/// was never closed: no index) or past the end (truncated), or when the records there
/// are not the connections and chunk infos the header counts.
Summary read_summary(const MappedFile& file);

/// One entry of an index data record: a message of `connection` at record time
/// `time_ns`, the record at `offset` in its chunk's records.
struct IndexEntry {
  std::uint32_t connection = 0;
  std::int64_t time_ns = 0;
  std::uint32_t offset = 0;
};

/// One chunk as the walk hands it over: its number (0-based, file order), its position,
/// its records (valid until the callback returns) and the entries of the index data
/// records after it, in file order (one record per connection, as rosbag writes them).
struct Chunk {
  std::size_t number = 0;
  std::uint64_t position = 0;
  ChunkBytes records;
  const std::vector<IndexEntry>& index;
};

/// The message record an index entry points at in `chunk` (connection records before
/// it skipped, as rosbag does): its data, the serialised message. Broken when it is no
/// message data record.
ChunkBytes message_at(const Chunk& chunk, std::uint32_t offset);

/// Walks every record of `file` once, from the version line to the end: each record
/// within the file, each chunk decompressing to its stated size with records tiling it,
/// each index entry's offset a record of the chunk before it, each chunk listed by the
/// k-th chunk info of `summary` (file order) with the same message count per connection
/// as its index data, each chunk info at a chunk, index_pos at a record. `on_chunk` is
/// called for each chunk once its index data are read (a Broken it throws is named by
/// the chunk's byte offset). The pages behind the walk are released as it goes.
void walk(MappedFile& file, const Summary& summary, const std::function<void(const Chunk&)>& on_chunk);

}  // namespace gyronoise::io::bags::ros1
