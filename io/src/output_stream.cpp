#include "gyronoise/io/output_stream.hpp"

#include <unistd.h>

#include <zlib.h>

#include <cerrno>
#include <cstring>
#include <iostream>

namespace gyronoise::io {

OutputError::OutputError(const std::string& output, int errno_value)
    : InputError(std::strerror(errno_value), {.source = output}), errno_(errno_value) {}

// zlib's crc32 (the CRC-32 of IEEE 802.3, as Boost's crc_32_type): it folds 8 bytes a
// step where Boost's table takes one, and runs over every byte of a record.
struct FdStreamBuf::Crc {
  uLong value = crc32_z(0L, Z_NULL, 0);
};

FdStreamBuf::FdStreamBuf(int fd, std::size_t buffer_bytes)
    : fd_(fd), buffer_(buffer_bytes), crc_(std::make_unique<Crc>()) {
  setp(buffer_.data(), buffer_.data() + buffer_.size());
}

FdStreamBuf::~FdStreamBuf() = default;

std::uint32_t FdStreamBuf::crc32() const noexcept { return static_cast<std::uint32_t>(crc_->value); }

bool FdStreamBuf::write_all(const char* data, std::size_t count) {
  if (error_ != 0) return false;
  crc_->value = crc32_z(crc_->value, reinterpret_cast<const Bytef*>(data), count);
  while (count > 0) {
    const ssize_t n = ::write(fd_, data, count);
    if (n < 0) {
      if (errno == EINTR) continue;
      error_ = errno;
      return false;
    }
    data += n;
    count -= static_cast<std::size_t>(n);
    bytes_ += static_cast<std::uint64_t>(n);
  }
  return true;
}

bool FdStreamBuf::flush_all() {
  const auto pending = static_cast<std::size_t>(pptr() - pbase());
  const bool ok = write_all(pbase(), pending);
  setp(buffer_.data(), buffer_.data() + buffer_.size());
  return ok && error_ == 0;
}

FdStreamBuf::int_type FdStreamBuf::overflow(int_type ch) {
  if (!flush_all()) return traits_type::eof();
  if (traits_type::eq_int_type(ch, traits_type::eof())) return traits_type::not_eof(ch);
  *pptr() = traits_type::to_char_type(ch);
  pbump(1);
  return ch;
}

std::streamsize FdStreamBuf::xsputn(const char* data, std::streamsize count) {
  const auto room = static_cast<std::streamsize>(epptr() - pptr());
  if (count <= room) {
    std::memcpy(pptr(), data, static_cast<std::size_t>(count));
    pbump(static_cast<int>(count));
    return count;
  }
  // Large blocks (a record's 1 MiB chunks) go straight to write(2), after the buffer.
  if (!flush_all() || !write_all(data, static_cast<std::size_t>(count))) return 0;
  return count;
}

int FdStreamBuf::sync() { return flush_all() ? 0 : -1; }

namespace {
FdStreamBuf* g_stdout_buffer = nullptr;
}

void use_checked_standard_output() {
  // Never destroyed: std::cout is flushed at exit, after static destructors ran.
  static FdStreamBuf* const buffer = new FdStreamBuf(STDOUT_FILENO);
  g_stdout_buffer = buffer;
  std::cout.flush();
  std::cout.rdbuf(buffer);
}

void finish_standard_output() {
  static bool reported = false;  // one failure, one message
  std::cout.flush();
  if (reported) return;
  int error = g_stdout_buffer != nullptr ? g_stdout_buffer->error() : 0;
  if (error == 0 && !std::cout) error = EIO;
  if (error == 0) return;
  reported = true;
  throw OutputError("standard output", error);
}

}  // namespace gyronoise::io
