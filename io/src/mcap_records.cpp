// The MCAP records the IMU reader parses (mcap_records.hpp; docs/bags.md, "MCAP").
#include "mcap_records.hpp"

#include <libdeflate.h>

#include <cstdio>

namespace gyronoise::io::mcap {

std::uint32_t crc32(const unsigned char* data, std::size_t size) {
  return libdeflate_crc32(0, data, size);
}

std::uint32_t crc32_continued(std::uint32_t crc, const unsigned char* data, std::size_t size) {
  return libdeflate_crc32(crc, data, size);
}

std::string record_name(std::uint8_t opcode) {
  static constexpr std::array<const char*, 16> kNames{
      nullptr,      "Header",      "Footer",          "Schema",     "Channel",        "Message",
      "Chunk",      "MessageIndex", "ChunkIndex",     "Attachment", "AttachmentIndex", "Statistics",
      "Metadata",   "MetadataIndex", "SummaryOffset", "DataEnd"};
  if (opcode < kNames.size() && kNames[opcode] != nullptr) return kNames[opcode];
  char hex[8];
  std::snprintf(hex, sizeof hex, "0x%02X", static_cast<unsigned>(opcode));
  return std::string("opcode ") + hex;
}

std::string describe(const RecordSpot& spot) {
  std::string out = record_name(spot.opcode) + " record at byte " + std::to_string(spot.offset);
  if (spot.chunk_offset)
    out += " of the records of the Chunk at byte " + std::to_string(*spot.chunk_offset);
  return out;
}

SchemaRecord parse_schema(FieldReader& fields) {
  SchemaRecord schema;
  schema.id = fields.u16("id");
  schema.name = fields.string("name");
  schema.encoding = fields.string("encoding");
  fields.bytes32("data");
  return schema;
}

ChannelRecord parse_channel(FieldReader& fields) {
  ChannelRecord channel;
  channel.id = fields.u16("id");
  channel.schema_id = fields.u16("schema_id");
  channel.topic = fields.string("topic");
  channel.message_encoding = fields.string("message_encoding");
  fields.bytes32("metadata");
  return channel;
}

MessageRecord parse_message(FieldReader& fields) {
  MessageRecord message;
  message.channel_id = fields.u16("channel_id");
  fields.u32("sequence");
  message.log_time = fields.u64("log_time");
  fields.u64("publish_time");
  const auto [data, size] = fields.rest();
  message.data = data;
  message.size = size;
  return message;
}

ChunkRecord parse_chunk(FieldReader& fields) {
  ChunkRecord chunk;
  fields.u64("message_start_time");
  fields.u64("message_end_time");
  chunk.uncompressed_size = fields.u64("uncompressed_size");
  chunk.uncompressed_crc = fields.u32("uncompressed_crc");
  chunk.compression = fields.string("compression");
  const auto [records, size] = fields.bytes64("records");
  chunk.records = records;
  chunk.records_size = size;
  return chunk;
}

FooterRecord parse_footer(FieldReader& fields) {
  FooterRecord footer;
  footer.summary_start = fields.u64("summary_start");
  footer.summary_offset_start = fields.u64("summary_offset_start");
  footer.summary_crc = fields.u32("summary_crc");
  return footer;
}

std::uint32_t parse_data_end_crc(FieldReader& fields) { return fields.u32("data_section_crc"); }

StatisticsRecord parse_statistics(FieldReader& fields) {
  StatisticsRecord statistics;
  fields.u64("message_count");
  fields.u16("schema_count");
  fields.u32("channel_count");
  fields.u32("attachment_count");
  fields.u32("metadata_count");
  fields.u32("chunk_count");
  fields.u64("message_start_time");
  fields.u64("message_end_time");
  const auto [map, map_size] = fields.bytes32("channel_message_counts");
  FieldReader entries(map, map_size);
  while (entries.left() > 0) {
    const std::uint16_t channel = entries.u16("channel_message_counts key");
    statistics.channel_message_counts.emplace_back(channel, entries.u64("channel_message_counts value"));
  }
  return statistics;
}

}  // namespace gyronoise::io::mcap
