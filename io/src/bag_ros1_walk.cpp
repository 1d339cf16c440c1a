// A ROS 1 bag read within bounds: its summary and the one walk over its records
// (bag_ros1_walk.hpp; docs/bags.md, "ROS 1 bags"). The layout rosbag writes (and reads):
// the version line; the bag header (op 3: index_pos, conn_count, chunk_count); chunks
// (op 5), each followed by one index data record (op 4) per connection in it, listing
// (time, offset) of its messages; at index_pos, a connection record (op 7) per
// connection, then a chunk info (op 6) per chunk with its time range and counts.
#include "bag_ros1_walk.hpp"

#include <algorithm>
#include <cstring>
#include <string>

namespace gyronoise::io::bags::ros1 {

namespace {

Record bag_header(const MappedFile& file) {
  const std::uint8_t* bytes = file.data();
  if (file.size() < kMagic.size() || std::memcmp(bytes, kMagic.data(), kMagic.size()) != 0)
    throw Broken{"does not start with \"#ROSBAG V2.0\""};
  try {
    const Record r = record_at(bytes, file.size(), kMagic.size());
    if (op_of(bytes, r) != kOpBagHeader) throw Broken{"it is not the bag header"};
    return r;
  } catch (const Broken& b) {
    throw Broken{"the record at byte " + std::to_string(kMagic.size()) + ": " + b.rule};
  }
}

Connection connection_of(const std::uint8_t* bytes, const Record& r) {
  if (op_of(bytes, r) != kOpConnection) throw Broken{"it is not a connection record"};
  Connection c;
  c.id = field_u32(bytes, r, "conn", "a connection record");
  c.topic = std::string(field(bytes, r, "topic"));
  // The data: the connection header, a field list of its own (type, md5sum, ...).
  check_fields(bytes + r.data_begin, r.data_size, "connection header");
  c.type = std::string(field_in(bytes + r.data_begin, r.data_size, "type"));
  c.md5 = std::string(field_in(bytes + r.data_begin, r.data_size, "md5sum"));
  return c;
}

ChunkInfo chunk_info_of(const std::uint8_t* bytes, const Record& r) {
  if (op_of(bytes, r) != kOpChunkInfo) throw Broken{"it is not a chunk info record"};
  if (field_u32(bytes, r, "ver", "a chunk info") != 1) throw Broken{"a chunk info of another version than 1"};
  ChunkInfo info;
  info.position = field_u64(bytes, r, "chunk_pos", "a chunk info");
  info.start_ns = field_time_ns(bytes, r, "start_time", "a chunk info");
  info.end_ns = field_time_ns(bytes, r, "end_time", "a chunk info");
  const std::uint32_t count = field_u32(bytes, r, "count", "a chunk info");
  if (r.data_size != std::size_t{count} * 8) throw Broken{"a chunk info's size does not match its count"};
  info.counts.resize(count);
  for (std::uint32_t i = 0; i < count; ++i) {
    const std::uint8_t* p = bytes + r.data_begin + 8 * std::size_t{i};
    info.counts[i] = {u32(p), u32(p + 4)};
  }
  return info;
}

bool by_connection(const ChunkInfo::Count& a, const ChunkInfo::Count& b) {
  return a.connection < b.connection || (a.connection == b.connection && a.messages < b.messages);
}

/// The walk's state between records: the chunk read last and the index data after it.
class Walker {
 public:
  Walker(MappedFile& file, const Summary& summary, const std::function<void(const Chunk&)>& on_chunk)
      : file_(file), summary_(summary), on_chunk_(on_chunk) {}

  void run() {
    const std::uint8_t* bytes = file_.data();
    for (std::size_t at = kMagic.size(); at < file_.size();) {
      const auto at_this_record = [&](auto&& step) {
        try {
          return step();
        } catch (const Broken& b) {
          throw Broken{"the record at byte " + std::to_string(at) + ": " + b.rule};
        }
      };
      const Record r = at_this_record([&] { return record_at(bytes, file_.size(), at); });
      const std::uint8_t op = at_this_record([&] { return op_of(bytes, r); });
      if (op != kOpIndexData) finish_chunk();  // a broken rule there names the chunk
      at_this_record([&] {
        record_positions_.push_back(at);
        if (op == kOpChunk) start_chunk(r, at);
        if (op == kOpIndexData) index_data(r);
        if (op == kOpChunkInfo) chunk_info(r);
      });
      at = r.end;
    }
    finish_chunk();
    if (chunks_seen_ != summary_.chunks.size())
      throw Broken{"the bag has " + std::to_string(chunks_seen_) + " chunks, its chunk infos " +
                   std::to_string(summary_.chunks.size())};
    if (!std::binary_search(record_positions_.begin(), record_positions_.end(), summary_.index_pos))
      throw Broken{"the bag header's index_pos " + std::to_string(summary_.index_pos) + " is no record"};
  }

 private:
  void start_chunk(const Record& r, std::size_t at) {
    if (chunks_seen_ >= summary_.chunks.size() || summary_.chunks[chunks_seen_].position != at)
      throw Broken{"a chunk that is not chunk info " + std::to_string(chunks_seen_) + "'s"};
    file_.release_before(at);  // the chunk's own bytes stay: an uncompressed chunk is read in place
    records_ = chunk_records(file_.data(), r, buffer_);
    starts_.clear();
    try {
      for (std::size_t inner = 0; inner < records_.size;) {
        const Record m = record_at(records_.data, records_.size, inner);
        op_of(records_.data, m);
        starts_.push_back(static_cast<std::uint32_t>(inner));
        inner = m.end;
      }
    } catch (const Broken& b) {
      throw Broken{"inside the chunk: " + b.rule};
    }
    index_.clear();
    index_counts_.clear();
    position_ = at;
    in_chunk_ = true;
  }

  /// Index data (version 1): count entries of (uint32 sec, uint32 nsec, uint32 offset),
  /// each offset the start of a record of the chunk before.
  void index_data(const Record& r) {
    const std::uint8_t* bytes = file_.data();
    if (!in_chunk_) throw Broken{"index data without a chunk before them"};
    if (field_u32(bytes, r, "ver", "index data") != 1) throw Broken{"index data of another version than 1"};
    const std::uint32_t connection = field_u32(bytes, r, "conn", "index data");
    const std::uint32_t count = field_u32(bytes, r, "count", "index data");
    if (r.data_size != std::size_t{count} * 12) throw Broken{"index data's size does not match its count"};
    for (std::uint32_t i = 0; i < count; ++i) {
      const std::uint8_t* entry = bytes + r.data_begin + 12 * std::size_t{i};
      const std::uint32_t offset = u32(entry + 8);
      if (!std::binary_search(starts_.begin(), starts_.end(), offset))
        throw Broken{"an index entry's offset " + std::to_string(offset) + " is not a record of its chunk"};
      index_.push_back({connection, time_ns(entry), offset});
    }
    index_counts_.push_back({connection, count});
  }

  void chunk_info(const Record& r) {
    const std::uint64_t chunk = field_u64(file_.data(), r, "chunk_pos", "a chunk info");
    if (!std::binary_search(chunk_positions_.begin(), chunk_positions_.end(), chunk))
      throw Broken{"a chunk info points at " + std::to_string(chunk) + ", no chunk"};
  }

  /// Hands the chunk over once its index data are complete, after checking them
  /// against its chunk info's counts (what the topic list reports).
  void finish_chunk() {
    if (!in_chunk_) return;
    in_chunk_ = false;
    try {
      auto expected = summary_.chunks[chunks_seen_].counts;
      std::sort(expected.begin(), expected.end(), by_connection);
      std::sort(index_counts_.begin(), index_counts_.end(), by_connection);
      const bool same = std::equal(expected.begin(), expected.end(), index_counts_.begin(), index_counts_.end(),
                                   [](const ChunkInfo::Count& a, const ChunkInfo::Count& b) {
                                     return a.connection == b.connection && a.messages == b.messages;
                                   });
      if (!same) throw Broken{"its index data do not list the messages its chunk info counts"};
      on_chunk_(Chunk{chunks_seen_, position_, records_, index_});
    } catch (const Broken& b) {
      throw Broken{"the chunk at byte " + std::to_string(position_) + ": " + b.rule};
    }
    chunk_positions_.push_back(position_);
    ++chunks_seen_;
  }

  MappedFile& file_;
  const Summary& summary_;
  const std::function<void(const Chunk&)>& on_chunk_;
  std::vector<std::uint64_t> record_positions_, chunk_positions_;
  std::vector<char> buffer_;
  ChunkBytes records_;
  std::vector<std::uint32_t> starts_;
  std::vector<IndexEntry> index_;
  std::vector<ChunkInfo::Count> index_counts_;
  std::uint64_t position_ = 0;
  std::size_t chunks_seen_ = 0;
  bool in_chunk_ = false;
};

}  // namespace

Summary read_summary(const MappedFile& file) {
  const std::uint8_t* bytes = file.data();
  const Record header = bag_header(file);
  Summary summary;
  std::uint32_t connections = 0, chunks = 0;
  try {
    summary.index_pos = field_u64(bytes, header, "index_pos", "the bag header");
    connections = field_u32(bytes, header, "conn_count", "the bag header");
    chunks = field_u32(bytes, header, "chunk_count", "the bag header");
  } catch (const Broken& b) {
    throw Broken{"the record at byte " + std::to_string(kMagic.size()) + ": " + b.rule};
  }
  if (summary.index_pos == 0)
    throw Broken{"it has no index (a recording cut off before its end; `rosbag reindex` writes one)"};
  if (summary.index_pos < header.end || summary.index_pos >= file.size())
    throw Broken{"the bag header's index_pos " + std::to_string(summary.index_pos) +
                 " is not inside the file (truncated?)"};
  // Each record is at least 8 bytes: counts the file cannot hold are refused unallocated.
  const std::size_t index_bytes = file.size() - summary.index_pos;
  if (connections > index_bytes / 8 || chunks > index_bytes / 8)
    throw Broken{"the bag header counts more connections and chunks than the index can hold"};
  std::size_t at = summary.index_pos;
  try {
    for (std::uint32_t i = 0; i < connections; ++i) {
      const Record r = record_at(bytes, file.size(), at);
      summary.connections.push_back(connection_of(bytes, r));
      at = r.end;
    }
    for (std::uint32_t i = 0; i < chunks; ++i) {
      const Record r = record_at(bytes, file.size(), at);
      summary.chunks.push_back(chunk_info_of(bytes, r));
      at = r.end;
    }
  } catch (const Broken& b) {
    throw Broken{"the record at byte " + std::to_string(at) + " (the index): " + b.rule};
  }
  // A message takes at least a 12-byte index entry: counts beyond that are corrupt (and
  // every count summed from them stays far from overflowing).
  std::uint64_t messages = 0;
  for (const ChunkInfo& chunk : summary.chunks)
    for (const ChunkInfo::Count& c : chunk.counts) {
      messages += c.messages;
      if (messages > file.size() / 12)
        throw Broken{"the chunk infos count more messages than the file can hold"};
    }
  return summary;
}

ChunkBytes message_at(const Chunk& chunk, std::uint32_t offset) {
  // The offset is a record start (checked by the walk) and the chunk's records tile it.
  std::size_t at = offset;
  while (at < chunk.records.size) {
    const Record r = record_at(chunk.records.data, chunk.records.size, at);
    const std::uint8_t op = op_of(chunk.records.data, r);
    if (op == kOpMessageData) return {chunk.records.data + r.data_begin, r.data_size};
    if (op != kOpConnection) break;
    at = r.end;
  }
  throw Broken{"the index entry at offset " + std::to_string(offset) + " is no message"};
}

void walk(MappedFile& file, const Summary& summary, const std::function<void(const Chunk&)>& on_chunk) {
  Walker(file, summary, on_chunk).run();
}

}  // namespace gyronoise::io::bags::ros1
