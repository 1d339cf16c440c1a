// The ROS 1 bag format 2.0 walked record by record before rosbag_storage reads it
// (docs/bags.md, "ROS 1 bags"). The format: "#ROSBAG V2.0\n", then records, each a
// uint32 header length, the header (fields: uint32 length, "name=value"; the field
// "op" gives the record's kind), a uint32 data length and the data, little-endian.
// Chunks (op 5) hold records themselves, compressed as their "compression" field says
// into "size" bytes; index data (op 4) after a chunk lists (time, offset) of its
// messages; chunk infos (op 6) at the end give each chunk's position.
#include "bag_ros1_check.hpp"

#include <bzlib.h>
#include <fcntl.h>
#include <roslz4/lz4s.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <tuple>
#include <vector>

namespace gyronoise::io::bags {

namespace {

constexpr std::string_view kMagic = "#ROSBAG V2.0\n";
constexpr std::uint8_t kOpBagHeader = 0x03, kOpIndexData = 0x04, kOpChunk = 0x05,
                       kOpChunkInfo = 0x06;
// rosbag writes chunks of 768 KiB by default; a stated size beyond this is corrupt (and
// is never allocated).
constexpr std::uint32_t kMaxChunkBytes = 1U << 30;

/// The file mapped read-only (the walk touches each record's lengths, not its data).
class MappedFile {
 public:
  explicit MappedFile(const BagPlace& place) {
    const int fd = ::open(place.file.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) throw bag_error(place, "cannot be opened for reading");
    struct stat st {};
    if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
      ::close(fd);
      throw bag_error(place, "is not a regular file");
    }
    size_ = static_cast<std::size_t>(st.st_size);
    if (size_ > 0) {
      void* p = ::mmap(nullptr, size_, PROT_READ, MAP_PRIVATE, fd, 0);
      if (p == MAP_FAILED) {
        ::close(fd);
        throw bag_error(place, "cannot be mapped for reading");
      }
      data_ = static_cast<const std::uint8_t*>(p);
      ::madvise(p, size_, MADV_SEQUENTIAL);
    }
    ::close(fd);
  }
  ~MappedFile() {
    if (data_) ::munmap(const_cast<std::uint8_t*>(data_), size_);
  }
  MappedFile(const MappedFile&) = delete;
  MappedFile& operator=(const MappedFile&) = delete;
  const std::uint8_t* data() const { return data_; }
  std::size_t size() const { return size_; }
  /// The walk never goes back: the pages before `offset` leave this process's memory
  /// (they stay in the page cache), so it holds a window of the file, not all of it.
  void release_before(std::size_t offset) {
    static const auto page = static_cast<std::size_t>(::sysconf(_SC_PAGESIZE));
    const std::size_t end = offset / page * page;
    if (!data_ || end <= released_ + kReleaseStep) return;
    ::madvise(const_cast<std::uint8_t*>(data_) + released_, end - released_, MADV_DONTNEED);
    released_ = end;
  }

 private:
  static constexpr std::size_t kReleaseStep = std::size_t{64} << 20;
  const std::uint8_t* data_ = nullptr;
  std::size_t size_ = 0;
  std::size_t released_ = 0;
};

std::uint32_t u32(const std::uint8_t* p) {
  return static_cast<std::uint32_t>(p[0]) | static_cast<std::uint32_t>(p[1]) << 8 |
         static_cast<std::uint32_t>(p[2]) << 16 | static_cast<std::uint32_t>(p[3]) << 24;
}
std::uint64_t u64(const std::uint8_t* p) {
  return static_cast<std::uint64_t>(u32(p)) | static_cast<std::uint64_t>(u32(p + 4)) << 32;
}

/// One record inside `bytes` at `at`: where its header and data lie, and its fields.
struct Record {
  std::size_t header_begin = 0, header_size = 0;
  std::size_t data_begin = 0, data_size = 0;
  std::size_t end = 0;
};

/// What went wrong, with the offset (in the file, or in the chunk at a file offset).
struct Broken {
  std::string rule;
};

Record record_at(const std::uint8_t* bytes, std::size_t size, std::size_t at) {
  Record r;
  if (size - at < 4) throw Broken{"a record's header length runs past the end"};
  r.header_size = u32(bytes + at);
  r.header_begin = at + 4;
  if (size - r.header_begin < std::size_t{r.header_size} + 4)
    throw Broken{"a record's header (" + std::to_string(r.header_size) + " bytes) runs past the end"};
  r.data_begin = r.header_begin + r.header_size + 4;
  r.data_size = u32(bytes + r.header_begin + r.header_size);
  if (size - r.data_begin < r.data_size)
    throw Broken{"a record's data (" + std::to_string(r.data_size) + " bytes) runs past the end"};
  r.end = r.data_begin + r.data_size;
  // The header's fields must tile it exactly (rosbag parses them without bounds).
  std::size_t f = r.header_begin;
  const std::size_t header_end = r.header_begin + r.header_size;
  while (f < header_end) {
    if (header_end - f < 4) throw Broken{"a header field's length runs past the header"};
    const std::uint32_t field = u32(bytes + f);
    if (header_end - f - 4 < field) throw Broken{"a header field runs past the header"};
    if (std::memchr(bytes + f + 4, '=', field) == nullptr)
      throw Broken{"a header field has no '='"};
    f += 4 + std::size_t{field};
  }
  return r;
}

/// The value of header field `name` of record `r` (empty view when absent).
std::string_view field(const std::uint8_t* bytes, const Record& r, std::string_view name) {
  std::size_t f = r.header_begin;
  const std::size_t header_end = r.header_begin + r.header_size;
  while (f < header_end) {
    const std::uint32_t length = u32(bytes + f);
    const std::string_view text(reinterpret_cast<const char*>(bytes + f + 4), length);
    const std::size_t eq = text.find('=');
    if (text.substr(0, eq) == name) return text.substr(eq + 1);
    f += 4 + std::size_t{length};
  }
  return {};
}

std::uint8_t op_of(const std::uint8_t* bytes, const Record& r) {
  const auto op = field(bytes, r, "op");
  if (op.size() != 1) throw Broken{"a record has no one-byte op field"};
  return static_cast<std::uint8_t>(op[0]);
}

/// The decompressed bytes of the chunk record `r` (pointing into the file when
/// uncompressed, into `buffer` otherwise), checked to be the size its header states.
std::pair<const std::uint8_t*, std::size_t> chunk_bytes(const std::uint8_t* file, const Record& r,
                                                        std::vector<char>& buffer) {
  const auto compression = field(file, r, "compression");
  const auto size_field = field(file, r, "size");
  if (size_field.size() != 4) throw Broken{"a chunk has no 4-byte size field"};
  const std::uint32_t size = u32(reinterpret_cast<const std::uint8_t*>(size_field.data()));
  if (size > kMaxChunkBytes) throw Broken{"a chunk states " + std::to_string(size) + " bytes"};
  auto* in = reinterpret_cast<char*>(const_cast<std::uint8_t*>(file + r.data_begin));
  const auto in_size = static_cast<unsigned int>(r.data_size);
  if (compression == "none") {
    if (r.data_size != size) throw Broken{"an uncompressed chunk's size does not match its data"};
    return {file + r.data_begin, size};
  }
  buffer.resize(size);
  unsigned int out_size = size;
  if (compression == "bz2") {
    if (BZ2_bzBuffToBuffDecompress(buffer.data(), &out_size, in, in_size, 0, 0) != BZ_OK)
      throw Broken{"a bz2 chunk does not decompress"};
  } else if (compression == "lz4") {
    if (roslz4_buffToBuffDecompress(in, in_size, buffer.data(), &out_size) != ROSLZ4_OK)
      throw Broken{"an lz4 chunk does not decompress"};
  } else {
    throw Broken{"a chunk's compression is '" + std::string(compression) + "'"};
  }
  if (out_size != size) throw Broken{"a chunk decompresses to another size than it states"};
  return {reinterpret_cast<const std::uint8_t*>(buffer.data()), size};
}

/// The start offsets of the records of one decompressed chunk (walked within it).
void chunk_record_starts(const std::uint8_t* bytes, std::size_t size,
                         std::vector<std::uint32_t>& starts) {
  starts.clear();
  for (std::size_t at = 0; at < size;) {
    const Record r = record_at(bytes, size, at);
    starts.push_back(static_cast<std::uint32_t>(at));
    at = r.end;
  }
}

/// Index data (version 1): count entries of (uint32 sec, uint32 nsec, uint32 offset),
/// each offset the start of a record of the chunk before.
void check_index(const std::uint8_t* file, const Record& r,
                 const std::vector<std::uint32_t>& starts, bool after_chunk) {
  const auto count_field = field(file, r, "count");
  if (count_field.size() != 4) throw Broken{"index data have no 4-byte count"};
  const std::uint32_t count = u32(reinterpret_cast<const std::uint8_t*>(count_field.data()));
  if (r.data_size != std::size_t{count} * 12) throw Broken{"index data's size does not match its count"};
  if (!after_chunk) throw Broken{"index data without a chunk before them"};
  for (std::uint32_t i = 0; i < count; ++i) {
    const std::uint32_t offset = u32(file + r.data_begin + 12 * std::size_t{i} + 8);
    if (!std::binary_search(starts.begin(), starts.end(), offset))
      throw Broken{"an index entry's offset " + std::to_string(offset) +
                   " is not a record of its chunk"};
  }
}

void walk(MappedFile& mapped) {
  const std::uint8_t* file = mapped.data();
  const std::size_t size = mapped.size();
  if (size < kMagic.size() || std::memcmp(file, kMagic.data(), kMagic.size()) != 0)
    throw Broken{"does not start with \"#ROSBAG V2.0\""};
  std::vector<std::uint64_t> chunk_positions, record_positions;
  std::uint64_t index_pos = 0;
  std::vector<std::uint32_t> starts;
  std::vector<char> buffer;
  bool after_chunk = false;
  for (std::size_t at = kMagic.size(); at < size;) {
    try {
      const Record r = record_at(file, size, at);
      const std::uint8_t op = op_of(file, r);
      record_positions.push_back(at);
      if (op == kOpBagHeader) {
        const auto pos = field(file, r, "index_pos");
        if (pos.size() != 8) throw Broken{"the bag header has no 8-byte index_pos"};
        index_pos = u64(reinterpret_cast<const std::uint8_t*>(pos.data()));
      }
      if (op == kOpChunk) {
        const auto [bytes, chunk_size] = chunk_bytes(file, r, buffer);
        try {
          chunk_record_starts(bytes, chunk_size, starts);
        } catch (const Broken& b) {
          throw Broken{"inside the chunk: " + b.rule};
        }
        chunk_positions.push_back(at);
        after_chunk = true;
      } else if (op == kOpIndexData) {
        check_index(file, r, starts, after_chunk);
      } else {
        after_chunk = false;
      }
      if (op == kOpChunkInfo) {
        const auto pos = field(file, r, "chunk_pos");
        if (pos.size() != 8) throw Broken{"a chunk info has no 8-byte chunk_pos"};
        const std::uint64_t chunk = u64(reinterpret_cast<const std::uint8_t*>(pos.data()));
        if (!std::binary_search(chunk_positions.begin(), chunk_positions.end(), chunk))
          throw Broken{"a chunk info points at " + std::to_string(chunk) + ", no chunk"};
      }
      at = r.end;
      mapped.release_before(at);
    } catch (const Broken& b) {
      throw Broken{"the record at byte " + std::to_string(at) + ": " + b.rule};
    }
  }
  // index_pos 0: no index (rosbag_storage says so itself, "unindexed").
  if (index_pos != 0 &&
      !std::binary_search(record_positions.begin(), record_positions.end(), index_pos))
    throw Broken{"the bag header's index_pos " + std::to_string(index_pos) + " is no record"};
}

/// A file as it was checked: device, inode, size and modification time. Listing a
/// bag's topics and then reading one walks it once, not twice.
using FileIdentity = std::tuple<dev_t, ino_t, off_t, std::int64_t, std::int64_t>;

std::optional<FileIdentity> identity(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return std::nullopt;
  return FileIdentity{st.st_dev, st.st_ino, st.st_size, st.st_mtim.tv_sec, st.st_mtim.tv_nsec};
}

bool changed_long_ago(const FileIdentity& file) {
  timespec now{};
  ::clock_gettime(CLOCK_REALTIME, &now);
  return std::get<3>(file) + 1 < static_cast<std::int64_t>(now.tv_sec);
}

std::mutex checked_mutex;
std::set<FileIdentity> checked_files;  // guarded by checked_mutex

}  // namespace

void check_ros1_bag_structure(const BagPlace& place) {
  const auto before = identity(place.file);
  if (before) {
    const std::scoped_lock lock(checked_mutex);
    if (checked_files.count(*before)) return;
  }
  MappedFile file(place);
  try {
    walk(file);
  } catch (const Broken& b) {
    throw bag_error(place, "not a readable ROS 1 bag (truncated or corrupt): " + b.rule);
  }
  // Remembered only when the file did not change while it was walked and its last
  // change is a second old: file times advance in coarse steps (milliseconds), so a
  // file rewritten just now at the same size could keep its identity.
  if (before && identity(place.file) == before && changed_long_ago(*before)) {
    const std::scoped_lock lock(checked_mutex);
    checked_files.insert(*before);
  }
}

}  // namespace gyronoise::io::bags
