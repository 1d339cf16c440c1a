#pragma once
// The record layer of the ROS 1 bag format 2.0 (docs/bags.md, "ROS 1 bags"; internal to
// the io library): the file mapped read-only, one record read within bounds, its header
// fields, a chunk's records decompressed (none, bz2, lz4). The format: "#ROSBAG V2.0\n",
// then records, each a uint32 header length, the header (fields: uint32 length,
// "name=value"; the field "op" gives the record's kind), a uint32 data length and the
// data, all little-endian. Every length is checked against the bytes it lies in before
// it is used: no read leaves the mapping or the chunk, whatever the file says.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "bag_formats.hpp"

namespace gyronoise::io::bags::ros1 {

inline constexpr std::string_view kMagic = "#ROSBAG V2.0\n";
inline constexpr std::uint8_t kOpMessageData = 0x02, kOpBagHeader = 0x03, kOpIndexData = 0x04,
                              kOpChunk = 0x05, kOpChunkInfo = 0x06, kOpConnection = 0x07;

/// A rule of the format broken, without the place (the walk adds the byte offset).
struct Broken {
  std::string rule;
};

/// The file mapped read-only and sequentially; the pages behind the walk can be given
/// back (they stay in the page cache), so that a walk holds a window of the file.
class MappedFile {
 public:
  explicit MappedFile(const BagPlace& place);
  ~MappedFile();
  MappedFile(const MappedFile&) = delete;
  MappedFile& operator=(const MappedFile&) = delete;
  const std::uint8_t* data() const { return data_; }
  std::size_t size() const { return size_; }
  /// Gives back the whole pages before `offset` once 4 MiB have gathered there.
  void release_before(std::size_t offset);

 private:
  const std::uint8_t* data_ = nullptr;
  std::size_t size_ = 0;
  std::size_t released_ = 0;
};

std::uint32_t u32(const std::uint8_t* p);
std::uint64_t u64(const std::uint8_t* p);
/// A ROS time (uint32 sec, uint32 nsec) as nanoseconds (sec * 10^9 + nsec, as ros::Time's
/// toNSec: an nsec of 10^9 or more carries into the seconds the same way).
std::int64_t time_ns(const std::uint8_t* p);

/// Where one record's header and data lie in the bytes it was read from.
struct Record {
  std::size_t header_begin = 0, header_size = 0;
  std::size_t data_begin = 0, data_size = 0;
  std::size_t end = 0;
};

/// The record at `at` of `bytes` (size `size`): its lengths inside the bytes and its
/// header's fields tiling the header, each with an '='. Throws Broken otherwise.
Record record_at(const std::uint8_t* bytes, std::size_t size, std::size_t at);

/// The fields `name=value` of `size` bytes at `begin` tile them (a connection record's
/// data is such a list too). Throws Broken naming `what` otherwise.
void check_fields(const std::uint8_t* begin, std::size_t size, std::string_view what);
/// The value of field `name` in a checked field list (empty view when absent).
std::string_view field_in(const std::uint8_t* begin, std::size_t size, std::string_view name);
/// The value of header field `name` of record `r` (empty view when absent).
std::string_view field(const std::uint8_t* bytes, const Record& r, std::string_view name);
/// A header field that must be a little-endian integer of 4 or 8 bytes; Broken naming
/// `what` when it is absent or of another size.
std::uint32_t field_u32(const std::uint8_t* bytes, const Record& r, std::string_view name,
                        std::string_view what);
std::uint64_t field_u64(const std::uint8_t* bytes, const Record& r, std::string_view name,
                        std::string_view what);
/// A ROS time header field (8 bytes: sec, nsec) as nanoseconds.
std::int64_t field_time_ns(const std::uint8_t* bytes, const Record& r, std::string_view name,
                           std::string_view what);
/// The record's one-byte op field (Broken when absent).
std::uint8_t op_of(const std::uint8_t* bytes, const Record& r);

/// The records of the chunk record `r` of `file`, decompressed as its "compression"
/// field says (none, bz2 through libbz2, lz4 through roslz4, rosbag's own lz4 stream
/// format) to exactly the size its "size" field states: a view into the file when
/// uncompressed, into `buffer` (reused, grown to the largest chunk) otherwise.
struct ChunkBytes {
  const std::uint8_t* data = nullptr;
  std::size_t size = 0;
};
ChunkBytes chunk_records(const std::uint8_t* file, const Record& r, std::vector<char>& buffer);

}  // namespace gyronoise::io::bags::ros1
