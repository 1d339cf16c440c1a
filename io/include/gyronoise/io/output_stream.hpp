#pragma once
// Checked writes. FdStreamBuf is a std::streambuf over a file descriptor whose every
// write(2) is checked (EINTR retried, short writes continued); the first failure is
// kept (its errno), every later write fails at once, and the owner turns it into an
// OutputError naming the output and the system's own text. It also counts the bytes
// and their CRC-32, which truth.json records for each data file.
//
// The CLI routes std::cout through one (use_checked_standard_output), so that
// `gyronoise allan d.csv > /dev/full` exits 1 with "standard output: No space left on
// device" instead of 0 with nothing written.
#include <cstdint>
#include <memory>
#include <streambuf>
#include <string>
#include <vector>

#include "gyronoise/core/error.hpp"

namespace gyronoise::io {

/// A write to an output failed; errno_value() is the system error (EPIPE: the reader
/// went away, which the CLI treats as a quiet stop, not an error message).
class OutputError : public InputError {
 public:
  OutputError(const std::string& output, int errno_value);
  int errno_value() const noexcept { return errno_; }

 private:
  int errno_;
};

class FdStreamBuf : public std::streambuf {
 public:
  explicit FdStreamBuf(int fd, std::size_t buffer_bytes = 1 << 16);
  FdStreamBuf(const FdStreamBuf&) = delete;
  FdStreamBuf& operator=(const FdStreamBuf&) = delete;
  ~FdStreamBuf() override;  ///< does not flush: call flush_all() and check

  /// Writes out the buffer; false on failure (then error() is the errno).
  bool flush_all();
  int error() const noexcept { return error_; }
  std::uint64_t bytes_written() const noexcept { return bytes_; }
  std::uint32_t crc32() const noexcept;
  int fd() const noexcept { return fd_; }

 protected:
  int_type overflow(int_type ch) override;
  std::streamsize xsputn(const char* data, std::streamsize count) override;
  int sync() override;

 private:
  bool write_all(const char* data, std::size_t count);

  int fd_;
  std::vector<char> buffer_;
  int error_ = 0;
  std::uint64_t bytes_ = 0;
  struct Crc;
  std::unique_ptr<Crc> crc_;
};

/// Points std::cout at a checked buffer on file descriptor 1 (for the life of the
/// process; the CLI's main calls it once).
void use_checked_standard_output();

/// Flushes std::cout; throws OutputError("standard output", errno) if any write of it
/// failed (once: later calls after a reported failure return quietly). Without
/// use_checked_standard_output() only the stream state is checked.
void finish_standard_output();

}  // namespace gyronoise::io
