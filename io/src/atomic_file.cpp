#include "gyronoise/io/atomic_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <iostream>

#include "gyronoise/core/error.hpp"

namespace gyronoise::io {

AtomicFile::AtomicFile(std::filesystem::path path, bool /*binary*/) : target_(resolve_output_target(path)) {
  if (target_.kind == OutputKind::replace)
    open_temporary();
  else
    open_stream();
  buffer_ = std::make_unique<FdStreamBuf>(fd_);
  out_ = std::make_unique<std::ostream>(buffer_.get());
}

void AtomicFile::open_temporary() {
  remove_stale_temporaries(target_.path);
  tmp_ = temporary_path_for(target_.path);
  // Preferred: an unnamed file (O_TMPFILE) in the target's directory, given its name
  // only at commit, so that no signal, not even SIGKILL, can leave it behind while it
  // is written. File systems without O_TMPFILE get the named temporary, registered
  // for removal on signals.
  // GYRONOISE_NAMED_TEMPORARIES=1 asks for the fallback (tests; file systems whose
  // O_TMPFILE misbehaves).
  const char* named = std::getenv("GYRONOISE_NAMED_TEMPORARIES");
  const std::filesystem::path dir = target_.path.parent_path().empty() ? "." : target_.path.parent_path();
  fd_ = named != nullptr && *named == '1' ? -1 : ::open(dir.c_str(), O_TMPFILE | O_WRONLY | O_CLOEXEC, 0666);
  unnamed_ = fd_ >= 0;
  if (!unnamed_) {
    registration_ = TemporaryRegistration(tmp_);
    ::unlink(tmp_.c_str());  // our own pid's leftover, if any (a pid is reused only after death)
    fd_ = ::open(tmp_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  }
  if (fd_ < 0)
    throw InputError(std::string("cannot create the output file: ") + std::strerror(errno) +
                         " (does the directory exist and is it writable?)",
                     {.source = target_.requested.string()});
  owns_fd_ = true;
  struct stat old {};
  if (::stat(target_.path.c_str(), &old) == 0) ::fchmod(fd_, old.st_mode & 07777);  // keep its permissions
}

void AtomicFile::open_stream() {
  if (target_.is_standard_output()) {
    std::cout.flush();  // what the tool already printed comes first
    fd_ = STDOUT_FILENO;
    return;
  }
  // An inherited descriptor (/dev/fd/N) is written through a copy of it, keeping its
  // offset and flags; else no O_CREAT, no O_TRUNC: the FIFO or device exists and is
  // written, never replaced.
  fd_ = target_.descriptor >= 0 ? ::fcntl(target_.descriptor, F_DUPFD_CLOEXEC, 0)
                                : ::open(target_.path.c_str(), O_WRONLY | O_CLOEXEC | O_NOCTTY);
  if (fd_ < 0)
    throw InputError(std::string("cannot open the output for writing: ") + std::strerror(errno),
                     {.source = target_.requested.string()});
  owns_fd_ = true;
}

AtomicFile::~AtomicFile() {
  if (owns_fd_) ::close(fd_);
  if (!committed_ && !tmp_.empty() && (!unnamed_ || linked_)) ::unlink(tmp_.c_str());
}

void AtomicFile::link_unnamed_temporary() {
  registration_ = TemporaryRegistration(tmp_);
  ::unlink(tmp_.c_str());  // our own pid's leftover, if any
  const std::string fd_path = "/proc/self/fd/" + std::to_string(fd_);
  int rc = ::linkat(AT_FDCWD, fd_path.c_str(), AT_FDCWD, tmp_.c_str(), AT_SYMLINK_FOLLOW);
  if (rc != 0 && errno == ENOENT) rc = ::linkat(fd_, "", AT_FDCWD, tmp_.c_str(), AT_EMPTY_PATH);  // no /proc
  if (rc != 0)
    throw InputError(std::string("cannot give the written file its name: ") + std::strerror(errno),
                     {.source = target_.requested.string()});
  linked_ = true;
}

void AtomicFile::fail(int errno_value) const {
  throw OutputError(target_.is_standard_output() ? "standard output" : target_.requested.string(), errno_value);
}

void AtomicFile::finish() {
  if (finished_) return;
  out_->flush();
  if (!buffer_->flush_all()) fail(buffer_->error());
  if (!*out_) fail(EIO);
  if (owns_fd_) {
    // fsync before the rename: after a power loss the name must not point at an empty file.
    if (target_.kind == OutputKind::replace && ::fsync(fd_) != 0) fail(errno);
    if (!unnamed_) close_checked();  // an unnamed file needs its descriptor until commit()
  }
  finished_ = true;
}

void AtomicFile::close_checked() {
  const int rc = ::close(fd_);
  owns_fd_ = false;
  if (rc != 0 && errno != EINTR) fail(errno);
}

void AtomicFile::commit() {
  finish();
  if (target_.kind == OutputKind::replace) {
    if (unnamed_) {
      link_unnamed_temporary();
      close_checked();
    }
    if (::rename(tmp_.c_str(), target_.path.c_str()) != 0)
      throw InputError(std::string("cannot rename into place: ") + std::strerror(errno),
                       {.source = target_.requested.string()});
    registration_.release();
  }
  committed_ = true;
}

void write_file_atomically(const std::filesystem::path& path, const std::string& content) {
  AtomicFile file(path);
  file.stream() << content;
  file.commit();
}

}  // namespace gyronoise::io
