// The MCAP reader of sensor_msgs/msg/Imu topics (bag_formats.hpp; docs/bags.md, "MCAP").
//
// The file is mapped once and walked from its first record to its Footer: Schema,
// Channel and Message records at the top level or inside Chunks (uncompressed by
// mcap_chunk.cpp), messages handed over in file order. The walk never goes back, so
// the data section's CRC is taken as it goes and the pages behind it leave the
// process (McapBytes): its memory is a window of the file, not the file
// (docs/bags.md, "MCAP", memory). Index and summary records are
// skipped, as the MCAP specification lets a sequential reader do; the summary's
// Statistics serve the topic list when present, never as a requirement.
#include <sys/mman.h>
#include <unistd.h>

#include <cstring>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "bag_formats.hpp"
#include "gyronoise/core/error.hpp"
#include "gyronoise/core/system_memory.hpp"
#include "gyronoise/core/text.hpp"
#include "input_text.hpp"
#include "mcap_chunk.hpp"
#include "mcap_records.hpp"

namespace gyronoise::io::bags {
namespace {

using mcap::ChannelRecord;
using mcap::FieldReader;
using mcap::Opcode;
using mcap::RecordSpot;
using mcap::SchemaRecord;

constexpr std::string_view kImuType = "sensor_msgs/msg/Imu";

bool is_op(std::uint8_t opcode, Opcode op) { return opcode == static_cast<std::uint8_t>(op); }

// Appended, not '"'" + shown(...)': GCC 12 warns falsely (-Wrestrict) on that operator+.
std::string quoted(std::string_view value) {
  std::string out(1, '\'');
  out += text::shown(value);
  out += '\'';
  return out;
}

/// The failure of one record, in the one form of a bag error (bag_error): the file, the
/// topic and message index where known, then where the record lies and the rule.
[[noreturn]] void fail_at(const std::string& path, const RecordSpot& spot, const std::string& rule,
                          const std::string* topic = nullptr,
                          std::optional<std::uint64_t> message = std::nullopt) {
  static const std::string kNoTopic;
  throw bag_error({.file = path, .topic = topic != nullptr ? *topic : kNoTopic, .message = message},
                  describe(spot) + ": " + rule);
}

[[noreturn]] void fail_file(const std::string& path, const std::string& rule) {
  throw InputError(rule, {.source = path});
}

/// A Schema as the reader needs it: whether it is ROS 2's Imu, and its name to quote.
struct SchemaInfo {
  SchemaRecord record;
  bool imu() const {
    return record.name == kImuType && (record.encoding == "ros2msg" || record.encoding == "ros2idl");
  }
};

struct ChannelInfo {
  ChannelRecord record;
  std::string schema_name;      ///< "" when the channel has no schema (schema_id 0)
  std::string schema_encoding;
  bool imu_schema = false;
  bool wanted = false;          ///< on the topic being read
  std::uint64_t messages = 0;
  bool imu() const { return imu_schema && record.message_encoding == "cdr"; }
};

/// The sensor_msgs/msg/Imu topics of a set of channels, in name order, their message
/// counts summed over the channels (one per publisher) of each topic.
std::vector<ImuTopic> imu_topics_of(const std::vector<ChannelInfo>& channels) {
  std::map<std::string, std::uint64_t> counts;
  for (const ChannelInfo& channel : channels)
    if (channel.imu()) counts[channel.record.topic] += channel.messages;
  std::vector<ImuTopic> topics;
  for (const auto& [name, count] : counts)
    topics.push_back({.name = name, .type = std::string(kImuType), .message_count = count});
  return topics;
}

std::string topic_list(const std::vector<ImuTopic>& topics) {
  if (topics.empty()) return "it has no sensor_msgs/msg/Imu topic";
  std::string out = "its sensor_msgs/msg/Imu topics: ";
  for (std::size_t i = 0; i < topics.size(); ++i) out += (i == 0 ? "" : ", ") + quoted(topics[i].name);
  return out;
}

/// The schemas and channels met so far, by id; the same id twice must be the same record.
class Registry {
 public:
  Registry() : channel_slot_(std::size_t{1} << 16, -1) {}

  void add_schema(const SchemaRecord& schema) {
    if (schema.id == 0) return;  // invalid by the specification: ignored
    const auto [it, added] = schemas_.try_emplace(schema.id, SchemaInfo{schema});
    if (!added && !(it->second.record == schema))
      throw mcap::RecordProblem{"schema id " + std::to_string(schema.id) +
                                " is defined twice, differently"};
  }

  /// The channel's slot; `added` false when it was known (and identical).
  ChannelInfo& add_channel(const ChannelRecord& record, bool& added) {
    int& slot = channel_slot_[record.id];
    added = slot < 0;
    if (!added) {
      ChannelInfo& known = channels_[static_cast<std::size_t>(slot)];
      if (!(known.record == record))
        throw mcap::RecordProblem{"channel id " + std::to_string(record.id) +
                                  " is defined twice, differently"};
      return known;
    }
    ChannelInfo info{.record = record};
    if (record.schema_id != 0) {
      const auto schema = schemas_.find(record.schema_id);
      if (schema == schemas_.end())
        throw mcap::RecordProblem{"the channel of topic " + quoted(record.topic) + " refers to schema " +
                                  std::to_string(record.schema_id) +
                                  ", which no earlier Schema record defines"};
      info.schema_name = schema->second.record.name;
      info.schema_encoding = schema->second.record.encoding;
      info.imu_schema = schema->second.imu();
    }
    slot = static_cast<int>(channels_.size());
    channels_.push_back(std::move(info));
    return channels_.back();
  }

  /// nullptr for an id no Channel record has defined.
  ChannelInfo* channel(std::uint16_t id) {
    const int slot = channel_slot_[id];
    return slot < 0 ? nullptr : &channels_[static_cast<std::size_t>(slot)];
  }
  const std::vector<ChannelInfo>& channels() const { return channels_; }

 private:
  std::unordered_map<std::uint16_t, SchemaInfo> schemas_;
  std::vector<int> channel_slot_;  // by channel id (uint16): one lookup per message
  std::vector<ChannelInfo> channels_;
};

/// The rule a channel on the topic being read breaks, or "" when it is a CDR Imu.
std::string imu_channel_problem(const ChannelInfo& channel) {
  if (channel.record.schema_id == 0)
    return "the topic's channel has no schema, so it is not " + std::string(kImuType);
  if (!channel.imu_schema)
    return "the topic's schema is " + quoted(channel.schema_name) + " (" +
           quoted(channel.schema_encoding) + "), not " + std::string(kImuType) +
           " (ros2msg or ros2idl)";
  if (channel.record.message_encoding != "cdr")
    return "the topic's message encoding is " + quoted(channel.record.message_encoding) +
           ", not cdr";
  return {};
}

/// The bytes of an MCAP file: a mapping of its own when it is a regular file, not
/// populated up front (the record reader's InputBuffer maps with MAP_POPULATE, which
/// would bring the whole file into this process at once); otherwise (a pipe, or a file
/// system without mmap) its bytes read into memory from the descriptor already open, as
/// InputBuffer does. release_before() gives the pages of a file mapping back once
/// walked; heap bytes are never released (MADV_DONTNEED would zero them).
class McapBytes {
 public:
  explicit McapBytes(const std::string& path) {
    long long size = -1;
    const detail::FileDescriptor file = detail::open_input(path, size);
    if (size == 0) return;
    if (size < 0) {
      use(detail::read_stream(file.get(), path, detail::StreamContent::binary));
      return;
    }
    const auto bytes = static_cast<std::size_t>(size);
    void* map = ::mmap(nullptr, bytes, PROT_READ, MAP_PRIVATE, file.get(), 0);
    if (map == MAP_FAILED) {
      detail::check_memory_for(bytes, "the MCAP file's bytes", path);
      detail::StreamBytes read;
      read.reserve(bytes, path);
      detail::read_exactly(file.get(), read.data(), bytes, path);
      read.set_size(bytes);
      use(std::move(read));
      return;
    }
    system::advise_sequential(map, bytes);
    map_ = map;
    data_ = static_cast<const unsigned char*>(map);
    size_ = bytes;
  }
  McapBytes(const McapBytes&) = delete;
  McapBytes& operator=(const McapBytes&) = delete;
  ~McapBytes() {
    if (map_ != nullptr) ::munmap(map_, size_);
  }
  const unsigned char* data() const { return data_; }
  std::size_t size() const { return size_; }

  /// The pages wholly before `offset` leave this process's memory (they stay in the page
  /// cache, and a later read of them would fault them back in from the file), in steps
  /// of kReleaseStep so that a file of small records costs few madvise calls.
  void release_before(std::size_t offset) {
    if (map_ == nullptr) return;
    static const auto page = static_cast<std::size_t>(::sysconf(_SC_PAGESIZE));
    const std::size_t end = offset / page * page;
    if (end < released_ + kReleaseStep) return;
    ::madvise(static_cast<unsigned char*>(map_) + released_, end - released_, MADV_DONTNEED);
    released_ = end;
  }

 private:
  void use(detail::StreamBytes&& read) {
    read_ = std::move(read);
    data_ = reinterpret_cast<const unsigned char*>(read_.data());
    size_ = read_.size();
  }

  static constexpr std::size_t kReleaseStep = std::size_t{4} << 20;  // 4 MiB: the window
  void* map_ = nullptr;
  detail::StreamBytes read_;  // the bytes when they are not mapped
  const unsigned char* data_ = nullptr;
  std::size_t size_ = 0;
  std::size_t released_ = 0;
};

/// Walks one MCAP file: with a topic and a visitor, reads that topic's messages;
/// without, counts the messages of every channel (for the topic list).
class McapWalker {
 public:
  McapWalker(const std::string& path, const std::string* topic, const ImuVisitor* visit)
      : path_(path), bytes_(path), data_(bytes_.data()), size_(bytes_.size()), inflater_(path),
        topic_(topic), visit_(visit) {}

  void walk() {
    check_magic();
    walk_top_level();
  }
  const Registry& registry() const { return registry_; }
  std::uint64_t topic_messages() const { return topic_messages_; }
  bool topic_seen() const { return topic_seen_; }

 private:
  void check_magic() const {
    const std::size_t magic = mcap::kMagic.size();
    if (size_ < magic || std::memcmp(data_, mcap::kMagic.data(), magic) != 0)
      fail_file(path_, "not an MCAP file: it does not begin with the MCAP magic (0x89 MCAP0 CR LF)");
    // The smallest file: magic, an empty Header, a Footer, magic.
    const std::size_t smallest = 2 * magic + 2 * mcap::kRecordPrefix + mcap::kFooterContent;
    if (size_ < smallest ||
        std::memcmp(data_ + size_ - magic, mcap::kMagic.data(), magic) != 0)
      fail_file(path_, "the MCAP file does not end with the MCAP magic: it is truncated (or still "
                       "being written), " + std::to_string(size_) + " bytes");
  }

  struct Raw {
    std::uint8_t opcode;
    const unsigned char* content;
    std::size_t length;
  };

  // The record at `pos` of `bytes`, its length checked against what is left; fills
  // the spot's opcode as soon as it is read, for the messages.
  Raw record_at(const unsigned char* bytes, std::size_t size, std::size_t pos, RecordSpot& spot,
                const char* container) const {
    const std::size_t left = size - pos;
    if (left < mcap::kRecordPrefix)
      fail_at(path_, spot, "the " + std::string(container) + " ends inside a record's opcode and length (" +
                               std::to_string(left) + " bytes left): truncated");
    FieldReader prefix(bytes + pos, mcap::kRecordPrefix);
    const std::uint8_t opcode = prefix.u8("opcode");
    spot.opcode = opcode;
    const std::uint64_t length = prefix.u64("record length");
    if (length > left - mcap::kRecordPrefix)
      fail_at(path_, spot, "the record's length, " + std::to_string(length) + " bytes, runs past the end of the " +
                               container + " (" + std::to_string(left - mcap::kRecordPrefix) +
                               " bytes left): truncated or corrupt");
    return {opcode, bytes + pos + mcap::kRecordPrefix, static_cast<std::size_t>(length)};
  }

  void walk_top_level() {
    std::size_t pos = mcap::kMagic.size();
    bool first = true;
    while (pos < size_) {
      RecordSpot spot{.offset = pos};
      const Raw raw = record_at(data_, size_, pos, spot, "file");
      if (first && !is_op(raw.opcode, Opcode::header))
        fail_at(path_, spot, "the first record of an MCAP file must be its Header");
      first = false;
      const std::size_t next = pos + mcap::kRecordPrefix + raw.length;
      if (is_op(raw.opcode, Opcode::footer)) {
        if (next != size_ - mcap::kMagic.size())
          fail_at(path_, spot, std::to_string(size_ - next) +
                                   " bytes follow the Footer record where only the 8 bytes of the end "
                                   "magic belong");
        return;
      }
      guarded(spot, [&] { top_level_record(raw, spot); });
      walked_to(next);
      pos = next;
    }
    fail_file(path_, "the MCAP file ends without its Footer record: truncated");
  }

  // Every byte before `offset` is read: the data section's CRC goes on over them (until
  // DataEnd; the summary is not covered) and their pages may leave the process.
  void walked_to(std::size_t offset) {
    if (!data_ended_) {
      data_crc_ = mcap::crc32_continued(data_crc_, data_ + crc_end_, offset - crc_end_);
      crc_end_ = offset;
    }
    bytes_.release_before(offset);
  }

  // Turns the format's own problems of one record into an InputError naming it.
  template <class Work>
  void guarded(const RecordSpot& spot, Work&& work) {
    try {
      work();
    } catch (const mcap::FieldOverrun& overrun) {
      fail_at(path_, spot, "field " + overrun.field + " needs " + std::to_string(overrun.needed) +
                               " bytes, and only " + std::to_string(overrun.left) +
                               " are left in the record: truncated or corrupt",
              on_topic_ ? topic_ : nullptr, on_topic_ ? std::optional(message_index_) : std::nullopt);
    } catch (const mcap::RecordProblem& problem) {
      fail_at(path_, spot, problem.rule, on_topic_ ? topic_ : nullptr,
              on_topic_ ? std::optional(message_index_) : std::nullopt);
    }
  }

  void top_level_record(const Raw& raw, const RecordSpot& spot) {
    if (data_ended_) return;  // the summary section: copies and indexes, not read here
    if (is_op(raw.opcode, Opcode::chunk)) {
      read_chunk(raw, spot);
    } else if (is_op(raw.opcode, Opcode::data_end)) {
      check_data_section(raw, spot);
      data_ended_ = true;
    } else {
      data_record(raw, spot);
    }
  }

  // Schema, Channel and Message are read; every other record (MessageIndex,
  // Attachment, Metadata, a Header repeated, an opcode this reader does not know) is
  // skipped, as the specification lets a reader do.
  void data_record(const Raw& raw, const RecordSpot& spot) {
    on_topic_ = false;
    FieldReader fields(raw.content, raw.length);
    if (is_op(raw.opcode, Opcode::message)) {
      read_message(mcap::parse_message(fields), spot);
    } else if (is_op(raw.opcode, Opcode::schema)) {
      registry_.add_schema(mcap::parse_schema(fields));
    } else if (is_op(raw.opcode, Opcode::channel)) {
      read_channel(mcap::parse_channel(fields), spot);
    }
  }

  void read_chunk(const Raw& raw, const RecordSpot& spot) {
    FieldReader fields(raw.content, raw.length);
    const mcap::ChunkRecord chunk = mcap::parse_chunk(fields);
    const mcap::ChunkInflater::Records records = inflater_.records(chunk);
    std::size_t pos = 0;
    while (pos < records.size) {
      RecordSpot inner{.offset = pos, .chunk_offset = spot.offset};
      const Raw record = record_at(records.data, records.size, pos, inner, "chunk's records");
      guarded(inner, [&] { data_record(record, inner); });
      pos += mcap::kRecordPrefix + record.length;
    }
  }

  // DataEnd's CRC-32 covers every byte before it, from the leading magic on (as the
  // MCAP libraries compute it); 0 means no CRC was written. walked_to() has taken it
  // over every record before this one, so it covers [0, spot.offset) already.
  void check_data_section(const Raw& raw, const RecordSpot& spot) const {
    FieldReader fields(raw.content, raw.length);
    const std::uint32_t stored = mcap::parse_data_end_crc(fields);
    if (stored == 0) return;
    const std::uint32_t crc = data_crc_;  // crc_end_ == spot.offset: the walk is at this record
    if (crc != stored)
      throw mcap::RecordProblem{"CRC mismatch in the data section: DataEnd says " + std::to_string(stored) +
                                ", its " + std::to_string(spot.offset) + " bytes give " +
                                std::to_string(crc) + " (the file is corrupt)"};
  }

  void read_channel(const ChannelRecord& record, const RecordSpot& spot) {
    bool added = false;
    ChannelInfo& channel = registry_.add_channel(record, added);
    if (!added || topic_ == nullptr || record.topic != *topic_) return;
    topic_seen_ = true;
    const std::string problem = imu_channel_problem(channel);
    if (!problem.empty()) fail_at(path_, spot, problem, topic_);
    channel.wanted = true;
  }

  void read_message(const mcap::MessageRecord& message, const RecordSpot& spot) {
    ChannelInfo* channel = registry_.channel(message.channel_id);
    if (channel == nullptr)
      throw mcap::RecordProblem{"a message on channel " + std::to_string(message.channel_id) +
                                ", which no earlier Channel record defines"};
    ++channel->messages;
    if (!channel->wanted) return;
    on_topic_ = true;
    message_index_ = topic_messages_++;
    if (message.log_time > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max()))
      throw mcap::RecordProblem{"log_time " + std::to_string(message.log_time) +
                                " ns is past the largest time gyronoise keeps (2^63 - 1 ns)"};
    ImuMessage imu;
    try {
      imu = decode_ros2_imu_cdr(message.data, message.size, path_);
    } catch (const InputError& error) {  // its rule, with the topic, index and record added
      fail_at(path_, spot, error.rule(), topic_, message_index_);
    }
    imu.index = message_index_;
    imu.receive_time_ns = static_cast<std::int64_t>(message.log_time);
    (*visit_)(imu);
    on_topic_ = false;
  }

  const std::string& path_;
  McapBytes bytes_;
  const unsigned char* data_ = nullptr;
  std::size_t size_ = 0;
  std::uint32_t data_crc_ = 0;  // the CRC-32 of the bytes [0, crc_end_)
  std::size_t crc_end_ = 0;
  mcap::ChunkInflater inflater_;
  Registry registry_;
  const std::string* topic_;
  const ImuVisitor* visit_;
  bool data_ended_ = false;
  bool topic_seen_ = false;
  bool on_topic_ = false;             // the record being read is a message of the topic
  std::uint64_t message_index_ = 0;   // its index
  std::uint64_t topic_messages_ = 0;
};

/// Bytes [offset, offset + count) of an open regular file.
std::vector<unsigned char> read_at(int fd, std::uint64_t offset, std::size_t count, const std::string& path) {
  detail::check_memory_for(count, "the MCAP summary section", path);
  std::vector<unsigned char> bytes(count);
  if (::lseek(fd, static_cast<off_t>(offset), SEEK_SET) < 0)
    fail_file(path, "cannot seek to byte " + std::to_string(offset));
  detail::read_exactly(fd, reinterpret_cast<char*>(bytes.data()), count, path);
  return bytes;
}

/// The records of the summary section (its Schema and Channel copies, its Statistics).
struct Summary {
  std::vector<SchemaRecord> schemas;
  std::vector<ChannelRecord> channels;
  std::optional<mcap::StatisticsRecord> statistics;
};

/// The summary's records from `bytes`, which hold the file from byte `base` on.
Summary parse_summary(const std::string& path, const std::vector<unsigned char>& bytes, std::uint64_t base,
                      std::size_t end) {
  Summary summary;
  std::size_t pos = 0;
  while (pos < end) {
    RecordSpot spot{.offset = base + pos};
    if (end - pos < mcap::kRecordPrefix) fail_at(path, spot, "the summary section ends inside a record");
    FieldReader head(bytes.data() + pos, mcap::kRecordPrefix);
    spot.opcode = head.u8("opcode");
    const std::uint64_t length = head.u64("length");
    if (length > end - pos - mcap::kRecordPrefix)
      fail_at(path, spot, "the record's length runs past the end of the summary section");
    FieldReader fields(bytes.data() + pos + mcap::kRecordPrefix, static_cast<std::size_t>(length));
    try {
      if (is_op(spot.opcode, Opcode::schema)) summary.schemas.push_back(mcap::parse_schema(fields));
      if (is_op(spot.opcode, Opcode::channel)) summary.channels.push_back(mcap::parse_channel(fields));
      if (is_op(spot.opcode, Opcode::statistics)) summary.statistics = mcap::parse_statistics(fields);
    } catch (const mcap::FieldOverrun& overrun) {
      fail_at(path, spot, "field " + overrun.field + " runs past the end of the record");
    }
    pos += mcap::kRecordPrefix + static_cast<std::size_t>(length);
  }
  return summary;
}

/// The topic list from the summary section: its Schema and Channel copies and the
/// Statistics' per-channel message counts, read with a few reads at the end of the file
/// rather than the file's mapping. nullopt when the path is no regular file, the file
/// has no summary or no such counts (the caller then walks the data). The summary's
/// CRC is checked.
std::optional<std::vector<ImuTopic>> summary_topics(const std::string& path) {
  long long file_size = -1;
  const detail::FileDescriptor file = detail::open_input(path, file_size);
  const std::size_t magic = mcap::kMagic.size();
  const std::size_t trailer = mcap::kRecordPrefix + mcap::kFooterContent + magic;
  if (file_size < static_cast<long long>(magic + trailer)) return std::nullopt;
  const auto size = static_cast<std::uint64_t>(file_size);
  const auto head = read_at(file.get(), 0, magic, path);
  const auto tail = read_at(file.get(), size - trailer, trailer, path);
  if (std::memcmp(head.data(), mcap::kMagic.data(), magic) != 0 ||
      std::memcmp(tail.data() + trailer - magic, mcap::kMagic.data(), magic) != 0)
    return std::nullopt;  // the walk names the problem
  FieldReader prefix(tail.data(), mcap::kRecordPrefix);
  if (!is_op(prefix.u8("opcode"), Opcode::footer) || prefix.u64("length") != mcap::kFooterContent)
    return std::nullopt;
  FieldReader footer_fields(tail.data() + mcap::kRecordPrefix, mcap::kFooterContent);
  const mcap::FooterRecord footer = mcap::parse_footer(footer_fields);
  const std::uint64_t footer_at = size - trailer;
  const std::uint64_t start = footer.summary_start;
  const std::uint64_t end = footer.summary_offset_start != 0 ? footer.summary_offset_start : footer_at;
  if (start == 0) return std::nullopt;
  const RecordSpot footer_spot{.opcode = static_cast<std::uint8_t>(Opcode::footer), .offset = footer_at};
  if (start < magic || start > end || end > footer_at)
    fail_at(path, footer_spot, "summary_start " + std::to_string(start) + " and summary_offset_start " +
                                   std::to_string(footer.summary_offset_start) +
                                   " do not lie inside the file before the Footer");
  // From the summary's start through the Footer's summary_offset_start: what its CRC covers.
  const auto covered = static_cast<std::size_t>(footer_at + mcap::kRecordPrefix + 16 - start);
  const auto bytes = read_at(file.get(), start, covered, path);
  const std::uint32_t crc = footer.summary_crc == 0 ? 0 : mcap::crc32(bytes.data(), bytes.size());
  if (crc != footer.summary_crc)
    fail_at(path, footer_spot, "CRC mismatch in the summary section: the Footer says " +
                                   std::to_string(footer.summary_crc) + ", its bytes give " +
                                   std::to_string(crc) + " (the file is corrupt)");
  const Summary summary = parse_summary(path, bytes, start, static_cast<std::size_t>(end - start));
  if (!summary.statistics || summary.statistics->channel_message_counts.empty()) return std::nullopt;
  // Schemas first, whatever the order of the groups: the summary is not read in time order.
  Registry registry;
  try {
    for (const SchemaRecord& schema : summary.schemas) registry.add_schema(schema);
    bool added = false;
    for (const ChannelRecord& channel : summary.channels) registry.add_channel(channel, added);
  } catch (const mcap::RecordProblem& problem) {
    fail_at(path, footer_spot, "the summary section: " + problem.rule);
  }
  std::vector<ChannelInfo> counted = registry.channels();
  for (ChannelInfo& channel : counted)
    for (const auto& [id, count] : summary.statistics->channel_message_counts)
      if (id == channel.record.id) channel.messages = count;
  return imu_topics_of(counted);
}

}  // namespace

std::vector<ImuTopic> mcap_imu_topics(const std::string& path) {
  if (auto topics = summary_topics(path)) return *topics;
  McapWalker walker(path, nullptr, nullptr);
  walker.walk();
  return imu_topics_of(walker.registry().channels());
}

void read_mcap_imu(const std::string& path, const std::string& topic, const ImuVisitor& visit) {
  McapWalker walker(path, &topic, &visit);
  walker.walk();
  if (!walker.topic_seen())
    throw bag_error({.file = path, .topic = topic},
                    "no channel of the file has this topic; " +
                        topic_list(imu_topics_of(walker.registry().channels())));
  if (walker.topic_messages() == 0)
    throw bag_error({.file = path, .topic = topic}, "the topic has no messages");
}

}  // namespace gyronoise::io::bags
