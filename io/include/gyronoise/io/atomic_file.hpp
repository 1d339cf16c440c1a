#pragma once
// Every output file of the tool is written through AtomicFile, which never destroys
// anything (see io/output_target.hpp for how a path is classified):
//  * replace (a regular file or a new name, symlinks followed): the content goes to an
//    unnamed file (O_TMPFILE) in the target's directory; commit(), after every write
//    and the fsync succeeded, links it as "<dir>/.<name>.gyronoise-tmp.<pid>" and renames
//    that over the target, so even a SIGKILL while writing leaves nothing. Where the
//    file system has no O_TMPFILE (or GYRONOISE_NAMED_TEMPORARIES=1 is set) the
//    temporary is that named file from the start. The
//    replaced file's permission bits are kept. A failure or an exception removes the
//    temporary, and so do SIGINT/SIGTERM/SIGHUP/SIGPIPE (io/output_cleanup.hpp); stale
//    temporaries of dead processes beside the target are removed first.
//  * stream ("-", a FIFO, a character device): written in place, no rename.
// Every write is checked: a failure throws OutputError naming the path and strerror.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <ostream>
#include <string>

#include "gyronoise/io/output_cleanup.hpp"
#include "gyronoise/io/output_stream.hpp"
#include "gyronoise/io/output_target.hpp"

namespace gyronoise::io {

class AtomicFile {
 public:
  /// Classifies `path` and opens the temporary (or the stream); throws InputError
  /// naming the path if it is refused or cannot be created. `binary` is kept for
  /// callers: the file is always written byte for byte.
  explicit AtomicFile(std::filesystem::path path, bool binary = false);
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  ~AtomicFile();

  std::ostream& stream() { return *out_; }
  /// Flushes, fsyncs and closes; throws OutputError on any failure. After it the content
  /// is complete in the temporary (replace) or delivered (stream). Idempotent.
  void finish();
  /// finish(), then renames the temporary over the target; throws InputError on failure.
  void commit();

  const std::filesystem::path& path() const { return target_.requested; }
  /// Where the bytes end up (symlinks followed; "-" for standard output).
  const std::filesystem::path& target_path() const { return target_.path; }
  /// The name of the temporary (it exists from the start only without O_TMPFILE, else
  /// only inside commit()); empty for a stream target.
  const std::filesystem::path& temporary_path() const { return tmp_; }
  /// True when the content is in an unnamed O_TMPFILE file until commit().
  bool is_unnamed() const { return unnamed_; }
  bool is_stream() const { return target_.kind == OutputKind::stream; }
  std::uint64_t bytes_written() const { return buffer_->bytes_written(); }
  std::uint32_t crc32() const { return buffer_->crc32(); }

 private:
  void open_temporary();
  void open_stream();
  void link_unnamed_temporary();
  void close_checked();
  [[noreturn]] void fail(int errno_value) const;

  OutputTarget target_;
  std::filesystem::path tmp_;
  TemporaryRegistration registration_;
  int fd_ = -1;
  bool owns_fd_ = false;
  bool unnamed_ = false;  // O_TMPFILE: no name until commit()
  bool linked_ = false;   // the unnamed file got its temporary name
  std::unique_ptr<FdStreamBuf> buffer_;
  std::unique_ptr<std::ostream> out_;
  bool finished_ = false;
  bool committed_ = false;
};

/// Writes a whole string through an AtomicFile and commits it.
void write_file_atomically(const std::filesystem::path& path, const std::string& content);

}  // namespace gyronoise::io
