#pragma once
// The MCAP record layout (docs/bags.md, "MCAP"; the format's public specification):
// the magic, the opcodes, where a record lies (for messages), and a bounded
// little-endian reader of a record's fields with the parsers of the records the IMU
// reader uses. Internal to bag_mcap.cpp.
//
// Every length in an MCAP file is a uint64 (records) or uint32 (strings, arrays,
// maps) read from the file: FieldReader compares each against the bytes left in its
// record before it is added to anything or used, so no read leaves the record.
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace gyronoise::io::mcap {

/// The 8 bytes an MCAP file begins and ends with: 0x89 "MCAP" '0' (major version) CR LF.
inline constexpr std::array<unsigned char, 8> kMagic{0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};
/// <uint8 opcode><uint64 content length> before every record's content.
inline constexpr std::size_t kRecordPrefix = 9;
/// A Footer's content: summary_start, summary_offset_start (uint64), summary_crc (uint32).
/// The specification never extends it, so it sits at a fixed place before the end magic.
inline constexpr std::size_t kFooterContent = 20;

enum class Opcode : std::uint8_t {
  header = 0x01,
  footer = 0x02,
  schema = 0x03,
  channel = 0x04,
  message = 0x05,
  chunk = 0x06,
  message_index = 0x07,
  chunk_index = 0x08,
  attachment = 0x09,
  attachment_index = 0x0A,
  statistics = 0x0B,
  metadata = 0x0C,
  metadata_index = 0x0D,
  summary_offset = 0x0E,
  data_end = 0x0F,
};

/// The CRC-32 MCAP specifies (zlib's polynomial and conventions), through libdeflate's
/// carry-less-multiply implementation: about 3x zlib's crc32 here, and an uncompressed
/// 3 h bag has 800 MB to check twice (chunks, data section; docs/performance.md).
std::uint32_t crc32(const unsigned char* data, std::size_t size);
/// The CRC-32 of bytes that continue those whose CRC-32 is `crc` (CRC-32 is incremental:
/// crc32_continued(crc32(a), b) == crc32(a followed by b)), for the data section's CRC
/// taken as the walk goes rather than over the whole file at its end.
std::uint32_t crc32_continued(std::uint32_t crc, const unsigned char* data, std::size_t size);

/// "Chunk", "Message", ...; "opcode 0x93" for one the specification does not define.
std::string record_name(std::uint8_t opcode);

/// Where a record lies, for messages: the byte of its opcode in the file, or in the
/// uncompressed records of the Chunk record at `chunk_offset` in the file.
struct RecordSpot {
  std::uint8_t opcode = 0;
  std::uint64_t offset = 0;
  std::optional<std::uint64_t> chunk_offset;
};
/// "Message record at byte 40 of the records of the Chunk at byte 1234",
/// "Chunk record at byte 1234".
std::string describe(const RecordSpot& spot);

/// Thrown by FieldReader when a field would run past its record; the reader of the
/// file turns it into an InputError naming the file and the record (bag_mcap.cpp).
struct FieldOverrun {
  std::string field;
  std::uint64_t needed = 0;
  std::uint64_t left = 0;
};

/// Thrown where a record breaks a rule of the format (a chunk that does not decompress,
/// a CRC mismatch); turned into an InputError naming the file and the record, like
/// FieldOverrun, by the reader of the file.
struct RecordProblem {
  std::string rule;
};

/// Reads the fields of one record's content, little-endian, never past its end.
/// Inline: a message's fields are read this way two million times per bag.
class FieldReader {
 public:
  FieldReader(const unsigned char* data, std::size_t size) : data_(data), size_(size) {}
  std::uint8_t u8(const char* field) { return take(1, field)[0]; }
  std::uint16_t u16(const char* field) { return static_cast<std::uint16_t>(little(take(2, field), 2)); }
  std::uint32_t u32(const char* field) { return static_cast<std::uint32_t>(little(take(4, field), 4)); }
  std::uint64_t u64(const char* field) { return little(take(8, field), 8); }
  /// A String: uint32 byte length, then the bytes.
  std::string_view string(const char* field) {
    const auto [bytes, size] = bytes32(field);
    return {reinterpret_cast<const char*>(bytes), size};
  }
  /// uint32 (strings, arrays, maps) or uint64 (Chunk records) length-prefixed bytes.
  std::pair<const unsigned char*, std::size_t> bytes32(const char* field) {
    const std::uint32_t size = u32(field);
    return {take(size, field), size};
  }
  std::pair<const unsigned char*, std::size_t> bytes64(const char* field) {
    const std::uint64_t size = u64(field);
    const unsigned char* bytes = take(size, field);  // checked: size <= left() <= SIZE_MAX
    return {bytes, static_cast<std::size_t>(size)};
  }
  /// The bytes not read yet (a Message's data), consumed.
  std::pair<const unsigned char*, std::size_t> rest() {
    const std::size_t count = left();
    return {take(count, "data"), count};
  }
  std::size_t left() const { return size_ - pos_; }

 private:
  // The one bounds check: `count` comes from the file and is compared before any sum.
  const unsigned char* take(std::uint64_t count, const char* field) {
    if (count > left()) throw FieldOverrun{field, count, left()};
    const unsigned char* at = data_ + pos_;
    pos_ += static_cast<std::size_t>(count);
    return at;
  }
  static std::uint64_t little(const unsigned char* bytes, int count) {
    std::uint64_t value = 0;
    for (int i = count - 1; i >= 0; --i) value = (value << 8) | bytes[i];
    return value;
  }
  const unsigned char* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
};

struct SchemaRecord {
  std::uint16_t id = 0;
  std::string name;
  std::string encoding;
  bool operator==(const SchemaRecord&) const = default;
};
struct ChannelRecord {
  std::uint16_t id = 0;
  std::uint16_t schema_id = 0;
  std::string topic;
  std::string message_encoding;
  bool operator==(const ChannelRecord&) const = default;
};
struct MessageRecord {
  std::uint16_t channel_id = 0;
  std::uint64_t log_time = 0;
  const unsigned char* data = nullptr;
  std::size_t size = 0;
};
struct ChunkRecord {
  std::uint64_t uncompressed_size = 0;
  std::uint32_t uncompressed_crc = 0;  ///< 0: not available
  std::string compression;             ///< "", "zstd", "lz4" (others refused by the reader)
  const unsigned char* records = nullptr;
  std::size_t records_size = 0;        ///< the compressed size
};
struct FooterRecord {
  std::uint64_t summary_start = 0;
  std::uint64_t summary_offset_start = 0;
  std::uint32_t summary_crc = 0;
};
/// Only the field the topic list uses (the message count of each channel).
struct StatisticsRecord {
  std::vector<std::pair<std::uint16_t, std::uint64_t>> channel_message_counts;
};

// Each parser reads the fields the specification defines and ignores any bytes after
// them (records may gain fields at their end). Schema data is not kept: the reader
// decodes sensor_msgs/msg/Imu by its known layout.
SchemaRecord parse_schema(FieldReader& fields);
ChannelRecord parse_channel(FieldReader& fields);
MessageRecord parse_message(FieldReader& fields);
ChunkRecord parse_chunk(FieldReader& fields);
FooterRecord parse_footer(FieldReader& fields);
std::uint32_t parse_data_end_crc(FieldReader& fields);
StatisticsRecord parse_statistics(FieldReader& fields);

}  // namespace gyronoise::io::mcap
