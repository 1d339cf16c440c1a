// The record layer of the ROS 1 bag format 2.0 (bag_ros1_records.hpp; docs/bags.md,
// "ROS 1 bags").
#include "bag_ros1_records.hpp"

#include <bzlib.h>
#include <fcntl.h>
#include <roslz4/lz4s.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstring>
#include <string>

#include "gyronoise/core/text.hpp"

namespace gyronoise::io::bags::ros1 {

namespace {
// rosbag writes chunks of 768 KiB by default; a stated size beyond this is corrupt (and
// is never allocated).
constexpr std::uint32_t kMaxChunkBytes = 1U << 30;
constexpr std::size_t kReleaseStep = std::size_t{4} << 20;  // as the MCAP reader: a 4 MiB window
}  // namespace

MappedFile::MappedFile(const BagPlace& place) {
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

MappedFile::~MappedFile() {
  if (data_) ::munmap(const_cast<std::uint8_t*>(data_), size_);
}

void MappedFile::release_before(std::size_t offset) {
  static const auto page = static_cast<std::size_t>(::sysconf(_SC_PAGESIZE));
  const std::size_t end = offset / page * page;
  if (!data_ || end <= released_ + kReleaseStep) return;
  // Unwritten pages of a file mapping: a later read faults them in from the file again.
  ::madvise(const_cast<std::uint8_t*>(data_) + released_, end - released_, MADV_DONTNEED);
  released_ = end;
}

std::uint32_t u32(const std::uint8_t* p) {
  return static_cast<std::uint32_t>(p[0]) | static_cast<std::uint32_t>(p[1]) << 8 |
         static_cast<std::uint32_t>(p[2]) << 16 | static_cast<std::uint32_t>(p[3]) << 24;
}
std::uint64_t u64(const std::uint8_t* p) {
  return static_cast<std::uint64_t>(u32(p)) | static_cast<std::uint64_t>(u32(p + 4)) << 32;
}
std::int64_t time_ns(const std::uint8_t* p) {
  return static_cast<std::int64_t>(u32(p)) * 1'000'000'000 + static_cast<std::int64_t>(u32(p + 4));
}

void check_fields(const std::uint8_t* begin, std::size_t size, std::string_view what) {
  for (std::size_t f = 0; f < size;) {
    if (size - f < 4) throw Broken{std::string("a field's length runs past the ") + std::string(what)};
    const std::uint32_t length = u32(begin + f);
    if (size - f - 4 < length) throw Broken{std::string("a field runs past the ") + std::string(what)};
    if (std::memchr(begin + f + 4, '=', length) == nullptr)
      throw Broken{std::string("a field of the ") + std::string(what) + " has no '='"};
    f += 4 + std::size_t{length};
  }
}

std::string_view field_in(const std::uint8_t* begin, std::size_t size, std::string_view name) {
  for (std::size_t f = 0; f < size;) {
    const std::uint32_t length = u32(begin + f);
    const std::string_view text(reinterpret_cast<const char*>(begin + f + 4), length);
    const std::size_t eq = text.find('=');
    if (text.substr(0, eq) == name) return text.substr(eq + 1);
    f += 4 + std::size_t{length};
  }
  return {};
}

Record record_at(const std::uint8_t* bytes, std::size_t size, std::size_t at) {
  Record r;
  if (size - at < 4) throw Broken{"a record's header length runs past the end"};
  r.header_size = u32(bytes + at);
  r.header_begin = at + 4;
  if (size - r.header_begin < r.header_size + 4)
    throw Broken{"a record's header (" + std::to_string(r.header_size) + " bytes) runs past the end"};
  r.data_begin = r.header_begin + r.header_size + 4;
  r.data_size = u32(bytes + r.header_begin + r.header_size);
  if (size - r.data_begin < r.data_size)
    throw Broken{"a record's data (" + std::to_string(r.data_size) + " bytes) runs past the end"};
  r.end = r.data_begin + r.data_size;
  // The header's fields must tile it exactly (they are parsed without further bounds).
  check_fields(bytes + r.header_begin, r.header_size, "header");
  return r;
}

std::string_view field(const std::uint8_t* bytes, const Record& r, std::string_view name) {
  return field_in(bytes + r.header_begin, r.header_size, name);
}

namespace {
/// The bytes of a fixed-size field (`size` bytes, else Broken naming `what` and the field).
const std::uint8_t* sized_field(const std::uint8_t* bytes, const Record& r, std::string_view name,
                                std::string_view what, std::size_t size) {
  const auto value = field(bytes, r, name);
  if (value.size() != size)
    throw Broken{std::string(what) + " has no " + std::to_string(size) + "-byte " + std::string(name) + " field"};
  return reinterpret_cast<const std::uint8_t*>(value.data());
}
}  // namespace

std::uint32_t field_u32(const std::uint8_t* bytes, const Record& r, std::string_view name,
                        std::string_view what) {
  return u32(sized_field(bytes, r, name, what, 4));
}

std::uint64_t field_u64(const std::uint8_t* bytes, const Record& r, std::string_view name,
                        std::string_view what) {
  return u64(sized_field(bytes, r, name, what, 8));
}

std::int64_t field_time_ns(const std::uint8_t* bytes, const Record& r, std::string_view name,
                           std::string_view what) {
  return time_ns(sized_field(bytes, r, name, what, 8));
}

std::uint8_t op_of(const std::uint8_t* bytes, const Record& r) {
  const auto op = field(bytes, r, "op");
  if (op.size() != 1) throw Broken{"a record has no one-byte op field"};
  return static_cast<std::uint8_t>(op[0]);
}

ChunkBytes chunk_records(const std::uint8_t* file, const Record& r, std::vector<char>& buffer) {
  const auto compression = field(file, r, "compression");
  const std::uint32_t size = field_u32(file, r, "size", "a chunk");
  if (size > kMaxChunkBytes) throw Broken{"a chunk states " + std::to_string(size) + " bytes"};
  auto* in = reinterpret_cast<char*>(const_cast<std::uint8_t*>(file + r.data_begin));
  const auto in_size = static_cast<unsigned int>(r.data_size);
  if (compression == "none") {
    if (r.data_size != size) throw Broken{"an uncompressed chunk's size does not match its data"};
    return {file + r.data_begin, size};
  }
  if (buffer.size() < size) buffer.resize(size);
  unsigned int out_size = size;
  if (compression == "bz2") {
    if (BZ2_bzBuffToBuffDecompress(buffer.data(), &out_size, in, in_size, 0, 0) != BZ_OK)
      throw Broken{"a bz2 chunk does not decompress"};
  } else if (compression == "lz4") {
    if (roslz4_buffToBuffDecompress(in, in_size, buffer.data(), &out_size) != ROSLZ4_OK)
      throw Broken{"an lz4 chunk does not decompress"};
  } else {
    throw Broken{"a chunk's compression is " + text::shown(compression)};
  }
  if (out_size != size) throw Broken{"a chunk decompresses to another size than it states"};
  return {reinterpret_cast<const std::uint8_t*>(buffer.data()), size};
}

}  // namespace gyronoise::io::bags::ros1
