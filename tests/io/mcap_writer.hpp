#pragma once
// A small MCAP writer for the tests (docs/bags.md, "MCAP"), written from the format's
// specification: Header, Schema, Channel and Message records at the top level or in
// Chunks (no compression, zstd, or the LZ4 frame format) with their CRC-32s, the
// MessageIndex records after each chunk, DataEnd with the data section's CRC, an
// optional summary (Schema and Channel copies, Statistics with per-channel counts)
// and the Footer. Plus the CDR payload of a ROS 2 sensor_msgs/msg/Imu, written by
// hand as Fast-CDR writes it for ROS 2 (see imu_cdr).
//
// The libraries (zstd, lz4, zlib) reach the test through gyronoise_io's link.
#include <lz4frame.h>
#include <zlib.h>
#include <zstd.h>

#include <array>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <map>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace gyronoise::test::mcap {

using Bytes = std::vector<unsigned char>;

/// One Imu message as the tests write it.
struct ImuSample {
  std::uint64_t log_time_ns = 0;
  std::int32_t stamp_sec = 0;
  std::uint32_t stamp_nanosec = 0;
  std::array<double, 6> values{};  ///< gx gy gz (rad/s), ax ay az (m/s^2)
};

inline void put_le(Bytes& out, std::uint64_t value, int bytes) {
  for (int i = 0; i < bytes; ++i) out.push_back(static_cast<unsigned char>(value >> (8 * i)));
}
inline void put_u16(Bytes& out, std::uint16_t v) { put_le(out, v, 2); }
inline void put_u32(Bytes& out, std::uint32_t v) { put_le(out, v, 4); }
inline void put_u64(Bytes& out, std::uint64_t v) { put_le(out, v, 8); }
inline void put_string(Bytes& out, std::string_view s) {
  put_u32(out, static_cast<std::uint32_t>(s.size()));
  out.insert(out.end(), s.begin(), s.end());
}
inline void put_double(Bytes& out, double v) {
  std::uint64_t bits = 0;
  std::memcpy(&bits, &v, sizeof bits);
  put_u64(out, bits);
}

/// The CDR (XCDR1, little-endian: encapsulation 00 01 00 00) of sensor_msgs/msg/Imu, as
/// Fast-CDR serialises it for ROS 2: each primitive aligned to its own size counted
/// from the first byte after the 4-byte encapsulation header; a string is a uint32
/// length that counts its terminating NUL, then the bytes and the NUL. The layout:
/// header {stamp {int32 sec, uint32 nanosec}, string frame_id}, orientation (4 float64,
/// aligned to 8), orientation_covariance (9), angular_velocity (3), its covariance (9),
/// linear_acceleration (3), its covariance (9).
inline Bytes imu_cdr(const ImuSample& sample, std::string_view frame_id = "imu_link") {
  Bytes out{0x00, 0x01, 0x00, 0x00};
  const auto align = [&out](std::size_t to) {
    while ((out.size() - 4) % to != 0) out.push_back(0);
  };
  put_u32(out, static_cast<std::uint32_t>(sample.stamp_sec));
  put_u32(out, sample.stamp_nanosec);
  put_u32(out, static_cast<std::uint32_t>(frame_id.size() + 1));
  out.insert(out.end(), frame_id.begin(), frame_id.end());
  out.push_back(0);
  align(8);
  const double orientation[4] = {0.0, 0.0, 0.0, 1.0};
  for (double v : orientation) put_double(out, v);
  for (int i = 0; i < 9; ++i) put_double(out, i % 4 == 0 ? -1.0 : 0.0);
  for (int i = 0; i < 3; ++i) put_double(out, sample.values[i]);
  for (int i = 0; i < 9; ++i) put_double(out, i % 4 == 0 ? 1e-6 : 0.0);
  for (int i = 3; i < 6; ++i) put_double(out, sample.values[i]);
  for (int i = 0; i < 9; ++i) put_double(out, i % 4 == 0 ? 1e-4 : 0.0);
  return out;
}

enum class Compression { none, zstd, lz4 };

struct WriterOptions {
  bool chunked = true;
  Compression compression = Compression::none;
  std::size_t messages_per_chunk = 100;
  bool crcs = true;            ///< chunk, data section and summary CRCs (else 0: not given)
  bool message_index = true;   ///< MessageIndex records after each chunk
  bool summary = false;        ///< Schema/Channel copies and Statistics after DataEnd
};

/// The ROS 2 message definition text the schema record carries (ros2msg).
inline constexpr std::string_view kImuDefinition =
    "std_msgs/Header header\ngeometry_msgs/Quaternion orientation\nfloat64[9] orientation_covariance\n"
    "geometry_msgs/Vector3 angular_velocity\nfloat64[9] angular_velocity_covariance\n"
    "geometry_msgs/Vector3 linear_acceleration\nfloat64[9] linear_acceleration_covariance\n";

/// Writes an MCAP file in memory; schemas and channels go where the next message goes
/// (the open chunk when chunked), as ROS 2's writer does.
class Writer {
 public:
  explicit Writer(WriterOptions options) : options_(options) {
    out_.insert(out_.end(), kMagic.begin(), kMagic.end());
    Bytes header;
    put_string(header, "ros2");
    put_string(header, "gyronoise tests");
    record(out_, 0x01, header);
  }

  std::uint16_t add_schema(std::string_view name, std::string_view encoding = "ros2msg",
                           std::string_view data = kImuDefinition) {
    const auto id = static_cast<std::uint16_t>(schemas_.size() + 1);
    Bytes body;
    put_u16(body, id);
    put_string(body, name);
    put_string(body, encoding);
    put_string(body, data);
    schemas_.push_back(body);
    record(target(), 0x03, body);
    return id;
  }

  std::uint16_t add_channel(std::uint16_t schema_id, std::string_view topic,
                            std::string_view message_encoding = "cdr") {
    const auto id = static_cast<std::uint16_t>(channels_.size() + 1);
    Bytes body;
    put_u16(body, id);
    put_u16(body, schema_id);
    put_string(body, topic);
    put_string(body, message_encoding);
    Bytes metadata;
    put_string(metadata, "offered_qos_profiles");
    put_string(metadata, "");
    put_u32(body, static_cast<std::uint32_t>(metadata.size()));
    body.insert(body.end(), metadata.begin(), metadata.end());
    channels_.push_back(body);
    record(target(), 0x04, body);
    return id;
  }

  void add_message(std::uint16_t channel, std::uint64_t log_time, const Bytes& data) {
    if (options_.chunked && chunk_messages_ == options_.messages_per_chunk) flush_chunk();
    Bytes body;
    put_u16(body, channel);
    put_u32(body, sequence_++);
    put_u64(body, log_time);
    put_u64(body, log_time);
    body.insert(body.end(), data.begin(), data.end());
    if (options_.chunked) {
      index_[channel].emplace_back(log_time, chunk_.size());
      if (chunk_messages_ == 0) chunk_start_ = log_time;
      chunk_end_ = log_time;
      ++chunk_messages_;
    }
    ++counts_[channel];
    ++message_count_;
    record(target(), 0x05, body);
  }

  void add_imu(std::uint16_t channel, const ImuSample& sample) {
    add_message(channel, sample.log_time_ns, imu_cdr(sample));
  }

  /// An Attachment and a Metadata record at the top level (the reader skips both).
  void add_attachment_and_metadata() {
    flush_chunk();
    Bytes attachment;
    put_u64(attachment, 1);
    put_u64(attachment, 0);
    put_string(attachment, "calibration.yaml");
    put_string(attachment, "text/plain");
    put_u64(attachment, 3);
    attachment.insert(attachment.end(), {'a', ':', '1'});
    put_u32(attachment, options_.crcs ? crc(attachment) : 0);
    record(out_, 0x09, attachment);
    Bytes metadata;
    put_string(metadata, "rosbag2");
    put_u32(metadata, 0);
    record(out_, 0x0C, metadata);
  }

  /// The finished file: the last chunk, DataEnd, the summary when asked, Footer, magic.
  Bytes finish() {
    flush_chunk();
    Bytes data_end;
    put_u32(data_end, options_.crcs ? crc(out_) : 0);
    record(out_, 0x0F, data_end);
    std::uint64_t summary_start = 0;
    if (options_.summary) {
      summary_start = out_.size();
      for (const Bytes& s : schemas_) record(out_, 0x03, s);
      for (const Bytes& c : channels_) record(out_, 0x04, c);
      record(out_, 0x0B, statistics());
    }
    // Footer: summary_start, summary_offset_start (no Summary Offset records), then the
    // summary CRC, which covers the summary through summary_offset_start.
    out_.push_back(0x02);
    put_u64(out_, 20);
    put_u64(out_, summary_start);
    put_u64(out_, 0);
    const std::uint32_t summary_crc =
        options_.summary && options_.crcs
            ? static_cast<std::uint32_t>(crc32_z(0, out_.data() + summary_start, out_.size() - summary_start))
            : 0;
    put_u32(out_, summary_crc);
    out_.insert(out_.end(), kMagic.begin(), kMagic.end());
    return out_;
  }

  /// A record of any opcode at the top level (after the open chunk).
  void add_raw_record(unsigned char opcode, const Bytes& body) {
    flush_chunk();
    record(out_, opcode, body);
  }

  /// Where each Chunk record starts in the file, and where its (compressed) records do.
  const std::vector<std::size_t>& chunk_offsets() const { return chunk_offsets_; }
  const std::vector<std::size_t>& chunk_records_offsets() const { return chunk_records_offsets_; }
  const std::vector<std::size_t>& chunk_records_sizes() const { return chunk_records_sizes_; }

  static constexpr std::array<unsigned char, 8> kMagic{0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};

  static std::uint32_t crc(const Bytes& bytes) {
    return static_cast<std::uint32_t>(crc32_z(0, bytes.data(), bytes.size()));
  }

 private:
  static void record(Bytes& out, unsigned char opcode, const Bytes& body) {
    out.push_back(opcode);
    put_u64(out, body.size());
    out.insert(out.end(), body.begin(), body.end());
  }

  Bytes& target() { return options_.chunked ? chunk_ : out_; }

  Bytes compress(const Bytes& records) const {
    if (options_.compression == Compression::zstd) {
      Bytes packed(ZSTD_compressBound(records.size()));
      const std::size_t size = ZSTD_compress(packed.data(), packed.size(), records.data(), records.size(), 3);
      if (ZSTD_isError(size) != 0) throw std::runtime_error("ZSTD_compress failed");
      packed.resize(size);
      return packed;
    }
    if (options_.compression == Compression::lz4) {
      Bytes packed(LZ4F_compressFrameBound(records.size(), nullptr));
      const std::size_t size =
          LZ4F_compressFrame(packed.data(), packed.size(), records.data(), records.size(), nullptr);
      if (LZ4F_isError(size) != 0) throw std::runtime_error("LZ4F_compressFrame failed");
      packed.resize(size);
      return packed;
    }
    return records;
  }

  static const char* compression_name(Compression c) {
    return c == Compression::zstd ? "zstd" : c == Compression::lz4 ? "lz4" : "";
  }

  void flush_chunk() {
    if (!options_.chunked || chunk_.empty()) return;
    const Bytes packed = compress(chunk_);
    Bytes body;
    put_u64(body, chunk_start_);
    put_u64(body, chunk_end_);
    put_u64(body, chunk_.size());
    put_u32(body, options_.crcs ? crc(chunk_) : 0);
    put_string(body, compression_name(options_.compression));
    put_u64(body, packed.size());
    body.insert(body.end(), packed.begin(), packed.end());
    chunk_offsets_.push_back(out_.size());
    chunk_records_offsets_.push_back(out_.size() + 9 + body.size() - packed.size());
    chunk_records_sizes_.push_back(packed.size());
    record(out_, 0x06, body);
    if (options_.message_index)
      for (const auto& [channel, entries] : index_) {
        Bytes index;
        put_u16(index, channel);
        put_u32(index, static_cast<std::uint32_t>(entries.size() * 16));
        for (const auto& [time, offset] : entries) {
          put_u64(index, time);
          put_u64(index, offset);
        }
        record(out_, 0x07, index);
      }
    index_.clear();
    chunk_.clear();
    chunk_messages_ = 0;
  }

  Bytes statistics() const {
    Bytes body;
    put_u64(body, message_count_);
    put_u16(body, static_cast<std::uint16_t>(schemas_.size()));
    put_u32(body, static_cast<std::uint32_t>(channels_.size()));
    put_u32(body, 0);
    put_u32(body, 0);
    put_u32(body, 0);
    put_u64(body, 0);
    put_u64(body, 0);
    put_u32(body, static_cast<std::uint32_t>(counts_.size() * 10));
    for (const auto& [channel, count] : counts_) {
      put_u16(body, channel);
      put_u64(body, count);
    }
    return body;
  }

  WriterOptions options_;
  Bytes out_;
  Bytes chunk_;
  std::size_t chunk_messages_ = 0;
  std::uint64_t chunk_start_ = 0, chunk_end_ = 0;
  std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> index_;
  std::map<std::uint16_t, std::uint64_t> counts_;
  std::vector<Bytes> schemas_, channels_;
  std::vector<std::size_t> chunk_offsets_, chunk_records_offsets_, chunk_records_sizes_;
  std::uint32_t sequence_ = 0;
  std::uint64_t message_count_ = 0;
};

inline void write_file(const std::string& path, const Bytes& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  if (!out) throw std::runtime_error("cannot write " + path);
}

}  // namespace gyronoise::test::mcap
