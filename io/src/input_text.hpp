#pragma once
// Reading an input file whole, within the memory there is, and the checks every text
// reader (records, curves) makes before it parses: the encoding, compression or binary
// content named with what to do, old-Mac line ends, and values quoted safely.
// Private to the io library (shared by record_reader.cpp and curve_reader.cpp).
#include <cstddef>
#include <string>
#include <string_view>

namespace gyronoise::io::detail {

/// Closes the descriptor it owns (standard input is borrowed, never closed).
class FileDescriptor {
 public:
  FileDescriptor(int fd, bool owned) : fd_(fd), owned_(owned) {}
  FileDescriptor(FileDescriptor&& other) noexcept : fd_(other.fd_), owned_(other.owned_) {
    other.owned_ = false;
  }
  FileDescriptor(const FileDescriptor&) = delete;
  FileDescriptor& operator=(const FileDescriptor&) = delete;
  FileDescriptor& operator=(FileDescriptor&&) = delete;
  ~FileDescriptor();
  int get() const { return fd_; }

 private:
  int fd_;
  bool owned_;
};

/// Opens `path` ("-" = standard input); `regular_size` is its size when it is a
/// regular file, -1 for a pipe, terminal or device. A directory is an InputError.
FileDescriptor open_input(const std::string& path, long long& regular_size);

/// Reads exactly `size` bytes into `dest` (a regular file: normally one read()).
void read_exactly(int fd, char* dest, std::size_t size, const std::string& path);

/// What a stream (pipe, device) may hold.
enum class StreamContent { text, binary };

/// Bytes read into memory. Grown with realloc, which moves large blocks by remapping
/// pages rather than copying them, and never zero-filled: reading 2 GB from a pipe
/// costs the read alone.
class StreamBytes {
 public:
  StreamBytes() = default;
  StreamBytes(StreamBytes&& other) noexcept;
  StreamBytes& operator=(StreamBytes&& other) noexcept;
  StreamBytes(const StreamBytes&) = delete;
  StreamBytes& operator=(const StreamBytes&) = delete;
  ~StreamBytes();
  /// Makes room for `capacity` bytes (keeping the first size()); InputError naming
  /// `source` and the bytes when the memory is not there.
  void reserve(std::size_t capacity, const std::string& source);
  char* data() { return data_; }
  std::size_t capacity() const { return capacity_; }
  std::size_t size() const { return size_; }
  void set_size(std::size_t size) { size_ = size; }
  std::string_view view() const { return {data_, size_}; }

 private:
  char* data_ = nullptr;
  std::size_t size_ = 0;
  std::size_t capacity_ = 0;
};

/// Reads a stream of unknown length to its end, never more than half the memory
/// available (InputError past it: /dev/zero ends there rather than eating the
/// machine). A text stream is checked by check_text_bytes() as soon as its first
/// 64 KiB are in, so binary data from a device stops at once.
StreamBytes read_stream(int fd, const std::string& path, StreamContent content);

/// The whole input as one read-only buffer: a private mapping of a regular file, or
/// the bytes of a stream read into memory (read_stream).
class InputBuffer {
 public:
  InputBuffer(const std::string& path, StreamContent content);
  InputBuffer(const InputBuffer&) = delete;
  InputBuffer& operator=(const InputBuffer&) = delete;
  ~InputBuffer();
  std::string_view view() const { return view_; }

 private:
  void* map_ = nullptr;
  StreamBytes owned_;
  std::string_view view_;
};

/// Memory this process may still allocate, bytes (core/system_memory.hpp).
std::size_t available_memory_bytes();

/// Throws InputError naming `what`, the bytes needed and the bytes available when
/// `bytes` more would not fit in memory (checked before allocating a size read from
/// the input).
void check_memory_for(std::size_t bytes, const std::string& what, const std::string& source);

/// Refuses content that is not UTF-8/ASCII text, naming what it is and what to do:
/// gzip, xz, bzip2, zstd or zip compression, UTF-16/UTF-32 (by byte-order mark or NUL
/// bytes), other binary data (a NUL or control byte, with its offset).
void check_text_bytes(std::string_view content, const std::string& source);

/// Refuses raw float64 content that is not: compressed data (named as in
/// check_text_bytes), or text (every byte of the first 64 KiB printable or a line end:
/// real samples' low mantissa bytes are not), which would read as garbage values.
void check_binary_bytes(std::string_view content, const std::string& source);

/// "0,0013", "-12,5", "1,5e-3": a number written with a decimal comma.
bool is_decimal_comma_number(std::string_view cell);

/// True when the content ends its lines with '\r' alone (old Mac OS): a '\r' and no '\n'.
bool has_cr_only_line_ends(std::string_view content);
/// The content with every '\r' turned into '\n' (for has_cr_only_line_ends content).
std::string with_lf_line_ends(std::string_view content);

}  // namespace gyronoise::io::detail
