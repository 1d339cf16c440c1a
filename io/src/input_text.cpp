// Whole-file input within the memory there is, and the byte-level checks of text
// inputs (see input_text.hpp).
#include "input_text.hpp"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <utility>

#include "gyronoise/core/error.hpp"
#include "gyronoise/core/system_memory.hpp"
#include "gyronoise/core/text.hpp"

namespace gyronoise::io::detail {
namespace {

std::string system_error_text() { return std::strerror(errno); }

constexpr std::size_t kSniffBytes = std::size_t{1} << 16;


// What `ulimit -v` leaves: the soft address-space limit minus the current size.

struct Magic {
  std::string_view bytes;
  const char* what;
};

// Compressed and archive formats by their leading bytes.
constexpr std::array kCompressed{
    Magic{"\x1f\x8b", "gzip-compressed data: decompress it first (gunzip -k FILE, or zcat FILE | gyronoise ... -)"},
    Magic{"\xfd" "7zXZ", "xz-compressed data: decompress it first (unxz -k FILE)"},
    Magic{"BZh", "bzip2-compressed data: decompress it first (bunzip2 -k FILE)"},
    Magic{"\x28\xb5\x2f\xfd", "zstd-compressed data: decompress it first (unzstd FILE)"},
    Magic{"PK\x03\x04", "a zip archive (e.g. a spreadsheet): extract or export the record as CSV"},
};

bool is_utf16_pattern(std::string_view head) {
  // ASCII text in UTF-16: every other byte of the first characters is NUL.
  const std::size_t n = std::min<std::size_t>(head.size(), 64) & ~std::size_t{1};
  if (n < 4) return false;
  std::size_t even = 0, odd = 0;
  for (std::size_t i = 0; i < n; i += 2) {
    even += head[i] == '\0';
    odd += head[i + 1] == '\0';
  }
  return (even == n / 2) != (odd == n / 2);  // all NUL (e.g. /dev/zero) is binary, not text
}

}  // namespace

FileDescriptor::~FileDescriptor() {
  if (owned_) ::close(fd_);
}

FileDescriptor open_input(const std::string& path, long long& regular_size) {
  regular_size = -1;
  const bool is_stdin = path == "-";
  const int fd = is_stdin ? STDIN_FILENO : ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw InputError("cannot open: " + system_error_text(), {.source = path});
  FileDescriptor file(fd, !is_stdin);
  struct stat st {};
  if (::fstat(fd, &st) != 0) throw InputError("cannot stat: " + system_error_text(), {.source = path});
  if (S_ISDIR(st.st_mode)) throw InputError("is a directory, not a file", {.source = path});
  if (S_ISREG(st.st_mode)) regular_size = static_cast<long long>(st.st_size);
  return file;
}

void read_exactly(int fd, char* dest, std::size_t size, const std::string& path) {
  std::size_t done = 0;
  while (done < size) {
    const ssize_t got = ::read(fd, dest + done, size - done);
    if (got < 0 && errno == EINTR) continue;
    if (got < 0) throw InputError("read failed: " + system_error_text(), {.source = path});
    if (got == 0) throw InputError("file shrank while being read", {.source = path});
    done += static_cast<std::size_t>(got);
  }
}

StreamBytes::StreamBytes(StreamBytes&& other) noexcept
    : data_(std::exchange(other.data_, nullptr)),
      size_(std::exchange(other.size_, 0)),
      capacity_(std::exchange(other.capacity_, 0)) {}

StreamBytes& StreamBytes::operator=(StreamBytes&& other) noexcept {
  if (this != &other) {
    std::free(data_);
    data_ = std::exchange(other.data_, nullptr);
    size_ = std::exchange(other.size_, 0);
    capacity_ = std::exchange(other.capacity_, 0);
  }
  return *this;
}

StreamBytes::~StreamBytes() { std::free(data_); }

void StreamBytes::reserve(std::size_t capacity, const std::string& source) {
  if (capacity <= capacity_) return;
  void* grown = std::realloc(data_, capacity);
  if (!grown)
    throw InputError("reading the input needs " + std::to_string(capacity) + " bytes of memory, and " +
                         std::to_string(available_memory_bytes()) + " bytes are available",
                     {.source = source});
  data_ = static_cast<char*>(grown);
  capacity_ = capacity;
}

StreamBytes read_stream(int fd, const std::string& path, StreamContent content) {
  // Half the memory: the parsed samples need room too.
  const std::size_t limit = std::max<std::size_t>(available_memory_bytes() / 2, 1);
  StreamBytes out;
  bool sniffed = content != StreamContent::text;
  out.reserve(std::min<std::size_t>(std::size_t{1} << 16, limit), path);
  for (;;) {
    if (out.size() == out.capacity()) {
      if (out.capacity() >= limit)
        throw InputError("the input holds more than " + std::to_string(limit) +
                             " bytes, half the memory available: read it from a regular file, or "
                             "a shorter stretch of it",
                         {.source = path});
      out.reserve(std::min(out.capacity() * 2, limit), path);
    }
    const ssize_t got = ::read(fd, out.data() + out.size(), out.capacity() - out.size());
    if (got < 0 && errno == EINTR) continue;
    if (got < 0) throw InputError("read failed: " + system_error_text(), {.source = path});
    out.set_size(out.size() + static_cast<std::size_t>(got));
    if (!sniffed && (got == 0 || out.size() >= kSniffBytes)) {
      check_text_bytes(out.view(), path);
      sniffed = true;
    }
    if (got == 0) break;
  }
  return out;
}

InputBuffer::InputBuffer(const std::string& path, StreamContent content) {
  long long size = -1;
  FileDescriptor file = open_input(path, size);
  if (size < 0) {
    owned_ = read_stream(file.get(), path, content);
    view_ = owned_.view();
    return;
  }
  if (size == 0) return;
  // MAP_POPULATE maps the whole (cached) file in one call rather than by page faults.
  void* map = ::mmap(nullptr, static_cast<std::size_t>(size), PROT_READ, MAP_PRIVATE | MAP_POPULATE,
                     file.get(), 0);
  if (map == MAP_FAILED) {  // e.g. a file system without mmap: fall back to read()
    check_memory_for(static_cast<std::size_t>(size), "the file's text", path);
    owned_.reserve(static_cast<std::size_t>(size), path);
    read_exactly(file.get(), owned_.data(), static_cast<std::size_t>(size), path);
    owned_.set_size(static_cast<std::size_t>(size));
    view_ = owned_.view();
    return;
  }
  system::advise_sequential(map, static_cast<std::size_t>(size));
  map_ = map;
  view_ = std::string_view(static_cast<const char*>(map), static_cast<std::size_t>(size));
}

InputBuffer::~InputBuffer() {
  if (map_) ::munmap(map_, view_.size());
}

std::size_t available_memory_bytes() {
  const std::uint64_t bytes = system::available_memory().bytes;
  return bytes > SIZE_MAX ? SIZE_MAX : static_cast<std::size_t>(bytes);
}

void check_memory_for(std::size_t bytes, const std::string& what, const std::string& source) {
  const std::size_t available = available_memory_bytes();
  if (bytes > available)
    throw InputError(what + " need " + std::to_string(bytes) + " bytes of memory, and " +
                         std::to_string(available) + " bytes are available",
                     {.source = source});
}

void check_text_bytes(std::string_view content, const std::string& source) {
  const std::string_view head = content.substr(0, kSniffBytes);
  for (const auto& m : kCompressed)
    if (head.starts_with(m.bytes)) throw InputError(std::string("not text but ") + m.what, {.source = source});
  if (head.starts_with(std::string_view("\xff\xfe\0\0", 4)) || head.starts_with(std::string_view("\0\0\xfe\xff", 4)))
    throw InputError("UTF-32 text: convert it to UTF-8 (e.g. iconv -f UTF-32 -t UTF-8 FILE)", {.source = source});
  if (head.starts_with("\xff\xfe") || head.starts_with("\xfe\xff") || is_utf16_pattern(head))
    throw InputError("UTF-16 text: convert it to UTF-8 (e.g. iconv -f UTF-16 -t UTF-8 FILE)", {.source = source});
  // Control bytes other than tab, line ends, form feed and vertical tab: checked in the
  // first 64 KiB; a NUL byte anywhere (memchr is cheap).
  std::size_t bad = std::string_view::npos;
  for (std::size_t i = 0; i < head.size() && bad == std::string_view::npos; ++i) {
    const auto u = static_cast<unsigned char>(head[i]);
    if (u < 0x20 && u != '\t' && u != '\n' && u != '\r' && u != '\f' && u != '\v') bad = i;
  }
  if (bad == std::string_view::npos) {
    if (const void* nul = std::memchr(content.data(), '\0', content.size()))
      bad = static_cast<std::size_t>(static_cast<const char*>(nul) - content.data());
  }
  if (bad != std::string_view::npos) {
    const long line = 1 + static_cast<long>(std::count(content.begin(), content.begin() + static_cast<std::ptrdiff_t>(bad), '\n'));
    throw InputError("binary data, not text: byte 0x" +
                         text::shown(content.substr(bad, 1)).substr(2) + " at offset " +
                         std::to_string(bad) +
                         " (raw float64 samples need --format f64 or a .f64 name)",
                     {.source = source, .line = line});
  }
}

void check_binary_bytes(std::string_view content, const std::string& source) {
  const std::string_view head = content.substr(0, kSniffBytes);
  for (const auto& m : kCompressed)
    if (head.starts_with(m.bytes)) throw InputError(std::string("not raw float64 but ") + m.what, {.source = source});
  const bool text = !head.empty() && std::all_of(head.begin(), head.end(), [](char c) {
    const auto u = static_cast<unsigned char>(c);
    return (u >= 0x20 && u < 0x7f) || c == '\n' || c == '\r' || c == '\t';
  });
  if (text)
    throw InputError("text, not raw float64 samples (every byte is printable): read it as csv or text "
                     "(--format csv|text, or a .csv/.txt name)",
                     {.source = source});
}

namespace {
std::size_t skip_digits(std::string_view s, std::size_t i) {
  while (i < s.size() && s[i] >= '0' && s[i] <= '9') ++i;
  return i;
}
}  // namespace

bool is_decimal_comma_number(std::string_view cell) {
  std::size_t i = !cell.empty() && (cell[0] == '-' || cell[0] == '+') ? 1 : 0;
  const std::size_t int_end = skip_digits(cell, i);
  if (int_end == i || int_end >= cell.size() || cell[int_end] != ',') return false;
  const std::size_t frac_end = skip_digits(cell, int_end + 1);
  if (frac_end == int_end + 1) return false;
  if (frac_end == cell.size()) return true;
  if (cell[frac_end] != 'e' && cell[frac_end] != 'E') return false;
  std::size_t e = frac_end + 1;
  if (e < cell.size() && (cell[e] == '-' || cell[e] == '+')) ++e;
  return skip_digits(cell, e) == cell.size() && skip_digits(cell, e) > e;
}

bool has_cr_only_line_ends(std::string_view content) {
  return content.find('\r') != std::string_view::npos && content.find('\n') == std::string_view::npos;
}

std::string with_lf_line_ends(std::string_view content) {
  std::string out(content);
  std::replace(out.begin(), out.end(), '\r', '\n');
  return out;
}

}  // namespace gyronoise::io::detail
